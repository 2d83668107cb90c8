//! The torque-driven implicit formulation on the project's amputee model.

use std::path::PathBuf;
use upright_model::dynamics::{inverse_dynamics, ForceSet};
use upright_model::{read_file, ReadOptions};
use upright_ocp::{Bounds, OcpFunctions, Point};
use upright_study::torque_driven::TorqueDriven;

fn model_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../models")
        .join(name)
}

#[test]
fn residual_vanishes_on_actuated_coordinates_when_controls_supply_the_torques() {
    let raw = read_file(model_path("sts_amputee_left.osim"), ReadOptions::default()).unwrap();
    let f = TorqueDriven::new(raw, &[("IF1".into(), Bounds::new(3.0, 500.0))], &[], 2.0).unwrap();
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
    let scale = upright_study::torque_driven::FORCE_SCALE;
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
    let e = TorqueDriven::new(model, &[("LF1".into(), Bounds::free())], &[], 2.0).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("LF1") && msg.contains("PF1") && msg.contains("IF5"),
        "{msg}"
    );
}

#[test]
fn unknown_actuator_in_effort_weights_names_the_known_ones() {
    let model = read_file(model_path("sts_amputee_left.osim"), ReadOptions::default()).unwrap();
    let e = TorqueDriven::new(model, &[], &[("ankle_angle_l_act".into(), 2.0)], 2.0).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("ankle_angle_l_act") && msg.contains("lumbar_act"),
        "{msg}"
    );
}
