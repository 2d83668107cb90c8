//! Hessians of a weighted sum of a recording's outputs by forward-over-reverse sweeps
//! (second-order adjoints; Griewank & Walther, "Evaluating Derivatives", ch. 5).
//!
//! For `φ = Σ_k w_k y_k` and a set `D` of input directions, one forward sweep carries the
//! tangents `ṫ_i = ∂v_i/∂z_D` (a vector of `|D|` entries per node), one reverse sweep the
//! adjoints `v̄_i = ∂φ/∂v_i` and their tangents `v̄̇_i = ∂v̄_i/∂z_D`. At the end the tangent
//! adjoint of input `j` is row `j` of `∇²φ` restricted to the columns `D`. When every
//! off-diagonal nonzero `(i, j)` of the Hessian has `i` or `j` in `D` (a vertex cover of
//! its pattern, see [`Directions::cover`]) that gives the whole Hessian but the diagonal
//! of the other variables; those are independent (no entry couples two of them), so one
//! more direction, their sum, gives their diagonal entries all at once. The cost is a few
//! times `|D| + 1` value evaluations whatever the number of outputs.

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

/// The seed directions of the Hessian sweeps.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub(crate) struct Directions {
    /// Variables with a direction of their own: their whole Hessian column is computed.
    pub single: Vec<usize>,
    /// Variables seeded together in one more direction: only their diagonal entries
    /// are read from it.
    pub bundle: Vec<usize>,
}

impl Directions {
    /// Every one of the first `n` variables in a direction of its own.
    pub fn all(n: usize) -> Self {
        Self {
            single: (0..n).collect(),
            bundle: Vec::new(),
        }
    }

    /// Number of directions swept.
    pub fn width(&self) -> usize {
        self.single.len() + usize::from(!self.bundle.is_empty())
    }

    /// Directions for a symmetric pattern (`n × n`, row-major, `true` where an entry may
    /// be nonzero): `single` a small vertex cover of its off-diagonal entries (greedily
    /// the variable covering most entries left), `bundle` the other variables with a
    /// nonzero diagonal entry. Both increasing.
    pub fn cover(n: usize, nz: &[bool]) -> Self {
        let mut chosen = vec![false; n];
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
        Self {
            single: (0..n).filter(|&i| chosen[i]).collect(),
            bundle: (0..n).filter(|&i| !chosen[i] && nz[i * n + i]).collect(),
        }
    }
}

impl Sweeps {
    /// Adds `∇²(Σ_k weights_k · output_k)` (row-major `n × n` over the recording's `n`
    /// inputs, both triangles) to `hess`: the columns of `dirs.single` and the diagonal
    /// entries of `dirs.bundle`, exact when `dirs` covers the Hessian's pattern (see
    /// [`Directions::cover`]).
    pub fn add_hessian(
        &mut self,
        rec: &Recording,
        weights: &[f64],
        dirs: &Directions,
        hess: &mut [f64],
    ) {
        let w = dirs.width();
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
        let mut single = vec![false; n];
        for &j in &dirs.single {
            single[j] = true;
        }
        for j in 0..n {
            if !reached[j] {
                continue;
            }
            let row = &ta[j * w..j * w + w];
            for (p, &c) in dirs.single.iter().enumerate() {
                let h = row[p];
                hess[j * n + c] += h;
                if !single[j] {
                    hess[c * n + j] += h;
                }
            }
        }
        let last = w - 1;
        for &j in &dirs.bundle {
            if reached[j] {
                hess[j * n + j] += ta[j * w + last];
            }
        }
    }

    /// The dense Jacobian (row-major `outputs × inputs`) of every output: one forward
    /// sweep in every input direction.
    pub fn jacobian(&mut self, rec: &Recording, jac: &mut [f64]) {
        let n = rec.inputs;
        self.forward(rec, &Directions::all(n));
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
    fn forward(&mut self, rec: &Recording, dirs: &Directions) {
        let w = dirs.width();
        let n = rec.inputs;
        let len = rec.nodes.len();
        if self.tangent.len() < len * w {
            self.tangent.resize(len * w, 0.0);
        }
        self.live.clear();
        self.live.resize(len, false);
        let (t, live) = (&mut self.tangent, &mut self.live);
        let seeds = dirs.single.iter().copied().enumerate();
        let bundled = dirs.bundle.iter().map(|&j| (w - 1, j));
        for (p, j) in seeds.chain(bundled) {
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
