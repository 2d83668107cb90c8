//! The files of one muscle-driven prediction: `solution.sto` (MocoTrajectory layout,
//! states and controls named as Moco names them) and `timeseries.csv` (angles,
//! per-muscle activation, tendon force and moment about each coordinate, total joint
//! moments).
//!
//! Columns of `solution.sto`: states `/jointset/<joint>/<coordinate>/value` and `/speed`
//! (independent coordinates, then coupled ones computed from them),
//! `/forceset/<muscle>/activation`, `/forceset/<muscle>/normalized_tendon_force`
//! (implicit compliant tendons); controls `/forceset/<muscle>` (excitations) and
//! `/forceset/<actuator>`; derivatives `/jointset/.../accel` and
//! `/forceset/<muscle>/implicitderiv_normalized_tendon_force`; per coupler constraint
//! (such as the squat model's patella coupler) the multiplier `lambda_cid<i>_p0` Moco
//! enforces it with (see [`upright_model::dynamics::coupler_multipliers`]) and the
//! Hermite-Simpson velocity-correction slack `gamma_cid<i>_p0`, zero here: upright's
//! coupled coordinates follow their independent ones exactly, so their speeds need no
//! correction.

use super::layout::MocoLayout;
use super::sto::{Block, MocoTable};
use std::fmt::Write as _;
use upright_model::dynamics::{coupler_multipliers, expand, inverse_dynamics, ForceSet};
use upright_model::path::partial_moment_arms;
use upright_ocp::Trajectory;
use upright_problem::formulation::muscle::MuscleDriven;
use upright_problem::Formulation;

/// The MocoTrajectory table of `traj`.
pub fn sto_table(f: &MuscleDriven, traj: &Trajectory, metadata: &[(String, String)]) -> MocoTable {
    let m = f.model();
    let n = m.ndof();
    let nm = m.muscles.len();
    let na = m.actuators.len();
    let nc = f.compliant().len();
    // The names a muscle-driven trajectory is read by, then the coupled coordinates
    // (written for OpenSim, derived again on reading).
    let layout = MocoLayout::muscle_driven(m, f.compliant());
    let dependent: Vec<(usize, String)> = (0..m.coordinates.len())
        .filter(|c| !m.dofs().contains(c))
        .map(|c| (c, m.coordinate_path(c)))
        .collect();
    let mut states = layout.states().to_vec();
    states.extend(dependent.iter().map(|(_, p)| format!("{p}/value")));
    states.extend(dependent.iter().map(|(_, p)| format!("{p}/speed")));
    let controls = layout.controls().to_vec();
    let mut derivatives = layout.derivatives().to_vec();
    derivatives.extend(dependent.iter().map(|(_, p)| format!("{p}/accel")));
    let multipliers: Vec<String> = m.couplers.iter().map(|c| c.multiplier_name()).collect();
    let slacks: Vec<String> = m
        .couplers
        .iter()
        .map(|c| c.velocity_correction_name())
        .collect();
    let mut table = MocoTable::default();
    table.set_block(Block::States, states);
    table.set_block(Block::Controls, controls);
    table.set_block(Block::Multipliers, multipliers);
    table.set_block(Block::Derivatives, derivatives);
    table.set_block(Block::Slacks, slacks);
    table.metadata = metadata.to_vec();
    table.times = traj.times.clone();
    for (x, c) in traj.states.iter().zip(&traj.controls) {
        let (q, u) = (&x[..n], &x[n..2 * n]);
        let udot = &c[nm + na..nm + na + n];
        let full = expand(m, q, u, udot);
        let mut row = x[..2 * n + nm + nc].to_vec();
        row.extend(dependent.iter().map(|&(d, _)| full.q[d]));
        row.extend(dependent.iter().map(|&(d, _)| full.qd[d]));
        row.extend_from_slice(&c[..nm + na]);
        if !m.couplers.is_empty() {
            row.extend(multipliers_at(f, x, c, &full.q));
        }
        row.extend_from_slice(udot);
        row.extend_from_slice(&c[nm + na + n..nm + na + n + nc]);
        row.extend(dependent.iter().map(|&(d, _)| full.qdd[d]));
        row.extend(m.couplers.iter().map(|_| 0.0));
        table.rows.push(row);
    }
    table
}

/// Each coupler's multiplier at state `x`, control `c` (full coordinates `q_full`): the
/// inverse-dynamics force its dependent coordinate needs, minus the muscles' force about
/// that coordinate alone.
fn multipliers_at(f: &MuscleDriven, x: &[f64], c: &[f64], q_full: &[f64]) -> Vec<f64> {
    let m = f.model();
    let (n, nm, na) = (m.ndof(), m.muscles.len(), m.actuators.len());
    let controls = (na > 0).then(|| &c[nm..nm + na]);
    let id = inverse_dynamics(
        m,
        &x[..n],
        &x[n..2 * n],
        &c[nm + na..nm + na + n],
        controls,
        ForceSet::default(),
    );
    let tendon = f.point(x, c).tendon_force;
    let mut residual = id.full;
    for cp in &m.couplers {
        let arms = partial_moment_arms(m, q_full, cp.dependent);
        residual[cp.dependent] -= arms.iter().zip(&tendon).map(|(r, f)| r * f).sum::<f64>();
    }
    coupler_multipliers(m, &residual)
}

/// `timeseries.csv`: time; every coordinate in degrees (rotations) or metres; per
/// muscle its excitation, activation, tendon force (N), normalised fibre length and
/// velocity, active and passive fibre force (N) and moment about each coordinate (N·m); per coordinate the total muscle (and actuator)
/// moment and the inverse-dynamics moment it must equal.
pub fn timeseries_csv(f: &MuscleDriven, traj: &Trajectory) -> String {
    use upright_model::coordinate::MotionType;
    let m = f.model();
    let n = m.ndof();
    let nm = m.muscles.len();
    let na = m.actuators.len();
    let dofs = m.dof_names();
    let rotational: Vec<bool> = m
        .dofs()
        .iter()
        .map(|&c| m.coordinates[c].motion != MotionType::Translational)
        .collect();
    let mut head = vec!["time".to_string()];
    for (d, r) in dofs.iter().zip(&rotational) {
        head.push(if *r {
            format!("{d}_deg")
        } else {
            format!("{d}_m")
        });
    }
    for mu in &m.muscles {
        let name = &mu.name;
        head.push(format!("{name}_excitation"));
        head.push(format!("{name}_activation"));
        head.push(format!("{name}_tendon_force_N"));
        head.push(format!("{name}_normalized_fiber_length"));
        head.push(format!("{name}_normalized_fiber_velocity"));
        head.push(format!("{name}_active_fiber_force_N"));
        head.push(format!("{name}_passive_fiber_force_N"));
        for d in &dofs {
            head.push(format!("{name}_moment_{d}_Nm"));
        }
    }
    for d in &dofs {
        head.push(format!("{d}_muscle_moment_Nm"));
    }
    for d in &dofs {
        head.push(format!("{d}_inverse_dynamics_moment_Nm"));
    }
    let mut out = head.join(",");
    out.push('\n');
    for ((t, x), c) in traj.times.iter().zip(&traj.states).zip(&traj.controls) {
        let p = f.point(x, c);
        let mut row: Vec<f64> = vec![*t];
        for (j, r) in rotational.iter().enumerate() {
            row.push(if *r { x[j].to_degrees() } else { x[j] });
        }
        let mut total = vec![0.0; n];
        for k in 0..nm {
            row.push(c[k]);
            row.push(x[2 * n + k]);
            row.push(p.tendon_force[k]);
            row.push(p.normalized_fiber_length[k]);
            row.push(p.normalized_fiber_velocity[k]);
            row.push(p.active_fiber_force[k]);
            row.push(p.passive_fiber_force[k]);
            for (j, tot) in total.iter_mut().enumerate() {
                let moment = p.moment_arms[k][j] * p.tendon_force[k];
                *tot += moment;
                row.push(moment);
            }
        }
        // Actuators add their generalised force to the coordinate they drive.
        for (a, &u) in m.actuators.iter().zip(&c[nm..nm + na]) {
            if let Some(d) = m.dofs().iter().position(|&cc| cc == a.coordinate) {
                total[d] += a.force(u);
            }
        }
        row.extend_from_slice(&total);
        row.extend_from_slice(&p.inverse_dynamics);
        let mut line = String::new();
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            let _ = write!(line, "{v}");
        }
        out.push_str(&line);
        out.push('\n');
    }
    out
}
