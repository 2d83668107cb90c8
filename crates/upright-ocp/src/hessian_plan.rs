//! Block plans for local Hessians: evaluate only the variable-group pairs whose block
//! can be nonzero.
//!
//! A dense local Hessian in forward-over-forward dual numbers costs one evaluation per
//! pair of variable chunks. Many problems leave whole blocks empty: controls that enter
//! linearly, accelerations that enter only through `M(q) q̈`. A plan groups the variables
//! that play the same part (same coupling to every variable outside the group, and
//! either fully coupled among themselves or not coupled at all), and lists the group
//! pairs with any nonzero entry. The pattern it starts from is the union of dense
//! Hessians at probe points (see `Transcription`), so a plan is exact for functions
//! whose second-derivative structure does not change from point to point; NaN counts as
//! nonzero.

use crate::local::LocalScalarFn;
use upright_scalar::num_dual::HyperDualSVec64;

/// Largest group, the widest dual number used.
const MAX_GROUP: usize = 16;

/// Fixed cost of one evaluation in units of one dual-number component (the real parts,
/// control flow and allocation of the function): measured on the sit-to-stand model's
/// inverse dynamics, where 40 two-wide passes took longer than 4 ten-wide ones.
const OVERHEAD: usize = 64;

/// Which blocks of an `n × n` local Hessian to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct HessianPlan {
    n: usize,
    groups: Vec<Vec<usize>>,
    pairs: Vec<(usize, usize)>,
}

/// How the members of a group couple among themselves.
#[derive(Clone, Copy, PartialEq)]
enum Inner {
    Unknown,
    Full,
    None,
}

impl HessianPlan {
    /// The cheapest of several plans of a symmetric pattern (`n × n`, row-major, `true`
    /// where an entry may be nonzero): groups by role, or consecutive chunks of the
    /// variables that appear at all, 2 to 16 wide. The cost of a plan is its number of
    /// evaluations times `(w + 1)² + OVERHEAD` for dual numbers `w` wide.
    pub fn from_pattern(n: usize, nz: &[bool]) -> Self {
        let at = |i: usize, j: usize| nz[i * n + j];
        let active: Vec<usize> = (0..n).filter(|&i| (0..n).any(|j| at(i, j))).collect();
        let mut best = Self::with_groups(n, nz, Self::role_groups(n, nz, &active));
        for w in [2, 4, 8, 10, MAX_GROUP] {
            let groups = active.chunks(w).map(<[usize]>::to_vec).collect();
            let p = Self::with_groups(n, nz, groups);
            if p.cost() < best.cost() {
                best = p;
            }
        }
        best
    }

    /// Relative cost of one Hessian with this plan.
    fn cost(&self) -> usize {
        let w = width(self.groups.iter().map(Vec::len).max().unwrap_or(0));
        self.pairs.len() * ((w + 1) * (w + 1) + OVERHEAD)
    }

    /// The plan with `groups`: every group pair with a nonzero entry.
    fn with_groups(n: usize, nz: &[bool], groups: Vec<Vec<usize>>) -> Self {
        let at = |i: usize, j: usize| nz[i * n + j];
        let mut pairs = Vec::new();
        for gi in 0..groups.len() {
            for gj in gi..groups.len() {
                let any = groups[gi]
                    .iter()
                    .any(|&a| groups[gj].iter().any(|&b| at(a, b)));
                if any {
                    pairs.push((gi, gj));
                }
            }
        }
        Self { n, groups, pairs }
    }

    /// Consecutive variables playing the same part: the same coupling to every variable
    /// outside the group, and all coupled among themselves or none.
    fn role_groups(n: usize, nz: &[bool], active: &[usize]) -> Vec<Vec<usize>> {
        let at = |i: usize, j: usize| nz[i * n + j];
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut inner: Vec<Inner> = Vec::new();
        for &b in active {
            let joined = match (groups.last(), inner.last()) {
                (Some(g), Some(&kind)) if g.len() < MAX_GROUP => {
                    let a = g[0];
                    let same_outside = (0..n)
                        .filter(|j| *j != b && !g.contains(j))
                        .all(|j| at(a, j) == at(b, j));
                    let coupled: Vec<bool> = g.iter().map(|&m| at(b, m)).collect();
                    let all = coupled.iter().all(|&c| c) && at(b, b);
                    let none = coupled.iter().all(|&c| !c);
                    let fits = match kind {
                        Inner::Unknown => all || none,
                        Inner::Full => all,
                        Inner::None => none,
                    };
                    if same_outside && fits {
                        Some(if kind == Inner::Unknown {
                            if all {
                                Inner::Full
                            } else {
                                Inner::None
                            }
                        } else {
                            kind
                        })
                    } else {
                        None
                    }
                }
                _ => None,
            };
            match joined {
                Some(kind) => {
                    if let Some(g) = groups.last_mut() {
                        g.push(b);
                    }
                    if let Some(k) = inner.last_mut() {
                        *k = kind;
                    }
                }
                None => {
                    groups.push(vec![b]);
                    inner.push(Inner::Unknown);
                }
            }
        }
        groups
    }

    /// Dual-number evaluations one Hessian takes.
    pub fn evaluations(&self) -> usize {
        self.pairs.len()
    }

    /// Adds the Hessian of `f` at `z` (row-major `n × n`, both triangles) to `hess` and
    /// returns the value of `f` (NaN when the plan is empty: nothing was evaluated).
    pub fn add_hessian<F: LocalScalarFn>(&self, f: &F, z: &[f64], hess: &mut [f64]) -> f64 {
        match width(self.groups.iter().map(Vec::len).max().unwrap_or(0)) {
            0 => f64::NAN,
            2 => self.add_c::<F, 2>(f, z, hess),
            4 => self.add_c::<F, 4>(f, z, hess),
            8 => self.add_c::<F, 8>(f, z, hess),
            10 => self.add_c::<F, 10>(f, z, hess),
            _ => self.add_c::<F, MAX_GROUP>(f, z, hess),
        }
    }

    fn add_c<F: LocalScalarFn, const C: usize>(&self, f: &F, z: &[f64], hess: &mut [f64]) -> f64 {
        let n = self.n;
        let mut zs: Vec<HyperDualSVec64<C, C>> =
            z.iter().map(|&v| HyperDualSVec64::from_re(v)).collect();
        let mut value = f64::NAN;
        for &(gi, gj) in &self.pairs {
            let (a, b) = (&self.groups[gi], &self.groups[gj]);
            for (k, &i) in a.iter().enumerate() {
                zs[i] = zs[i].derivative1(k);
            }
            for (k, &j) in b.iter().enumerate() {
                zs[j] = zs[j].derivative2(k);
            }
            let y = f.eval(&zs);
            value = y.re;
            if let Some(m) = y.eps1eps2.0.as_ref() {
                for (p, &i) in a.iter().enumerate() {
                    for (q, &j) in b.iter().enumerate() {
                        let h = m[(p, q)];
                        hess[i * n + j] += h;
                        if gi != gj {
                            hess[j * n + i] += h;
                        }
                    }
                }
            }
            for &i in a.iter().chain(b) {
                zs[i] = HyperDualSVec64::from_re(z[i]);
            }
        }
        value
    }
}

/// The dual-number width used for groups of up to `len` variables.
fn width(len: usize) -> usize {
    match len {
        0 => 0,
        1..=2 => 2,
        3..=4 => 4,
        5..=8 => 8,
        9..=10 => 10,
        _ => MAX_GROUP,
    }
}

/// Marks in `nz` every entry of `hess` (`n × n`) that is nonzero or NaN.
pub(crate) fn mark_pattern(hess: &[f64], nz: &mut [bool]) {
    for (m, &h) in nz.iter_mut().zip(hess) {
        if h != 0.0 || h.is_nan() {
            *m = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::local::hessian;
    use upright_scalar::Scalar;

    /// `x0..x2` fully coupled, `x3..x5` linear times `x0` (like `M(q) q̈`), `x6..x8`
    /// only squared (like an effort term), `x9` absent.
    struct Shaped;
    impl LocalScalarFn for Shaped {
        fn eval<S: Scalar>(&self, z: &[S]) -> S {
            let core = (z[0] * z[1]).sin() + z[2].exp() * z[0] + z[1] * z[2] * z[2];
            let lin = (z[3] + z[4] * 2.0 + z[5] * 3.0) * z[0].cos();
            let sq = z[6] * z[6] + z[7] * z[7] * 2.0 + z[8] * z[8] * 3.0;
            core + lin + sq
        }
    }

    fn dense_pattern<F: LocalScalarFn>(f: &F, z: &[f64]) -> (Vec<f64>, Vec<bool>) {
        let n = z.len();
        let mut h = vec![0.0; n * n];
        hessian(f, z, &mut h);
        let mut nz = vec![false; n * n];
        mark_pattern(&h, &mut nz);
        (h, nz)
    }

    #[test]
    fn plan_groups_by_role_and_matches_the_dense_hessian() {
        let z: Vec<f64> = (0..10).map(|i| 0.2 * i as f64 - 0.7).collect();
        let (dense, nz) = dense_pattern(&Shaped, &z);
        let plan = HessianPlan::from_pattern(10, &nz);
        let roles = HessianPlan::role_groups(10, &nz, &(0..9).collect::<Vec<_>>());
        assert_eq!(
            roles,
            vec![vec![0], vec![1, 2], vec![3, 4, 5], vec![6, 7, 8]],
            "x0 couples to x3..x5 as x1, x2 do not; x9 is absent"
        );
        // The chosen plan is no dearer than one pass over all nine active variables, and
        // leaves x9 out.
        let one = HessianPlan::with_groups(10, &nz, vec![(0..9).collect()]);
        assert!(plan.cost() <= one.cost());
        assert!(plan.groups.iter().all(|g| !g.contains(&9)));
        let mut h = vec![0.0; 100];
        plan.add_hessian(&Shaped, &z, &mut h);
        for (a, b) in h.iter().zip(&dense) {
            assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        }
        // Chunks that leave out empty blocks: 0..4 | 4..8 | 8 with (1,1) and (2,2) only
        // diagonal or empty, the plan skips (1,2).
        let p4 =
            HessianPlan::with_groups(10, &nz, vec![vec![0, 1, 2, 3], vec![4, 5, 6, 7], vec![8]]);
        assert!(!p4.pairs.contains(&(1, 2)), "{:?}", p4.pairs);
        let mut h4 = vec![0.0; 100];
        p4.add_hessian(&Shaped, &z, &mut h4);
        for (a, b) in h4.iter().zip(&dense) {
            assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        }
    }
}
