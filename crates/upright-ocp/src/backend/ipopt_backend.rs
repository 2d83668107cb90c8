//! The optional backend: IPOPT through its C interface (`IpStdCInterface.h`).
//!
//! Compiled only with the cargo feature `ipopt`; links the system library `libipopt`
//! (Debian: `coinor-libipopt-dev`). The declarations below are our own, written from the
//! facts of the C interface, which has been stable from IPOPT 3.11 to 3.14.
//!
//! Semantics follow the ripopt backend: the same bounds, start, warm start, Hessian mode,
//! tolerances, limits and progress callback. Two details of the C interface shape the code:
//!
//! * The wall-time limit is enforced by this module in the intermediate callback (IPOPT 3.11,
//!   Debian's version, has no `max_wall_time`; its `max_cpu_time` is set too, as a backstop).
//! * The sequential MUMPS shipped with IPOPT is not safe to run from two threads at once, so
//!   solves through this backend are serialised by a process-wide lock.

use super::Progress;
use crate::error::OcpError;
use crate::nlp::{BackendStop, Iteration, Multipliers, Nlp, NlpOutcome, NlpStart};
use crate::settings::{HessianMode, SolverSettings};
use std::cell::Cell;
use std::ffi::{c_char, c_double, c_int, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Mutex, MutexGuard, PoisonError};
use std::time::Instant;

/// IPOPT's `Index` (and `Int`): a C `int`.
type Index = c_int;
/// IPOPT's `Number`: a C `double`.
type Number = c_double;
/// IPOPT's `Bool` as returned by our callbacks: a C `int` (`TRUE` = 1, `FALSE` = 0).
type Bool = c_int;

/// IPOPT's `TRUE`.
const TRUE: Bool = 1;
/// IPOPT's `FALSE`.
const FALSE: Bool = 0;

/// IPOPT's default `nlp_lower_bound_inf` / `nlp_upper_bound_inf` magnitude: bounds at or
/// beyond it are treated as absent.
const BOUND_INF: f64 = 1e19;

/// The opaque `struct IpoptProblemInfo`, only ever handled by pointer.
#[repr(C)]
struct IpoptProblemInfo {
    _opaque: [u8; 0],
}

/// IPOPT's `IpoptProblem` handle.
type IpoptProblem = *mut IpoptProblemInfo;

/// `Eval_F_CB`: objective value.
type EvalF = unsafe extern "C" fn(Index, *mut Number, Bool, *mut Number, *mut c_void) -> Bool;
/// `Eval_Grad_F_CB`: objective gradient.
type EvalGradF = unsafe extern "C" fn(Index, *mut Number, Bool, *mut Number, *mut c_void) -> Bool;
/// `Eval_G_CB`: constraint values.
type EvalG =
    unsafe extern "C" fn(Index, *mut Number, Bool, Index, *mut Number, *mut c_void) -> Bool;
/// `Eval_Jac_G_CB`: Jacobian structure (when `values` is null) or values.
type EvalJacG = unsafe extern "C" fn(
    Index,
    *mut Number,
    Bool,
    Index,
    Index,
    *mut Index,
    *mut Index,
    *mut Number,
    *mut c_void,
) -> Bool;
/// `Eval_H_CB`: Hessian-of-the-Lagrangian structure (when `values` is null) or values.
type EvalH = unsafe extern "C" fn(
    Index,
    *mut Number,
    Bool,
    Number,
    Index,
    *mut Number,
    Bool,
    Index,
    *mut Index,
    *mut Index,
    *mut Number,
    *mut c_void,
) -> Bool;
/// `Intermediate_CB`: called once per iteration; returning `FALSE` stops the solve.
type IntermediateCb = unsafe extern "C" fn(
    Index,
    Index,
    Number,
    Number,
    Number,
    Number,
    Number,
    Number,
    Number,
    Number,
    Index,
    *mut c_void,
) -> Bool;

#[link(name = "ipopt")]
unsafe extern "C" {
    /// Creates a problem; copies the bound arrays. Returns null on invalid input.
    fn CreateIpoptProblem(
        n: Index,
        x_l: *mut Number,
        x_u: *mut Number,
        m: Index,
        g_l: *mut Number,
        g_u: *mut Number,
        nele_jac: Index,
        nele_hess: Index,
        index_style: Index,
        eval_f: EvalF,
        eval_g: EvalG,
        eval_grad_f: EvalGradF,
        eval_jac_g: EvalJacG,
        eval_h: EvalH,
    ) -> IpoptProblem;
    /// Frees a problem made by `CreateIpoptProblem`.
    fn FreeIpoptProblem(problem: IpoptProblem);
    /// Sets a string option; returns false when the option or value is not accepted.
    fn AddIpoptStrOption(problem: IpoptProblem, keyword: *mut c_char, val: *mut c_char) -> Bool;
    /// Sets a numeric option; returns false when the option or value is not accepted.
    fn AddIpoptNumOption(problem: IpoptProblem, keyword: *mut c_char, val: Number) -> Bool;
    /// Sets an integer option; returns false when the option or value is not accepted.
    fn AddIpoptIntOption(problem: IpoptProblem, keyword: *mut c_char, val: Index) -> Bool;
    /// Installs the per-iteration callback.
    fn SetIntermediateCallback(problem: IpoptProblem, cb: IntermediateCb) -> Bool;
    /// Solves; `x` is the start on entry and the result on exit, the multiplier arrays are
    /// the warm start on entry (with `warm_start_init_point`) and the result on exit.
    /// Returns an `enum ApplicationReturnStatus`, read as its underlying `int`.
    fn IpoptSolve(
        problem: IpoptProblem,
        x: *mut Number,
        g: *mut Number,
        obj_val: *mut Number,
        mult_g: *mut Number,
        mult_x_l: *mut Number,
        mult_x_u: *mut Number,
        user_data: *mut c_void,
    ) -> c_int;
}

/// Serialises IPOPT solves within the process (sequential MUMPS is not thread-safe).
static IPOPT_LOCK: Mutex<()> = Mutex::new(());

thread_local! {
    /// True while this thread holds [`IPOPT_LOCK`], so that a solve started from inside a
    /// callback of another (a bilevel lower level, say) runs instead of deadlocking.
    static HOLDS_IPOPT_LOCK: Cell<bool> = const { Cell::new(false) };
}

/// Holds [`IPOPT_LOCK`] for one solve, unless an outer solve on this thread already does.
struct Serial {
    /// The guard, when this solve took the lock.
    guard: Option<MutexGuard<'static, ()>>,
}

impl Serial {
    /// Waits for the lock (a poisoned lock is still usable: it guards no data).
    fn acquire() -> Self {
        if HOLDS_IPOPT_LOCK.with(Cell::get) {
            return Self { guard: None };
        }
        let guard = IPOPT_LOCK.lock().unwrap_or_else(PoisonError::into_inner);
        HOLDS_IPOPT_LOCK.with(|h| h.set(true));
        Self { guard: Some(guard) }
    }
}

impl Drop for Serial {
    fn drop(&mut self) {
        if self.guard.take().is_some() {
            HOLDS_IPOPT_LOCK.with(|h| h.set(false));
        }
    }
}

/// Reads a `Bool` returned by IPOPT. Only the low byte is looked at, which is right both for
/// the `int` of IPOPT up to 3.13 and for the C `bool` that later versions return.
fn truthy(b: Bool) -> bool {
    b & 0xff != 0
}

/// What the callbacks see through IPOPT's `user_data` pointer.
struct Context<'a, 'p> {
    /// The problem.
    nlp: &'a dyn Nlp,
    /// The caller's per-iteration closure, if any.
    progress: Option<Progress<'p>>,
    /// Last iteration number reported by IPOPT.
    iterations: usize,
    /// When the solve began, for the wall-time limit.
    begin: Instant,
    /// The wall-time limit, seconds.
    max_wall_seconds: f64,
    /// Set when this module stopped the solve for the wall-time limit.
    timed_out: bool,
}

/// A slice of `len` numbers at `p`, or `None` when `p` is null but `len` is not zero.
///
/// # Safety
/// When `len > 0` and `p` is not null, `p` must point to `len` initialised numbers that stay
/// valid and unaliased by writes for `'a`.
unsafe fn numbers<'a>(p: *const Number, len: usize) -> Option<&'a [f64]> {
    if len == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-null and, by the caller's contract, valid for `len` reads.
        Some(unsafe { std::slice::from_raw_parts(p, len) })
    }
}

/// A mutable slice of `len` numbers at `p`, or `None` when `p` is null but `len` is not zero.
///
/// # Safety
/// When `len > 0` and `p` is not null, `p` must point to `len` numbers that nothing else
/// reads or writes for `'a`.
unsafe fn numbers_mut<'a, T>(p: *mut T, len: usize) -> Option<&'a mut [T]> {
    if len == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-null and, by the caller's contract, valid and exclusive for `len`.
        Some(unsafe { std::slice::from_raw_parts_mut(p, len) })
    }
}

/// The context behind `user_data`, shared.
///
/// # Safety
/// `user_data` must be the `*mut Context` that [`solve`] passes to `IpoptSolve`, and no
/// `&mut Context` may be live (IPOPT calls back one function at a time, on the calling thread).
unsafe fn context<'c>(user_data: *mut c_void) -> Option<&'c Context<'c, 'c>> {
    // SAFETY: by the caller's contract the pointer is null or a live, unaliased `Context`.
    unsafe { user_data.cast_const().cast::<Context<'c, 'c>>().as_ref() }
}

/// Runs a callback body, turning a panic into `FALSE` so that no unwinding reaches C.
fn guarded(body: impl FnOnce() -> Option<bool>) -> Bool {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Some(true)) => TRUE,
        _ => FALSE,
    }
}

/// `Eval_F_CB`.
///
/// # Safety
/// Called by IPOPT with `x` of length `n`, a writable `obj_value` and our `user_data`.
unsafe extern "C" fn eval_f(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    obj_value: *mut Number,
    user_data: *mut c_void,
) -> Bool {
    guarded(|| {
        // SAFETY: `user_data` is the context `solve` passed to `IpoptSolve`.
        let ctx = unsafe { context(user_data) }?;
        let n = usize::try_from(n).ok()?;
        // SAFETY: IPOPT passes `x` with `n` entries, read-only during the call.
        let x = unsafe { numbers(x, n) }?;
        let v = ctx.nlp.objective(x)?;
        // SAFETY: IPOPT passes a writable `obj_value`; `as_mut` checks null.
        let out = unsafe { obj_value.as_mut() }?;
        *out = v;
        Some(true)
    })
}

/// `Eval_Grad_F_CB`.
///
/// # Safety
/// Called by IPOPT with `x` and `grad_f` of length `n` and our `user_data`.
unsafe extern "C" fn eval_grad_f(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    grad_f: *mut Number,
    user_data: *mut c_void,
) -> Bool {
    guarded(|| {
        // SAFETY: `user_data` is the context `solve` passed to `IpoptSolve`.
        let ctx = unsafe { context(user_data) }?;
        let n = usize::try_from(n).ok()?;
        // SAFETY: IPOPT passes `x` with `n` entries, read-only during the call.
        let x = unsafe { numbers(x, n) }?;
        // SAFETY: IPOPT passes `grad_f` with `n` writable entries, distinct from `x`.
        let grad = unsafe { numbers_mut(grad_f, n) }?;
        Some(ctx.nlp.gradient(x, grad))
    })
}

/// `Eval_G_CB`.
///
/// # Safety
/// Called by IPOPT with `x` of length `n`, `g` of length `m` and our `user_data`.
unsafe extern "C" fn eval_g(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    m: Index,
    g: *mut Number,
    user_data: *mut c_void,
) -> Bool {
    guarded(|| {
        // SAFETY: `user_data` is the context `solve` passed to `IpoptSolve`.
        let ctx = unsafe { context(user_data) }?;
        let (n, m) = (usize::try_from(n).ok()?, usize::try_from(m).ok()?);
        // SAFETY: IPOPT passes `x` with `n` entries, read-only during the call.
        let x = unsafe { numbers(x, n) }?;
        // SAFETY: IPOPT passes `g` with `m` writable entries, distinct from `x`.
        let g = unsafe { numbers_mut(g, m) }?;
        Some(ctx.nlp.constraints(x, g))
    })
}

/// Copies a 0-based triplet pattern into IPOPT's index arrays.
fn write_pattern(
    rows: &[usize],
    cols: &[usize],
    i_row: &mut [Index],
    j_col: &mut [Index],
) -> Option<bool> {
    if rows.len() != i_row.len() || cols.len() != j_col.len() {
        return Some(false);
    }
    for (dst, &src) in i_row.iter_mut().zip(rows).chain(j_col.iter_mut().zip(cols)) {
        *dst = Index::try_from(src).ok()?;
    }
    Some(true)
}

/// `Eval_Jac_G_CB`: the structure when `values` is null, else the values.
///
/// # Safety
/// Called by IPOPT with either `i_row`/`j_col` (structure) or `x` and `values` (values) of the
/// announced lengths, and our `user_data`.
unsafe extern "C" fn eval_jac_g(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    _m: Index,
    nele_jac: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    user_data: *mut c_void,
) -> Bool {
    guarded(|| {
        // SAFETY: `user_data` is the context `solve` passed to `IpoptSolve`.
        let ctx = unsafe { context(user_data) }?;
        let nele = usize::try_from(nele_jac).ok()?;
        if values.is_null() {
            let (rows, cols) = ctx.nlp.jacobian_structure();
            // SAFETY: in structure mode IPOPT passes two distinct writable arrays of `nele`.
            let (ir, jc) = unsafe { (numbers_mut(i_row, nele)?, numbers_mut(j_col, nele)?) };
            write_pattern(rows, cols, ir, jc)
        } else {
            let n = usize::try_from(n).ok()?;
            // SAFETY: in value mode IPOPT passes `x` with `n` entries, read-only.
            let x = unsafe { numbers(x, n) }?;
            // SAFETY: and `values` with `nele` writable entries, distinct from `x`.
            let vals = unsafe { numbers_mut(values, nele) }?;
            if vals.len() != ctx.nlp.jacobian_structure().0.len() {
                return Some(false);
            }
            Some(ctx.nlp.jacobian_values(x, vals))
        }
    })
}

/// `Eval_H_CB`: the lower-triangle structure when `values` is null, else the values.
///
/// # Safety
/// Called by IPOPT with either `i_row`/`j_col` (structure) or `x`, `lambda` and `values`
/// (values) of the announced lengths, and our `user_data`.
unsafe extern "C" fn eval_h(
    n: Index,
    x: *mut Number,
    _new_x: Bool,
    obj_factor: Number,
    m: Index,
    lambda: *mut Number,
    _new_lambda: Bool,
    nele_hess: Index,
    i_row: *mut Index,
    j_col: *mut Index,
    values: *mut Number,
    user_data: *mut c_void,
) -> Bool {
    guarded(|| {
        // SAFETY: `user_data` is the context `solve` passed to `IpoptSolve`.
        let ctx = unsafe { context(user_data) }?;
        let nele = usize::try_from(nele_hess).ok()?;
        if values.is_null() {
            let (rows, cols) = ctx.nlp.hessian_structure();
            // SAFETY: in structure mode IPOPT passes two distinct writable arrays of `nele`.
            let (ir, jc) = unsafe { (numbers_mut(i_row, nele)?, numbers_mut(j_col, nele)?) };
            write_pattern(rows, cols, ir, jc)
        } else {
            let (n, m) = (usize::try_from(n).ok()?, usize::try_from(m).ok()?);
            // SAFETY: in value mode IPOPT passes `x` (`n`) and `lambda` (`m`), read-only.
            let (x, lambda) = unsafe { (numbers(x, n)?, numbers(lambda, m)?) };
            // SAFETY: and `values` with `nele` writable entries, distinct from both.
            let vals = unsafe { numbers_mut(values, nele) }?;
            if vals.len() != ctx.nlp.hessian_structure().0.len() {
                return Some(false);
            }
            Some(ctx.nlp.hessian_values(x, obj_factor, lambda, vals))
        }
    })
}

/// `Intermediate_CB`: counts iterations, enforces the wall-time limit and forwards the
/// iteration to the caller's closure; `FALSE` asks IPOPT to stop.
///
/// # Safety
/// Called by IPOPT with our `user_data`, with no other callback running.
unsafe extern "C" fn intermediate(
    alg_mod: Index,
    iter_count: Index,
    obj_value: Number,
    inf_pr: Number,
    inf_du: Number,
    mu: Number,
    _d_norm: Number,
    _regularization_size: Number,
    _alpha_du: Number,
    _alpha_pr: Number,
    _ls_trials: Index,
    user_data: *mut c_void,
) -> Bool {
    guarded(|| {
        // SAFETY: `user_data` is the `*mut Context` that `solve` passed to `IpoptSolve`; IPOPT
        // runs one callback at a time, so this is the only reference to it during the call.
        let ctx = unsafe { user_data.cast::<Context<'_, '_>>().as_mut() }?;
        let iteration = usize::try_from(iter_count).unwrap_or(0);
        ctx.iterations = ctx.iterations.max(iteration);
        if ctx.begin.elapsed().as_secs_f64() > ctx.max_wall_seconds {
            ctx.timed_out = true;
            return Some(false);
        }
        let it = Iteration {
            iteration,
            objective: obj_value,
            primal_infeasibility: inf_pr,
            dual_infeasibility: inf_du,
            barrier: mu,
            restoration: alg_mod == 1,
        };
        Some(match ctx.progress.as_mut() {
            Some(p) => p(&it),
            None => true,
        })
    })
}

/// IPOPT's name of an `ApplicationReturnStatus` value, and our stop class for it.
fn status_of(code: c_int) -> (&'static str, BackendStop) {
    use BackendStop as B;
    match code {
        0 => ("Solve_Succeeded", B::Optimal),
        1 => ("Solved_To_Acceptable_Level", B::Acceptable),
        2 => ("Infeasible_Problem_Detected", B::Infeasible),
        3 => ("Search_Direction_Becomes_Too_Small", B::NumericalError),
        4 => ("Diverging_Iterates", B::NumericalError),
        5 => ("User_Requested_Stop", B::Stopped),
        6 => ("Feasible_Point_Found", B::NumericalError),
        -1 => ("Maximum_Iterations_Exceeded", B::MaxIterations),
        -2 => ("Restoration_Failed", B::NumericalError),
        -3 => ("Error_In_Step_Computation", B::NumericalError),
        -4 => ("Maximum_CpuTime_Exceeded", B::TimeLimit),
        -5 => ("Maximum_WallTime_Exceeded", B::TimeLimit),
        -10 => ("Not_Enough_Degrees_Of_Freedom", B::NumericalError),
        -11 => ("Invalid_Problem_Definition", B::NumericalError),
        -12 => ("Invalid_Option", B::NumericalError),
        -13 => ("Invalid_Number_Detected", B::EvaluationError),
        -100 => ("Unrecoverable_Exception", B::NumericalError),
        -101 => ("NonIpopt_Exception_Thrown", B::NumericalError),
        -102 => ("Insufficient_Memory", B::NumericalError),
        -199 => ("Internal_Error", B::NumericalError),
        _ => ("Unknown_Return_Status", B::NumericalError),
    }
}

/// The error for a problem too large for IPOPT's 32-bit indices.
fn too_large(what: &'static str, count: usize) -> OcpError {
    OcpError::InvalidSetting {
        name: what,
        value: count.to_string(),
        accepted: "at most 2147483647 (IPOPT indexes with a C int); use the ripopt backend",
    }
}

/// A size as IPOPT's `Index`.
fn index(what: &'static str, count: usize) -> Result<Index, OcpError> {
    Index::try_from(count).map_err(|_| too_large(what, count))
}

/// Replaces infinite bounds by IPOPT's default "no bound" magnitude.
fn finite_bounds(v: &mut [f64]) {
    for b in v {
        *b = b.clamp(-BOUND_INF, BOUND_INF);
    }
}

/// One option for IPOPT, with its value.
enum OptValue {
    /// A string option.
    Str(&'static CStr),
    /// A numeric option.
    Num(f64),
    /// An integer option.
    Int(Index),
}

/// Owns an `IpoptProblem` and frees it on drop, whatever path the solve takes.
struct Problem(IpoptProblem);

impl Problem {
    /// Sets one option, naming it in the error when IPOPT refuses it.
    fn set(&self, name: &'static CStr, value: OptValue) -> Result<(), OcpError> {
        // IPOPT's C interface takes `char*` but only reads the strings (it copies them).
        let key = name.as_ptr().cast_mut();
        let (ok, text) = match value {
            // SAFETY: `self.0` is a live problem; both strings are NUL-terminated and static.
            OptValue::Str(v) => (
                unsafe { AddIpoptStrOption(self.0, key, v.as_ptr().cast_mut()) },
                v.to_string_lossy().into_owned(),
            ),
            // SAFETY: `self.0` is a live problem; `key` is NUL-terminated and static.
            OptValue::Num(v) => (unsafe { AddIpoptNumOption(self.0, key, v) }, v.to_string()),
            // SAFETY: `self.0` is a live problem; `key` is NUL-terminated and static.
            OptValue::Int(v) => (unsafe { AddIpoptIntOption(self.0, key, v) }, v.to_string()),
        };
        if truthy(ok) {
            Ok(())
        } else {
            Err(OcpError::InvalidSetting {
                name: option_name(name),
                value: text,
                accepted: "a value the installed IPOPT accepts for this option",
            })
        }
    }
}

impl Drop for Problem {
    fn drop(&mut self) {
        // SAFETY: `self.0` came non-null from `CreateIpoptProblem` and is freed only here.
        unsafe { FreeIpoptProblem(self.0) }
    }
}

/// The static name of an option, for error messages.
fn option_name(name: &'static CStr) -> &'static str {
    name.to_str().unwrap_or("ipopt option")
}

/// Solves with IPOPT.
pub(super) fn solve(
    nlp: &dyn Nlp,
    start: &NlpStart,
    settings: &SolverSettings,
    progress: Option<Progress<'_>>,
) -> Result<NlpOutcome, OcpError> {
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let (jac_rows, _) = nlp.jacobian_structure();
    let (hess_rows, _) = nlp.hessian_structure();
    let exact = settings.hessian == HessianMode::Exact;
    let n_c = index("number of variables", n)?;
    let m_c = index("number of constraints", m)?;
    let nele_jac = index("Jacobian non-zeros", jac_rows.len())?;
    let nele_hess = if exact {
        index("Hessian non-zeros", hess_rows.len())?
    } else {
        0
    };

    let (mut x_l, mut x_u) = (vec![0.0; n], vec![0.0; n]);
    nlp.variable_bounds(&mut x_l, &mut x_u);
    let (mut g_l, mut g_u) = (vec![0.0; m], vec![0.0; m]);
    nlp.constraint_bounds(&mut g_l, &mut g_u);
    for v in [&mut x_l, &mut x_u, &mut g_l, &mut g_u] {
        finite_bounds(v);
    }

    let _serial = Serial::acquire();

    // SAFETY: the four bound arrays have the announced lengths `n`, `n`, `m`, `m` and IPOPT
    // copies them; the callbacks match the C interface's signatures.
    let raw = unsafe {
        CreateIpoptProblem(
            n_c,
            x_l.as_mut_ptr(),
            x_u.as_mut_ptr(),
            m_c,
            g_l.as_mut_ptr(),
            g_u.as_mut_ptr(),
            nele_jac,
            nele_hess,
            0,
            eval_f,
            eval_g,
            eval_grad_f,
            eval_jac_g,
            eval_h,
        )
    };
    if raw.is_null() {
        return Err(OcpError::InvalidSetting {
            name: "backend",
            value: "ipopt".into(),
            accepted: "a problem CreateIpoptProblem accepts (it refuses, e.g., zero variables)",
        });
    }
    let problem = Problem(raw);

    problem.set(c"tol", OptValue::Num(settings.tolerance))?;
    problem.set(
        c"constr_viol_tol",
        OptValue::Num(settings.constraint_tolerance),
    )?;
    let max_iter = Index::try_from(settings.max_iterations).unwrap_or(Index::MAX);
    problem.set(c"max_iter", OptValue::Int(max_iter))?;
    // IPOPT 3.11 has no `max_wall_time`: the wall limit is enforced in `intermediate`, and
    // IPOPT's own CPU-time limit backs it (a sequential solve uses no more CPU than wall time;
    // IPOPT counts the CPU time of the whole process, though, busy other threads included).
    problem.set(c"max_cpu_time", OptValue::Num(settings.max_wall_seconds))?;
    problem.set(
        c"print_level",
        OptValue::Int(Index::from(settings.print_level.min(12))),
    )?;
    if settings.print_level == 0 {
        problem.set(c"sb", OptValue::Str(c"yes"))?;
    }
    if !exact {
        problem.set(c"hessian_approximation", OptValue::Str(c"limited-memory"))?;
    }
    if settings.adaptive_barrier {
        problem.set(c"mu_strategy", OptValue::Str(c"adaptive"))?;
    }
    if !settings.least_squares_multipliers {
        // Zero constraint multipliers at the start, as the ripopt backend does by default.
        problem.set(c"constr_mult_init_max", OptValue::Num(0.0))?;
    }

    let mut x = start.x.clone();
    let (mut lam_g, mut z_l, mut z_u) = (vec![0.0; m], vec![0.0; n], vec![0.0; n]);
    if let Some(mult) = &start.multipliers {
        if mult.constraints.len() == m
            && mult.lower_bounds.len() == n
            && mult.upper_bounds.len() == n
        {
            lam_g.copy_from_slice(&mult.constraints);
            z_l.copy_from_slice(&mult.lower_bounds);
            z_u.copy_from_slice(&mult.upper_bounds);
            problem.set(c"warm_start_init_point", OptValue::Str(c"yes"))?;
        }
    }

    // SAFETY: `problem.0` is live and `intermediate` matches `Intermediate_CB`.
    let installed = unsafe { SetIntermediateCallback(problem.0, intermediate) };
    if !truthy(installed) {
        return Err(OcpError::InvalidSetting {
            name: "backend",
            value: "ipopt".into(),
            accepted: "an IPOPT whose C interface accepts an intermediate callback",
        });
    }

    let mut g = vec![0.0; m];
    let mut objective = f64::NAN;
    let begin = Instant::now();
    let mut ctx = Context {
        nlp,
        progress,
        iterations: 0,
        begin,
        max_wall_seconds: settings.max_wall_seconds,
        timed_out: false,
    };
    // SAFETY: every array has the length announced to `CreateIpoptProblem` (`x`, `z_l`, `z_u`:
    // n; `g`, `lam_g`: m) and outlives the call; `ctx` outlives the call and is not touched
    // by this function until IPOPT returns, so the callbacks' references to it are unique.
    let code = unsafe {
        IpoptSolve(
            problem.0,
            x.as_mut_ptr(),
            g.as_mut_ptr(),
            &raw mut objective,
            lam_g.as_mut_ptr(),
            z_l.as_mut_ptr(),
            z_u.as_mut_ptr(),
            (&raw mut ctx).cast::<c_void>(),
        )
    };
    let wall_seconds = begin.elapsed().as_secs_f64();
    drop(problem);

    let (name, mut stop) = status_of(code);
    let mut backend_status = name.to_string();
    if ctx.timed_out && stop == BackendStop::Stopped {
        stop = BackendStop::TimeLimit;
        backend_status.push_str(" (wall-time limit)");
    }
    if !objective.is_finite() {
        objective = nlp.objective(&x).unwrap_or(f64::NAN);
    }
    Ok(NlpOutcome {
        x,
        objective,
        multipliers: Multipliers {
            constraints: lam_g,
            lower_bounds: z_l,
            upper_bounds: z_u,
        },
        stop,
        backend_status,
        iterations: ctx.iterations,
        wall_seconds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_names_and_classes() {
        assert_eq!(status_of(0), ("Solve_Succeeded", BackendStop::Optimal));
        assert_eq!(status_of(-4).1, BackendStop::TimeLimit);
        assert_eq!(status_of(-13).1, BackendStop::EvaluationError);
        assert_eq!(status_of(5).1, BackendStop::Stopped);
        assert_eq!(status_of(42).1, BackendStop::NumericalError);
    }

    #[test]
    fn infinite_bounds_become_ipopt_infinity() {
        let mut v = [f64::NEG_INFINITY, -1.0, 2.0, f64::INFINITY];
        finite_bounds(&mut v);
        assert_eq!(v, [-BOUND_INF, -1.0, 2.0, BOUND_INF]);
    }

    #[test]
    fn bool_reading_looks_at_the_low_byte() {
        assert!(truthy(1) && !truthy(0) && !truthy(0x100));
    }
}
