//! Trajectories: the values of states, controls and parameters over time, used both as
//! initial guesses and as solutions.

use serde::{Deserialize, Serialize};

/// Values over time. Row `i` of `states` and `controls` belongs to `times[i]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Trajectory {
    /// Times (s), non-decreasing.
    pub times: Vec<f64>,
    /// State values, one row per time.
    pub states: Vec<Vec<f64>>,
    /// Control values, one row per time.
    pub controls: Vec<Vec<f64>>,
    /// Static parameter values.
    pub parameters: Vec<f64>,
}

impl Trajectory {
    /// States and controls constant over `[t0, tf]`.
    pub fn constant(
        t0: f64,
        tf: f64,
        states: &[f64],
        controls: &[f64],
        parameters: &[f64],
    ) -> Self {
        Self {
            times: vec![t0, tf],
            states: vec![states.to_vec(), states.to_vec()],
            controls: vec![controls.to_vec(), controls.to_vec()],
            parameters: parameters.to_vec(),
        }
    }

    /// States linear from `start` to `end` over `[t0, tf]`, controls constant.
    pub fn linear(
        t0: f64,
        tf: f64,
        start: &[f64],
        end: &[f64],
        controls: &[f64],
        parameters: &[f64],
    ) -> Self {
        Self {
            times: vec![t0, tf],
            states: vec![start.to_vec(), end.to_vec()],
            controls: vec![controls.to_vec(), controls.to_vec()],
            parameters: parameters.to_vec(),
        }
    }

    /// Number of time rows.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Duration `t_last - t_first` (0 when empty).
    pub fn duration(&self) -> f64 {
        match (self.times.first(), self.times.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// Linear interpolation of the rows `values` at normalised time `tau ∈ [0, 1]`.
    pub(crate) fn interpolate_rows(&self, values: &[Vec<f64>], tau: f64, out: &mut [f64]) {
        let n = self.times.len();
        if n == 1 || self.duration() <= 0.0 {
            out.copy_from_slice(&values[0]);
            return;
        }
        let t = self.times[0] + tau * self.duration();
        let mut i = match self.times.iter().position(|&ti| ti > t) {
            Some(0) => 0,
            Some(p) => p - 1,
            None => n - 2,
        };
        if i >= n - 1 {
            i = n - 2;
        }
        let (ta, tb) = (self.times[i], self.times[i + 1]);
        let s = if tb > ta {
            ((t - ta) / (tb - ta)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        for (j, o) in out.iter_mut().enumerate() {
            *o = values[i][j] + s * (values[i + 1][j] - values[i][j]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation() {
        let t = Trajectory::linear(1.0, 3.0, &[0.0, 10.0], &[2.0, 0.0], &[5.0], &[]);
        let mut o = [0.0; 2];
        t.interpolate_rows(&t.states, 0.25, &mut o);
        assert_eq!(o, [0.5, 7.5]);
        t.interpolate_rows(&t.states, 1.0, &mut o);
        assert_eq!(o, [2.0, 0.0]);
    }
}
