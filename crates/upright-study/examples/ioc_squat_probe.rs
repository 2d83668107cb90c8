//! One lower-level solve of the squat-to-stand IOC at given weights, started from the
//! study's first guess, from the truth's primal point, and from its primal and dual point:
//! status, iterations, time and loss of each (how `[lower] start` was chosen).
//!
//! `cargo run --release -p upright-study --example ioc_squat_probe -- [STUDY] w1 w2 w3 w4 w5`
//! (STUDY defaults to `studies/ioc_squat.toml`).

use std::path::PathBuf;
use upright_study::ioc_squat::{SquatCase, SquatIocStudy};

fn main() -> Result<(), String> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let study = match args.first() {
        Some(a) if a.ends_with(".toml") => PathBuf::from(args.remove(0)),
        _ => PathBuf::from("studies/ioc_squat.toml"),
    };
    let w = args
        .iter()
        .map(|a| {
            a.parse::<f64>()
                .map_err(|e| format!("weight `{a}`: {e}; give one number per goal"))
        })
        .collect::<Result<Vec<f64>, String>>()?;
    let s = SquatIocStudy::read(&study)?;
    let case = SquatCase::new(&s)?;
    if w.len() != case.goal_names().len() {
        return Err(format!(
            "{} weights given; the study has {} goals: {}",
            w.len(),
            case.goal_names().len(),
            case.goal_names().join(", ")
        ));
    }
    let truth = case.predict(case.truth(), None)?;
    let full = truth.warm_start().clone();
    let primal = upright_ocp::NlpStart {
        x: full.x.clone(),
        multipliers: None,
    };
    for (label, start) in [
        ("first guess", None),
        ("truth primal", Some(&primal)),
        ("truth primal and dual", Some(&full)),
    ] {
        let t = std::time::Instant::now();
        let r = case.predict(&w, start)?;
        println!(
            "{label}: {} after {} iterations, {:.1} s, loss {}",
            r.status,
            r.iterations,
            t.elapsed().as_secs_f64(),
            r.trajectory()
                .map_or("none".to_string(), |tr| format!("{:.4e}", case.loss(tr)))
        );
    }
    Ok(())
}
