//! The torque-driven implicit formulation on the project's amputee model.

use std::path::PathBuf;
use upright_model::dynamics::{inverse_dynamics, ForceSet};
use upright_model::Model;
use upright_model::{read_file, ReadOptions};
use upright_ocp::{Bounds, OcpFunctions, Point};
use upright_problem::formulation::torque::{TorqueDriven, FORCE_SCALE};
use upright_problem::goal::control_effort::ControlEffort;
use upright_problem::goal::squared_accelerations::SquaredAccelerations;
use upright_problem::{AnyGoal, Formulation, ProblemError, Requests, Task};

/// The formulation on `model` with vertical-force bounds on `spheres`, a control effort
/// (per-actuator `weights`, `exponent`) of weight 1 and squared accelerations of weight
/// 1e-3.
fn torque(
    model: Model,
    spheres: &[(String, Bounds)],
    weights: &[(String, f64)],
    exponent: f64,
) -> Result<TorqueDriven, ProblemError> {
    let mut requests = Requests::new(&model);
    requests.sphere_forces = spheres.to_vec();
    let goals = [
        AnyGoal::ControlEffort(ControlEffort {
            weight: 1.0,
            exponent,
            weights: weights.iter().cloned().collect(),
        }),
        AnyGoal::SquaredAccelerations(SquaredAccelerations {
            weight: 1e-3,
            scale: 1.0,
        }),
    ];
    TorqueDriven::new(model, &requests, &goals)
}

fn model_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../models")
        .join(name)
}

#[test]
fn residual_vanishes_on_actuated_coordinates_when_controls_supply_the_torques() {
    let raw = read_file(model_path("sts_amputee_left.osim"), ReadOptions::default()).unwrap();
    let f = torque(raw, &[("IF1".into(), Bounds::new(3.0, 500.0))], &[], 2.0).unwrap();
    // The problem's model: friction switched to the smooth minimum.
    let model = f.model().clone();
    let n = model.ndof();
    let q = model.default_q();
    let u: Vec<f64> = (0..n).map(|i| 0.1 * (i as f64 - 4.0)).collect();
    let a: Vec<f64> = (0..n).map(|i| 0.3 * (i as f64 - 5.0)).collect();
    let need = inverse_dynamics(&model, &q, &u, &a, None, ForceSet::default());
    let controls: Vec<f64> = model
        .actuators
        .iter()
        .map(|act| {
            let dof = model
                .dofs()
                .iter()
                .position(|&c| c == act.coordinate)
                .unwrap();
            need.generalized_forces[dof] / act.optimal_force
        })
        .collect();
    let mut x = q.clone();
    x.extend(&u);
    let mut ctrl = controls.clone();
    ctrl.extend(&a);
    let point = Point {
        t: 0.0,
        x: &x,
        u: &ctrl,
        p: &[],
    };
    let mut out = vec![0.0; n + 1];
    f.path_constraints(&point, &mut out);
    let mut actuated = 0;
    for (i, &c) in model.dofs().iter().enumerate() {
        if model.actuators.iter().any(|act| act.coordinate == c) {
            assert!(
                out[i].abs() < 1e-9,
                "{}: residual {}",
                model.dof_names()[i],
                out[i]
            );
            actuated += 1;
        } else {
            assert!((out[i] - need.generalized_forces[i]).abs() < 1e-9);
        }
    }
    assert_eq!(
        actuated, 6,
        "lumbar, both hips, both knees, the intact ankle"
    );
    let if1 = model
        .contacts
        .iter()
        .position(|c| model.spheres[c.sphere].name == "IF1")
        .unwrap();
    let force = need.contact.pairs[if1].total().y;
    let scale = FORCE_SCALE;
    assert!((out[n] - (force / scale).asinh()).abs() < 1e-9);
    assert!(
        ((out[n].sinh() * scale) - force).abs() < 1e-6 * force.abs().max(1.0),
        "the transformed force maps back to the force"
    );
    let mut xdot = vec![0.0; 2 * n];
    f.dynamics(&point, &mut xdot);
    assert_eq!(&xdot[..n], &u[..]);
    assert_eq!(&xdot[n..], &a[..]);
}

#[test]
fn unknown_sphere_names_the_known_ones() {
    let model = read_file(model_path("sts_amputee_left.osim"), ReadOptions::default()).unwrap();
    let e = torque(model, &[("LF1".into(), Bounds::free())], &[], 2.0).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("LF1") && msg.contains("PF1") && msg.contains("IF5"),
        "{msg}"
    );
}

#[test]
fn unknown_actuator_in_effort_weights_names_the_known_ones() {
    let model = read_file(model_path("sts_amputee_left.osim"), ReadOptions::default()).unwrap();
    let e = torque(model, &[], &[("ankle_angle_l_act".into(), 2.0)], 2.0).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("ankle_angle_l_act") && msg.contains("lumbar_act"),
        "{msg}"
    );
}

/// The Hessian of the Lagrangian recorded on a tape equals the dual-number one to
/// 1e-10 of its largest entry on the sit-to-stand problem, at random points around the default
/// posture with random multipliers.
#[test]
fn tape_hessian_equals_dual_hessian() {
    use upright_ocp::{
        Derivatives, MidpointControls, Nlp, Ocp, Scheme, Transcription, TranscriptionSettings,
    };
    let raw = read_file(model_path("sts_amputee_left.osim"), ReadOptions::default()).unwrap();
    let q0 = raw.default_q();
    let spheres: Vec<(String, Bounds)> = ["IF1", "IF5", "PF1", "PF5"]
        .iter()
        .map(|s| (s.to_string(), Bounds::new(3.0, 500.0)))
        .collect();
    let coordinate_bounds = Requests::new(&raw).coordinate_bounds;
    let f = torque(raw, &spheres, &[], 2.0).unwrap();
    let spec = f.spec(&Task {
        duration: (0.8, 1.2),
        q_start: q0.clone(),
        q_end: q0.clone(),
        free_at_end: vec![],
        coordinate_bounds,
        max_acceleration: 200.0,
        statics: Default::default(),
        guess_activation: 0.1,
    });
    let make = |mode| {
        let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, 3);
        ts.midpoint_controls = MidpointControls::Free;
        ts.path_constraints_at_midpoints = true;
        ts.derivatives = mode;
        Transcription::new(Ocp::new(spec.clone(), f.clone()).unwrap(), ts).unwrap()
    };
    let (tape, duals) = (make(Derivatives::Tape), make(Derivatives::Duals));
    let n = Nlp::num_variables(&tape);
    let m = Nlp::num_constraints(&tape);
    let (nq, nb) = (q0.len(), spec.num_states() + spec.num_controls());
    let mut seed = 0x1234_5678_u64;
    let mut r = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let nh = tape.hessian_structure().0.len();
    for _ in 0..3 {
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let a = i % nb;
                if i >= n - 1 {
                    1.0 + 0.1 * r()
                } else if a < nq {
                    q0[a] + 0.2 * r()
                } else {
                    r()
                }
            })
            .collect();
        let lambda: Vec<f64> = (0..m).map(|_| r()).collect();
        let (mut a, mut b) = (vec![0.0; nh], vec![0.0; nh]);
        assert!(tape.hessian_values(&x, 0.7, &lambda, &mut a));
        assert!(duals.hessian_values(&x, 0.7, &lambda, &mut b));
        // Entries sum terms of very different sizes (contact stiffness at random
        // penetrations gives entries up to 1e7 beside others of 1e3 cancelling to
        // rounding, e.g. 9.6 from terms of 1e7), summed in different orders: compare
        // against the largest entry.
        let big = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (k, (x, y)) in a.iter().zip(&b).enumerate() {
            let d = (x - y).abs();
            assert!(
                d < 1e-10 * (1.0 + big),
                "entry {k}: tape {x} vs duals {y} (largest entry {big:e})"
            );
        }
        assert!(b.iter().any(|&v| v.abs() > 1.0));
    }
}
