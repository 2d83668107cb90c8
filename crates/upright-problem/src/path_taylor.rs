//! Muscle path values carried into any scalar by their Taylor expansion in the
//! generalised coordinates.
//!
//! A path's length depends on the coordinates `q` only (its lengthening speed is
//! `Σ_j ∂L/∂q_j u_j`), but it is by far the dearest part of a muscle-driven point: wrapping
//! over cylinders in nested dual numbers. The optimal-control layer evaluates each point
//! several times per iteration in dual numbers of at most second order (`DualSVec64`
//! for Jacobians, `HyperDualSVec64` for Hessians). For those, the second-order Taylor
//! expansion of the moment arms about the point's real `q` is exact: the perturbation
//! `δ = q - q₀` has no real part, and any product of three such perturbations vanishes
//! (ε₁² = ε₂² = 0). So the coefficients — moment arms and their first and second
//! derivatives, i.e. up to the third derivatives of the length — are computed once per
//! point in `f64` (passes of the lengths in `HyperHyperDual64`), cached by
//! the bits of `q`, and lifted into whatever scalar the caller uses. In `f64` only the
//! values are needed and the cache is bypassed.
//!
//! The lift is **not** exact for scalars of third or higher order (`Dual3`,
//! `HyperHyperDual`); the optimal-control layer uses none.

use crate::point_cache::PointCache;
use std::any::TypeId;
use upright_model::path::{muscle_lengths, PathValues};
use upright_model::Model;
use upright_scalar::num_dual::HyperHyperDual64;
use upright_scalar::Scalar;

/// Expansion coefficients of every muscle's path at one `q` (n independent coordinates,
/// m muscles).
#[derive(Debug, Clone, PartialEq)]
pub struct PathTaylor {
    /// The coordinates expanded about.
    pub q: Vec<f64>,
    /// Lengths (m), per muscle.
    pub lengths: Vec<f64>,
    /// Moment arms `[muscle][j] = -∂L/∂q_j`.
    pub moment_arms: Vec<Vec<f64>>,
    /// `[muscle][j][i] = ∂ moment_arm_j / ∂q_i` (empty in value-only expansions).
    pub first: Vec<Vec<Vec<f64>>>,
    /// `[muscle][j][i * n + k] = ∂² moment_arm_j / ∂q_i ∂q_k` (empty in value-only
    /// expansions).
    pub second: Vec<Vec<Vec<f64>>>,
}

/// Path values of every muscle in the caller's scalar.
#[derive(Debug, Clone)]
pub struct LiftedPaths<S> {
    /// Lengths (m).
    pub lengths: Vec<S>,
    /// Lengthening speeds (m/s).
    pub speeds: Vec<S>,
    /// Moment arms `[muscle][dof]`.
    pub moment_arms: Vec<Vec<S>>,
}

/// The Taylor coefficients of `model`'s paths at `q`: one pass of the lengths in
/// `HyperHyperDual64` (three first-order directions, eight plain numbers) per triple of
/// coordinates `i ≤ j ≤ k`, which gives `∂ᵢ∂ⱼ∂ₖL` and, along the way, every lower
/// derivative. On the squat model (3 coordinates: 10 passes) this took a fraction of
/// one `PathValues` pass in `HyperDualSVec64<3, 3>` (three passes in nested duals).
fn expand(model: &Model, q: &[f64]) -> PathTaylor {
    let n = q.len();
    let m = model.muscles.len();
    let mut lengths = vec![0.0; m];
    let mut g = vec![vec![0.0; n]; m];
    let mut h = vec![vec![0.0; n * n]; m];
    let mut t = vec![vec![0.0; n * n * n]; m];
    let mut qh = vec![HyperHyperDual64::from_re(0.0); n];
    for i in 0..n {
        for j in i..n {
            for k in j..n {
                for (l, v) in qh.iter_mut().enumerate() {
                    let mut d = HyperHyperDual64::from_re(q[l]);
                    if l == i {
                        d = d.derivative1();
                    }
                    if l == j {
                        d = d.derivative2();
                    }
                    if l == k {
                        d = d.derivative3();
                    }
                    *v = d;
                }
                let ls = muscle_lengths(model, &qh);
                for (mu, l) in ls.iter().enumerate() {
                    lengths[mu] = l.re;
                    g[mu][i] = l.eps1;
                    g[mu][j] = l.eps2;
                    g[mu][k] = l.eps3;
                    for (a, b, v) in [(i, j, l.eps1eps2), (i, k, l.eps1eps3), (j, k, l.eps2eps3)] {
                        h[mu][a * n + b] = v;
                        h[mu][b * n + a] = v;
                    }
                    let v = l.eps1eps2eps3;
                    for (a, b, c) in [
                        (i, j, k),
                        (i, k, j),
                        (j, i, k),
                        (j, k, i),
                        (k, i, j),
                        (k, j, i),
                    ] {
                        t[mu][(a * n + b) * n + c] = v;
                    }
                }
            }
        }
    }
    if n == 0 {
        lengths = muscle_lengths(model, &[0.0_f64; 0]);
    }
    PathTaylor {
        q: q.to_vec(),
        lengths,
        moment_arms: g
            .iter()
            .map(|row| row.iter().map(|v| -v).collect())
            .collect(),
        first: (0..m)
            .map(|mu| {
                (0..n)
                    .map(|jj| (0..n).map(|ii| -h[mu][jj * n + ii]).collect())
                    .collect()
            })
            .collect(),
        second: (0..m)
            .map(|mu| {
                (0..n)
                    .map(|jj| {
                        t[mu][jj * n * n..(jj + 1) * n * n]
                            .iter()
                            .map(|v| -v)
                            .collect()
                    })
                    .collect()
            })
            .collect(),
    }
}

impl PathTaylor {
    /// Values only (no derivative coefficients), in `f64`.
    pub fn values(model: &Model, q: &[f64]) -> Self {
        let pv = PathValues::new(model, q, &vec![0.0; q.len()]);
        Self {
            q: q.to_vec(),
            lengths: pv.lengths,
            moment_arms: pv.moment_arms,
            first: Vec::new(),
            second: Vec::new(),
        }
    }

    /// Values and coefficients up to the second derivatives of the moment arms
    /// (`n(n+1)(n+2)/6` passes of the path lengths for `n` coordinates).
    pub fn full(model: &Model, q: &[f64]) -> Self {
        expand(model, q)
    }

    /// The paths at `q` (whose real parts are [`PathTaylor::q`]) and speeds `u`, in `S`.
    pub fn lift<S: Scalar>(&self, q: &[S], u: &[S]) -> LiftedPaths<S> {
        let n = q.len();
        let m = self.lengths.len();
        let d: Vec<S> = q.iter().zip(&self.q).map(|(&a, &b)| a - b).collect();
        let higher = !self.first.is_empty();
        let mut lengths = Vec::with_capacity(m);
        let mut speeds = Vec::with_capacity(m);
        let mut moment_arms = Vec::with_capacity(m);
        for k in 0..m {
            let mut row = Vec::with_capacity(n);
            let mut length = S::cst(self.lengths[k]);
            for j in 0..n {
                let mut ma = S::cst(self.moment_arms[k][j]);
                if higher {
                    let f = &self.first[k][j];
                    let s = &self.second[k][j];
                    let mut lin = S::cst(0.0);
                    for i in 0..n {
                        let mut inner = S::cst(f[i]);
                        for l in 0..n {
                            let c = s[i * n + l];
                            if c != 0.0 {
                                inner += d[l] * (0.5 * c);
                            }
                        }
                        lin += d[i] * inner;
                    }
                    ma += lin;
                    // L = L0 - Σ_j ma0_j δ_j - ½ Σ_ij ∂_i ma_j δ_i δ_j (exact to second
                    // order).
                    let mut quad = S::cst(self.moment_arms[k][j]);
                    for i in 0..n {
                        if f[i] != 0.0 {
                            quad += d[i] * (0.5 * f[i]);
                        }
                    }
                    length -= d[j] * quad;
                }
                row.push(ma);
            }
            let speed = row
                .iter()
                .zip(u)
                .fold(S::cst(0.0), |acc, (&ma, &uj)| acc - ma * uj);
            lengths.push(length);
            speeds.push(speed);
            moment_arms.push(row);
        }
        LiftedPaths {
            lengths,
            speeds,
            moment_arms,
        }
    }
}

/// Taylor coefficients cached by the bits of `q`, shared by the threads evaluating
/// points.
#[derive(Debug, Default)]
pub struct PathCache {
    map: PointCache<PathTaylor>,
}

impl Clone for PathCache {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl PathCache {
    /// The paths of `model` at `q` and `u` in `S`: directly in `f64`, through the cached
    /// expansion otherwise (see the module docs).
    pub fn paths<S: Scalar>(&self, model: &Model, q: &[S], u: &[S]) -> LiftedPaths<S> {
        let q0: Vec<f64> = q.iter().map(Scalar::value).collect();
        if TypeId::of::<S>() == TypeId::of::<f64>() {
            return PathTaylor::values(model, &q0).lift(q, u);
        }
        let taylor = self.map.get_or_build(&q0, || PathTaylor::full(model, &q0));
        taylor.lift(q, u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use upright_model::{read_file, ReadOptions};
    use upright_scalar::num_dual::{DualSVec64, HyperDualSVec64};

    fn squat() -> Option<Model> {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/models/squatToStand_3dof9musc.osim"
        );
        std::path::Path::new(path)
            .exists()
            .then(|| read_file(path, ReadOptions::default()).ok())
            .flatten()
    }

    /// Lifted values equal the paths evaluated directly in the same scalar: first
    /// derivatives (Jacobians) and second derivatives (Hessians), at a wrapped pose.
    #[test]
    fn lift_is_exact_to_second_order() {
        let Some(model) = squat() else { return };
        let q0 = [-1.1, -1.3, 0.25];
        let u0 = [0.7, -1.2, 0.4];
        let cache = PathCache::default();
        // Jacobian scalar: directions q0, q1, q2, u0, u1, u2 (six of eight).
        let seed = |v: f64, i: usize| DualSVec64::<8>::from_re(v).derivative(i);
        let q: Vec<_> = q0.iter().enumerate().map(|(i, &v)| seed(v, i)).collect();
        let u: Vec<_> = u0
            .iter()
            .enumerate()
            .map(|(i, &v)| seed(v, i + 3))
            .collect();
        let lifted = cache.paths(&model, &q, &u);
        let direct = PathValues::new(&model, &q, &u);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-10 * (1.0 + b.abs());
        let de = |d: &DualSVec64<8>| d.eps.0.map_or([0.0; 8], |m| std::array::from_fn(|i| m[i]));
        for k in 0..model.muscles.len() {
            assert!(close(lifted.lengths[k].re, direct.lengths[k].re));
            for (a, b) in de(&lifted.lengths[k]).iter().zip(de(&direct.lengths[k])) {
                assert!(close(*a, b), "length derivative {a} vs {b}");
            }
            for (a, b) in de(&lifted.speeds[k]).iter().zip(de(&direct.speeds[k])) {
                assert!(close(*a, b), "speed derivative {a} vs {b}");
            }
            for j in 0..3 {
                let (a, b) = (&lifted.moment_arms[k][j], &direct.moment_arms[k][j]);
                assert!(close(a.re, b.re));
                for (x, y) in de(a).iter().zip(de(b)) {
                    assert!(close(*x, y), "moment arm derivative {x} vs {y}");
                }
            }
        }
        // Hessian scalar: second derivatives in q0..q2 (eps1) × q0..q2, u (eps2).
        let h = |v: f64, i: Option<usize>, j: Option<usize>| {
            let mut d = HyperDualSVec64::<4, 4>::from_re(v);
            if let Some(i) = i {
                d = d.derivative1(i);
            }
            if let Some(j) = j {
                d = d.derivative2(j);
            }
            d
        };
        let q: Vec<_> = (0..3).map(|i| h(q0[i], Some(i), Some(i))).collect();
        let u: Vec<_> = (0..3)
            .map(|i| h(u0[i], None, if i == 0 { Some(3) } else { None }))
            .collect();
        let lifted = cache.paths(&model, &q, &u);
        let direct = PathValues::new(&model, &q, &u);
        let hess = |d: &HyperDualSVec64<4, 4>| {
            d.eps1eps2
                .0
                .map_or([0.0; 16], |m| std::array::from_fn(|i| m[(i / 4, i % 4)]))
        };
        for k in 0..model.muscles.len() {
            for (a, b) in hess(&lifted.lengths[k])
                .iter()
                .zip(hess(&direct.lengths[k]))
            {
                assert!(close(*a, b), "length second derivative {a} vs {b}");
            }
            for (a, b) in hess(&lifted.speeds[k]).iter().zip(hess(&direct.speeds[k])) {
                assert!(close(*a, b), "speed second derivative {a} vs {b}");
            }
            for j in 0..3 {
                let (a, b) = (&lifted.moment_arms[k][j], &direct.moment_arms[k][j]);
                for (x, y) in hess(a).iter().zip(hess(b)) {
                    assert!(close(*x, y), "moment arm second derivative {x} vs {y}");
                }
            }
        }
        // In f64 the values are the paths' own.
        let lifted = cache.paths(&model, &q0, &u0);
        let direct = PathValues::new(&model, &q0, &u0);
        assert_eq!(lifted.lengths, direct.lengths);
    }
}
