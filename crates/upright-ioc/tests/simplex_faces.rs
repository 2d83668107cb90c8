//! The Bayesian optimiser on the weight simplex does not spend solves on one point again.
//!
//! The cube-to-simplex map sends a whole face of the cube (`u_i = 1`) to one weight
//! vector. The lower level below is the squat-to-stand IOC's loss as its identifiability
//! analysis sees it near the truth (a narrow valley: two stiff directions, two nearly flat
//! ones, measured by `upright ioc studies/ioc_squat.toml --identifiability`), cheap to
//! evaluate. Before the optimiser scored its acquisition at the face's representative,
//! the same settings proposed the vertex `w = (1, 0, 0, 0, 0)` over and over.

use upright_ioc::bilevel::{
    run, BilevelSettings, LowerLevel, LowerOutcome, LowerStatus, Surrogate,
};
use upright_ioc::{BayesSettings, OptimizerKind, OptimizerSettings, TrustRegionSettings};
use upright_ocp::SolveStatus;

const TRUTH: [f64; 5] = [0.1, 0.3, 0.2, 0.25, 0.15];

/// Directions and singular values of the squat IOC's angle residual (rounded).
const DIRECTIONS: [([f64; 5], f64); 4] = [
    ([-0.101, -0.032, 0.449, -0.765, 0.449], 0.19),
    ([-0.029, 0.088, 0.685, -0.022, -0.722], 0.073),
    ([0.643, 0.430, -0.334, -0.462, -0.277], 0.0062),
    ([0.613, -0.778, 0.131, 0.030, 0.004], 0.0014),
];

struct Valley;

impl LowerLevel for Valley {
    type Warm = ();
    fn num_weights(&self) -> usize {
        5
    }
    fn uses_warm_start(&self) -> bool {
        false
    }
    fn solve(&self, w: &[f64], _: Option<&()>) -> LowerOutcome<()> {
        let d: Vec<f64> = w.iter().zip(TRUTH).map(|(a, b)| a - b).collect();
        let q: f64 = DIRECTIONS
            .iter()
            .map(|(v, s)| (s * v.iter().zip(&d).map(|(a, b)| a * b).sum::<f64>()).powi(2))
            .sum();
        // The noise floor of the measurements, plus a rise towards the simplex's corners.
        let corner: f64 = w.iter().map(|x| x.powi(4)).sum();
        LowerOutcome {
            loss: Some(2.3e-3 + q.sqrt() + 0.05 * corner),
            status: LowerStatus::Solved(SolveStatus::Optimal),
            iterations: 1,
            warm: None,
        }
    }
}

#[test]
fn proposals_on_a_face_of_the_cube_are_not_repeated() {
    for seed in [1, 2, 3] {
        let settings = BilevelSettings {
            optimizer: OptimizerSettings {
                kind: OptimizerKind::Bayes,
                bayes: BayesSettings {
                    trust_region: Some(TrustRegionSettings {
                        after: 24,
                        ..Default::default()
                    }),
                    ..Default::default()
                },
                ..Default::default()
            },
            seed,
            budget: 60,
            batch: 2,
            failure_loss: 1.0,
            surrogate: Surrogate::Square,
            progress: false,
            label: String::new(),
        };
        let r = run(&Valley, &settings, None).unwrap();
        let mut repeats = 0;
        for (i, a) in r.history.iter().enumerate() {
            let again = r.history[..i].iter().any(|b| {
                a.weights
                    .iter()
                    .zip(&b.weights)
                    .all(|(x, y)| (x - y).abs() < 1e-6)
            });
            repeats += usize::from(again);
        }
        eprintln!(
            "seed {seed}: {repeats} repeated of 60, best {:?} loss {:.3e}",
            r.best_weights, r.best_loss
        );
        assert!(
            repeats <= 2,
            "seed {seed}: {repeats} of 60 evaluations repeat a weight vector"
        );
    }
}
