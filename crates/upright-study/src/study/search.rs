//! The `[search]` section: how many starts a prediction solves from and which first
//! guesses they use; the lowest converged optimum is kept.
//!
//! Strategies, by name:
//! - `via`: the study's first guess (through its via postures, or its `first_guess.file`).
//! - `interpolation`: straight from the start posture to the end posture (no via posture).
//! - `perturbation`: the `via` guess with every rotational coordinate moved by a smooth
//!   bump `a·r·sin(π t/T)` (`r` uniform in [-1, 1] per start and coordinate from a
//!   seeded generator, `a` = `perturbation`), which leaves the ends in place.
//! - `template`: through a seat-off posture built from published sit-to-stand
//!   kinematics (`data/normative/sts_template.toml`) instead of the study's via
//!   postures; sit-to-stand models only (see `crate::prepare`'s template module).
//!
//! With `coarse_first = true` every start is first solved on a mesh of half the study's
//! intervals, and the fine problem starts from that solution (a shorter path to the
//! optimum from a rough guess; see BENCHMARKS.md).
//!
//! With `iteration_budget = N` a start is given up after N solver iterations (both meshes
//! together, the restoration phase's inner iterations included, as the solver reports
//! them): a start heading nowhere ends `stopped` and is marked in the summary instead of
//! holding the search up. The count is a property of the start's own solve, so the
//! search's result still depends on the study alone. A sweep's member starts and its
//! polishing solves are held to the same budget.
//!
//! Start `k` (from 0) uses `strategies[k]`; starts beyond the list are perturbations
//! (each other strategy gives one guess only). A perturbation's numbers depend on `seed`
//! and `k` alone, so the search is the same on every machine and with any number of
//! threads.

use serde::Deserialize;

/// A first-guess strategy of a search (see the module's text).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Strategy {
    /// The study's first guess: its via postures, or its trajectory file.
    Via,
    /// Straight from the start posture to the end posture.
    Interpolation,
    /// The via guess moved by a seeded smooth bump.
    Perturbation,
    /// Through the seat-off posture of the published sit-to-stand template.
    Template,
}

/// The first-guess strategies a search accepts, by name.
pub const STRATEGIES: &[&str] = &["via", "interpolation", "perturbation", "template"];

impl Strategy {
    /// The name a study file and a summary use.
    pub fn name(self) -> &'static str {
        match self {
            Strategy::Via => "via",
            Strategy::Interpolation => "interpolation",
            Strategy::Perturbation => "perturbation",
            Strategy::Template => "template",
        }
    }
}

/// The `[search]` section.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Search {
    /// Number of starts (default 1: the `via` guess alone).
    #[serde(default = "one")]
    pub starts: usize,
    /// Strategies by name, one per start; further starts are perturbations (default
    /// `["via"]`).
    #[serde(default = "via")]
    pub strategies: Vec<Strategy>,
    /// Seed of the perturbations (default 1).
    #[serde(default = "seed")]
    pub seed: u64,
    /// Amplitude of a perturbation (rad; default 0.1).
    #[serde(default = "amplitude")]
    pub perturbation: f64,
    /// Solve every start on half the mesh intervals first (default false).
    #[serde(default)]
    pub coarse_first: bool,
    /// Solver iterations after which a start is given up (both meshes, the
    /// restoration phase's included; default: none).
    #[serde(default)]
    pub iteration_budget: Option<usize>,
}

fn one() -> usize {
    1
}

fn via() -> Vec<Strategy> {
    vec![Strategy::Via]
}

fn seed() -> u64 {
    1
}

fn amplitude() -> f64 {
    0.1
}

impl Default for Search {
    fn default() -> Self {
        Self {
            starts: one(),
            strategies: via(),
            seed: seed(),
            perturbation: amplitude(),
            coarse_first: false,
            iteration_budget: None,
        }
    }
}

impl Search {
    /// Checks the values; the message names the key, the value and what is accepted.
    pub fn check(&self) -> Result<(), String> {
        if self.starts == 0 {
            return Err("search.starts = 0: give at least 1".into());
        }
        if self.strategies.is_empty() {
            return Err(format!(
                "search.strategies is empty; accepted: {}",
                STRATEGIES.join(", ")
            ));
        }
        let a = self.perturbation;
        if !(a.is_finite() && a > 0.0) {
            return Err(format!(
                "search.perturbation = {a} must be finite and > 0 (rad)"
            ));
        }
        if self.iteration_budget == Some(0) {
            return Err(
                "search.iteration_budget = 0: give at least 1 (solver iterations per start)".into(),
            );
        }
        Ok(())
    }

    /// Whether a prediction goes through the search (several starts, a coarse mesh first,
    /// a single start other than the via guess, or an iteration budget) rather than one
    /// solve from the first guess.
    pub fn is_search(&self) -> bool {
        self.starts > 1
            || self.coarse_first
            || self.strategy(0) != Strategy::Via
            || self.iteration_budget.is_some()
    }

    /// The strategy of start `k`.
    pub fn strategy(&self, k: usize) -> Strategy {
        self.strategies
            .get(k)
            .copied()
            .unwrap_or(Strategy::Perturbation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn starts_beyond_the_list_are_perturbations_and_bad_names_are_refused() {
        let s: Search =
            toml::from_str("starts = 4\nstrategies = [\"via\", \"perturbation\"]").unwrap();
        s.check().unwrap();
        let names: Vec<&str> = (0..4).map(|k| s.strategy(k).name()).collect();
        assert_eq!(
            names,
            ["via", "perturbation", "perturbation", "perturbation"]
        );
        let t: Search = toml::from_str("strategies = [\"template\"]").unwrap();
        assert_eq!(t.strategy(0), Strategy::Template);
        let e = toml::from_str::<Search>("strategies = [\"templet\"]")
            .unwrap_err()
            .to_string();
        assert!(e.contains("templet") && e.contains("interpolation"), "{e}");
        for name in STRATEGIES {
            let s: Search = toml::from_str(&format!("strategies = [\"{name}\"]")).unwrap();
            assert_eq!(s.strategy(0).name(), *name);
        }
        let zero: Search = toml::from_str("starts = 0").unwrap();
        assert!(zero.check().is_err());
        let no_budget: Search = toml::from_str("iteration_budget = 0").unwrap();
        let e = no_budget.check().unwrap_err();
        assert!(e.contains("iteration_budget = 0"), "{e}");
        let budget: Search = toml::from_str("iteration_budget = 300").unwrap();
        budget.check().unwrap();
        assert_eq!(budget.iteration_budget, Some(300));
        assert_eq!(Search::default().starts, 1);
    }
}
