//! `upright example`: the built-in known-answer problems.

use crate::print;
use clap::{Args, ValueEnum};
use std::process::ExitCode;
use upright_ocp::problems::{cart_pole, ioc_lower};
use upright_ocp::{
    Backend, Ocp, OcpError, OcpFunctions, OcpSpec, Scheme, Solution, SolverSettings, Trajectory,
    Transcription, TranscriptionSettings,
};

/// Which example.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Example {
    /// The seed's eq. 5.4: lower level of the inverse-optimal-control test problem.
    IocLower,
    /// Cart-pole swing-up (Kelly's tutorial).
    CartPole,
}

/// Collocation scheme as typed on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SchemeArg {
    /// Explicit Euler.
    Euler,
    /// Trapezoidal.
    Trapezoidal,
    /// Hermite-Simpson (separated form).
    HermiteSimpson,
}

impl From<SchemeArg> for Scheme {
    fn from(s: SchemeArg) -> Self {
        match s {
            SchemeArg::Euler => Scheme::Euler,
            SchemeArg::Trapezoidal => Scheme::Trapezoidal,
            SchemeArg::HermiteSimpson => Scheme::HermiteSimpson,
        }
    }
}

/// NLP backend as typed on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SolverArg {
    /// Pure-Rust interior point (default).
    Ripopt,
    /// IPOPT (build with `--features ipopt`).
    Ipopt,
}

impl From<SolverArg> for Backend {
    fn from(s: SolverArg) -> Self {
        match s {
            SolverArg::Ripopt => Backend::Ripopt,
            SolverArg::Ipopt => Backend::Ipopt,
        }
    }
}

/// Hessian of the Lagrangian as typed on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum HessianArg {
    /// Exact, from dual numbers.
    Exact,
    /// Limited-memory BFGS approximation.
    LimitedMemory,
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
    #[arg(long, value_enum, default_value_t = SchemeArg::HermiteSimpson)]
    pub transcription: SchemeArg,
    /// NLP solver.
    #[arg(long, value_enum, default_value_t = SolverArg::Ripopt)]
    pub solver: SolverArg,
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
    #[arg(long, value_enum, default_value_t = HessianArg::Exact)]
    pub hessian: HessianArg,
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
    let mut settings =
        TranscriptionSettings::new(args.transcription.into(), args.intervals as usize);
    settings.parallel = if args.serial {
        upright_ocp::Parallelism::Never
    } else {
        upright_ocp::Parallelism::Auto
    };
    if !args.tied_midpoint_controls {
        settings.midpoint_controls = upright_ocp::MidpointControls::Free;
    }
    let solver = SolverSettings {
        backend: args.solver.into(),
        tolerance: args.tolerance,
        constraint_tolerance: args.tolerance,
        max_iterations: args.max_iterations,
        print_level: args.print_level,
        hessian: match args.hessian {
            HessianArg::Exact => upright_ocp::HessianMode::Exact,
            HessianArg::LimitedMemory => upright_ocp::HessianMode::LimitedMemory,
        },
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
