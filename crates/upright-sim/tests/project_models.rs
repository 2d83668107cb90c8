//! The project's models come to rest sitting and standing at the seed's locks (all three),
//! the two methods agree, the spheres the sit-to-stand studies bound to [3, 500] N carry
//! load at both ends, and requests without an equilibrium end with a clear error.

mod common;

use upright_model::{read_file, ReadOptions};
use upright_sim::{
    equilibrium, equilibrium_model, ContactSelection, EquilibriumOptions, EquilibriumReport,
    Method, SimError,
};

fn seat_and_ground() -> ContactSelection {
    ContactSelection::Only(vec!["seat".into(), "ground".into()])
}

/// The spheres the sit-to-stand studies bound to [3, 500] N: heel (1) and forefoot (5) of
/// each foot.
fn bounded_spheres(name: &str) -> [&'static str; 4] {
    if name.contains("amputee") {
        ["IF1", "IF5", "PF1", "PF5"]
    } else {
        ["LF1", "LF5", "RF1", "RF5"]
    }
}

/// Every run's vertical force on each bounded sphere is at least `min` newtons.
fn check_sphere_loads(name: &str, r: &EquilibriumReport, min: f64) {
    for run in &r.runs {
        for s in bounded_spheres(name) {
            let fy = run.contact_forces.get(s).map_or(f64::NAN, |f| f[1]);
            assert!(fy >= min, "{name} {}: {s} carries {fy} N", run.method);
        }
    }
}

/// The free coordinates' start for standing: feet flat (the heel-forefoot line of the sole
/// rises 3.76° towards the toes in the calcaneus frame, so with the ankles at 0 the body
/// leans that much forward); the defaults are the sitting pose.
fn standing_guess() -> EquilibriumOptions {
    EquilibriumOptions {
        guess: vec![("pelvis_tilt".into(), (-3.76_f64).to_radians())],
        ..EquilibriumOptions::default()
    }
}

fn check_balanced(r: &EquilibriumReport) {
    for run in &r.runs {
        let w = run.body_weight_newtons;
        let f = run.net_force_newtons;
        let fnorm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        assert!(
            fnorm <= 0.005 * w,
            "{} {}: net force {f:?} of weight {w}",
            r.model,
            run.method
        );
        // In-plane moment: the out-of-plane ones are carried by the planar root joint.
        let mz = run.net_moment_newton_metres[2];
        assert!(
            mz.abs() <= 0.5,
            "{} {}: net moment {mz}",
            r.model,
            run.method
        );
    }
    let d = r.max_coordinate_difference.unwrap_or(f64::INFINITY);
    assert!(d <= 1e-4, "{}: methods differ by {d}", r.model);
}

#[test]
fn every_project_model_sits_at_rest_and_methods_agree() {
    for name in common::MODELS {
        let r = equilibrium(
            &common::model(name),
            &common::sitting(),
            &seat_and_ground(),
            Method::Both,
            None,
            &mut |_| {},
        );
        let r = r.unwrap_or_else(|e| panic!("{name}: {e}"));
        check_balanced(&r);
        let ff = &r.runs[0];
        let ty = ff.coordinates["pelvis_ty"];
        // The seed found 0.63 m.
        assert!((0.60..0.67).contains(&ty), "{name}: pelvis height {ty}");
        assert!(ff.settle_time_seconds.is_some_and(|t| t > 0.0));
        // Seat and feet both carry load.
        let seat: f64 = ff
            .contact_forces
            .iter()
            .filter(|(k, _)| k.starts_with('B') || k.starts_with('S'))
            .map(|(_, f)| f[1])
            .sum();
        assert!(
            seat > 0.5 * ff.body_weight_newtons,
            "{name}: seat carries {seat}"
        );
        assert!(
            seat < 0.95 * ff.body_weight_newtons,
            "{name}: seat carries {seat}"
        );
        // The study's start satisfies its own [3, 500] N bound, with a margin.
        check_sphere_loads(name, &r, 5.0);
    }
}

#[test]
fn healthy_model_stands_at_rest() {
    let name = "sts_healthy_planar.osim";
    let m = read_file(common::model(name), ReadOptions::default());
    let m = m.unwrap_or_else(|e| panic!("{e}"));
    // Upright start, feet flat (the defaults are the sitting pose).
    let opts = standing_guess();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("stand_healthy");
    let r = equilibrium_model(
        m,
        &common::standing(name, 0.0),
        &ContactSelection::Only(vec!["ground".into()]),
        Method::Both,
        &opts,
        Some(&dir),
        &mut |_| {},
    );
    let r = r.unwrap_or_else(|e| panic!("{e}"));
    check_balanced(&r);
    let ty = r.runs[1].coordinates["pelvis_ty"];
    assert!((0.90..0.97).contains(&ty), "pelvis height {ty}");
    // Outputs: JSON with the keys, and OpenSim-style .sto.
    let json = std::fs::read_to_string(dir.join("equilibrium.json")).unwrap_or_default();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap_or_default();
    let run = &v["runs"][0];
    for key in [
        "method",
        "coordinates",
        "contact_forces",
        "net_force_newtons",
        "net_moment_newton_metres",
        "body_weight_newtons",
        "settle_time_seconds",
        "wall_seconds",
    ] {
        assert!(!run[key].is_null(), "equilibrium.json lacks {key}: {json}");
    }
    assert!(v["max_coordinate_difference"].is_number());
    let sto = std::fs::read_to_string(dir.join("free_fall_states.sto")).unwrap_or_default();
    assert!(sto.contains("inDegrees=no\nendheader\ntime\t"));
    assert!(sto.contains("/jointset/groundPelvis/pelvis_ty/value"));
    assert!(sto.contains("/jointset/hip_r/hip_flexion_r/speed"));
    let contacts =
        std::fs::read_to_string(dir.join("free_fall_contact_forces.sto")).unwrap_or_default();
    assert!(contacts.contains("/forceset/contact_LF1/force_y"));
}

fn no_equilibrium(r: Result<EquilibriumReport, SimError>, what: &str) -> String {
    match r {
        Err(e @ SimError::NoEquilibrium { .. }) => {
            let s = e.to_string();
            assert!(s.contains("no equilibrium reached"), "{what}: {s}");
            s
        }
        Err(e) => panic!("{what}: unexpected error {e}"),
        Ok(r) => panic!("{what}: found an equilibrium\n{}", r.table()),
    }
}

#[test]
fn sitting_without_a_seat_has_no_equilibrium() {
    for method in [Method::FreeFall, Method::Static] {
        let r = equilibrium(
            &common::model("sts_healthy_planar.osim"),
            &common::sitting(),
            &ContactSelection::Only(vec!["ground".into()]),
            method,
            None,
            &mut |_| {},
        );
        no_equilibrium(r, &format!("{method:?}"));
    }
}

#[test]
fn nothing_to_stand_on_has_no_equilibrium() {
    // Feet held off the ground (everything locked but the root), no seat, no floor.
    let mut locks = common::sitting();
    locks.push(("ankle_angle_l".into(), 0.0));
    locks.push(("ankle_angle_r".into(), 0.0));
    for method in [Method::FreeFall, Method::Static] {
        let r = equilibrium(
            &common::model("sts_healthy_planar.osim"),
            &locks,
            &ContactSelection::Only(Vec::new()),
            method,
            None,
            &mut |_| {},
        );
        no_equilibrium(r, &format!("no contacts, {method:?}"));
    }
}

#[test]
fn every_project_model_stands_at_the_seed_locks_and_methods_agree() {
    // Lumbar 10° of flexion, hips and knees 0, intact ankles 0, prosthetic ankle free on
    // its spring; only the ground.
    for name in common::MODELS {
        let m = read_file(common::model(name), ReadOptions::default());
        let m = m.unwrap_or_else(|e| panic!("{name}: {e}"));
        let r = equilibrium_model(
            m,
            &common::standing(name, 0.0),
            &ContactSelection::Only(vec!["ground".into()]),
            Method::Both,
            &standing_guess(),
            None,
            &mut |_| {},
        );
        let r = r.unwrap_or_else(|e| panic!("{name}: {e}"));
        check_balanced(&r);
        for run in &r.runs {
            let ty = run.coordinates["pelvis_ty"];
            // The seed found 0.95 m.
            assert!(
                (0.90..0.97).contains(&ty),
                "{name} {}: pelvis height {ty}",
                run.method
            );
            // Leaning forward over the feet, not toppled.
            let tilt = run.coordinates["pelvis_tilt"].to_degrees();
            assert!(
                (-8.0..0.0).contains(&tilt),
                "{name} {}: tilt {tilt}°",
                run.method
            );
        }
        check_sphere_loads(name, &r, 3.0);
    }
}

#[test]
fn free_fall_that_topples_through_the_floor_is_no_equilibrium() {
    // Dropped leaning 6° forward (feet toes-down), the healthy model rolls over its toes and
    // comes to rest with its body under the floor, hanging on the foot spheres: no
    // equilibrium, as for the static search.
    let name = "sts_healthy_planar.osim";
    let m = read_file(common::model(name), ReadOptions::default());
    let m = m.unwrap_or_else(|e| panic!("{e}"));
    let opts = EquilibriumOptions {
        guess: vec![("pelvis_tilt".into(), (-6.0_f64).to_radians())],
        ..EquilibriumOptions::default()
    };
    let r = equilibrium_model(
        m,
        &common::standing(name, 0.0),
        &ContactSelection::Only(vec!["ground".into()]),
        Method::FreeFall,
        &opts,
        None,
        &mut |_| {},
    );
    let msg = no_equilibrium(r, "toppled free fall");
    assert!(msg.contains("centre of mass"), "{msg}");
}
