//! `ExpressionBasedCoordinateForce` read from `.osim`: applied wherever a
//! `SpringGeneralizedForce` is (independent, coupled, locked, translational coordinates;
//! inverse and forward dynamics; duals), listed in the summary, and refused with a
//! located message when its formula is bad.

mod common;

use num_dual::DualSVec64;
use upright_model::dynamics::{forward_dynamics, inverse_dynamics, ForceSet};
use upright_model::report::summary;
use upright_model::{parse_str, Model, ModelError, ReadOptions};

/// The verification model (couplers, translational coordinates, contact) with its forces
/// replaced by `forces`; `b1` locked when `lock`.
fn verification(forces: &str, lock: bool) -> String {
    let text = std::fs::read_to_string(common::fixtures().join("verification.osim"))
        .expect("verification.osim");
    let start = text.find("<SpringGeneralizedForce").expect("spring");
    let end = text.find("</SpringGeneralizedForce>").expect("spring end")
        + "</SpringGeneralizedForce>".len();
    let mut out = format!("{}{forces}{}", &text[..start], &text[end..]);
    if lock {
        out = out.replace(
            "<Coordinate name=\"b1\">",
            "<Coordinate name=\"b1\"><locked>true</locked>",
        );
    }
    out
}

fn load(text: &str) -> Result<Model, ModelError> {
    parse_str(text, "verification.osim", ReadOptions::default())
}

fn spring(name: &str, coordinate: &str, k: f64, rest: f64, c: f64) -> String {
    format!(
        "<SpringGeneralizedForce name=\"{name}\"><coordinate>{coordinate}</coordinate>\
         <stiffness>{k}</stiffness><rest_length>{rest}</rest_length>\
         <viscosity>{c}</viscosity></SpringGeneralizedForce>"
    )
}

fn formula(name: &str, coordinate: &str, expression: &str) -> String {
    format!(
        "<ExpressionBasedCoordinateForce name=\"{name}\"><coordinate>{coordinate}</coordinate>\
         <expression>{expression}</expression></ExpressionBasedCoordinateForce>"
    )
}

/// Springs, and the same springs written as formulas, on an independent (b1), a coupled
/// (d1) and a translational (t1) coordinate.
fn pair(lock: bool) -> (Model, Model) {
    let springs = [
        spring("s_b1", "b1", 30.0, 0.2, 1.5),
        spring("s_d1", "d1", 12.0, -0.1, 0.4),
        spring("s_t1", "t1", 900.0, 0.01, 20.0),
    ]
    .concat();
    let formulas = [
        formula("f_b1", "b1", "-30*(q-0.2) - 1.5*qdot"),
        formula("f_d1", "d1", "-(q - -0.1)*12 - qdot*0.4"),
        formula("f_t1", "t1", "-900 * (q - 0.01) - 20 * qdot"),
    ]
    .concat();
    let a = load(&verification(&springs, lock)).expect("springs");
    let b = load(&verification(&formulas, lock)).expect("formulas");
    assert_eq!(b.expression_forces.len(), 3);
    assert!(b.springs.is_empty() && a.springs.len() == 3);
    (a, b)
}

fn state(m: &Model, k: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = m.ndof();
    let s = |i: usize, f: f64| ((i as f64 + 1.0) * f + k as f64).sin();
    (
        (0..n).map(|i| 0.3 * s(i, 0.7)).collect(),
        (0..n).map(|i| 1.1 * s(i, 1.3)).collect(),
        (0..n).map(|i| 2.0 * s(i, 0.4)).collect(),
    )
}

fn close(a: &[f64], b: &[f64]) -> bool {
    let scale = b.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-13 * scale)
}

#[test]
fn formulas_act_as_springs_do() {
    for lock in [false, true] {
        let (springs, formulas) = pair(lock);
        for k in 0..5 {
            let (q, u, a) = state(&springs, k);
            for set in [ForceSet::default(), ForceSet::none()] {
                let ia = inverse_dynamics(&springs, &q, &u, &a, None, set);
                let ib = inverse_dynamics(&formulas, &q, &u, &a, None, set);
                assert!(close(&ib.generalized_forces, &ia.generalized_forces));
                assert!(close(&ib.full, &ia.full));
            }
            let fa = forward_dynamics(&springs, &q, &u, None, ForceSet::default());
            let fb = forward_dynamics(&formulas, &q, &u, None, ForceSet::default());
            assert!(close(&fb.expect("fd"), &fa.expect("fd")));
        }
    }
}

#[test]
fn formulas_differentiate_as_springs_do() {
    const N: usize = 4;
    let (springs, formulas) = pair(false);
    let (q, u, a) = state(&springs, 2);
    let seed = |v: &[f64], off: usize| -> Vec<DualSVec64<N>> {
        v.iter()
            .enumerate()
            .map(|(i, &x)| {
                let d = DualSVec64::<N>::from_re(x);
                // b1 and t1 (and through the coupler d1) get derivative directions.
                match i.checked_sub(off) {
                    Some(j) if j < N => d.derivative(j),
                    _ => d,
                }
            })
            .collect()
    };
    let (qd, ud) = (seed(&q, 3), seed(&u, 3));
    let ad: Vec<DualSVec64<N>> = a.iter().map(|&x| DualSVec64::from_re(x)).collect();
    let ta = inverse_dynamics(&springs, &qd, &ud, &ad, None, ForceSet::default());
    let tb = inverse_dynamics(&formulas, &qd, &ud, &ad, None, ForceSet::default());
    for (x, y) in tb.generalized_forces.iter().zip(&ta.generalized_forces) {
        assert!((x.re - y.re).abs() < 1e-12);
        let (dx, dy) = (x.eps.0, y.eps.0);
        match (dx, dy) {
            (Some(dx), Some(dy)) => {
                for j in 0..N {
                    assert!((dx[j] - dy[j]).abs() < 1e-10, "{} vs {}", dx[j], dy[j]);
                }
            }
            (None, None) => {}
            _ => panic!("derivatives present in one only"),
        }
    }
}

#[test]
fn disabled_and_default_formulas() {
    let off = "<ExpressionBasedCoordinateForce name=\"off\"><appliesForce>false</appliesForce>\
               <coordinate>b1</coordinate><expression>100*q</expression>\
               </ExpressionBasedCoordinateForce>";
    let none = "<ExpressionBasedCoordinateForce name=\"zero\"><coordinate>b1</coordinate>\
                </ExpressionBasedCoordinateForce>";
    let m = load(&verification(&format!("{off}{none}"), false)).expect("model");
    assert_eq!(m.expression_forces.len(), 1);
    assert_eq!(m.expression_forces[0].name, "zero");
    assert_eq!(m.expression_forces[0].expression().text(), "0.0");
}

#[test]
fn summary_lists_the_formula() {
    let m = load(&verification(&formula("knee", "b1", "-2*exp(3*q)"), false)).expect("m");
    let s = summary(&m);
    let f = s.forces.iter().find(|f| f.name == "knee").expect("listed");
    assert_eq!(f.kind, "ExpressionBasedCoordinateForce");
    assert_eq!(f.acts_on, "b1");
    assert_eq!(f.expression.as_deref(), Some("-2*exp(3*q)"));
    let json = serde_json::to_value(&s).expect("json");
    let forces = json["forces"].as_array().expect("forces");
    let knee = forces.iter().find(|f| f["name"] == "knee").expect("knee");
    assert_eq!(knee["expression"], "-2*exp(3*q)");
    // Other forces carry no expression key.
    assert!(forces
        .iter()
        .filter(|f| f["name"] != "knee")
        .all(|f| f.get("expression").is_none()));
}

#[test]
fn bad_formulas_are_located_errors() {
    let cases = [
        (
            "2*foo(q)",
            "at character 3: unknown function 'foo': the functions are sqrt",
        ),
        (
            "k*q",
            "at character 1: unknown variable 'k': the variables are q, qdot",
        ),
        ("exp(q", "unbalanced parentheses"),
        ("", "unexpected end of expression"),
        ("q^^2", "at character 3: unexpected '^'"),
    ];
    for (text, needle) in cases {
        let e = load(&verification(&formula("knee_passive", "b1", text), false))
            .expect_err("bad formula");
        let msg = e.to_string();
        assert!(msg.contains(needle), "{text}: {msg}");
        assert!(
            msg.starts_with("verification.osim:")
                && msg.contains("<ExpressionBasedCoordinateForce> 'knee_passive'")
                && msg.contains(&format!("<expression> = '{text}'")),
            "{msg}"
        );
        match e {
            ModelError::Invalid(d) => assert_eq!(d.property, "expression"),
            other => panic!("{other:?}"),
        }
    }
    let e = load(&verification(&formula("f", "nope", "q"), false)).expect_err("coordinate");
    assert!(e.to_string().contains("coordinate 'nope' not found"), "{e}");
}
