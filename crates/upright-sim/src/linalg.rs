//! Small dense linear algebra in `f64`: LU with partial pivoting and the eigenvalues of a
//! symmetric matrix (cyclic Jacobi). The systems here have at most a few dozen unknowns.

/// A square matrix, row-major.
pub type Matrix = Vec<Vec<f64>>;

/// LU factors of a square matrix (`P A = L U`, unit lower `L`), stored in place.
#[derive(Clone, Debug)]
pub struct Lu {
    a: Matrix,
    perm: Vec<usize>,
}

impl Lu {
    /// Factor `a`; `None` if a pivot is zero or not finite (singular matrix).
    pub fn new(mut a: Matrix) -> Option<Self> {
        let n = a.len();
        let mut perm: Vec<usize> = (0..n).collect();
        for k in 0..n {
            let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
            let piv = a[p][k];
            if piv == 0.0 || !piv.is_finite() {
                return None;
            }
            a.swap(k, p);
            perm.swap(k, p);
            let (top, bottom) = a.split_at_mut(k + 1);
            let pivot_row = &top[k];
            for row in bottom.iter_mut() {
                let factor = row[k] / piv;
                row[k] = factor;
                for (x, &p) in row[k + 1..].iter_mut().zip(&pivot_row[k + 1..]) {
                    *x -= factor * p;
                }
            }
        }
        Some(Self { a, perm })
    }

    /// Solve `A x = b`.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let n = self.a.len();
        let mut x: Vec<f64> = self.perm.iter().map(|&i| b[i]).collect();
        for i in 0..n {
            let s: f64 = (0..i).map(|j| self.a[i][j] * x[j]).sum();
            x[i] -= s;
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| self.a[i][j] * x[j]).sum();
            x[i] = (x[i] - s) / self.a[i][i];
        }
        x
    }
}

/// Eigenvalues (ascending) and eigenvectors (columns of the returned matrix, in the same
/// order) of the symmetric part `(A + Aᵀ)/2` of `a`, by cyclic Jacobi rotations.
pub fn symmetric_eigen(a: &Matrix) -> (Vec<f64>, Matrix) {
    let n = a.len();
    let mut m: Matrix = (0..n)
        .map(|i| (0..n).map(|j| 0.5 * (a[i][j] + a[j][i])).collect())
        .collect();
    let mut v: Matrix = (0..n)
        .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
        .collect();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[i][j] * m[i][j])
            .sum();
        let diag: f64 = (0..n).map(|i| m[i][i] * m[i][i]).sum();
        if off <= 1e-30 * diag.max(f64::MIN_POSITIVE) {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if m[p][q] == 0.0 {
                    continue;
                }
                let theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for row in m.iter_mut() {
                    let (mkp, mkq) = (row[p], row[q]);
                    row[p] = c * mkp - s * mkq;
                    row[q] = s * mkp + c * mkq;
                }
                let (top, bottom) = m.split_at_mut(q);
                for (x, y) in top[p].iter_mut().zip(bottom[0].iter_mut()) {
                    let (mpk, mqk) = (*x, *y);
                    *x = c * mpk - s * mqk;
                    *y = s * mpk + c * mqk;
                }
                for row in v.iter_mut() {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = c * vp - s * vq;
                    row[q] = s * vp + c * vq;
                }
            }
        }
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| m[i][i].total_cmp(&m[j][j]));
    let values = order.iter().map(|&i| m[i][i]).collect();
    let vectors = (0..n)
        .map(|r| order.iter().map(|&i| v[r][i]).collect())
        .collect();
    (values, vectors)
}

/// Largest absolute entry of a vector (0 for an empty one).
pub fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lu_solves_with_pivoting() {
        let a = vec![
            vec![0.0, 2.0, 1.0],
            vec![1.0, 1.0, 0.0],
            vec![3.0, 0.0, 1.0],
        ];
        let x = [1.0, -2.0, 0.5];
        let b: Vec<f64> = a
            .iter()
            .map(|r| r.iter().zip(&x).map(|(a, x)| a * x).sum())
            .collect();
        let lu = Lu::new(a).map(|lu| lu.solve(&b));
        let got = lu.unwrap_or_default();
        assert_eq!(got.len(), 3);
        for (g, e) in got.iter().zip(x) {
            assert!((g - e).abs() < 1e-14, "{got:?}");
        }
        assert!(Lu::new(vec![vec![1.0, 2.0], vec![2.0, 4.0]]).is_none());
    }

    #[test]
    fn jacobi_eigenvalues() {
        let a = vec![
            vec![2.0, 1.0, 0.0],
            vec![1.0, 2.0, 0.0],
            vec![0.0, 0.0, -1.0],
        ];
        let (w, v) = symmetric_eigen(&a);
        for (g, e) in w.iter().zip([-1.0, 1.0, 3.0]) {
            assert!((g - e).abs() < 1e-12, "{w:?}");
        }
        // A v = w v for the largest.
        let col: Vec<f64> = v.iter().map(|r| r[2]).collect();
        for i in 0..3 {
            let av: f64 = (0..3).map(|j| a[i][j] * col[j]).sum();
            assert!((av - 3.0 * col[i]).abs() < 1e-12);
        }
    }
}
