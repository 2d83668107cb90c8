//! The per-point pieces of the NLP as local functions of the variables they touch.
//!
//! At a grid point the local variables are `z = (x, u, p, [t0], [tf])` (times only when
//! free); the outputs are `o = (f, c, L)`: dynamics, path constraints, integrands. At the
//! ends they are `z = (x0, u0, xf, uf, p, [t0], [tf])` with outputs `(M, e)`: endpoint costs
//! and endpoint constraints.

use crate::functions::{Endpoints, OcpFunctions, Point};
use crate::local::{LocalScalarFn, LocalVectorFn};
use upright_scalar::Scalar;

/// Where the initial and final times come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum TimeSource {
    /// A fixed value.
    Fixed(f64),
    /// A local variable at this index of `z`.
    Local(usize),
}

impl TimeSource {
    fn get<S: Scalar>(&self, z: &[S]) -> S {
        match *self {
            TimeSource::Fixed(v) => S::cst(v),
            TimeSource::Local(i) => z[i],
        }
    }
}

/// Sizes shared by all pieces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dims {
    pub nx: usize,
    pub nu: usize,
    pub np: usize,
    pub nc: usize,
    pub nl: usize,
    pub nm: usize,
    pub ne: usize,
    /// Number of free times (0, 1 or 2).
    pub nt: usize,
    pub t0_free: bool,
    pub tf_free: bool,
    pub t0: f64,
    pub tf: f64,
}

impl Dims {
    /// Local variables at a point.
    pub fn nz_point(&self) -> usize {
        self.nx + self.nu + self.np + self.nt
    }
    /// Outputs at a point.
    pub fn no_point(&self) -> usize {
        self.nx + self.nc + self.nl
    }
    /// Local variables at the ends.
    pub fn nz_end(&self) -> usize {
        2 * self.nx + 2 * self.nu + self.np + self.nt
    }
    /// Outputs at the ends.
    pub fn no_end(&self) -> usize {
        self.nm + self.ne
    }
    /// The time sources for local vectors whose times start at `offset`.
    pub fn times(&self, offset: usize) -> (TimeSource, TimeSource) {
        let t0 = if self.t0_free {
            TimeSource::Local(offset)
        } else {
            TimeSource::Fixed(self.t0)
        };
        let tf = if self.tf_free {
            TimeSource::Local(offset + usize::from(self.t0_free))
        } else {
            TimeSource::Fixed(self.tf)
        };
        (t0, tf)
    }
}

/// Which of a point's output groups are evaluated (the others are left zero).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Parts {
    pub dynamics: bool,
    pub path: bool,
    pub integrands: bool,
}

impl Parts {
    /// Every group.
    pub const ALL: Parts = Parts {
        dynamics: true,
        path: true,
        integrands: true,
    };
    /// One group: 0 dynamics, 1 path constraints, 2 integrands.
    pub fn only(group: usize) -> Parts {
        Parts {
            dynamics: group == 0,
            path: group == 1,
            integrands: group == 2,
        }
    }
}

/// The outputs `(f, c, L)` at one grid point.
pub(crate) struct PointFn<'a, F> {
    pub functions: &'a F,
    pub dims: Dims,
    pub tau: f64,
    pub parts: Parts,
}

impl<F: OcpFunctions> PointFn<'_, F> {
    fn duration_and_time<S: Scalar>(&self, z: &[S]) -> (S, S) {
        let d = &self.dims;
        let (s0, sf) = d.times(d.nx + d.nu + d.np);
        let t0 = s0.get(z);
        let duration = sf.get(z) - t0;
        (duration, t0 + duration * self.tau)
    }
}

impl<F: OcpFunctions> LocalVectorFn for PointFn<'_, F> {
    fn n_out(&self) -> usize {
        self.dims.no_point()
    }
    fn eval<S: Scalar>(&self, z: &[S], out: &mut [S]) {
        let d = &self.dims;
        let (_, t) = self.duration_and_time(z);
        let point = Point {
            t,
            x: &z[..d.nx],
            u: &z[d.nx..d.nx + d.nu],
            p: &z[d.nx + d.nu..d.nx + d.nu + d.np],
        };
        let (f, rest) = out.split_at_mut(d.nx);
        let (c, l) = rest.split_at_mut(d.nc);
        if self.parts.dynamics {
            self.functions.dynamics(&point, f);
        }
        if d.nc > 0 && self.parts.path {
            self.functions.path_constraints(&point, c);
        }
        if d.nl > 0 && self.parts.integrands {
            self.functions.integrands(&point, l);
        }
    }
}

/// `Σ alpha_s o_s + T Σ beta_s o_s` at one point: its share of the Lagrangian.
pub(crate) struct PointLagrangian<'a, 'b, F> {
    pub point: PointFn<'a, F>,
    pub alpha: &'b [f64],
    pub beta: &'b [f64],
}

impl<F: OcpFunctions> LocalScalarFn for PointLagrangian<'_, '_, F> {
    fn eval<S: Scalar>(&self, z: &[S]) -> S {
        let n = self.point.dims.no_point();
        let mut out = vec![S::cst(0.0); n];
        self.point.eval(z, &mut out);
        let (duration, _) = self.point.duration_and_time(z);
        let mut a = S::cst(0.0);
        let mut b = S::cst(0.0);
        for (s, o) in out.iter().enumerate() {
            if self.alpha[s] != 0.0 {
                a += *o * self.alpha[s];
            }
            if self.beta[s] != 0.0 {
                b += *o * self.beta[s];
            }
        }
        a + duration * b
    }
}

/// The outputs `(M, e)` at the ends.
pub(crate) struct EndFn<'a, F> {
    pub functions: &'a F,
    pub dims: Dims,
}

impl<F: OcpFunctions> LocalVectorFn for EndFn<'_, F> {
    fn n_out(&self) -> usize {
        self.dims.no_end()
    }
    fn eval<S: Scalar>(&self, z: &[S], out: &mut [S]) {
        let d = &self.dims;
        let (nx, nu) = (d.nx, d.nu);
        let base = 2 * nx + 2 * nu + d.np;
        let (s0, sf) = d.times(base);
        let ends = Endpoints {
            t0: s0.get(z),
            tf: sf.get(z),
            x0: &z[..nx],
            u0: &z[nx..nx + nu],
            xf: &z[nx + nu..2 * nx + nu],
            uf: &z[2 * nx + nu..2 * nx + 2 * nu],
            p: &z[2 * nx + 2 * nu..base],
        };
        let (m, e) = out.split_at_mut(d.nm);
        if d.nm > 0 {
            self.functions.endpoint_costs(&ends, m);
        }
        if d.ne > 0 {
            self.functions.endpoint_constraints(&ends, e);
        }
    }
}

/// `Σ w_s o_s` at the ends.
pub(crate) struct EndLagrangian<'a, 'b, F> {
    pub end: EndFn<'a, F>,
    pub weights: &'b [f64],
}

impl<F: OcpFunctions> LocalScalarFn for EndLagrangian<'_, '_, F> {
    fn eval<S: Scalar>(&self, z: &[S]) -> S {
        let mut out = vec![S::cst(0.0); self.end.dims.no_end()];
        self.end.eval(z, &mut out);
        out.iter()
            .zip(self.weights)
            .filter(|(_, &w)| w != 0.0)
            .fold(S::cst(0.0), |acc, (o, &w)| acc + *o * w)
    }
}
