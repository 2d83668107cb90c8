//! A problem transcribed onto a grid: the NLP with its variables, rows and fixed sparsity.
//!
//! This file lays the problem out (variables, rows, indices) and builds it; [`probe`]
//! finds the sparsity, [`evaluate`] evaluates the functions at a point, [`jacobian`] and
//! [`hessian`] write the derivatives, [`bounds`] the bounds and the first guess's point.

mod bounds;
mod evaluate;
mod hessian;
mod jacobian;
mod probe;

use crate::bounds::Bounds;
use crate::error::OcpError;
use crate::functions::OcpFunctions;
use crate::grid::{DefectPart, Grid};
use crate::hessian_plan::{mark_pattern, HessianPlan};
use crate::local::{hessian, jacobian, mark_dependence, LocalVectorFn};
use crate::ocp::Ocp;
use crate::pieces::{Dims, EndFn, EndLagrangian, Parts, PointFn, PointLagrangian};
use crate::problem::MidpointRule;
use crate::settings::{
    Derivatives, MidpointControls, Parallelism, Scheme, TranscriptionSettings, PARALLEL_CHUNK,
    PARALLEL_MIN_SECONDS,
};
use crate::sparsity::{Pattern, PatternBuilder, Sink, ValueWriter};
use crate::tape;
use crate::trajectory::Trajectory;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::Instant;

/// What one constraint row of the NLP is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Row {
    /// A collocation defect of one state over one interval.
    Defect {
        interval: usize,
        part: DefectPart,
        state: usize,
    },
    /// A midpoint control tied to the mean of its interval's ends.
    Tie { interval: usize, control: usize },
    /// A path constraint at one grid point.
    Path { point: usize, index: usize },
    /// An endpoint constraint.
    Endpoint { index: usize },
}

/// Point values (and optionally Jacobians) at one primal point, reused across callbacks.
#[derive(Debug, Default)]
struct Cache {
    x: Vec<f64>,
    values: bool,
    jacobians: bool,
    finite: bool,
    /// Outputs of every point, `npts × no`.
    o: Vec<f64>,
    /// Jacobians of every point, `npts × no × nz`, row-major per point.
    jo: Vec<f64>,
    /// Outputs at the ends.
    e: Vec<f64>,
    /// Jacobian at the ends, `no_end × nz_end`.
    je: Vec<f64>,
}

impl Cache {
    /// An empty cache with room for `npts` points of a problem of dimensions `dims`.
    fn sized(npts: usize, dims: Dims) -> Self {
        Self {
            o: vec![0.0; npts * dims.no_point()],
            jo: vec![0.0; npts * dims.no_point() * dims.nz_point()],
            e: vec![0.0; dims.no_end()],
            je: vec![0.0; dims.no_end() * dims.nz_end()],
            ..Default::default()
        }
    }
}

/// Time spent in problem functions and their derivatives.
#[derive(Debug, Default)]
pub(crate) struct EvalTimer {
    nanos: AtomicU64,
}

impl EvalTimer {
    fn add(&self, since: Instant) {
        self.nanos
            .fetch_add(since.elapsed().as_nanos() as u64, Ordering::Relaxed);
    }
    /// Seconds accumulated so far.
    pub fn seconds(&self) -> f64 {
        self.nanos.load(Ordering::Relaxed) as f64 * 1e-9
    }
    /// Resets to zero.
    pub fn reset(&self) {
        self.nanos.store(0, Ordering::Relaxed);
    }
}

/// An optimal control problem transcribed by direct collocation onto a grid.
///
/// Building one validates the settings, lays out the variables and constraint rows and fixes
/// the sparsity of the Jacobian and of the Hessian of the Lagrangian. It then implements
/// [`crate::Nlp`] with exact derivatives from the problem's generic-scalar functions.
#[derive(Debug)]
pub struct Transcription<F> {
    ocp: Ocp<F>,
    settings: TranscriptionSettings,
    pub(crate) grid: Grid,
    pub(crate) dims: Dims,
    pub(crate) rows: Vec<Row>,
    jac: Pattern,
    hes: Pattern,
    cache: Mutex<Cache>,
    pub(crate) timer: EvalTimer,
    pub(crate) setup_seconds: f64,
    /// Whether points are evaluated in parallel now (see [`Parallelism`]).
    parallel_now: AtomicBool,
    /// Block plans of the point Hessian, one per output group (dynamics, path
    /// constraints, integrands), made at the first Hessian evaluation.
    plans: OnceLock<[HessianPlan; 3]>,
    /// With [`Derivatives::Tape`]: the local variables whose Hessian columns the
    /// tape sweeps compute (a vertex cover of the point Hessian's pattern), found at the
    /// first Hessian evaluation.
    tape_directions: OnceLock<tape::Directions>,
    /// Which local variables each state's dynamics depends on (`nx × nz_point`,
    /// row-major): the defect rows' Jacobian pattern, found at set-up.
    dynamics_pattern: Vec<bool>,
    /// With [`TranscriptionSettings::sparse_local_patterns`]: which entries of a point's
    /// Jacobian (`no × nz`) and Hessian (`nz × nz`) may be nonzero.
    local_patterns: Option<probe::LocalPatterns>,
}

impl<F: OcpFunctions> Transcription<F> {
    /// Transcribes `ocp` with `settings`.
    pub fn new(ocp: Ocp<F>, settings: TranscriptionSettings) -> Result<Self, OcpError> {
        let start = Instant::now();
        let fractions = settings.mesh.fractions()?;
        let grid = Grid::new(settings.scheme, &fractions);
        let spec = ocp.spec();
        let t0_free = spec.initial_time_free();
        let tf_free = spec.final_time_free();
        let dims = Dims {
            nx: spec.num_states(),
            nu: spec.num_controls(),
            np: spec.num_parameters(),
            nc: spec.path_constraints.len(),
            nl: spec.integral_costs.len(),
            nm: spec.endpoint_costs.len(),
            ne: spec.endpoint_constraints.len(),
            nt: usize::from(t0_free) + usize::from(tf_free),
            t0_free,
            tf_free,
            t0: spec.initial_time.lower,
            tf: spec.final_time.lower,
        };
        let path_at: Vec<bool> = grid
            .is_mesh
            .iter()
            .map(|&m| m || settings.path_constraints_at_midpoints)
            .collect();
        let mut rows = Vec::new();
        for interval in 0..grid.intervals() {
            for &part in DefectPart::of(settings.scheme) {
                for state in 0..dims.nx {
                    rows.push(Row::Defect {
                        interval,
                        part,
                        state,
                    });
                }
            }
            if settings.scheme == Scheme::HermiteSimpson
                && settings.midpoint_controls == MidpointControls::Interpolated
            {
                for (control, c) in spec.controls.iter().enumerate() {
                    if c.midpoint == MidpointRule::AsTranscription {
                        rows.push(Row::Tie { interval, control });
                    }
                }
            }
        }
        for (point, &on) in path_at.iter().enumerate() {
            if on {
                for index in 0..dims.nc {
                    rows.push(Row::Path { point, index });
                }
            }
        }
        for index in 0..dims.ne {
            rows.push(Row::Endpoint { index });
        }
        let cache = Cache::sized(grid.len(), dims);
        let mut t = Self {
            ocp,
            settings,
            grid,
            dims,
            rows,
            jac: Pattern::default(),
            hes: Pattern::default(),
            cache: Mutex::new(Cache::default()),
            timer: EvalTimer::default(),
            setup_seconds: 0.0,
            parallel_now: AtomicBool::new(false),
            plans: OnceLock::new(),
            tape_directions: OnceLock::new(),
            dynamics_pattern: Vec::new(),
            local_patterns: None,
        };
        (t.dynamics_pattern, t.local_patterns) = t.probe_patterns(t.settings.sparse_local_patterns);
        t.parallel_now.store(
            t.settings.parallel == Parallelism::Always,
            Ordering::Relaxed,
        );
        let mut b = PatternBuilder::default();
        t.emit_jacobian(&cache, &mut b);
        t.jac = b.into();
        let mut b = PatternBuilder::default();
        t.emit_hessian(None, &mut b);
        t.hes = b.into();
        t.cache = Mutex::new(cache);
        t.setup_seconds = start.elapsed().as_secs_f64();
        Ok(t)
    }

    /// This problem with other cost weights (spec order), built without probing again:
    /// the layout, rows and the sparsity found at set-up are copied (none of them depends
    /// on the weights), the caches start empty, and the Hessian plans are found again at
    /// the copy's first Hessian, from its own start, as a fresh build would. So a solve of
    /// the copy gives the numbers of a solve of `Transcription::new` with those weights,
    /// bit for bit, for the set-up time of a copy (the lower levels of a bilevel loop
    /// solve one problem at many weights).
    pub fn with_weights(&self, integral: &[f64], endpoint: &[f64]) -> Result<Self, OcpError>
    where
        F: Clone,
    {
        let start = Instant::now();
        let mut ocp = self.ocp.clone();
        ocp.set_weights(integral, endpoint)?;
        Ok(Self {
            ocp,
            settings: self.settings.clone(),
            grid: self.grid.clone(),
            dims: self.dims,
            rows: self.rows.clone(),
            jac: self.jac.clone(),
            hes: self.hes.clone(),
            cache: Mutex::new(Cache::sized(self.grid.len(), self.dims)),
            timer: EvalTimer::default(),
            setup_seconds: start.elapsed().as_secs_f64(),
            parallel_now: AtomicBool::new(self.settings.parallel == Parallelism::Always),
            plans: OnceLock::new(),
            tape_directions: OnceLock::new(),
            dynamics_pattern: self.dynamics_pattern.clone(),
            local_patterns: self.local_patterns.clone(),
        })
    }

    /// Whether entry `(output o, local variable a)` of a point's Jacobian may be nonzero.
    fn jac_entry(&self, o: usize, a: usize) -> bool {
        self.local_patterns
            .as_ref()
            .is_none_or(|(j, _)| j[o * self.dims.nz_point() + a])
    }

    /// Whether entry `(a, b)` of a point's Hessian may be nonzero.
    fn hes_entry(&self, a: usize, b: usize) -> bool {
        self.local_patterns
            .as_ref()
            .is_none_or(|(_, h)| h[a * self.dims.nz_point() + b])
    }

    /// The problem.
    pub fn ocp(&self) -> &Ocp<F> {
        &self.ocp
    }

    /// The settings this transcription was built with.
    pub fn settings(&self) -> &TranscriptionSettings {
        &self.settings
    }

    /// Changes the cost weights (spec order) without rebuilding anything.
    pub fn set_weights(&mut self, integral: &[f64], endpoint: &[f64]) -> Result<(), OcpError> {
        self.ocp.set_weights(integral, endpoint)?;
        self.invalidate();
        Ok(())
    }

    /// Number of grid points (mesh points and midpoints).
    pub fn num_points(&self) -> usize {
        self.grid.len()
    }

    /// Number of NLP variables.
    pub fn num_variables(&self) -> usize {
        self.grid.len() * (self.dims.nx + self.dims.nu) + self.dims.np + self.dims.nt
    }

    /// Number of NLP constraints.
    pub fn num_constraints(&self) -> usize {
        self.rows.len()
    }

    /// Number of structural non-zeros of the constraint Jacobian.
    pub fn jacobian_nonzeros(&self) -> usize {
        self.jac.rows.len()
    }

    /// Number of structural non-zeros of the lower triangle of the Hessian.
    pub fn hessian_nonzeros(&self) -> usize {
        self.hes.rows.len()
    }

    fn invalidate(&self) {
        if let Ok(mut c) = self.cache.lock() {
            c.values = false;
            c.jacobians = false;
        }
    }

    fn block(&self) -> usize {
        self.dims.nx + self.dims.nu
    }

    /// Index of the first parameter in the NLP vector.
    pub(crate) fn parameter_offset(&self) -> usize {
        self.grid.len() * self.block()
    }

    fn time_offset(&self) -> usize {
        self.parameter_offset() + self.dims.np
    }

    /// Index of state `s` at point `k`.
    pub(crate) fn state_index(&self, k: usize, s: usize) -> usize {
        k * self.block() + s
    }

    /// Index of control `c` at point `k`.
    pub(crate) fn control_index(&self, k: usize, c: usize) -> usize {
        k * self.block() + self.dims.nx + c
    }

    /// Initial and final time at the primal point `x`.
    pub(crate) fn times(&self, x: &[f64]) -> (f64, f64) {
        let base = self.time_offset();
        let t0 = if self.dims.t0_free {
            x[base]
        } else {
            self.dims.t0
        };
        let tf = if self.dims.tf_free {
            x[base + usize::from(self.dims.t0_free)]
        } else {
            self.dims.tf
        };
        (t0, tf)
    }

    /// NLP column of local variable `a` at point `k`.
    fn point_col(&self, k: usize, a: usize) -> usize {
        let d = &self.dims;
        let nb = d.nx + d.nu;
        if a < nb {
            k * nb + a
        } else {
            self.parameter_offset() + (a - nb)
        }
    }

    /// NLP column of local variable `a` at the ends.
    fn end_col(&self, a: usize) -> usize {
        let nb = self.block();
        let last = self.grid.len() - 1;
        if a < nb {
            a
        } else if a < 2 * nb {
            last * nb + (a - nb)
        } else {
            self.parameter_offset() + (a - 2 * nb)
        }
    }

    /// d(duration)/d(local variable a) for a time variable (0 otherwise); `first_time` is the
    /// local index of the first time variable.
    fn duration_derivative(&self, a: usize, first_time: usize) -> f64 {
        if a < first_time {
            return 0.0;
        }
        if self.dims.t0_free && a == first_time {
            -1.0
        } else {
            1.0
        }
    }

    fn gather_point(&self, x: &[f64], k: usize, z: &mut [f64]) {
        for (a, za) in z.iter_mut().enumerate() {
            *za = x[self.point_col(k, a)];
        }
    }

    fn gather_end(&self, x: &[f64], z: &mut [f64]) {
        for (a, za) in z.iter_mut().enumerate() {
            *za = x[self.end_col(a)];
        }
    }

    fn point_fn(&self, k: usize) -> PointFn<'_, F> {
        PointFn {
            functions: self.ocp.functions(),
            dims: self.dims,
            tau: self.grid.tau[k],
            parts: Parts::ALL,
        }
    }

    /// Dual-number evaluations per point for one Hessian (dynamics, path constraints,
    /// integrands), once the first Hessian has been evaluated.
    pub fn hessian_evaluations_per_point(&self) -> Option<[usize; 3]> {
        self.plans
            .get()
            .map(|p| [p[0].evaluations(), p[1].evaluations(), p[2].evaluations()])
    }

    /// Directions of the tape sweeps per point (with [`Derivatives::Tape`]), once
    /// the first Hessian has been evaluated.
    pub fn hessian_tape_directions(&self) -> Option<usize> {
        self.tape_directions.get().map(tape::Directions::width)
    }

    /// The output range of group `g` (0 dynamics, 1 path constraints, 2 integrands).
    fn group_range(&self, g: usize) -> std::ops::Range<usize> {
        let d = self.dims;
        match g {
            0 => 0..d.nx,
            1 => d.nx..d.nx + d.nc,
            _ => d.nx + d.nc..d.no_point(),
        }
    }

    fn end_fn(&self) -> EndFn<'_, F> {
        EndFn {
            functions: self.ocp.functions(),
            dims: self.dims,
        }
    }
}
