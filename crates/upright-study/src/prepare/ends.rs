//! The two ends of a prediction: every coordinate's value given in `[task.initial]` and
//! `[task.final]`, or the postures `[postures.initial]` and `[postures.final]` found by
//! the equilibrium method; and, when the end is free along the floor, the end posture
//! moved so that the planted spheres stay where they start.

use crate::study::{solve_posture, Quantity, Study, Task as TaskSpec};
use std::collections::BTreeMap;
use upright_model::Model;
use upright_ocp::Bounds;
use upright_problem::guess::{place_centroid, sphere_centroid};

/// Every coordinate's value from `map` (key `what`, e.g. `task.initial`), in model order.
fn values(model: &Model, map: &BTreeMap<String, Quantity>, what: &str) -> Result<Vec<f64>, String> {
    let names = model.dof_names();
    for k in map.keys() {
        if !names.contains(&k.as_str()) {
            return Err(format!(
                "`{what}.{k}`: model `{}` has no coordinate `{k}`; accepted: {}",
                model.name,
                names.join(", ")
            ));
        }
    }
    names
        .iter()
        .map(|n| {
            map.get(*n)
                .ok_or_else(|| {
                    format!(
                        "`{what}` must give every coordinate; `{n}` is missing (coordinates: {})",
                        names.join(", ")
                    )
                })
                .and_then(|q| q.si(&format!("{what}.{n}")))
        })
        .collect()
}

/// The start and end postures of `study` on `model` (every generalised coordinate):
/// `task.initial` and `task.final` when the task gives them (each inside `bounds`), else
/// the equilibrium postures. Messages start with `file`.
pub(crate) fn end_postures(
    study: &Study,
    task: &TaskSpec,
    model: &Model,
    bounds: &[Bounds],
    file: &str,
) -> Result<(Vec<f64>, Vec<f64>), String> {
    if task.initial.is_empty() && task.end.is_empty() {
        let postures = study.postures().map_err(|e| {
            format!(
                "{e}, or every coordinate's start and end value in [task.initial] and [task.final]"
            )
        })?;
        let q_start = solve_posture(model, &postures.initial)
            .map_err(|e| format!("{file}: start posture ([postures.initial]): {e}"))?;
        let q_end = solve_posture(model, &postures.end)
            .map_err(|e| format!("{file}: end posture ([postures.final]): {e}"))?;
        return Ok((q_start, q_end));
    }
    let q_start =
        values(model, &task.initial, "task.initial").map_err(|e| format!("{file}: {e}"))?;
    let q_end = values(model, &task.end, "task.final").map_err(|e| format!("{file}: {e}"))?;
    for (i, n) in model.dof_names().iter().enumerate() {
        let b = bounds[i];
        for (what, v) in [("task.initial", q_start[i]), ("task.final", q_end[i])] {
            if v < b.lower || v > b.upper {
                return Err(format!(
                    "{file}: `{what}.{n}` = {v} lies outside the coordinate's bounds [{}, {}]",
                    b.lower, b.upper
                ));
            }
        }
    }
    Ok((q_start, q_end))
}

/// The standing equilibrium holds anywhere along the floor: when coordinates are free at
/// the end, the first guess's end posture puts the `planted` spheres' centroid where it
/// is at the start (horizontally), changing only those coordinates of `q_end`.
pub(crate) fn keep_feet_in_place(
    model: &Model,
    q_start: &[f64],
    q_end: &mut [f64],
    free_at_end: &[usize],
    planted: &[usize],
) {
    if free_at_end.is_empty() || planted.is_empty() {
        return;
    }
    let c0 = sphere_centroid(model, q_start, planted);
    let c1 = sphere_centroid(model, q_end, planted);
    let mut moved = q_end.to_vec();
    place_centroid(model, &mut moved, planted, [c0[0], c1[1]]);
    for &i in free_at_end {
        q_end[i] = moved[i];
    }
}
