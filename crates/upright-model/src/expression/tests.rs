//! Tests of the expression language: grammar, values, derivatives, errors, garbage.

use super::*;
use num_dual::{Dual3_64, Dual64, HyperDual64};

const QV: [&str; 2] = ["q", "qdot"];

fn value(text: &str, q: f64, qd: f64) -> f64 {
    match Expression::parse(text, &QV) {
        Ok(e) => e.eval(&[q, qd]),
        Err(err) => panic!("{text}: {err}"),
    }
}

fn error(text: &str) -> ExpressionError {
    match Expression::parse(text, &QV) {
        Ok(_) => panic!("{text} was accepted"),
        Err(e) => e,
    }
}

#[test]
fn precedence_and_associativity() {
    let cases = [
        ("1+2*3", 7.0),
        ("(1+2)*3", 9.0),
        ("2^3^2", 512.0),
        ("(2^3)^2", 64.0),
        ("-2^2", -4.0),
        ("-q^2", -0.09),
        ("2^-1*4", 2.0),
        ("2*-q", -0.6),
        ("q*-2^2", -1.2),
        ("q--qdot", 0.3 - 0.7),
        ("--q", 0.3),
        ("q+-qdot", 1.0),
        ("8/4/2", 1.0),
        ("8-4-2", 2.0),
        ("2^-3^2", 2f64.powf(-9.0)),
        ("-2*3", -6.0),
        ("-(2+3)*2", -10.0),
        ("exp(-q)^2", (-0.6f64).exp()),
        ("q d o t", -0.7),
        (" 1 e-1 ", 0.1),
        ("a*q; a=b; b=3", 0.9),
        ("a*q; a=2*q", 0.18),
        ("q;", 0.3),
        ("3.e2", 300.0),
        ("min(q,qdot)", -0.7),
        ("max(q, qdot)", 0.3),
        ("step(0)", 1.0),
        ("step(-0)", 1.0),
        ("step(qdot)", 0.0),
        ("delta(0)", 1.0),
        ("delta(q)", 0.0),
        ("(-2)^3", -8.0),
        ("0^0", 1.0),
        ("q^qdot", 0.3f64.powf(-0.7)),
        ("qdot^-1", -1.0 / 0.7),
    ];
    for (text, want) in cases {
        let got = value(text, 0.3, -0.7);
        assert!(
            (got - want).abs() <= 1e-15 * want.abs().max(1.0),
            "{text}: {got} != {want}"
        );
    }
    // Large integer powers (dual powi would overflow its i32 arithmetic).
    for text in ["-q^222222222", "q^-3000000000", "(-q)^1001"] {
        let e = Expression::parse(text, &QV).unwrap_or_else(|e| panic!("{e}"));
        let want: f64 = e.eval(&[0.999, 0.0]);
        let d = hyper(&e, 0.999);
        assert!(
            (d.re - want).abs() <= 1e-13 * want.abs() || d.re == want,
            "{text}: {} vs {want}",
            d.re
        );
    }
    assert_eq!(value("(-2)^1001", 0.0, 0.0), -(2f64.powi(1001)));
    assert!(value("qdot^0.5", 0.3, -0.7).is_nan());
    assert!(value("(q-1)^qdot", 0.3, -0.7).is_nan());
    assert_eq!(value("1/0", 0.3, -0.7), f64::INFINITY);
}

#[test]
fn constants_are_folded() {
    let e = Expression::parse("2*3+exp(0)*q", &QV).unwrap_or_else(|e| panic!("{e}"));
    // q, then "6 + (1 * q)": Variable, Right(Mul), Left(Add).
    assert_eq!(e.len(), 3);
    let c = Expression::parse("sqrt(16)+1", &QV).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.len(), 1);
    assert_eq!(c.eval(&[0.0, 0.0]), 5.0);
}

/// Every function (and operator) of q at points inside its domain.
fn function_cases() -> Vec<(&'static str, Vec<f64>)> {
    let any = vec![-1.3, -0.4, 0.2, 0.7, 1.9];
    let unit = vec![-0.8, -0.3, 0.1, 0.6];
    let positive = vec![0.2, 0.9, 2.5];
    vec![
        ("sqrt(q)", positive.clone()),
        ("exp(q)", any.clone()),
        ("log(q)", positive.clone()),
        ("sin(q)", any.clone()),
        ("cos(q)", any.clone()),
        ("sec(q)", any.clone()),
        ("csc(q)", any.clone()),
        ("tan(q)", any.clone()),
        ("cot(q)", any.clone()),
        ("asin(q)", unit.clone()),
        ("acos(q)", unit.clone()),
        ("atan(q)", any.clone()),
        ("sinh(q)", any.clone()),
        ("cosh(q)", any.clone()),
        ("tanh(q)", any.clone()),
        ("erf(q)", any.clone()),
        ("erfc(q)", any.clone()),
        ("erf(2*q)*q", any.clone()),
        ("step(q)*q^2", any.clone()),
        ("delta(q-5)+q", any.clone()),
        ("square(q)", any.clone()),
        ("cube(q)", any.clone()),
        ("recip(q)", any.clone()),
        ("abs(q)", any.clone()),
        ("min(q, 0.5*q^2)", any.clone()),
        ("max(q, 0.5*q^2)", any.clone()),
        ("min(sin(q), cos(q))", any.clone()),
        ("q^2.5", positive.clone()),
        ("q^-2", any.clone()),
        ("q^q", positive.clone()),
        ("2^q", any.clone()),
        ("q/(1+q^2)", any.clone()),
        ("3/q - q/3", any.clone()),
        ("1 - q - (2 - q*q)", any.clone()),
        ("0.7*exp(3*(q-0.2)) - 2*exp(-4*(q+0.3))", any.clone()),
    ]
}

fn dual_value(e: &Expression, q: f64) -> (f64, f64) {
    let r: Dual64 = e.eval(&[Dual64::new(q, 1.0), Dual64::new(0.0, 0.0)]);
    (r.re, r.eps)
}

fn hyper(e: &Expression, q: f64) -> HyperDual64 {
    e.eval(&[HyperDual64::new(q, 1.0, 1.0, 0.0), HyperDual64::from(0.0)])
}

#[test]
fn derivatives_match_central_differences() {
    let h = 1e-5;
    for (text, points) in function_cases() {
        let e = Expression::parse(text, &QV).unwrap_or_else(|err| panic!("{text}: {err}"));
        for q in points {
            let f = |x: f64| e.eval(&[x, 0.0]);
            let (v, d) = dual_value(&e, q);
            assert!(
                (v - f(q)).abs() <= 4e-16 * v.abs().max(1.0),
                "{text} value at {q}"
            );
            let fd = (f(q + h) - f(q - h)) / (2.0 * h);
            assert!(
                (d - fd).abs() <= 1e-7 * fd.abs().max(1.0),
                "{text} at {q}: d {d} fd {fd}"
            );
            // Second derivatives: hyper-dual against differences of first derivatives.
            let hd = hyper(&e, q);
            assert!((hd.re - v).abs() <= 4e-16 * v.abs().max(1.0));
            assert!((hd.eps1 - d).abs() <= 1e-12 * d.abs().max(1.0), "{text}");
            let d1 = |x: f64| dual_value(&e, x).1;
            let fd2 = (d1(q + h) - d1(q - h)) / (2.0 * h);
            assert!(
                (hd.eps1eps2 - fd2).abs() <= 1e-6 * fd2.abs().max(1.0),
                "{text} at {q}: d2 {} fd {fd2}",
                hd.eps1eps2
            );
            // Third derivatives (Dual3) against differences of second derivatives.
            let d3: Dual3_64 = e.eval(&[Dual3_64::new(q, 1.0, 0.0, 0.0), Dual3_64::from(0.0)]);
            assert!((d3.v2 - hd.eps1eps2).abs() <= 1e-10 * fd2.abs().max(1.0));
            let d2 = |x: f64| hyper(&e, x).eps1eps2;
            let fd3 = (d2(q + h) - d2(q - h)) / (2.0 * h);
            assert!(
                (d3.v3 - fd3).abs() <= 1e-5 * fd3.abs().max(1.0),
                "{text} at {q}: d3 {} fd {fd3}",
                d3.v3
            );
        }
    }
}

#[test]
fn derivatives_in_qdot_and_mixed() {
    let e = Expression::parse("q*exp(qdot) - tanh(3*qdot)*q^2", &QV)
        .unwrap_or_else(|err| panic!("{err}"));
    let (q, qd) = (0.4, -0.3);
    // d²/dq dqdot = exp(qd) - 3 (1 - tanh²(3qd)) 2q.
    let r: HyperDual64 = e.eval(&[
        HyperDual64::new(q, 1.0, 0.0, 0.0),
        HyperDual64::new(qd, 0.0, 1.0, 0.0),
    ]);
    let t = (3.0_f64 * qd).tanh();
    let want = qd.exp() - 3.0 * (1.0 - t * t) * 2.0 * q;
    assert!((r.eps1eps2 - want).abs() < 1e-13);
    let dqd = q * qd.exp() - 3.0 * (1.0 - t * t) * q * q;
    assert!((r.eps2 - dqd).abs() < 1e-13);
}

#[test]
fn functions_have_lepton_values() {
    let q: f64 = 0.3;
    let cases = [
        ("sec(q)", 1.0 / q.cos()),
        ("csc(q)", 1.0 / q.sin()),
        ("cot(q)", 1.0 / q.tan()),
        ("square(q)", q * q),
        ("cube(q)", q * q * q),
        ("recip(q)", 1.0 / q),
        ("abs(-q)", q),
        // OpenSim 4.6's values of erf(0.3), erfc(0.3).
        ("erf(q)", 0.3286267594591274),
        ("erfc(q)", 0.6713732405408726),
        ("log(q)", q.ln()),
    ];
    for (text, want) in cases {
        let got = value(text, q, 0.0);
        assert!((got - want).abs() <= 2e-16, "{text}: {got} vs {want}");
    }
}

#[test]
fn powers_at_zero_keep_value_and_finite_derivatives() {
    let e = Expression::parse("q^2.5", &QV).unwrap_or_else(|e| panic!("{e}"));
    let r = hyper(&e, 0.0);
    assert_eq!((r.re, r.eps1, r.eps1eps2), (0.0, 0.0, 0.0));
    let e = Expression::parse("q^0.5", &QV).unwrap_or_else(|e| panic!("{e}"));
    let r = hyper(&e, 0.0);
    assert_eq!(r.re, 0.0);
    assert!(r.eps1.is_finite() && r.eps1eps2.is_finite());
}

#[test]
fn errors_say_where_and_what_is_accepted() {
    let cases: [(&str, usize, &str); 17] = [
        (
            "foo(q)",
            1,
            "unknown function 'foo': the functions are sqrt, exp",
        ),
        ("2*x", 3, "unknown variable 'x': the variables are q, qdot"),
        ("EXP(q)", 1, "unknown function 'EXP'"),
        ("+q", 1, "no unary plus"),
        ("q*", 3, "unexpected end of expression"),
        (
            "(q",
            3,
            "unbalanced parentheses: ')' closing the '(' at character 1",
        ),
        ("q)", 2, "unexpected ')' after a complete expression"),
        ("2q", 2, "unexpected name 'q' after a complete expression"),
        ("1.2.3", 4, "unexpected number 0.3"),
        ("min(1)", 1, "min takes 2 arguments, 1 given"),
        ("exp(1,2)", 1, "exp takes 1 argument, 2 given"),
        ("sin()", 5, "unexpected ')'"),
        ("1e+q", 1, "malformed number '1e+'"),
        ("", 1, "unexpected end of expression"),
        ("q; a", 4, "subexpression 'a' lacks '='"),
        ("q; =2", 4, "subexpression without a name"),
        ("a; a=b; b=a", 11, "unknown variable 'a'"),
    ];
    for (text, position, needle) in cases {
        let e = error(text);
        assert_eq!(e.position, position, "{text}: {e}");
        assert!(e.to_string().contains(needle), "{text}: {e}");
    }
    // Positions count the whitespace as written.
    assert_eq!(error("  q  * foo(1)").position, 8);
}

#[test]
fn limits_are_errors() {
    let deep = format!("{}q{}", "(".repeat(200), ")".repeat(200));
    assert!(error(&deep).message.contains("nested more than"));
    let negations = format!("{}q", "-".repeat(500));
    assert!(error(&negations).message.contains("nested more than"));
    // Subexpressions that double at each level would be 2^40 operations long.
    let mut text = String::from("a0");
    for i in 0..40 {
        text.push_str(&format!("; a{i}=a{}*a{}", i + 1, i + 1));
    }
    text.push_str("; a40=q");
    assert!(error(&text).message.contains("too long"));
    // A long flat sum is fine (it needs two stack slots).
    let sum = vec!["q"; 5000].join("+");
    assert_eq!(value(&sum, 1.0, 0.0), 5000.0);
    // Right-nested powers need a deep stack.
    let tower = vec!["q"; 70].join("^");
    assert!(error(&tower).message.contains("too deeply nested"));
    let tower = format!("{}q{}", "q*(1+".repeat(20), ")".repeat(20));
    assert!(value(&tower, 1.0, 0.0) > 0.0);
}

/// Tiny deterministic generator (xorshift) for garbage strings.
fn next(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

#[test]
fn garbage_never_panics() {
    let alphabet: Vec<char> = "qdot+-*/^(),;=.eE0123456789 \t\nabcxyzsqrtminmaxé∞\u{0}"
        .chars()
        .collect();
    let pieces = [
        "q", "qdot", "exp(", "min(", "^", "-", "(", ")", ",", ";a=", "1e", ".5", "*", "step(",
        "erf(", "2^", "a", "; b=", "sqrt(", "/0", "log(-",
    ];
    let mut s = 0x9E37_79B9_7F4A_7C15_u64;
    let mut accepted = 0;
    for round in 0..20_000 {
        let len = (next(&mut s) % 24) as usize;
        let text: String = (0..len)
            .map(|_| {
                if round % 2 == 0 {
                    alphabet[(next(&mut s) % alphabet.len() as u64) as usize].to_string()
                } else {
                    pieces[(next(&mut s) % pieces.len() as u64) as usize].to_string()
                }
            })
            .collect();
        if let Ok(e) = Expression::parse(&text, &QV) {
            accepted += 1;
            let _: f64 = e.eval(&[0.3, -0.2]);
            let _: HyperDual64 = e.eval(&[HyperDual64::new(0.0, 1.0, 1.0, 0.0), 0.5.into()]);
            let _: f64 = e.eval(&[]);
        }
    }
    assert!(accepted > 100, "only {accepted} garbage strings parsed");
}
