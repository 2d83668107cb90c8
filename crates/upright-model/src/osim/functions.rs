//! OpenSim function elements.

use super::xml::{elements, Ctx};
use crate::error::Result;
use crate::function::{
    Constant, Function, Linear, Multiplier, PiecewiseLinear, Polynomial, SimmSpline,
};
use roxmltree::Node;

/// Deepest nesting of multiplier functions accepted.
const MAX_NESTING: usize = 8;

/// The function held by `holder`: the element inside a `<function>` child, or else the
/// first child element named like a class (capitalised; OpenSim's property tags are
/// lower-case). `None` if it holds none. An unknown class is returned too, so that
/// [`parse_function`] reports it rather than a default silently replacing it.
pub(crate) fn find_function<'a, 'input>(holder: Node<'a, 'input>) -> Option<Node<'a, 'input>> {
    if let Some(inner) = elements(holder)
        .find(|c| c.tag_name().name() == "function")
        .and_then(|f| elements(f).next())
    {
        return Some(inner);
    }
    elements(holder).find(|c| {
        c.tag_name()
            .name()
            .starts_with(|ch: char| ch.is_ascii_uppercase())
    })
}

/// Parse a function element.
pub(crate) fn parse_function(ctx: &Ctx, n: Node) -> Result<Function> {
    parse_depth(ctx, n, 0)
}

fn parse_depth(ctx: &Ctx, n: Node, depth: usize) -> Result<Function> {
    Ok(match n.tag_name().name() {
        "Constant" => Function::Constant(Constant {
            value: ctx.f64_or(n, "value", 0.0)?,
        }),
        "LinearFunction" => {
            let c = ctx.fixed_or(n, "coefficients", [1.0, 0.0])?;
            Function::Linear(Linear {
                slope: c[0],
                intercept: c[1],
            })
        }
        "PolynomialFunction" => {
            let c = ctx.numbers(n, "coefficients")?.unwrap_or_else(|| vec![0.0]);
            if c.is_empty() || c.iter().any(|v| !v.is_finite()) {
                return Err(ctx.invalid(
                    n,
                    "coefficients",
                    "",
                    "need at least one finite coefficient",
                ));
            }
            Function::Polynomial(Polynomial { coefficients: c })
        }
        "SimmSpline" => {
            let (x, y) = knots(ctx, n)?;
            Function::SimmSpline(SimmSpline::new(x, y))
        }
        "PiecewiseLinearFunction" => {
            let (x, y) = knots(ctx, n)?;
            Function::PiecewiseLinear(PiecewiseLinear::new(x, y))
        }
        "MultiplierFunction" => {
            if depth >= MAX_NESTING {
                return Err(ctx.invalid(
                    n,
                    "function",
                    "",
                    "multiplier functions nested too deeply",
                ));
            }
            let Some(inner) = find_function(n) else {
                return Err(ctx.missing(n, "function"));
            };
            Function::Multiplier(Multiplier {
                inner: Box::new(parse_depth(ctx, inner, depth + 1)?),
                scale: ctx.f64_or(n, "scale", 1.0)?,
            })
        }
        _ => {
            return Err(crate::error::ModelError::Unsupported {
                at: ctx.loc(n),
                element: n.tag_name().name().to_string(),
                name: super::xml::name_of(n).to_string(),
            })
        }
    })
}

/// Knots `x`, `y`: same length, at least two, finite, `x` strictly increasing.
fn knots(ctx: &Ctx, n: Node) -> Result<(Vec<f64>, Vec<f64>)> {
    let x = ctx.numbers(n, "x")?.ok_or_else(|| ctx.missing(n, "x"))?;
    let y = ctx.numbers(n, "y")?.ok_or_else(|| ctx.missing(n, "y"))?;
    if x.len() != y.len() || x.len() < 2 {
        return Err(ctx.invalid(
            n,
            "x",
            &format!("{} x and {} y values", x.len(), y.len()),
            "need equal counts, at least two",
        ));
    }
    if x.iter().chain(&y).any(|v| !v.is_finite()) {
        return Err(ctx.invalid(n, "x", "", "knots must be finite"));
    }
    if x.windows(2).any(|w| w[1] <= w[0]) {
        return Err(ctx.invalid(n, "x", "", "must be strictly increasing"));
    }
    Ok((x, y))
}
