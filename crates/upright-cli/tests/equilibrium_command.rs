//! `upright equilibrium` as a user runs it.

mod common;

use common::repo;
use common::upright;

const SITTING: &str =
    "lumbar=-35deg,hip_flexion_l=60deg,hip_flexion_r=60deg,knee_angle_l=-85deg,knee_angle_r=-85deg";

#[test]
fn sitting_posture_by_both_methods() {
    let out_dir = std::env::temp_dir().join(format!("upright-eq-{}", std::process::id()));
    let out = upright(&[
        "equilibrium",
        &repo("models/sts_amputee_left.osim"),
        "--lock",
        SITTING,
        "--contacts",
        "seat,ground",
        "--method",
        "both",
        "--out",
        &out_dir.to_string_lossy(),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("equilibrium.json")).unwrap())
            .unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0]["method"], "free-fall");
    let weight = runs[0]["body_weight_newtons"].as_f64().unwrap();
    for r in runs {
        for key in [
            "coordinates",
            "contact_forces",
            "net_force_newtons",
            "net_moment_newton_metres",
            "wall_seconds",
        ] {
            assert!(!r[key].is_null(), "{key} missing");
        }
        let fy = r["net_force_newtons"][1].as_f64().unwrap();
        assert!(fy.abs() < 0.005 * weight, "net vertical force {fy}");
        let ty = r["coordinates"]["pelvis_ty"].as_f64().unwrap();
        assert!((ty - 0.63).abs() < 0.03, "pelvis height {ty} (seed 0.63 m)");
    }
    assert!(runs[0]["settle_time_seconds"].as_f64().unwrap() > 0.0);
    assert!(v["max_coordinate_difference"].as_f64().unwrap() < 1e-4);
    assert!(out_dir.join("free_fall_states.sto").exists());
    let _ = std::fs::remove_dir_all(&out_dir);
}

#[test]
fn impossible_request_is_a_clear_error() {
    let out_dir = std::env::temp_dir().join(format!("upright-eq-bad-{}", std::process::id()));
    // Only the seat in play and the pelvis locked high above it: nothing can hold the body.
    let out = upright(&[
        "equilibrium",
        &repo("models/sts_healthy_planar.osim"),
        "--lock",
        "pelvis_ty=2.0",
        "--contacts",
        "ground",
        "--out",
        &out_dir.to_string_lossy(),
        "--quiet",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no equilibrium"), "{err}");
    let bad = upright(&[
        "equilibrium",
        &repo("models/sts_healthy_planar.osim"),
        "--lock",
        "knee=12furlongs",
        "--out",
        "x",
    ]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("12furlongs"));
}

#[test]
fn study_file_phases_give_the_seed_postures() {
    let out_dir = std::env::temp_dir().join(format!("upright-eq-study-{}", std::process::id()));
    for (phase, height) in [("initial", 0.63), ("final", 0.93)] {
        let dir = out_dir.join(phase);
        let out = upright(&[
            "equilibrium",
            &repo("studies/sts_amputee_left.toml"),
            "--phase",
            phase,
            "--method",
            "both",
            "--out",
            &dir.to_string_lossy(),
            "--quiet",
        ]);
        assert!(
            out.status.success(),
            "{phase}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("equilibrium.json")).unwrap())
                .unwrap();
        let ty = v["runs"][0]["coordinates"]["pelvis_ty"].as_f64().unwrap();
        assert!((ty - height).abs() < 0.03, "{phase}: pelvis height {ty}");
        assert!(v["max_coordinate_difference"].as_f64().unwrap() < 1e-4);
    }
    let missing = upright(&[
        "equilibrium",
        &repo("studies/sts_amputee_left.toml"),
        "--out",
        "x",
    ]);
    assert!(!missing.status.success());
    assert!(String::from_utf8_lossy(&missing.stderr).contains("--phase"));
    let _ = std::fs::remove_dir_all(&out_dir);
}
