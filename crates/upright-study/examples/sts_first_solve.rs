//! A first torque-driven sit-to-stand solve (experiment for issue 5):
//! `cargo run --release -p upright-study --example sts_first_solve -- MODEL.osim INTERVALS`.
//! End postures from the static equilibrium solve; limited-memory BFGS; no sphere bounds.

use std::time::Instant;
use upright_model::{read_file, ReadOptions};
use upright_ocp::{
    HessianMode, MidpointControls, Ocp, Scheme, SolverSettings, Trajectory, Transcription,
    TranscriptionSettings,
};
use upright_sim::{equilibrium_model, ContactSelection, EquilibriumOptions, Method};
use upright_study::torque_driven::TorqueDriven;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .cloned()
        .unwrap_or("models/sts_healthy_planar.osim".into());
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(25);
    let stand_ankle: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(7.0);
    let hessian = if args.get(4).map(|s| s == "exact").unwrap_or(false) {
        HessianMode::Exact
    } else {
        HessianMode::LimitedMemory
    };
    let model = read_file(&path, ReadOptions::default())?;
    let d = |v: f64| v.to_radians();
    let sit: Vec<(String, f64)> = [
        ("lumbar", -35.0),
        ("hip_flexion_l", 60.0),
        ("hip_flexion_r", 60.0),
        ("knee_angle_l", -85.0),
        ("knee_angle_r", -85.0),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), d(*v)))
    .collect();
    let mut stand: Vec<(String, f64)> = [
        ("lumbar", -10.0),
        ("hip_flexion_l", 0.0),
        ("hip_flexion_r", 0.0),
        ("knee_angle_l", 0.0),
        ("knee_angle_r", 0.0),
        ("ankle_angle_l", stand_ankle),
        ("ankle_angle_r", stand_ankle),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), d(*v)))
    .collect();
    stand.retain(|(k, _)| model.dof_index(k).is_some());
    let mut quiet = |_: &upright_sim::Progress| {};
    let q_of = |locks: &[(String, f64)],
                contacts: Vec<String>,
                guess: Vec<(String, f64)>,
                quiet: &mut dyn FnMut(&upright_sim::Progress)|
     -> Result<Vec<f64>, Box<dyn std::error::Error>> {
        let r = equilibrium_model(
            model.clone(),
            locks,
            &ContactSelection::Only(contacts),
            Method::Static,
            &EquilibriumOptions {
                guess,
                ..Default::default()
            },
            None,
            quiet,
        )?;
        Ok(model
            .dof_names()
            .iter()
            .map(|n| r.runs[0].coordinates[*n])
            .collect())
    };
    let q0 = q_of(
        &sit,
        vec!["seat".into(), "ground".into()],
        vec![],
        &mut quiet,
    )?;
    let q1 = q_of(
        &stand,
        vec!["ground".into()],
        vec![("pelvis_tilt".into(), -d(stand_ankle))],
        &mut quiet,
    )?;
    println!("start {q0:.3?}\nend   {q1:.3?}");
    let (f, _) = TorqueDriven::new(model.clone(), &[])?;
    let spec = f.spec(1.5, &q0, &q1, &[], 500.0, (1.0, 1e-3));
    let nd = model.ndof();
    let na = model.actuators.len();
    let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, n);
    ts.midpoint_controls = MidpointControls::Free;
    ts.path_constraints_at_midpoints = true;
    let t = Transcription::new(Ocp::new(spec, f)?, ts)?;
    let mut a = q0.clone();
    a.extend(vec![0.0; nd]);
    let mut b = q1.clone();
    b.extend(vec![0.0; nd]);
    let guess = Trajectory::linear(0.0, 1.5, &a, &b, &vec![0.0; na + nd], &[]);
    let start = Instant::now();
    let mut last = Instant::now();
    let mut progress = |it: &upright_ocp::Iteration| {
        if last.elapsed().as_secs_f64() > 2.0 {
            eprintln!(
                "iteration {:>4} objective {:.4e} infeasibility {:.2e}",
                it.iteration, it.objective, it.primal_infeasibility
            );
            last = Instant::now();
        }
        true
    };
    let x0 = t.initial_point(&guess)?;
    let s = t.solve_from(
        &upright_ocp::NlpStart {
            x: x0,
            multipliers: None,
        },
        &SolverSettings {
            tolerance: 1e-4,
            constraint_tolerance: 1e-4,
            max_iterations: 3000,
            max_wall_seconds: 300.0,
            hessian,
            ..Default::default()
        },
        Some(&mut progress),
        0.0,
    )?;
    println!(
        "{} after {} iterations, objective {:.4}, {:.2} s (derivatives {:.2} s, solver {:.2} s), {} variables; worst {:?}",
        s.status, s.iterations, s.objective, start.elapsed().as_secs_f64(), s.timings.evaluation_seconds, s.timings.solver_seconds, s.nlp_variables, s.worst_violations.first()
    );
    Ok(())
}
