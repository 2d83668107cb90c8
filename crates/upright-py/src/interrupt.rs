//! Long runs that Ctrl-C can stop: the work runs on a thread of its own with the GIL
//! released, while this (main) thread, which alone sees Python's signals, watches for
//! Ctrl-C and turns it into upright's stop request (every running solve then ends at its
//! next iteration, its files written).

use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// Runs `work` so that Ctrl-C stops it; returns its result and whether Ctrl-C was
/// pressed. The stop request is cleared before and after.
pub(crate) fn run_stoppable<T: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> Result<T, String> + Send,
) -> (Result<T, String>, bool) {
    let interrupted = AtomicBool::new(false);
    upright_ocp::stop::clear_stop();
    let outcome = py.allow_threads(|| {
        std::thread::scope(|scope| {
            let worker = scope.spawn(work);
            while !worker.is_finished() {
                std::thread::sleep(std::time::Duration::from_millis(50));
                if Python::with_gil(|py| py.check_signals().is_err()) {
                    interrupted.store(true, Ordering::SeqCst);
                    upright_ocp::stop::request_stop();
                }
            }
            worker
                .join()
                .unwrap_or_else(|_| Err("the run panicked".to_string()))
        })
    });
    upright_ocp::stop::clear_stop();
    (outcome, interrupted.load(Ordering::SeqCst))
}
