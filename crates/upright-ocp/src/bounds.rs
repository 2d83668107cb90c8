//! Closed intervals used for every bound of a problem.

use serde::{Deserialize, Serialize};

/// A closed interval `[lower, upper]`; either end may be infinite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    /// Lower end (may be `-inf`).
    pub lower: f64,
    /// Upper end (may be `+inf`).
    pub upper: f64,
}

impl Bounds {
    /// `[lower, upper]`.
    pub const fn new(lower: f64, upper: f64) -> Self {
        Self { lower, upper }
    }

    /// No bound: `(-inf, +inf)`.
    pub const fn free() -> Self {
        Self::new(f64::NEG_INFINITY, f64::INFINITY)
    }

    /// The single value `v`: `[v, v]`.
    pub const fn fixed(v: f64) -> Self {
        Self::new(v, v)
    }

    /// `[-m, m]`.
    pub const fn symmetric(m: f64) -> Self {
        Self::new(-m, m)
    }

    /// True when both ends are equal (and finite).
    pub fn is_fixed(&self) -> bool {
        self.lower == self.upper && self.lower.is_finite()
    }

    /// The intersection with `other`.
    pub fn intersect(&self, other: &Bounds) -> Bounds {
        Bounds::new(self.lower.max(other.lower), self.upper.min(other.upper))
    }

    /// Whether the interval is usable: no NaN and `lower <= upper`.
    pub fn is_valid(&self) -> bool {
        !self.lower.is_nan() && !self.upper.is_nan() && self.lower <= self.upper
    }

    /// How far `v` lies outside the interval (0 inside).
    pub fn violation(&self, v: f64) -> f64 {
        if v < self.lower {
            self.lower - v
        } else if v > self.upper {
            v - self.upper
        } else {
            0.0
        }
    }

    /// The point of the interval nearest to `v`.
    pub fn clamp(&self, v: f64) -> f64 {
        v.max(self.lower).min(self.upper)
    }
}

impl Default for Bounds {
    fn default() -> Self {
        Self::free()
    }
}

impl std::fmt::Display for Bounds {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{}, {}]", self.lower, self.upper)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn violation_and_clamp() {
        let b = Bounds::new(-1.0, 2.0);
        assert_eq!(b.violation(3.5), 1.5);
        assert_eq!(b.violation(-4.0), 3.0);
        assert_eq!(b.violation(0.0), 0.0);
        assert_eq!(b.clamp(7.0), 2.0);
        assert!(!Bounds::new(1.0, 0.0).is_valid());
        assert!(!Bounds::new(f64::NAN, 0.0).is_valid());
        assert!(Bounds::fixed(3.0).is_fixed());
        assert!(!Bounds::free().is_fixed());
    }
}
