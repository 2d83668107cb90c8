//! How well a measured trajectory pins the objective weights: the local sensitivity of
//! the lower level's predicted trajectory to the weights, on the simplex.
//!
//! The weights live on `Σ w = 1`, so they can move only along the `d - 1` directions of
//! the simplex's tangent space. Along an orthonormal basis of that space (the Helmert
//! basis, [`tangent_basis`]) the caller's residual map `r(w)` (the prediction's
//! difference from the measurement, scaled so that `|r|` is the RMS over points and
//! signals) is differentiated by central differences, giving the Jacobian `J`
//! (`m × (d - 1)`). The eigen-decomposition of `JᵀJ` ([`symmetric_eigen`]) then gives, for
//! each direction in weight space, its singular value `s`: a unit step of the weights
//! along it changes the prediction by `s` in RMS. A small `s` is a direction the data
//! cannot see; the step whose change equals a noise level `σ` is `σ / s`.

/// An orthonormal basis of the tangent space `{v : Σ v = 0}` of the `d`-weight simplex
/// (`d - 1` vectors of length `d`): the Helmert basis, vector `k` proportional to
/// `(1, …, 1, -(k + 1), 0, …)` with `k + 1` ones.
pub fn tangent_basis(d: usize) -> Vec<Vec<f64>> {
    (1..d)
        .map(|k| {
            let norm = ((k * (k + 1)) as f64).sqrt();
            (0..d)
                .map(|i| match i.cmp(&k) {
                    std::cmp::Ordering::Less => 1.0 / norm,
                    std::cmp::Ordering::Equal => -(k as f64) / norm,
                    std::cmp::Ordering::Greater => 0.0,
                })
                .collect()
        })
        .collect()
}

/// Eigenvalues (descending) and unit eigenvectors (`vectors[k]` belongs to `values[k]`)
/// of the symmetric `n × n` matrix `a` (row-major), by cyclic Jacobi rotations.
pub fn symmetric_eigen(a: &[f64], n: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
    assert_eq!(a.len(), n * n, "symmetric_eigen: a is not {n} × {n}");
    let mut m = a.to_vec();
    let mut v = vec![0.0; n * n];
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    let scale = m
        .iter()
        .map(|x| x * x)
        .sum::<f64>()
        .sqrt()
        .max(f64::MIN_POSITIVE);
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[i * n + j] * m[i * n + j])
            .sum::<f64>()
            .sqrt();
        if off <= 1e-15 * scale {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = m[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                let theta = (m[q * n + q] - m[p * n + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (mkp, mkq) = (m[k * n + p], m[k * n + q]);
                    m[k * n + p] = c * mkp - s * mkq;
                    m[k * n + q] = s * mkp + c * mkq;
                }
                for k in 0..n {
                    let (mpk, mqk) = (m[p * n + k], m[q * n + k]);
                    m[p * n + k] = c * mpk - s * mqk;
                    m[q * n + k] = s * mpk + c * mqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[k * n + p], v[k * n + q]);
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| m[j * n + j].total_cmp(&m[i * n + i]));
    let values = order.iter().map(|&i| m[i * n + i]).collect();
    let vectors = order
        .iter()
        .map(|&i| (0..n).map(|k| v[k * n + i]).collect())
        .collect();
    (values, vectors)
}

/// One direction of weight space and how much the prediction sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Direction {
    /// A unit vector in weight space (its entries sum to zero).
    pub weights: Vec<f64>,
    /// The RMS change of the residual per unit step along `weights`.
    pub singular_value: f64,
}

/// The local sensitivity of a residual map at a weight vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// The weights it was computed at.
    pub at: Vec<f64>,
    /// The central-difference step along each basis vector.
    pub step: f64,
    /// The directions, most visible first.
    pub directions: Vec<Direction>,
}

impl Sensitivity {
    /// The relative weight error `|Δw| / |w|` of the step along the least visible
    /// direction whose RMS change equals `noise`: how far apart two weight vectors can
    /// be and still predict motions that differ by no more than the noise.
    pub fn indistinct_error(&self, noise: f64) -> f64 {
        let s = self
            .directions
            .last()
            .map_or(0.0, |d| d.singular_value)
            .max(f64::MIN_POSITIVE);
        noise / s / norm(&self.at)
    }

    /// For each weight, how far it can move with the prediction staying within `noise`
    /// along every direction: `√(Σ_k (noise / s_k · v_k,i)²)`, the half-width of the box
    /// around the ellipsoid `|J Δ| ≤ noise` in that weight (at most 1, the simplex's extent).
    pub fn indistinct_half_widths(&self, noise: f64) -> Vec<f64> {
        (0..self.at.len())
            .map(|i| {
                self.directions
                    .iter()
                    .map(|d| {
                        (noise / d.singular_value.max(f64::MIN_POSITIVE) * d.weights[i]).powi(2)
                    })
                    .sum::<f64>()
                    .sqrt()
                    .min(1.0)
            })
            .collect()
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The sensitivity of `residual` at weights `at` by central differences of `step` along
/// the simplex's tangent basis. `residual` returns the residual vector scaled so that
/// its Euclidean norm is the RMS it measures; the `2 (d - 1)` calls run on up to `jobs`
/// threads. Errors: a step that leaves the simplex (some `w_i < step · |b_k,i|` for a
/// basis vector `b_k`, so keep `step` below the smallest weight), an empty or non-finite
/// residual, and any error of `residual`, each with the weights it was called at.
pub fn sensitivity<F>(
    at: &[f64],
    step: f64,
    jobs: usize,
    residual: F,
) -> Result<Sensitivity, String>
where
    F: Fn(&[f64]) -> Result<Vec<f64>, String> + Sync,
{
    let d = at.len();
    if d < 2 {
        return Err(format!("sensitivity needs at least 2 weights, got {d}"));
    }
    if !step.is_finite() || step <= 0.0 {
        return Err(format!("sensitivity step {step} must be positive"));
    }
    let basis = tangent_basis(d);
    let reach = basis
        .iter()
        .flat_map(|b| b.iter().zip(at).map(|(bi, wi)| wi - step * bi.abs()))
        .fold(f64::INFINITY, f64::min);
    if reach < 0.0 {
        return Err(format!(
            "sensitivity step {step} leaves the simplex at weights {at:?}: give a step below the smallest weight"
        ));
    }
    let points: Vec<Vec<f64>> = basis
        .iter()
        .flat_map(|b| {
            [1.0, -1.0].map(|sign| {
                at.iter()
                    .zip(b)
                    .map(|(w, bi)| w + sign * step * bi)
                    .collect()
            })
        })
        .collect();
    let results = crate::parallel::map(&points, jobs.max(1), &|p: &Vec<f64>| residual(p));
    let mut values = Vec::with_capacity(points.len());
    for (p, r) in points.iter().zip(results) {
        values.push(r.map_err(|e| format!("residual at weights {p:?}: {e}"))?);
    }
    for (p, v) in points.iter().zip(&values) {
        if v.is_empty() {
            return Err(format!("residual at weights {p:?} is empty"));
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "residual at weights {p:?} has the non-finite entry {} at {i}",
                v[i]
            ));
        }
    }
    let m = values[0].len();
    if let Some(bad) = values.iter().find(|v| v.len() != m) {
        return Err(format!(
            "residual lengths differ ({m} and {}) between weight vectors",
            bad.len()
        ));
    }
    let n = d - 1;
    let columns: Vec<Vec<f64>> = (0..n)
        .map(|k| {
            (0..m)
                .map(|i| (values[2 * k][i] - values[2 * k + 1][i]) / (2.0 * step))
                .collect()
        })
        .collect();
    let mut gram = vec![0.0; n * n];
    for a in 0..n {
        for b in 0..n {
            gram[a * n + b] = columns[a].iter().zip(&columns[b]).map(|(x, y)| x * y).sum();
        }
    }
    let (eig, vecs) = symmetric_eigen(&gram, n);
    let directions = eig
        .iter()
        .zip(vecs)
        .map(|(&e, v)| Direction {
            weights: (0..d)
                .map(|i| (0..n).map(|k| v[k] * basis[k][i]).sum())
                .collect(),
            singular_value: e.max(0.0).sqrt(),
        })
        .collect();
    Ok(Sensitivity {
        at: at.to_vec(),
        step,
        directions,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangent_basis_is_orthonormal_and_sums_to_zero() {
        for d in 2..7 {
            let b = tangent_basis(d);
            assert_eq!(b.len(), d - 1);
            for (i, u) in b.iter().enumerate() {
                assert!(u.iter().sum::<f64>().abs() < 1e-15);
                for (j, v) in b.iter().enumerate() {
                    let dot: f64 = u.iter().zip(v).map(|(x, y)| x * y).sum();
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((dot - want).abs() < 1e-14, "d {d}: <b{i}, b{j}> = {dot}");
                }
            }
        }
    }

    #[test]
    fn eigen_reconstructs_the_matrix() {
        let a = [4.0, 1.0, -2.0, 1.0, 3.0, 0.5, -2.0, 0.5, 1.0];
        let (values, vectors) = symmetric_eigen(&a, 3);
        assert!(values.windows(2).all(|w| w[0] >= w[1]));
        for i in 0..3 {
            for j in 0..3 {
                let r: f64 = (0..3)
                    .map(|k| values[k] * vectors[k][i] * vectors[k][j])
                    .sum();
                assert!((r - a[i * 3 + j]).abs() < 1e-12, "({i}, {j}): {r}");
            }
        }
        // The trace is kept.
        assert!((values.iter().sum::<f64>() - 8.0).abs() < 1e-12);
    }

    #[test]
    fn a_linear_map_gives_its_singular_values() {
        // r(w) = A w with A's rows chosen so that along (1, -1, 0)/√2 the residual moves
        // 3 per unit and along (1, 1, -2)/√6 it moves 0.5 per unit.
        let u = [1.0 / 2f64.sqrt(), -1.0 / 2f64.sqrt(), 0.0];
        let v = [1.0 / 6f64.sqrt(), 1.0 / 6f64.sqrt(), -2.0 / 6f64.sqrt()];
        let residual = |w: &[f64]| -> Result<Vec<f64>, String> {
            let a: f64 = u.iter().zip(w).map(|(x, y)| x * y).sum();
            let b: f64 = v.iter().zip(w).map(|(x, y)| x * y).sum();
            Ok(vec![3.0 * a, 0.5 * b, 7.0 * w.iter().sum::<f64>()])
        };
        let s = sensitivity(&[0.3, 0.3, 0.4], 0.05, 2, residual).unwrap();
        assert!((s.directions[0].singular_value - 3.0).abs() < 1e-12);
        assert!((s.directions[1].singular_value - 0.5).abs() < 1e-12);
        let dot: f64 = s.directions[1]
            .weights
            .iter()
            .zip(&v)
            .map(|(x, y)| x * y)
            .sum();
        assert!((dot.abs() - 1.0).abs() < 1e-12);
        let norm_w = (0.09f64 + 0.09 + 0.16).sqrt();
        assert!((s.indistinct_error(0.1) - 0.1 / 0.5 / norm_w).abs() < 1e-12);
        // Along u only w1 and w2 move (0.1 / 3 · 1/√2 each); along v every weight moves.
        let h = s.indistinct_half_widths(0.1);
        let (a, b) = (0.1 / 3.0 / 2f64.sqrt(), 0.1 / 0.5 / 6f64.sqrt());
        assert!((h[0] - (a * a + b * b).sqrt()).abs() < 1e-12, "{h:?}");
        assert!((h[2] - 2.0 * b).abs() < 1e-12, "{h:?}");
    }

    #[test]
    fn a_step_off_the_simplex_is_refused() {
        let e = sensitivity(&[0.01, 0.99], 0.05, 1, |w| Ok(w.to_vec())).unwrap_err();
        assert!(e.contains("leaves the simplex"), "{e}");
        let e = sensitivity(&[0.5, 0.5], 0.05, 1, |_| Err("boom".into())).unwrap_err();
        assert!(e.contains("boom") && e.contains("weights"), "{e}");
        let e = sensitivity(&[0.5, 0.5], 0.05, 1, |w| Ok(vec![w[0], f64::NAN])).unwrap_err();
        assert!(e.contains("non-finite") && e.contains("weights"), "{e}");
        let e = sensitivity(&[0.5, 0.5], 0.05, 1, |_| Ok(Vec::new())).unwrap_err();
        assert!(e.contains("empty"), "{e}");
    }
}
