//! upright's expression reader against OpenSim 4.6's (Lepton): the formulas OpenSim
//! accepts have the same values at every recorded point (in f64 and as the value part of
//! dual numbers), and those it rejects are rejected (fixture made by
//! `tools/opensim-reference/make_expression_fixtures.py`).

mod common;

use num_dual::HyperDual64;
use serde_json::Value;
use upright_model::expression::Expression;

const VARIABLES: [&str; 2] = ["q", "qdot"];

fn fixture() -> Value {
    let path = common::fixtures().join("expressions.json");
    let text = std::fs::read_to_string(&path).expect("expressions.json");
    serde_json::from_str(&text).expect("json")
}

/// A recorded value: a number, or "nan", "inf", "-inf".
fn recorded(v: &Value) -> f64 {
    match v {
        Value::String(s) if s == "nan" => f64::NAN,
        Value::String(s) if s == "inf" => f64::INFINITY,
        Value::String(s) if s == "-inf" => f64::NEG_INFINITY,
        other => other.as_f64().expect("number"),
    }
}

/// Relative difference, 0 when both are the same non-finite value.
fn difference(ours: f64, theirs: f64) -> f64 {
    if theirs.is_nan() || ours.is_nan() || theirs.is_infinite() || ours.is_infinite() {
        let same = (theirs.is_nan() && ours.is_nan()) || ours == theirs;
        return if same { 0.0 } else { f64::INFINITY };
    }
    (ours - theirs).abs() / theirs.abs().max(1e-300)
}

#[test]
fn accepted_formulas_have_opensims_values() {
    let data = fixture();
    let points: Vec<(f64, f64)> = data["points"]
        .as_array()
        .expect("points")
        .iter()
        .map(|p| (p[0].as_f64().expect("q"), p[1].as_f64().expect("qdot")))
        .collect();
    let accepted = data["accepted"].as_array().expect("accepted");
    assert!(accepted.len() >= 80);
    let mut worst = (0.0_f64, String::new());
    for case in accepted {
        let text = case["expression"].as_str().expect("text");
        let e = Expression::parse(text, &VARIABLES)
            .unwrap_or_else(|err| panic!("OpenSim accepts {text:?}, upright: {err}"));
        for (&(q, qd), v) in points
            .iter()
            .zip(case["values"].as_array().expect("values"))
        {
            let theirs = recorded(v);
            let ours: f64 = e.eval(&[q, qd]);
            let d = difference(ours, theirs);
            assert!(
                d <= 1e-14 || (ours.abs() < 1e-300 && theirs.abs() < 1e-300),
                "{text:?} at q = {q}, qdot = {qd}: upright {ours}, OpenSim {theirs}"
            );
            if d > worst.0 {
                worst = (d, format!("{text:?} at ({q}, {qd})"));
            }
            // The value part of a dual evaluation is the same number.
            let dual: HyperDual64 =
                e.eval(&[HyperDual64::new(q, 1.0, 1.0, 0.0), HyperDual64::from(qd)]);
            let dd = difference(dual.re, theirs);
            assert!(
                dd <= 1e-14 || (dual.re.abs() < 1e-300 && theirs.abs() < 1e-300),
                "{text:?} at ({q}, {qd}): dual value {} vs {theirs}",
                dual.re
            );
        }
    }
    eprintln!(
        "largest relative difference from OpenSim: {:.2e} ({})",
        worst.0, worst.1
    );
}

#[test]
fn rejected_formulas_are_rejected() {
    let data = fixture();
    for case in data["rejected"].as_array().expect("rejected") {
        let text = case["expression"].as_str().expect("text");
        let lepton = case["lepton"].as_str().unwrap_or("");
        match Expression::parse(text, &VARIABLES) {
            Ok(_) => panic!("OpenSim rejects {text:?} ({lepton}); upright accepted it"),
            Err(e) => eprintln!("{text:?}: OpenSim: {lepton}; upright: {e}"),
        }
    }
}
