//! The torque-driven problem's trajectory as a MocoTrajectory: column names by OpenSim
//! component path, and the conversion both ways.
//!
//! States are `/jointset/<joint>/<coordinate>/value` for every generalised coordinate,
//! then `/speed` for each; controls are `/forceset/<actuator>`; the accelerations (the
//! implicit formulation's derivative controls) are the derivatives
//! `/jointset/<joint>/<coordinate>/accel`, as Moco names them in implicit mode.
//! Coordinates a coupler constraint makes dependent are states of the OpenSim model too:
//! they are written after the generalised ones (computed from them) and ignored on
//! reading.

use super::error::{io, OutputError, Result};
use super::shape::check_torque_driven;
use super::sto::{Block, MocoTable};
use std::path::Path;
use upright_model::dynamics::expand;
use upright_model::Model;
use upright_ocp::Trajectory;

/// Column names of a torque-driven trajectory on one model.
#[derive(Debug, Clone, PartialEq)]
pub struct MocoLayout {
    /// Model name (for messages).
    model: String,
    /// `.../value` of every generalised coordinate, then `.../speed` of each.
    states: Vec<String>,
    /// `/forceset/<actuator>`.
    controls: Vec<String>,
    /// `.../accel` of every generalised coordinate.
    derivatives: Vec<String>,
    /// Parameter names.
    parameters: Vec<String>,
    /// Dependent coordinates (indices into the model's coordinates) and their paths.
    dependent: Vec<(usize, String)>,
}

impl MocoLayout {
    /// The layout of [`crate::torque_driven::TorqueDriven`] on `model`, with the static
    /// parameters called `parameter_names` (in the trajectory's order).
    pub fn torque_driven(model: &Model, parameter_names: &[String]) -> Self {
        let paths: Vec<String> = model
            .dofs()
            .iter()
            .map(|&c| model.coordinate_path(c))
            .collect();
        let mut states: Vec<String> = paths.iter().map(|p| format!("{p}/value")).collect();
        states.extend(paths.iter().map(|p| format!("{p}/speed")));
        let dependent = (0..model.coordinates.len())
            .filter(|c| !model.dofs().contains(c))
            .map(|c| (c, model.coordinate_path(c)))
            .collect();
        Self {
            model: model.name.clone(),
            states,
            controls: model
                .actuators
                .iter()
                .map(|a| format!("/forceset/{}", a.name))
                .collect(),
            derivatives: paths.iter().map(|p| format!("{p}/accel")).collect(),
            parameters: parameter_names.to_vec(),
            dependent,
        }
    }

    /// The names a muscle-driven trajectory is read by (see `muscle_files`): states
    /// `.../value`, `.../speed` of the generalised coordinates, then every muscle's
    /// `/activation`, then `/normalized_tendon_force` of the muscles `compliant`; controls
    /// the muscles' excitations and the actuators' controls; derivatives `.../accel`, then
    /// `/implicitderiv_normalized_tendon_force` of the compliant muscles. Coupled
    /// coordinates, multipliers and slacks are not read: upright derives them.
    pub fn muscle_driven(model: &Model, compliant: &[usize]) -> Self {
        let mut l = Self::torque_driven(model, &[]);
        let muscle = |k: usize, what: &str| format!("/forceset/{}/{what}", model.muscles[k].name);
        l.states
            .extend((0..model.muscles.len()).map(|k| muscle(k, "activation")));
        l.states.extend(
            compliant
                .iter()
                .map(|&k| muscle(k, "normalized_tendon_force")),
        );
        let mut controls: Vec<String> = model
            .muscles
            .iter()
            .map(|m| format!("/forceset/{}", m.name))
            .collect();
        controls.append(&mut l.controls);
        l.controls = controls;
        l.derivatives.extend(
            compliant
                .iter()
                .map(|&k| muscle(k, "implicitderiv_normalized_tendon_force")),
        );
        l
    }

    /// State labels (generalised coordinates: values then speeds).
    pub fn states(&self) -> &[String] {
        &self.states
    }

    /// Control labels.
    pub fn controls(&self) -> &[String] {
        &self.controls
    }

    /// Derivative labels (accelerations).
    pub fn derivatives(&self) -> &[String] {
        &self.derivatives
    }

    /// The table of `traj` on `model`, with extra header entries `metadata`.
    pub fn table(
        &self,
        model: &Model,
        traj: &Trajectory,
        metadata: &[(String, String)],
    ) -> Result<MocoTable> {
        check_torque_driven(model, traj)?;
        if traj.parameters.len() != self.parameters.len() {
            return Err(OutputError::Shape {
                model: self.model.clone(),
                what: "parameter list".into(),
                row: 0,
                expected: self.parameters.len(),
                found: traj.parameters.len(),
            });
        }
        let n = model.ndof();
        let na = model.actuators.len();
        let mut states = self.states.clone();
        states.extend(self.dependent.iter().map(|(_, p)| format!("{p}/value")));
        states.extend(self.dependent.iter().map(|(_, p)| format!("{p}/speed")));
        let mut derivatives = self.derivatives.clone();
        derivatives.extend(self.dependent.iter().map(|(_, p)| format!("{p}/accel")));
        let mut table = MocoTable::default();
        table.set_block(Block::States, states);
        table.set_block(Block::Controls, self.controls.clone());
        table.set_block(Block::Derivatives, derivatives);
        table.set_block(Block::Parameters, self.parameters.clone());
        table.metadata = metadata.to_vec();
        table.times = traj.times.clone();
        for (i, (x, c)) in traj.states.iter().zip(&traj.controls).enumerate() {
            let (q, u) = x.split_at(n);
            let (controls, udot) = c.split_at(na);
            let mut row = x.clone();
            let mut accel = udot.to_vec();
            if !self.dependent.is_empty() {
                let full = expand(model, q, u, udot);
                row.extend(self.dependent.iter().map(|&(d, _)| full.q[d]));
                row.extend(self.dependent.iter().map(|&(d, _)| full.qd[d]));
                accel.extend(self.dependent.iter().map(|&(d, _)| full.qdd[d]));
            }
            row.extend_from_slice(controls);
            row.extend(accel);
            if i == 0 {
                row.extend_from_slice(&traj.parameters);
            } else {
                row.extend(std::iter::repeat_n(f64::NAN, traj.parameters.len()));
            }
            table.rows.push(row);
        }
        Ok(table)
    }

    /// The trajectory in `table` (read from `file`): every column of this layout must be
    /// there, in its block, with finite values; other columns (multipliers, slacks,
    /// dependent coordinates, anything else) are ignored.
    pub fn trajectory(&self, table: &MocoTable, file: &str) -> Result<Trajectory> {
        let width = table.width();
        if table.rows.len() != table.times.len() {
            return Err(OutputError::RaggedTable {
                row: 0,
                expected: table.times.len(),
                found: table.rows.len(),
            });
        }
        if let Some((row, r)) = table
            .rows
            .iter()
            .enumerate()
            .find(|(_, r)| r.len() != width)
        {
            return Err(OutputError::RaggedTable {
                row,
                expected: width,
                found: r.len(),
            });
        }
        let find = |block: Block, names: &[String]| -> Result<Vec<usize>> {
            names
                .iter()
                .map(|name| {
                    table
                        .column(block, name)
                        .ok_or_else(|| OutputError::MissingColumn {
                            file: file.into(),
                            block: block.name().into(),
                            name: name.clone(),
                            model: self.model.clone(),
                        })
                })
                .collect()
        };
        let xs = find(Block::States, &self.states)?;
        let mut cs = find(Block::Controls, &self.controls)?;
        cs.extend(find(Block::Derivatives, &self.derivatives)?);
        let ps = find(Block::Parameters, &self.parameters)?;
        let pick = |i: usize, cols: &[usize]| -> Result<Vec<f64>> {
            cols.iter()
                .map(|&j| {
                    let v = table.rows[i][j];
                    if v.is_finite() {
                        Ok(v)
                    } else {
                        Err(OutputError::NotFinite {
                            file: file.into(),
                            line: table.line(i),
                            label: table.label(j).into(),
                            value: v,
                        })
                    }
                })
                .collect()
        };
        let mut traj = Trajectory {
            times: Vec::with_capacity(table.times.len()),
            ..Trajectory::default()
        };
        for (i, &t) in table.times.iter().enumerate() {
            if !t.is_finite() {
                return Err(OutputError::NotFinite {
                    file: file.into(),
                    line: table.line(i),
                    label: "time".into(),
                    value: t,
                });
            }
            if let Some(&previous) = traj.times.last() {
                if t < previous {
                    return Err(OutputError::TimeDecreases {
                        file: file.into(),
                        line: table.line(i),
                        time: t,
                        previous,
                    });
                }
            }
            traj.times.push(t);
            traj.states.push(pick(i, &xs)?);
            traj.controls.push(pick(i, &cs)?);
        }
        if !ps.is_empty() {
            if table.rows.is_empty() {
                return Err(OutputError::EmptyTrajectory);
            }
            traj.parameters = pick(0, &ps)?;
        }
        Ok(traj)
    }
}

/// Write `traj` (the torque-driven problem's, on `model`, without parameters) to `path`
/// as a MocoTrajectory, with extra header entries `metadata` (e.g. `status`).
pub fn write_sto(
    path: &Path,
    model: &Model,
    traj: &Trajectory,
    metadata: &[(String, String)],
) -> Result<()> {
    MocoLayout::torque_driven(model, &[])
        .table(model, traj, metadata)?
        .write(path)
}

/// Read a muscle-driven trajectory on `model` (muscles `compliant` with implicit
/// tendons) from a MocoTrajectory file: upright's own `solution.sto` or Moco's.
pub fn read_muscle_sto(path: &Path, model: &Model, compliant: &[usize]) -> Result<Trajectory> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    let file = path.display().to_string();
    let table = MocoTable::parse(&text, &file)?;
    MocoLayout::muscle_driven(model, compliant).trajectory(&table, &file)
}

/// Read a torque-driven trajectory on `model` (without parameters) from a MocoTrajectory
/// file, e.g. to warm-start a solve from an earlier `solution.sto`.
pub fn read_sto(path: &Path, model: &Model) -> Result<Trajectory> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    let file = path.display().to_string();
    let table = MocoTable::parse(&text, &file)?;
    MocoLayout::torque_driven(model, &[]).trajectory(&table, &file)
}

#[cfg(test)]
mod tests {
    use super::*;
    use upright_model::{read_file, ReadOptions};

    pub(crate) fn amputee_left() -> Model {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../models/sts_amputee_left.osim"
        );
        read_file(path, ReadOptions::default()).unwrap()
    }

    /// A trajectory of distinct values, so a swapped column shows.
    fn varied(model: &Model) -> Trajectory {
        let n = model.ndof();
        let na = model.actuators.len();
        let times = vec![0.0, 0.1, 0.35, 1.2];
        let states = (0..times.len())
            .map(|i| {
                (0..2 * n)
                    .map(|j| 0.01 * (j as f64 + 1.0) - 0.3 * i as f64)
                    .collect()
            })
            .collect();
        let controls = (0..times.len())
            .map(|i| {
                (0..na + n)
                    .map(|j| (j as f64 - 3.0) * 1.7 + i as f64 / 7.0)
                    .collect()
            })
            .collect();
        Trajectory {
            times,
            states,
            controls,
            parameters: Vec::new(),
        }
    }

    #[test]
    fn names_by_component_path() {
        let m = amputee_left();
        let l = MocoLayout::torque_driven(&m, &[]);
        assert_eq!(l.states().len(), 2 * m.ndof());
        assert!(l
            .states()
            .contains(&"/jointset/groundPelvis/pelvis_ty/value".to_string()));
        assert!(l
            .states()
            .contains(&"/jointset/hip_l/hip_flexion_l/speed".to_string()));
        assert!(l
            .states()
            .contains(&"/jointset/ankle_l/ankle_angle_l/value".to_string()));
        assert!(l
            .controls()
            .contains(&"/forceset/knee_angle_r_act".to_string()));
        assert_eq!(l.controls().len(), 6);
        assert!(l
            .derivatives()
            .contains(&"/jointset/knee_l/knee_angle_l/accel".to_string()));
        // The state order is the model's generalised coordinates.
        let first = format!("{}/value", m.coordinate_path(m.dofs()[0]));
        assert_eq!(l.states()[0], first);
    }

    #[test]
    fn sto_round_trip() {
        let m = amputee_left();
        let traj = varied(&m);
        let dir = std::env::temp_dir().join(format!("upright-output-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("round_trip.sto");
        let meta = vec![("status".to_string(), "optimal".to_string())];
        write_sto(&path, &m, &traj, &meta).unwrap();
        let back = read_sto(&path, &m).unwrap();
        assert_eq!(back, traj);
        let table = MocoTable::read(&path).unwrap();
        assert_eq!(table.metadata, meta);
        assert_eq!(table.block(Block::States).len(), 20);
        assert_eq!(table.block(Block::Derivatives).len(), 10);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Dependent (coupled) coordinates are written as OpenSim has them, from their
    /// independent coordinate, and ignored on reading.
    #[test]
    fn coupled_coordinates() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../upright-model/tests/fixtures/verification.osim"
        );
        let m = read_file(path, ReadOptions::default()).unwrap();
        assert!(!m.couplers.is_empty());
        let traj = varied(&m);
        let l = MocoLayout::torque_driven(&m, &[]);
        let table = l.table(&m, &traj, &[]).unwrap();
        let extra = m.coordinates.len() - m.ndof();
        assert_eq!(table.block(Block::States).len(), 2 * m.coordinates.len());
        assert_eq!(table.block(Block::Derivatives).len(), m.ndof() + extra);
        let cp = &m.couplers[0];
        let dep = m.coordinate_path(cp.dependent);
        let j = table
            .column(Block::States, &format!("{dep}/value"))
            .unwrap();
        let n = m.ndof();
        let full = expand(
            &m,
            &traj.states[2][..n],
            &traj.states[2][n..],
            &traj.controls[2][m.actuators.len()..],
        );
        assert_eq!(table.rows[2][j], full.q[cp.dependent]);
        let text = table.to_text().unwrap();
        let back = l.trajectory(&MocoTable::parse(&text, "c.sto").unwrap(), "c.sto");
        assert_eq!(back.unwrap(), traj);
    }

    #[test]
    fn parameters_in_the_first_row() {
        let m = amputee_left();
        let mut traj = varied(&m);
        traj.parameters = vec![400.0];
        let names = vec!["/forceset/prosthetic_ankle_angle_l/stiffness".to_string()];
        let l = MocoLayout::torque_driven(&m, &names);
        let table = l.table(&m, &traj, &[]).unwrap();
        let j = table.column(Block::Parameters, &names[0]).unwrap();
        assert_eq!(table.rows[0][j], 400.0);
        assert!(table.rows[1][j].is_nan());
        let text = table.to_text().unwrap();
        let back = l.trajectory(&MocoTable::parse(&text, "p.sto").unwrap(), "p.sto");
        assert_eq!(back.unwrap(), traj);
    }

    #[test]
    fn reading_errors_name_the_column() {
        let m = amputee_left();
        let l = MocoLayout::torque_driven(&m, &[]);
        let text = l.table(&m, &varied(&m), &[]).unwrap().to_text().unwrap();
        let renamed = text.replace("/forceset/lumbar_act", "/forceset/lumbar");
        let e = l
            .trajectory(&MocoTable::parse(&renamed, "r.sto").unwrap(), "r.sto")
            .err()
            .map(|e| e.to_string());
        assert_eq!(
            e.as_deref(),
            Some("r.sto: no controls column `/forceset/lumbar_act` (the model `sts_amputee_left` needs it)")
        );
        let mut table = MocoTable::parse(&text, "n.sto").unwrap();
        table.rows[2][0] = f64::NAN;
        let e = l.trajectory(&table, "n.sto").err().map(|e| e.to_string());
        let label = &l.states()[0];
        assert_eq!(
            e.as_deref(),
            Some(format!("n.sto, line 15, column `{label}`: value NaN is not finite").as_str())
        );
        let mut wrong = varied(&m);
        wrong.controls[1].pop();
        assert!(matches!(
            l.table(&m, &wrong, &[]),
            Err(OutputError::Shape { row: 1, .. })
        ));
    }
}
