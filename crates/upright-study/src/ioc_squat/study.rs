//! The squat-to-stand inverse-optimal-control study file: the lower-level study, the
//! synthetic ground truth and its measurement noise, and the upper level's tables (shared
//! with the general case).

use serde::Deserialize;
use std::path::{Path, PathBuf};
use upright_ioc::general::LowerStart;
use upright_ioc::study::{check_simplex_weights, BayesStudy, Upper, UpperLevel};
use upright_ioc::{GaSettings, PsoSettings};

/// A squat-to-stand IOC study.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SquatIocStudy {
    /// The lower-level prediction (a muscle-driven study file, relative to this file); its
    /// `[[goals]]` in order are the weights searched (their weights in that file are
    /// replaced, their scales kept).
    pub study: String,
    /// The synthetic ground truth.
    pub truth: SquatTruth,
    /// The lower level.
    #[serde(default)]
    pub lower: SquatLower,
    /// What the upper-level loss compares.
    #[serde(default)]
    pub loss: SquatLoss,
    /// The upper level.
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
    /// The file this study was read from (set by [`SquatIocStudy::read`]).
    #[serde(skip)]
    pub source: PathBuf,
}

/// How the synthetic measurements are made.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SquatTruth {
    /// Weights of the lower-level goals that generate the truth (on the simplex).
    pub weights: Vec<f64>,
    /// Standard deviation of the white noise added to every joint-angle sample (degrees).
    #[serde(default = "half")]
    pub noise_deg: f64,
    /// Seed of the noise.
    #[serde(default = "one_u64")]
    pub noise_seed: u64,
    /// Trials recorded (each with its own noise), averaged by the processing.
    #[serde(default = "three")]
    pub trials: usize,
    /// Sampling rate of the recording (Hz).
    #[serde(default = "hundred")]
    pub rate_hz: f64,
    /// Standing still before and after the motion in each recording (s).
    #[serde(default = "rest")]
    pub rest_s: f64,
    /// Cut-off of the fourth-order zero-lag Butterworth low-pass (Hz).
    #[serde(default = "six")]
    pub cutoff_hz: f64,
    /// Standard deviation of the white noise added to every activation sample of the
    /// synthetic EMG envelopes (activation units, 0-1), recorded and processed like the
    /// angles; used when `loss.activations > 0`.
    #[serde(default = "two_hundredths")]
    pub activation_noise: f64,
}

/// The signal groups of the upper-level loss and their weights: the loss is the weighted
/// mean of each group's mean over its signals of RMS / range (an angle's own range; the
/// activations all use the largest muscle's range).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SquatLoss {
    /// Weight of the joint angles (the seed's eq. 5.8; default 1).
    #[serde(default = "one_f64")]
    pub angles: f64,
    /// Weight of the muscle activations against synthetic EMG envelopes (default 0: not
    /// compared).
    #[serde(default)]
    pub activations: f64,
}

impl Default for SquatLoss {
    fn default() -> Self {
        Self {
            angles: 1.0,
            activations: 0.0,
        }
    }
}

fn one_f64() -> f64 {
    1.0
}

fn two_hundredths() -> f64 {
    0.02
}

fn half() -> f64 {
    0.5
}
fn one_u64() -> u64 {
    1
}
fn three() -> usize {
    3
}
fn hundred() -> f64 {
    100.0
}
fn rest() -> f64 {
    0.3
}
fn six() -> f64 {
    6.0
}

/// The lower level.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SquatLower {
    /// Mesh intervals, overriding the lower-level study's (ground truth and predictions).
    pub intervals: Option<usize>,
    /// Where each solve starts: `nearest` (default: primal and dual of the nearest weights
    /// solved), `data` or `cold` (both: the lower-level study's first guess).
    #[serde(default)]
    pub start: LowerStart,
    /// Iteration limit of each lower-level solve (default 200; a solve that needs more is
    /// recorded as failed and given the failure loss, rather than holding a core for
    /// minutes).
    #[serde(default = "two_hundred")]
    pub max_iterations: usize,
    /// Wall-time limit of each lower-level solve (s; default 120).
    #[serde(default = "two_minutes")]
    pub max_seconds: f64,
}

fn two_hundred() -> usize {
    200
}
fn two_minutes() -> f64 {
    120.0
}

impl Default for SquatLower {
    fn default() -> Self {
        Self {
            intervals: None,
            start: LowerStart::default(),
            max_iterations: two_hundred(),
            max_seconds: two_minutes(),
        }
    }
}

impl SquatIocStudy {
    /// Reads and checks `path`; messages name the file and the key.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read study file {}: {e}", path.display()))?;
        let mut s: Self = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        s.source = path.to_path_buf();
        s.validate()
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(s)
    }

    /// The lower-level study's path.
    pub fn lower_study_path(&self) -> PathBuf {
        self.source
            .parent()
            .unwrap_or(Path::new("."))
            .join(&self.study)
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

    /// Checks the values, naming the first key out of range (the number of weights is
    /// checked against the lower-level study's goals when the case is built).
    pub fn validate(&self) -> Result<(), String> {
        let t = &self.truth;
        if t.weights.len() < 2 {
            return Err(format!(
                "truth.weights: {} value(s) given; at least 2 (one per lower-level goal)",
                t.weights.len()
            ));
        }
        check_simplex_weights(&t.weights, t.weights.len(), "the lower-level study")?;
        if !(t.noise_deg.is_finite() && t.noise_deg >= 0.0) {
            return Err(format!(
                "truth.noise_deg = {}: accepted a finite number >= 0 (degrees)",
                t.noise_deg
            ));
        }
        if t.trials == 0 {
            return Err("truth.trials = 0: at least 1".into());
        }
        if !(t.rate_hz.is_finite() && t.rate_hz > 0.0) {
            return Err(format!(
                "truth.rate_hz = {}: accepted a number > 0",
                t.rate_hz
            ));
        }
        if !(t.rest_s.is_finite() && t.rest_s >= 0.0) {
            return Err(format!(
                "truth.rest_s = {}: accepted a number >= 0 (s)",
                t.rest_s
            ));
        }
        if !(t.cutoff_hz.is_finite() && t.cutoff_hz > 0.0) {
            return Err(format!(
                "truth.cutoff_hz = {}: accepted a number > 0 (Hz)",
                t.cutoff_hz
            ));
        }
        if !(t.activation_noise.is_finite() && t.activation_noise >= 0.0) {
            return Err(format!(
                "truth.activation_noise = {}: accepted a finite number >= 0 (activation units)",
                t.activation_noise
            ));
        }
        let l = &self.loss;
        for (key, v) in [
            ("loss.angles", l.angles),
            ("loss.activations", l.activations),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{key} = {v}: accepted a finite number >= 0"));
            }
        }
        if !(l.angles + l.activations).is_finite() {
            return Err(format!(
                "loss.angles + loss.activations = {} + {}: their sum must be finite",
                l.angles, l.activations
            ));
        }
        if l.angles + l.activations <= 0.0 {
            return Err(
                "loss.angles and loss.activations are both 0: give at least one a weight > 0"
                    .into(),
            );
        }
        if self.lower.max_iterations == 0 {
            return Err("lower.max_iterations = 0: at least 1".into());
        }
        if !(self.lower.max_seconds.is_finite() && self.lower.max_seconds > 0.0) {
            return Err(format!(
                "lower.max_seconds = {}: accepted a number > 0 (s)",
                self.lower.max_seconds
            ));
        }
        if let Some(n) = self.lower.intervals {
            if n < 2 {
                return Err(format!("lower.intervals = {n}: at least 2"));
            }
        }
        self.upper_level().validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<SquatIocStudy, String> {
        let s: SquatIocStudy = toml::from_str(text).map_err(|e| e.to_string())?;
        s.validate()?;
        Ok(s)
    }

    const BASE: &str = r#"
        study = "squat_to_stand_eq56.toml"
        [truth]
        weights = [0.1, 0.3, 0.2, 0.25, 0.15]
        [upper]
        budget = 10
        seeds = [1]
    "#;

    #[test]
    fn defaults_are_the_documented_ones() {
        let s = parse(BASE).unwrap();
        assert_eq!(s.truth.noise_deg, 0.5);
        assert_eq!(s.truth.trials, 3);
        assert_eq!(s.truth.rate_hz, 100.0);
        assert_eq!(s.truth.cutoff_hz, 6.0);
        assert_eq!(s.lower.max_iterations, 200);
        assert_eq!(s.lower.start, LowerStart::Nearest);
        assert_eq!(s.loss, SquatLoss::default());
        assert_eq!((s.loss.angles, s.loss.activations), (1.0, 0.0));
        assert_eq!(s.truth.activation_noise, 0.02);
    }

    #[test]
    fn bad_values_name_their_key() {
        for (from, to, key) in [
            (
                "weights = [0.1, 0.3, 0.2, 0.25, 0.15]",
                "weights = [0.5, 0.6]",
                "truth.weights",
            ),
            (
                "weights = [0.1, 0.3, 0.2, 0.25, 0.15]",
                "weights = [1.0]",
                "truth.weights",
            ),
            ("[upper]", "[upper]\noptimiser = \"bayes\"", "optimiser"),
            ("budget = 10", "budget = 0", "upper.budget"),
            ("[truth]", "[truth]\nnoise_deg = -1.0", "truth.noise_deg"),
            ("[truth]", "[truth]\ntrials = 0", "truth.trials"),
            (
                "[upper]",
                "[lower]\nmax_seconds = 0.0\n[upper]",
                "lower.max_seconds",
            ),
            (
                "[truth]",
                "[truth]\nactivation_noise = -0.1",
                "truth.activation_noise",
            ),
            (
                "[upper]",
                "[loss]\nactivations = -1.0\n[upper]",
                "loss.activations",
            ),
            ("[upper]", "[loss]\nangles = 0.0\n[upper]", "both 0"),
        ] {
            let e = parse(&BASE.replace(from, to)).unwrap_err();
            assert!(e.contains(key), "{key}: {e}");
        }
    }
}
