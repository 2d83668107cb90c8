//! Splitting an expression into tokens, as Lepton does once OpenSim has removed the
//! whitespace.

use super::error::ExpressionError;

/// A character of the expression with its 1-based position in the text as written.
pub(crate) type Located = (char, usize);

/// What a token is.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Kind {
    /// A number.
    Number(f64),
    /// A name not followed by `(`: a variable or a subexpression.
    Name(String),
    /// A name followed by `(` (the parenthesis is part of the token).
    Function(String),
    /// `(`.
    Open,
    /// `)`.
    Close,
    /// `,`.
    Comma,
    /// One of `+ - * / ^`.
    Operator(char),
}

/// A token and the position of its first character.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Token {
    /// What it is.
    pub kind: Kind,
    /// 1-based position in the text as written.
    pub position: usize,
}

/// The binary operators (and `-` for negation).
pub(crate) const OPERATORS: &str = "+-*/^";

/// Whitespace as C's `isspace` knows it (OpenSim removes it before parsing).
pub(crate) fn is_space(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\n' | '\x0B' | '\x0C' | '\r')
}

/// Characters that end a name.
fn ends_name(c: char) -> bool {
    OPERATORS.contains(c) || matches!(c, ',' | ')' | '(')
}

/// Tokens of `text`, which holds no whitespace; `end` is the position one past its last
/// character (for messages about a missing token).
pub(crate) fn tokenize(text: &[Located]) -> Result<Vec<Token>, ExpressionError> {
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(&(c, position)) = text.get(i) {
        let (kind, len) = match c {
            '(' => (Kind::Open, 1),
            ')' => (Kind::Close, 1),
            ',' => (Kind::Comma, 1),
            _ if OPERATORS.contains(c) => (Kind::Operator(c), 1),
            _ if c == '.' || c.is_ascii_digit() => number(&text[i..])?,
            _ => name(&text[i..]),
        };
        out.push(Token { kind, position });
        i += len;
    }
    Ok(out)
}

/// A number: digits with at most one `.`, then at most one exponent `e` or `E` with an
/// optional sign (Lepton's rule for where a number ends); it must then read as a number.
fn number(text: &[Located]) -> Result<(Kind, usize), ExpressionError> {
    let mut seen_point = false;
    let mut seen_exp = false;
    let mut len = 0;
    while let Some(&(c, _)) = text.get(len) {
        if c.is_ascii_digit() {
            len += 1;
        } else if c == '.' && !seen_point {
            seen_point = true;
            len += 1;
        } else if (c == 'e' || c == 'E') && !seen_exp {
            seen_exp = true;
            len += 1;
            if matches!(text.get(len), Some(&('+' | '-', _))) {
                len += 1;
            }
        } else {
            break;
        }
    }
    let s: String = text[..len].iter().map(|&(c, _)| c).collect();
    // Lepton stops reading at the first character that does not fit and keeps the rest
    // silently ("1e" is 0, "1e5.3" is 1e5); upright rejects such numbers.
    let valid = s.chars().any(|c| c.is_ascii_digit())
        && s.split(['e', 'E'])
            .nth(1)
            .is_none_or(|exp| exp.chars().any(|c| c.is_ascii_digit()) && !exp.contains('.'));
    match s.parse::<f64>() {
        Ok(v) if valid => Ok((Kind::Number(v), len)),
        _ => Err(ExpressionError::at(
            text[0].1,
            format!(
                "malformed number '{s}': a number is digits with an optional decimal point \
                 and an optional exponent (such as 12, 0.5, .5, 3e-2, 1.5E+3)"
            ),
        )),
    }
}

/// A name, up to an operator, comma or parenthesis; a `(` right after it makes it a
/// function.
fn name(text: &[Located]) -> (Kind, usize) {
    let len = text
        .iter()
        .position(|&(c, _)| ends_name(c))
        .unwrap_or(text.len());
    let s: String = text[..len].iter().map(|&(c, _)| c).collect();
    match text.get(len) {
        Some(&('(', _)) => (Kind::Function(s), len + 1),
        _ => (Kind::Name(s), len),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn located(s: &str) -> Vec<Located> {
        s.chars().zip(1..).collect()
    }

    fn kinds(s: &str) -> Vec<Kind> {
        tokenize(&located(s))
            .map(|t| t.into_iter().map(|t| t.kind).collect())
            .unwrap_or_default()
    }

    #[test]
    fn numbers_names_functions() {
        assert_eq!(
            kinds("1.5e-3*exp(q)"),
            vec![
                Kind::Number(1.5e-3),
                Kind::Operator('*'),
                Kind::Function("exp".into()),
                Kind::Name("q".into()),
                Kind::Close
            ]
        );
        assert_eq!(kinds(".5"), vec![Kind::Number(0.5)]);
        assert_eq!(kinds("3."), vec![Kind::Number(3.0)]);
        assert_eq!(kinds("3.e2"), vec![Kind::Number(300.0)]);
        assert_eq!(kinds("2E+1"), vec![Kind::Number(20.0)]);
        // A number ends where Lepton ends it: "2q" is a number then a name.
        assert_eq!(kinds("2q"), vec![Kind::Number(2.0), Kind::Name("q".into())]);
    }

    #[test]
    fn malformed_numbers() {
        for s in ["1e", "1e+", ".", "1e5.3", ".e1"] {
            let e = tokenize(&located(s)).unwrap_err();
            assert_eq!(e.position, 1, "{s}");
            assert!(e.message.contains("malformed number"), "{s}: {e}");
        }
    }
}
