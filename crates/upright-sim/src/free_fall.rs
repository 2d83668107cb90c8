//! The seed's free-fall method: with the chosen joints locked, lift the model clear of
//! every contact, let it fall under gravity and wait until it is at rest.

use crate::error::{Result, SimError};
use crate::lift::lift_clear;
use crate::linalg::max_abs;
use crate::simulate::{simulate, Outcome, Progress, SimOptions, StopReason};
use crate::statics::floor::through_floor;
use crate::system::System;
use upright_model::dynamics::InverseDynamics;

/// Settings of [`free_fall`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeFallOptions {
    /// Integration settings, time limit and rest criterion.
    pub sim: SimOptions,
    /// Clearance beyond one sphere radius at the start (m).
    pub lift_margin: f64,
}

impl Default for FreeFallOptions {
    fn default() -> Self {
        Self {
            sim: SimOptions::default(),
            lift_margin: 0.005,
        }
    }
}

/// Result of [`free_fall`].
#[derive(Clone, Debug)]
pub struct FreeFall {
    /// Every generalised coordinate at the start (lifted).
    pub start: Vec<f64>,
    /// The simulation, stopped at rest.
    pub outcome: Outcome,
}

/// Drop `sys` from `q` (every generalised coordinate; free ones are the guess, locked ones
/// are overwritten by their locks) lifted clear by one radius plus the margin, and
/// simulate to rest. Any other ending (time limit, divergence, a sphere through the
/// floor) is [`SimError::NoEquilibrium`] carrying the cause.
pub fn free_fall(
    sys: &System,
    q: &[f64],
    opts: &FreeFallOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<FreeFall> {
    let nf = sys.nfree();
    let (q, _, _) = sys.fill(0.0, &sys.free_part(q), &vec![0.0; nf], &vec![0.0; nf]);
    let file = sys.model.file.clone();
    let no = |reason: String| SimError::NoEquilibrium {
        // The cause's message starts with the file too: say it once.
        reason: reason
            .strip_prefix(&format!("{file}: "))
            .map_or(reason.clone(), str::to_string),
        file: file.clone(),
        method: "free-fall",
    };
    let start = lift_clear(sys, &q, opts.lift_margin).map_err(|e| no(e.to_string()))?;
    let qf = sys.free_part(&start);
    let outcome = match simulate(sys, 0.0, &qf, &vec![0.0; nf], &opts.sim, progress) {
        Ok(o) => o,
        Err(e @ (SimError::Diverged { .. } | SimError::FellThrough { .. })) => {
            return Err(no(e.to_string()))
        }
        Err(SimError::StepTooSmall { time, step, .. }) => {
            return Err(no(format!(
                "the step size collapsed to {step:.2e} s at t = {time:.4} s"
            )))
        }
        Err(e) => return Err(e),
    };
    if outcome.reason == StopReason::TimeLimit {
        let names = sys.free_names();
        let speeds = sys.free_part(&outcome.u);
        let k = (0..nf)
            .max_by(|&a, &b| speeds[a].abs().total_cmp(&speeds[b].abs()))
            .unwrap_or(0);
        return Err(no(format!(
            "still moving at the time limit t = {:.3} s (largest free speed {:.3e} on '{}')",
            outcome.time,
            max_abs(&speeds),
            names.get(k).cloned().unwrap_or_default()
        )));
    }
    // At rest on the spheres, but with the body through the floor (tipped over about the
    // feet until the centre of mass is below the ground, e.g. upside down under it): the
    // same rule as the static search's, so both methods reject the same postures.
    let mut ws = InverseDynamics::workspace();
    let zeros = vec![0.0; nf];
    sys.residual(
        outcome.time,
        &sys.free_part(&outcome.q),
        &zeros,
        &zeros,
        &mut ws,
    );
    if let Some(why) = through_floor(sys, &ws) {
        return Err(no(format!(
            "at rest at t = {:.3} s, but {why}",
            outcome.time
        )));
    }
    Ok(FreeFall { start, outcome })
}
