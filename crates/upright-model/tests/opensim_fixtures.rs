//! Comparison with OpenSim 4.6 itself: fixtures made by
//! `tools/opensim-reference/make_fixtures.py` (see that script for what each holds).
//!
//! Every quantity is compared with a relative tolerance of 1e-9 (1e-10 for the
//! expression-force model), relative to the largest magnitude of the quantity's vector (so
//! that exact zeros, e.g. out-of-plane components, are compared on the scale of their
//! vector).

mod common;

use serde_json::Value;
use std::path::Path;
use upright_model::dynamics::marker_positions;
use upright_model::dynamics::{
    center_of_mass, expand, inverse_dynamics, kinematics, mass_matrix_full, ForceSet,
};
use upright_model::{read_file, Model, ReadOptions};

const RTOL: f64 = 1e-9;

/// Largest error relative to the reference vector's largest magnitude.
fn rel_err(ours: &[f64], theirs: &[f64]) -> f64 {
    assert_eq!(ours.len(), theirs.len());
    let scale = theirs
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()))
        .max(1e-12);
    ours.iter()
        .zip(theirs)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs() / scale))
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

struct Report {
    rtol: f64,
    worst: Vec<(String, f64)>,
}

impl Report {
    fn check(&mut self, what: &str, state: usize, ours: &[f64], theirs: &[f64]) {
        let e = rel_err(ours, theirs);
        assert!(
            e <= self.rtol,
            "{what} state {state}: relative error {e:e}\n ours   {ours:?}\n theirs {theirs:?}"
        );
        match self.worst.iter_mut().find(|(w, _)| w == what) {
            Some((_, m)) => *m = m.max(e),
            None => self.worst.push((what.to_string(), e)),
        }
    }
}

fn load(path: &Path) -> Option<(Model, Value)> {
    let data: Value = serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
    let src = data["source"].as_str()?;
    // Fixture-local models are listed relative to the repository too.
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let model_path = repo.join(src);
    if !model_path.exists() {
        eprintln!(
            "\n*** SKIPPED {}: model {} not found ***\n",
            path.display(),
            model_path.display()
        );
        return None;
    }
    let model = read_file(&model_path, ReadOptions::default()).expect("model loads");
    Some((model, data))
}

fn compare(fixture: &str) {
    compare_within(fixture, RTOL);
}

fn compare_within(fixture: &str, rtol: f64) {
    let path = common::fixtures().join(fixture);
    let Some((model, data)) = load(&path) else {
        return;
    };
    let mut rep = Report {
        rtol,
        worst: Vec::new(),
    };
    let total = data["total_mass"].as_f64().expect("mass");
    assert!(
        (model.total_mass() - total).abs() <= RTOL * total,
        "total mass"
    );
    let mob: Vec<&str> = data["mobility_order"]
        .as_array()
        .expect("order")
        .iter()
        .map(|v| v.as_str().expect("name"))
        .collect();
    let full_index: Vec<usize> = mob
        .iter()
        .map(|n| model.coordinate_index(n).expect("coordinate"))
        .collect();
    let states = data["states"].as_array().expect("states");
    assert!(states.len() >= 20);
    let mut touching = 0;
    for (k, st) in states.iter().enumerate() {
        let get = |key: &str, name: &str| {
            st[key][name]
                .as_f64()
                .unwrap_or_else(|| panic!("{key}.{name}"))
        };
        let q: Vec<f64> = model.dof_names().iter().map(|n| get("q", n)).collect();
        let u: Vec<f64> = model.dof_names().iter().map(|n| get("u", n)).collect();
        let udot: Vec<f64> = model.dof_names().iter().map(|n| get("udot", n)).collect();
        // Coupled coordinates.
        let fs = expand(&model, &q, &u, &udot);
        for (name, v) in st["coupled"].as_object().expect("coupled") {
            let c = model.coordinate_index(name).expect("coupled coordinate");
            rep.check(
                "coupled value",
                k,
                &[fs.q[c]],
                &[v.as_f64().expect("number")],
            );
        }
        // Each formula's value, as Lepton evaluates it.
        if let Some(values) = st.get("expression_forces").and_then(Value::as_object) {
            assert_eq!(values.len(), model.expression_forces.len());
            for (name, v) in values {
                let f = model
                    .expression_forces
                    .iter()
                    .find(|f| &f.name == name)
                    .unwrap_or_else(|| panic!("expression force {name}"));
                let ours = f.force(fs.q[f.coordinate], fs.qd[f.coordinate]);
                rep.check("formula value", k, &[ours], &[v.as_f64().expect("number")]);
            }
        }
        // Kinematics.
        let kin = kinematics(&model, &q, &u, &udot);
        let com = center_of_mass(&model, &kin);
        rep.check(
            "com position",
            k,
            &com.position.to_array(),
            &nums(&st["com_position"]),
        );
        rep.check(
            "com velocity",
            k,
            &com.velocity.to_array(),
            &nums(&st["com_velocity"]),
        );
        for (name, p) in st["body_origins"].as_object().expect("origins") {
            let b = model.body_index(name).expect("body");
            rep.check("body origin", k, &kin.bodies[b].pose.p.to_array(), &nums(p));
        }
        if let Some(markers) = st.get("markers").and_then(Value::as_object) {
            assert_eq!(markers.len(), model.markers.len(), "{fixture}: markers");
            let ours = marker_positions(&model, &kin);
            for (name, p) in markers {
                let i = model.marker_index(name).expect("marker");
                rep.check("marker", k, &ours[i].to_array(), &nums(p));
            }
        }
        // Inverse dynamics on every coordinate (OpenSim ignores constraints here).
        for (key, set) in [
            (
                "id_no_contact",
                ForceSet {
                    contact: false,
                    ..ForceSet::default()
                },
            ),
            ("id_with_contact", ForceSet::default()),
        ] {
            let id = inverse_dynamics(&model, &q, &u, &udot, None, set);
            let theirs: Vec<f64> = mob.iter().map(|n| get(key, n)).collect();
            let ours: Vec<f64> = full_index.iter().map(|&c| id.full[c]).collect();
            rep.check(key, k, &ours, &theirs);
            // Generalised forces with couplers eliminated: the dependent coordinate's
            // force reaches the independent one through the coupling slope.
            let mut reduced: Vec<f64> = model.dof_names().iter().map(|n| get(key, n)).collect();
            for cp in &model.couplers {
                let slope = cp.function.eval(fs.q[cp.independent]).d1 * cp.scale;
                let i = model
                    .dof_index(&model.coordinates[cp.independent].name)
                    .expect("dof");
                reduced[i] += slope * get(key, &model.coordinates[cp.dependent].name);
            }
            rep.check("id reduced", k, &id.generalized_forces, &reduced);
            if key == "id_with_contact" {
                for (name, f) in st["contact_forces"].as_object().expect("contacts") {
                    let i = model.contact_index(name).expect("pair");
                    let f = nums(f);
                    if f[1].abs() > 10.0 {
                        touching += 1;
                    }
                    rep.check(
                        "contact force",
                        k,
                        &id.contact.pairs[i].total().to_array(),
                        &f,
                    );
                }
            }
        }
        // Mass matrix over every coordinate.
        let mf = mass_matrix_full(&model, &fs.q);
        let theirs = st["mass_matrix"].as_array().expect("matrix");
        let mut a = Vec::new();
        let mut b = Vec::new();
        for (i, row) in theirs.iter().enumerate() {
            for (j, v) in nums(row).into_iter().enumerate() {
                a.push(mf[full_index[i]][full_index[j]]);
                b.push(v);
            }
        }
        rep.check("mass matrix", k, &a, &b);
    }
    if !model.contacts.is_empty() {
        assert!(
            touching >= 5,
            "{fixture}: only {touching} pairs with a contact force over 10 N"
        );
    }
    eprintln!("{fixture}: worst relative errors vs OpenSim:");
    for (w, e) in &rep.worst {
        eprintln!("  {w:<16} {e:.2e}");
    }
}

#[test]
fn gait_2d_matches_opensim() {
    compare("2D_gait.json");
}

#[test]
fn squat_to_stand_matches_opensim() {
    compare("squatToStand_3dof9musc.json");
}

#[test]
fn sts_healthy_planar_matches_opensim() {
    compare("sts_healthy_planar.json");
}

#[test]
fn sts_amputee_left_matches_opensim() {
    compare("sts_amputee_left.json");
}

#[test]
fn sts_amputee_right_matches_opensim() {
    compare("sts_amputee_right.json");
}

/// A synthetic 3-D model: custom joints with three oblique rotations, every function
/// type, a coupler across joints, limit forces, a spring, contact on a moving half-space.
#[test]
fn verification_model_matches_opensim() {
    compare("verification.json");
}

/// The verification model with `ExpressionBasedCoordinateForce`s (nonlinear formulas in q
/// and qdot using every Lepton function, on rotational, translational and coupled
/// coordinates; one with subexpressions; one disabled), at 1e-10.
#[test]
fn expression_forces_match_opensim() {
    compare_within("expression.json", 1e-10);
}

/// gait2354's scaled subject, read from its pre-4.0 file: 3-D CustomJoints with SimmSpline
/// knee translations scaled by MultiplierFunctions, 23 coordinates, 39 markers.
#[test]
fn gait2354_subject_matches_opensim() {
    compare("gait2354_subject01.json");
}

/// Moco's planar 10-DOF marker-tracking model (version 30000), with its 39 markers.
#[test]
fn marker_tracking_10dof_matches_opensim() {
    compare("marker_tracking_10dof.json");
}
