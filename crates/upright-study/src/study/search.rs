//! The `[search]` section: how many starts a prediction solves from and which first
//! guesses they use; the lowest converged optimum is kept.
//!
//! Strategies, by name:
//! - `via`: the study's first guess (through its via postures, or its `first_guess.file`).
//! - `interpolation`: straight from the start posture to the end posture (no via posture).
//! - `perturbation`: the `via` guess with every rotational coordinate moved by a smooth
//!   bump `a·r·sin(π t/T)` (`r` uniform in [-1, 1] per start and coordinate from a
//!   seeded generator, `a` = `perturbation`), which leaves the ends in place.
//!
//! With `coarse_first = true` every start is first solved on a mesh of half the study's
//! intervals, and the fine problem starts from that solution (a shorter path to the
//! optimum from a rough guess; see BENCHMARKS.md).
//!
//! Start `k` (from 0) uses `strategies[k]`; starts beyond the list are perturbations
//! (each other strategy gives one guess only). A perturbation's numbers depend on `seed`
//! and `k` alone, so the search is the same on every machine and with any number of
//! threads.

use serde::Deserialize;

/// The first-guess strategies a search accepts.
pub const STRATEGIES: &[&str] = &["via", "interpolation", "perturbation"];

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
    pub strategies: Vec<String>,
    /// Seed of the perturbations (default 1).
    #[serde(default = "seed")]
    pub seed: u64,
    /// Amplitude of a perturbation (rad; default 0.1).
    #[serde(default = "amplitude")]
    pub perturbation: f64,
    /// Solve every start on half the mesh intervals first (default false).
    #[serde(default)]
    pub coarse_first: bool,
}

fn one() -> usize {
    1
}

fn via() -> Vec<String> {
    vec!["via".into()]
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
        for s in &self.strategies {
            if !STRATEGIES.contains(&s.as_str()) {
                return Err(format!(
                    "search.strategies: unknown strategy `{s}`; accepted: {}",
                    STRATEGIES.join(", ")
                ));
            }
        }
        let a = self.perturbation;
        if !(a.is_finite() && a > 0.0) {
            return Err(format!(
                "search.perturbation = {a} must be finite and > 0 (rad)"
            ));
        }
        Ok(())
    }

    /// Whether a prediction goes through the search (several starts or a coarse mesh
    /// first) rather than one solve from the first guess.
    pub fn is_search(&self) -> bool {
        self.starts > 1 || self.coarse_first
    }

    /// The strategy of start `k`.
    pub fn strategy(&self, k: usize) -> &str {
        self.strategies
            .get(k)
            .map_or("perturbation", String::as_str)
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
        let names: Vec<&str> = (0..4).map(|k| s.strategy(k)).collect();
        assert_eq!(
            names,
            ["via", "perturbation", "perturbation", "perturbation"]
        );
        let bad: Search = toml::from_str("strategies = [\"template\"]").unwrap();
        let e = bad.check().unwrap_err();
        assert!(e.contains("template") && e.contains("interpolation"), "{e}");
        let zero: Search = toml::from_str("starts = 0").unwrap();
        assert!(zero.check().is_err());
        assert_eq!(Search::default().starts, 1);
    }
}
