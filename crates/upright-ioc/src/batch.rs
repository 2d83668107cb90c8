//! Who runs a batch of lower-level solves: threads of this process (the default), or
//! anything else that returns the same outcomes (a cluster's job array, say). A solve
//! depends only on its weights and its warm start, so the runner changes no number.

use crate::lower::{LowerLevel, LowerOutcome, LowerStatus};
use std::time::Instant;

/// One solve of a batch.
#[derive(Debug, Clone, Copy)]
pub struct BatchJob<'a, W> {
    /// Its index in the run's history (0-based).
    pub index: usize,
    /// Weights (on the simplex).
    pub weights: &'a [f64],
    /// The warm start: the nearest earlier solve's data, if any.
    pub warm: Option<&'a W>,
    /// The history index of the solve `warm` came from.
    pub warm_index: Option<usize>,
}

/// Runs the solves of a batch.
pub trait BatchRunner<L: LowerLevel>: Sync {
    /// Solves every job; returns, per job in order, its outcome and the solve's wall
    /// time (s).
    fn run(
        &self,
        lower: &L,
        jobs: &[BatchJob<'_, L::Warm>],
    ) -> std::io::Result<Vec<(LowerOutcome<L::Warm>, f64)>>;
}

/// The default runner: each job on a thread of its own, at once.
pub struct Threads;

impl<L: LowerLevel> BatchRunner<L> for Threads {
    fn run(
        &self,
        lower: &L,
        jobs: &[BatchJob<'_, L::Warm>],
    ) -> std::io::Result<Vec<(LowerOutcome<L::Warm>, f64)>> {
        Ok(std::thread::scope(|s| {
            let handles: Vec<_> = jobs
                .iter()
                .map(|j| {
                    s.spawn(move || {
                        let t = Instant::now();
                        let o = lower.solve(j.weights, j.warm);
                        (o, t.elapsed().as_secs_f64())
                    })
                })
                .collect();
            // A solve that panicked counts as a failed one, as before.
            handles
                .into_iter()
                .map(|h| {
                    h.join().unwrap_or_else(|_| {
                        (
                            LowerOutcome {
                                loss: None,
                                status: LowerStatus::Failed("crashed".into()),
                                iterations: 0,
                                warm: None,
                            },
                            0.0,
                        )
                    })
                })
                .collect()
        }))
    }
}
