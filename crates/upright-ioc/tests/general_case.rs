//! The general case end to end: the bilevel loop on eq. 5.4 with known weights.
//!
//! One seed of the six-seed study (the whole study runs from `upright ioc`; see
//! BENCHMARKS.md): the weights are recovered to e_r <= 0.01 within 100 lower-level solves,
//! every evaluation is recorded, and a run killed half way restarts from its history,
//! repeats no solve and ends with the same answer.

use upright_ioc::bilevel::{run, BilevelSettings, LowerStatus};
use upright_ioc::general::{weight_error, GeneralCase};
use upright_ocp::problems::ioc_lower::TRUE_WEIGHTS;
use upright_ocp::SolveStatus;

#[test]
fn recovers_the_weights_and_restarts_from_history() {
    let case = GeneralCase::new(TRUE_WEIGHTS, 50).expect("ground truth solves");
    let settings = BilevelSettings {
        optimizer: Default::default(),
        seed: 3,
        budget: 100,
        batch: 2,
        failure_loss: 10.0,
        surrogate: Default::default(),
        progress: false,
        label: String::new(),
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
    assert_eq!(r.history.len(), 100);
    assert!(e <= 0.01, "e_r {e} with {:?}", r.best_weights);
    assert!(
        r.history
            .iter()
            .all(|h| h.status == LowerStatus::Solved(SolveStatus::Optimal)),
        "every lower-level solve converged"
    );
    // Kill the run after 50 evaluations: keep the header and the first 50 rows.
    let text = std::fs::read_to_string(&hist).unwrap();
    let kept: Vec<&str> = text.lines().take(51).collect();
    std::fs::write(&hist, kept.join("\n") + "\n").unwrap();
    let again = run(&case, &settings, Some(&hist)).unwrap();
    assert_eq!(again.best_weights, r.best_weights);
    assert_eq!(again.history, {
        // Replayed rows carry the recorded (rounded) solve times; compare all else.
        let mut h = r.history.clone();
        for (a, b) in h.iter_mut().zip(&again.history) {
            a.seconds = b.seconds;
        }
        h
    });
    let lines = std::fs::read_to_string(&hist).unwrap().lines().count();
    assert_eq!(lines, 101, "header + 100 evaluations, none repeated");
    let _ = std::fs::remove_dir_all(&dir);
}
