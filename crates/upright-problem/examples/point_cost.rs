//! Cost of one derivative evaluation of the torque-driven problem on the amputee model:
//! `cargo run --release -p upright-problem --example point_cost [duals|tape]` (both ways of
//! computing derivatives when none is named).

use std::time::Instant;
use upright_model::{read_file, ReadOptions};
use upright_ocp::{
    Bounds, Derivatives, MidpointControls, Nlp, Ocp, Scheme, Trajectory, Transcription,
    TranscriptionSettings,
};
use upright_problem::formulation::torque::TorqueDriven;
use upright_problem::goal::control_effort::ControlEffort;
use upright_problem::goal::squared_accelerations::SquaredAccelerations;
use upright_problem::{AnyGoal, Formulation, Requests, Task};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/sts_amputee_left.osim");
    let model = read_file(path, ReadOptions::default())?;
    let q0 = model.default_q();
    let n = model.ndof();
    let na = model.actuators.len();
    let spheres: Vec<(String, Bounds)> = ["IF1", "IF5", "PF1", "PF5"]
        .iter()
        .map(|s| (s.to_string(), Bounds::new(3.0, 500.0)))
        .collect();
    let mut requests = Requests::new(&model);
    requests.sphere_forces = spheres;
    let goals = [
        AnyGoal::ControlEffort(ControlEffort {
            weight: 1.0,
            exponent: 2.0,
            weights: Default::default(),
        }),
        AnyGoal::SquaredAccelerations(SquaredAccelerations {
            weight: 1e-3,
            scale: 1.0,
        }),
    ];
    let coordinate_bounds = requests.coordinate_bounds.clone();
    let f = TorqueDriven::new(model, &requests, &goals)?;
    let spec = f.spec(&Task {
        duration: (1.0, 1.0),
        q_start: q0.clone(),
        q_end: q0.clone(),
        free_at_end: vec![],
        coordinate_bounds,
        max_acceleration: 200.0,
        statics: Default::default(),
        guess_activation: 0.1,
    });
    let intervals = 10;
    let mut reference: Option<Vec<f64>> = None;
    let only = std::env::args().nth(1);
    for mode in [Derivatives::Duals, Derivatives::Tape] {
        let name = format!("{mode:?}").to_lowercase();
        if only.as_ref().is_some_and(|o| *o != name) {
            continue;
        }
        let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, intervals);
        ts.midpoint_controls = MidpointControls::Free;
        ts.path_constraints_at_midpoints = true;
        ts.derivatives = mode;
        let t = Transcription::new(Ocp::new(spec.clone(), f.clone())?, ts)?;
        let mut x0 = q0.clone();
        x0.extend(vec![0.0; n]);
        let guess = Trajectory::constant(0.0, 1.0, &x0, &vec![0.1; na + n], &[]);
        let mut x = t.initial_point(&guess)?;
        let (nv, m) = (Nlp::num_variables(&t), Nlp::num_constraints(&t));
        let (mut c, mut jv) = (vec![0.0; m], vec![0.0; t.jacobian_structure().0.len()]);
        let mut hv = vec![0.0; t.hessian_structure().0.len()];
        let lambda = vec![0.5; m];
        // The first Hessian makes the block plan or the tape directions (Hessians at probe
        // points): not timed.
        t.hessian_values(&x, 1.0, &lambda, &mut hv);
        match &reference {
            None => reference = Some(hv.clone()),
            Some(r) => {
                let worst = r
                    .iter()
                    .zip(&hv)
                    .map(|(a, b)| (a - b).abs() / (1.0 + a.abs()))
                    .fold(0.0, f64::max);
                println!("largest relative difference from the dual-number Hessian: {worst:.1e}");
            }
        }
        let pts = t.num_points() as f64;
        let reps = 3;
        let mut time = |label: &str, f: &mut dyn FnMut(&mut [f64])| {
            let start = Instant::now();
            for r in 0..reps {
                x[0] += 1e-9 * (r + 1) as f64;
                f(&mut x);
            }
            let s = start.elapsed().as_secs_f64() / reps as f64;
            println!("{label:<12} {:>10.1} µs per point", s * 1e6 / pts);
        };
        println!(
            "{mode:?}: {nv} variables, {m} constraints, {} Jacobian and {} Hessian non-zeros",
            jv.len(),
            hv.len()
        );
        time("constraints", &mut |x| {
            t.constraints(x, &mut c);
        });
        time("jacobian", &mut |x| {
            t.jacobian_values(x, &mut jv);
        });
        time("hessian", &mut |x| {
            t.hessian_values(x, 1.0, &lambda, &mut hv);
        });
        match mode {
            Derivatives::Duals => println!(
                "Hessian passes per point (dynamics, path constraints, integrands): {:?}",
                t.hessian_evaluations_per_point()
            ),
            Derivatives::Tape => println!(
                "tape sweep directions per point: {:?}",
                t.hessian_tape_directions()
            ),
        }
    }
    Ok(())
}
