//! `upright ioc` as a user runs it, on small budgets (the full study is a benchmark).

mod common;

use common::upright;

use std::path::{Path, PathBuf};

fn study() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../studies/ioc_general.toml")
        .to_string_lossy()
        .into_owned()
}

/// A fresh, existing temporary folder for test `name`.
fn temp(name: &str) -> PathBuf {
    let d = common::temp(&format!("ioc-{name}"));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The `weights` array of a summary.
fn weights(summary: &serde_json::Value) -> Vec<f64> {
    summary["weights"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

fn lines(p: &Path) -> usize {
    std::fs::read_to_string(p).unwrap().lines().count()
}

#[test]
fn one_seed_writes_summary_and_history_and_restarts() {
    let out = temp("one");
    let o = out.to_string_lossy().into_owned();
    let args = [
        "ioc",
        &study(),
        "--out",
        &o,
        "--seed",
        "2",
        "--budget",
        "14",
        "--quiet",
    ];
    let r = upright(&args);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["evaluations"], 14);
    let w = weights(&s);
    assert_eq!(w.len(), 4);
    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-9);
    let e = s["weight_error"].as_f64().unwrap();
    assert!(e > 0.0 && e < 1.0, "{e}");
    assert!(s["best_loss"].as_f64().unwrap() >= 0.0);
    assert!(s["solve_seconds"].as_f64().unwrap() > 0.0);
    assert_eq!(lines(&out.join("history.csv")), 15);
    // Run again: everything is replayed from the history, no solve is repeated.
    let again = upright(&args);
    assert!(again.status.success());
    assert_eq!(lines(&out.join("history.csv")), 15);
    let s2: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s2["weights"], s["weights"]);
    // Another seed into the same folder does not replay this seed's history.
    let other = upright(&[
        "ioc",
        &study(),
        "--out",
        &o,
        "--seed",
        "3",
        "--budget",
        "14",
        "--quiet",
    ]);
    assert!(!other.status.success());
    let e = String::from_utf8_lossy(&other.stderr);
    assert!(
        e.contains("history.csv") && e.contains("another run"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn all_seeds_write_the_table_and_baselines_run() {
    let out = temp("all");
    let study_file = out.join("study.toml");
    let text = std::fs::read_to_string(study())
        .unwrap()
        .replace("seeds = [1, 2, 3, 4, 5, 6]", "seeds = [1, 2]")
        .replace("budget = 100 ", "budget = 12 ");
    std::fs::write(&study_file, text).unwrap();
    let o = out.join("bayes").to_string_lossy().into_owned();
    let r = upright(&["ioc", &study_file.to_string_lossy(), "--out", &o]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(stderr.contains("seed 2: evaluation   12/12"), "{stderr}");
    assert!(stderr.contains("best") && stderr.contains("s/evaluation"));
    let table = std::fs::read_to_string(out.join("bayes/table.md")).unwrap();
    assert!(
        table.contains("| Mean |") && table.contains("| SD |"),
        "{table}"
    );
    assert!(table.contains("| 1 |") && table.contains("| 2 |"));
    assert_eq!(lines(&out.join("bayes/history.csv")), 1 + 2 * 12);
    for opt in ["pso", "ga"] {
        let o = out.join(opt).to_string_lossy().into_owned();
        let r = upright(&[
            "ioc",
            &study_file.to_string_lossy(),
            "--out",
            &o,
            "--seed",
            "1",
            "--optimizer",
            opt,
            "--budget",
            "50",
            "--quiet",
        ]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let s: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(out.join(opt).join("summary.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(s["evaluations"], 50);
        assert_eq!(s["optimizer"], opt);
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_misspelt_key_names_the_key_and_the_file() {
    let out = temp("bad");
    let bad = out.join("bad.toml");
    let text = std::fs::read_to_string(study())
        .unwrap()
        .replace("batch = 2", "bacth = 2");
    std::fs::write(&bad, text).unwrap();
    let r = upright(&[
        "ioc",
        &bad.to_string_lossy(),
        "--out",
        &out.to_string_lossy(),
    ]);
    assert!(!r.status.success());
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(e.contains("bacth") && e.contains("bad.toml"), "{e}");
    // A value out of range is named too.
    let text = std::fs::read_to_string(study()).unwrap().replace(
        "weights = [0.1, 0.2, 0.3, 0.4]",
        "weights = [0.1, 0.2, 0.3]",
    );
    std::fs::write(&bad, text).unwrap();
    let r = upright(&[
        "ioc",
        &bad.to_string_lossy(),
        "--out",
        &out.to_string_lossy(),
    ]);
    assert!(!r.status.success());
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(e.contains("truth.weights") && e.contains("bad.toml"), "{e}");
    let _ = std::fs::remove_dir_all(&out);
}

/// Whether the shared squat model is beside the checkout ([`common::shared_model`]).
fn squat_model_present() -> bool {
    common::shared_model("squatToStand_3dof9musc.osim").is_some()
}

/// A squat-to-stand IOC study on a coarse mesh and a tiny budget, next to the repository's
/// eq.-5.6 study.
fn squat_study(dir: &Path) -> PathBuf {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let lower = repo.join("studies/squat_to_stand_eq56.toml");
    let text = std::fs::read_to_string(repo.join("studies/ioc_squat.toml"))
        .unwrap()
        .replace(
            "study = \"squat_to_stand_eq56.toml\"",
            &format!("study = \"{}\"", lower.display()),
        )
        .replace("intervals = 15 ", "intervals = 6 ")
        .replace("trials = 3 ", "trials = 1 ")
        .replace("initial_points = 10", "initial_points = 3");
    let f = dir.join("ioc_squat_small.toml");
    std::fs::write(&f, text).unwrap();
    f
}

#[test]
fn squat_to_stand_case_reports_weights_and_joint_rmse_and_restarts() {
    if !squat_model_present() {
        return;
    }
    let out = temp("squat");
    let file = squat_study(&out);
    let o = out.join("run").to_string_lossy().into_owned();
    let f = file.to_string_lossy().into_owned();
    let args = [
        "ioc", &f, "--out", &o, "--seed", "1", "--budget", "4", "--quiet",
    ];
    let r = upright(&args);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let run = out.join("run");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["evaluations"], 4);
    let w = weights(&s);
    assert_eq!(w.len(), 5, "one weight per eq. 5.6 goal");
    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-9);
    assert!(s["weight_error"].as_f64().unwrap() > 0.0);
    for j in ["ankle_angle_r", "knee_angle_r", "hip_flexion_r"] {
        let v = s[format!("rmse_{j}_deg")].as_f64().unwrap();
        assert!(v.is_finite() && v >= 0.0, "{j}: {v}");
        assert!(s[format!("rmse_truth_{j}_deg")].as_f64().is_some());
    }
    let fit = s["fit_to_noise"].as_f64().unwrap();
    assert!(fit.is_finite() && fit > 0.5, "fit_to_noise {fit}");
    assert_eq!(lines(&run.join("history.csv")), 5);
    let again = upright(&args);
    assert!(again.status.success());
    assert_eq!(lines(&run.join("history.csv")), 5, "no solve repeated");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn squat_truth_weights_must_match_the_lower_level_goals() {
    if !squat_model_present() {
        return;
    }
    let out = temp("squat-bad");
    let file = squat_study(&out);
    let text = std::fs::read_to_string(&file).unwrap().replace(
        "weights = [0.1, 0.3, 0.2, 0.25, 0.15]",
        "weights = [0.25, 0.25, 0.25, 0.25]",
    );
    std::fs::write(&file, text).unwrap();
    let o = out.join("run").to_string_lossy().into_owned();
    let r = upright(&["ioc", &file.to_string_lossy(), "--out", &o, "--quiet"]);
    assert!(!r.status.success());
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(
        e.contains("truth.weights") && e.contains("5 goals") && e.contains("ioc_squat_small.toml"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// The singular values and directions of an `identifiability.json`.
fn directions(dir: &Path) -> Vec<(f64, Vec<f64>)> {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("identifiability.json")).unwrap())
            .unwrap();
    v["directions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| (d["singular_value"].as_f64().unwrap(), weights(d)))
        .collect()
}

#[test]
fn identifiability_of_the_general_case_sees_every_direction() {
    let out = temp("ident");
    let o = out.to_string_lossy().into_owned();
    let (_, text) = common::upright_ok(&["ioc", &study(), "--out", &o, "--identifiability"]);
    assert!(text.contains("Singular value"), "{text}");
    let d = directions(&out);
    assert_eq!(d.len(), 3, "d - 1 directions for 4 weights");
    for (k, (s, w)) in d.iter().enumerate() {
        assert!(
            w.iter().sum::<f64>().abs() < 1e-12,
            "direction {k} leaves the simplex"
        );
        assert!((w.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(*s > 0.05, "direction {k}: singular value {s}");
    }
    assert!(d.windows(2).all(|p| p[0].0 >= p[1].0), "most visible first");
    // Elsewhere than at the truth, with --at; the truth is kept for reference.
    let elsewhere = out.join("at");
    let e = elsewhere.to_string_lossy().into_owned();
    let with_at = |at: &str| {
        upright(&[
            "ioc",
            &study(),
            "--out",
            &e,
            "--identifiability",
            "--at",
            at,
        ])
    };
    common::ok(&with_at("0.25,0.25,0.25,0.25"));
    let v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(elsewhere.join("identifiability.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(v["at"], serde_json::json!([0.25, 0.25, 0.25, 0.25]));
    assert_eq!(v["truth"], serde_json::json!([0.1, 0.2, 0.3, 0.4]));
    assert_ne!(
        directions(&elsewhere),
        d,
        "another point, another sensitivity"
    );
    for (at, says) in [("0.5,0.5", "4 goals"), ("0.5,0.5,0.5,0.5", "sum to 1")] {
        let r = with_at(at);
        assert!(!r.status.success());
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(
            err.contains(says) && err.contains("ioc_general.toml"),
            "{at}: {err}"
        );
    }
    let r = upright(&["ioc", &study(), "--out", &e, "--step", "0.01"]);
    assert!(!r.status.success(), "--step alone is refused");
    // After a search in the same folder, the recovered weights' error is split along the
    // directions; the directions are an orthonormal basis of the simplex's tangent space,
    // so the squares of the parts sum to e_r².
    common::upright_ok(&[
        "ioc",
        &study(),
        "--out",
        &o,
        "--seed",
        "1",
        "--budget",
        "12",
        "--quiet",
    ]);
    let (_, text) = common::upright_ok(&["ioc", &study(), "--out", &o, "--identifiability"]);
    assert!(text.contains("Error of the recovered weights"), "{text}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("identifiability.json")).unwrap())
            .unwrap();
    let r = &v["recovered"][0];
    let e = r["weight_error"].as_f64().unwrap();
    let parts: f64 = r["relative_error_along_directions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap().powi(2))
        .sum();
    assert!(
        e > 0.0 && (parts.sqrt() - e).abs() < 1e-9 * e.max(1.0),
        "e_r {e}, parts {parts}"
    );
    // A step larger than the smallest weight (0.1) would leave the simplex.
    let r = upright(&[
        "ioc",
        &study(),
        "--out",
        &o,
        "--identifiability",
        "--step",
        "0.2",
    ]);
    assert!(!r.status.success());
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(e.contains("leaves the simplex") && e.contains("0.2"), "{e}");
    let _ = std::fs::remove_dir_all(&out);
}

/// Joint angles alone see two of the four directions of the eq.-5.6 weights: the
/// activation and tendon-force goals trade against each other almost invisibly.
#[test]
fn squat_joint_angles_leave_two_weight_directions_nearly_unseen() {
    if !squat_model_present() {
        return;
    }
    let out = temp("squat-ident");
    let file = squat_study(&out);
    let text = std::fs::read_to_string(&file)
        .unwrap()
        .replace("intervals = 6 ", "intervals = 8 ");
    std::fs::write(&file, text).unwrap();
    let o = out.join("run").to_string_lossy().into_owned();
    let f = file.to_string_lossy().into_owned();
    common::upright_ok(&["ioc", &f, "--out", &o, "--identifiability", "--quiet"]);
    let d = directions(&out.join("run"));
    assert_eq!(d.len(), 4);
    assert!(
        d[1].0 > 10.0 * d[2].0,
        "singular values {:?}",
        d.iter().map(|x| x.0).collect::<Vec<_>>()
    );
    // The least visible direction is mostly activations against tendon forces.
    let w = &d[3].1;
    assert!(
        w[0] * w[1] < 0.0 && w[1].abs() > 0.6,
        "least visible direction {w:?}"
    );
    // With the activations in the loss (synthetic EMG), the third direction becomes
    // visible against the noise: the step that moves the prediction by the noise shrinks.
    let noise_step = |dir: &Path| -> Vec<f64> {
        let v: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("identifiability.json")).unwrap(),
        )
        .unwrap();
        v["directions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d["indistinct_step"].as_f64().unwrap())
            .collect()
    };
    let angles_only = noise_step(&out.join("run"));
    let text = with_activations(&std::fs::read_to_string(&file).unwrap());
    std::fs::write(&file, text).unwrap();
    let o = out.join("emg").to_string_lossy().into_owned();
    common::upright_ok(&["ioc", &f, "--out", &o, "--identifiability", "--quiet"]);
    let with_emg = noise_step(&out.join("emg"));
    assert!(
        with_emg[2] < 0.5 * angles_only[2],
        "steps indistinct from the noise: angles {angles_only:?}, with activations {with_emg:?}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// The study text with the activations weighted 1 in the loss.
fn with_activations(text: &str) -> String {
    assert!(
        text.contains("activations = 0.0 "),
        "the squat IOC study has [loss] activations"
    );
    text.replace("activations = 0.0 ", "activations = 1.0 ")
}

#[test]
fn squat_case_with_activations_in_the_loss_reports_their_error() {
    if !squat_model_present() {
        return;
    }
    let out = temp("squat-emg");
    let file = squat_study(&out);
    let text = with_activations(
        &std::fs::read_to_string(&file)
            .unwrap()
            .replace("intervals = 6 ", "intervals = 8 "),
    );
    std::fs::write(&file, text).unwrap();
    let o = out.join("run").to_string_lossy().into_owned();
    let f = file.to_string_lossy().into_owned();
    common::upright_ok(&[
        "ioc", &f, "--out", &o, "--seed", "1", "--budget", "3", "--quiet",
    ]);
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("run").join("summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(s["evaluations"], 3);
    let a = s["rmse_truth_activations"].as_f64().unwrap();
    assert!(a.is_finite() && a > 0.0 && a < 0.5, "activation RMSE {a}");
    let _ = std::fs::remove_dir_all(&out);
}
