//! The operators and functions of the expression language and their values in any
//! scalar, with Lepton's definitions (OpenSim 4.6).

use upright_scalar::Scalar;

/// A function of one argument (negation included).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Unary {
    Neg,
    Sqrt,
    Exp,
    Log,
    Sin,
    Cos,
    Sec,
    Csc,
    Tan,
    Cot,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Erf,
    Erfc,
    Step,
    Delta,
    Square,
    Cube,
    Recip,
    Abs,
}

/// A function of two arguments (the binary operators included).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Binary {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Min,
    Max,
}

/// A function by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Function {
    /// Of one argument.
    Unary(Unary),
    /// Of two arguments.
    Binary(Binary),
}

/// The functions an expression may call, by name, in the order messages list them.
pub const FUNCTIONS: [&str; 25] = [
    "sqrt", "exp", "log", "sin", "cos", "sec", "csc", "tan", "cot", "asin", "acos", "atan", "sinh",
    "cosh", "tanh", "erf", "erfc", "step", "delta", "square", "cube", "recip", "abs", "min", "max",
];

/// The function of a name (case-sensitive, as in Lepton).
pub(crate) fn by_name(name: &str) -> Option<Function> {
    use Unary::*;
    let u = match name {
        "sqrt" => Sqrt,
        "exp" => Exp,
        "log" => Log,
        "sin" => Sin,
        "cos" => Cos,
        "sec" => Sec,
        "csc" => Csc,
        "tan" => Tan,
        "cot" => Cot,
        "asin" => Asin,
        "acos" => Acos,
        "atan" => Atan,
        "sinh" => Sinh,
        "cosh" => Cosh,
        "tanh" => Tanh,
        "erf" => Erf,
        "erfc" => Erfc,
        "step" => Step,
        "delta" => Delta,
        "square" => Square,
        "cube" => Cube,
        "recip" => Recip,
        "abs" => Abs,
        "min" => return Some(Function::Binary(Binary::Min)),
        "max" => return Some(Function::Binary(Binary::Max)),
        _ => return None,
    };
    Some(Function::Unary(u))
}

/// `f(x)` from the value `f0` and the derivatives `f^(k)(a)` (k = 1, 2, ..., asked in
/// order) at `a = x.re()`: the Taylor polynomial in `h = x - a` up to the order of
/// derivatives `S` carries, which is exact for those derivatives. A derivative that is
/// not finite (that of `q^0.5` at 0) is left out rather than turn the value into NaN.
pub(crate) fn lift<S: Scalar>(x: S, f0: f64, mut derivative: impl FnMut(usize) -> f64) -> S {
    let mut out = S::cst(f0);
    let order = S::NDERIV;
    if order == 0 {
        return out;
    }
    let h = x - x.re();
    let mut hk = h;
    let mut factorial = 1.0;
    for k in 1..=order {
        factorial *= k as f64;
        let d = derivative(k);
        if d.is_finite() {
            out += hk * (d / factorial);
        }
        if k < order {
            hk *= h;
        }
    }
    out
}

/// `erf(x)`, or `erfc(x)` when `complement`: `d/dx erf = 2/√π e^(-x²)`, and its k-th
/// derivative `2/√π (-1)^(k-1) H_(k-1)(x) e^(-x²)` with the Hermite polynomials
/// `H_0 = 1`, `H_1 = 2x`, `H_(n+1) = 2x H_n - 2n H_(n-1)`.
fn erf<S: Scalar>(x: S, complement: bool) -> S {
    let a = x.re();
    let (f0, sign) = if complement {
        (libm::erfc(a), -1.0)
    } else {
        (libm::erf(a), 1.0)
    };
    let g = sign * std::f64::consts::FRAC_2_SQRT_PI * (-a * a).exp();
    // (H_(k-2), H_(k-1)) before derivative k.
    let (mut h_prev, mut h) = (0.0, 1.0);
    lift(x, f0, |k| {
        if k > 1 {
            let n = (k - 2) as f64;
            let next = 2.0 * a * h - 2.0 * n * h_prev;
            h_prev = h;
            h = next;
        }
        let alternating = if k % 2 == 1 { 1.0 } else { -1.0 };
        g * alternating * h
    })
}

/// A function of one argument.
pub(crate) fn unary<S: Scalar>(f: Unary, x: S) -> S {
    use Unary::*;
    match f {
        Neg => -x,
        Sqrt => x.sqrt(),
        Exp => x.exp(),
        Log => x.ln(),
        Sin => x.sin(),
        Cos => x.cos(),
        Sec => x.cos().recip(),
        Csc => x.sin().recip(),
        Tan => x.tan(),
        Cot => x.tan().recip(),
        Asin => x.asin(),
        Acos => x.acos(),
        Atan => x.atan(),
        Sinh => x.sinh(),
        Cosh => x.cosh(),
        Tanh => x.tanh(),
        Erf => erf(x, false),
        Erfc => erf(x, true),
        // 1 for x ≥ 0, else 0 (NaN gives 0), with zero derivative.
        Step => S::cst(if x.re() >= 0.0 { 1.0 } else { 0.0 }),
        // 1 at exactly 0, else 0.
        Delta => S::cst(if x.re() == 0.0 { 1.0 } else { 0.0 }),
        Square => x * x,
        Cube => x * x * x,
        Recip => x.recip(),
        // Lepton's derivative of abs is +1 at 0.
        Abs => {
            if x.re() >= 0.0 {
                x
            } else {
                -x
            }
        }
    }
}

/// `x^c` for a constant `c`: an integer power by `powi`, another by `powf` (NaN for a
/// negative base, as `std::pow`), with the value and finite derivatives kept at `x = 0`.
pub(crate) fn pow_constant<S: Scalar>(x: S, c: f64) -> S {
    let a = x.re();
    let n = integer(c);
    if a != 0.0 || S::NDERIV == 0 || n.is_some_and(|n| n >= 0) {
        return match n {
            Some(n) => x.powi(n),
            None => x.powf(c),
        };
    }
    // At 0 the dual powi and powf compute 0·∞ (NaN, even for the value of 0^-2); the
    // falling factorials c (c-1) ... 0^(c-k) instead.
    let mut falling = 1.0;
    lift(x, a.powf(c), |k| {
        falling *= c - (k - 1) as f64;
        falling * a.powf(c - k as f64)
    })
}

/// `c` as an `i32` if it is an integer of at most 1000 in magnitude (the dual numbers'
/// `powi` computes `n (n - 1)` in `i32`; larger powers go through `powf`, which gives
/// the same values).
pub(crate) fn integer(c: f64) -> Option<i32> {
    (c.fract() == 0.0 && c.abs() <= 1000.0).then_some(c as i32)
}

/// `x^y` for two non-constant arguments: `exp(y ln x)` for `x > 0`; otherwise the power
/// of `y`'s value (its derivative in `y` does not exist there), which gives `std::pow`'s
/// value.
fn pow<S: Scalar>(x: S, y: S) -> S {
    if S::NDERIV == 0 {
        return S::cst(x.re().powf(y.re()));
    }
    if x.re() > 0.0 {
        x.powd(y)
    } else {
        pow_constant(x, y.re())
    }
}

/// A function of two arguments.
pub(crate) fn binary<S: Scalar>(f: Binary, a: S, b: S) -> S {
    match f {
        Binary::Add => a + b,
        Binary::Sub => a - b,
        Binary::Mul => a * b,
        Binary::Div => a / b,
        Binary::Pow => pow(a, b),
        // std::min and std::max: the first argument unless the second is strictly
        // smaller (larger).
        Binary::Min => {
            if b.re() < a.re() {
                b
            } else {
                a
            }
        }
        Binary::Max => {
            if a.re() < b.re() {
                b
            } else {
                a
            }
        }
    }
}

/// `a op c` for a constant right operand.
pub(crate) fn with_constant_right<S: Scalar>(f: Binary, a: S, c: f64) -> S {
    match f {
        Binary::Add => a + c,
        Binary::Sub => a - c,
        Binary::Mul => a * c,
        Binary::Div => a / c,
        Binary::Pow => pow_constant(a, c),
        Binary::Min | Binary::Max => binary(f, a, S::cst(c)),
    }
}

/// `c op b` for a constant left operand.
pub(crate) fn with_constant_left<S: Scalar>(f: Binary, c: f64, b: S) -> S {
    match f {
        Binary::Add => b + c,
        Binary::Sub => -b + c,
        Binary::Mul => b * c,
        Binary::Div => b.recip() * c,
        Binary::Pow | Binary::Min | Binary::Max => binary(f, S::cst(c), b),
    }
}
