//! Helpers for reading OpenSim XML properties with located errors.

use crate::error::{Location, ModelError, Result};
use crate::math::Vec3;
use roxmltree::{Document, Node};

/// The document being read, its file name and the reader's options.
pub(crate) struct Ctx<'a, 'input> {
    /// File name for messages.
    pub file: &'a str,
    /// The document.
    pub doc: &'a Document<'input>,
    /// Skip unsupported elements instead of failing.
    pub skip: bool,
    /// Elements skipped so far.
    pub skipped: Vec<crate::model::SkippedElement>,
}

impl<'a, 'input> Ctx<'a, 'input> {
    /// Location of a node.
    pub fn loc(&self, n: Node) -> Location {
        let pos = self.doc.text_pos_at(n.range().start);
        Location {
            file: self.file.into(),
            line: pos.row,
        }
    }

    /// Report an unsupported element: an error, or a record if skipping.
    pub fn unsupported(&mut self, n: Node) -> Result<()> {
        let at = self.loc(n);
        let element = n.tag_name().name().to_string();
        let name = name_of(n).to_string();
        if self.skip {
            self.skipped.push(crate::model::SkippedElement {
                element,
                name,
                line: at.line,
            });
            Ok(())
        } else {
            Err(ModelError::Unsupported { at, element, name })
        }
    }

    /// Error: a required property is missing.
    pub fn missing(&self, n: Node, property: &str) -> ModelError {
        ModelError::Missing {
            at: self.loc(n),
            element: n.tag_name().name().to_string(),
            name: name_of(n).to_string(),
            property: property.to_string(),
        }
    }

    /// Error: a property value is unusable.
    pub fn invalid(&self, n: Node, property: &str, value: &str, reason: &str) -> ModelError {
        // Point at the property itself when it is there.
        let at = self.loc(child(n, property).unwrap_or(n));
        ModelError::Invalid(Box::new(crate::error::InvalidValue {
            at,
            element: n.tag_name().name().to_string(),
            name: name_of(n).to_string(),
            property: property.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        }))
    }

    /// Error: a reference names nothing.
    pub fn not_found(&self, n: Node, what: &'static str, target: &str) -> ModelError {
        ModelError::NotFound {
            at: self.loc(n),
            element: n.tag_name().name().to_string(),
            name: name_of(n).to_string(),
            what,
            target: target.to_string(),
        }
    }

    /// Numbers of a property (whitespace separated), `None` if absent.
    pub fn numbers(&self, n: Node, tag: &str) -> Result<Option<Vec<f64>>> {
        let Some(c) = child(n, tag) else {
            return Ok(None);
        };
        let text = c.text().unwrap_or("");
        let mut out = Vec::new();
        for tok in text.split_whitespace() {
            let v = parse_number(tok)
                .ok_or_else(|| self.invalid(n, tag, text.trim(), "not a number"))?;
            out.push(v);
        }
        Ok(Some(out))
    }

    /// A finite scalar property, with a default when absent.
    pub fn f64_or(&self, n: Node, tag: &str, default: f64) -> Result<f64> {
        match self.numbers(n, tag)? {
            None => Ok(default),
            Some(v) if v.len() == 1 && v[0].is_finite() => Ok(v[0]),
            Some(v) if v.len() == 1 => Err(self.invalid(n, tag, &fmt_list(&v), "must be finite")),
            Some(v) => Err(self.invalid(n, tag, &fmt_list(&v), "expected one number")),
        }
    }

    /// A scalar property that may be infinite (control bounds), with a default.
    pub fn f64_inf_or(&self, n: Node, tag: &str, default: f64) -> Result<f64> {
        match self.numbers(n, tag)? {
            None => Ok(default),
            Some(v) if v.len() == 1 && !v[0].is_nan() => Ok(v[0]),
            Some(v) => Err(self.invalid(n, tag, &fmt_list(&v), "expected one number")),
        }
    }

    /// A required finite scalar.
    pub fn f64_req(&self, n: Node, tag: &str) -> Result<f64> {
        if child(n, tag).is_none() {
            return Err(self.missing(n, tag));
        }
        self.f64_or(n, tag, 0.0)
    }

    /// A finite non-negative scalar with a default.
    pub fn nonneg_or(&self, n: Node, tag: &str, default: f64) -> Result<f64> {
        let v = self.f64_or(n, tag, default)?;
        if v < 0.0 {
            return Err(self.invalid(n, tag, &v.to_string(), "must not be negative"));
        }
        Ok(v)
    }

    /// A finite strictly positive scalar with a default.
    pub fn positive_or(&self, n: Node, tag: &str, default: f64) -> Result<f64> {
        let v = self.f64_or(n, tag, default)?;
        if v <= 0.0 {
            return Err(self.invalid(n, tag, &v.to_string(), "must be positive"));
        }
        Ok(v)
    }

    /// `k` finite numbers, with a default when absent.
    pub fn fixed_or<const K: usize>(
        &self,
        n: Node,
        tag: &str,
        default: [f64; K],
    ) -> Result<[f64; K]> {
        match self.numbers(n, tag)? {
            None => Ok(default),
            Some(v) => {
                if v.len() != K || v.iter().any(|x| !x.is_finite()) {
                    return Err(self.invalid(
                        n,
                        tag,
                        &fmt_list(&v),
                        &format!("expected {K} finite numbers"),
                    ));
                }
                let mut a = [0.0; K];
                a.copy_from_slice(&v);
                Ok(a)
            }
        }
    }

    /// A 3-vector with a default.
    pub fn vec3_or(&self, n: Node, tag: &str, default: [f64; 3]) -> Result<Vec3<f64>> {
        Ok(Vec3::from_array(self.fixed_or(n, tag, default)?))
    }

    /// A boolean property with a default.
    pub fn bool_or(&self, n: Node, tag: &str, default: bool) -> Result<bool> {
        let Some(c) = child(n, tag) else {
            return Ok(default);
        };
        match c.text().unwrap_or("").trim() {
            "true" | "1" => Ok(true),
            "false" | "0" => Ok(false),
            other => Err(self.invalid(n, tag, other, "expected true or false")),
        }
    }

    /// A required non-empty string property (trimmed).
    pub fn str_req(&self, n: Node<'a, 'input>, tag: &str) -> Result<&'a str> {
        match text_of(n, tag) {
            Some(s) if !s.is_empty() => Ok(s),
            _ => Err(self.missing(n, tag)),
        }
    }
}

/// The `name` attribute, or "".
pub(crate) fn name_of<'a>(n: Node<'a, '_>) -> &'a str {
    n.attribute("name").unwrap_or("")
}

/// First child element with the tag.
pub(crate) fn child<'a, 'input>(n: Node<'a, 'input>, tag: &str) -> Option<Node<'a, 'input>> {
    n.children()
        .find(|c| c.is_element() && c.tag_name().name() == tag)
}

/// Trimmed text of a child element.
pub(crate) fn text_of<'a>(n: Node<'a, '_>, tag: &str) -> Option<&'a str> {
    child(n, tag).map(|c| c.text().unwrap_or("").trim())
}

/// Element children.
pub(crate) fn elements<'a, 'input>(n: Node<'a, 'input>) -> impl Iterator<Item = Node<'a, 'input>> {
    n.children().filter(|c| c.is_element())
}

/// Objects of a set (`<XSet><objects>...</objects></XSet>`).
pub(crate) fn set_objects<'a, 'input>(n: Node<'a, 'input>) -> Vec<Node<'a, 'input>> {
    child(n, "objects")
        .map(|o| elements(o).collect())
        .unwrap_or_default()
}

/// OpenSim numbers: also `inf`, `-Inf`, `NaN` spellings.
fn parse_number(tok: &str) -> Option<f64> {
    match tok.to_ascii_lowercase().as_str() {
        "inf" | "+inf" | "infinity" => Some(f64::INFINITY),
        "-inf" | "-infinity" => Some(f64::NEG_INFINITY),
        "nan" => Some(f64::NAN),
        _ => tok.parse().ok(),
    }
}

fn fmt_list(v: &[f64]) -> String {
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}
