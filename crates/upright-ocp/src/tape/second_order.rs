//! Hessians of a weighted sum of a recording's outputs by forward-over-reverse sweeps
//! (second-order adjoints; Griewank & Walther, "Evaluating Derivatives", ch. 5).
//!
//! For `φ = Σ_k w_k y_k` and a set `D` of input directions, one forward sweep carries the
//! tangents `ṫ_i = ∂v_i/∂z_D` (a vector of `|D|` entries per node), one reverse sweep the
//! adjoints `v̄_i = ∂φ/∂v_i` and their tangents `v̄̇_i = ∂v̄_i/∂z_D`. At the end the tangent
//! adjoint of input `j` is row `j` of `∇²φ` restricted to the columns `D`. When every
//! nonzero entry `(i, j)` of the Hessian has `i` or `j` in `D` (a vertex cover of its
//! pattern, see [`cover`]) that gives the whole Hessian, at a cost of a few times `|D|`
//! value evaluations whatever the number of outputs.

use super::record::{Recording, NONE};

/// Work space of the sweeps, reused between calls.
#[derive(Debug, Default)]
pub(crate) struct Sweeps {
    /// Tangents, `nodes × width`.
    tangent: Vec<f64>,
    /// Whether a node's tangent is nonzero (else its row is not written).
    live: Vec<bool>,
    /// Adjoints.
    adjoint: Vec<f64>,
    /// Tangent adjoints, `nodes × width`.
    tangent_adjoint: Vec<f64>,
    /// Whether a node's tangent adjoint has been written.
    reached: Vec<bool>,
}

/// `y += c · x`.
#[inline]
fn axpy(y: &mut [f64], c: f64, x: &[f64]) {
    for (a, b) in y.iter_mut().zip(x) {
        *a += c * b;
    }
}

impl Sweeps {
    /// Adds `∇²(Σ_k weights_k · output_k)` (row-major `n × n` over the recording's `n`
    /// inputs, both triangles) to `hess`, from the columns `dirs` (increasing, distinct
    /// inputs): exact when `dirs` covers the Hessian's pattern.
    pub fn add_hessian(
        &mut self,
        rec: &Recording,
        weights: &[f64],
        dirs: &[usize],
        hess: &mut [f64],
    ) {
        let w = dirs.len();
        let n = rec.inputs;
        let nodes = &rec.nodes;
        let len = nodes.len();
        if w == 0 || len == 0 {
            return;
        }
        self.forward(rec, dirs);
        let (t, live) = (&self.tangent, &self.live);
        let adj = &mut self.adjoint;
        adj.clear();
        adj.resize(len, 0.0);
        let reached = &mut self.reached;
        reached.clear();
        reached.resize(len, false);
        if self.tangent_adjoint.len() < len * w {
            self.tangent_adjoint.resize(len * w, 0.0);
        }
        let ta = &mut self.tangent_adjoint;
        for (&o, &wk) in rec.outputs.iter().zip(weights) {
            if o != NONE {
                adj[o as usize] += wk;
            }
        }
        for i in (n..len).rev() {
            let bar = adj[i];
            let here = reached[i];
            if bar == 0.0 && !here {
                continue;
            }
            let nd = nodes[i];
            let (lo, hi) = ta.split_at_mut(i * w);
            let ta_i = &hi[..w];
            for side in 0..2 {
                let (x, dx, dxx, other, dxo) = if side == 0 {
                    (nd.a, nd.da, nd.daa, nd.b, nd.dab)
                } else {
                    (nd.b, nd.db, nd.dbb, nd.a, nd.dab)
                };
                if x == NONE {
                    continue;
                }
                let xi = x as usize;
                adj[xi] += dx * bar;
                let own = here && dx != 0.0;
                let c_self = bar * dxx;
                let use_self = c_self != 0.0 && live[xi];
                let c_other = bar * dxo;
                let use_other = other != NONE && c_other != 0.0 && live[other as usize];
                if !(own || use_self || use_other) {
                    continue;
                }
                let target = &mut lo[xi * w..xi * w + w];
                if !reached[xi] {
                    target.iter_mut().for_each(|v| *v = 0.0);
                    reached[xi] = true;
                }
                if own {
                    axpy(target, dx, ta_i);
                }
                if use_self {
                    axpy(target, c_self, &t[xi * w..xi * w + w]);
                }
                if use_other {
                    let oi = other as usize;
                    axpy(target, c_other, &t[oi * w..oi * w + w]);
                }
            }
        }
        let mut pos = vec![usize::MAX; n];
        for (p, &j) in dirs.iter().enumerate() {
            pos[j] = p;
        }
        for j in 0..n {
            if !reached[j] {
                continue;
            }
            let row = &ta[j * w..j * w + w];
            for (p, &c) in dirs.iter().enumerate() {
                let h = row[p];
                hess[j * n + c] += h;
                if pos[j] == usize::MAX {
                    hess[c * n + j] += h;
                }
            }
        }
    }

    /// The dense Jacobian (row-major `outputs × inputs`) of every output: one forward
    /// sweep in every input direction.
    pub fn jacobian(&mut self, rec: &Recording, jac: &mut [f64]) {
        let n = rec.inputs;
        let dirs: Vec<usize> = (0..n).collect();
        self.forward(rec, &dirs);
        for (row, &o) in jac.chunks_mut(n.max(1)).zip(&rec.outputs) {
            let o = o as usize;
            if o < self.live.len() && self.live[o] {
                row.copy_from_slice(&self.tangent[o * n..o * n + n]);
            } else {
                row.iter_mut().for_each(|v| *v = 0.0);
            }
        }
    }

    /// The forward sweep: tangents of every node in the directions `dirs`.
    fn forward(&mut self, rec: &Recording, dirs: &[usize]) {
        let w = dirs.len();
        let n = rec.inputs;
        let len = rec.nodes.len();
        if self.tangent.len() < len * w {
            self.tangent.resize(len * w, 0.0);
        }
        self.live.clear();
        self.live.resize(len, false);
        let (t, live) = (&mut self.tangent, &mut self.live);
        for (p, &j) in dirs.iter().enumerate() {
            let row = &mut t[j * w..j * w + w];
            row.iter_mut().for_each(|v| *v = 0.0);
            row[p] = 1.0;
            live[j] = true;
        }
        for i in n..len {
            let nd = rec.nodes[i];
            let la = live[nd.a as usize] && nd.da != 0.0;
            let lb = nd.b != NONE && live[nd.b as usize] && nd.db != 0.0;
            if !(la || lb) {
                continue;
            }
            let (lo, hi) = t.split_at_mut(i * w);
            let ti = &mut hi[..w];
            let (ai, bi) = (nd.a as usize, nd.b as usize);
            match (la, lb) {
                (true, true) => {
                    let (ta, tb) = (&lo[ai * w..ai * w + w], &lo[bi * w..bi * w + w]);
                    for ((v, x), y) in ti.iter_mut().zip(ta).zip(tb) {
                        *v = nd.da * x + nd.db * y;
                    }
                }
                (true, false) => {
                    for (v, x) in ti.iter_mut().zip(&lo[ai * w..ai * w + w]) {
                        *v = nd.da * x;
                    }
                }
                _ => {
                    for (v, y) in ti.iter_mut().zip(&lo[bi * w..bi * w + w]) {
                        *v = nd.db * y;
                    }
                }
            }
            live[i] = true;
        }
    }
}

/// A small vertex cover of a symmetric pattern (`n × n`, row-major): every variable with a
/// nonzero diagonal entry, then greedily the variable covering most of the entries left.
/// Increasing.
pub(crate) fn cover(n: usize, nz: &[bool]) -> Vec<usize> {
    let mut chosen = vec![false; n];
    for i in 0..n {
        chosen[i] = nz[i * n + i];
    }
    let open = |chosen: &[bool], i: usize, j: usize| {
        i != j && !chosen[i] && !chosen[j] && (nz[i * n + j] || nz[j * n + i])
    };
    loop {
        let best = (0..n)
            .filter(|&i| !chosen[i])
            .map(|i| (i, (0..n).filter(|&j| open(&chosen, i, j)).count()))
            .max_by_key(|&(i, c)| (c, std::cmp::Reverse(i)));
        match best {
            Some((i, c)) if c > 0 => chosen[i] = true,
            _ => break,
        }
    }
    (0..n).filter(|&i| chosen[i]).collect()
}
