//! `upright example`: the built-in known-answer problems.

use crate::choice::choice;
use crate::print;
use clap::{Args, ValueEnum};
use std::process::ExitCode;
use upright_ocp::problems::{cart_pole, ioc_lower};
use upright_ocp::{
    Backend, HessianMode, Ocp, OcpError, OcpFunctions, OcpSpec, Scheme, Solution, SolverSettings,
    Trajectory, Transcription, TranscriptionSettings,
};

/// Which example.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Example {
    /// The seed's eq. 5.4: lower level of the inverse-optimal-control test problem.
    IocLower,
    /// Cart-pole swing-up (Kelly's tutorial).
    CartPole,
}

/// Arguments of `upright example`.
#[derive(Debug, Args)]
pub struct ExampleArgs {
    /// The problem.
    #[arg(value_enum)]
    pub problem: Example,
    /// Mesh intervals.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..))]
    pub intervals: u32,
    /// Collocation scheme.
    #[arg(long, value_parser = choice(&Scheme::ALL, Scheme::name), default_value = "hermite-simpson")]
    pub transcription: Scheme,
    /// NLP solver.
    #[arg(long, value_parser = choice(&Backend::ALL, Backend::name), default_value = "ripopt")]
    pub solver: Backend,
    /// Cart-pole force bound |u| <= U (N).
    #[arg(long, default_value_t = 20.0)]
    pub umax: f64,
    /// Tie Hermite-Simpson midpoint controls to the mean of their interval's ends (Moco's
    /// default); without this flag they are free, as in the published reference values.
    #[arg(long)]
    pub tied_midpoint_controls: bool,
    /// Convergence tolerance.
    #[arg(long, default_value_t = 1e-8)]
    pub tolerance: f64,
    /// Hessian of the Lagrangian.
    #[arg(long, value_parser = choice(&HessianMode::ALL, HessianMode::name), default_value = "exact")]
    pub hessian: HessianMode,
    /// Iteration limit.
    #[arg(long, default_value_t = 1000)]
    pub max_iterations: usize,
    /// Evaluate grid points on one thread (default: in parallel on large grids).
    #[arg(long)]
    pub serial: bool,
    /// Print one JSON object on stdout instead of the human summary.
    #[arg(long)]
    pub json: bool,
    /// Solver print level (0-12).
    #[arg(long, default_value_t = 0)]
    pub print_level: u8,
}

/// Builds and solves the chosen example.
pub fn solve_example(args: &ExampleArgs) -> Result<Solution, OcpError> {
    if !args.umax.is_finite() || args.umax <= 0.0 {
        return Err(OcpError::InvalidSetting {
            name: "--umax",
            value: args.umax.to_string(),
            accepted: "a finite force bound greater than zero (N)",
        });
    }
    let mut settings = TranscriptionSettings::new(args.transcription, args.intervals as usize);
    settings.parallel = if args.serial {
        upright_ocp::Parallelism::Never
    } else {
        upright_ocp::Parallelism::Auto
    };
    if !args.tied_midpoint_controls {
        settings.midpoint_controls = upright_ocp::MidpointControls::Free;
    }
    let solver = SolverSettings {
        backend: args.solver,
        tolerance: args.tolerance,
        constraint_tolerance: args.tolerance,
        max_iterations: args.max_iterations,
        print_level: args.print_level,
        hessian: args.hessian,
        ..Default::default()
    };
    match args.problem {
        Example::IocLower => solve(
            ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
            ioc_lower::IocLower,
            &ioc_lower::guess(),
            settings,
            &solver,
        ),
        Example::CartPole => solve(
            cart_pole::spec(args.umax),
            cart_pole::CartPole::default(),
            &cart_pole::guess(),
            settings,
            &solver,
        ),
    }
}

fn solve<F: OcpFunctions>(
    spec: OcpSpec,
    f: F,
    guess: &Trajectory,
    settings: TranscriptionSettings,
    solver: &SolverSettings,
) -> Result<Solution, OcpError> {
    let t = Transcription::new(Ocp::new(spec, f)?, settings)?;
    t.solve(guess, solver)
}

/// Runs `upright example`.
pub fn run(args: &ExampleArgs) -> Result<ExitCode, OcpError> {
    let sol = solve_example(args)?;
    if args.json {
        println!("{}", print::solution_json(&sol));
    } else {
        print::solution_human(&sol);
    }
    Ok(if sol.converged() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
