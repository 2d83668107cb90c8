//! `upright ik`, `upright inverse-dynamics` and `upright process --model` end to end on
//! the Gait2354 walking trial (skipped without ../shared/data), and their errors.

use std::path::PathBuf;
use std::process::Command;

fn data() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/opensim-core/gait2354");
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("UPRIGHT_REQUIRE_SHARED").is_none(),
        "{} not found, and UPRIGHT_REQUIRE_SHARED is set",
        dir.display()
    );
    eprintln!(
        "\n*** SKIPPED: shared data not found at {} ***\n",
        dir.display()
    );
    None
}

fn upright(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_upright"))
        .args(args)
        .output()
        .unwrap()
}

fn s(p: &std::path::Path) -> String {
    p.to_string_lossy().into_owned()
}

#[test]
fn markers_to_angles_moments_and_an_experiment() {
    let Some(d) = data() else {
        return;
    };
    let tmp = std::env::temp_dir().join(format!("upright-lab-cli-{}", std::process::id()));
    let model = s(&d.join("ik_test_subject01_simbody.osim"));
    let ik = tmp.join("ik");
    let r = upright(&[
        "ik",
        &model,
        "--setup",
        &s(&d.join("subject01_Setup_IK.xml")),
        "--markers",
        &s(&d.join("subject01_walk1.trc")),
        "--out",
        &s(&ik),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(ik.join("ik_summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["frames"], 73);
    assert_eq!(summary["markers_tracked"].as_array().unwrap().len(), 31);
    assert_eq!(summary["frames_not_converged"], 0);
    let rms = summary["marker_error_rms_mean_m"].as_f64().unwrap();
    assert!(rms > 0.01 && rms < 0.03, "{rms}");
    let mot = std::fs::read_to_string(ik.join("ik.mot")).unwrap();
    assert!(mot.contains("inDegrees=yes") && mot.contains("nRows=73"));
    let errors = std::fs::read_to_string(ik.join("marker_errors.sto")).unwrap();
    assert!(errors.contains("marker_error_RMS\tmarker_error_max\tmarker_error_max_index"));
    let id = tmp.join("id");
    let r = upright(&[
        "inverse-dynamics",
        &model,
        "--coordinates",
        &s(&ik.join("ik.mot")),
        "--external-loads",
        &s(&d.join("subject01_walk1_grf.xml")),
        "--cutoff",
        "6",
        "--out",
        &s(&id),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let sto = std::fs::read_to_string(id.join("inverse_dynamics.sto")).unwrap();
    assert!(sto.contains("nRows=73") && sto.contains("\tknee_angle_r_moment\t"));
    let processed = tmp.join("processed");
    let r = upright(&[
        "process",
        &s(&ik.join("ik.mot")),
        "--model",
        &model,
        "--out",
        &s(&processed),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let csv = std::fs::read_to_string(processed.join("processed.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("percent,pelvis_tilt_deg_mean,pelvis_tilt_deg_sd")
            && header.contains(",pelvis_tx_m_mean,")
            && header.contains(",knee_angle_r_deg_mean,"),
        "{header}"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn a_marker_file_that_contradicts_its_header_is_refused_with_its_line() {
    let Some(d) = data() else {
        return;
    };
    let tmp = std::env::temp_dir().join(format!("upright-lab-bad-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let text = std::fs::read_to_string(d.join("subject01_walk1.trc")).unwrap();
    let bad = tmp.join("bad.trc");
    std::fs::write(&bad, text.replacen("\t41\tmm", "\t40\tmm", 1)).unwrap();
    let r = upright(&[
        "ik",
        &s(&d.join("ik_test_subject01_simbody.osim")),
        "--markers",
        &s(&bad),
        "--out",
        &s(&tmp.join("out")),
    ]);
    assert_eq!(r.status.code(), Some(2));
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(
        e.contains("bad.trc:4:") && e.contains("NumMarkers = 40"),
        "{e}"
    );
    let r = upright(&[
        "ik",
        &s(&d.join("ik_test_subject01_simbody.osim")),
        "--markers",
        &s(&d.join("subject01_walk1.trc")),
        "--time",
        "7",
        "8",
        "--out",
        &s(&tmp.join("out")),
    ]);
    assert_eq!(r.status.code(), Some(2));
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(
        e.contains("7 to 8 s") && e.contains("subject01_walk1.trc"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}
