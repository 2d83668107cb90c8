//! The KKT matrices of a ripopt solve (`SolverSettings::kkt_dump`): at the requested
//! iterations, the iterate ripopt shows its callback is mapped back onto the NLP (fixed
//! variables restored, the gradient-based scaling reproduced, rows corrected where the
//! iterate's constraint values show another factor, and the whole checked against the
//! iterate's Lagrangian gradient) and handed to [`crate::kkt`].

use crate::kkt::{self, KktDump};
use crate::nlp::Nlp;

/// Writes the KKT matrices of the requested main-loop iterations (`crate::kkt`), from
/// the iterate ripopt shows its callback. A restoration phase's iterate has more
/// variables than the NLP and is passed over.
pub(super) struct Dumper<'a> {
    nlp: &'a dyn Nlp,
    dump: &'a KktDump,
    /// ripopt's gradient-based scaling as reproduced at the start (checked at each dump).
    scaling: kkt::Scaling,
    /// Variables with distinct bounds.
    free: usize,
    written: Vec<usize>,
    failed: Vec<String>,
}

/// ripopt's (and IPOPT's) default scaling targets: gradients above this are scaled to it.
const SCALING_MAX_GRADIENT: f64 = 100.0;
/// The smallest scale factor.
const SCALING_MIN_VALUE: f64 = 1e-8;
/// ripopt's (and IPOPT's) default relative relaxation of the bounds.
const BOUND_RELAX_FACTOR: f64 = 1e-8;

impl<'a> Dumper<'a> {
    /// `constraint_tolerance` caps ripopt's relaxation of the bounds.
    pub(super) fn new(
        nlp: &'a dyn Nlp,
        dump: &'a KktDump,
        x0: &[f64],
        constraint_tolerance: f64,
    ) -> Self {
        let mut scaling = Self::scaling_at(nlp, x0);
        scaling.bound_relax = BOUND_RELAX_FACTOR;
        scaling.bound_relax_cap = constraint_tolerance;
        Self {
            nlp,
            dump,
            scaling,
            free: {
                let n = nlp.num_variables();
                let (mut lo, mut up) = (vec![0.0; n], vec![0.0; n]);
                nlp.variable_bounds(&mut lo, &mut up);
                lo.iter().zip(&up).filter(|(l, u)| l != u).count()
            },
            written: Vec::new(),
            failed: Vec::new(),
        }
    }

    /// The gradient-based scaling ripopt computes at `x0` on its reduced problem (the free
    /// variables' columns): the objective's and each row's largest gradient entry brought
    /// down to 100 when above it.
    fn scaling_at(nlp: &dyn Nlp, x0: &[f64]) -> kkt::Scaling {
        let (n, m) = (nlp.num_variables(), nlp.num_constraints());
        let (mut lo, mut up) = (vec![0.0; n], vec![0.0; n]);
        nlp.variable_bounds(&mut lo, &mut up);
        let free: Vec<bool> = (0..n).map(|i| lo[i] != up[i]).collect();
        let factor = |largest: f64| match largest > SCALING_MAX_GRADIENT && largest.is_finite() {
            true => (SCALING_MAX_GRADIENT / largest).max(SCALING_MIN_VALUE),
            false => 1.0,
        };
        let mut grad = vec![0.0; n];
        let objective = match nlp.gradient(x0, &mut grad) {
            true => factor(
                grad.iter()
                    .zip(&free)
                    .filter(|(_, &f)| f)
                    .fold(0.0f64, |a, (g, _)| a.max(g.abs())),
            ),
            false => 1.0,
        };
        let (rows, cols) = nlp.jacobian_structure();
        let mut vals = vec![0.0; rows.len()];
        let mut largest = vec![0.0f64; m];
        if nlp.jacobian_values(x0, &mut vals) {
            for ((&r, &c), v) in rows.iter().zip(cols).zip(&vals) {
                if free[c] && v.is_finite() {
                    largest[r] = largest[r].max(v.abs());
                }
            }
        }
        kkt::Scaling {
            objective,
            rows: largest.into_iter().map(factor).collect(),
            bound_relax: 0.0,
            bound_relax_cap: 0.0,
        }
    }

    pub(super) fn at(&mut self, iteration: usize) {
        if !self.dump.iterations.contains(&iteration) || self.written.contains(&iteration) {
            return;
        }
        let iterate = ripopt::intermediate::with_current_iterate(|s| {
            let grad = s.grad_lag_x.clone();
            (
                s.x.clone(),
                s.lambda.clone(),
                s.z_l.clone(),
                s.z_u.clone(),
                s.g.clone(),
                grad,
            )
        });
        let Some((x, lambda, z_l, z_u, g, grad_lag)) = iterate else {
            return;
        };
        // A restoration phase's iterate has other sizes: it is not the NLP's.
        let sizes = (
            self.nlp.num_variables(),
            self.free,
            self.nlp.num_constraints(),
        );
        if lambda.len() != sizes.2 || (x.len() != sizes.0 && x.len() != sizes.1) {
            return;
        }
        let Some((x, z_l, z_u, scaling)) =
            self.full(x, z_l, z_u, &lambda, &g)
                .filter(|(x, z_l, z_u, s)| {
                    self.objective_scaling_holds(s, x, &lambda, z_l, z_u, &grad_lag)
                })
        else {
            self.failed.push(format!(
                "iteration {iteration}: ripopt's iterate could not be mapped onto the NLP \
                 (rows removed, or a scaling other than the gradient-based one)"
            ));
            return;
        };
        self.scaling = scaling;
        match kkt::assemble(self.nlp, &x, &lambda, &z_l, &z_u, &self.scaling) {
            Some(k) => match kkt::write_matrix_market(&k, &self.dump.dir, iteration) {
                Ok(_) => self.written.push(iteration),
                Err(e) => self.failed.push(e),
            },
            None => self.failed.push(format!(
                "iteration {iteration}: a derivative is not finite at the iterate"
            )),
        }
    }

    /// The NLP's variables and bound multipliers from ripopt's iterate (as they are, or,
    /// after ripopt's preprocessing removed the fixed variables, with those put back at
    /// their value, multipliers zero), and the scaling that iterate shows: the start's
    /// rule, with each row whose scaled value disagrees with the iterate's taking the
    /// factor the values show (ripopt scales at its own, bound-pushed start). Rows at zero
    /// keep the rule's factor; the Lagrangian's gradient checks them all afterwards
    /// ([`Self::objective_scaling_holds`]). `None` for removed rows or a factor outside
    /// (0, 1].
    #[allow(clippy::type_complexity)]
    fn full(
        &self,
        x: Vec<f64>,
        z_l: Vec<f64>,
        z_u: Vec<f64>,
        lambda: &[f64],
        g: &[f64],
    ) -> Option<(Vec<f64>, Vec<f64>, Vec<f64>, kkt::Scaling)> {
        let (n, m) = (self.nlp.num_variables(), self.nlp.num_constraints());
        if lambda.len() != m || g.len() != m || z_l.len() != x.len() || z_u.len() != x.len() {
            return None;
        }
        let (fx, fl, fu) = if x.len() == n {
            (x, z_l, z_u)
        } else {
            let (mut lo, mut up) = (vec![0.0; n], vec![0.0; n]);
            self.nlp.variable_bounds(&mut lo, &mut up);
            let free: Vec<usize> = (0..n).filter(|&i| lo[i] != up[i]).collect();
            if free.len() != x.len() {
                return None;
            }
            let (mut fx, mut fl, mut fu) = (lo, vec![0.0; n], vec![0.0; n]);
            for (k, &i) in free.iter().enumerate() {
                (fx[i], fl[i], fu[i]) = (x[k], z_l[k], z_u[k]);
            }
            (fx, fl, fu)
        };
        let mut ours = vec![0.0; m];
        if !self.nlp.constraints(&fx, &mut ours) {
            return None;
        }
        let mut scaling = self.scaling.clone();
        for ((s, a), b) in scaling.rows.iter_mut().zip(&ours).zip(g) {
            if (a * *s - b).abs() > 1e-8 * (1.0 + b.abs()) && a.abs() > 1e-6 {
                *s = b / a;
            }
        }
        let plausible = scaling.rows.iter().all(|s| *s > 0.0 && *s <= 1.0);
        plausible.then_some((fx, fl, fu, scaling))
    }

    /// Whether `scaling` is ripopt's: the gradient of the scaled Lagrangian,
    /// `s_f ∇f + Jᵀ(s_r λ) − z_l + z_u`, recomputed over the free variables, equals the one
    /// ripopt shows (which tests the objective's factor and every row with λ ≠ 0).
    fn objective_scaling_holds(
        &self,
        scaling: &kkt::Scaling,
        x: &[f64],
        lambda: &[f64],
        z_l: &[f64],
        z_u: &[f64],
        shown: &[f64],
    ) -> bool {
        let n = self.nlp.num_variables();
        let (mut lo, mut up) = (vec![0.0; n], vec![0.0; n]);
        self.nlp.variable_bounds(&mut lo, &mut up);
        let mut grad = vec![0.0; n];
        if !self.nlp.gradient(x, &mut grad) {
            return false;
        }
        let mut ours: Vec<f64> = grad.iter().map(|g| g * scaling.objective).collect();
        let (rows, cols) = self.nlp.jacobian_structure();
        let mut vals = vec![0.0; rows.len()];
        if !self.nlp.jacobian_values(x, &mut vals) {
            return false;
        }
        for ((&r, &c), v) in rows.iter().zip(cols).zip(&vals) {
            ours[c] += v * scaling.rows[r] * lambda[r];
        }
        let free: Vec<f64> = (0..n)
            .filter(|&i| lo[i] != up[i])
            .map(|i| ours[i] - z_l[i] + z_u[i])
            .collect();
        let scale = shown.iter().fold(1.0f64, |a, v| a.max(v.abs()));
        let wide = shown.len() == n;
        let ours = if wide {
            ours.iter()
                .zip(z_l)
                .zip(z_u)
                .map(|((o, l), u)| o - l + u)
                .collect()
        } else {
            free
        };
        ours.len() == shown.len()
            && ours
                .iter()
                .zip(shown)
                .all(|(a, b)| (a - b).abs() <= 1e-6 * scale)
    }

    /// Says on stderr what was written and what was not.
    pub(super) fn report(&self) {
        let missing: Vec<String> = self
            .dump
            .iterations
            .iter()
            .filter(|i| !self.written.contains(i))
            .map(|i| i.to_string())
            .collect();
        eprintln!(
            "KKT matrices of iterations {:?} written to {}{}{}",
            self.written,
            self.dump.dir.display(),
            if missing.is_empty() {
                String::new()
            } else {
                format!("; not written: iterations {}", missing.join(", "))
            },
            self.failed
                .iter()
                .map(|e| format!("; failed: {e}"))
                .collect::<String>()
        );
    }
}
