//! `upright static`: the activations holding a muscle-driven study's start or end
//! posture, `static.json` and the human summary; a study without muscles is an error
//! naming the file and the `[muscles]` key.

mod common;

use common::{repo, temp, upright, upright_ok};
use std::path::Path;

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn static_holds_the_compliant_squat_at_both_ends() {
    if common::shared_model("squatToStand_3dof9musc.osim").is_none() {
        return;
    }
    for (posture, knee_deg) in [("start", -114.59155902616465), ("end", 0.0)] {
        let out = temp(&format!("static-{posture}"));
        let (_, stdout) = upright_ok(&[
            "static",
            &repo("studies/squat_to_stand_compliant.toml"),
            "--posture",
            posture,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(
            stdout.contains(&format!("{posture} posture"))
                && stdout.contains("optimal")
                && stdout.contains("vas_int_r")
                && stdout.contains("static.json"),
            "{stdout}"
        );
        let s = json(&out.join("static.json"));
        assert_eq!(s["posture"], posture);
        assert_eq!(s["status"], "optimal");
        assert_eq!(s["converged"], true);
        let knee = s["coordinates_deg"]["knee_angle_r"].as_f64().unwrap();
        assert!((knee - knee_deg).abs() < 1e-9, "knee {knee}");
        assert!(s["max_abs_residual"].as_f64().unwrap() < 1e-6);
        let muscles = s["muscles"].as_object().unwrap();
        assert_eq!(muscles.len(), 9);
        assert_eq!(s["muscle_order"].as_array().unwrap().len(), 9);
        let mut sum = 0.0;
        for (name, m) in muscles {
            let a = m["activation"].as_f64().unwrap();
            let f = m["normalized_tendon_force"].as_f64().unwrap();
            let t = m["tendon_force_n"].as_f64().unwrap();
            assert!((-1e-8..=1.0 + 1e-8).contains(&a), "{name}: activation {a}");
            assert!(f >= -1e-8 && t >= -1e-6, "{name}: tendon {f} ({t} N)");
            sum += a * a;
        }
        let reported = s["sum_squared_activations"].as_f64().unwrap();
        assert!((sum - reported).abs() < 1e-9, "{sum} vs {reported}");
        // Holding the deep squat takes the knee extensors.
        if posture == "start" {
            assert!(muscles["vas_int_r"]["tendon_force_n"].as_f64().unwrap() > 100.0);
        }
        let _ = std::fs::remove_dir_all(&out);
    }
}

#[test]
fn static_needs_a_muscle_study_and_a_known_posture() {
    let out = temp("static-torque");
    let o = upright(&[
        "static",
        &repo("studies/sts_amputee_left.toml"),
        "--posture",
        "start",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("sts_amputee_left.toml") && stderr.contains("`[muscles]`"),
        "{stderr}"
    );
    assert!(!out.join("static.json").exists());
    let o = upright(&[
        "static",
        &repo("studies/squat_to_stand_compliant.toml"),
        "--posture",
        "middle",
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("start") && stderr.contains("end"),
        "{stderr}"
    );
}
