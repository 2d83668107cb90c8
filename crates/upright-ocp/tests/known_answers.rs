//! Known answers: the seed's eq. 5.4 and the cart-pole swing-up against IPOPT references.

mod common;

use common::{rel, solve};
use upright_ocp::problems::{cart_pole, ioc_lower};
use upright_ocp::{Scheme, SolveStatus};

#[test]
fn ioc_lower_matches_ipopt_reference() {
    // IPOPT 3.14 via CasADi, same separated Hermite-Simpson, free midpoint controls, tol 1e-8.
    for (n, reference) in [(50, 15.7620293), (100, 15.7620287), (400, 15.7620287)] {
        let (_, s) = solve(
            ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
            ioc_lower::IocLower,
            &ioc_lower::guess(),
            Scheme::HermiteSimpson,
            n,
            true,
        );
        assert_eq!(s.status, SolveStatus::Optimal, "N = {n}");
        assert!(
            rel(s.objective, reference) < 1e-6,
            "N = {n}: objective {} vs reference {reference}",
            s.objective
        );
        let sum: f64 = s.terms.iter().map(|t| t.weighted).sum();
        assert!(
            rel(sum, s.objective) < 1e-12,
            "terms must add up to the objective"
        );
        assert_eq!(s.terms.len(), 4);
    }
}

#[test]
fn cart_pole_matches_reference() {
    let (_, s) = solve(
        cart_pole::spec(20.0),
        cart_pole::CartPole::default(),
        &cart_pole::guess(),
        Scheme::HermiteSimpson,
        100,
        true,
    );
    assert_eq!(s.status, SolveStatus::Optimal);
    assert!(
        rel(s.objective, 58.8076675) < 1e-6,
        "objective {}",
        s.objective
    );
    let tr = s
        .trajectory()
        .expect("converged solutions hand out their trajectory");
    let last = tr.states.last().expect("has rows");
    assert!((last[0] - 1.0).abs() < 1e-9 && (last[1] - std::f64::consts::PI).abs() < 1e-9);
    assert!(s.max_violation < 1e-6);
}

#[test]
fn every_scheme_converges_on_both_problems() {
    for scheme in [Scheme::Euler, Scheme::Trapezoidal, Scheme::HermiteSimpson] {
        for free in [false, true] {
            let (_, a) = solve(
                ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
                ioc_lower::IocLower,
                &ioc_lower::guess(),
                scheme,
                40,
                free,
            );
            assert!(a.converged(), "ioc-lower {scheme:?}: {}", a.status);
            assert!(
                rel(a.objective, 15.762) < 2e-2,
                "{scheme:?}: {}",
                a.objective
            );
            let (_, b) = solve(
                cart_pole::spec(20.0),
                cart_pole::CartPole::default(),
                &cart_pole::guess(),
                scheme,
                40,
                free,
            );
            assert!(b.converged(), "cart-pole {scheme:?}: {}", b.status);
            // Explicit Euler is first order: at 40 intervals it is still far from the limit
            // (29.5, then 49.9 at 160 and 56.5 at 640 intervals).
            let band = if scheme == Scheme::Euler { 0.6 } else { 5e-2 };
            assert!(rel(b.objective, 58.8) < band, "{scheme:?}: {}", b.objective);
        }
    }
}

#[test]
fn infeasible_cart_pole_is_reported_with_named_constraints() {
    let spec = cart_pole::spec(1.0);
    let t = upright_ocp::Transcription::new(
        upright_ocp::Ocp::new(spec, cart_pole::CartPole::default()).unwrap(),
        upright_ocp::TranscriptionSettings::new(Scheme::HermiteSimpson, 40),
    )
    .unwrap();
    let settings = upright_ocp::SolverSettings {
        max_iterations: 300,
        max_wall_seconds: 60.0,
        ..Default::default()
    };
    let s = t.solve(&cart_pole::guess(), &settings).unwrap();
    assert!(
        matches!(
            s.status,
            SolveStatus::Infeasible | SolveStatus::InfeasibleSuspected
        ),
        "status {}",
        s.status
    );
    assert!(!s.converged());
    assert!(
        s.trajectory().is_none(),
        "a failed solve hides its trajectory"
    );
    assert!(!s.reached().is_empty(), "but keeps what it reached");
    assert!(s.max_violation > 1e-3);
    let worst = &s.worst_violations[0];
    assert!(
        worst.description.contains("defect of state") && worst.time.is_some(),
        "worst: {worst}"
    );
    assert!(s.iterations <= 300);
}
