//! Inverse dynamics of a recorded motion with measured external loads, as OpenSim's
//! InverseDynamicsTool poses it: the generalised forces that, with gravity, the model's
//! passive forces and the external loads, give the recorded accelerations (muscles
//! excluded, constraints ignored, as OpenSim's solver does).
//!
//! The coordinates come from a motion file (`ik.mot`); with a cut-off they are filtered
//! by the zero-lag fourth-order Butterworth low-pass of `upright process` (after
//! resampling onto a uniform grid of the same span and number of samples), and
//! differentiated through natural cubic splines.

pub mod motion;
pub mod output;

use crate::error::{IkError, Result};
use crate::loads::AppliedLoads;
use upright_model::coordinate::MotionType;
use upright_model::dynamics::{inverse_dynamics, kinematics_full, ForceSet};
use upright_model::Model;

pub use motion::{motion_from_kinematics_table, motion_from_table, Motion};
pub use output::{id_table, motion_table};

/// The generalised forces over time.
#[derive(Clone, Debug)]
pub struct IdResult {
    /// Per coordinate (model order): `<coordinate>_moment` (rotational) or `_force` (the
    /// others).
    pub names: Vec<String>,
    /// Times (s).
    pub time: Vec<f64>,
    /// Per time, per coordinate (N·m or N), in the model's coordinate order (parents
    /// first: the mobility order OpenSim's ID tool writes its columns in).
    pub values: Vec<Vec<f64>>,
}

/// Inverse dynamics at every time of `motion`, with `loads` applied if given.
pub fn inverse_dynamics_of(
    model: &Model,
    motion: &Motion,
    loads: Option<&AppliedLoads>,
) -> Result<IdResult> {
    if let (Some(l), Some(&t0), Some(&t1)) = (loads, motion.time.first(), motion.time.last()) {
        if t0 < l.span[0] - 1e-9 || t1 > l.span[1] + 1e-9 {
            return Err(IkError::Tasks(format!(
                "the motion runs from {t0} to {t1} s but the external loads' data only from {} \
                 to {} s",
                l.span[0], l.span[1]
            )));
        }
    }
    let names = model
        .coordinates
        .iter()
        .map(|c| match c.motion {
            // OpenSim's names: a moment for angles, a force for the rest (its coupled
            // pelvis translations included).
            MotionType::Rotational => format!("{}_moment", c.name),
            _ => format!("{}_force", c.name),
        })
        .collect();
    let set = ForceSet::default();
    let mut values = Vec::with_capacity(motion.time.len());
    for (&t, s) in motion.time.iter().zip(&motion.states) {
        let dofs = model.dofs();
        let q: Vec<f64> = dofs.iter().map(|&c| s.q[c]).collect();
        let u: Vec<f64> = dofs.iter().map(|&c| s.qd[c]).collect();
        let a: Vec<f64> = dofs.iter().map(|&c| s.qdd[c]).collect();
        let mut tau = inverse_dynamics(model, &q, &u, &a, None, set).full;
        if let Some(l) = loads {
            let kin = kinematics_full(model, s.clone());
            for (v, e) in tau.iter_mut().zip(l.generalized_forces(model, &kin, t)) {
                *v -= e;
            }
        }
        values.push(tau);
    }
    Ok(IdResult {
        names,
        time: motion.time.clone(),
        values,
    })
}
