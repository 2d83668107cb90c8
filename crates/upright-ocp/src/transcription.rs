//! A problem transcribed onto a grid: the NLP with its variables, rows and fixed sparsity.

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
    local_patterns: Option<(Vec<bool>, Vec<bool>)>,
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
        let npts = grid.len();
        let cache = Cache {
            o: vec![0.0; npts * dims.no_point()],
            jo: vec![0.0; npts * dims.no_point() * dims.nz_point()],
            e: vec![0.0; dims.no_end()],
            je: vec![0.0; dims.no_end() * dims.nz_end()],
            ..Default::default()
        };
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
        t.dynamics_pattern = t.probe_dynamics_pattern();
        if t.settings.sparse_local_patterns {
            t.local_patterns = Some(t.probe_local_patterns());
        }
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

    /// Structural patterns of a point's Jacobian and Hessian: the union over probe
    /// points (random within the variable bounds, at the first, middle and last grid
    /// points) of the dense derivatives' nonzero or NaN entries, the Hessian's with random
    /// output weights.
    fn probe_local_patterns(&self) -> (Vec<bool>, Vec<bool>) {
        let d = self.dims;
        let (nz, no) = (d.nz_point(), d.no_point());
        let spec = self.ocp.spec();
        let mut bounds: Vec<Bounds> = spec.states.iter().map(|s| s.bounds).collect();
        bounds.extend(spec.controls.iter().map(|c| c.bounds));
        bounds.extend(spec.parameters.iter().map(|p| p.bounds));
        if d.t0_free {
            bounds.push(spec.initial_time);
        }
        if d.tf_free {
            bounds.push(spec.final_time);
        }
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut r = move || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut jac_nz = vec![false; no * nz];
        let mut hes_nz = vec![false; nz * nz];
        let npts = self.grid.len();
        let mut vals = vec![0.0; no];
        let mut jac = vec![0.0; no * nz];
        let mut hes = vec![0.0; nz * nz];
        for k in [0, npts / 2, npts.saturating_sub(1)] {
            for _ in 0..2 {
                let z: Vec<f64> = bounds
                    .iter()
                    .map(|b| {
                        let u = 0.15 + 0.7 * r();
                        match (b.lower.is_finite(), b.upper.is_finite()) {
                            (true, true) => b.lower + u * (b.upper - b.lower),
                            (true, false) => b.lower + u,
                            (false, true) => b.upper - u,
                            (false, false) => 2.0 * u - 1.0,
                        }
                    })
                    .collect();
                let pf = self.point_fn(k);
                jacobian(&pf, &z, &mut vals, &mut jac);
                mark_pattern(&jac, &mut jac_nz);
                let w: Vec<f64> = (0..no).map(|_| 0.5 + r()).collect();
                let lag = PointLagrangian {
                    point: self.point_fn(k),
                    alpha: &w,
                    beta: &w,
                };
                hes.iter_mut().for_each(|v| *v = 0.0);
                hessian(&lag, &z, &mut hes);
                mark_pattern(&hes, &mut hes_nz);
            }
        }
        (jac_nz, hes_nz)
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

    /// Probe points for the structure of the point Hessians: the first, middle and last
    /// points of `x` and perturbed copies of them.
    fn probes(&self, x: &[f64]) -> Vec<(usize, Vec<f64>)> {
        let nz = self.dims.nz_point();
        let npts = self.grid.len();
        let mut probes = Vec::new();
        for k in [0, npts / 2, npts.saturating_sub(1)] {
            let mut z = vec![0.0; nz];
            self.gather_point(x, k, &mut z);
            let mut seed = 0x9e37_79b9_7f4a_7c15_u64 ^ k as u64;
            let mut r = || {
                seed = seed
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            };
            let moved: Vec<f64> = z
                .iter()
                .map(|&v| v * (1.0 + 0.1 * r()) + 0.05 * r())
                .collect();
            probes.push((k, z));
            probes.push((k, moved));
        }
        probes
    }

    /// The union over the probe points of `x` of the patterns of output group `g`'s
    /// point Hessian (every output of the group weighted 1), each Hessian computed by
    /// `hessian(lagrangian, z, h)`.
    fn group_pattern(
        &self,
        probes: &[(usize, Vec<f64>)],
        g: usize,
        hessian: impl Fn(&PointLagrangian<'_, '_, F>, &[f64], &mut [f64]),
    ) -> Vec<bool> {
        let (nz, no) = (self.dims.nz_point(), self.dims.no_point());
        let mut w = vec![0.0; no];
        for i in self.group_range(g) {
            w[i] = 1.0;
        }
        let mut pattern = vec![false; nz * nz];
        let mut h = vec![0.0; nz * nz];
        for (k, z) in probes {
            let mut point = self.point_fn(*k);
            point.parts = Parts::only(g);
            let lag = PointLagrangian {
                point,
                alpha: &w,
                beta: &w,
            };
            h.iter_mut().for_each(|v| *v = 0.0);
            hessian(&lag, z, &mut h);
            mark_pattern(&h, &mut pattern);
        }
        pattern
    }

    /// Block plans of the point Hessian per output group, from the union of dense
    /// Hessians at the probe points of `x`.
    fn make_plans(&self, x: &[f64]) -> [HessianPlan; 3] {
        let nz = self.dims.nz_point();
        let probes = self.probes(x);
        std::array::from_fn(|g| {
            let pattern = self.group_pattern(&probes, g, |lag, z, h| {
                hessian(lag, z, h);
            });
            HessianPlan::from_pattern(nz, &pattern)
        })
    }

    /// The tape sweeps' directions: a vertex cover of the union of every output group's
    /// point-Hessian pattern at the probe points of `x` (each found with every direction).
    fn make_tape_directions(&self, x: &[f64]) -> tape::Directions {
        let nz = self.dims.nz_point();
        let probes = self.probes(x);
        let all = tape::Directions::all(nz);
        let mut pattern = vec![false; nz * nz];
        for g in 0..3 {
            let p = self.group_pattern(&probes, g, |lag, z, h| {
                tape::add_hessian(lag, z, &all, h);
            });
            pattern.iter_mut().zip(p).for_each(|(a, b)| *a |= b);
        }
        tape::Directions::cover(nz, &pattern)
    }

    fn end_fn(&self) -> EndFn<'_, F> {
        EndFn {
            functions: self.ocp.functions(),
            dims: self.dims,
        }
    }

    /// Brings the cache to `x` with values (and Jacobians when asked); false if not finite.
    fn with_cache<R>(&self, x: &[f64], jacobians: bool, f: impl FnOnce(&Cache) -> R) -> Option<R> {
        let mut guard = match self.cache.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        };
        let c = &mut *guard;
        let same = c.x.as_slice() == x;
        if !same {
            c.x.clear();
            c.x.extend_from_slice(x);
            c.values = false;
            c.jacobians = false;
        }
        if !(c.values && (c.jacobians || !jacobians)) {
            let start = Instant::now();
            self.evaluate_into(x, jacobians, c);
            self.timer.add(start);
            c.values = true;
            c.jacobians = jacobians;
        }
        if !c.finite {
            return None;
        }
        Some(f(c))
    }

    fn evaluate_into(&self, x: &[f64], jacobians: bool, c: &mut Cache) {
        let d = self.dims;
        let (nz, no) = (d.nz_point(), d.no_point());
        let one = |k: usize, o: &mut [f64], jo: Option<&mut [f64]>| {
            let mut z = vec![0.0; nz];
            self.gather_point(x, k, &mut z);
            let pf = self.point_fn(k);
            match jo {
                Some(jo) if self.settings.derivatives == Derivatives::Tape => {
                    tape::jacobian(&pf, &z, o, jo)
                }
                Some(jo) => jacobian(&pf, &z, o, jo),
                None => {
                    o.iter_mut().for_each(|v| *v = 0.0);
                    pf.eval(&z, o);
                }
            }
        };
        let parallel =
            self.parallel_now.load(Ordering::Relaxed) && self.grid.len() > PARALLEL_CHUNK;
        match (jacobians, parallel) {
            (true, true) => {
                c.o.par_chunks_mut(no.max(1))
                    .zip(c.jo.par_chunks_mut((no * nz).max(1)))
                    .enumerate()
                    .with_min_len(PARALLEL_CHUNK)
                    .for_each(|(k, (o, jo))| one(k, o, Some(jo)))
            }
            (false, true) => {
                c.o.par_chunks_mut(no.max(1))
                    .enumerate()
                    .with_min_len(PARALLEL_CHUNK)
                    .for_each(|(k, o)| one(k, o, None))
            }
            (true, false) => {
                c.o.chunks_mut(no.max(1))
                    .zip(c.jo.chunks_mut((no * nz).max(1)))
                    .enumerate()
                    .for_each(|(k, (o, jo))| one(k, o, Some(jo)))
            }
            (false, false) => {
                c.o.chunks_mut(no.max(1))
                    .enumerate()
                    .for_each(|(k, o)| one(k, o, None))
            }
        }
        let mut ze = vec![0.0; d.nz_end()];
        self.gather_end(x, &mut ze);
        let ef = self.end_fn();
        if jacobians {
            jacobian(&ef, &ze, &mut c.e, &mut c.je);
        } else {
            c.e.iter_mut().for_each(|v| *v = 0.0);
            ef.eval(&ze, &mut c.e);
        }
        c.finite = c.o.iter().chain(&c.e).all(|v| v.is_finite())
            && (!jacobians || c.jo.iter().chain(&c.je).all(|v| v.is_finite()));
    }

    /// Outputs `(f, c, L)` of every point at `x` (rows of `no_point` values), or `None`
    /// if any is not finite.
    pub(crate) fn point_outputs(&self, x: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        self.with_cache(x, false, |c| (c.o.clone(), c.e.clone()))
    }

    /// With [`Parallelism::Auto`], times one serial evaluation of all point values at `x`
    /// and goes parallel if it is slow enough to pay for the threads.
    pub(crate) fn choose_parallelism(&self, x: &[f64]) {
        if self.settings.parallel != Parallelism::Auto {
            return;
        }
        self.parallel_now.store(false, Ordering::Relaxed);
        self.invalidate();
        let start = Instant::now();
        let _ = self.point_outputs_unchecked(x);
        let slow = start.elapsed().as_secs_f64() > PARALLEL_MIN_SECONDS;
        self.parallel_now.store(slow, Ordering::Relaxed);
    }

    /// Whether points are being evaluated in parallel.
    pub fn evaluates_in_parallel(&self) -> bool {
        self.parallel_now.load(Ordering::Relaxed)
    }

    /// Like [`Self::point_outputs`] but returns the values even when some are not finite.
    pub(crate) fn point_outputs_unchecked(&self, x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let _ = self.with_cache(x, false, |_| ());
        match self.cache.lock() {
            Ok(c) => (c.o.clone(), c.e.clone()),
            Err(p) => {
                let c = p.into_inner();
                (c.o.clone(), c.e.clone())
            }
        }
    }

    /// Unweighted value of every integral term, then every endpoint term.
    pub(crate) fn term_values(&self, x: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        let d = self.dims;
        let (t0, tf) = self.times(x);
        let duration = tf - t0;
        self.with_cache(x, false, |c| {
            let no = d.no_point();
            let mut integral = vec![0.0; d.nl];
            for k in 0..self.grid.len() {
                let q = self.grid.quadrature[k] * duration;
                for (j, v) in integral.iter_mut().enumerate() {
                    *v += q * c.o[k * no + d.nx + d.nc + j];
                }
            }
            (integral, c.e[..d.nm].to_vec())
        })
    }

    /// The objective at `x`.
    pub(crate) fn objective_value(&self, x: &[f64]) -> Option<f64> {
        let spec = self.ocp.spec();
        let (integral, endpoint) = self.term_values(x)?;
        let mut f = 0.0;
        for (v, c) in integral.iter().zip(&spec.integral_costs) {
            f += c.weight * v;
        }
        for (v, c) in endpoint.iter().zip(&spec.endpoint_costs) {
            f += c.weight * v;
        }
        Some(f)
    }

    pub(crate) fn objective_gradient(&self, x: &[f64], grad: &mut [f64]) -> bool {
        let d = self.dims;
        let spec = self.ocp.spec();
        let (t0, tf) = self.times(x);
        let duration = tf - t0;
        let (nz, no) = (d.nz_point(), d.no_point());
        let first_time = d.nx + d.nu + d.np;
        self.with_cache(x, true, |c| {
            grad.iter_mut().for_each(|g| *g = 0.0);
            for k in 0..self.grid.len() {
                let q = self.grid.quadrature[k];
                if q == 0.0 {
                    continue;
                }
                let o = &c.o[k * no..(k + 1) * no];
                let jo = &c.jo[k * no * nz..(k + 1) * no * nz];
                let mut weighted_l = 0.0;
                for (j, cost) in spec.integral_costs.iter().enumerate() {
                    weighted_l += cost.weight * o[d.nx + d.nc + j];
                }
                for a in 0..nz {
                    let mut dl = 0.0;
                    for (j, cost) in spec.integral_costs.iter().enumerate() {
                        dl += cost.weight * jo[(d.nx + d.nc + j) * nz + a];
                    }
                    grad[self.point_col(k, a)] +=
                        q * (duration * dl + self.duration_derivative(a, first_time) * weighted_l);
                }
            }
            let nze = d.nz_end();
            for a in 0..nze {
                let mut g = 0.0;
                for (m, cost) in spec.endpoint_costs.iter().enumerate() {
                    g += cost.weight * c.je[m * nze + a];
                }
                grad[self.end_col(a)] += g;
            }
        })
        .is_some()
    }

    pub(crate) fn constraint_values(&self, x: &[f64], g: &mut [f64]) -> bool {
        let d = self.dims;
        let (t0, tf) = self.times(x);
        let duration = tf - t0;
        let no = d.no_point();
        let stride = self.grid.stride;
        self.with_cache(x, false, |c| {
            for (r, row) in self.rows.iter().enumerate() {
                g[r] = match *row {
                    Row::Defect {
                        interval,
                        part,
                        state,
                    } => {
                        let k0 = interval * stride;
                        let h = duration * self.grid.interval_fraction[interval];
                        part.stencil()
                            .iter()
                            .map(|&(off, a, b)| {
                                let k = k0 + off;
                                a * x[self.state_index(k, state)] - h * b * c.o[k * no + state]
                            })
                            .sum()
                    }
                    Row::Tie { interval, control } => {
                        let k0 = interval * stride;
                        x[self.control_index(k0 + 1, control)]
                            - 0.5
                                * (x[self.control_index(k0, control)]
                                    + x[self.control_index(k0 + 2, control)])
                    }
                    Row::Path { point, index } => c.o[point * no + d.nx + index],
                    Row::Endpoint { index } => c.e[d.nm + index],
                };
            }
        })
        .is_some()
    }

    /// The dependence of the dynamics on the local variables, united over probe points
    /// spread inside the bounds at the first, middle and last grid points (see
    /// [`mark_dependence`]). Defect rows then carry only the columns their dynamics
    /// touch: for the implicit multibody form `f = (q̇, q̈)` three or four per point
    /// instead of every local variable, which keeps the KKT matrix sparse.
    fn probe_dynamics_pattern(&self) -> Vec<bool> {
        let d = self.dims;
        let nz = d.nz_point();
        let spec = self.ocp.spec();
        let mut bounds: Vec<crate::Bounds> = Vec::with_capacity(nz);
        bounds.extend(spec.states.iter().map(|s| s.bounds));
        bounds.extend(spec.controls.iter().map(|c| c.bounds));
        bounds.extend(spec.parameters.iter().map(|p| p.bounds));
        if d.t0_free {
            bounds.push(spec.initial_time);
        }
        if d.tf_free {
            bounds.push(spec.final_time);
        }
        let mut nzd = vec![false; d.nx * nz];
        let npts = self.grid.len();
        if nz == 0 || d.nx == 0 {
            return nzd;
        }
        let mut out = vec![false; d.no_point() * nz];
        for (k, t) in [(0, 0.5), (npts / 2, 0.29), (npts - 1, 0.71)] {
            let z: Vec<f64> = bounds
                .iter()
                .enumerate()
                .map(|(a, b)| {
                    // Different inputs at different fractions of their range.
                    let t = (t + 0.137 * a as f64).fract();
                    match (b.lower.is_finite(), b.upper.is_finite()) {
                        (true, true) => b.lower + (b.upper - b.lower) * t,
                        (true, false) => b.lower + t,
                        (false, true) => b.upper - t,
                        (false, false) => 2.0 * t - 1.0,
                    }
                })
                .collect();
            let mut point = self.point_fn(k);
            point.parts = Parts::only(0);
            mark_dependence(&point, &z, &mut out);
        }
        nzd.copy_from_slice(&out[..d.nx * nz]);
        nzd
    }

    /// Emits every Jacobian contribution in a fixed order (values from `c`).
    fn emit_jacobian<K: Sink>(&self, c: &Cache, sink: &mut K) {
        let d = self.dims;
        let (t0, tf) = if c.x.is_empty() {
            (d.t0, d.tf)
        } else {
            self.times(&c.x)
        };
        let duration = tf - t0;
        let (nz, no) = (d.nz_point(), d.no_point());
        let first_time = d.nx + d.nu + d.np;
        let stride = self.grid.stride;
        for (r, row) in self.rows.iter().enumerate() {
            match *row {
                Row::Defect {
                    interval,
                    part,
                    state,
                } => {
                    let k0 = interval * stride;
                    let hf = self.grid.interval_fraction[interval];
                    for &(off, a_coef, b) in part.stencil() {
                        let k = k0 + off;
                        if b == 0.0 {
                            sink.put(r, self.state_index(k, state), a_coef);
                            continue;
                        }
                        let f = c.o[k * no + state];
                        let jrow = &c.jo[(k * no + state) * nz..(k * no + state + 1) * nz];
                        let depends = &self.dynamics_pattern[state * nz..(state + 1) * nz];
                        for (a, &jv) in jrow.iter().enumerate() {
                            let structurally_zero =
                                !depends[a] && self.duration_derivative(a, first_time) == 0.0;
                            let probed_zero = a < first_time && !self.jac_entry(state, a);
                            if a != state && (structurally_zero || probed_zero) {
                                debug_assert!(
                                    !structurally_zero || jv == 0.0,
                                    "dynamics of state {state} depend on local variable {a} \
                                     outside the probed pattern"
                                );
                                continue;
                            }
                            let mut v = -duration * hf * b * jv
                                - hf * b * f * self.duration_derivative(a, first_time);
                            if a == state {
                                v += a_coef;
                            }
                            sink.put(r, self.point_col(k, a), v);
                        }
                    }
                }
                Row::Tie { interval, control } => {
                    let k0 = interval * stride;
                    sink.put(r, self.control_index(k0 + 1, control), 1.0);
                    sink.put(r, self.control_index(k0, control), -0.5);
                    sink.put(r, self.control_index(k0 + 2, control), -0.5);
                }
                Row::Path { point, index } => {
                    let jrow = &c.jo[(point * no + d.nx + index) * nz..][..nz];
                    for (a, &jv) in jrow.iter().enumerate() {
                        if !self.jac_entry(d.nx + index, a) {
                            continue;
                        }
                        sink.put(r, self.point_col(point, a), jv);
                    }
                }
                Row::Endpoint { index } => {
                    let nze = d.nz_end();
                    let jrow = &c.je[(d.nm + index) * nze..][..nze];
                    for (a, &jv) in jrow.iter().enumerate() {
                        sink.put(r, self.end_col(a), jv);
                    }
                }
            }
        }
    }

    pub(crate) fn jacobian_into(&self, x: &[f64], vals: &mut [f64]) -> bool {
        self.with_cache(x, true, |c| {
            let mut w = ValueWriter::new(vals, &self.jac);
            self.emit_jacobian(c, &mut w);
            debug_assert_eq!(w.written(), self.jac.recipe.len());
        })
        .is_some()
    }

    /// Emits every Hessian contribution; with `eval == None` only the structure.
    fn emit_hessian<K: Sink>(&self, eval: Option<(&[f64], f64, &[f64])>, sink: &mut K) {
        let d = self.dims;
        let spec = self.ocp.spec();
        let (nz, no) = (d.nz_point(), d.no_point());
        let npts = self.grid.len();
        // Weights of every point's outputs: alpha (plain) and beta (times the duration).
        let mut alpha = vec![0.0; npts * no];
        let mut beta = vec![0.0; npts * no];
        let mut end_w = vec![0.0; d.no_end()];
        if let Some((_, sigma, lambda)) = eval {
            let stride = self.grid.stride;
            for (r, row) in self.rows.iter().enumerate() {
                let l = lambda[r];
                match *row {
                    Row::Defect {
                        interval,
                        part,
                        state,
                    } => {
                        let hf = self.grid.interval_fraction[interval];
                        for &(off, _, b) in part.stencil() {
                            let k = interval * stride + off;
                            beta[k * no + state] -= l * hf * b;
                        }
                    }
                    Row::Tie { .. } => {}
                    Row::Path { point, index } => alpha[point * no + d.nx + index] += l,
                    Row::Endpoint { index } => end_w[d.nm + index] += l,
                }
            }
            for k in 0..npts {
                let q = sigma * self.grid.quadrature[k];
                for (j, cost) in spec.integral_costs.iter().enumerate() {
                    beta[k * no + d.nx + d.nc + j] += q * cost.weight;
                }
            }
            for (m, cost) in spec.endpoint_costs.iter().enumerate() {
                end_w[m] += sigma * cost.weight;
            }
        }
        // Every point's local Hessian (zero where its weights vanish or for the structure).
        let mut hs = vec![0.0; npts * nz * nz];
        let tape_mode = self.settings.derivatives == Derivatives::Tape;
        let plans = match eval {
            Some((x, _, _)) if nz > 0 && !tape_mode => {
                Some(self.plans.get_or_init(|| self.make_plans(x)))
            }
            _ => None,
        };
        let directions = match eval {
            Some((x, _, _)) if nz > 0 && tape_mode => Some(
                self.tape_directions
                    .get_or_init(|| self.make_tape_directions(x)),
            ),
            _ => None,
        };
        let local = |k: usize, h: &mut [f64]| {
            let (al, be) = (&alpha[k * no..(k + 1) * no], &beta[k * no..(k + 1) * no]);
            if let (Some((x, _, _)), Some(dirs)) = (eval, directions) {
                if al.iter().chain(be).all(|&w| w == 0.0) {
                    return;
                }
                let mut z = vec![0.0; nz];
                self.gather_point(x, k, &mut z);
                let lag = PointLagrangian {
                    point: self.point_fn(k),
                    alpha: al,
                    beta: be,
                };
                tape::add_hessian(&lag, &z, dirs, h);
            }
            if let (Some((x, _, _)), Some(plans)) = (eval, plans) {
                let mut z = vec![0.0; nz];
                self.gather_point(x, k, &mut z);
                for (g, plan) in plans.iter().enumerate() {
                    let range = self.group_range(g);
                    if al[range.clone()]
                        .iter()
                        .chain(&be[range])
                        .all(|&w| w == 0.0)
                    {
                        continue;
                    }
                    let mut point = self.point_fn(k);
                    point.parts = Parts::only(g);
                    let lag = PointLagrangian {
                        point,
                        alpha: al,
                        beta: be,
                    };
                    plan.add_hessian(&lag, &z, h);
                }
            }
        };
        if nz > 0 && eval.is_some() {
            if self.parallel_now.load(Ordering::Relaxed) && npts > PARALLEL_CHUNK {
                hs.par_chunks_mut(nz * nz)
                    .enumerate()
                    .with_min_len(PARALLEL_CHUNK)
                    .for_each(|(k, h)| local(k, h));
            } else {
                hs.chunks_mut(nz * nz)
                    .enumerate()
                    .for_each(|(k, h)| local(k, h));
            }
        }
        for k in 0..npts {
            let h = &hs[k * nz * nz..(k + 1) * nz * nz];
            for a in 0..nz {
                let ca = self.point_col(k, a);
                for b in 0..=a {
                    if !self.hes_entry(a, b) {
                        continue;
                    }
                    let cb = self.point_col(k, b);
                    sink.put(ca.max(cb), ca.min(cb), h[a * nz + b]);
                }
            }
        }
        let nze = d.nz_end();
        let mut ze = vec![0.0; nze];
        let mut he = vec![0.0; nze * nze];
        match eval {
            Some((x, _, _)) if end_w.iter().any(|&w| w != 0.0) => {
                self.gather_end(x, &mut ze);
                let lag = EndLagrangian {
                    end: self.end_fn(),
                    weights: &end_w,
                };
                hessian(&lag, &ze, &mut he);
            }
            _ => {}
        }
        if d.no_end() > 0 {
            for a in 0..nze {
                let ca = self.end_col(a);
                for b in 0..=a {
                    let cb = self.end_col(b);
                    sink.put(ca.max(cb), ca.min(cb), he[a * nze + b]);
                }
            }
        }
    }

    pub(crate) fn hessian_into(
        &self,
        x: &[f64],
        obj_factor: f64,
        lambda: &[f64],
        vals: &mut [f64],
    ) -> bool {
        let start = Instant::now();
        let mut w = ValueWriter::new(vals, &self.hes);
        self.emit_hessian(Some((x, obj_factor, lambda)), &mut w);
        debug_assert_eq!(w.written(), self.hes.recipe.len());
        self.timer.add(start);
        vals.iter().all(|v| v.is_finite())
    }

    pub(crate) fn jacobian_pattern(&self) -> (&[usize], &[usize]) {
        (&self.jac.rows, &self.jac.cols)
    }

    pub(crate) fn hessian_pattern(&self) -> (&[usize], &[usize]) {
        (&self.hes.rows, &self.hes.cols)
    }

    /// Variable bounds of the NLP.
    pub(crate) fn variable_bounds_into(&self, lower: &mut [f64], upper: &mut [f64]) {
        let spec = self.ocp.spec();
        let last = self.grid.len() - 1;
        for k in 0..self.grid.len() {
            for (s, st) in spec.states.iter().enumerate() {
                let mut b = st.bounds;
                if k == 0 {
                    b = b.intersect(&st.initial);
                }
                if k == last {
                    b = b.intersect(&st.r#final);
                }
                let i = self.state_index(k, s);
                lower[i] = b.lower;
                upper[i] = b.upper;
            }
            for (c, ct) in spec.controls.iter().enumerate() {
                let mut b = ct.bounds;
                if k == 0 {
                    b = b.intersect(&ct.initial);
                }
                if k == last {
                    b = b.intersect(&ct.r#final);
                }
                let i = self.control_index(k, c);
                lower[i] = b.lower;
                upper[i] = b.upper;
            }
        }
        let po = self.parameter_offset();
        for (j, p) in spec.parameters.iter().enumerate() {
            lower[po + j] = p.bounds.lower;
            upper[po + j] = p.bounds.upper;
        }
        let mut i = self.time_offset();
        if self.dims.t0_free {
            lower[i] = spec.initial_time.lower;
            upper[i] = spec.initial_time.upper;
            i += 1;
        }
        if self.dims.tf_free {
            lower[i] = spec.final_time.lower;
            upper[i] = spec.final_time.upper;
        }
    }

    /// Constraint bounds of the NLP.
    pub(crate) fn constraint_bounds_into(&self, lower: &mut [f64], upper: &mut [f64]) {
        let spec = self.ocp.spec();
        for (r, row) in self.rows.iter().enumerate() {
            let b = match *row {
                Row::Defect { .. } | Row::Tie { .. } => crate::Bounds::fixed(0.0),
                Row::Path { index, .. } => spec.path_constraints[index].bounds,
                Row::Endpoint { index } => spec.endpoint_constraints[index].bounds,
            };
            lower[r] = b.lower;
            upper[r] = b.upper;
        }
    }

    /// The NLP point of a guess: interpolated linearly in normalised time onto the grid.
    pub fn initial_point(&self, guess: &Trajectory) -> Result<Vec<f64>, OcpError> {
        let d = self.dims;
        if guess.is_empty() {
            return Err(OcpError::InvalidGuess("the guess has no time rows".into()));
        }
        if guess.states.len() != guess.len() || guess.controls.len() != guess.len() {
            return Err(OcpError::InvalidGuess(format!(
                "{} times but {} state rows and {} control rows",
                guess.len(),
                guess.states.len(),
                guess.controls.len()
            )));
        }
        for (i, (s, c)) in guess.states.iter().zip(&guess.controls).enumerate() {
            if s.len() != d.nx || c.len() != d.nu {
                return Err(OcpError::InvalidGuess(format!(
                    "row {i} has {} states and {} controls; the problem has {} and {}",
                    s.len(),
                    c.len(),
                    d.nx,
                    d.nu
                )));
            }
        }
        if guess.parameters.len() != d.np {
            return Err(OcpError::InvalidGuess(format!(
                "{} parameters given; the problem has {}",
                guess.parameters.len(),
                d.np
            )));
        }
        if guess
            .times
            .windows(2)
            .any(|w| w[1].is_nan() || w[0].is_nan() || w[1] < w[0])
        {
            return Err(OcpError::InvalidGuess(
                "guess times must be finite and non-decreasing".into(),
            ));
        }
        let spec = self.ocp.spec();
        let mut x = vec![0.0; self.num_variables()];
        let mut xs = vec![0.0; d.nx];
        let mut us = vec![0.0; d.nu];
        for k in 0..self.grid.len() {
            guess.interpolate_rows(&guess.states, self.grid.tau[k], &mut xs);
            guess.interpolate_rows(&guess.controls, self.grid.tau[k], &mut us);
            for s in 0..d.nx {
                x[self.state_index(k, s)] = xs[s];
            }
            for c in 0..d.nu {
                x[self.control_index(k, c)] = us[c];
            }
        }
        let po = self.parameter_offset();
        x[po..po + d.np].copy_from_slice(&guess.parameters);
        let mut i = self.time_offset();
        if d.t0_free {
            x[i] = spec.initial_time.clamp(guess.times[0]);
            i += 1;
        }
        if d.tf_free {
            x[i] = spec.final_time.clamp(*guess.times.last().unwrap_or(&d.tf));
        }
        Ok(x)
    }
}
