//! Order of accuracy: against Hermite-Simpson at N = 3200, Hermite-Simpson at N is more
//! accurate than trapezoidal at 2N, which is more accurate than Euler at 2N.

mod common;

use common::solve;
use upright_ocp::problems::{cart_pole, ioc_lower};
use upright_ocp::{OcpFunctions, OcpSpec, Scheme, Solution, Trajectory};

fn max_state_error(a: &Solution, reference: &Solution, t0: f64, tf: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for i in 0..=400 {
        let t = t0 + (tf - t0) * i as f64 / 400.0;
        let (xa, _) = a.sample(t);
        let (xr, _) = reference.sample(t);
        for (p, q) in xa.iter().zip(&xr) {
            worst = worst.max((p - q).abs());
        }
    }
    worst
}

fn check<F: OcpFunctions + Clone>(spec: OcpSpec, f: F, guess: &Trajectory, tf: f64, n: usize) {
    let (_, reference) = solve(
        spec.clone(),
        f.clone(),
        guess,
        Scheme::HermiteSimpson,
        3200,
        true,
    );
    assert!(reference.converged());
    let (_, hs) = solve(
        spec.clone(),
        f.clone(),
        guess,
        Scheme::HermiteSimpson,
        n,
        true,
    );
    let (_, tr) = solve(
        spec.clone(),
        f.clone(),
        guess,
        Scheme::Trapezoidal,
        2 * n,
        true,
    );
    let (_, eu) = solve(spec, f, guess, Scheme::Euler, 2 * n, true);
    assert!(hs.converged() && tr.converged() && eu.converged());
    let (e_hs, e_tr, e_eu) = (
        max_state_error(&hs, &reference, 0.0, tf),
        max_state_error(&tr, &reference, 0.0, tf),
        max_state_error(&eu, &reference, 0.0, tf),
    );
    assert!(
        e_hs < e_tr && e_tr < e_eu,
        "HS {e_hs:.3e}, trapezoidal {e_tr:.3e}, Euler {e_eu:.3e}"
    );
}

#[test]
fn accuracy_order_ioc_lower() {
    check(
        ioc_lower::spec(ioc_lower::TRUE_WEIGHTS),
        ioc_lower::IocLower,
        &ioc_lower::guess(),
        ioc_lower::T_FINAL,
        25,
    );
}

#[test]
fn accuracy_order_cart_pole() {
    check(
        cart_pole::spec(20.0),
        cart_pole::CartPole::default(),
        &cart_pole::guess(),
        cart_pole::DURATION,
        25,
    );
}
