//! The `upright model` commands as a user runs them.

mod common;

use common::repo;
use common::upright;

#[test]
fn info_lists_bodies_contacts_and_mass() {
    let file = repo("models/sts_amputee_left.osim");
    let out = upright(&["model", "info", &file, "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mass = v["total_mass"].as_f64().unwrap();
    assert!((mass - 60.93).abs() < 0.01, "{mass}");
    let spheres: Vec<&str> = v["contacts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["sphere"].as_str().unwrap())
        .collect();
    for s in ["IF1", "IF5", "PF1", "PF5", "S1", "S2"] {
        assert!(spheres.contains(&s), "{s} missing from {spheres:?}");
    }
    let text = upright(&["model", "info", &file]);
    let t = String::from_utf8_lossy(&text.stdout);
    assert!(
        t.contains("prosthetic_foot_l") && t.contains("SpringGeneralizedForce"),
        "{t}"
    );
}

#[test]
fn info_says_muscles_apply_no_force_yet() {
    let Some(shared) = common::shared_model("2D_gait.osim") else {
        return;
    };
    let out = upright(&["model", "info", &shared.to_string_lossy()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let t = String::from_utf8_lossy(&out.stdout);
    assert!(t.contains("muscles are read but apply no force yet"), "{t}");
}

#[test]
fn inverse_dynamics_of_a_states_file() {
    let dir = std::env::temp_dir().join(format!("upright-id-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let states = dir.join("states.json");
    std::fs::write(
        &states,
        r#"[{"q": {"pelvis_ty": 2.0}}, {"q": {"pelvis_ty": 2.0}, "udot": {"pelvis_ty": -9.80665}}]"#,
    )
    .unwrap();
    let file = repo("models/sts_healthy_planar.osim");
    let out = upright(&[
        "model",
        "inverse-dynamics",
        &file,
        "--states",
        &states.to_string_lossy(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // Lifted 2 m, nothing touches: holding it up takes its weight on pelvis_ty ...
    let hold = v[0]["generalized_forces"]["pelvis_ty"].as_f64().unwrap();
    assert!((hold - 62.0 * 9.80665).abs() < 0.5, "{hold}");
    // ... and in free fall nothing at all.
    let fall = v[1]["generalized_forces"]["pelvis_ty"].as_f64().unwrap();
    assert!(fall.abs() < 1e-6, "{fall}");
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"[{"q": {"no_such_coordinate": 1.0}}]"#).unwrap();
    let out = upright(&[
        "model",
        "inverse-dynamics",
        &file,
        "--states",
        &bad.to_string_lossy(),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no_such_coordinate"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unreadable_model_is_a_clear_error() {
    let out = upright(&["model", "info", "no/such/file.osim"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such/file.osim"));
}
