//! A stop request (Ctrl-C in Python, a signal on the command line) ends a bilevel run
//! after the batch in flight: the solves that finished are in the history, the one cut
//! short is not, and a restart reaches the same result as a run that was never stopped.
//!
//! Its own test binary: the stop request is process-wide.

use std::sync::atomic::{AtomicUsize, Ordering};
use upright_ioc::bilevel::{
    run, BilevelSettings, LowerLevel, LowerOutcome, LowerStatus, Surrogate,
};
use upright_ioc::{OptimizerKind, OptimizerSettings};
use upright_ocp::{stop, SolveStatus};

/// A bowl around fixed weights; the solve numbered `stop_at` asks for a stop and ends
/// as a stopped solve does.
struct Bowl {
    calls: AtomicUsize,
    stop_at: Option<usize>,
}

impl LowerLevel for Bowl {
    type Warm = ();
    fn num_weights(&self) -> usize {
        3
    }
    fn uses_warm_start(&self) -> bool {
        false
    }
    fn solve(&self, w: &[f64], _: Option<&()>) -> LowerOutcome<()> {
        let n = self.calls.fetch_add(1, Ordering::SeqCst);
        if Some(n) == self.stop_at {
            stop::request_stop();
            return LowerOutcome {
                loss: None,
                status: LowerStatus::Solved(SolveStatus::Stopped),
                iterations: 3,
                warm: None,
            };
        }
        let loss = w
            .iter()
            .zip([0.2, 0.5, 0.3])
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>();
        LowerOutcome {
            loss: Some(loss),
            status: LowerStatus::Solved(SolveStatus::Optimal),
            iterations: 1,
            warm: None,
        }
    }
}

fn settings(batch: usize) -> BilevelSettings {
    BilevelSettings {
        optimizer: OptimizerSettings {
            kind: OptimizerKind::Bayes,
            ..Default::default()
        },
        seed: 4,
        budget: 12,
        batch,
        failure_loss: 1.0,
        surrogate: Surrogate::Square,
        progress: false,
        label: String::new(),
    }
}

#[test]
fn a_stopped_run_keeps_its_finished_solves_and_a_restart_ends_as_an_unstopped_run() {
    for batch in [1, 2] {
        let dir =
            std::env::temp_dir().join(format!("upright-ioc-stop-{}-{batch}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let history = dir.join("history.csv");

        let stopped = Bowl {
            calls: AtomicUsize::new(0),
            stop_at: Some(4),
        };
        let err = run(&stopped, &settings(batch), Some(&history)).unwrap_err();
        assert_eq!(err.kind(), std::io::ErrorKind::Interrupted, "{err}");
        let text = std::fs::read_to_string(&history).unwrap();
        let kept = text.lines().count() - 1;
        // One at a time: the four solves before the stopped one. Two at a time: the fifth
        // solve ran beside the stopped one and is kept only when it came first in the batch.
        let expected: &[usize] = if batch == 1 { &[4] } else { &[4, 5] };
        assert!(expected.contains(&kept), "batch {batch}: {text}");
        assert!(
            err.to_string()
                .contains(&format!("after {kept} evaluations")),
            "{err}"
        );
        assert!(!text.contains("stopped"), "{text}");
        stop::clear_stop();

        let restarted = Bowl {
            calls: AtomicUsize::new(0),
            stop_at: None,
        };
        let again = run(&restarted, &settings(batch), Some(&history)).unwrap();
        // The restart replays what was kept and solves only the rest.
        assert_eq!(restarted.calls.load(Ordering::SeqCst), 12 - kept);
        let fresh = Bowl {
            calls: AtomicUsize::new(0),
            stop_at: None,
        };
        let whole = run(&fresh, &settings(batch), None).unwrap();
        assert_eq!(again.history.len(), 12);
        assert_eq!(again.best_weights, whole.best_weights);
        assert_eq!(again.best_loss, whole.best_loss);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
