//! Forward simulation of a [`System`] with adaptive steps and events: at rest, time limit,
//! divergence (non-finite state) and a sphere through its half-space.

use crate::error::{Result, SimError};
use crate::linalg::max_abs;
use crate::ode::{Dynamics, Ode};
use crate::rosenbrock::{next_step_size, step, StartJacobian, Tolerance};
use crate::system::System;
use crate::trajectory::Trajectory;

/// When the model counts as at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RestCriterion {
    /// Every free speed below this (rad/s or m/s)...
    pub speed_tolerance: f64,
    /// ...continuously for this long (s).
    pub hold_time: f64,
}

impl Default for RestCriterion {
    fn default() -> Self {
        Self {
            speed_tolerance: 1e-5,
            hold_time: 0.1,
        }
    }
}

/// Settings of [`simulate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimOptions {
    /// Stop at this time (s).
    pub time_limit: f64,
    /// Error tolerances.
    pub tolerance: Tolerance,
    /// First step size (s).
    pub initial_step: f64,
    /// Smallest step size before giving up (s).
    pub min_step: f64,
    /// Largest step size (s).
    pub max_step: f64,
    /// Stop when at rest (`None`: run to the time limit).
    pub rest: Option<RestCriterion>,
    /// Keep every accepted step in the trajectory (otherwise only the first and last).
    pub record: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            time_limit: 120.0,
            tolerance: Tolerance {
                rtol: 1e-4,
                atol: 1e-6,
            },
            initial_step: 1e-4,
            min_step: 1e-12,
            max_step: 0.05,
            rest: Some(RestCriterion::default()),
            record: true,
        }
    }
}

/// What the progress callback sees after each accepted step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Simulated time (s).
    pub time: f64,
    /// Size of the step just taken (s).
    pub step: f64,
    /// Accepted steps so far.
    pub steps: usize,
    /// Largest free speed (rad/s or m/s).
    pub max_speed: f64,
}

/// Why a simulation stopped normally.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum StopReason {
    /// Every free speed stayed below the tolerance for the hold time.
    AtRest,
    /// The time limit was reached first.
    TimeLimit,
}

/// Result of [`simulate`].
#[derive(Clone, Debug)]
pub struct Outcome {
    /// Why it stopped.
    pub reason: StopReason,
    /// Final time (s).
    pub time: f64,
    /// Time at which the speeds last rose above the rest tolerance (s): the settle time.
    pub settle_time: f64,
    /// Final generalised coordinates (all, locked included).
    pub q: Vec<f64>,
    /// Final generalised speeds.
    pub u: Vec<f64>,
    /// Recorded samples.
    pub trajectory: Trajectory,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Evaluations of the equations of motion.
    pub evaluations: usize,
    /// Jacobian evaluations.
    pub jacobians: usize,
}

fn full_state(sys: &System, t: f64, y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let nf = sys.nfree();
    let (q, u, _) = sys.fill(t, &y[..nf], &y[nf..], &vec![0.0; nf]);
    (q, u)
}

fn forces(dy: &Dynamics<'_>) -> Vec<[f64; 3]> {
    dy.ws
        .contact
        .pairs
        .iter()
        .map(|p| p.total().to_array())
        .collect()
}

/// Check the last evaluated state (in `dy.ws`) for a sphere through its half-space.
fn check_penetration(dy: &Dynamics<'_>, t: f64) -> Result<()> {
    let m = &dy.system().model;
    for (c, p) in m.contacts.iter().zip(&dy.ws.contact.pairs) {
        let s = &m.spheres[c.sphere];
        if p.indentation > s.radius {
            return Err(SimError::FellThrough {
                file: m.file.clone(),
                time: t,
                sphere: s.name.clone(),
                half_space: m.half_spaces[c.half_space].name.clone(),
                depth: p.indentation,
                radius: s.radius,
            });
        }
    }
    Ok(())
}

fn diverged(sys: &System, t: f64, y: &[f64]) -> Option<SimError> {
    let k = y.iter().position(|v| !v.is_finite())?;
    let names = sys.free_names();
    let nf = names.len();
    let what = if k < nf {
        format!("coordinate '{}'", names[k])
    } else {
        format!("speed of '{}'", names[k - nf])
    };
    Some(SimError::Diverged {
        file: sys.model.file.clone(),
        time: t,
        what,
    })
}

/// Integrate `sys` from time `t0` with free coordinates `qf` and speeds `uf`.
///
/// Stops at rest or at the time limit (an [`Outcome`]), or with an error when the state
/// stops being finite ([`SimError::Diverged`]), a sphere goes deeper than its radius into
/// its half-space ([`SimError::FellThrough`]) or the step size collapses.
/// `progress` is called after every accepted step.
pub fn simulate(
    sys: &System,
    t0: f64,
    qf: &[f64],
    uf: &[f64],
    opts: &SimOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Outcome> {
    let file = || sys.model.file.clone();
    let nf = sys.nfree();
    let mut y: Vec<f64> = qf.iter().chain(uf).copied().collect();
    if let Some(e) = diverged(sys, t0, &y) {
        return Err(e);
    }
    let mut dy = Dynamics::new(sys);
    let singular = |t| SimError::Diverged {
        file: file(),
        time: t,
        what: "the mass matrix (singular)".into(),
    };
    let mut f = dy.rhs(t0, &y).ok_or_else(|| singular(t0))?;
    check_penetration(&dy, t0)?;
    let mut traj = Trajectory::default();
    let (q, u) = full_state(sys, t0, &y);
    traj.push(t0, q, u, forces(&dy));
    let (mut t, mut h) = (t0, opts.initial_step.min(opts.max_step));
    let (mut steps, mut rejected) = (0, 0);
    let mut rest_since: Option<f64> = None;
    let mut settle_time = t0;
    let reason = loop {
        if t >= opts.time_limit {
            break StopReason::TimeLimit;
        }
        h = h.min(opts.time_limit - t).min(opts.max_step);
        let jac = StartJacobian::new(&mut dy, t, &y).ok_or_else(|| SimError::Diverged {
            file: file(),
            time: t,
            what: "the Jacobian of the equations of motion (or the mass matrix is singular)".into(),
        })?;
        let accepted = loop {
            if h < opts.min_step {
                return Err(SimError::StepTooSmall {
                    file: file(),
                    time: t,
                    step: h,
                    min: opts.min_step,
                });
            }
            match step(&mut dy, &jac, t, &y, &f, h, opts.tolerance) {
                Some(s) if s.error <= 1.0 => break s,
                Some(s) => {
                    rejected += 1;
                    h = next_step_size(h, s.error).min(0.5 * h);
                }
                None => {
                    rejected += 1;
                    h *= 0.25;
                }
            }
        };
        if let Some(e) = diverged(sys, t + h, &accepted.y) {
            return Err(e);
        }
        t += h;
        y = accepted.y;
        f = accepted.f;
        // `dy.ws` holds the evaluation at the new state (the step's last one).
        check_penetration(&dy, t)?;
        steps += 1;
        let max_speed = max_abs(&y[nf..]);
        if opts.record {
            let (q, u) = full_state(sys, t, &y);
            traj.push(t, q, u, forces(&dy));
        }
        progress(&Progress {
            time: t,
            step: h,
            steps,
            max_speed,
        });
        if let Some(rest) = opts.rest {
            if max_speed < rest.speed_tolerance {
                let since = *rest_since.get_or_insert(t);
                if t - since >= rest.hold_time {
                    break StopReason::AtRest;
                }
            } else {
                rest_since = None;
                settle_time = t;
            }
        }
        h = next_step_size(h, accepted.error);
    };
    let (q, u) = full_state(sys, t, &y);
    if !opts.record || traj.times.last() != Some(&t) {
        traj.push(t, q.clone(), u.clone(), forces(&dy));
    }
    Ok(Outcome {
        reason,
        time: t,
        settle_time,
        q,
        u,
        trajectory: traj,
        steps,
        rejected,
        evaluations: dy.rhs_count,
        jacobians: dy.jacobian_count,
    })
}
