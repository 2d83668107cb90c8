//! A simulated trajectory: generalised coordinates, speeds and contact forces over time,
//! and its `.sto` files.

use crate::error::Result;
use crate::sto::StoTable;
use std::path::Path;
use upright_model::dynamics::expand;
use upright_model::Model;

/// Samples of a simulation, one per accepted step (and the initial state).
#[derive(Clone, Debug, Default)]
pub struct Trajectory {
    /// Times (s).
    pub times: Vec<f64>,
    /// Generalised coordinates (every one, locked included; rad or m) per sample.
    pub q: Vec<Vec<f64>>,
    /// Generalised speeds per sample.
    pub u: Vec<Vec<f64>>,
    /// Contact force on each sphere (index as the model's contact pairs; N, ground) per
    /// sample.
    pub contact_forces: Vec<Vec<[f64; 3]>>,
}

impl Trajectory {
    /// Add a sample.
    pub fn push(&mut self, t: f64, q: Vec<f64>, u: Vec<f64>, forces: Vec<[f64; 3]>) {
        self.times.push(t);
        self.q.push(q);
        self.u.push(u);
        self.contact_forces.push(forces);
    }

    /// The states table: every coordinate's `/value` then every `/speed` (coupled
    /// coordinates included, computed from their independent ones), SI units.
    pub fn states_table<'a>(&self, model: &Model, name: &'a str) -> StoTable<'a> {
        let nc = model.coordinates.len();
        let mut labels: Vec<String> = (0..nc)
            .map(|c| format!("{}/value", model.coordinate_path(c)))
            .collect();
        labels.extend((0..nc).map(|c| format!("{}/speed", model.coordinate_path(c))));
        let rows = self
            .times
            .iter()
            .zip(self.q.iter().zip(&self.u))
            .map(|(&t, (q, u))| {
                let full = expand(model, q, u, &vec![0.0; q.len()]);
                let mut row = full.q;
                row.extend(full.qd);
                (t, row)
            })
            .collect();
        StoTable {
            name,
            header: vec![
                ("num_states", (2 * nc).to_string()),
                ("num_controls", "0".into()),
                ("num_multipliers", "0".into()),
                ("num_derivatives", "0".into()),
                ("num_parameters", "0".into()),
                ("num_slacks", "0".into()),
            ],
            labels,
            rows,
            in_degrees: false,
        }
    }

    /// The contact-force table: `/forceset/<pair>/force_x|y|z` on each sphere (N, ground).
    pub fn contact_table<'a>(&self, model: &Model, name: &'a str) -> StoTable<'a> {
        let labels = model
            .contacts
            .iter()
            .flat_map(|c| ["x", "y", "z"].map(|a| format!("/forceset/{}/force_{a}", c.name)))
            .collect();
        let rows = self
            .times
            .iter()
            .zip(&self.contact_forces)
            .map(|(&t, f)| (t, f.iter().flatten().copied().collect()))
            .collect();
        StoTable {
            name,
            header: Vec::new(),
            labels,
            rows,
            in_degrees: false,
        }
    }

    /// Write `states.sto` and `contact_forces.sto` style files.
    pub fn write(&self, model: &Model, states: &Path, contacts: &Path) -> Result<()> {
        self.states_table(model, "upright_states").write(states)?;
        self.contact_table(model, "upright_contact_forces")
            .write(contacts)
    }
}
