//! The local phase of the Bayesian optimiser: a trust region around the incumbent.
//!
//! After the global phase, each proposal is sought in a box of side `length` centred on
//! the best point so far, with a Gaussian process fitted only to the observations near
//! that box (in coordinates rescaled so the neighbourhood is the unit cube, so the length-
//! scale bounds keep their meaning at any box size). The box doubles after `success_tolerance`
//! consecutive batches that improved the best value, and halves after `failure_tolerance`
//! batches that did not (as in TuRBO, Eriksson et al. 2019). A box that fails again at its
//! smallest side has collapsed: the optimiser then returns to the global phase until the
//! best value improves, and starts a fresh box there. A stationary GP fitted to the
//! whole cube is dominated by the largest losses far from the optimum; fitted to the
//! neighbourhood it sees the local bowl, which is where the last digits are won.

use serde::{Deserialize, Serialize};

/// Settings of the trust-region phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrustRegionSettings {
    /// Evaluations (initial design included) before the local phase starts; the local
    /// phase never starts when this is at least the budget.
    pub after: usize,
    /// Initial side of the box, as a fraction of the unit cube.
    pub initial_length: f64,
    /// Smallest side: the box stops shrinking there.
    pub min_length: f64,
    /// Largest side.
    pub max_length: f64,
    /// Consecutive improving batches before the box doubles.
    pub success_tolerance: usize,
    /// Consecutive non-improving batches before the box halves.
    pub failure_tolerance: usize,
    /// The local GP is fitted to the observations within `fit_factor × length` (max-norm)
    /// of the incumbent ...
    pub fit_factor: f64,
    /// ... and to at least this many nearest observations ...
    pub min_fit_points: usize,
    /// ... and at most this many (the nearest), which bounds the cost of each fit.
    pub max_fit_points: usize,
}

impl Default for TrustRegionSettings {
    fn default() -> Self {
        Self {
            after: 30,
            initial_length: 0.2,
            min_length: 1e-4,
            max_length: 0.4,
            success_tolerance: 2,
            failure_tolerance: 2,
            fit_factor: 2.0,
            min_fit_points: 20,
            max_fit_points: 100,
        }
    }
}

/// Whether `new` improves on `old` by enough to count (0.1 % of its size): what makes a
/// trust-region batch a success, and what ends the global phase after a collapse.
pub fn improves(new: f64, old: f64) -> bool {
    new < old - 1e-3 * old.abs()
}

/// The state of the trust region between batches.
#[derive(Debug, Clone, PartialEq)]
pub struct TrustRegion {
    /// Current side.
    pub length: f64,
    best: f64,
    successes: usize,
    failures: usize,
    collapsed: bool,
}

impl TrustRegion {
    /// A fresh region with the best value so far `best`.
    pub fn new(settings: &TrustRegionSettings, best: f64) -> Self {
        Self {
            length: settings.initial_length,
            best,
            successes: 0,
            failures: 0,
            collapsed: false,
        }
    }

    /// Updates the side after a batch whose best value so far is `best`.
    pub fn update(&mut self, settings: &TrustRegionSettings, best: f64) {
        if improves(best, self.best) {
            self.successes += 1;
            self.failures = 0;
        } else {
            self.failures += 1;
            self.successes = 0;
        }
        self.best = self.best.min(best);
        if self.successes >= settings.success_tolerance.max(1) {
            self.length = (2.0 * self.length).min(settings.max_length);
            self.successes = 0;
        }
        if self.failures >= settings.failure_tolerance.max(1) {
            if self.length <= settings.min_length {
                self.collapsed = true;
            }
            self.length = (0.5 * self.length).max(settings.min_length);
            self.failures = 0;
        }
    }

    /// Whether the box failed again at its smallest side: the neighbourhood of this
    /// incumbent is exhausted, and more proposals inside it would repeat one point.
    pub fn collapsed(&self) -> bool {
        self.collapsed
    }

    /// The box of side `factor × length` centred on `centre`, clipped to the unit cube.
    pub fn bounds(&self, centre: &[f64], factor: f64) -> (Vec<f64>, Vec<f64>) {
        let h = 0.5 * factor * self.length;
        (
            centre.iter().map(|c| (c - h).max(0.0)).collect(),
            centre.iter().map(|c| (c + h).min(1.0)).collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shrinks_on_failure_and_grows_on_success() {
        let s = TrustRegionSettings::default();
        let mut t = TrustRegion::new(&s, 1.0);
        t.update(&s, 1.0);
        t.update(&s, 1.0);
        assert!((t.length - 0.1).abs() < 1e-12);
        t.update(&s, 0.5);
        t.update(&s, 0.2);
        assert!((t.length - 0.2).abs() < 1e-12);
        let (lo, hi) = t.bounds(&[0.05, 0.5], 1.0);
        assert_eq!(lo, vec![0.0, 0.4]);
        assert!((hi[0] - 0.15).abs() < 1e-12 && (hi[1] - 0.6).abs() < 1e-12);
        assert!(!t.collapsed());
    }

    #[test]
    fn collapses_after_failing_at_the_smallest_side() {
        let s = TrustRegionSettings {
            initial_length: 0.2,
            min_length: 0.05,
            ..Default::default()
        };
        let mut t = TrustRegion::new(&s, 1.0);
        for _ in 0..4 {
            t.update(&s, 1.0);
        }
        assert!((t.length - 0.05).abs() < 1e-12 && !t.collapsed());
        t.update(&s, 1.0);
        t.update(&s, 1.0);
        assert!(t.collapsed());
    }
}
