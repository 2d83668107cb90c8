//! The linear systems of an interior-point solve, written out for study: at chosen
//! iterations a backend hands its iterate (primal values, constraint and bound
//! multipliers) to [`assemble`], which builds the primal-dual matrix IPOPT's full-space
//! solver factorises, from the NLP's own derivatives:
//!
//! ```text
//! [ W + Σx    0     Jcᵀ   Jdᵀ ]   W  = ∇²(f + λᵀg), Σx = z_l/(x−x_l) + z_u/(x_u−x)
//! [ 0         Σs    0     −I  ]   Σs = v_l/(s−d_l) + v_u/(d_u−s) for the slacks s of
//! [ Jc        0     0     0   ]        the inequality rows d, Jc the equality rows
//! [ Jd        −I    0     0   ]
//! ```
//!
//! in the scaled problem the solver works on ([`Scaling`]: ripopt's gradient-based
//! scaling, reproduced and checked against its iterate by the backend), without any
//! inertia perturbation (δ = 0, the first matrix each iteration tries). Fixed
//! variables (x_l = x_u) are left out, as the solvers leave them out. The solver's own
//! slacks and their multipliers are not exposed, so `s` is `g(x)` moved inside its bounds
//! and `v` is `|λ|` on the side of the nearer bound (at least 1e-8 on each side), the
//! bounds relaxed as the solver relaxes them: the structure is exactly the solver's, the
//! values its iterate's but for the slacks' block.
//! Rows and columns come in the NLP's order (variables, then slacks, then constraints).
//!
//! [`write_matrix_market`] writes the lower triangle in Matrix Market's coordinate format
//! with a JSON description beside it; `upright bench kkt` factorises the files.

use crate::nlp::Nlp;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Where and at which iterations a backend writes its KKT matrices.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KktDump {
    /// Folder (created if missing).
    pub dir: PathBuf,
    /// Main-loop iterations to write (restoration iterations are skipped).
    pub iterations: Vec<usize>,
}

/// A symmetric matrix as its lower triangle, summed, in column-major order.
#[derive(Debug, Clone, PartialEq)]
pub struct Kkt {
    /// Order of the matrix.
    pub order: usize,
    /// `(row, column, value)` with `row >= column`, sorted by column then row.
    pub entries: Vec<(usize, usize, f64)>,
    /// What the rows are, for the JSON description.
    pub blocks: KktBlocks,
}

/// The sizes of the matrix's blocks, in row order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct KktBlocks {
    /// Free variables (fixed ones are left out).
    pub variables: usize,
    /// Slacks, one per inequality row.
    pub slacks: usize,
    /// Equality rows.
    pub equalities: usize,
    /// Inequality rows.
    pub inequalities: usize,
}

/// Smallest slack multiplier and distance to a bound used in `Σ`.
const FLOOR: f64 = 1e-8;

/// The scaling a solver applies to the NLP: the objective times `objective`, constraint
/// row `r` times `rows[r]` (IPOPT's and ripopt's gradient-based scaling). The matrix is
/// then the scaled problem's, the one the solver factorises, and the multipliers given to
/// [`assemble`] are the scaled problem's.
/// Before scaling, every finite bound of a variable or an inequality row is moved outward
/// by `min(bound_relax · max(1, |b|), bound_relax_cap)` (IPOPT's and ripopt's
/// `bound_relax_factor`, capped by the constraint tolerance), which sets the distances
/// in `Σ`.
#[derive(Debug, Clone, PartialEq)]
pub struct Scaling {
    /// Factor of the objective.
    pub objective: f64,
    /// Factor of each constraint row.
    pub rows: Vec<f64>,
    /// Relative outward move of the finite bounds (ripopt: 1e-8).
    pub bound_relax: f64,
    /// Largest outward move (ripopt: the constraint tolerance).
    pub bound_relax_cap: f64,
}

impl Scaling {
    /// No scaling and no relaxation, for a problem with `m` constraints.
    pub fn none(m: usize) -> Self {
        Self {
            objective: 1.0,
            rows: vec![1.0; m],
            bound_relax: 0.0,
            bound_relax_cap: 0.0,
        }
    }

    /// `b` moved outward (`sign` -1 for a lower bound, +1 for an upper one).
    fn relaxed(&self, b: f64, sign: f64) -> f64 {
        match b.is_finite() {
            true => b + sign * (self.bound_relax * b.abs().max(1.0)).min(self.bound_relax_cap),
            false => b,
        }
    }
}

/// The primal-dual matrix of `nlp` scaled by `scaling`, at primal `x`, the scaled
/// problem's constraint multipliers `lambda` and bound multipliers `z_l`, `z_u` (see the
/// module's text); `None` when a derivative is not finite there or a vector has the wrong
/// length.
pub fn assemble(
    nlp: &dyn Nlp,
    x: &[f64],
    lambda: &[f64],
    z_l: &[f64],
    z_u: &[f64],
    scaling: &Scaling,
) -> Option<Kkt> {
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    if x.len() != n || lambda.len() != m || z_l.len() != n || z_u.len() != n {
        return None;
    }
    if scaling.rows.len() != m {
        return None;
    }
    let sr = &scaling.rows;
    let (mut xl, mut xu) = (vec![0.0; n], vec![0.0; n]);
    nlp.variable_bounds(&mut xl, &mut xu);
    let (mut gl, mut gu) = (vec![0.0; m], vec![0.0; m]);
    nlp.constraint_bounds(&mut gl, &mut gu);
    let mut g = vec![0.0; m];
    if !nlp.constraints(x, &mut g) {
        return None;
    }
    // Free variables keep their order; fixed ones have no row.
    let mut column = vec![usize::MAX; n];
    let mut free = 0;
    for i in 0..n {
        if xl[i] != xu[i] {
            column[i] = free;
            free += 1;
        }
    }
    let inequality: Vec<bool> = (0..m).map(|r| gl[r] != gu[r]).collect();
    let crossed = |l: f64, u: f64| l > u || l.is_nan() || u.is_nan();
    if (0..n).any(|i| crossed(xl[i], xu[i])) || (0..m).any(|r| crossed(gl[r], gu[r])) {
        return None;
    }
    for i in (0..n).filter(|&i| column[i] != usize::MAX) {
        (xl[i], xu[i]) = (scaling.relaxed(xl[i], -1.0), scaling.relaxed(xu[i], 1.0));
    }
    for r in (0..m).filter(|&r| inequality[r]) {
        (gl[r], gu[r]) = (scaling.relaxed(gl[r], -1.0), scaling.relaxed(gu[r], 1.0));
    }
    // The scaled rows: values and bounds times their factors.
    for r in 0..m {
        (g[r], gl[r], gu[r]) = (g[r] * sr[r], gl[r] * sr[r], gu[r] * sr[r]);
    }
    let slacks = inequality.iter().filter(|&&b| b).count();
    let (mut slack_of, mut row_of) = (vec![usize::MAX; m], vec![0; m]);
    let (mut s_next, mut row_next) = (free, free + slacks);
    for r in 0..m {
        if inequality[r] {
            slack_of[r] = s_next;
            s_next += 1;
        }
        row_of[r] = row_next;
        row_next += 1;
    }
    let mut sum: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    let mut add = |r: usize, c: usize, v: f64| {
        let (r, c) = if r >= c { (r, c) } else { (c, r) };
        *sum.entry((c, r)).or_insert(0.0) += v;
    };
    let (hr, hc) = nlp.hessian_structure();
    let mut hv = vec![0.0; hr.len()];
    // ∇²(s_f f + Σ λ_r s_r g_r): the NLP's Hessian with the scaled problem's weights.
    let weights: Vec<f64> = lambda.iter().zip(sr).map(|(l, s)| l * s).collect();
    if !nlp.hessian_values(x, scaling.objective, &weights, &mut hv)
        || hv.iter().any(|v| !v.is_finite())
    {
        return None;
    }
    for ((&r, &c), &v) in hr.iter().zip(hc).zip(&hv) {
        if column[r] != usize::MAX && column[c] != usize::MAX {
            add(column[r], column[c], v);
        }
    }
    for i in 0..n {
        if column[i] == usize::MAX {
            continue;
        }
        let mut sigma = 0.0;
        if xl[i].is_finite() {
            sigma += z_l[i] / (x[i] - xl[i]).max(FLOOR);
        }
        if xu[i].is_finite() {
            sigma += z_u[i] / (xu[i] - x[i]).max(FLOOR);
        }
        add(column[i], column[i], sigma);
    }
    for r in 0..m {
        if !inequality[r] {
            add(row_of[r], row_of[r], 0.0);
            continue;
        }
        let s = g[r].clamp(gl[r], gu[r]);
        let (below, above) = ((s - gl[r]).max(FLOOR), (gu[r] - s).max(FLOOR));
        let near_lower = below <= above;
        let mut sigma = 0.0;
        if gl[r].is_finite() {
            let v = if near_lower { lambda[r].abs() } else { 0.0 };
            sigma += v.max(FLOOR) / below;
        }
        if gu[r].is_finite() {
            let v = if near_lower { 0.0 } else { lambda[r].abs() };
            sigma += v.max(FLOOR) / above;
        }
        add(slack_of[r], slack_of[r], sigma);
        add(row_of[r], slack_of[r], -1.0);
        add(row_of[r], row_of[r], 0.0);
    }
    let (jr, jc) = nlp.jacobian_structure();
    let mut jv = vec![0.0; jr.len()];
    if !nlp.jacobian_values(x, &mut jv) || jv.iter().any(|v| !v.is_finite()) {
        return None;
    }
    for ((&r, &c), &v) in jr.iter().zip(jc).zip(&jv) {
        if column[c] != usize::MAX {
            add(row_of[r], column[c], v * sr[r]);
        }
    }
    if sum.values().any(|v| !v.is_finite()) {
        return None;
    }
    Some(Kkt {
        order: free + slacks + m,
        entries: sum.into_iter().map(|((c, r), v)| (r, c, v)).collect(),
        blocks: KktBlocks {
            variables: free,
            slacks,
            equalities: m - slacks,
            inequalities: slacks,
        },
    })
}

/// What is written beside a matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KktDescription {
    /// The solver iteration.
    pub iteration: usize,
    /// Order of the matrix.
    pub order: usize,
    /// Stored (lower-triangle) entries.
    pub entries: usize,
    /// The blocks, in row order.
    pub blocks: KktBlocks,
    /// How it was made (see `upright_ocp::kkt`).
    pub source: String,
}

/// Writes `kkt` as `<dir>/kkt_<iteration:04>.mtx` (Matrix Market, real symmetric, lower
/// triangle, one-based) and its description as `kkt_<iteration:04>.json`; returns the
/// matrix file.
pub fn write_matrix_market(kkt: &Kkt, dir: &Path, iteration: usize) -> Result<PathBuf, String> {
    use std::fmt::Write as _;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    let mut text = String::with_capacity(32 * kkt.entries.len() + 128);
    text.push_str("%%MatrixMarket matrix coordinate real symmetric\n");
    let _ = writeln!(text, "% upright KKT matrix at iteration {iteration}");
    let _ = writeln!(text, "{} {} {}", kkt.order, kkt.order, kkt.entries.len());
    for (r, c, v) in &kkt.entries {
        let _ = writeln!(text, "{} {} {v:e}", r + 1, c + 1);
    }
    let path = dir.join(format!("kkt_{iteration:04}.mtx"));
    std::fs::write(&path, text).map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    let description = KktDescription {
        iteration,
        order: kkt.order,
        entries: kkt.entries.len(),
        blocks: kkt.blocks,
        source: "assembled by upright from the NLP at the solver's iterate (upright_ocp::kkt), \
                 no inertia perturbation"
            .into(),
    };
    let json = dir.join(format!("kkt_{iteration:04}.json"));
    let body = serde_json::to_string_pretty(&description).map_err(|e| e.to_string())?;
    std::fs::write(&json, body).map_err(|e| format!("{}: cannot write: {e}", json.display()))?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// min x0² + x1 x2, x2 fixed at 1, one equality x0 + x1 = 1 and one inequality
    /// 0 <= x0 x1 <= 2.
    struct Small;
    impl Nlp for Small {
        fn num_variables(&self) -> usize {
            3
        }
        fn num_constraints(&self) -> usize {
            2
        }
        fn variable_bounds(&self, l: &mut [f64], u: &mut [f64]) {
            l.copy_from_slice(&[0.0, f64::NEG_INFINITY, 1.0]);
            u.copy_from_slice(&[f64::INFINITY, 4.0, 1.0]);
        }
        fn constraint_bounds(&self, l: &mut [f64], u: &mut [f64]) {
            l.copy_from_slice(&[1.0, 0.0]);
            u.copy_from_slice(&[1.0, 2.0]);
        }
        fn objective(&self, x: &[f64]) -> Option<f64> {
            Some(x[0] * x[0] + x[1] * x[2])
        }
        fn gradient(&self, x: &[f64], g: &mut [f64]) -> bool {
            g.copy_from_slice(&[2.0 * x[0], x[2], x[1]]);
            true
        }
        fn constraints(&self, x: &[f64], g: &mut [f64]) -> bool {
            g.copy_from_slice(&[x[0] + x[1], x[0] * x[1]]);
            true
        }
        fn jacobian_structure(&self) -> (&[usize], &[usize]) {
            (&[0, 0, 1, 1], &[0, 1, 0, 1])
        }
        fn jacobian_values(&self, x: &[f64], v: &mut [f64]) -> bool {
            v.copy_from_slice(&[1.0, 1.0, x[1], x[0]]);
            true
        }
        fn hessian_structure(&self) -> (&[usize], &[usize]) {
            (&[0, 1, 2], &[0, 0, 1])
        }
        fn hessian_values(&self, _x: &[f64], f: f64, l: &[f64], v: &mut [f64]) -> bool {
            v.copy_from_slice(&[2.0 * f, l[1], f]);
            true
        }
    }

    #[test]
    fn blocks_as_ipopt_forms_them() {
        let x = [0.5, 0.25, 1.0];
        let none = Scaling::none(2);
        let kkt = assemble(
            &Small,
            &x,
            &[0.3, -0.7],
            &[2.0, 0.0, 0.0],
            &[0.0, 5.0, 0.0],
            &none,
        )
        .unwrap();
        // Free x0, x1; one slack; the equality row; the inequality row.
        assert_eq!(kkt.order, 5);
        assert_eq!(
            kkt.blocks,
            KktBlocks {
                variables: 2,
                slacks: 1,
                equalities: 1,
                inequalities: 1
            }
        );
        let at = |r: usize, c: usize| {
            kkt.entries
                .iter()
                .find(|e| e.0 == r && e.1 == c)
                .map(|e| e.2)
        };
        // W + Σx: 2 + z_l/(x0 - 0); x1 has only the upper bound 4.
        assert_eq!(at(0, 0), Some(2.0 + 2.0 / 0.5));
        assert_eq!(at(1, 1), Some(5.0 / (4.0 - 0.25)));
        assert_eq!(at(1, 0), Some(-0.7), "λ₁ ∂²(x0 x1)");
        // The fixed x2 is left out (its Hessian entry with x1 too).
        assert!(kkt.entries.iter().all(|e| e.0 < 5 && e.1 < 5));
        // Slack: g1 = 0.125, nearer its lower bound 0: Σs = 0.7/0.125 + 1e-8/1.875.
        let s = at(2, 2).unwrap();
        assert!((s - (0.7 / 0.125 + 1e-8 / 1.875)).abs() < 1e-12, "{s}");
        assert_eq!(at(4, 2), Some(-1.0));
        // Jacobian rows: equality row 3, inequality row 4.
        assert_eq!((at(3, 0), at(3, 1)), (Some(1.0), Some(1.0)));
        assert_eq!((at(4, 0), at(4, 1)), (Some(0.25), Some(0.5)));
        assert_eq!((at(3, 3), at(4, 4)), (Some(0.0), Some(0.0)));
        assert!(kkt
            .entries
            .windows(2)
            .all(|w| (w[0].1, w[0].0) < (w[1].1, w[1].0)));
        assert!(assemble(&Small, &x, &[0.3], &[0.0; 3], &[0.0; 3], &none).is_none());
        // Scaled: the objective by 0.5, the inequality row by 0.1.
        let scaled = Scaling {
            objective: 0.5,
            rows: vec![1.0, 0.1],
            bound_relax: 0.0,
            bound_relax_cap: 0.0,
        };
        let k = assemble(
            &Small,
            &x,
            &[0.3, -0.7],
            &[2.0, 0.0, 0.0],
            &[0.0, 5.0, 0.0],
            &scaled,
        )
        .unwrap();
        let at_k =
            |r: usize, c: usize| k.entries.iter().find(|e| e.0 == r && e.1 == c).map(|e| e.2);
        assert_eq!(at_k(0, 0), Some(0.5 * 2.0 + 2.0 / 0.5));
        assert_eq!(at_k(1, 0), Some(-0.7 * 0.1), "λ₁ s₁ ∂²(x0 x1)");
        assert_eq!((at_k(4, 0), at_k(4, 1)), (Some(0.025), Some(0.05)));
        // The slack of the scaled row: 0.0125 from its lower bound 0, 0.1875 from 0.2.
        let s = at_k(2, 2).unwrap();
        assert!((s - (0.7 / 0.0125 + 1e-8 / 0.1875)).abs() < 1e-9, "{s}");
        // Bounds relaxed outward by min(0.1 max(1, |b|), 0.05) before scaling: x0 >= -0.05.
        let relaxed = Scaling {
            bound_relax: 0.1,
            bound_relax_cap: 0.05,
            ..Scaling::none(2)
        };
        let r = assemble(
            &Small,
            &x,
            &[0.3, -0.7],
            &[2.0, 0.0, 0.0],
            &[0.0, 5.0, 0.0],
            &relaxed,
        )
        .unwrap();
        let d = r.entries.iter().find(|e| e.0 == 0 && e.1 == 0).unwrap().2;
        assert!((d - (2.0 + 2.0 / 0.55)).abs() < 1e-12, "{d}");
    }

    #[test]
    fn matrix_market_files() {
        let dir = std::env::temp_dir().join(format!("upright-kkt-{}", std::process::id()));
        let none = Scaling::none(2);
        let kkt = assemble(
            &Small,
            &[0.5, 0.25, 1.0],
            &[0.0, 0.0],
            &[1.0; 3],
            &[1.0; 3],
            &none,
        )
        .unwrap();
        let path = write_matrix_market(&kkt, &dir, 7).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next(),
            Some("%%MatrixMarket matrix coordinate real symmetric")
        );
        let size = lines.find(|l| !l.starts_with('%')).unwrap();
        assert_eq!(size, format!("5 5 {}", kkt.entries.len()));
        let first: Vec<&str> = lines.next().unwrap().split(' ').collect();
        assert_eq!(&first[..2], ["1", "1"]);
        let d: KktDescription =
            serde_json::from_str(&std::fs::read_to_string(dir.join("kkt_0007.json")).unwrap())
                .unwrap();
        assert_eq!((d.iteration, d.order), (7, 5));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
