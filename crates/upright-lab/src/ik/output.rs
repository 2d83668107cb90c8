//! Writing a trial's inverse kinematics in OpenSim's layouts: the motion (`ik.mot`,
//! angles in degrees, `inDegrees=yes`, coordinates in the model file's order) and the marker errors (`marker_errors.sto`: per
//! frame OpenSim's `total_squared_error`, `marker_error_RMS`, `marker_error_max`, then
//! which marker has the largest error, its index among the per-marker columns that
//! follow, and each tracked marker's error, m, NaN where missing).

use crate::error::{IkError, Result};
use crate::ik::solve::IkResult;
use std::path::Path;
use upright_sim::sto::StoTable;

/// The motion table.
pub fn motion_table(r: &IkResult) -> StoTable<'static> {
    let rows = r
        .frames
        .iter()
        .map(|f| {
            let row = r
                .column_order
                .iter()
                .map(|&c| {
                    if r.rotational[c] {
                        f.q[c].to_degrees()
                    } else {
                        f.q[c]
                    }
                })
                .collect();
            (f.time, row)
        })
        .collect();
    StoTable {
        name: "Coordinates",
        header: Vec::new(),
        labels: r
            .column_order
            .iter()
            .map(|&c| r.coordinates[c].clone())
            .collect(),
        rows,
        in_degrees: true,
    }
}

/// The marker-error table.
pub fn marker_error_table(r: &IkResult) -> StoTable<'static> {
    let mut labels: Vec<String> = [
        "total_squared_error",
        "marker_error_RMS",
        "marker_error_max",
        "marker_error_max_index",
    ]
    .map(String::from)
    .to_vec();
    labels.extend(r.markers.iter().map(|m| format!("{m}_error")));
    let rows = r
        .frames
        .iter()
        .map(|f| {
            let (max, at) = f.max_error();
            let mut row = vec![f.total_squared_error(), f.rms_error(), max, at as f64];
            row.extend(f.marker_errors.iter().map(|e| e.unwrap_or(f64::NAN)));
            (f.time, row)
        })
        .collect();
    StoTable {
        name: "Model Marker Errors from IK",
        header: Vec::new(),
        labels,
        rows,
        in_degrees: false,
    }
}

/// Writes `ik.mot` and `marker_errors.sto` into `dir` (created if needed).
pub fn write(r: &IkResult, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| IkError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    for (table, name) in [
        (motion_table(r), "ik.mot"),
        (marker_error_table(r), "marker_errors.sto"),
    ] {
        table
            .write(&dir.join(name))
            .map_err(|e| IkError::Output(e.to_string()))?;
    }
    Ok(())
}
