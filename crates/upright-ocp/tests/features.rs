//! Implicit dynamics, warm starts, weight changes, limited-memory BFGS, progress callbacks.

mod common;

use common::rel;
use std::f64::consts::PI;
use upright_ocp::problems::{cart_pole, ioc_lower};
use upright_ocp::{
    Bounds, HessianMode, MidpointControls, Ocp, OcpFunctions, OcpSpec, Point, Scalar, Scheme,
    SolverSettings, Trajectory, Transcription, TranscriptionSettings,
};

/// The cart-pole written implicitly: accelerations are controls ("derivative variables"),
/// and the equations of motion are a residual path constraint `M(q) a - rhs = 0`.
#[derive(Clone)]
struct ImplicitCartPole(cart_pole::CartPole);

impl OcpFunctions for ImplicitCartPole {
    fn dynamics<S: Scalar>(&self, p: &Point<'_, S>, xdot: &mut [S]) {
        xdot[0] = p.x[2];
        xdot[1] = p.x[3];
        xdot[2] = p.u[1];
        xdot[3] = p.u[2];
    }
    fn path_constraints<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        let c = &self.0;
        let (th, om, u) = (p.x[1], p.x[3], p.u[0]);
        let (xdd, tdd) = (p.u[1], p.u[2]);
        // Lagrange's equations of the cart-pole (mass matrix form).
        let (s, co) = (th.sin(), th.cos());
        out[0] = xdd * (c.m1 + c.m2) + tdd * co * (c.m2 * c.l) - om * om * s * (c.m2 * c.l) - u;
        out[1] = xdd * co * (c.m2 * c.l) + tdd * (c.m2 * c.l * c.l) + s * (c.m2 * c.g * c.l);
    }
    fn integrands<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        out[0] = p.u[0] * p.u[0];
    }
}

/// The cart-pole's problem with the accelerations as controls and the residuals as path
/// constraints, for [`ImplicitCartPole`].
fn implicit_spec() -> OcpSpec {
    cart_pole::spec(20.0)
        .derivative_control("x_acceleration", Bounds::symmetric(1e3))
        .derivative_control("theta_acceleration", Bounds::symmetric(1e3))
        .path_constraint("cart_residual", Bounds::fixed(0.0))
        .path_constraint("pole_residual", Bounds::fixed(0.0))
}

#[test]
fn implicit_dynamics_give_the_explicit_answer() {
    let spec = implicit_spec();
    let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, 50);
    ts.midpoint_controls = MidpointControls::Free;
    ts.path_constraints_at_midpoints = true;
    let t = Transcription::new(
        Ocp::new(spec, ImplicitCartPole(cart_pole::CartPole::default())).unwrap(),
        ts.clone(),
    )
    .unwrap();
    let guess = Trajectory::linear(
        0.0,
        2.0,
        &[0.0, 0.0, 0.0, 0.0],
        &[1.0, PI, 0.0, 0.0],
        &[0.0, 0.0, 0.0],
        &[],
    );
    let implicit = t.solve(&guess, &SolverSettings::default()).unwrap();
    assert!(implicit.converged(), "{}", implicit.status);
    let e = Transcription::new(
        Ocp::new(cart_pole::spec(20.0), cart_pole::CartPole::default()).unwrap(),
        ts,
    )
    .unwrap();
    let explicit = e
        .solve(&cart_pole::guess(), &SolverSettings::default())
        .unwrap();
    assert!(
        rel(implicit.objective, explicit.objective) < 1e-6,
        "implicit {} vs explicit {}",
        implicit.objective,
        explicit.objective
    );
}

#[test]
fn warm_start_takes_fewer_iterations() {
    let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, 60);
    ts.midpoint_controls = MidpointControls::Free;
    let mut t = Transcription::new(
        Ocp::new(
            ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
            ioc_lower::IocLower,
        )
        .unwrap(),
        ts,
    )
    .unwrap();
    let settings = SolverSettings::default();
    let cold = t.solve(&ioc_lower::guess(), &settings).unwrap();
    // Nearby weights, started from the previous solution (primal and dual).
    t.set_weights(&[0.12, 0.19, 0.3, 0.39], &[]).unwrap();
    let warm = t
        .solve_from(cold.warm_start(), &settings, None, 0.0)
        .unwrap();
    let fresh = t.solve(&ioc_lower::guess(), &settings).unwrap();
    assert!(warm.converged() && fresh.converged());
    assert!(rel(warm.objective, fresh.objective) < 1e-7);
    assert!(
        warm.iterations < fresh.iterations,
        "warm {} vs cold {}",
        warm.iterations,
        fresh.iterations
    );
    assert!(
        rel(warm.objective, cold.objective) > 1e-4,
        "the weights changed the answer"
    );
}

#[test]
fn limited_memory_bfgs_reaches_the_same_optimum() {
    let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, 30);
    ts.midpoint_controls = MidpointControls::Free;
    let t = Transcription::new(
        Ocp::new(
            ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
            ioc_lower::IocLower,
        )
        .unwrap(),
        ts,
    )
    .unwrap();
    let exact = t
        .solve(&ioc_lower::guess(), &SolverSettings::default())
        .unwrap();
    let lbfgs = t
        .solve(
            &ioc_lower::guess(),
            &SolverSettings {
                hessian: HessianMode::LimitedMemory,
                tolerance: 1e-6,
                ..Default::default()
            },
        )
        .unwrap();
    assert!(lbfgs.converged(), "{}", lbfgs.status);
    assert!(
        rel(lbfgs.objective, exact.objective) < 1e-5,
        "{} vs {}",
        lbfgs.objective,
        exact.objective
    );
}

#[test]
fn progress_callback_sees_iterations_and_can_stop() {
    let t = Transcription::new(
        Ocp::new(cart_pole::spec(20.0), cart_pole::CartPole::default()).unwrap(),
        TranscriptionSettings::new(Scheme::HermiteSimpson, 30),
    )
    .unwrap();
    let start = upright_ocp::NlpStart {
        x: t.initial_point(&cart_pole::guess()).unwrap(),
        multipliers: None,
    };
    let mut seen = 0;
    let mut stop_at_3 = |it: &upright_ocp::Iteration| {
        seen += 1;
        it.iteration < 3
    };
    let s = t
        .solve_from(
            &start,
            &SolverSettings::default(),
            Some(&mut stop_at_3),
            0.0,
        )
        .unwrap();
    assert_eq!(s.status, upright_ocp::SolveStatus::Stopped);
    assert!(seen >= 3);
}

#[test]
fn non_uniform_mesh_and_interpolation() {
    let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, 1);
    ts.mesh = upright_ocp::Mesh::Fractions((0..=40).map(|i| (i as f64 / 40.0).powf(1.5)).collect());
    let t = Transcription::new(
        Ocp::new(cart_pole::spec(20.0), cart_pole::CartPole::default()).unwrap(),
        ts,
    )
    .unwrap();
    let s = t
        .solve(&cart_pole::guess(), &SolverSettings::default())
        .unwrap();
    assert!(s.converged());
    assert!(rel(s.objective, 58.8076675) < 1e-2);
    // At grid points the interpolant reproduces the values.
    let tr = s.trajectory().unwrap();
    for k in [0, 7, 20, tr.len() - 1] {
        let (x, _) = s.sample(tr.times[k]);
        for (a, b) in x.iter().zip(&tr.states[k]) {
            assert!((a - b).abs() < 1e-6, "point {k}: {a} vs {b}");
        }
    }
}

#[test]
fn parallel_evaluation_gives_the_same_derivatives() {
    let build = |parallel: upright_ocp::Parallelism| {
        let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, 100);
        ts.parallel = parallel;
        ts.path_constraints_at_midpoints = true;
        Transcription::new(
            Ocp::new(cart_pole::spec(20.0), cart_pole::CartPole::default()).unwrap(),
            ts,
        )
        .unwrap()
    };
    let (a, b) = (
        build(upright_ocp::Parallelism::Always),
        build(upright_ocp::Parallelism::Never),
    );
    assert!(a.evaluates_in_parallel() && !b.evaluates_in_parallel());
    let x: Vec<f64> = a
        .initial_point(&cart_pole::guess())
        .unwrap()
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.01 * (i as f64).sin())
        .collect();
    use upright_ocp::Nlp;
    let m = Nlp::num_constraints(&a);
    let lambda: Vec<f64> = (0..m).map(|i| (i as f64 * 0.37).cos()).collect();
    let values = |t: &Transcription<cart_pole::CartPole>| {
        let mut jv = vec![0.0; t.jacobian_structure().0.len()];
        let mut hv = vec![0.0; t.hessian_structure().0.len()];
        assert!(t.jacobian_values(&x, &mut jv));
        assert!(t.hessian_values(&x, 0.8, &lambda, &mut hv));
        (jv, hv)
    };
    assert!(a.num_points() > 2 * upright_ocp::PARALLEL_CHUNK);
    assert_eq!(a.jacobian_structure(), b.jacobian_structure());
    assert_eq!(values(&a), values(&b));
    assert!(values(&a).1.iter().any(|&v| v != 0.0));
}

/// A copy made with [`Transcription::with_weights`] solves exactly as a problem built
/// afresh with those weights: the same iterations, objective and trajectory, bit for bit
/// (with and without the probed sparse local patterns).
#[test]
fn a_copy_with_other_weights_solves_as_a_fresh_build() {
    let solver = SolverSettings::default();
    let ts = TranscriptionSettings::new(Scheme::HermiteSimpson, 20);
    let built = Transcription::new(
        Ocp::new(
            ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
            ioc_lower::IocLower,
        )
        .unwrap(),
        ts.clone(),
    )
    .unwrap();
    // Solve the template first: a solve leaves state behind that a copy must not inherit.
    built.solve(&ioc_lower::guess(), &solver).unwrap();
    let w = [0.4, 0.05, 0.25, 0.3];
    let copy = built.with_weights(&w, &[]).unwrap();
    let fresh = Transcription::new(
        Ocp::new(ioc_lower::spec(w), ioc_lower::IocLower).unwrap(),
        ts,
    )
    .unwrap();
    let (a, b) = (
        copy.solve(&ioc_lower::guess(), &solver).unwrap(),
        fresh.solve(&ioc_lower::guess(), &solver).unwrap(),
    );
    assert!(a.converged());
    assert_eq!(a.iterations, b.iterations);
    assert_eq!(a.objective.to_bits(), b.objective.to_bits());
    assert_eq!(a.trajectory(), b.trajectory());
    assert!(built.with_weights(&[f64::NAN, 0.1, 0.1, 0.1], &[]).is_err());
    assert!(built.with_weights(&[0.1, 0.1], &[]).is_err());

    // The implicit cart-pole with probed local patterns, effort weight 1 -> 3.
    let spec = implicit_spec();
    let mut ts = TranscriptionSettings::new(Scheme::HermiteSimpson, 30);
    ts.midpoint_controls = MidpointControls::Free;
    ts.sparse_local_patterns = true;
    let f = ImplicitCartPole(cart_pole::CartPole::default());
    let guess = Trajectory::linear(
        0.0,
        2.0,
        &[0.0, 0.0, 0.0, 0.0],
        &[1.0, PI, 0.0, 0.0],
        &[0.0, 0.0, 0.0],
        &[],
    );
    let built = Transcription::new(Ocp::new(spec.clone(), f.clone()).unwrap(), ts.clone()).unwrap();
    let copy = built.with_weights(&[3.0], &[]).unwrap();
    let mut fresh = Transcription::new(Ocp::new(spec, f).unwrap(), ts).unwrap();
    fresh.set_weights(&[3.0], &[]).unwrap();
    let (a, b) = (
        copy.solve(&guess, &solver).unwrap(),
        fresh.solve(&guess, &solver).unwrap(),
    );
    assert!(a.converged());
    assert_eq!(a.iterations, b.iterations);
    assert_eq!(a.objective.to_bits(), b.objective.to_bits());
    assert_eq!(a.trajectory(), b.trajectory());
}
