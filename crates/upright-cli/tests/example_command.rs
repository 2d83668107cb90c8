//! The `upright example` command as a user runs it.

mod common;

use common::upright;

#[test]
fn json_output_has_the_documented_keys() {
    let out = upright(&["example", "ioc-lower", "--intervals", "50", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(v["status"], "optimal");
    assert_eq!(v["converged"], true);
    assert!(v["iterations"].as_u64().unwrap() > 0);
    let obj = v["objective"].as_f64().unwrap();
    assert!((obj - 15.7620293).abs() / 15.7620293 < 1e-6, "{obj}");
    assert!(v["solve_seconds"].as_f64().unwrap() > 0.0);
    assert_eq!(v["nlp"]["variables"], 404);
    assert_eq!(v["nlp"]["constraints"], 300);
}

#[test]
fn limited_memory_hessian_reaches_the_same_objective() {
    let out = upright(&[
        "example",
        "ioc-lower",
        "--intervals",
        "30",
        "--hessian",
        "limited-memory",
        "--tolerance",
        "1e-6",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let exact = upright(&["example", "ioc-lower", "--intervals", "30", "--json"]);
    let e: serde_json::Value = serde_json::from_slice(&exact.stdout).unwrap();
    let (a, b) = (
        v["objective"].as_f64().unwrap(),
        e["objective"].as_f64().unwrap(),
    );
    assert!((a - b).abs() / b < 1e-5, "{a} vs {b}");
}

#[test]
fn human_summary_names_status_and_objective() {
    let out = upright(&[
        "example",
        "cart-pole",
        "--intervals",
        "30",
        "--transcription",
        "trapezoidal",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("status      optimal") && text.contains("objective"),
        "{text}"
    );
}

#[test]
fn infeasible_run_exits_non_zero_and_names_constraints() {
    let out = upright(&[
        "example",
        "cart-pole",
        "--intervals",
        "30",
        "--umax",
        "1",
        "--max-iterations",
        "200",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("infeasible") && text.contains("defect of state"),
        "{text}"
    );
}

#[test]
fn unknown_options_and_values_are_errors() {
    let out = upright(&["example", "ioc-lower", "--bogus"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--bogus"));
    let out = upright(&["example", "ioc-lower", "--transcription", "rk4"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("rk4"));
    let out = upright(&["example", "ioc-lower", "--intervals", "0"]);
    assert!(!out.status.success());
    let out = upright(&["example", "cart-pole", "--umax=-3"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--umax"));
}

#[cfg(not(feature = "ipopt"))]
#[test]
fn ipopt_without_the_feature_says_how_to_get_it() {
    let out = upright(&["example", "ioc-lower", "--solver", "ipopt"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--features ipopt"));
}
