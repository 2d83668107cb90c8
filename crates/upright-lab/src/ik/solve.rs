//! Inverse kinematics over a trial: each frame of the time range solved to its optimum,
//! starting from the previous frame's solution (the first from the model's defaults).

use crate::error::{IkError, Result};
use crate::ik::problem::IkProblem;
use crate::lsq::{minimise, Options, Residuals};
use upright_analysis::process::MarkerTable;
use upright_model::dynamics::expand;

/// One solved frame.
#[derive(Clone, Debug)]
pub struct IkFrame {
    /// Time (s).
    pub time: f64,
    /// Every coordinate of the model ([`upright_model::Model::coordinates`] order;
    /// locked and coupled ones included), rad or m.
    pub q: Vec<f64>,
    /// Per tracked marker, its distance from the measured one (m); `None` where the
    /// frame lacks it.
    pub marker_errors: Vec<Option<f64>>,
    /// Solver iterations.
    pub iterations: usize,
    /// Whether the frame's solve converged.
    pub converged: bool,
}

impl IkFrame {
    /// Sum of squared marker errors (m²), over the markers present.
    pub fn total_squared_error(&self) -> f64 {
        self.marker_errors.iter().flatten().map(|e| e * e).sum()
    }

    /// Root mean square marker error (m), over the markers present; NaN when the frame
    /// has none of the tracked markers.
    pub fn rms_error(&self) -> f64 {
        let n = self.marker_errors.iter().flatten().count();
        if n == 0 {
            return f64::NAN;
        }
        (self.total_squared_error() / n as f64).sqrt()
    }

    /// Largest marker error (m) and which tracked marker has it.
    pub fn max_error(&self) -> (f64, usize) {
        self.marker_errors
            .iter()
            .enumerate()
            .filter_map(|(k, e)| e.map(|e| (e, k)))
            .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
    }
}

/// A trial's inverse kinematics.
#[derive(Clone, Debug)]
pub struct IkResult {
    /// Coordinate names (every coordinate of the model, in model order).
    pub coordinates: Vec<String>,
    /// Whether each coordinate is an angle (written in degrees).
    pub rotational: Vec<bool>,
    /// The order to write the coordinates in: the model file's (OpenSim's).
    pub column_order: Vec<usize>,
    /// Tracked marker names.
    pub markers: Vec<String>,
    /// The solved frames.
    pub frames: Vec<IkFrame>,
    /// Per tracked marker, the frames of the range it is missing in.
    pub missing: Vec<usize>,
}

/// The frames of `data` inside `range` (all frames without one); an error if none is.
pub fn frames_in(data: &MarkerTable, file: &str, range: Option<[f64; 2]>) -> Result<Vec<usize>> {
    let Some([a, b]) = range else {
        return Ok((0..data.time.len()).collect());
    };
    // Half a microsecond of slack: frame times are often written rounded.
    let eps = 5e-7;
    let frames: Vec<usize> = (0..data.time.len())
        .filter(|&k| data.time[k] >= a - eps && data.time[k] <= b + eps)
        .collect();
    if frames.is_empty() {
        let (t0, t1) = (data.time[0], *data.time.last().expect("frames"));
        return Err(IkError::Tasks(format!(
            "time range {a} to {b} s holds no frame of {file} (its frames run from {t0} to {t1} s)"
        )));
    }
    Ok(frames)
}

/// Solves every frame of `frames`; `progress(done, total)` after each.
pub fn solve_trial(
    problem: &IkProblem,
    data: &MarkerTable,
    frames: &[usize],
    options: Options,
    mut progress: impl FnMut(usize, usize),
) -> IkResult {
    let model = problem.model;
    let mut q = problem.start.clone();
    let mut out = Vec::with_capacity(frames.len());
    let mut missing = vec![0; problem.markers.len()];
    for (done, &f) in frames.iter().enumerate() {
        let mut res = problem.frame(data, f, &q);
        let x0: Vec<f64> = problem.free.iter().map(|&i| q[i]).collect();
        let sol = minimise(&mut res, &x0, &problem.lo, &problem.hi, options);
        debug_assert_eq!(res.n_vars(), x0.len());
        q = res.full(&sol.x);
        let errors = problem.marker_errors(data, f, &q);
        for (m, e) in missing.iter_mut().zip(&errors) {
            *m += usize::from(e.is_none());
        }
        let zeros = vec![0.0; q.len()];
        // A frame without any tracked marker pins nothing: not a solved frame.
        let converged = sol.converged() && errors.iter().any(Option::is_some);
        out.push(IkFrame {
            time: data.time[f],
            q: expand(model, &q, &zeros, &zeros).q,
            marker_errors: errors,
            iterations: sol.iterations,
            converged,
        });
        progress(done + 1, frames.len());
    }
    IkResult {
        coordinates: model.coordinates.iter().map(|c| c.name.clone()).collect(),
        rotational: model
            .coordinates
            .iter()
            .map(|c| c.motion == upright_model::coordinate::MotionType::Rotational)
            .collect(),
        column_order: model.coordinate_file_order.clone(),
        markers: problem.markers.iter().map(|m| m.name.clone()).collect(),
        frames: out,
        missing,
    }
}
