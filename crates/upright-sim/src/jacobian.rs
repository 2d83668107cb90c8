//! Exact Jacobians from forward-mode dual numbers, seeded in chunks of [`CHUNK`]
//! directions, so a function of any number of inputs runs in one fixed dual type.

use num_dual::DualSVec64;
use upright_model::Scalar;

/// Directions per dual evaluation.
pub const CHUNK: usize = 6;

/// The dual type of one chunk.
pub type Dual = DualSVec64<CHUNK>;

/// Value and Jacobian (`jac[i][j] = ∂y_i/∂x_j`) of `f` at `x`; `f` maps `x.len()` duals
/// to `m` duals (`m` fixed across calls). `f` is called once per chunk of inputs.
pub fn jacobian(x: &[f64], mut f: impl FnMut(&[Dual]) -> Vec<Dual>) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = x.len();
    let mut value = Vec::new();
    let mut jac: Vec<Vec<f64>> = Vec::new();
    let mut start = 0;
    loop {
        let xs: Vec<Dual> = x
            .iter()
            .enumerate()
            .map(|(j, &v)| {
                if j >= start && j < start + CHUNK {
                    Dual::from_re(v).derivative(j - start)
                } else {
                    Dual::from_re(v)
                }
            })
            .collect();
        let y = f(&xs);
        if start == 0 {
            value = y.iter().map(Scalar::value).collect();
            jac = vec![vec![0.0; n]; y.len()];
        }
        for (row, yi) in jac.iter_mut().zip(&y) {
            if let Some(d) = yi.eps.0.as_ref() {
                for k in 0..CHUNK.min(n.saturating_sub(start)) {
                    row[start + k] = d[k];
                }
            }
        }
        start += CHUNK;
        if start >= n {
            break;
        }
    }
    (value, jac)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_analytic_over_several_chunks() {
        let n = 2 * CHUNK + 1;
        let x: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 + 0.3).collect();
        let (v, j) = jacobian(&x, |x| {
            vec![
                x.iter().fold(Dual::from_re(0.0), |s, &xi| s + xi * xi),
                x[0] * x[n - 1],
            ]
        });
        assert!((v[1] - x[0] * x[n - 1]).abs() < 1e-15);
        for (k, xk) in x.iter().enumerate() {
            assert!((j[0][k] - 2.0 * xk).abs() < 1e-14);
        }
        assert!((j[1][0] - x[n - 1]).abs() < 1e-15 && (j[1][n - 1] - x[0]).abs() < 1e-15);
        assert_eq!(j[1][1], 0.0);
    }
}
