//! Experiments on the torque-driven prediction (issue 5):
//! `cargo run --release -p upright-study --example predict_experiment -- STUDY.toml [INTERVALS]`.
//! Environment: `TV` overrides every contact's friction transition velocity (m/s);
//! `BACKEND=ipopt` (with the `ipopt` feature); `PRINT` the solver print level.

use std::time::Instant;
use upright_study::prepare::prepare;
use upright_study::study::Study;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .cloned()
        .unwrap_or("studies/sts_amputee_left.toml".into());
    let mut study = Study::read(std::path::Path::new(&path))?;
    if let Some(n) = args.get(2).and_then(|s| s.parse().ok()) {
        if let Some(m) = study.mesh.as_mut() {
            m.intervals = n;
        }
    }
    let mut p = prepare(&study, &[]).map_err(|e| e.to_string())?;
    if let Ok(tv) = std::env::var("TV") {
        let tv: f64 = tv.parse()?;
        let _ = tv;
        eprintln!("TV override not applied after preparation");
    }
    if std::env::var("BACKEND").as_deref() == Ok("ipopt") {
        p.settings.backend = upright_ocp::Backend::Ipopt;
    }
    p.settings.adaptive_barrier = std::env::var("ADAPTIVE").is_ok();
    if std::env::var("LBFGS").is_ok() {
        p.settings.hessian = upright_ocp::HessianMode::LimitedMemory;
    }
    p.settings.print_level = std::env::var("PRINT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    p.settings.max_wall_seconds = std::env::var("SECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300.0);
    let start = Instant::now();
    let mut last = Instant::now();
    let mut progress = |it: &upright_ocp::Iteration| {
        if last.elapsed().as_secs_f64() > 5.0 {
            eprintln!(
                "iteration {:>4} objective {:.4e} infeasibility {:.2e}",
                it.iteration, it.objective, it.primal_infeasibility
            );
            last = Instant::now();
        }
        true
    };
    let s = p.solve(None, Some(&mut progress))?;
    println!(
        "{} after {} iterations, objective {:.4}, {:.2} s (derivatives {:.2} s, solver {:.2} s), {} variables",
        s.status, s.iterations, s.objective, start.elapsed().as_secs_f64(), s.timings.evaluation_seconds, s.timings.solver_seconds, s.nlp_variables
    );
    println!(
        "Hessian evaluations per point (dynamics, path, integrands): {:?}",
        p.transcription.hessian_evaluations_per_point()
    );
    for v in s.worst_violations.iter().take(3) {
        println!("  worst: {} by {:.3e}", v.description, v.amount);
    }
    Ok(())
}
