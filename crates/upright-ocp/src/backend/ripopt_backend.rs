//! The default backend: the pure-Rust interior-point solver `ripopt`.

use super::ripopt_kkt::Dumper;
use super::Progress;
use crate::nlp::{BackendStop, Iteration, Multipliers, Nlp, NlpOutcome, NlpStart};
use crate::settings::{HessianMode, SolverSettings};
use std::os::raw::{c_double, c_int, c_void};
use std::time::Instant;

struct Adapter<'a> {
    nlp: &'a dyn Nlp,
    start: &'a NlpStart,
}

impl ripopt::NlpProblem for Adapter<'_> {
    fn num_variables(&self) -> usize {
        self.nlp.num_variables()
    }
    fn num_constraints(&self) -> usize {
        self.nlp.num_constraints()
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64]) {
        self.nlp.variable_bounds(x_l, x_u)
    }
    fn constraint_bounds(&self, g_l: &mut [f64], g_u: &mut [f64]) {
        self.nlp.constraint_bounds(g_l, g_u)
    }
    fn initial_point(&self, x0: &mut [f64]) {
        x0.copy_from_slice(&self.start.x)
    }
    fn initial_multipliers(&self, lam_g: &mut [f64], z_l: &mut [f64], z_u: &mut [f64]) -> bool {
        match &self.start.multipliers {
            Some(m)
                if m.constraints.len() == lam_g.len()
                    && m.lower_bounds.len() == z_l.len()
                    && m.upper_bounds.len() == z_u.len() =>
            {
                lam_g.copy_from_slice(&m.constraints);
                z_l.copy_from_slice(&m.lower_bounds);
                z_u.copy_from_slice(&m.upper_bounds);
                true
            }
            _ => false,
        }
    }
    fn objective(&self, x: &[f64], _new_x: bool, obj: &mut f64) -> bool {
        match self.nlp.objective(x) {
            Some(v) => {
                *obj = v;
                true
            }
            None => false,
        }
    }
    fn gradient(&self, x: &[f64], _new_x: bool, grad: &mut [f64]) -> bool {
        self.nlp.gradient(x, grad)
    }
    fn constraints(&self, x: &[f64], _new_x: bool, g: &mut [f64]) -> bool {
        self.nlp.constraints(x, g)
    }
    fn jacobian_structure(&self) -> (Vec<usize>, Vec<usize>) {
        let (r, c) = self.nlp.jacobian_structure();
        (r.to_vec(), c.to_vec())
    }
    fn jacobian_values(&self, x: &[f64], _new_x: bool, vals: &mut [f64]) -> bool {
        self.nlp.jacobian_values(x, vals)
    }
    fn hessian_structure(&self) -> (Vec<usize>, Vec<usize>) {
        let (r, c) = self.nlp.hessian_structure();
        (r.to_vec(), c.to_vec())
    }
    fn hessian_values(
        &self,
        x: &[f64],
        _new_x: bool,
        obj_factor: f64,
        lambda: &[f64],
        vals: &mut [f64],
    ) -> bool {
        self.nlp.hessian_values(x, obj_factor, lambda, vals)
    }
}

/// Forwards ripopt's per-iteration C callback to the Rust closure behind `user_data`.
///
/// # Safety
/// `user_data` must point to a live `Progress` closure for the duration of the solve, which
/// [`solve`] guarantees by installing and clearing the callback around `ripopt::solve`.
unsafe extern "C" fn trampoline(
    alg_mod: c_int,
    iter: c_int,
    obj_value: c_double,
    inf_pr: c_double,
    inf_du: c_double,
    mu: c_double,
    _d_norm: c_double,
    _regularization_size: c_double,
    _alpha_du: c_double,
    _alpha_pr: c_double,
    _ls_trials: c_int,
    user_data: *mut c_void,
) -> c_int {
    // SAFETY: see the function's contract; the pointer is a `*mut Progress` set by `solve`.
    let progress = unsafe { &mut *(user_data as *mut Progress<'_>) };
    let it = Iteration {
        iteration: iter.max(0) as usize,
        objective: obj_value,
        primal_infeasibility: inf_pr,
        dual_infeasibility: inf_du,
        barrier: mu,
        restoration: alg_mod == 1,
    };
    c_int::from(progress(&it))
}

fn stop_of(s: ripopt::SolveStatus) -> BackendStop {
    use ripopt::SolveStatus as R;
    match s {
        R::Optimal => BackendStop::Optimal,
        R::Acceptable => BackendStop::Acceptable,
        // No progress possible from the current point: not a convergence proof. IPOPT's
        // Search_Direction_Becomes_Too_Small is classified the same way.
        R::Infeasible | R::LocalInfeasibility => BackendStop::Infeasible,
        R::MaxIterations => BackendStop::MaxIterations,
        R::MaxTimeExceeded => BackendStop::TimeLimit,
        R::EvaluationError => BackendStop::EvaluationError,
        R::UserRequestedStop => BackendStop::Stopped,
        R::StopAtTinyStep
        | R::NumericalError
        | R::DivergingIterates
        | R::RestorationFailed
        | R::InternalError => BackendStop::NumericalError,
    }
}

/// One ripopt solve, its iterations reported to `progress`.
fn run(
    adapter: &Adapter<'_>,
    options: &ripopt::SolverOptions,
    progress: Option<Progress<'_>>,
) -> ripopt::SolveResult {
    match progress {
        Some(mut p) => {
            let user: *mut Progress<'_> = &mut p;
            ripopt::intermediate::set_intermediate_callback(Some((
                trampoline,
                user as *mut c_void,
            )));
            let r = ripopt::solve(adapter, options);
            ripopt::intermediate::set_intermediate_callback(None);
            r
        }
        None => ripopt::solve(adapter, options),
    }
}

/// Solves with ripopt.
pub(super) fn solve(
    nlp: &dyn Nlp,
    start: &NlpStart,
    settings: &SolverSettings,
    progress: Option<Progress<'_>>,
) -> NlpOutcome {
    let options = ripopt::SolverOptions {
        tol: settings.tolerance,
        constr_viol_tol: settings.constraint_tolerance,
        max_iter: settings.max_iterations,
        max_wall_time: settings.max_wall_seconds,
        print_level: settings.print_level,
        hessian_approximation_lbfgs: settings.hessian == HessianMode::LimitedMemory,
        warm_start: start.multipliers.is_some(),
        least_squares_mult_init: settings.least_squares_multipliers,
        mu_strategy_adaptive: settings.adaptive_barrier,
        ..Default::default()
    };
    let adapter = Adapter { nlp, start };
    let begin = Instant::now();
    let mut dumper = settings
        .kkt_dump
        .as_ref()
        .map(|d| Dumper::new(nlp, d, &start.x, settings.constraint_tolerance));
    let result = match (progress, dumper.as_mut()) {
        (Some(p), Some(d)) => {
            let mut both = |it: &Iteration| {
                d.at(it.iteration);
                p(it)
            };
            run(&adapter, &options, Some(&mut both))
        }
        (p, _) => run(&adapter, &options, p),
    };
    let wall_seconds = begin.elapsed().as_secs_f64();
    if let Some(d) = dumper {
        d.report();
    }
    NlpOutcome {
        objective: result.objective,
        multipliers: Multipliers {
            constraints: result.constraint_multipliers,
            lower_bounds: result.bound_multipliers_lower,
            upper_bounds: result.bound_multipliers_upper,
        },
        x: result.x,
        stop: stop_of(result.status),
        backend_status: format!("{:?}", result.status),
        iterations: result.iterations,
        wall_seconds,
    }
}
