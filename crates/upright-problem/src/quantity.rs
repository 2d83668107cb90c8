//! Quantities as people write them: a number in SI units, or a string such as `"35deg"`.

use serde::Deserialize;

/// A number (radians or metres), or a string `"<number>deg"` or `"<number>"`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Quantity {
    /// SI value.
    Number(f64),
    /// Text, e.g. `"35deg"`.
    Text(String),
}

impl Quantity {
    /// The value in SI units (radians for `deg`), or a message naming what is wrong.
    pub fn si(&self, key: &str) -> Result<f64, String> {
        let v = match self {
            Quantity::Number(v) => *v,
            Quantity::Text(t) => {
                let t = t.trim();
                let (num, scale) = match t.strip_suffix("deg") {
                    Some(n) => (n.trim(), std::f64::consts::PI / 180.0),
                    None => (t, 1.0),
                };
                num.parse::<f64>().map_err(|_| {
                    format!("`{key}` = \"{t}\": expected a number (radians or metres) or a number followed by deg")
                })? * scale
            }
        };
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("`{key}` must be finite"))
        }
    }
}
