//! Bayesian optimisation in the unit cube, with an ask/tell interface and batch proposals.

use crate::acquisition::{score, Acquisition};
use crate::design::latin_hypercube;
use crate::gp::{Gp, Hyper};
use crate::nelder_mead::minimize;
use crate::rng::Rng;
use serde::{Deserialize, Serialize};

/// Settings of the Bayesian optimiser.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BayesSettings {
    /// Points of the initial Latin-hypercube design.
    pub initial_points: usize,
    /// Acquisition function.
    pub acquisition: Acquisition,
    /// Starts of the marginal-likelihood maximisation.
    pub hyper_restarts: usize,
    /// Random candidates scored before local refinement of the acquisition.
    pub candidates: usize,
    /// Local refinements (from the best candidates and the best observations).
    pub local_starts: usize,
    /// Seed of every random choice.
    pub seed: u64,
}

impl Default for BayesSettings {
    fn default() -> Self {
        Self {
            initial_points: 10,
            acquisition: Acquisition::default(),
            hyper_restarts: 3,
            candidates: 2000,
            local_starts: 6,
            seed: 0,
        }
    }
}

/// A Bayesian optimiser of a function on `[0, 1]^d` (minimisation).
#[derive(Debug, Clone)]
pub struct BayesOpt {
    settings: BayesSettings,
    dim: usize,
    rng: Rng,
    design: Vec<Vec<f64>>,
    x: Vec<Vec<f64>>,
    y: Vec<f64>,
    hyper: Option<Hyper>,
    proposals: usize,
}

impl BayesOpt {
    /// A fresh optimiser in `dim` dimensions.
    pub fn new(dim: usize, settings: BayesSettings) -> Self {
        let mut rng = Rng::new(settings.seed);
        let design = latin_hypercube(settings.initial_points.max(2), dim, &mut rng);
        Self {
            settings,
            dim,
            rng,
            design,
            x: Vec::new(),
            y: Vec::new(),
            hyper: None,
            proposals: 0,
        }
    }

    /// Records an evaluation.
    pub fn tell(&mut self, x: Vec<f64>, y: f64) {
        self.x.push(x);
        self.y.push(y);
    }

    /// Evaluations recorded so far.
    pub fn observations(&self) -> (&[Vec<f64>], &[f64]) {
        (&self.x, &self.y)
    }

    /// The best observation `(x, y)`.
    pub fn best(&self) -> Option<(&[f64], f64)> {
        let i = (0..self.y.len()).min_by(|&a, &b| self.y[a].total_cmp(&self.y[b]))?;
        Some((&self.x[i], self.y[i]))
    }

    /// The next `q` points to evaluate: first the initial design, then acquisition maxima,
    /// the batch built by the kriging believer (each chosen point is added with its
    /// predicted mean before the next is chosen).
    pub fn ask(&mut self, q: usize) -> Vec<Vec<f64>> {
        let mut out = Vec::with_capacity(q);
        while out.len() < q && self.proposals < self.design.len() {
            out.push(self.design[self.proposals].clone());
            self.proposals += 1;
        }
        if out.len() == q {
            return out;
        }
        let finite: Vec<usize> = (0..self.y.len())
            .filter(|&i| self.y[i].is_finite())
            .collect();
        if finite.len() < 2 {
            while out.len() < q {
                out.push((0..self.dim).map(|_| self.rng.uniform()).collect());
            }
            return out;
        }
        let xs: Vec<Vec<f64>> = finite.iter().map(|&i| self.x[i].clone()).collect();
        let ys: Vec<f64> = finite.iter().map(|&i| self.y[i]).collect();
        let Some(mut gp) = Gp::fit(
            &xs,
            &ys,
            self.hyper.as_ref(),
            self.settings.hyper_restarts,
            &mut self.rng,
        ) else {
            while out.len() < q {
                out.push((0..self.dim).map(|_| self.rng.uniform()).collect());
            }
            return out;
        };
        self.hyper = Some(gp.hyper.clone());
        let best = ys.iter().copied().fold(f64::INFINITY, f64::min);
        while out.len() < q {
            let mut p = self.maximise(&gp, best);
            if let Acquisition::ExpectedImprovementPlus { exploration_ratio } =
                self.settings.acquisition
            {
                let iteration = (self.x.len() + out.len()).max(2) as f64;
                let mut tries = 0;
                while gp.predict(&p).1 < exploration_ratio * gp.noise_std() && tries < 3 {
                    match gp.with_noise_scaled(iteration) {
                        Some(g) => p = self.maximise(&g, best),
                        None => break,
                    }
                    tries += 1;
                }
            }
            let (m, _) = gp.predict(&p);
            if let Some(g) = gp.with_observation(&p, m) {
                gp = g;
            }
            out.push(p);
            self.proposals += 1;
        }
        out
    }

    fn maximise(&mut self, gp: &Gp, best: f64) -> Vec<f64> {
        let acq = self.settings.acquisition;
        let d = self.dim;
        let mut scored: Vec<(f64, Vec<f64>)> = (0..self.settings.candidates)
            .map(|_| {
                let p: Vec<f64> = (0..d).map(|_| self.rng.uniform()).collect();
                let (m, s) = gp.predict(&p);
                (score(acq, m, s, best), p)
            })
            .collect();
        scored.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut starts: Vec<Vec<f64>> = scored
            .iter()
            .take(self.settings.local_starts)
            .map(|s| s.1.clone())
            .collect();
        if let Some((bx, _)) = self.best() {
            starts.push(bx.to_vec());
        }
        let (lo, hi) = (vec![0.0; d], vec![1.0; d]);
        let mut winner = (
            f64::INFINITY,
            scored.first().map(|s| s.1.clone()).unwrap_or(vec![0.5; d]),
        );
        for s in starts {
            let mut f = |p: &[f64]| {
                let (m, sd) = gp.predict(p);
                score(acq, m, sd, best)
            };
            let (p, v) = minimize(&mut f, &s, &lo, &hi, 0.05, 40 * (d + 1));
            if v < winner.0 {
                winner = (v, p);
            }
        }
        winner.1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn branin01(x: &[f64]) -> f64 {
        let (a, b) = (15.0 * x[0] - 5.0, 15.0 * x[1]);
        let pi = std::f64::consts::PI;
        (b - 5.1 / (4.0 * pi * pi) * a * a + 5.0 / pi * a - 6.0).powi(2)
            + 10.0 * (1.0 - 1.0 / (8.0 * pi)) * a.cos()
            + 10.0
    }

    #[test]
    fn finds_the_branin_minimum_within_40_evaluations() {
        for acq in [
            Acquisition::ExpectedImprovement,
            Acquisition::default(),
            Acquisition::LowerConfidenceBound { kappa: 2.0 },
        ] {
            let mut bo = BayesOpt::new(
                2,
                BayesSettings {
                    acquisition: acq,
                    seed: 7,
                    ..Default::default()
                },
            );
            for _ in 0..20 {
                for p in bo.ask(2) {
                    let y = branin01(&p);
                    bo.tell(p, y);
                }
            }
            let (_, best) = bo.best().unwrap();
            // Global minimum 0.397887; a random search of 40 points rarely gets below 1.
            assert!(best < 0.45, "{acq:?}: best {best}");
        }
    }

    #[test]
    fn reproducible_for_a_seed() {
        let run = || {
            let mut bo = BayesOpt::new(
                2,
                BayesSettings {
                    seed: 3,
                    ..Default::default()
                },
            );
            for _ in 0..14 {
                for p in bo.ask(1) {
                    let y = branin01(&p);
                    bo.tell(p, y);
                }
            }
            bo.best().map(|(x, y)| (x.to_vec(), y))
        };
        assert_eq!(run(), run());
    }
}
