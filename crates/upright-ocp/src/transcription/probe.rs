//! Probing the problem functions for sparsity: which local variables each point's
//! outputs depend on, the Hessian block plans and the tape's directions.

use super::*;

/// A point's Jacobian (`outputs × variables`) and Hessian (`variables × variables`)
/// patterns, row-major.
pub(super) type LocalPatterns = (Vec<bool>, Vec<bool>);

impl<F: OcpFunctions> Transcription<F> {
    /// The bounds of a point's local variables, in their order: states, controls,
    /// parameters, then the free initial and final times.
    fn local_bounds(&self) -> Vec<Bounds> {
        let (d, spec) = (self.dims, self.ocp.spec());
        let mut bounds: Vec<Bounds> = spec.states.iter().map(|s| s.bounds).collect();
        bounds.extend(spec.controls.iter().map(|c| c.bounds));
        bounds.extend(spec.parameters.iter().map(|p| p.bounds));
        if d.t0_free {
            bounds.push(spec.initial_time);
        }
        if d.tf_free {
            bounds.push(spec.final_time);
        }
        bounds
    }

    /// The set-up's probe points: at the first, middle and last grid points, two points
    /// drawn inside the variable bounds by a seeded generator (each with random positive
    /// output weights for the Lagrangian's Hessian) and one at fixed, different fractions
    /// of each variable's range (weights 1).
    fn setup_probes(&self) -> Vec<(usize, Vec<f64>, Vec<f64>)> {
        let no = self.dims.no_point();
        let bounds = self.local_bounds();
        let npts = self.grid.len();
        let inside = |b: &Bounds, u: f64| match (b.lower.is_finite(), b.upper.is_finite()) {
            (true, true) => b.lower + u * (b.upper - b.lower),
            (true, false) => b.lower + u,
            (false, true) => b.upper - u,
            (false, false) => 2.0 * u - 1.0,
        };
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut r = move || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut probes = Vec::new();
        for k in [0, npts / 2, npts.saturating_sub(1)] {
            for _ in 0..2 {
                let z: Vec<f64> = bounds.iter().map(|b| inside(b, 0.15 + 0.7 * r())).collect();
                let w: Vec<f64> = (0..no).map(|_| 0.5 + r()).collect();
                probes.push((k, z, w));
            }
        }
        if npts > 0 {
            for (k, t) in [(0, 0.5), (npts / 2, 0.29), (npts - 1, 0.71)] {
                let z: Vec<f64> = bounds
                    .iter()
                    .enumerate()
                    .map(|(a, b)| inside(b, (t + 0.137 * a as f64).fract()))
                    .collect();
                probes.push((k, z, vec![1.0; no]));
            }
        }
        probes
    }

    /// The one probing pass of the set-up, over [`Self::setup_probes`]: the dependence of
    /// the point's outputs on its local variables (NaN-seeded, so a derivative that
    /// happens to vanish at a probe point still counts; see [`mark_dependence`]), whose
    /// first `nx` rows are the dynamics', and with `hessians` the structural pattern of
    /// the point Lagrangian's Hessian (the union of its nonzero or NaN entries). Defect rows
    /// then carry only the columns their dynamics touch: for the implicit multibody form
    /// `f = (q̇, q̈)` three or four per point instead of every local variable, which keeps
    /// the KKT matrix sparse.
    pub(super) fn probe_patterns(&self, hessians: bool) -> (Vec<bool>, Option<LocalPatterns>) {
        let d = self.dims;
        let (nz, no) = (d.nz_point(), d.no_point());
        let mut jac_nz = vec![false; no * nz];
        let mut hes_nz = vec![false; nz * nz];
        if nz == 0 {
            return (vec![false; d.nx * nz], hessians.then_some((jac_nz, hes_nz)));
        }
        let mut hes = vec![0.0; nz * nz];
        for (k, z, w) in self.setup_probes() {
            mark_dependence(&self.point_fn(k), &z, &mut jac_nz);
            if hessians {
                let lag = PointLagrangian {
                    point: self.point_fn(k),
                    alpha: &w,
                    beta: &w,
                };
                hes.iter_mut().for_each(|v| *v = 0.0);
                hessian(&lag, &z, &mut hes);
                mark_pattern(&hes, &mut hes_nz);
            }
        }
        let dynamics = jac_nz[..d.nx * nz].to_vec();
        (dynamics, hessians.then_some((jac_nz, hes_nz)))
    }

    /// Probe points for the structure of the point Hessians: the first, middle and last
    /// points of `x` and perturbed copies of them.
    pub(super) fn probes(&self, x: &[f64]) -> Vec<(usize, Vec<f64>)> {
        let nz = self.dims.nz_point();
        let npts = self.grid.len();
        let mut probes = Vec::new();
        for k in [0, npts / 2, npts.saturating_sub(1)] {
            let mut z = vec![0.0; nz];
            self.gather_point(x, k, &mut z);
            let mut seed = 0x9e37_79b9_7f4a_7c15_u64 ^ k as u64;
            let mut r = || {
                seed = seed
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            };
            let moved: Vec<f64> = z
                .iter()
                .map(|&v| v * (1.0 + 0.1 * r()) + 0.05 * r())
                .collect();
            probes.push((k, z));
            probes.push((k, moved));
        }
        probes
    }

    /// The union over the probe points of `x` of the patterns of output group `g`'s
    /// point Hessian (every output of the group weighted 1), each Hessian computed by
    /// `hessian(lagrangian, z, h)`.
    pub(super) fn group_pattern(
        &self,
        probes: &[(usize, Vec<f64>)],
        g: usize,
        hessian: impl Fn(&PointLagrangian<'_, '_, F>, &[f64], &mut [f64]),
    ) -> Vec<bool> {
        let (nz, no) = (self.dims.nz_point(), self.dims.no_point());
        let mut w = vec![0.0; no];
        for i in self.group_range(g) {
            w[i] = 1.0;
        }
        let mut pattern = vec![false; nz * nz];
        let mut h = vec![0.0; nz * nz];
        for (k, z) in probes {
            let mut point = self.point_fn(*k);
            point.parts = Parts::only(g);
            let lag = PointLagrangian {
                point,
                alpha: &w,
                beta: &w,
            };
            h.iter_mut().for_each(|v| *v = 0.0);
            hessian(&lag, z, &mut h);
            mark_pattern(&h, &mut pattern);
        }
        pattern
    }

    /// Block plans of the point Hessian per output group, from the union of dense
    /// Hessians at the probe points of `x`.
    pub(super) fn make_plans(&self, x: &[f64]) -> [HessianPlan; 3] {
        let nz = self.dims.nz_point();
        let probes = self.probes(x);
        std::array::from_fn(|g| {
            let pattern = self.group_pattern(&probes, g, |lag, z, h| {
                hessian(lag, z, h);
            });
            HessianPlan::from_pattern(nz, &pattern)
        })
    }

    /// The tape sweeps' directions: a vertex cover of the union of every output group's
    /// point-Hessian pattern at the probe points of `x` (each found with every direction).
    pub(super) fn make_tape_directions(&self, x: &[f64]) -> tape::Directions {
        let nz = self.dims.nz_point();
        let probes = self.probes(x);
        let all = tape::Directions::all(nz);
        let mut pattern = vec![false; nz * nz];
        for g in 0..3 {
            let p = self.group_pattern(&probes, g, |lag, z, h| {
                tape::add_hessian(lag, z, &all, h);
            });
            pattern.iter_mut().zip(p).for_each(|(a, b)| *a |= b);
        }
        tape::Directions::cover(nz, &pattern)
    }
}
