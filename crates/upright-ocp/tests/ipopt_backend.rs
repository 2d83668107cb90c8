//! The IPOPT backend (cargo feature `ipopt`) on the known-answer problems.
#![cfg(feature = "ipopt")]

use std::f64::consts::PI;
use upright_ocp::problems::{cart_pole, ioc_lower};
use upright_ocp::{
    Backend, HessianMode, Iteration, MidpointControls, NlpStart, Ocp, OcpFunctions, OcpSpec,
    Scheme, Solution, SolveStatus, SolverSettings, Transcription, TranscriptionSettings,
};

/// Relative difference.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// IPOPT with the default tolerances.
fn ipopt() -> SolverSettings {
    SolverSettings {
        backend: Backend::Ipopt,
        ..Default::default()
    }
}

/// Hermite-Simpson with free midpoint controls on `n` intervals (tests only: panics).
fn transcribe<F: OcpFunctions>(spec: OcpSpec, f: F, n: usize) -> Transcription<F> {
    let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, n);
    ts.midpoint_controls = MidpointControls::Free;
    Transcription::new(Ocp::new(spec, f).expect("valid problem"), ts).expect("transcribes")
}

fn ioc_lower_100() -> Transcription<ioc_lower::IocLower> {
    transcribe(
        ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
        ioc_lower::IocLower,
        100,
    )
}

fn cart_pole_100() -> Transcription<cart_pole::CartPole> {
    transcribe(cart_pole::spec(20.0), cart_pole::CartPole::default(), 100)
}

fn report(what: &str, s: &Solution) {
    eprintln!(
        "{what}: {} ({}), {} iterations, objective {:.10}, {:.4} s",
        s.status, s.backend_status, s.iterations, s.objective, s.timings.total_seconds
    );
}

#[test]
fn ioc_lower_matches_reference() {
    let s = ioc_lower_100()
        .solve(&ioc_lower::guess(), &ipopt())
        .expect("solves");
    report("ioc-lower N=100", &s);
    assert_eq!(s.status, SolveStatus::Optimal, "{}", s.backend_status);
    assert_eq!(s.backend, "ipopt");
    assert_eq!(s.backend_status, "Solve_Succeeded");
    assert!(
        rel(s.objective, 15.7620287) < 1e-6,
        "objective {}",
        s.objective
    );
    assert!(s.max_violation < 1e-6, "violation {}", s.max_violation);
    assert!(s.iterations > 0);
}

#[test]
fn cart_pole_matches_reference() {
    let s = cart_pole_100()
        .solve(&cart_pole::guess(), &ipopt())
        .expect("solves");
    report("cart-pole N=100", &s);
    assert_eq!(s.status, SolveStatus::Optimal, "{}", s.backend_status);
    assert!(
        rel(s.objective, 58.8076675) < 1e-6,
        "objective {}",
        s.objective
    );
    let tr = s
        .trajectory()
        .expect("converged solutions hand out their trajectory");
    let last = tr.states.last().expect("has rows");
    assert!((last[0] - 1.0).abs() < 1e-9 && (last[1] - PI).abs() < 1e-9);
    assert!(s.max_violation < 1e-6, "violation {}", s.max_violation);
}

#[test]
fn warm_start_needs_fewer_iterations() {
    let t = cart_pole_100();
    let cold = t.solve(&cart_pole::guess(), &ipopt()).expect("solves");
    assert_eq!(
        cold.status,
        SolveStatus::Optimal,
        "{} after {} iterations",
        cold.backend_status,
        cold.iterations
    );
    let warm = t
        .solve_from(cold.warm_start(), &ipopt(), None, 0.0)
        .expect("solves");
    report("cart-pole cold", &cold);
    report("cart-pole warm", &warm);
    assert!(warm.converged(), "{}", warm.backend_status);
    assert!(
        warm.iterations < cold.iterations,
        "warm {} vs cold {}",
        warm.iterations,
        cold.iterations
    );
    assert!(rel(warm.objective, cold.objective) < 1e-6);
}

#[test]
fn warm_start_after_a_weight_change_needs_fewer_iterations() {
    // As in a bilevel loop: the upper level changes the weights and re-solves.
    let mut t = ioc_lower_100();
    let first = t.solve(&ioc_lower::guess(), &ipopt()).expect("solves");
    assert_eq!(
        first.status,
        SolveStatus::Optimal,
        "{} after {} iterations",
        first.backend_status,
        first.iterations
    );
    t.set_weights(&[0.12, 0.18, 0.3, 0.4], &[])
        .expect("four weights");
    let cold = t.solve(&ioc_lower::guess(), &ipopt()).expect("solves");
    let warm = t
        .solve_from(first.warm_start(), &ipopt(), None, 0.0)
        .expect("solves");
    report("ioc-lower new weights cold", &cold);
    report("ioc-lower new weights warm", &warm);
    assert_eq!(
        cold.status,
        SolveStatus::Optimal,
        "{} after {} iterations",
        cold.backend_status,
        cold.iterations
    );
    assert_eq!(
        warm.status,
        SolveStatus::Optimal,
        "{} after {} iterations",
        warm.backend_status,
        warm.iterations
    );
    assert!(rel(warm.objective, cold.objective) < 1e-6);
    assert!(
        warm.iterations < cold.iterations,
        "warm {} vs cold {}",
        warm.iterations,
        cold.iterations
    );
}

#[test]
fn progress_sees_every_iteration_and_can_stop() {
    let t = cart_pole_100();
    let x = t.initial_point(&cart_pole::guess()).expect("guess fits");
    let mut seen = Vec::new();
    let mut stop_after_three = |it: &Iteration| {
        seen.push(it.iteration);
        it.iteration < 3
    };
    let s = t
        .solve_from(
            &NlpStart {
                x,
                multipliers: None,
            },
            &ipopt(),
            Some(&mut stop_after_three),
            0.0,
        )
        .expect("solves");
    assert_eq!(s.status, SolveStatus::Stopped, "{}", s.backend_status);
    assert_eq!(s.backend_status, "User_Requested_Stop");
    assert_eq!(seen, vec![0, 1, 2, 3]);
    assert_eq!(s.iterations, 3);
}

#[test]
fn iteration_limit_is_reported() {
    let s = cart_pole_100()
        .solve(
            &cart_pole::guess(),
            &SolverSettings {
                max_iterations: 2,
                ..ipopt()
            },
        )
        .expect("solves");
    assert_eq!(s.backend_status, "Maximum_Iterations_Exceeded");
    assert!(!s.converged());
    assert!(s.iterations <= 2);
}

#[test]
fn wall_time_limit_is_reported() {
    let s = cart_pole_100()
        .solve(
            &cart_pole::guess(),
            &SolverSettings {
                max_wall_seconds: 1e-9,
                ..ipopt()
            },
        )
        .expect("solves");
    assert!(!s.converged());
    assert!(
        s.backend_status.contains("wall-time") || s.backend_status == "Maximum_CpuTime_Exceeded",
        "{}",
        s.backend_status
    );
    assert!(
        matches!(
            s.status,
            SolveStatus::TimeLimit | SolveStatus::InfeasibleSuspected
        ),
        "{}",
        s.status
    );
}

#[test]
fn limited_memory_hessian_converges() {
    let settings = SolverSettings {
        hessian: HessianMode::LimitedMemory,
        tolerance: 1e-6,
        constraint_tolerance: 1e-8,
        ..ipopt()
    };
    let s = ioc_lower_100()
        .solve(&ioc_lower::guess(), &settings)
        .expect("solves");
    report("ioc-lower L-BFGS", &s);
    assert!(s.converged(), "{}", s.backend_status);
    assert!(
        rel(s.objective, 15.7620287) < 1e-4,
        "objective {}",
        s.objective
    );
}

#[test]
fn infeasible_cart_pole_is_not_reported_as_converged() {
    let t = transcribe(cart_pole::spec(1.0), cart_pole::CartPole::default(), 40);
    let s = t
        .solve(
            &cart_pole::guess(),
            &SolverSettings {
                max_iterations: 300,
                max_wall_seconds: 60.0,
                ..ipopt()
            },
        )
        .expect("solves");
    report("cart-pole u_max = 1", &s);
    assert!(!s.converged());
    assert!(
        matches!(
            s.status,
            SolveStatus::Infeasible | SolveStatus::InfeasibleSuspected
        ),
        "{} ({})",
        s.status,
        s.backend_status
    );
    assert!(s.max_violation > 1e-3);
}

#[test]
fn least_squares_multiplier_start_also_converges() {
    let settings = SolverSettings {
        least_squares_multipliers: true,
        ..ipopt()
    };
    let a = ioc_lower_100()
        .solve(&ioc_lower::guess(), &settings)
        .expect("solves");
    let b = cart_pole_100()
        .solve(&cart_pole::guess(), &settings)
        .expect("solves");
    report("ioc-lower least-squares multipliers", &a);
    report("cart-pole least-squares multipliers", &b);
    assert_eq!(a.status, SolveStatus::Optimal, "{}", a.backend_status);
    assert_eq!(b.status, SolveStatus::Optimal, "{}", b.backend_status);
    assert!(rel(a.objective, 15.7620287) < 1e-6 && rel(b.objective, 58.8076675) < 1e-6);
}
