//! Gaussian-process regression with an ARD Matérn 5/2 kernel and a noise term, its
//! hyperparameters fitted by maximising the marginal likelihood from several starts.
//!
//! Inputs live in the unit cube; outputs are standardised (zero mean, unit variance)
//! before fitting and mapped back on prediction.

use crate::linalg::{backward, cholesky, forward};
use crate::nelder_mead::minimize;
use crate::rng::Rng;

/// Hyperparameters in log form: signal standard deviation, one length scale per input,
/// noise standard deviation (both standard deviations in standardised output units).
#[derive(Debug, Clone, PartialEq)]
pub struct Hyper {
    /// ln σ_f.
    pub ln_signal: f64,
    /// ln ℓ_i, one per input dimension.
    pub ln_lengths: Vec<f64>,
    /// ln σ_n.
    pub ln_noise: f64,
}

impl Hyper {
    fn to_vec(&self) -> Vec<f64> {
        let mut v = vec![self.ln_signal];
        v.extend(&self.ln_lengths);
        v.push(self.ln_noise);
        v
    }
    fn from_vec(v: &[f64]) -> Self {
        Self {
            ln_signal: v[0],
            ln_lengths: v[1..v.len() - 1].to_vec(),
            ln_noise: v[v.len() - 1],
        }
    }
}

/// Search box of the log hyperparameters.
fn hyper_box(d: usize) -> (Vec<f64>, Vec<f64>) {
    let mut lo = vec![(0.05f64).ln()];
    let mut hi = vec![(20.0f64).ln()];
    lo.extend(std::iter::repeat_n((0.005f64).ln(), d));
    hi.extend(std::iter::repeat_n((5.0f64).ln(), d));
    lo.push((1e-6f64).ln());
    hi.push((0.5f64).ln());
    (lo, hi)
}

/// Matérn 5/2 correlation at scaled distance `r`.
fn matern52(r: f64) -> f64 {
    let s = 5f64.sqrt() * r;
    (1.0 + s + s * s / 3.0) * (-s).exp()
}

/// A fitted Gaussian process.
#[derive(Debug, Clone)]
pub struct Gp {
    x: Vec<Vec<f64>>,
    /// Hyperparameters in use.
    pub hyper: Hyper,
    y_mean: f64,
    y_std: f64,
    l: Vec<f64>,
    alpha: Vec<f64>,
}

impl Gp {
    fn kernel(h: &Hyper, a: &[f64], b: &[f64]) -> f64 {
        let r2: f64 = a
            .iter()
            .zip(b)
            .zip(&h.ln_lengths)
            .map(|((p, q), ll)| ((p - q) / ll.exp()).powi(2))
            .sum();
        (2.0 * h.ln_signal).exp() * matern52(r2.sqrt())
    }

    /// Negative log marginal likelihood of standardised `y` (and the factor), or `None`.
    fn nll(x: &[Vec<f64>], y: &[f64], h: &Hyper) -> Option<(f64, Vec<f64>, Vec<f64>)> {
        let n = x.len();
        let mut k = vec![0.0; n * n];
        let noise = (2.0 * h.ln_noise).exp() + 1e-10;
        for i in 0..n {
            for j in 0..=i {
                let v = Self::kernel(h, &x[i], &x[j]);
                k[i * n + j] = v;
                k[j * n + i] = v;
            }
            k[i * n + i] += noise;
        }
        let l = cholesky(&k, n)?;
        let mut alpha = y.to_vec();
        forward(&l, n, &mut alpha);
        let fit: f64 = alpha.iter().map(|a| a * a).sum::<f64>() * 0.5;
        backward(&l, n, &mut alpha);
        let logdet: f64 = (0..n).map(|i| l[i * n + i].ln()).sum();
        Some((
            fit + logdet + 0.5 * n as f64 * (2.0 * std::f64::consts::PI).ln(),
            l,
            alpha,
        ))
    }

    /// Fits to points `x` (unit cube) and values `y`, maximising the marginal likelihood
    /// from `restarts` starts (the previous hyperparameters, if given, are one of them).
    pub fn fit(
        x: &[Vec<f64>],
        y: &[f64],
        previous: Option<&Hyper>,
        restarts: usize,
        rng: &mut Rng,
    ) -> Option<Self> {
        let n = y.len();
        if n == 0 || x.len() != n {
            return None;
        }
        let d = x[0].len();
        let y_mean = y.iter().sum::<f64>() / n as f64;
        let var = y.iter().map(|v| (v - y_mean).powi(2)).sum::<f64>() / n as f64;
        let y_std = if var > 0.0 { var.sqrt() } else { 1.0 };
        let ys: Vec<f64> = y.iter().map(|v| (v - y_mean) / y_std).collect();
        let (lo, hi) = hyper_box(d);
        let mut starts = vec![Hyper {
            ln_signal: 0.0,
            ln_lengths: vec![(0.3f64).ln(); d],
            ln_noise: (1e-3f64).ln(),
        }
        .to_vec()];
        if let Some(p) = previous {
            starts.push(p.to_vec());
        }
        while starts.len() < restarts.max(1) + usize::from(previous.is_some()) {
            starts.push(
                (0..lo.len())
                    .map(|i| lo[i] + rng.uniform() * (hi[i] - lo[i]))
                    .collect(),
            );
        }
        let mut best: Option<(f64, Vec<f64>)> = None;
        for s in starts {
            let mut obj =
                |v: &[f64]| Self::nll(x, &ys, &Hyper::from_vec(v)).map_or(f64::INFINITY, |r| r.0);
            let (v, f) = minimize(&mut obj, &s, &lo, &hi, 0.15, 60 * (d + 2));
            if best.as_ref().is_none_or(|b| f < b.0) {
                best = Some((f, v));
            }
        }
        let (_, v) = best?;
        let hyper = Hyper::from_vec(&v);
        let (_, l, alpha) = Self::nll(x, &ys, &hyper)?;
        Some(Self {
            x: x.to_vec(),
            hyper,
            y_mean,
            y_std,
            l,
            alpha,
        })
    }

    /// The same process conditioned on one more (fantasy) observation, hyperparameters
    /// kept: the kriging-believer step of batch proposals.
    pub fn with_observation(&self, x: &[f64], y: f64) -> Option<Self> {
        let mut xs = self.x.clone();
        xs.push(x.to_vec());
        let mut ys: Vec<f64> = self.standardised_targets();
        ys.push((y - self.y_mean) / self.y_std);
        let (_, l, alpha) = Self::nll(&xs, &ys, &self.hyper)?;
        Some(Self {
            x: xs,
            hyper: self.hyper.clone(),
            y_mean: self.y_mean,
            y_std: self.y_std,
            l,
            alpha,
        })
    }

    /// The same data with the noise standard deviation multiplied by `factor`.
    pub fn with_noise_scaled(&self, factor: f64) -> Option<Self> {
        let mut h = self.hyper.clone();
        h.ln_noise += factor.ln();
        let ys = self.standardised_targets();
        let (_, l, alpha) = Self::nll(&self.x, &ys, &h)?;
        Some(Self {
            x: self.x.clone(),
            hyper: h,
            y_mean: self.y_mean,
            y_std: self.y_std,
            l,
            alpha,
        })
    }

    fn standardised_targets(&self) -> Vec<f64> {
        // K α = y, so y = K α; recompute from the factor: y = L Lᵀ α.
        let n = self.x.len();
        let t: Vec<f64> = (0..n)
            .map(|i| (i..n).map(|k| self.l[k * n + i] * self.alpha[k]).sum())
            .collect();
        (0..n)
            .map(|i| (0..=i).map(|k| self.l[i * n + k] * t[k]).sum())
            .collect()
    }

    /// Predictive mean and standard deviation of the latent function at `x` (original units).
    pub fn predict(&self, x: &[f64]) -> (f64, f64) {
        let n = self.x.len();
        let mut k: Vec<f64> = self
            .x
            .iter()
            .map(|xi| Self::kernel(&self.hyper, xi, x))
            .collect();
        let mean: f64 = k.iter().zip(&self.alpha).map(|(a, b)| a * b).sum();
        forward(&self.l, n, &mut k);
        let var = (2.0 * self.hyper.ln_signal).exp() - k.iter().map(|v| v * v).sum::<f64>();
        (
            self.y_mean + self.y_std * mean,
            self.y_std * var.max(1e-18).sqrt(),
        )
    }

    /// Noise standard deviation in original units.
    pub fn noise_std(&self) -> f64 {
        self.y_std * self.hyper.ln_noise.exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_a_smooth_function() {
        let mut rng = Rng::new(1);
        let f = |x: &[f64]| (3.0 * x[0]).sin() + x[1] * x[1];
        let x: Vec<Vec<f64>> = crate::design::latin_hypercube(30, 2, &mut rng);
        let y: Vec<f64> = x.iter().map(|p| f(p)).collect();
        let gp = Gp::fit(&x, &y, None, 3, &mut rng).unwrap();
        let mut worst: f64 = 0.0;
        for i in 0..20 {
            let p = [0.05 + 0.045 * i as f64, 0.5];
            let (m, s) = gp.predict(&p);
            worst = worst.max((m - f(&p)).abs());
            assert!(s >= 0.0);
        }
        assert!(worst < 0.05, "worst error {worst}");
        // Uncertainty is small at data and larger far from it.
        let (_, s_data) = gp.predict(&x[0]);
        let (_, s_far) = gp.predict(&[2.0, 2.0]);
        assert!(s_data < s_far);
    }

    #[test]
    fn fantasy_observation_pins_the_mean() {
        let mut rng = Rng::new(2);
        let x = crate::design::latin_hypercube(8, 1, &mut rng);
        let y: Vec<f64> = x.iter().map(|p| p[0] * 2.0).collect();
        let gp = Gp::fit(&x, &y, None, 2, &mut rng).unwrap();
        let g2 = gp.with_observation(&[0.33], 5.0).unwrap();
        let (m, s) = g2.predict(&[0.33]);
        assert!(m > gp.predict(&[0.33]).0 + 1.0, "{m}");
        assert!(s < gp.predict(&[0.33]).1 + 1e-12);
    }
}
