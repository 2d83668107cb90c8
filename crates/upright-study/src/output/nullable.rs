//! Serde helpers writing a non-finite `f64` as JSON `null` and reading `null` back as NaN
//! (JSON has no NaN or infinity).

use serde::{Deserialize, Deserializer, Serializer};
use std::collections::BTreeMap;

/// Serialise `x`, or `null` if it is not finite.
pub(crate) fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    if x.is_finite() {
        s.serialize_f64(*x)
    } else {
        s.serialize_none()
    }
}

/// Deserialise a number, or NaN from `null`.
pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// The same for the values of a map.
pub(crate) mod map {
    use super::*;

    /// Serialise the map with non-finite values as `null`.
    pub(crate) fn serialize<S: Serializer>(
        m: &BTreeMap<String, f64>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        s.collect_map(m.iter().map(|(k, v)| (k, v.is_finite().then_some(*v))))
    }

    /// Deserialise the map, `null` values as NaN.
    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<BTreeMap<String, f64>, D::Error> {
        let m = BTreeMap::<String, Option<f64>>::deserialize(d)?;
        Ok(m.into_iter()
            .map(|(k, v)| (k, v.unwrap_or(f64::NAN)))
            .collect())
    }
}

/// The same for an optional number: `None` and non-finite values are both `null`.
pub(crate) mod option {
    use super::*;

    /// Serialise `Some(finite)` as a number, anything else as `null`.
    pub(crate) fn serialize<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match x {
            Some(v) if v.is_finite() => s.serialize_f64(*v),
            _ => s.serialize_none(),
        }
    }

    /// Deserialise a number or `null` (`None`).
    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        Option::<f64>::deserialize(d)
    }
}
