//! `upright bench`: solve-time measurements of the capabilities with speed targets.

pub use crate::bench_args::{BenchArgs, Suite};
use crate::example::{solve_example, Example, ExampleArgs};
use std::process::ExitCode;
use std::time::Instant;
use upright_ocp::problems::ioc_lower;
use upright_ocp::{
    MidpointControls, Nlp, Ocp, OcpError, Scheme, Solution, SolverSettings, Transcription,
    TranscriptionSettings,
};

/// Seconds for one full derivative evaluation (constraints, gradient, Jacobian, Hessian) of
/// eq. 5.4 at its solution, averaged over `reps` evaluations at fresh points.
fn evaluation_seconds(n: usize, reps: usize, parallel: bool) -> Result<f64, OcpError> {
    let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, n);
    ts.parallel = if parallel {
        upright_ocp::Parallelism::Auto
    } else {
        upright_ocp::Parallelism::Never
    };
    ts.midpoint_controls = MidpointControls::Free;
    let t = Transcription::new(
        Ocp::new(
            ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
            ioc_lower::IocLower,
        )?,
        ts,
    )?;
    let sol = t.solve(&ioc_lower::guess(), &SolverSettings::default())?;
    let mut x = sol.warm_start().x.clone();
    let (nv, m) = (Nlp::num_variables(&t), Nlp::num_constraints(&t));
    let (mut g, mut c) = (vec![0.0; nv], vec![0.0; m]);
    let mut jv = vec![0.0; t.jacobian_structure().0.len()];
    let mut hv = vec![0.0; t.hessian_structure().0.len()];
    let lambda = vec![0.5; m];
    let start = Instant::now();
    for r in 0..reps {
        // A new point each time, so no cached values are reused.
        x[0] += 1e-9 * (r + 1) as f64;
        t.constraints(&x, &mut c);
        t.gradient(&x, &mut g);
        t.jacobian_values(&x, &mut jv);
        t.hessian_values(&x, 1.0, &lambda, &mut hv);
    }
    Ok(start.elapsed().as_secs_f64() / reps as f64)
}

struct Row {
    name: &'static str,
    n: u32,
    iterations: usize,
    total: f64,
    setup: f64,
    eval: f64,
    solver: f64,
    objective: f64,
    status: upright_ocp::SolveStatus,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn measure(problem: Example, n: u32, args: &BenchArgs) -> Result<Row, OcpError> {
    let ex = ExampleArgs {
        problem,
        intervals: n,
        transcription: Scheme::HermiteSimpson,
        solver: args.solver,
        umax: 20.0,
        tied_midpoint_controls: false,
        serial: args.serial,
        hessian: upright_ocp::HessianMode::Exact,
        tolerance: 1e-8,
        max_iterations: 1000,
        json: false,
        print_level: 0,
    };
    let runs: Vec<Solution> = (0..args.repeats)
        .map(|_| solve_example(&ex))
        .collect::<Result<_, _>>()?;
    let pick = |f: fn(&Solution) -> f64| median(runs.iter().map(f).collect());
    Ok(Row {
        name: match problem {
            Example::IocLower => "ioc-lower (eq. 5.4)",
            Example::CartPole => "cart-pole",
        },
        n,
        iterations: runs[0].iterations,
        total: pick(|s| s.timings.total_seconds),
        setup: pick(|s| s.timings.setup_seconds),
        eval: pick(|s| s.timings.evaluation_seconds),
        solver: pick(|s| s.timings.solver_seconds),
        objective: runs[0].objective,
        status: runs[0].status,
    })
}

/// Runs `upright bench`.
pub fn run(args: &BenchArgs) -> Result<ExitCode, crate::CliError> {
    match args.suite {
        Suite::Ocp => Ok(run_ocp(args)?),
        Suite::Sts => crate::bench_sts::run(args),
        Suite::Squat => crate::bench_squat::run(args),
        Suite::Kkt => crate::bench_kkt::run(args),
    }
}

/// The optimal-control core's suite.
fn run_ocp(args: &BenchArgs) -> Result<ExitCode, OcpError> {
    let cases = [
        (Example::IocLower, 50),
        (Example::IocLower, 100),
        (Example::IocLower, 400),
        (Example::IocLower, 1600),
        (Example::CartPole, 100),
        (Example::CartPole, 400),
    ];
    println!(
        "Hermite-Simpson, solver {:?}, tolerance 1e-8, median of {} solves, {} evaluation",
        args.solver,
        args.repeats,
        if args.serial { "serial" } else { "parallel" }
    );
    println!(
        "| problem | N | status | iterations | objective | total s | set-up s | derivatives s | solver s | own code % |"
    );
    println!("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|");
    let mut rows = Vec::new();
    for (p, n) in cases {
        let r = measure(p, n, args)?;
        println!(
            "| {} | {} | {} | {} | {:.7} | {:.4} | {:.4} | {:.4} | {:.4} | {:.1} |",
            r.name,
            r.n,
            r.status,
            r.iterations,
            r.objective,
            r.total,
            r.setup,
            r.eval,
            r.solver,
            100.0 * (r.setup + r.eval) / r.total
        );
        rows.push(r);
    }
    println!();
    println!(
        "Own code alone: one evaluation of constraints + gradient + Jacobian + Hessian of eq. 5.4"
    );
    println!("| N | grid points | evaluation µs | µs per point |");
    println!("|---:|---:|---:|---:|");
    let mut per = Vec::new();
    for n in [100usize, 400, 1600] {
        let secs = evaluation_seconds(n, 50, !args.serial)?;
        let pts = 2 * n + 1;
        println!(
            "| {n} | {pts} | {:.1} | {:.3} |",
            secs * 1e6,
            secs * 1e6 / pts as f64
        );
        per.push(secs);
    }
    let solver_per_iter = |r: &Row| r.solver / r.iterations.max(1) as f64;
    if let (Some(a), Some(b)) = (
        rows.iter().find(|r| r.n == 400),
        rows.iter().find(|r| r.n == 1600),
    ) {
        println!();
        println!(
            "eq. 5.4, N = 400 -> 1600 (4x): own code per evaluation x{:.2}, solver per iteration x{:.2}",
            per[2] / per[1],
            solver_per_iter(b) / solver_per_iter(a)
        );
    }
    Ok(ExitCode::SUCCESS)
}
