//! Bayesian optimisation in the unit cube, with an ask/tell interface and batch proposals.

use crate::acquisition::{score, Acquisition};
use crate::design::latin_hypercube;
use crate::gp::{Gp, Hyper};
use crate::nelder_mead::minimize;
use crate::rng::Rng;
use crate::trust_region::{improves, TrustRegion, TrustRegionSettings};
use serde::{Deserialize, Serialize};

/// Settings of the Bayesian optimiser.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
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
    /// The local trust-region phase after the global one (`None`: global throughout).
    pub trust_region: Option<TrustRegionSettings>,
}

impl Default for BayesSettings {
    fn default() -> Self {
        Self {
            initial_points: 10,
            acquisition: Acquisition::default(),
            hyper_restarts: 2,
            candidates: 1000,
            local_starts: 6,
            seed: 0,
            trust_region: Some(TrustRegionSettings::default()),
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
    local_hyper: Option<Hyper>,
    region: Option<TrustRegion>,
    /// The best value at which a trust region collapsed: the global phase runs until the
    /// best value is below it.
    collapsed_at: Option<f64>,
    proposals: usize,
    canonical: Option<Canonical>,
}

/// A map of the cube onto itself that sends every point to the representative of the
/// points equivalent to it (for the simplex: [`crate::simplex::canonical`]).
pub type Canonical = fn(&[f64]) -> Vec<f64>;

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
            local_hyper: None,
            region: None,
            collapsed_at: None,
            proposals: 0,
            canonical: None,
        }
    }

    /// The same optimiser for a function that takes equal values at the points `map`
    /// identifies: the acquisition is scored at `map(x)` and proposals are returned as
    /// `map(x)`. Without it, on a face of the cube that one point of the simplex stands
    /// for, the GP sees fresh ground at every point of the face although the function is
    /// known there, and the optimiser proposes that point again and again.
    pub fn with_canonical(mut self, map: Canonical) -> Self {
        self.canonical = Some(map);
        self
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
    /// predicted mean before the next is chosen). Once `trust_region.after` evaluations
    /// are in, the GP is fitted to the neighbourhood of the best point and the acquisition
    /// maximised inside the trust region (see [`crate::trust_region`]).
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
        let best_all = finite
            .iter()
            .copied()
            .min_by(|&a, &b| self.y[a].total_cmp(&self.y[b]))
            .unwrap_or(0);
        let centre = self.x[best_all].clone();
        // The fitting neighbourhood [flo, fhi] (the unit cube in the global phase) and the
        // search box inside it.
        let best_y = self.y[best_all];
        let tr = self
            .settings
            .trust_region
            .clone()
            .filter(|t| self.x.len() >= t.after);
        if let (Some(t), Some(r)) = (&tr, self.region.as_mut()) {
            r.update(t, best_y);
        }
        // A collapsed region hands over to the global phase at once, until the best value
        // improves as much as a trust-region success needs.
        if self.region.as_ref().is_some_and(TrustRegion::collapsed) {
            self.collapsed_at = Some(best_y);
            self.region = None;
        }
        if self.collapsed_at.is_some_and(|c| improves(best_y, c)) {
            self.collapsed_at = None;
        }
        let local = tr.filter(|_| self.collapsed_at.is_none());
        let (flo, fhi, slo, shi, chosen) = match &local {
            None => {
                let d = self.dim;
                (
                    vec![0.0; d],
                    vec![1.0; d],
                    vec![0.0; d],
                    vec![1.0; d],
                    finite,
                )
            }
            Some(t) => {
                if self.region.is_none() {
                    self.region = Some(TrustRegion::new(t, best_y));
                }
                let region = self.region.clone().unwrap_or(TrustRegion::new(t, best_y));
                let (slo, shi) = region.bounds(&centre, 1.0);
                let (mut flo, mut fhi) = region.bounds(&centre, t.fit_factor.max(1.0));
                let dist = |p: &[f64]| {
                    p.iter()
                        .zip(&centre)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max)
                };
                let mut near = finite.clone();
                near.sort_by(|&a, &b| dist(&self.x[a]).total_cmp(&dist(&self.x[b])));
                let inside = near
                    .iter()
                    .filter(|&&i| {
                        self.x[i]
                            .iter()
                            .enumerate()
                            .all(|(j, v)| *v >= flo[j] && *v <= fhi[j])
                    })
                    .count();
                let keep = inside
                    .min(t.max_fit_points.max(2))
                    .max(t.min_fit_points.max(2))
                    .min(near.len());
                near.truncate(keep);
                // Widen the neighbourhood to hold every point kept.
                for &i in &near {
                    for j in 0..self.dim {
                        flo[j] = flo[j].min(self.x[i][j]);
                        fhi[j] = fhi[j].max(self.x[i][j]);
                    }
                }
                (flo, fhi, slo, shi, near)
            }
        };
        let scale = |p: &[f64]| -> Vec<f64> {
            p.iter()
                .enumerate()
                .map(|(j, v)| (v - flo[j]) / (fhi[j] - flo[j]).max(1e-300))
                .collect()
        };
        let unscale = |p: &[f64]| -> Vec<f64> {
            p.iter()
                .enumerate()
                .map(|(j, v)| flo[j] + v * (fhi[j] - flo[j]))
                .collect()
        };
        let xs: Vec<Vec<f64>> = chosen.iter().map(|&i| scale(&self.x[i])).collect();
        let ys: Vec<f64> = chosen.iter().map(|&i| self.y[i]).collect();
        let (zlo, zhi) = (scale(&slo), scale(&shi));
        let zc = scale(&centre);
        let previous = if local.is_some() {
            self.local_hyper.as_ref()
        } else {
            self.hyper.as_ref()
        };
        let Some(mut gp) = Gp::fit(
            &xs,
            &ys,
            previous,
            self.settings.hyper_restarts,
            &mut self.rng,
        ) else {
            while out.len() < q {
                let u: Vec<f64> = (0..self.dim)
                    .map(|j| slo[j] + self.rng.uniform() * (shi[j] - slo[j]))
                    .collect();
                out.push(self.representative(u));
            }
            return out;
        };
        if local.is_some() {
            self.local_hyper = Some(gp.hyper.clone());
        } else {
            self.hyper = Some(gp.hyper.clone());
        }
        let canonical = self.canonical;
        let canon = |z: &[f64]| -> Vec<f64> {
            match canonical {
                Some(f) => scale(&f(&unscale(z))),
                None => z.to_vec(),
            }
        };
        let best = ys.iter().copied().fold(f64::INFINITY, f64::min);
        while out.len() < q {
            let mut p = canon(&self.maximise(&gp, best, &zlo, &zhi, &zc, &canon));
            if let Acquisition::ExpectedImprovementPlus { exploration_ratio } =
                self.settings.acquisition
            {
                let iteration = (self.x.len() + out.len()).max(2) as f64;
                let mut tries = 0;
                while gp.predict(&p).1 < exploration_ratio * gp.noise_std() && tries < 3 {
                    match gp.with_noise_scaled(iteration) {
                        Some(g) => p = canon(&self.maximise(&g, best, &zlo, &zhi, &zc, &canon)),
                        None => break,
                    }
                    tries += 1;
                }
            }
            let (m, _) = gp.predict(&p);
            if let Some(g) = gp.with_observation(&p, m) {
                gp = g;
            }
            // The representative in cube coordinates: rescaling could move a point on a
            // face off it by a rounding error, which the map near u_i = 1 magnifies.
            out.push(self.representative(unscale(&p)));
            self.proposals += 1;
        }
        out
    }

    /// The representative of cube point `u` (itself without a canonical map).
    fn representative(&self, u: Vec<f64>) -> Vec<f64> {
        match self.canonical {
            Some(f) => f(&u),
            None => u,
        }
    }

    /// The side of the trust region, once the local phase has started.
    pub fn trust_length(&self) -> Option<f64> {
        self.region.as_ref().map(|r| r.length)
    }

    /// The acquisition's best point in the box `[lo, hi]`, starting local searches from the
    /// best random candidates and from `incumbent`; the acquisition at `p` is scored at
    /// `canon(p)`.
    fn maximise(
        &mut self,
        gp: &Gp,
        best: f64,
        lo: &[f64],
        hi: &[f64],
        incumbent: &[f64],
        canon: &dyn Fn(&[f64]) -> Vec<f64>,
    ) -> Vec<f64> {
        let acq = self.settings.acquisition;
        let d = self.dim;
        let mut scored: Vec<(f64, Vec<f64>)> = (0..self.settings.candidates)
            .map(|_| {
                let p: Vec<f64> = (0..d)
                    .map(|j| lo[j] + self.rng.uniform() * (hi[j] - lo[j]))
                    .collect();
                let (m, s) = gp.predict(&canon(&p));
                (score(acq, m, s, best), p)
            })
            .collect();
        scored.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut starts: Vec<Vec<f64>> = scored
            .iter()
            .take(self.settings.local_starts)
            .map(|s| s.1.clone())
            .collect();
        starts.push(incumbent.to_vec());
        let mut winner = (
            f64::INFINITY,
            scored.first().map(|s| s.1.clone()).unwrap_or(vec![0.5; d]),
        );
        for s in starts {
            let mut f = |p: &[f64]| {
                let (m, sd) = gp.predict(&canon(p));
                score(acq, m, sd, best)
            };
            let (p, v) = minimize(&mut f, &s, lo, hi, 0.05, 40 * (d + 1));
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

    #[test]
    fn a_collapsed_trust_region_hands_over_to_the_global_phase() {
        let mut bo = BayesOpt::new(
            2,
            BayesSettings {
                initial_points: 4,
                seed: 5,
                trust_region: Some(TrustRegionSettings {
                    after: 4,
                    initial_length: 0.2,
                    min_length: 0.05,
                    failure_tolerance: 1,
                    min_fit_points: 4,
                    ..Default::default()
                }),
                ..Default::default()
            },
        );
        // A bowl, then a flat plateau: nothing improves once the local phase starts.
        let f = |p: &[f64]| ((p[0] - 0.3).powi(2) + (p[1] - 0.6).powi(2)).min(0.05);
        for p in bo.ask(4) {
            let y = f(&p);
            bo.tell(p, y);
        }
        assert_eq!(bo.trust_length(), None, "the initial design is global");
        let mut lengths = Vec::new();
        for _ in 0..6 {
            for p in bo.ask(1) {
                bo.tell(p, 1.0);
            }
            lengths.push(bo.trust_length());
        }
        // 0.2 on entry, halved at each failure to the smallest side, which fails once
        // more and collapses at once: the optimiser is global again (no region).
        assert_eq!(
            lengths,
            vec![Some(0.2), Some(0.1), Some(0.05), None, None, None],
            "trust-region sides"
        );
        // A clear improvement starts a fresh region around the new best point.
        let p = bo.ask(1).remove(0);
        bo.tell(p, -1.0);
        bo.ask(1);
        assert_eq!(bo.trust_length(), Some(0.2));
    }

    #[test]
    fn proposals_on_a_collapsing_face_are_its_representative() {
        let mut bo =
            BayesOpt::new(3, BayesSettings::default()).with_canonical(crate::simplex::canonical);
        for _ in 0..20 {
            for p in bo.ask(2) {
                // Lowest towards the face u_1 = 1 (the vertex w_1 = 1).
                let y = 1.0 - p[0];
                if p[0] >= 1.0 {
                    assert!(p[1..].iter().all(|&v| v == 0.0), "{p:?}");
                }
                bo.tell(p, y);
            }
        }
        let (x, _) = bo.best().unwrap();
        assert!(x[0] > 0.95, "{x:?}");
    }
}
