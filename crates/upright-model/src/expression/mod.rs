//! Formulas as OpenSim writes them (`ExpressionBasedCoordinateForce`'s `expression`),
//! parsed once into a small program and evaluated in any [`Scalar`].
//!
//! OpenSim reads these with the Lepton library; this is upright's own reader of the same
//! language, as OpenSim 4.6 accepts it:
//!
//! - **Whitespace** is removed before anything else, as OpenSim does (`q d o t` is
//!   `qdot`).
//! - **Numbers**: digits with an optional decimal point and an optional exponent: `12`,
//!   `0.5`, `.5`, `3.`, `3e-2`, `1.5E+3`. Lepton reads `1e` as 0 and `1e5.3` as 1e5;
//!   upright rejects both.
//! - **Variables** are the names the caller declares (`q` and `qdot` for a coordinate
//!   force), case-sensitive. A name runs up to the next operator, comma or parenthesis.
//! - **Operators**, loosest first: `+ -`, then `* /`, then unary minus, then `^`.
//!   `+ - * /` associate to the left, `^` to the right: `2^3^2` is 512, `-q^2` is
//!   `-(q^2)`, `2^-1*4` is 2, `2*-q` is `-2q`. There is no unary plus (`+q` is an error,
//!   as in OpenSim).
//! - **Functions** ([`FUNCTIONS`]), of one argument: `sqrt exp log` (natural) `sin cos
//!   sec csc tan cot asin acos atan sinh cosh tanh erf erfc`, `step(x)` (1 for x ≥ 0,
//!   else 0), `delta(x)` (1 at x = 0, else 0), `square cube recip abs`; of two: `min
//!   max` (the first argument unless the second is strictly smaller, larger). Names are
//!   case-sensitive; OpenSim 4.6 has no others (no `atan2`, `floor`, `log10`, `pi`).
//! - **Subexpressions**: `a*q + b; a=2*k; k=3; b=0.1` defines names after `;`, each as
//!   `name=expression`; as in Lepton, each may use those written after it.
//!
//! Values are those of C's functions (`x^y` is `pow`: NaN for a negative base and a
//! fractional exponent; `1/0` is infinite). Derivatives are exact in dual numbers, with
//! these conventions where a function has none: `step`, `delta` have derivative 0, `abs`
//! has derivative +1 at 0, `min`/`max` follow the argument they return, `x^y` with a
//! base ≤ 0 has no derivative in `y`, and an infinite derivative (`q^0.5` at 0) is left
//! out (0).
//!
//! ```
//! use upright_model::expression::Expression;
//!
//! let e = Expression::parse("-2*exp(5*(q-1)) - 0.1*qdot", &["q", "qdot"])?;
//! let f: f64 = e.eval(&[1.0, 2.0]);
//! assert!((f - (-2.2)).abs() < 1e-12);
//! # Ok::<(), upright_model::expression::ExpressionError>(())
//! ```

mod error;
mod functions;
mod lexer;
mod parser;
mod program;
#[cfg(test)]
mod tests;

pub use error::ExpressionError;
pub use functions::FUNCTIONS;

use program::Program;
use upright_scalar::Scalar;

/// A parsed formula in named variables, ready to evaluate.
#[derive(Clone, Debug, PartialEq)]
pub struct Expression {
    text: String,
    variables: Vec<String>,
    program: Program,
}

impl Expression {
    /// Parse `text`, a formula in `variables` (in the order [`Expression::eval`] takes
    /// their values).
    pub fn parse(text: &str, variables: &[&str]) -> Result<Self, ExpressionError> {
        let located: Vec<lexer::Located> = text
            .chars()
            .zip(1..)
            .filter(|&(c, _)| !lexer::is_space(c))
            .collect();
        let end = text.chars().count() + 1;
        let tree = parser::parse(&located, variables, end)?;
        let program = program::compile(&tree, end)?;
        Ok(Self {
            text: text.to_string(),
            variables: variables.iter().map(|v| v.to_string()).collect(),
            program,
        })
    }

    /// The formula as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The variables, in the order [`Expression::eval`] takes their values.
    pub fn variables(&self) -> &[String] {
        &self.variables
    }

    /// Number of instructions of the compiled program (constants folded).
    pub fn len(&self) -> usize {
        self.program.ops.len()
    }

    /// Whether the program is empty (never: a constant is one instruction).
    pub fn is_empty(&self) -> bool {
        self.program.ops.is_empty()
    }

    /// The value at `values`, one per variable in order (a missing one counts as NaN).
    /// Allocates nothing.
    #[inline]
    pub fn eval<S: Scalar>(&self, values: &[S]) -> S {
        self.program.eval(values)
    }
}

impl std::fmt::Display for Expression {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}
