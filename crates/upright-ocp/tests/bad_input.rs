//! Bad input gives clear errors, never a panic.

use upright_ocp::problems::ioc_lower;
use upright_ocp::{
    Bounds, Mesh, Ocp, OcpError, OcpFunctions, OcpSpec, Point, Scalar, Scheme, SolverSettings,
    Trajectory, Transcription, TranscriptionSettings,
};

#[test]
fn lower_above_upper_names_the_variable() {
    let spec = OcpSpec::new(0.0, 1.0).state("height", Bounds::new(2.0, 1.0));
    let e = Ocp::new(spec, ioc_lower::IocLower).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, OcpError::InvalidBounds { .. }));
    assert!(
        msg.contains("height") && msg.contains('2') && msg.contains('1'),
        "{msg}"
    );
}

#[test]
fn nan_bound_and_weight_are_rejected() {
    let spec = OcpSpec::new(0.0, 1.0).state("a", Bounds::new(f64::NAN, 1.0));
    assert!(Ocp::new(spec, ioc_lower::IocLower).is_err());
    let mut spec = ioc_lower::spec([0.1, 0.2, 0.3, 0.4]);
    spec.integral_costs[2].weight = f64::INFINITY;
    let msg = Ocp::new(spec, ioc_lower::IocLower).unwrap_err().to_string();
    assert!(msg.contains("x3_squared"), "{msg}");
}

#[test]
fn zero_intervals_is_an_error() {
    let ocp = Ocp::new(
        ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
        ioc_lower::IocLower,
    )
    .unwrap();
    let e =
        Transcription::new(ocp, TranscriptionSettings::new(Scheme::HermiteSimpson, 0)).unwrap_err();
    assert!(e.to_string().contains("zero mesh intervals"), "{e}");
    let ocp = Ocp::new(
        ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
        ioc_lower::IocLower,
    )
    .unwrap();
    let mut ts = TranscriptionSettings::new(Scheme::Trapezoidal, 1);
    ts.mesh = Mesh::Fractions(vec![0.0, 0.5, 0.5, 1.0]);
    assert!(Transcription::new(ocp, ts).is_err());
}

#[test]
fn guess_of_the_wrong_size_is_an_error() {
    let ocp = Ocp::new(
        ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
        ioc_lower::IocLower,
    )
    .unwrap();
    let t = Transcription::new(ocp, TranscriptionSettings::new(Scheme::HermiteSimpson, 5)).unwrap();
    let guess = Trajectory::constant(0.0, 6.0, &[1.0, 2.0], &[0.0], &[]);
    let e = t.solve(&guess, &SolverSettings::default()).unwrap_err();
    assert!(e.to_string().contains("2 states"), "{e}");
    let mut w = ioc_lower::TRUE_WEIGHTS.to_vec();
    w.push(1.0);
    let mut t = t;
    assert!(t.set_weights(&w, &[]).is_err());
}

#[test]
fn duplicate_names_are_rejected() {
    let spec = OcpSpec::new(0.0, 1.0)
        .state("q", Bounds::free())
        .state("q", Bounds::free());
    let msg = Ocp::new(spec, ioc_lower::IocLower).unwrap_err().to_string();
    assert!(msg.contains("`q`"), "{msg}");
}

struct Sqrt;
impl OcpFunctions for Sqrt {
    fn dynamics<S: Scalar>(&self, p: &Point<'_, S>, xdot: &mut [S]) {
        xdot[0] = p.u[0];
    }
    fn integrands<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        out[0] = p.x[0].sqrt();
    }
}

#[test]
fn nan_at_the_guess_names_function_and_time() {
    let spec = OcpSpec::new(0.0, 1.0)
        .state("depth", Bounds::free())
        .control("rate", Bounds::free())
        .integral_cost("root", 1.0);
    let t = Transcription::new(
        Ocp::new(spec, Sqrt).unwrap(),
        TranscriptionSettings::new(Scheme::HermiteSimpson, 4),
    )
    .unwrap();
    let guess = Trajectory::linear(0.0, 1.0, &[1.0], &[-1.0], &[0.0], &[]);
    let e = t.solve(&guess, &SolverSettings::default()).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, OcpError::NonFiniteAtGuess { .. }), "{msg}");
    assert!(
        msg.contains("integrand") && msg.contains("root") && msg.contains("t = 0.625"),
        "{msg}"
    );
}

#[test]
fn invalid_solver_settings_are_rejected() {
    let ocp = Ocp::new(
        ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
        ioc_lower::IocLower,
    )
    .unwrap();
    let t = Transcription::new(ocp, TranscriptionSettings::new(Scheme::HermiteSimpson, 5)).unwrap();
    let s = SolverSettings {
        max_iterations: 0,
        ..Default::default()
    };
    let e = t.solve(&ioc_lower::guess(), &s).unwrap_err();
    assert!(e.to_string().contains("max_iterations"), "{e}");
}
