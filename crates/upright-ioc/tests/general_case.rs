//! The general case end to end: the bilevel loop on eq. 5.4 with known weights.
//!
//! The accuracy target of issue 7 (mean e_r <= 0.01 within 100 solves) is not reached yet;
//! this test checks what works: the loop improves on its initial design, records every
//! evaluation, and a restart from the history repeats no solve.

use upright_ioc::bilevel::{run, BilevelSettings};
use upright_ioc::general::{weight_error, GeneralCase};
use upright_ioc::BayesSettings;
use upright_ocp::problems::ioc_lower::TRUE_WEIGHTS;

#[test]
fn bilevel_loop_improves_and_restarts() {
    let case = GeneralCase::new(TRUE_WEIGHTS, 50).expect("ground truth solves");
    let settings = BilevelSettings {
        bayes: BayesSettings {
            seed: 1,
            ..Default::default()
        },
        budget: 40,
        batch: 2,
        failure_loss: 10.0,
        surrogate: Default::default(),
        progress: false,
    };
    let dir = std::env::temp_dir().join(format!("upright-ioc-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let hist = dir.join("history.csv");
    let _ = std::fs::remove_file(&hist);
    let r = run(&case, &settings, Some(&hist)).unwrap();
    let e = weight_error(&r.best_weights, &TRUE_WEIGHTS);
    eprintln!(
        "best {:?} loss {:.3e} e_r {e:.4} in {:.1} s",
        r.best_weights, r.best_loss, r.seconds
    );
    assert_eq!(r.history.len(), 40);
    let design_best = r.history[..10]
        .iter()
        .map(|h| h.loss)
        .fold(f64::INFINITY, f64::min);
    assert!(
        r.best_loss < design_best,
        "{} vs design {design_best}",
        r.best_loss
    );
    assert!(
        r.history.iter().all(|h| h.status == "optimal"),
        "every lower-level solve converged"
    );
    // A restart from the full history repeats no solve and finds the same answer.
    let again = run(&case, &settings, Some(&hist)).unwrap();
    assert_eq!(again.best_weights, r.best_weights);
    let lines = std::fs::read_to_string(&hist).unwrap().lines().count();
    assert_eq!(lines, 41, "header + 40 evaluations, none repeated");
    let _ = std::fs::remove_dir_all(&dir);
}
