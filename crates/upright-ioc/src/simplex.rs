//! Weights on the simplex from free coordinates in the unit cube, with no wasted volume.
//!
//! `d` weights with `w ≥ 0` and `Σ w = 1` are reached from `d - 1` coordinates
//! `u ∈ [0, 1]^{d-1}` by stick breaking with Beta(1, d-i) inverse transforms:
//! `v_i = 1 - (1 - u_i)^{1/(d-i)}`, `w_i = v_i (1 - Σ_{j<i} w_j)`, `w_d` the remainder.
//! The map is a bijection from the open cube onto the open simplex and carries the
//! uniform measure of the cube to the uniform measure of the simplex, so a space-filling
//! design in the cube is space filling on the simplex and no proposal is ever infeasible.

/// Weights (`u.len() + 1` of them) for cube coordinates `u` (each clamped to `[0, 1]`).
pub fn to_simplex(u: &[f64]) -> Vec<f64> {
    let d = u.len() + 1;
    let mut w = Vec::with_capacity(d);
    let mut rest = 1.0;
    for (i, &ui) in u.iter().enumerate() {
        let ui = ui.clamp(0.0, 1.0);
        let v = 1.0 - (1.0 - ui).powf(1.0 / (d - 1 - i) as f64);
        let wi = v * rest;
        w.push(wi);
        rest -= wi;
    }
    w.push(rest.max(0.0));
    w
}

/// The representative of the cube points that [`to_simplex`] sends to the same weights
/// (`from_simplex(to_simplex(u))`, without its rounding): `u` clamped to the cube, and
/// from the first face `u_i = 1` on (weight `i` takes everything left) the later
/// coordinates set to 0.
pub fn canonical(u: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = u.iter().map(|x| x.clamp(0.0, 1.0)).collect();
    if let Some(i) = out.iter().position(|&x| x >= 1.0) {
        out[i + 1..].iter_mut().for_each(|x| *x = 0.0);
    }
    out
}

/// Cube coordinates of weights `w` (normalised to sum 1 first): the inverse of [`to_simplex`].
pub fn from_simplex(w: &[f64]) -> Vec<f64> {
    let d = w.len();
    let total: f64 = w.iter().map(|v| v.max(0.0)).sum();
    let mut rest = 1.0;
    let mut u = Vec::with_capacity(d.saturating_sub(1));
    for (i, &wi) in w.iter().take(d.saturating_sub(1)).enumerate() {
        let wi = wi.max(0.0) / total;
        let v = if rest > 0.0 {
            (wi / rest).clamp(0.0, 1.0)
        } else {
            0.0
        };
        u.push(1.0 - (1.0 - v).powf((d - 1 - i) as f64));
        rest -= wi;
    }
    u
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    #[test]
    fn canonical_is_the_identity_inside_and_collapses_faces() {
        let u = [0.3, 0.7, 0.2, 0.9];
        let c = canonical(&u);
        assert!(
            u.iter().zip(&c).all(|(a, b)| (a - b).abs() < 1e-12),
            "{c:?}"
        );
        // On the face u_1 = 1 every point is the vertex w = (1, 0, 0, 0, 0).
        let a = canonical(&[1.0, 0.3, 0.8, 0.1]);
        let b = canonical(&[1.0, 0.9, 0.0, 0.5]);
        assert_eq!(a, b);
        assert_eq!(to_simplex(&a), vec![1.0, 0.0, 0.0, 0.0, 0.0]);
        // On u_2 = 1 the first coordinate is kept.
        let e = canonical(&[0.4, 1.0, 0.6, 0.6]);
        assert!((e[0] - 0.4).abs() < 1e-12 && e[1] == 1.0 && e[2] == 0.0 && e[3] == 0.0);
    }

    #[test]
    fn round_trip_and_feasible() {
        let mut r = Rng::new(3);
        for _ in 0..100 {
            let u: Vec<f64> = (0..3).map(|_| r.uniform()).collect();
            let w = to_simplex(&u);
            assert_eq!(w.len(), 4);
            assert!(w.iter().all(|&x| x >= 0.0));
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            let back = from_simplex(&w);
            for (a, b) in u.iter().zip(&back) {
                assert!((a - b).abs() < 1e-9, "{a} vs {b}");
            }
        }
    }

    #[test]
    fn uniform_cube_gives_uniform_simplex() {
        // Under the uniform distribution on the 3-simplex (d = 4) each weight has mean 1/4
        // and P(w_1 > 1/2) = (1/2)^3.
        let mut r = Rng::new(11);
        let n = 200_000;
        let mut mean = [0.0; 4];
        let mut above = 0usize;
        for _ in 0..n {
            let u: Vec<f64> = (0..3).map(|_| r.uniform()).collect();
            let w = to_simplex(&u);
            for i in 0..4 {
                mean[i] += w[i] / n as f64;
            }
            if w[0] > 0.5 {
                above += 1;
            }
        }
        for m in mean {
            assert!((m - 0.25).abs() < 3e-3, "{mean:?}");
        }
        assert!((above as f64 / n as f64 - 0.125).abs() < 3e-3);
    }
}
