//! The files of an inverse-dynamics run: the generalised forces in OpenSim's layout and
//! the kinematics they came from.

use super::{IdResult, Motion};
use upright_model::Model;
use upright_sim::sto::StoTable;

/// The generalised forces as OpenSim's ID tool writes them (`inverse_dynamics.sto`).
pub fn id_table(r: &IdResult) -> StoTable<'static> {
    StoTable {
        name: "Inverse Dynamics Generalized Forces",
        header: Vec::new(),
        labels: r.names.clone(),
        rows: r
            .time
            .iter()
            .copied()
            .zip(r.values.iter().cloned())
            .collect(),
        in_degrees: false,
    }
}

/// The kinematics the forces were computed from (`kinematics.sto`: per coordinate its
/// value, `_speed` and `_acceleration`, rad or m).
pub fn motion_table(model: &Model, m: &Motion) -> StoTable<'static> {
    let order: Vec<usize> = (0..model.coordinates.len()).collect();
    let mut labels = Vec::new();
    for suffix in ["", "_speed", "_acceleration"] {
        labels.extend(
            order
                .iter()
                .map(|&c| format!("{}{suffix}", model.coordinates[c].name)),
        );
    }
    let rows = m
        .time
        .iter()
        .zip(&m.states)
        .map(|(&t, s)| {
            let mut row: Vec<f64> = order.iter().map(|&c| s.q[c]).collect();
            row.extend(order.iter().map(|&c| s.qd[c]));
            row.extend(order.iter().map(|&c| s.qdd[c]));
            (t, row)
        })
        .collect();
    StoTable {
        name: "Kinematics used by inverse dynamics",
        header: Vec::new(),
        labels,
        rows,
        in_degrees: false,
    }
}
