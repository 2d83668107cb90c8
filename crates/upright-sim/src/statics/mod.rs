//! Direct static equilibrium: the free coordinates at which the generalised forces on
//! them vanish with zero speeds and accelerations, `R(q_f) = R(0, q_f, 0, 0) = 0`.
//!
//! `R` is the gradient of the potential energy `V` (module [`crate::system`]: the force
//! needed to hold a coordinate), so a stable equilibrium is a minimum of `V`. The solve is
//! a modified Newton method on `V`: the stiffness `K = ∂R/∂q_f` (the Hessian of `V`) is
//! exact from duals; where it is not positive definite its eigenvalues are replaced by
//! their absolute values, so every step goes downhill in `V`; a backtracking (Armijo)
//! line search measures the fall of `V` by integrating `R` along the step; each step is
//! capped. Near a stable equilibrium this is plain Newton (quadratic convergence), and
//! it is not drawn to unstable balance points as Newton on `|R|` is. Coordinates on which `R` does not
//! depend at all and which feel no force (a horizontal translation on frictionless-at-rest
//! floors) are *neutral*: every value is an equilibrium, so they are held at the start
//! value and reported. At the solution `K` is the Hessian of the potential energy
//! (gravity, springs and the Hertz normal forces are conservative, friction vanishes at
//! rest), so the equilibrium is stable when `K` is positive definite; its eigenvalues are
//! reported, and a negative one (wrong inertia) or a near-zero one (not unique) is
//! classified.

mod descent;
pub(crate) mod floor;
mod stability;

pub use stability::Stability;

use crate::error::{Result, SimError};
use crate::linalg::{max_abs, symmetric_eigen};
use crate::system::System;
use descent::{descent_direction, line_search, Problem};
use floor::through_floor;
use stability::classify;
use upright_model::dynamics::InverseDynamics;

/// Settings of [`solve_static`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticOptions {
    /// Converged when every free generalised force is below `tolerance × body weight`
    /// (N or N·m).
    pub tolerance: f64,
    /// Newton iterations before giving up.
    pub max_iterations: usize,
    /// Largest change of any coordinate in one iteration (rad or m).
    pub max_step: f64,
}

impl Default for StaticOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 60,
            max_step: 0.15,
        }
    }
}

/// Result of [`solve_static`].
#[derive(Clone, Debug)]
pub struct StaticSolution {
    /// Every generalised coordinate (locked included; rad or m).
    pub q: Vec<f64>,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Largest free generalised force left (N or N·m).
    pub residual: f64,
    /// Free coordinates held at their start value because any value is an equilibrium.
    pub neutral: Vec<String>,
    /// Eigenvalues of the stiffness on the other free coordinates, ascending.
    pub eigenvalues: Vec<f64>,
    /// Classification from the eigenvalues.
    pub stability: Stability,
}

fn fail(sys: &System, reason: String) -> SimError {
    SimError::NoEquilibrium {
        file: sys.model.file.clone(),
        method: "static",
        reason,
    }
}

/// Solve `R(q_f) = 0` from the free part of `q_start` (every generalised coordinate).
///
/// Errors ([`SimError::NoEquilibrium`]) when a coordinate feels a force that no change of
/// any coordinate can cancel (nothing supports the model), when the stiffness is
/// singular away from a solution, when the line search or the iteration limit fails.
pub fn solve_static(sys: &System, q_start: &[f64], opts: &StaticOptions) -> Result<StaticSolution> {
    let names = sys.free_names();
    let nf = sys.nfree();
    let weight = sys.model.total_mass() * sys.model.gravity.norm();
    let tol = opts.tolerance * weight.max(1.0);
    let base = sys.free_part(q_start);
    let mut p = Problem {
        sys,
        base: base.clone(),
        active: (0..nf).collect(),
        ws: InverseDynamics::workspace(),
        wd: InverseDynamics::workspace(),
    };
    // Neutral coordinates: no force on them, and nothing depends on them.
    let (r0, k0) = p.stiffness(&base);
    let kmax = k0
        .iter()
        .map(|r| max_abs(r))
        .fold(0.0, f64::max)
        .max(1e-300);
    let mut neutral = Vec::new();
    for j in 0..nf {
        let col = k0.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
        let row = max_abs(&k0[j]);
        if col <= 1e-12 * kmax && row <= 1e-12 * kmax {
            if r0[j].abs() > tol {
                return Err(fail(
                    sys,
                    format!(
                        "the generalised force on '{}' is {:.6} whatever the coordinates: \
                         nothing supports or restrains it",
                        names[j], r0[j]
                    ),
                ));
            }
            neutral.push(j);
        }
    }
    p.active = (0..nf).filter(|j| !neutral.contains(j)).collect();
    let mut x: Vec<f64> = p.active.iter().map(|&i| base[i]).collect();
    let mut iterations = 0;
    // The first iteration's residual and stiffness are those computed above, restricted.
    let active = p.active.clone();
    let mut first = Some((
        active.iter().map(|&i| r0[i]).collect::<Vec<f64>>(),
        active
            .iter()
            .map(|&i| active.iter().map(|&j| k0[i][j]).collect())
            .collect::<Vec<Vec<f64>>>(),
    ));
    let (r, k) = loop {
        let (r, k) = first.take().unwrap_or_else(|| p.stiffness(&x));
        let rn = max_abs(&r);
        if !rn.is_finite() {
            return Err(fail(sys, "the residual is not finite".into()));
        }
        if rn <= tol {
            break (r, k);
        }
        if iterations >= opts.max_iterations {
            let soft = symmetric_eigen(&k).0.first().is_some_and(|&e| e < 0.0);
            let why = if soft {
                "; the stiffness is indefinite there and the potential energy keeps falling: \
                 no stable equilibrium near the start (the model topples)"
            } else {
                ""
            };
            return Err(fail(
                sys,
                format!(
                    "{} Newton iterations left a generalised force of {rn:.3e} (tolerance \
                     {tol:.1e}){why}",
                    opts.max_iterations
                ),
            ));
        }
        iterations += 1;
        let (d, pure) = descent_direction(&k, &r, opts.max_step).ok_or_else(|| {
            fail(
                sys,
                format!(
                    "the stiffness is singular at iteration {iterations} with a generalised \
                     force of {rn:.3e} left"
                ),
            )
        })?;
        let (next, evaluated) = line_search(&mut p, &x, &r, (&d, pure)).ok_or_else(|| {
            fail(
                sys,
                format!(
                    "the line search failed at iteration {iterations} (generalised force \
                     {rn:.3e} left): no lower potential energy along the step"
                ),
            )
        })?;
        x = next;
        if !evaluated {
            p.residual(&x);
        }
        if let Some(why) = through_floor(sys, &p.ws) {
            return Err(fail(sys, format!("at iteration {iterations} {why}")));
        }
    };
    let residual = max_abs(&r);
    let names_active: Vec<String> = p.active.iter().map(|&i| names[i].clone()).collect();
    let (eigenvalues, stability) = classify(&k, &names_active);
    let mut qf = p.qf(&x);
    qf.iter_mut()
        .zip(&base)
        .enumerate()
        .for_each(|(i, (v, b))| {
            if neutral.contains(&i) {
                *v = *b;
            }
        });
    let mut q = q_start.to_vec();
    for (k, &i) in sys.free().iter().enumerate() {
        q[i] = qf[k];
    }
    Ok(StaticSolution {
        q,
        iterations,
        residual,
        neutral: neutral.iter().map(|&j| names[j].clone()).collect(),
        eigenvalues,
        stability,
    })
}
