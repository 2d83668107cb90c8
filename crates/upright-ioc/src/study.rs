//! The study file of the general case (`studies/ioc_general.toml`): what a person edits,
//! checked, and turned into the settings of the bilevel run.
//!
//! Every table rejects unknown keys, so a misspelt setting is an error rather than a
//! silently ignored line. The file format itself (TOML) is read by the caller.

use crate::acquisition::Acquisition;
use crate::bilevel::{BilevelSettings, Surrogate};
use crate::ga::GaSettings;
use crate::general::LowerStart;
use crate::optimizer::{OptimizerKind, OptimizerSettings};
use crate::pso::PsoSettings;
use crate::trust_region::TrustRegionSettings;
use crate::BayesSettings;
use serde::{Deserialize, Serialize};

/// A general-case study: ground truth, lower level, upper level and optimiser settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneralStudy {
    /// The weights that generate the ground truth.
    pub truth: Truth,
    /// The lower level (the optimal control problem of eq. 5.4).
    #[serde(default)]
    pub lower: Lower,
    /// The upper level (the search over the weights).
    pub upper: Upper,
    /// Bayesian-optimiser settings.
    #[serde(default)]
    pub bayes: BayesStudy,
    /// Particle-swarm settings.
    #[serde(default)]
    pub pso: PsoSettings,
    /// Genetic-algorithm settings.
    #[serde(default)]
    pub ga: GaSettings,
}

/// The ground truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Truth {
    /// Weights `(w1, w2, w3, w4)` of eq. 5.4 (non-negative, summing to 1).
    pub weights: Vec<f64>,
}

/// The lower level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Lower {
    /// Hermite-Simpson intervals (for the ground truth and for every prediction).
    pub intervals: usize,
    /// Where each solve starts: `data`, `nearest` or `cold`.
    pub start: LowerStart,
}

impl Default for Lower {
    fn default() -> Self {
        Self {
            intervals: 50,
            start: LowerStart::Nearest,
        }
    }
}

/// The upper level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Upper {
    /// `bayes`, `pso` or `ga`.
    #[serde(default)]
    pub optimizer: OptimizerKind,
    /// Lower-level solves per seed for the Bayesian optimiser (PSO and GA use their
    /// reference budgets, particles × iterations and population × generations).
    pub budget: usize,
    /// Solves per batch, run in parallel.
    #[serde(default = "default_batch")]
    pub batch: usize,
    /// Seeds of the six-seed run (one run per seed).
    pub seeds: Vec<u64>,
    /// Loss recorded for a failed lower-level solve.
    #[serde(default = "default_failure_loss")]
    pub failure_loss: f64,
    /// What the Gaussian process models: `square` (default), `identity` or `log`.
    #[serde(default)]
    pub surrogate: Surrogate,
}

fn default_batch() -> usize {
    2
}

fn default_failure_loss() -> f64 {
    10.0
}

/// The acquisition function by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AcquisitionName {
    /// Expected improvement.
    ExpectedImprovement,
    /// MATLAB's expected-improvement-plus (uses `exploration_ratio`).
    #[default]
    ExpectedImprovementPlus,
    /// Lower confidence bound (uses `kappa`).
    LowerConfidenceBound,
}

/// Bayesian-optimiser settings as written in the study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BayesStudy {
    /// Points of the initial Latin-hypercube design.
    pub initial_points: usize,
    /// `expected-improvement`, `expected-improvement-plus` or `lower-confidence-bound`.
    pub acquisition: AcquisitionName,
    /// Exploration ratio of expected-improvement-plus (MATLAB's default 0.5).
    pub exploration_ratio: f64,
    /// κ of the lower confidence bound.
    pub kappa: f64,
    /// Starts of the marginal-likelihood maximisation.
    pub hyper_restarts: usize,
    /// Random candidates scored per acquisition maximisation.
    pub candidates: usize,
    /// Local refinements of the acquisition.
    pub local_starts: usize,
    /// Whether the local trust-region phase runs.
    pub trust_region: bool,
    /// Settings of the trust-region phase.
    pub local: TrustRegionSettings,
}

impl Default for BayesStudy {
    fn default() -> Self {
        let b = BayesSettings::default();
        Self {
            initial_points: b.initial_points,
            acquisition: AcquisitionName::default(),
            exploration_ratio: 0.5,
            kappa: 2.0,
            hyper_restarts: b.hyper_restarts,
            candidates: b.candidates,
            local_starts: b.local_starts,
            trust_region: true,
            local: b.trust_region.unwrap_or_default(),
        }
    }
}

impl BayesStudy {
    /// The optimiser settings (seed 0; the run sets the seed).
    pub fn settings(&self) -> BayesSettings {
        BayesSettings {
            initial_points: self.initial_points,
            acquisition: match self.acquisition {
                AcquisitionName::ExpectedImprovement => Acquisition::ExpectedImprovement,
                AcquisitionName::ExpectedImprovementPlus => Acquisition::ExpectedImprovementPlus {
                    exploration_ratio: self.exploration_ratio,
                },
                AcquisitionName::LowerConfidenceBound => {
                    Acquisition::LowerConfidenceBound { kappa: self.kappa }
                }
            },
            hyper_restarts: self.hyper_restarts,
            candidates: self.candidates,
            local_starts: self.local_starts,
            seed: 0,
            trust_region: self.trust_region.then(|| self.local.clone()),
        }
    }
}

/// Checks `truth.weights`: `expected` values (what `problem` has), finite, >= 0, summing
/// to 1.
pub fn check_simplex_weights(w: &[f64], expected: usize, problem: &str) -> Result<(), String> {
    if w.len() != expected {
        return Err(format!(
            "truth.weights: {} values given, {problem} has {expected} weights",
            w.len()
        ));
    }
    if w.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
        return Err(format!("truth.weights: {w:?} must be finite and >= 0"));
    }
    let sum: f64 = w.iter().sum();
    if (sum - 1.0).abs() > 1e-9 {
        return Err(format!("truth.weights: {w:?} sum to {sum}, not 1"));
    }
    Ok(())
}

impl GeneralStudy {
    /// Checks the values, naming the first key out of range.
    pub fn validate(&self) -> Result<(), String> {
        check_simplex_weights(&self.truth.weights, 4, "eq. 5.4")?;
        if self.lower.intervals < 2 {
            return Err(format!(
                "lower.intervals: {} (at least 2)",
                self.lower.intervals
            ));
        }
        self.upper_level().validate()
    }

    /// The tables of the upper level.
    pub fn upper_level(&self) -> UpperLevel<'_> {
        UpperLevel {
            upper: &self.upper,
            bayes: &self.bayes,
            pso: &self.pso,
            ga: &self.ga,
        }
    }

    /// The truth weights as an array (call [`GeneralStudy::validate`] first).
    pub fn truth_weights(&self) -> [f64; 4] {
        let mut t = [0.0; 4];
        for (a, b) in t.iter_mut().zip(&self.truth.weights) {
            *a = *b;
        }
        t
    }
}

/// The upper-level tables every inverse-optimal-control study file shares (`[upper]`,
/// `[bayes]`, `[pso]`, `[ga]`): checked and turned into run settings in one place.
#[derive(Debug, Clone, Copy)]
pub struct UpperLevel<'a> {
    /// `[upper]`.
    pub upper: &'a Upper,
    /// `[bayes]`.
    pub bayes: &'a BayesStudy,
    /// `[pso]`.
    pub pso: &'a PsoSettings,
    /// `[ga]`.
    pub ga: &'a GaSettings,
}

impl UpperLevel<'_> {
    /// Checks the values, naming the first key out of range.
    pub fn validate(&self) -> Result<(), String> {
        if self.upper.budget == 0 {
            return Err("upper.budget: 0 (at least 1)".into());
        }
        if self.upper.batch == 0 {
            return Err("upper.batch: 0 (at least 1)".into());
        }
        if self.upper.seeds.is_empty() {
            return Err("upper.seeds: empty (give at least one seed)".into());
        }
        if !self.upper.failure_loss.is_finite() {
            return Err("upper.failure_loss: must be finite".into());
        }
        if self.bayes.initial_points < 2 {
            return Err(format!(
                "bayes.initial_points: {} (at least 2)",
                self.bayes.initial_points
            ));
        }
        if self.bayes.exploration_ratio < 0.0 || !self.bayes.exploration_ratio.is_finite() {
            return Err("bayes.exploration_ratio: must be finite and >= 0".into());
        }
        let l = &self.bayes.local;
        if !(l.min_length > 0.0
            && l.min_length <= l.initial_length
            && l.initial_length <= l.max_length)
        {
            return Err(format!(
                "bayes.local: need 0 < min_length <= initial_length <= max_length, got {} / {} / {}",
                l.min_length, l.initial_length, l.max_length
            ));
        }
        if self.pso.particles == 0 || self.pso.iterations == 0 {
            return Err("pso.particles and pso.iterations: at least 1".into());
        }
        if self.ga.population < 2 || self.ga.generations == 0 {
            return Err("ga.population (at least 2) and ga.generations (at least 1)".into());
        }
        Ok(())
    }

    /// The optimiser settings with `kind` overriding the study's choice when given.
    pub fn optimizer(&self, kind: Option<OptimizerKind>) -> OptimizerSettings {
        OptimizerSettings {
            kind: kind.unwrap_or(self.upper.optimizer),
            bayes: self.bayes.settings(),
            pso: self.pso.clone(),
            ga: self.ga.clone(),
        }
    }

    /// The settings of one run with `seed`; `budget` overrides the study's (and the
    /// PSO / GA reference budgets) when given.
    pub fn run_settings(
        &self,
        seed: u64,
        kind: Option<OptimizerKind>,
        budget: Option<usize>,
    ) -> BilevelSettings {
        let optimizer = self.optimizer(kind);
        let budget = budget
            .or(optimizer.reference_budget())
            .unwrap_or(self.upper.budget);
        BilevelSettings {
            optimizer,
            seed,
            budget,
            batch: self.upper.batch,
            failure_loss: self.upper.failure_loss,
            surrogate: self.upper.surrogate,
            progress: false,
            label: String::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study() -> GeneralStudy {
        GeneralStudy {
            truth: Truth {
                weights: vec![0.1, 0.2, 0.3, 0.4],
            },
            lower: Lower::default(),
            upper: Upper {
                optimizer: OptimizerKind::Bayes,
                budget: 100,
                batch: 2,
                seeds: vec![1, 2],
                failure_loss: 10.0,
                surrogate: Surrogate::Square,
            },
            bayes: BayesStudy::default(),
            pso: PsoSettings::default(),
            ga: GaSettings::default(),
        }
    }

    #[test]
    fn budgets_follow_the_optimizer_and_the_override() {
        let s = study();
        assert!(s.validate().is_ok());
        assert_eq!(s.upper_level().run_settings(1, None, None).budget, 100);
        assert_eq!(
            s.upper_level()
                .run_settings(1, Some(OptimizerKind::Pso), None)
                .budget,
            4000
        );
        assert_eq!(
            s.upper_level()
                .run_settings(1, Some(OptimizerKind::Ga), None)
                .budget,
            5600
        );
        assert_eq!(
            s.upper_level()
                .run_settings(1, Some(OptimizerKind::Ga), Some(7))
                .budget,
            7
        );
        let r = s.upper_level().run_settings(5, None, None);
        assert_eq!(r.seed, 5);
        assert_eq!(
            r.optimizer.bayes.acquisition,
            Acquisition::ExpectedImprovementPlus {
                exploration_ratio: 0.5
            }
        );
    }

    #[test]
    fn out_of_range_values_are_named() {
        let mut s = study();
        s.truth.weights = vec![0.5, 0.5, 0.5, -0.5];
        assert!(s.validate().unwrap_err().contains("truth.weights"));
        let mut s = study();
        s.upper.seeds.clear();
        assert!(s.validate().unwrap_err().contains("upper.seeds"));
        let mut s = study();
        s.bayes.local.min_length = 0.0;
        assert!(s.validate().unwrap_err().contains("bayes.local"));
    }
}
