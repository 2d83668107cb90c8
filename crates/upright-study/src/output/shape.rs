//! The shape a torque-driven trajectory must have for its model.

use super::error::{OutputError, Result};
use upright_model::Model;
use upright_ocp::Trajectory;

/// Check that `traj` is a trajectory of the torque-driven problem on `model`: one state
/// and one control row per time, states `q` then `u` (2 × [`Model::ndof`] values),
/// controls the actuator controls then the accelerations (actuators + ndof values),
/// and non-decreasing times.
pub fn check_torque_driven(model: &Model, traj: &Trajectory) -> Result<()> {
    let n = model.ndof();
    let na = model.actuators.len();
    let shape = |what: &str, row: usize, expected: usize, found: usize| OutputError::Shape {
        model: model.name.clone(),
        what: what.into(),
        row,
        expected,
        found,
    };
    let k = traj.times.len();
    if traj.states.len() != k {
        return Err(shape("list of state rows", 0, k, traj.states.len()));
    }
    if traj.controls.len() != k {
        return Err(shape("list of control rows", 0, k, traj.controls.len()));
    }
    for (i, row) in traj.states.iter().enumerate() {
        if row.len() != 2 * n {
            return Err(shape("state row", i, 2 * n, row.len()));
        }
    }
    for (i, row) in traj.controls.iter().enumerate() {
        if row.len() != na + n {
            return Err(shape("control row", i, na + n, row.len()));
        }
    }
    for i in 1..k {
        if traj.times[i] < traj.times[i - 1] {
            return Err(OutputError::TimeDecreases {
                file: "trajectory".into(),
                line: 0,
                time: traj.times[i],
                previous: traj.times[i - 1],
            });
        }
    }
    Ok(())
}
