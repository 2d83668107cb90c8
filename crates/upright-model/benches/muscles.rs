//! Time to compute the outputs of all nine De Groote-Fregly muscles of the squat model
//! once (its Millard muscles converted as Moco's `replaceMuscles`, max isometric force
//! ×2 and active force width scale 1.5, as Moco's squat-to-stand example), with rigid,
//! explicit and implicit tendons, in f64 and in first-order duals carrying the
//! derivatives with respect to each muscle's five inputs, plus da/dt.
//!
//! Run: `cargo bench -p upright-model --bench muscles`.

use num_dual::DualSVec64;
use std::hint::black_box;
use std::time::Instant;
use upright_model::muscle::{DeGrooteFregly, MuscleState, TendonDynamicsMode};
use upright_model::Scalar;

/// One evaluation of every muscle: outputs and activation derivative.
fn all<S: Scalar>(muscles: &[DeGrooteFregly], states: &[MuscleState<S>], e: S) -> S {
    let mut sum = S::zero();
    for (m, s) in muscles.iter().zip(states) {
        let o = m.outputs(s);
        sum += o.tendon_force + o.equilibrium_residual + m.activation_derivative(e, s.activation);
    }
    sum
}

/// Best of five runs of `iters` evaluations, s per evaluation of all muscles.
fn time<S: Scalar>(muscles: &[DeGrooteFregly], states: &[MuscleState<S>], iters: u32) -> f64 {
    let mut best = f64::INFINITY;
    let e = S::cst(0.6);
    for _ in 0..5 {
        let t = Instant::now();
        for _ in 0..iters {
            black_box(all(muscles, black_box(states), e));
        }
        best = best.min(t.elapsed().as_secs_f64() / f64::from(iters));
    }
    best
}

#[path = "support/mod.rs"]
mod support;

fn main() {
    let Some(model) = support::squat_model() else {
        return;
    };
    let mut base = Vec::new();
    for m in &model.muscles {
        match m.de_groote_fregly(true) {
            Ok(d) => {
                let mut d = d.clone();
                d.max_isometric_force *= 2.0;
                d.active_force_width_scale = 1.5;
                base.push(d);
            }
            Err(e) => {
                eprintln!("{e}");
                return;
            }
        }
    }
    // Near the optimal fibre length, shortening slowly, half activated.
    let states: Vec<MuscleState<f64>> = base
        .iter()
        .map(|d| MuscleState {
            length: d.tendon_slack_length * 1.02
                + 1.05 * d.optimal_fiber_length * d.pennation_angle_at_optimal.cos(),
            lengthening_speed: -0.05,
            activation: 0.5,
            normalized_tendon_force: 0.4,
            normalized_tendon_force_derivative: 0.3,
        })
        .collect();
    type D = DualSVec64<5>;
    let duals: Vec<MuscleState<D>> = states
        .iter()
        .map(|s| MuscleState {
            length: D::from_re(s.length).derivative(0),
            lengthening_speed: D::from_re(s.lengthening_speed).derivative(1),
            activation: D::from_re(s.activation).derivative(2),
            normalized_tendon_force: D::from_re(s.normalized_tendon_force).derivative(3),
            normalized_tendon_force_derivative: D::from_re(s.normalized_tendon_force_derivative)
                .derivative(4),
        })
        .collect();
    println!(
        "{} DGF muscles of {}, outputs + da/dt, all muscles once:",
        base.len(),
        model.name
    );
    println!("  tendon      f64          DualSVec64<5>");
    for (label, rigid, mode) in [
        ("rigid", true, TendonDynamicsMode::Explicit),
        ("explicit", false, TendonDynamicsMode::Explicit),
        ("implicit", false, TendonDynamicsMode::Implicit),
    ] {
        let muscles: Vec<DeGrooteFregly> = base
            .iter()
            .map(|d| DeGrooteFregly {
                ignore_tendon_compliance: rigid,
                tendon_compliance_dynamics_mode: mode,
                ..d.clone()
            })
            .collect();
        let t64 = time(&muscles, &states, 200_000);
        let td = time(&muscles, &duals, 50_000);
        println!(
            "  {label:9} {:8.3} us   {:8.3} us  ({:.1}x)",
            t64 * 1e6,
            td * 1e6,
            td / t64
        );
    }
}
