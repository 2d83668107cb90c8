//! Shared helpers of the integration tests.
#![allow(dead_code)]

use upright_ocp::{
    MidpointControls, Ocp, OcpFunctions, OcpSpec, Scheme, Solution, SolverSettings, Trajectory,
    Transcription, TranscriptionSettings,
};

/// Transcribes and solves, panicking with the error text on failure (tests only).
pub fn solve<F: OcpFunctions>(
    spec: OcpSpec,
    f: F,
    guess: &Trajectory,
    scheme: Scheme,
    n: usize,
    free_midpoints: bool,
) -> (Transcription<F>, Solution) {
    let mut ts = TranscriptionSettings::new(scheme, n);
    if free_midpoints {
        ts.midpoint_controls = MidpointControls::Free;
    }
    let t = Transcription::new(Ocp::new(spec, f).expect("valid problem"), ts).expect("transcribes");
    let s = t.solve(guess, &SolverSettings::default()).expect("solves");
    (t, s)
}

/// Relative difference.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}
