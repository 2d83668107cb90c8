//! DGF muscle outputs in dual numbers: exact first derivatives with respect to every
//! input (length, lengthening speed, activation, normalised tendon force and its
//! derivative) agree with central differences, in each tendon mode, and second
//! derivatives (hyper-duals) of the implicit residual agree with differences of the
//! first.

use num_dual::{DualSVec64, HyperDualSVec64};
use upright_model::muscle::{DeGrooteFregly, MuscleOutputs, MuscleState, TendonDynamicsMode};
use upright_model::Scalar;

type D = DualSVec64<5>;

/// A pennate, damped, compliant muscle with a widened active curve.
fn muscle(mode: Option<TendonDynamicsMode>) -> DeGrooteFregly {
    DeGrooteFregly {
        max_isometric_force: 1500.0,
        optimal_fiber_length: 0.09,
        tendon_slack_length: 0.25,
        pennation_angle_at_optimal: 0.25,
        fiber_damping: 0.01,
        active_force_width_scale: 1.5,
        ignore_tendon_compliance: mode.is_none(),
        tendon_compliance_dynamics_mode: mode.unwrap_or_default(),
        ..DeGrooteFregly::default()
    }
}

const X: [f64; 5] = [0.335, -0.12, 0.45, 0.35, 0.8];

fn state<S: Scalar>(x: [S; 5]) -> MuscleState<S> {
    MuscleState {
        length: x[0],
        lengthening_speed: x[1],
        activation: x[2],
        normalized_tendon_force: x[3],
        normalized_tendon_force_derivative: x[4],
    }
}

fn picks<S: Copy>(o: &MuscleOutputs<S>) -> [S; 6] {
    [
        o.tendon_force,
        o.normalized_tendon_force_derivative,
        o.equilibrium_residual,
        o.normalized_fiber_length,
        o.fiber_velocity,
        o.active_fiber_force,
    ]
}

fn eps(d: &D, j: usize) -> f64 {
    d.eps.0.as_ref().map_or(0.0, |m| m[j])
}

#[test]
fn first_derivatives_match_central_differences_in_every_mode() {
    for mode in [
        None,
        Some(TendonDynamicsMode::Explicit),
        Some(TendonDynamicsMode::Implicit),
    ] {
        let m = muscle(mode);
        let xd: [D; 5] = std::array::from_fn(|i| D::from_re(X[i]).derivative(i));
        let exact = picks(&m.outputs(&state(xd)));
        let mut nonzero = 0;
        for j in 0..5 {
            let h = 1e-6 * X[j].abs().max(0.1);
            let mut p = X;
            let mut q = X;
            p[j] += h;
            q[j] -= h;
            let up = picks(&m.outputs(&state(p)));
            let down = picks(&m.outputs(&state(q)));
            for k in 0..6 {
                let fd = (up[k] - down[k]) / (2.0 * h);
                let ad = eps(&exact[k], j);
                let scale = fd.abs().max(ad.abs()).max(1e-6);
                assert!(
                    (fd - ad).abs() <= 1e-5 * scale,
                    "{mode:?} output {k} input {j}: dual {ad:e} vs central {fd:e}"
                );
                if ad != 0.0 {
                    nonzero += 1;
                }
            }
        }
        assert!(nonzero >= 9, "{mode:?}: only {nonzero} nonzero derivatives");
    }
}

#[test]
fn activation_derivative_duals_match_central_differences() {
    let m = DeGrooteFregly {
        activation_dynamics_smoothing: 10.0,
        ..DeGrooteFregly::default()
    };
    let (e, a) = (0.62, 0.58);
    let ed = DualSVec64::<2>::from_re(e).derivative(0);
    let ad = DualSVec64::<2>::from_re(a).derivative(1);
    let r = m.activation_derivative(ed, ad);
    let g = r.eps.0.as_ref().map_or([0.0; 2], |v| [v[0], v[1]]);
    let h = 1e-6;
    let fe = (m.activation_derivative(e + h, a) - m.activation_derivative(e - h, a)) / (2.0 * h);
    let fa = (m.activation_derivative(e, a + h) - m.activation_derivative(e, a - h)) / (2.0 * h);
    assert!((g[0] - fe).abs() < 1e-6 * fe.abs(), "{} vs {fe}", g[0]);
    assert!((g[1] - fa).abs() < 1e-6 * fa.abs(), "{} vs {fa}", g[1]);
}

#[test]
fn implicit_residual_hessian_matches_differences_of_the_gradient() {
    let m = muscle(Some(TendonDynamicsMode::Implicit));
    type H = HyperDualSVec64<5, 5>;
    let x: [H; 5] = std::array::from_fn(|i| H::from_re(X[i]).derivative1(i).derivative2(i));
    let r = m.outputs(&state(x)).equilibrium_residual;
    let hess: Option<[[f64; 5]; 5]> = r
        .eps1eps2
        .0
        .as_ref()
        .map(|mm| std::array::from_fn(|i| std::array::from_fn(|j| mm[(i, j)])));
    let grad = |x: [f64; 5]| -> [f64; 5] {
        let xd: [D; 5] = std::array::from_fn(|i| D::from_re(x[i]).derivative(i));
        let r = m.outputs(&state(xd)).equilibrium_residual;
        std::array::from_fn(|j| eps(&r, j))
    };
    let hess = hess.expect("second derivatives");
    for j in 0..5 {
        let h = 1e-5 * X[j].abs().max(0.1);
        let mut p = X;
        let mut q = X;
        p[j] += h;
        q[j] -= h;
        let (gp, gq) = (grad(p), grad(q));
        for i in 0..5 {
            let fd = (gp[i] - gq[i]) / (2.0 * h);
            let ad = hess[i][j];
            let scale = fd.abs().max(ad.abs()).max(1e-6);
            assert!(
                (fd - ad).abs() <= 1e-4 * scale,
                "d2 r / dx{i} dx{j}: hyper-dual {ad:e} vs difference {fd:e}"
            );
        }
    }
}
