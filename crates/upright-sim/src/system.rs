//! The model with its locked and prescribed coordinates removed: the equations of motion
//! in the free coordinates, written once over the scalar.
//!
//! With free coordinates `q_f`, `u_f`, locked ones held at their values with zero speed
//! and acceleration, and prescribed ones following `f(t), f'(t), f''(t)`, the residual
//! `R(t, q_f, u_f, a_f)` is the free rows of inverse dynamics (gravity, contact, passive
//! forces and the controls at `t` included): the generalised force an actuator would have
//! to add on each free coordinate. Motion is `R = 0`; statics is `R(t, q_f, 0, 0) = 0`.
//! The locked rows are the generalised forces the locks carry.

use crate::error::{Result, SimError};
use crate::linalg::Matrix;
use crate::setup::{ContactSelection, Setup};
use upright_model::dynamics::{inverse_dynamics_into, ForceSet, InverseDynamics};
use upright_model::function::Function;
use upright_model::{Model, Scalar};

/// A model with locks, prescribed motion and controls applied.
#[derive(Clone, Debug)]
pub struct System {
    /// The model, holding only the contact pairs selected.
    pub model: Model,
    free: Vec<usize>,
    locked: Vec<(usize, f64)>,
    prescribed: Vec<(usize, Function)>,
    controls: Vec<Option<Function>>,
}

fn unknown(model: &Model, what: &'static str, name: &str, hint: String) -> SimError {
    SimError::UnknownName {
        file: model.file.clone(),
        what,
        name: name.to_string(),
        hint,
    }
}

/// The generalised-coordinate index of `name`, or an error saying why not.
fn dof(model: &Model, name: &str) -> Result<usize> {
    if let Some(i) = model.dof_index(name) {
        return Ok(i);
    }
    let hint = if model.coordinate_index(name).is_some() {
        "it is coupled to another coordinate by a constraint; give that one".to_string()
    } else {
        format!(
            "the model's coordinates are {}",
            model.dof_names().join(", ")
        )
    };
    Err(unknown(model, "coordinate", name, hint))
}

/// Keep only the contact pairs `sel` names.
pub(crate) fn select_contacts(model: &mut Model, sel: &ContactSelection) -> Result<()> {
    let ContactSelection::Only(names) = sel else {
        return Ok(());
    };
    let matches = |m: &Model, pair: usize, name: &str| {
        let c = &m.contacts[pair];
        let hs = &m.half_spaces[c.half_space].name;
        c.name == name
            || m.spheres[c.sphere].name == name
            || hs == name
            || (name == "ground" && (hs == "floor" || hs == "ground"))
    };
    for n in names {
        if !(0..model.contacts.len()).any(|k| matches(model, k, n)) {
            let hs: Vec<&str> = model.half_spaces.iter().map(|h| h.name.as_str()).collect();
            return Err(unknown(
                model,
                "contact",
                n,
                format!(
                    "no half-space, sphere or pair of that name (half-spaces: {}; `ground` \
                     also matches `floor`)",
                    hs.join(", ")
                ),
            ));
        }
    }
    let keep: Vec<bool> = (0..model.contacts.len())
        .map(|k| names.iter().any(|n| matches(model, k, n)))
        .collect();
    let mut k = 0;
    model.contacts.retain(|_| {
        k += 1;
        keep[k - 1]
    });
    Ok(())
}

impl System {
    /// Apply `setup` to `model`: resolve every name (errors name the file and the name),
    /// check every value is finite, and keep only the selected contact pairs.
    pub fn new(mut model: Model, setup: &Setup) -> Result<Self> {
        select_contacts(&mut model, &setup.contacts)?;
        let n = model.ndof();
        let mut role: Vec<Option<&'static str>> = vec![None; n];
        let mut locked = Vec::new();
        let mut prescribed = Vec::new();
        let mut claim = |model: &Model, i: usize, name: &str, what: &'static str| {
            if let Some(prev) = role[i] {
                return Err(unknown(
                    model,
                    "coordinate",
                    name,
                    format!("it is {what} and already {prev}"),
                ));
            }
            role[i] = Some(what);
            Ok(())
        };
        for (name, value) in &setup.locks {
            let i = dof(&model, name)?;
            if !value.is_finite() {
                return Err(SimError::InvalidValue {
                    file: model.file.clone(),
                    what: "locked coordinate",
                    name: name.clone(),
                    value: *value,
                    reason: "not finite".into(),
                });
            }
            claim(&model, i, name, "locked")?;
            locked.push((i, *value));
        }
        for p in &setup.prescribed {
            let i = dof(&model, &p.coordinate)?;
            claim(&model, i, &p.coordinate, "prescribed")?;
            prescribed.push((i, p.function.clone()));
        }
        // The file's own locked flags, unless the caller decided.
        for (i, &c) in model.dofs().iter().enumerate() {
            let co = &model.coordinates[c];
            if co.locked && role[i].is_none() {
                role[i] = Some("locked");
                locked.push((i, co.default_value));
            }
        }
        let mut controls = vec![None; model.actuators.len()];
        for c in &setup.controls {
            let Some(k) = model.actuators.iter().position(|a| a.name == c.actuator) else {
                let names: Vec<&str> = model.actuators.iter().map(|a| a.name.as_str()).collect();
                return Err(unknown(
                    &model,
                    "actuator",
                    &c.actuator,
                    format!("the model's actuators are {}", names.join(", ")),
                ));
            };
            controls[k] = Some(c.function.clone());
        }
        let free = (0..n).filter(|&i| role[i].is_none()).collect();
        Ok(Self {
            model,
            free,
            locked,
            prescribed,
            controls,
        })
    }

    /// Generalised-coordinate indices of the free coordinates (the state), in order.
    pub fn free(&self) -> &[usize] {
        &self.free
    }

    /// Number of free coordinates.
    pub fn nfree(&self) -> usize {
        self.free.len()
    }

    /// Names of the free coordinates, in state order.
    pub fn free_names(&self) -> Vec<String> {
        let names = self.model.dof_names();
        self.free.iter().map(|&i| names[i].to_string()).collect()
    }

    /// Locked coordinates: generalised-coordinate index and value.
    pub fn locked(&self) -> &[(usize, f64)] {
        &self.locked
    }

    /// The free part of a full generalised-coordinate vector.
    pub fn free_part(&self, full: &[f64]) -> Vec<f64> {
        self.free.iter().map(|&i| full[i]).collect()
    }

    /// Every generalised coordinate's value, speed and acceleration at time `t` from the
    /// free ones.
    pub fn fill<S: Scalar>(&self, t: S, qf: &[S], uf: &[S], af: &[S]) -> (Vec<S>, Vec<S>, Vec<S>) {
        let n = self.model.ndof();
        let (mut q, mut u, mut a) = (vec![S::zero(); n], vec![S::zero(); n], vec![S::zero(); n]);
        for (k, &i) in self.free.iter().enumerate() {
            q[i] = qf[k];
            u[i] = uf[k];
            a[i] = af[k];
        }
        for &(i, v) in &self.locked {
            q[i] = S::cst(v);
        }
        for (i, f) in &self.prescribed {
            let e = f.eval(t);
            q[*i] = e.f;
            u[*i] = e.d1;
            a[*i] = e.d2;
        }
        (q, u, a)
    }

    /// Controls at time `t` (one per actuator), or `None` when none is given (all zero).
    pub fn controls_at<S: Scalar>(&self, t: S) -> Option<Vec<S>> {
        if self.controls.iter().all(Option::is_none) {
            return None;
        }
        Some(
            self.controls
                .iter()
                .map(|c| c.as_ref().map_or(S::zero(), |f| f.value(t)))
                .collect(),
        )
    }

    /// The residual `R(t, q_f, u_f, a_f)` on the free coordinates (module doc), computed in
    /// `ws`, which then also holds the full generalised forces (locked rows: what the locks
    /// carry), the contact forces and the kinematics.
    pub fn residual<S: Scalar>(
        &self,
        t: S,
        qf: &[S],
        uf: &[S],
        af: &[S],
        ws: &mut InverseDynamics<S>,
    ) -> Vec<S> {
        let (q, u, a) = self.fill(t, qf, uf, af);
        let controls = self.controls_at(t);
        let tau = inverse_dynamics_into(
            &self.model,
            &q,
            &u,
            &a,
            controls.as_deref(),
            ForceSet::default(),
            ws,
        );
        self.free.iter().map(|&i| tau[i]).collect()
    }

    /// The mass matrix restricted to the free coordinates at `q_f` (time `t` places the
    /// prescribed coordinates), column by column from inverse dynamics with unit free
    /// accelerations and no forces.
    pub fn mass_matrix(&self, t: f64, qf: &[f64], ws: &mut InverseDynamics<f64>) -> Matrix {
        let nf = self.free.len();
        let (q, _, _) = self.fill(t, qf, &vec![0.0; nf], &vec![0.0; nf]);
        let zeros = vec![0.0; q.len()];
        let mut m = vec![vec![0.0; nf]; nf];
        for (j, &dj) in self.free.iter().enumerate() {
            let mut e = zeros.clone();
            e[dj] = 1.0;
            let tau =
                inverse_dynamics_into(&self.model, &q, &zeros, &e, None, ForceSet::none(), ws);
            for (i, &di) in self.free.iter().enumerate() {
                m[i][j] = tau[di];
            }
        }
        m
    }
}
