//! Time to evaluate the path length and moment arms of all nine muscles of the squat
//! model (`squatToStand_3dof9musc.osim`: 3 degrees of freedom, a coupled patella, paths
//! over cylinder wraps) at one pose.
//!
//! Run: `cargo bench -p upright-model --bench muscle_paths`.

use num_dual::Dual64;
use std::hint::black_box;
use upright_model::dynamics::kinematics;
use upright_model::path::{moment_arms, muscle_lengths, PathValues};

#[path = "support/mod.rs"]
mod support;
use support::best_of_five as time;

fn main() {
    let Some(model) = support::squat_model() else {
        return;
    };
    // A mid-squat pose (hip, knee flexed; ankle dorsiflexed), in the model's dof order.
    let q: Vec<f64> = model
        .dof_names()
        .iter()
        .map(|n| match *n {
            "hip_flexion_r" => -1.2,
            "knee_angle_r" => -1.3,
            "ankle_angle_r" => 0.3,
            _ => 0.0,
        })
        .collect();
    let u = vec![0.5; q.len()];
    let zeros = vec![0.0; q.len()];
    let vals = PathValues::new(&model, &q, &u);
    let wrapped = vals.lengths.len();
    let iters = 20_000;
    let t_kin = time(iters, || {
        black_box(kinematics(&model, black_box(&q), &zeros, &zeros));
    });
    let qd: Vec<Dual64> = q.iter().map(|&v| Dual64::new(v, 1.0)).collect();
    let zd = vec![Dual64::from(0.0); q.len()];
    let t_kin_dual = time(iters, || {
        black_box(kinematics(&model, black_box(&qd), &zd, &zd));
    });
    let t_len_dual = time(iters, || {
        black_box(muscle_lengths(&model, black_box(&qd)));
    });
    let t_len = time(iters, || {
        black_box(muscle_lengths(&model, black_box(&q)));
    });
    let t_all = time(iters, || {
        black_box(PathValues::new(&model, black_box(&q), &u));
    });
    let t_generic = time(iters, || {
        black_box(moment_arms(&model, black_box(&q)));
    });
    println!(
        "muscle paths, {} ({} dof, {} muscles, {} wrap cylinders):",
        model.name,
        model.ndof(),
        wrapped,
        model.wrap_objects.len()
    );
    for (what, t) in [
        ("kinematics alone (f64)", t_kin),
        ("kinematics alone (Dual64)", t_kin_dual),
        ("9 lengths (f64)", t_len),
        ("9 lengths (Dual64, one direction)", t_len_dual),
        ("9 lengths + speeds + 27 moment arms (PathValues)", t_all),
        ("27 moment arms, generic moment_arms::<f64>", t_generic),
    ] {
        println!("  {what:<50} {:8.3} us", t * 1e6);
    }
}
