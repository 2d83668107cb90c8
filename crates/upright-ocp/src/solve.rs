//! Solving a transcription: check the start, run the backend, read the result back.

use crate::backend::{solve_nlp, Progress};
use crate::error::OcpError;
use crate::functions::OcpFunctions;
use crate::nlp::{BackendStop, NlpOutcome, NlpStart};
use crate::settings::SolverSettings;
use crate::solution::{Solution, TermValue, Timings, Violation};
use crate::status::SolveStatus;
use crate::trajectory::Trajectory;
use crate::transcription::{Row, Transcription};
use std::time::Instant;

/// At most this many violations are listed in a solution.
const WORST_LISTED: usize = 10;

impl<F: OcpFunctions> Transcription<F> {
    /// Solves from the guess `guess` (interpolated onto the grid).
    pub fn solve(
        &self,
        guess: &Trajectory,
        settings: &SolverSettings,
    ) -> Result<Solution, OcpError> {
        let start = Instant::now();
        let x = self.initial_point(guess)?;
        let prep = start.elapsed().as_secs_f64();
        self.solve_from(
            &NlpStart {
                x,
                multipliers: None,
            },
            settings,
            None,
            prep,
        )
    }

    /// Solves from an NLP point (with multipliers for a primal-dual warm start), reporting
    /// each iteration to `progress`. `extra_setup_seconds` is added to the set-up time.
    pub fn solve_from(
        &self,
        start: &NlpStart,
        settings: &SolverSettings,
        progress: Option<Progress<'_>>,
        extra_setup_seconds: f64,
    ) -> Result<Solution, OcpError> {
        settings.validate()?;
        if start.x.len() != self.num_variables() {
            return Err(OcpError::SizeMismatch {
                what: "initial point".into(),
                got: start.x.len(),
                expected: self.num_variables(),
            });
        }
        self.choose_parallelism(&start.x);
        self.check_finite(&start.x)?;
        self.timer.reset();
        let outcome = solve_nlp(self, start, settings, progress)?;
        Ok(self.read_solution(outcome, settings, extra_setup_seconds))
    }

    /// Names the first non-finite output at `x`, as the initial-guess check.
    fn check_finite(&self, x: &[f64]) -> Result<(), OcpError> {
        let d = self.dims;
        let spec = self.ocp().spec();
        let (t0, tf) = self.times(x);
        let no = d.no_point();
        let (o, e) = self.raw_outputs(x);
        for k in 0..self.num_points() {
            for s in 0..no {
                let v = o[k * no + s];
                if !v.is_finite() {
                    let (function, name) = if s < d.nx {
                        ("dynamics", spec.states[s].name.clone())
                    } else if s < d.nx + d.nc {
                        (
                            "path constraint",
                            spec.path_constraints[s - d.nx].name.clone(),
                        )
                    } else {
                        (
                            "integrand",
                            spec.integral_costs[s - d.nx - d.nc].name.clone(),
                        )
                    };
                    return Err(OcpError::NonFiniteAtGuess {
                        function,
                        name,
                        time: t0 + self.grid.tau[k] * (tf - t0),
                        value: v,
                    });
                }
            }
        }
        for (i, &v) in e.iter().enumerate() {
            if !v.is_finite() {
                let (function, name) = if i < d.nm {
                    ("endpoint cost", spec.endpoint_costs[i].name.clone())
                } else {
                    (
                        "endpoint constraint",
                        spec.endpoint_constraints[i - d.nm].name.clone(),
                    )
                };
                return Err(OcpError::NonFiniteAtGuess {
                    function,
                    name,
                    time: if i < d.nm { tf } else { t0 },
                    value: v,
                });
            }
        }
        Ok(())
    }

    fn describe(&self, row: &Row, x: &[f64]) -> (String, Option<f64>) {
        let spec = self.ocp().spec();
        let (t0, tf) = self.times(x);
        let time_of = |k: usize| t0 + self.grid.tau[k] * (tf - t0);
        let stride = self.grid.stride;
        match *row {
            Row::Defect {
                interval,
                part,
                state,
            } => (
                format!(
                    "{} of state `{}` in interval {} (t = {:.4} .. {:.4} s)",
                    part.name(),
                    spec.states[state].name,
                    interval,
                    time_of(interval * stride),
                    time_of((interval + 1) * stride)
                ),
                Some(time_of(interval * stride)),
            ),
            Row::Tie { interval, control } => (
                format!(
                    "midpoint tie of control `{}` in interval {}",
                    spec.controls[control].name, interval
                ),
                Some(time_of(interval * stride + 1)),
            ),
            Row::Path { point, index } => (
                format!(
                    "path constraint `{}` {} at t = {:.4} s",
                    spec.path_constraints[index].name,
                    spec.path_constraints[index].bounds,
                    time_of(point)
                ),
                Some(time_of(point)),
            ),
            Row::Endpoint { index } => (
                format!(
                    "endpoint constraint `{}` {}",
                    spec.endpoint_constraints[index].name, spec.endpoint_constraints[index].bounds
                ),
                None,
            ),
        }
    }

    fn violations(&self, x: &[f64]) -> Vec<Violation> {
        let n = self.num_variables();
        let m = self.num_constraints();
        let mut out = Vec::new();
        let mut g = vec![0.0; m];
        let (mut gl, mut gu) = (vec![0.0; m], vec![0.0; m]);
        self.constraint_bounds_into(&mut gl, &mut gu);
        if self.constraint_values(x, &mut g) {
            for r in 0..m {
                let b = crate::Bounds::new(gl[r], gu[r]);
                let amount = b.violation(g[r]);
                if amount > 0.0 {
                    let (description, time) = self.describe(&self.rows[r], x);
                    out.push(Violation {
                        description,
                        time,
                        amount,
                    });
                }
            }
        } else {
            out.push(Violation {
                description: "the problem functions are not finite at the final point".into(),
                time: None,
                amount: f64::INFINITY,
            });
        }
        let (mut xl, mut xu) = (vec![0.0; n], vec![0.0; n]);
        self.variable_bounds_into(&mut xl, &mut xu);
        let spec = self.ocp().spec();
        let (t0, tf) = self.times(x);
        for i in 0..n {
            let amount = crate::Bounds::new(xl[i], xu[i]).violation(x[i]);
            if amount > 0.0 {
                let po = self.parameter_offset();
                let block = self.dims.nx + self.dims.nu;
                let (description, time) = if i < po {
                    let (k, j) = (i / block, i % block);
                    let t = t0 + self.grid.tau[k] * (tf - t0);
                    let name = if j < self.dims.nx {
                        format!("state `{}`", spec.states[j].name)
                    } else {
                        format!("control `{}`", spec.controls[j - self.dims.nx].name)
                    };
                    (
                        format!(
                            "bound {} of {name} at t = {t:.4} s",
                            crate::Bounds::new(xl[i], xu[i])
                        ),
                        Some(t),
                    )
                } else {
                    ("bound of a parameter or time".to_string(), None)
                };
                out.push(Violation {
                    description,
                    time,
                    amount,
                });
            }
        }
        out.sort_by(|a, b| b.amount.total_cmp(&a.amount));
        out
    }

    fn read_solution(
        &self,
        outcome: NlpOutcome,
        settings: &SolverSettings,
        extra_setup_seconds: f64,
    ) -> Solution {
        let x = &outcome.x;
        let d = self.dims;
        let spec = self.ocp().spec();
        let mut all = self.violations(x);
        let max_violation = all.first().map_or(0.0, |v| v.amount);
        all.truncate(WORST_LISTED);
        let status = classify(
            outcome.stop,
            max_violation,
            settings.infeasibility_threshold,
        );
        let (integral, endpoint) = self
            .term_values(x)
            .unwrap_or((vec![f64::NAN; d.nl], vec![f64::NAN; d.nm]));
        let mut terms = Vec::new();
        for (c, v) in spec.integral_costs.iter().zip(&integral) {
            terms.push(TermValue {
                name: c.name.clone(),
                integral: true,
                weight: c.weight,
                value: *v,
                weighted: c.weight * v,
            });
        }
        for (c, v) in spec.endpoint_costs.iter().zip(&endpoint) {
            terms.push(TermValue {
                name: c.name.clone(),
                integral: false,
                weight: c.weight,
                value: *v,
                weighted: c.weight * v,
            });
        }
        let (t0, tf) = self.times(x);
        let npts = self.num_points();
        let (o, _) = self.raw_outputs(x);
        let no = d.no_point();
        let trajectory = Trajectory {
            times: (0..npts)
                .map(|k| t0 + self.grid.tau[k] * (tf - t0))
                .collect(),
            states: (0..npts)
                .map(|k| (0..d.nx).map(|s| x[self.state_index(k, s)]).collect())
                .collect(),
            controls: (0..npts)
                .map(|k| (0..d.nu).map(|c| x[self.control_index(k, c)]).collect())
                .collect(),
            parameters: x[self.parameter_offset()..self.parameter_offset() + d.np].to_vec(),
        };
        let state_derivatives = (0..npts)
            .map(|k| o[k * no..k * no + d.nx].to_vec())
            .collect();
        let evaluation_seconds = self.timer.seconds();
        let setup_seconds = self.setup_seconds + extra_setup_seconds;
        Solution {
            status,
            backend_status: outcome.backend_status,
            backend: settings.backend.name().to_string(),
            scheme: self.settings().scheme,
            intervals: self.grid.intervals(),
            iterations: outcome.iterations,
            objective: self.objective_value(x).unwrap_or(outcome.objective),
            terms,
            max_violation,
            worst_violations: all,
            timings: Timings {
                setup_seconds,
                evaluation_seconds,
                solver_seconds: (outcome.wall_seconds - evaluation_seconds).max(0.0),
                total_seconds: setup_seconds + outcome.wall_seconds,
            },
            nlp_variables: self.num_variables(),
            nlp_constraints: self.num_constraints(),
            trajectory,
            state_derivatives,
            is_mesh: self.grid.is_mesh.clone(),
            nlp: NlpStart {
                x: outcome.x.clone(),
                multipliers: Some(outcome.multipliers),
            },
        }
    }

    /// Point and end outputs at `x` in f64, NaN kept (no finiteness filter).
    fn raw_outputs(&self, x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        match self.point_outputs(x) {
            Some(v) => v,
            None => self.point_outputs_unchecked(x),
        }
    }
}

/// Maps a backend stop and the final violation onto the status taxonomy.
pub(crate) fn classify(stop: BackendStop, max_violation: f64, threshold: f64) -> SolveStatus {
    let infeasible = max_violation.is_nan() || max_violation > threshold;
    match stop {
        BackendStop::Optimal if !infeasible => SolveStatus::Optimal,
        BackendStop::Acceptable if !infeasible => SolveStatus::Acceptable,
        BackendStop::Infeasible => SolveStatus::Infeasible,
        BackendStop::EvaluationError => SolveStatus::EvaluationError,
        BackendStop::Stopped => SolveStatus::Stopped,
        _ if infeasible => SolveStatus::InfeasibleSuspected,
        BackendStop::MaxIterations => SolveStatus::MaxIterations,
        BackendStop::TimeLimit => SolveStatus::TimeLimit,
        _ => SolveStatus::NumericalError,
    }
}
