//! Derived time series of a torque-driven trajectory, one row per time: coordinates,
//! joint moments, vertical reaction forces and the centre of mass; written as
//! `timeseries.csv`.

use super::error::{io, OutputError, Result};
use super::moments::joint_moments;
use super::number;
use super::shape::check_torque_driven;
use super::side::ContactGroups;
use std::path::Path;
use upright_model::coordinate::MotionType;
use upright_model::dynamics::{center_of_mass, contact_forces, kinematics};
use upright_model::Model;
use upright_ocp::Trajectory;

/// A generalised coordinate as the series reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesCoordinate {
    /// Coordinate name.
    pub name: String,
    /// What it measures (rotations are written in degrees).
    pub motion: MotionType,
}

/// The derived values at one time. SI units (radians, N·m, N, m, m/s).
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesRow {
    /// Time (s).
    pub time: f64,
    /// Generalised coordinates (rad or m).
    pub q: Vec<f64>,
    /// Joint moments per generalised coordinate: actuator plus passive (N·m or N).
    pub moments: Vec<f64>,
    /// Vertical (ground y) force on each foot's spheres (N), in the feet's order.
    pub foot_vertical: Vec<f64>,
    /// Vertical force on the seat spheres (N).
    pub seat_vertical: f64,
    /// Centre of mass x, y in ground (m).
    pub com_position: [f64; 2],
    /// Centre-of-mass velocity x, y in ground (m/s).
    pub com_velocity: [f64; 2],
}

/// The derived time series of a trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    /// The generalised coordinates, in state order.
    pub coordinates: Vec<SeriesCoordinate>,
    /// Foot labels, in the order of [`SeriesRow::foot_vertical`].
    pub feet: Vec<String>,
    /// Body weight: total mass × |g| (N).
    pub body_weight_newtons: f64,
    /// One row per time.
    pub rows: Vec<SeriesRow>,
}

/// Body weight of `model`: total mass × |g| (N).
pub fn body_weight(model: &Model) -> f64 {
    model.total_mass() * model.gravity.norm()
}

impl TimeSeries {
    /// The series of `traj`, a trajectory of the torque-driven problem on `model`
    /// (states `q`, `u`; controls the actuators' then `u̇`), with reaction forces summed
    /// over `groups`.
    pub fn compute(model: &Model, traj: &Trajectory, groups: &ContactGroups) -> Result<Self> {
        check_torque_driven(model, traj)?;
        let weight = body_weight(model);
        if !(weight.is_finite() && weight > 0.0) {
            return Err(OutputError::NoBodyWeight {
                model: model.name.clone(),
                weight,
            });
        }
        let n = model.ndof();
        let na = model.actuators.len();
        let coordinates = model
            .dofs()
            .iter()
            .map(|&c| SeriesCoordinate {
                name: model.coordinates[c].name.clone(),
                motion: model.coordinates[c].motion,
            })
            .collect();
        let mut rows = Vec::with_capacity(traj.len());
        for ((&time, x), c) in traj.times.iter().zip(&traj.states).zip(&traj.controls) {
            let (q, u) = x.split_at(n);
            let (controls, udot) = c.split_at(na);
            let kin = kinematics(model, q, u, udot);
            let contact = contact_forces(model, &kin);
            let vertical = |pairs: &[usize]| -> f64 {
                pairs
                    .iter()
                    .filter_map(|&i| contact.pairs.get(i))
                    .map(|f| f.total().y)
                    .sum()
            };
            let com = center_of_mass(model, &kin);
            rows.push(SeriesRow {
                time,
                q: q.to_vec(),
                moments: joint_moments(model, q, u, controls),
                foot_vertical: groups.feet.iter().map(|f| vertical(&f.pairs)).collect(),
                seat_vertical: vertical(&groups.seat),
                com_position: [com.position.x, com.position.y],
                com_velocity: [com.velocity.x, com.velocity.y],
            });
        }
        Ok(Self {
            coordinates,
            feet: groups.feet.iter().map(|f| f.label.clone()).collect(),
            body_weight_newtons: weight,
            rows,
        })
    }

    /// Index of the generalised coordinate `name`.
    pub fn coordinate(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c.name == name)
    }

    /// The CSV column names: `time`, each coordinate (`<name>_deg` for rotations,
    /// `<name>_m` for translations, `<name>_value` for coupled ones), each joint moment
    /// (`<name>_moment_Nm`; `<name>_force_N` for translations, `<name>_generalized_force`
    /// for coupled ones), `grf_<foot>_bw` per foot and `seat_bw` (vertical forces in body
    /// weights), `com_x_m`, `com_y_m`, `com_vx_mps`, `com_vy_mps`.
    pub fn columns(&self) -> Vec<String> {
        let mut c = vec!["time".to_string()];
        for k in &self.coordinates {
            c.push(match k.motion {
                MotionType::Rotational => format!("{}_deg", k.name),
                MotionType::Translational => format!("{}_m", k.name),
                MotionType::Coupled => format!("{}_value", k.name),
            });
        }
        for k in &self.coordinates {
            c.push(match k.motion {
                MotionType::Rotational => format!("{}_moment_Nm", k.name),
                MotionType::Translational => format!("{}_force_N", k.name),
                MotionType::Coupled => format!("{}_generalized_force", k.name),
            });
        }
        c.extend(self.feet.iter().map(|f| format!("grf_{f}_bw")));
        c.push("seat_bw".into());
        c.extend(["com_x_m", "com_y_m", "com_vx_mps", "com_vy_mps"].map(String::from));
        c
    }

    /// The values of row `i` in the order of [`TimeSeries::columns`] (angles in
    /// degrees, forces in body weights).
    pub fn values(&self, i: usize) -> Vec<f64> {
        let Some(r) = self.rows.get(i) else {
            return Vec::new();
        };
        let bw = self.body_weight_newtons;
        let mut v = vec![r.time];
        for (k, q) in self.coordinates.iter().zip(&r.q) {
            v.push(if k.motion == MotionType::Rotational {
                q.to_degrees()
            } else {
                *q
            });
        }
        v.extend_from_slice(&r.moments);
        v.extend(r.foot_vertical.iter().map(|f| f / bw));
        v.push(r.seat_vertical / bw);
        v.extend_from_slice(&r.com_position);
        v.extend_from_slice(&r.com_velocity);
        v
    }

    /// The CSV text: a header of [`TimeSeries::columns`], then one line per row.
    pub fn to_csv(&self) -> String {
        let mut s = self.columns().join(",");
        s.push('\n');
        for i in 0..self.rows.len() {
            let line: Vec<String> = self.values(i).into_iter().map(number::format).collect();
            s.push_str(&line.join(","));
            s.push('\n');
        }
        s
    }

    /// Write the CSV to `path`.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        std::fs::write(path, self.to_csv()).map_err(io(path))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::side::Side;
    use upright_model::{read_file, ReadOptions};

    fn amputee_left() -> Model {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../models/sts_amputee_left.osim"
        );
        read_file(path, ReadOptions::default()).unwrap()
    }

    fn sides() -> Vec<Side> {
        vec![Side::new("amputated", "_l"), Side::new("intact", "_r")]
    }

    /// Seated: the models' default posture is the seed's sitting equilibrium.
    fn seated(m: &Model) -> Vec<f64> {
        m.default_q()
    }

    fn trajectory(m: &Model, rows: &[(f64, Vec<f64>, Vec<f64>)]) -> Trajectory {
        let n = m.ndof();
        let na = m.actuators.len();
        Trajectory {
            times: rows.iter().map(|r| r.0).collect(),
            states: rows
                .iter()
                .map(|r| {
                    let mut x = r.1.clone();
                    x.extend_from_slice(&r.2);
                    x
                })
                .collect(),
            controls: rows
                .iter()
                .map(|_| {
                    let mut c: Vec<f64> = (0..na).map(|k| 10.0 * k as f64 - 20.0).collect();
                    c.extend(vec![0.0; n]);
                    c
                })
                .collect(),
            parameters: Vec::new(),
        }
    }

    #[test]
    fn columns_and_units() {
        let m = amputee_left();
        let g = ContactGroups::new(&m, &sides()).unwrap();
        let n = m.ndof();
        let q = seated(&m);
        let u: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
        let traj = trajectory(&m, &[(0.0, q.clone(), u.clone()), (0.5, q.clone(), u)]);
        let s = TimeSeries::compute(&m, &traj, &g).unwrap();
        let cols = s.columns();
        assert!(cols.contains(&"hip_flexion_l_deg".to_string()));
        assert!(cols.contains(&"pelvis_ty_m".to_string()));
        assert!(cols.contains(&"knee_angle_r_moment_Nm".to_string()));
        assert!(cols.contains(&"pelvis_tx_force_N".to_string()));
        for c in ["grf_amputated_bw", "grf_intact_bw", "seat_bw", "com_vy_mps"] {
            assert!(cols.contains(&c.to_string()), "{c}");
        }
        let v = s.values(1);
        assert_eq!(v.len(), cols.len());
        let at = |c: &str| v[cols.iter().position(|x| x == c).unwrap()];
        assert!((at("hip_flexion_l_deg") - 60.0).abs() < 1e-9);
        assert_eq!(at("pelvis_ty_m"), q[m.dof_index("pelvis_ty").unwrap()]);
        assert_eq!(at("time"), 0.5);
        let mass: f64 = m.bodies.iter().map(|b| b.mass).sum();
        assert!(mass > 50.0 && mass < 70.0, "{mass}");
        assert!((s.body_weight_newtons - mass * 9.80665).abs() < 1e-9);
        let csv = s.to_csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[0].split(',').count(), cols.len());
        assert_eq!(lines[2].split(',').count(), cols.len());
    }

    /// CoM from the model's own function: the series holds exactly what
    /// `center_of_mass` gives, and it moves with the pelvis translation and speed.
    #[test]
    fn com_from_the_model() {
        let m = amputee_left();
        let g = ContactGroups::new(&m, &sides()).unwrap();
        let n = m.ndof();
        let q = seated(&m);
        let mut q2 = q.clone();
        let tx = m.dof_index("pelvis_tx").unwrap();
        let ty = m.dof_index("pelvis_ty").unwrap();
        q2[tx] += 0.1;
        q2[ty] += 0.05;
        let mut u = vec![0.0; n];
        u[tx] = 0.3;
        u[ty] = -0.2;
        let traj = trajectory(&m, &[(0.0, q.clone(), vec![0.0; n]), (1.0, q2, u.clone())]);
        let s = TimeSeries::compute(&m, &traj, &g).unwrap();
        let kin = kinematics(&m, &q, &vec![0.0; n], &vec![0.0; n]);
        let com = center_of_mass(&m, &kin);
        assert_eq!(s.rows[0].com_position, [com.position.x, com.position.y]);
        let [x0, y0] = s.rows[0].com_position;
        let [x1, y1] = s.rows[1].com_position;
        assert!((x1 - x0 - 0.1).abs() < 1e-12 && (y1 - y0 - 0.05).abs() < 1e-12);
        let [vx, vy] = s.rows[1].com_velocity;
        assert!((vx - 0.3).abs() < 1e-12 && (vy + 0.2).abs() < 1e-12);
        // Independent check: the mass-weighted mean of body centres, by hand.
        let mut p = [0.0; 2];
        for (b, k) in m.bodies.iter().zip(&kin.bodies) {
            let c = k.point_position(b.com);
            p[0] += b.mass * c.x;
            p[1] += b.mass * c.y;
        }
        let mass = m.total_mass();
        assert!((p[0] / mass - x0).abs() < 1e-12 && (p[1] / mass - y0).abs() < 1e-12);
    }

    #[test]
    fn reaction_forces_sum_the_spheres() {
        let m = amputee_left();
        let g = ContactGroups::new(&m, &sides()).unwrap();
        let n = m.ndof();
        let q = seated(&m);
        let traj = trajectory(&m, &[(0.0, q.clone(), vec![0.0; n])]);
        let s = TimeSeries::compute(&m, &traj, &g).unwrap();
        let kin = kinematics(&m, &q, &vec![0.0; n], &vec![0.0; n]);
        let f = contact_forces(&m, &kin);
        let total: f64 = f.pairs.iter().map(|p| p.total().y).sum();
        let r = &s.rows[0];
        let sum = r.foot_vertical.iter().sum::<f64>() + r.seat_vertical;
        assert!((sum - total).abs() < 1e-9 * (1.0 + total.abs()));
        // Sitting, both feet and the seat carry weight.
        assert!(r.foot_vertical.iter().all(|&f| f > 10.0) && r.seat_vertical > 10.0);
        let seat: f64 = g.seat.iter().map(|&i| f.pairs[i].total().y).sum();
        assert_eq!(r.seat_vertical, seat);
    }

    #[test]
    fn rejects_a_wrong_shape() {
        let m = amputee_left();
        let g = ContactGroups::new(&m, &sides()).unwrap();
        let mut traj = trajectory(&m, &[(0.0, seated(&m), vec![0.0; m.ndof()])]);
        traj.states[0].pop();
        assert!(matches!(
            TimeSeries::compute(&m, &traj, &g),
            Err(OutputError::Shape { .. })
        ));
    }
}
