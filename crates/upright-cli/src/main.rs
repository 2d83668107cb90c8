//! `upright`: predict human movement by optimal control.
//!
//! The commands only: each parses its arguments and calls the crate that does the work.
//! Must not know: formulation details (which pipeline a study takes is the study crate's).

mod bench;
mod bench_args;
mod bench_kkt;
mod bench_squat;
mod bench_sts;
mod bench_study;
mod choice;
mod equilibrium;
mod example;
mod ik;
mod inverse_dynamics;
mod ioc;
mod ioc_identifiability;
mod ioc_slurm;
mod model;
mod pipe;
mod png;
mod predict;
mod print;
mod process;
mod report;
mod slurm;
mod static_posture;
mod sweep;
mod sweep_slurm;
mod validate;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Predict human movement by optimal control on OpenSim models.
#[derive(Debug, Parser)]
#[command(name = "upright", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Solve one of the built-in known-answer problems.
    Example(example::ExampleArgs),
    /// Measure solve times (prints a table; see BENCHMARKS.md).
    Bench(bench::BenchArgs),
    /// Inspect an OpenSim model: `info`, `inverse-dynamics`.
    Model(model::ModelArgs),
    /// Static posture with some coordinates locked: free fall, direct static solve, or both.
    Equilibrium(equilibrium::EquilibriumArgs),
    /// Process measured joint angles into a ground truth: filter, differentiate, cut at
    /// motion onset and end, normalise time, average trials.
    Process(process::ProcessArgs),
    /// Inverse kinematics of a marker trial (`.trc`), as OpenSim's InverseKinematicsTool
    /// poses it: ik.mot, marker_errors.sto, ik_summary.json.
    Ik(ik::IkArgs),
    /// Inverse dynamics of a recorded motion with measured external loads (OpenSim's
    /// InverseDynamicsTool problem): inverse_dynamics.sto, kinematics.sto.
    InverseDynamics(inverse_dynamics::InverseDynamicsArgs),
    /// Inverse optimal control: recover objective weights from a study file (TOML).
    Ioc(ioc::IocArgs),
    /// Predict a motion from a study file: solution.sto, timeseries.csv, summary.json.
    Predict(predict::PredictArgs),
    /// Muscle activations holding a muscle-driven study's start or end posture with the
    /// least sum of squares: static.json.
    Static(static_posture::StaticArgs),
    /// Run every member of a study's parameter list (a sweep), resumable.
    Sweep(sweep::SweepArgs),
    /// One self-contained HTML report of result folders: animation, plots, tables.
    Report(report::ReportArgs),
    /// Compare a prediction with experimental mean and SD: RMSE, MAE (in SD), Pearson's r.
    Validate(validate::ValidateArgs),
}

/// Any error a subcommand reports.
pub type CliError = Box<dyn std::error::Error>;

fn main() -> ExitCode {
    pipe::exit_quietly_on_closed_output();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Example(a) => example::run(&a).map_err(CliError::from),
        Command::Bench(a) => bench::run(&a),
        Command::Model(a) => model::run(&a),
        Command::Equilibrium(a) => equilibrium::run(&a),
        Command::Ik(a) => ik::run(&a),
        Command::InverseDynamics(a) => inverse_dynamics::run(&a),
        Command::Ioc(a) => ioc::run(&a),
        Command::Process(a) => process::run(&a),
        Command::Predict(a) => predict::run(&a),
        Command::Static(a) => static_posture::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::Report(a) => report::run(&a),
        Command::Validate(a) => validate::run(&a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
