//! The IPOPT backend (cargo feature `ipopt`) on the known-answer problems.
#![cfg(feature = "ipopt")]

use std::f64::consts::PI;
use upright_ocp::problems::{cart_pole, ioc_lower};
use upright_ocp::{
    Backend, BackendStop, HessianMode, Iteration, MidpointControls, NlpStart, Ocp, OcpFunctions,
    OcpSpec, Scheme, Solution, SolveStatus, SolverSettings, Transcription, TranscriptionSettings,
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

/// How the test NLP misbehaves, if at all.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Fault {
    None,
    /// The gradient panics (must not unwind into IPOPT).
    PanicInGradient,
    /// The objective is never finite.
    NanObjective,
}

/// Hock-Schittkowski problem 71 (IPOPT's own example), written against the `Nlp` trait:
/// `min x1 x4 (x1 + x2 + x3) + x3` s.t. `x1 x2 x3 x4 >= 25`, `Σ xi² = 40`, `1 <= x <= 5`.
struct Hs071 {
    jac: (Vec<usize>, Vec<usize>),
    hess: (Vec<usize>, Vec<usize>),
    fault: Fault,
}

impl Hs071 {
    fn new(fault: Fault) -> Self {
        let mut hess = (Vec::new(), Vec::new());
        for r in 0..4 {
            for c in 0..=r {
                hess.0.push(r);
                hess.1.push(c);
            }
        }
        Self {
            jac: (vec![0, 0, 0, 0, 1, 1, 1, 1], vec![0, 1, 2, 3, 0, 1, 2, 3]),
            hess,
            fault,
        }
    }
}

impl upright_ocp::Nlp for Hs071 {
    fn num_variables(&self) -> usize {
        4
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(1.0);
        upper.fill(5.0);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&[25.0, 40.0]);
        upper.copy_from_slice(&[f64::INFINITY, 40.0]);
    }
    fn objective(&self, x: &[f64]) -> Option<f64> {
        if self.fault == Fault::NanObjective {
            return None;
        }
        Some(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> bool {
        if self.fault == Fault::PanicInGradient {
            panic!("gradient panics on purpose");
        }
        grad[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
        grad[1] = x[0] * x[3];
        grad[2] = x[0] * x[3] + 1.0;
        grad[3] = x[0] * (x[0] + x[1] + x[2]);
        true
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> bool {
        g[0] = x.iter().product();
        g[1] = x.iter().map(|v| v * v).sum();
        true
    }
    fn jacobian_structure(&self) -> (&[usize], &[usize]) {
        (&self.jac.0, &self.jac.1)
    }
    fn jacobian_values(&self, x: &[f64], vals: &mut [f64]) -> bool {
        let p: f64 = x.iter().product();
        for j in 0..4 {
            vals[j] = p / x[j];
            vals[4 + j] = 2.0 * x[j];
        }
        true
    }
    fn hessian_structure(&self) -> (&[usize], &[usize]) {
        (&self.hess.0, &self.hess.1)
    }
    fn hessian_values(&self, x: &[f64], obj_factor: f64, lambda: &[f64], vals: &mut [f64]) -> bool {
        let (s, l1, l2) = (obj_factor, lambda[0], lambda[1]);
        // Lower triangle row by row: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3).
        vals[0] = s * 2.0 * x[3] + 2.0 * l2;
        vals[1] = s * x[3] + l1 * x[2] * x[3];
        vals[2] = 2.0 * l2;
        vals[3] = s * x[3] + l1 * x[1] * x[3];
        vals[4] = l1 * x[0] * x[3];
        vals[5] = 2.0 * l2;
        vals[6] = s * (2.0 * x[0] + x[1] + x[2]) + l1 * x[1] * x[2];
        vals[7] = s * x[0] + l1 * x[0] * x[2];
        vals[8] = s * x[0] + l1 * x[0] * x[1];
        vals[9] = 2.0 * l2;
        true
    }
}

fn hs071_start() -> NlpStart {
    NlpStart {
        x: vec![1.0, 5.0, 5.0, 1.0],
        multipliers: None,
    }
}

#[test]
fn hs071_agrees_with_ripopt_including_multipliers() {
    let nlp = Hs071::new(Fault::None);
    let a = upright_ocp::solve_nlp(&nlp, &hs071_start(), &ipopt(), None).expect("solves");
    let b = upright_ocp::solve_nlp(&nlp, &hs071_start(), &SolverSettings::default(), None)
        .expect("solves");
    eprintln!("hs071 ipopt: {a:?}\nhs071 ripopt: {b:?}");
    assert_eq!(a.stop, BackendStop::Optimal, "{}", a.backend_status);
    assert!(
        rel(a.objective, 17.0140173) < 1e-7,
        "objective {}",
        a.objective
    );
    for (p, q) in a.x.iter().zip(&b.x) {
        assert!((p - q).abs() < 1e-6, "x {:?} vs {:?}", a.x, b.x);
    }
    // One sign convention (L = f + λᵀg, bound multipliers non-negative) in both backends.
    let pairs = [
        (&a.multipliers.constraints, &b.multipliers.constraints),
        (&a.multipliers.lower_bounds, &b.multipliers.lower_bounds),
        (&a.multipliers.upper_bounds, &b.multipliers.upper_bounds),
    ];
    for (p, q) in pairs {
        for (u, v) in p.iter().zip(q.iter()) {
            assert!((u - v).abs() < 1e-5, "multipliers {p:?} vs {q:?}");
        }
    }
    assert!(
        a.multipliers.lower_bounds[0] > 1.0,
        "x1 sits on its lower bound"
    );
}

#[test]
fn hs071_warm_start_from_its_solution_is_quick() {
    let nlp = Hs071::new(Fault::None);
    let cold = upright_ocp::solve_nlp(&nlp, &hs071_start(), &ipopt(), None).expect("solves");
    let start = NlpStart {
        x: cold.x.clone(),
        multipliers: Some(cold.multipliers.clone()),
    };
    let warm = upright_ocp::solve_nlp(&nlp, &start, &ipopt(), None).expect("solves");
    assert_eq!(warm.stop, BackendStop::Optimal, "{}", warm.backend_status);
    assert!(
        warm.iterations < cold.iterations,
        "warm {} vs cold {}",
        warm.iterations,
        cold.iterations
    );
}

#[test]
fn a_panicking_callback_does_not_cross_into_ipopt() {
    let nlp = Hs071::new(Fault::PanicInGradient);
    let out = upright_ocp::solve_nlp(&nlp, &hs071_start(), &ipopt(), None).expect("returns");
    eprintln!(
        "panicking gradient: {} -> {:?}",
        out.backend_status, out.stop
    );
    assert!(!matches!(
        out.stop,
        BackendStop::Optimal | BackendStop::Acceptable
    ));
}

#[test]
fn a_failing_objective_is_an_evaluation_error() {
    let nlp = Hs071::new(Fault::NanObjective);
    let out = upright_ocp::solve_nlp(&nlp, &hs071_start(), &ipopt(), None).expect("returns");
    eprintln!(
        "failing objective: {} -> {:?}",
        out.backend_status, out.stop
    );
    assert_eq!(
        out.stop,
        BackendStop::EvaluationError,
        "{}",
        out.backend_status
    );
}

/// HS071 whose objective runs a whole inner IPOPT solve, as a bilevel upper level would.
struct Nested(Hs071);

impl upright_ocp::Nlp for Nested {
    fn num_variables(&self) -> usize {
        self.0.num_variables()
    }
    fn num_constraints(&self) -> usize {
        self.0.num_constraints()
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.0.variable_bounds(lower, upper)
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.0.constraint_bounds(lower, upper)
    }
    fn objective(&self, x: &[f64]) -> Option<f64> {
        let inner = upright_ocp::solve_nlp(&self.0, &hs071_start(), &ipopt(), None).ok()?;
        (inner.stop == BackendStop::Optimal).then(|| self.0.objective(x))?
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) -> bool {
        self.0.gradient(x, grad)
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) -> bool {
        self.0.constraints(x, g)
    }
    fn jacobian_structure(&self) -> (&[usize], &[usize]) {
        self.0.jacobian_structure()
    }
    fn jacobian_values(&self, x: &[f64], vals: &mut [f64]) -> bool {
        self.0.jacobian_values(x, vals)
    }
    fn hessian_structure(&self) -> (&[usize], &[usize]) {
        self.0.hessian_structure()
    }
    fn hessian_values(&self, x: &[f64], obj_factor: f64, lambda: &[f64], vals: &mut [f64]) -> bool {
        self.0.hessian_values(x, obj_factor, lambda, vals)
    }
}

#[test]
fn a_solve_inside_a_callback_does_not_deadlock() {
    let nlp = Nested(Hs071::new(Fault::None));
    let out = upright_ocp::solve_nlp(&nlp, &hs071_start(), &ipopt(), None).expect("solves");
    assert_eq!(out.stop, BackendStop::Optimal, "{}", out.backend_status);
    assert!(rel(out.objective, 17.0140173) < 1e-7);
}

#[test]
fn solves_from_many_threads_agree() {
    let results: Vec<f64> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4)
            .map(|_| {
                s.spawn(|| {
                    let s = cart_pole_100()
                        .solve(&cart_pole::guess(), &ipopt())
                        .expect("solves");
                    assert_eq!(s.status, SolveStatus::Optimal, "{}", s.backend_status);
                    s.objective
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("no panic"))
            .collect()
    });
    for v in &results {
        assert_eq!(
            *v, results[0],
            "identical problems give identical answers: {results:?}"
        );
    }
}
