//! Inverse dynamics carried into any scalar of at most second order by its Taylor
//! expansion, as [`crate::path_taylor`] does for muscle paths.
//!
//! Profiled on the squat model (BENCHMARKS.md), one Hessian pass of the muscle-driven
//! path constraints in `HyperDualSVec64<10, 10>` took 503 µs, 408 µs of them in inverse
//! dynamics: every body's kinematics and wrench in 121-component duals, three such
//! passes per point and iteration. Its second-order Taylor coefficients in
//! `(q, u, u̇)` cost one pass of plain `HyperDual64` numbers (four components) per pair of
//! inputs, skipping the `u̇`-`u̇` pairs (inverse dynamics is linear in the accelerations:
//! `M(q) u̇ + c(q, u)`); they are computed once per point, cached by the bits of the
//! inputs, and lifted exactly (no product of three perturbations survives in a
//! second-order dual). In `f64` the cache is bypassed. Controls (actuator forces) are not
//! part of the expansion: callers with actuators evaluate inverse dynamics directly.

use crate::point_cache::PointCache;
use std::any::TypeId;
use upright_model::dynamics::{inverse_dynamics, ForceSet};
use upright_model::Model;
use upright_scalar::num_dual::HyperDual64;
use upright_scalar::Scalar;

/// Second-order expansion of the generalised forces at one `(q, u, u̇)`.
#[derive(Debug, Clone, PartialEq)]
pub struct InverseDynamicsTaylor {
    /// The inputs expanded about: `q`, then `u`, then `u̇` (3n values).
    pub z: Vec<f64>,
    /// Generalised forces, per coordinate.
    pub value: Vec<f64>,
    /// `[dof][i] = ∂τ/∂z_i`.
    pub gradient: Vec<Vec<f64>>,
    /// `[dof][i * 3n + j] = ∂²τ/∂z_i ∂z_j` (upper triangle, `i ≤ j`).
    pub hessian: Vec<Vec<f64>>,
}

impl InverseDynamicsTaylor {
    /// The expansion of `model`'s inverse dynamics (gravity, contact, passive forces; no
    /// actuators) at `q`, `u`, `udot`.
    pub fn new(model: &Model, q: &[f64], u: &[f64], udot: &[f64]) -> Self {
        let n = q.len();
        let nz = 3 * n;
        let z: Vec<f64> = q.iter().chain(u).chain(udot).copied().collect();
        let mut out = Self {
            z: z.clone(),
            value: vec![0.0; n],
            gradient: vec![vec![0.0; nz]; n],
            hessian: vec![vec![0.0; nz * nz]; n],
        };
        if n == 0 {
            return out;
        }
        let mut zs: Vec<HyperDual64> = z.iter().map(|&v| HyperDual64::from_re(v)).collect();
        for i in 0..nz {
            for j in i..nz {
                if i >= 2 * n {
                    continue;
                }
                zs[i] = zs[i].derivative1();
                zs[j] = zs[j].derivative2();
                let id = inverse_dynamics(
                    model,
                    &zs[..n],
                    &zs[n..2 * n],
                    &zs[2 * n..],
                    None,
                    ForceSet::default(),
                );
                for (d, t) in id.generalized_forces.iter().enumerate() {
                    out.value[d] = t.re;
                    out.gradient[d][i] = t.eps1;
                    out.gradient[d][j] = t.eps2;
                    out.hessian[d][i * nz + j] = t.eps1eps2;
                }
                zs[i] = HyperDual64::from_re(z[i]);
                zs[j] = HyperDual64::from_re(z[j]);
            }
        }
        out
    }

    /// The generalised forces at `q`, `u`, `udot` (real parts equal to the expansion
    /// point) in `S`.
    pub fn lift<S: Scalar>(&self, q: &[S], u: &[S], udot: &[S]) -> Vec<S> {
        let nz = self.z.len();
        let d: Vec<S> = q
            .iter()
            .chain(u)
            .chain(udot)
            .zip(&self.z)
            .map(|(&a, &b)| a - b)
            .collect();
        let mut out: Vec<S> = self.value.iter().map(|&v| S::cst(v)).collect();
        for (o, g) in out.iter_mut().zip(&self.gradient) {
            for (gi, di) in g.iter().zip(&d) {
                if *gi != 0.0 {
                    *o += *di * *gi;
                }
            }
        }
        for i in 0..nz {
            for j in i..nz {
                if self.hessian.iter().all(|h| h[i * nz + j] == 0.0) {
                    continue;
                }
                let scale = if i == j { 0.5 } else { 1.0 };
                let p = d[i] * d[j];
                for (o, h) in out.iter_mut().zip(&self.hessian) {
                    let c = h[i * nz + j];
                    if c != 0.0 {
                        *o += p * (scale * c);
                    }
                }
            }
        }
        out
    }
}

/// Expansions cached by the bits of `(q, u, u̇)`, shared by the threads evaluating
/// points.
#[derive(Debug, Default)]
pub struct InverseDynamicsCache {
    map: PointCache<InverseDynamicsTaylor>,
}

impl Clone for InverseDynamicsCache {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl InverseDynamicsCache {
    /// `model`'s generalised forces (no actuators) at `q`, `u`, `udot` in `S`: directly in
    /// `f64`, through the cached expansion otherwise.
    pub fn generalized_forces<S: Scalar>(
        &self,
        model: &Model,
        q: &[S],
        u: &[S],
        udot: &[S],
    ) -> Vec<S> {
        if TypeId::of::<S>() == TypeId::of::<f64>() {
            return inverse_dynamics(model, q, u, udot, None, ForceSet::default())
                .generalized_forces;
        }
        let z: Vec<f64> = q.iter().chain(u).chain(udot).map(Scalar::value).collect();
        let n = q.len();
        let taylor = self.map.get_or_build(&z, || {
            InverseDynamicsTaylor::new(model, &z[..n], &z[n..2 * n], &z[2 * n..])
        });
        taylor.lift(q, u, udot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use upright_model::{read_file, ReadOptions};
    use upright_scalar::num_dual::HyperDualSVec64;

    /// The lifted forces equal inverse dynamics evaluated in the same second-order
    /// scalar, values, gradients and Hessians, on the squat model (coupled patella).
    #[test]
    fn lift_is_exact_to_second_order() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/models/squatToStand_3dof9musc.osim"
        );
        let Ok(model) = read_file(path, ReadOptions::default()) else {
            return;
        };
        let z0 = [-1.1, -1.3, 0.25, 0.7, -1.2, 0.4, 3.0, -2.0, 5.0];
        type H = HyperDualSVec64<9, 9>;
        let z: Vec<H> = z0
            .iter()
            .enumerate()
            .map(|(i, &v)| H::from_re(v).derivative1(i).derivative2(i))
            .collect();
        let cache = InverseDynamicsCache::default();
        let lifted = cache.generalized_forces(&model, &z[..3], &z[3..6], &z[6..]);
        let direct = inverse_dynamics(
            &model,
            &z[..3],
            &z[3..6],
            &z[6..],
            None,
            ForceSet::default(),
        );
        for (a, b) in lifted.iter().zip(&direct.generalized_forces) {
            assert!((a.re - b.re).abs() < 1e-9 * (1.0 + b.re.abs()));
            let (ga, gb) = (a.eps1.0.unwrap(), b.eps1.0.unwrap());
            for i in 0..9 {
                assert!((ga[i] - gb[i]).abs() < 1e-9 * (1.0 + gb[i].abs()));
            }
            let (ha, hb) = (a.eps1eps2.0.unwrap(), b.eps1eps2.0.unwrap());
            for i in 0..9 {
                for j in 0..9 {
                    let (x, y) = (ha[(i, j)], hb[(i, j)]);
                    assert!(
                        (x - y).abs() < 1e-8 * (1.0 + y.abs()),
                        "({i}, {j}): {x} vs {y}"
                    );
                }
            }
        }
    }
}
