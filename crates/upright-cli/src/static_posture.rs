//! `upright static`: the muscle activations that hold a muscle-driven study's start or
//! end posture with the least `Σ a²` (the seed's eq. 5.7, like MocoInverse at one
//! instant), written to `static.json` with a human summary.

use crate::CliError;
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;
use upright_study::static_results::{solve_static, StaticResult, TaskEnd};
use upright_study::study::Study;

/// Which posture of the task.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum PostureChoice {
    /// The task's start (`task.initial`).
    Start,
    /// The task's end (`task.final`).
    End,
}

/// Arguments of `upright static`.
#[derive(Debug, Args)]
pub struct StaticArgs {
    /// A muscle-driven study file (with a `[muscles]` section), such as
    /// `studies/squat_to_stand_compliant.toml`.
    pub study: PathBuf,
    /// The posture to hold.
    #[arg(long, value_enum)]
    pub posture: PostureChoice,
    /// Output folder (created): `static.json`.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `upright static`: exit code 0 when the solve converged, 1 when not.
pub fn run(args: &StaticArgs) -> Result<ExitCode, CliError> {
    let study = Study::read(&args.study)?;
    let end = match args.posture {
        PostureChoice::Start => TaskEnd::Start,
        PostureChoice::End => TaskEnd::End,
    };
    let result = solve_static(&study, end)?;
    result.write(&args.out)?;
    for line in summary_lines(&result) {
        println!("{line}");
    }
    println!("written: {}", args.out.join("static.json").display());
    Ok(if result.converged {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The human summary: posture, status, `Σ a²`, the largest residual, then one line per
/// muscle.
fn summary_lines(r: &StaticResult) -> Vec<String> {
    let posture: Vec<String> = r
        .coordinates
        .iter()
        .map(|(n, v)| match r.coordinates_deg.get(n) {
            Some(d) => format!("{n} {d:.1}°"),
            None => format!("{n} {v:.4} m"),
        })
        .collect();
    let mut out = vec![
        format!(
            "{}: {} posture ({})",
            r.study_file,
            r.posture,
            posture.join(", ")
        ),
        format!(
            "{}: sum of squared activations {:.6}; largest residual {:.2e} N·m",
            r.status, r.sum_squared_activations, r.max_abs_residual
        ),
        format!(
            "{:<16} {:>10} {:>12} {:>12}",
            "muscle", "activation", "norm. force", "tendon N"
        ),
    ];
    for name in &r.muscle_order {
        if let Some(m) = r.muscles.get(name) {
            out.push(format!(
                "{name:<16} {:>10.4} {:>12.4} {:>12.1}",
                m.activation, m.normalized_tendon_force, m.tendon_force_n
            ));
        }
    }
    out
}
