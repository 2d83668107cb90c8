//! Numbers in text files: the shortest text that reads back to the same `f64`.

/// `x` as text that parses back to exactly `x`: plain decimals for magnitudes in
/// `[1e-4, 1e15)`, scientific notation otherwise; `nan`, `inf` and `-inf` as OpenSim
/// writes them.
pub(crate) fn format(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else if x == 0.0 {
        "0".into()
    } else if (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Parse a number as OpenSim writes it (also `NaN`, `Inf`, `-Infinity` in any case).
pub(crate) fn parse(text: &str) -> Option<f64> {
    text.trim().parse::<f64>().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_exactly() {
        for &x in &[
            0.0,
            1.0,
            -1.5,
            0.1,
            1.0 / 3.0,
            std::f64::consts::PI,
            1e-300,
            -2.5e-7,
            6.02214076e23,
            123456789012345.6,
            1e15,
            9.99e-5,
            f64::MIN_POSITIVE,
            f64::MAX,
        ] {
            let s = format(x);
            assert_eq!(parse(&s), Some(x), "{x} -> {s}");
        }
        assert_eq!(format(0.25), "0.25");
        assert_eq!(format(1e-20), "1e-20");
    }

    #[test]
    fn non_finite() {
        assert_eq!(format(f64::NAN), "nan");
        assert_eq!(format(f64::NEG_INFINITY), "-inf");
        assert!(parse("nan").is_some_and(f64::is_nan));
        assert!(parse("NaN").is_some_and(f64::is_nan));
        assert_eq!(parse("-Inf"), Some(f64::NEG_INFINITY));
        assert_eq!(parse("x1"), None);
    }
}
