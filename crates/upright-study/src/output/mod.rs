//! The files of a prediction (`upright predict`): the solution as a MocoTrajectory
//! `.sto`, derived time series as `timeseries.csv`, and `summary.json` with the
//! solver's outcome and the motion's peak figures.
//!
//! - [`sto`]: the `.sto` table format in Moco's layout (write and read).
//! - [`layout`]: the torque-driven trajectory's columns by OpenSim component path.
//! - [`series`]: coordinates, joint moments ([`moments`]), reaction forces and the
//!   centre of mass per time.
//! - [`side`]: sides of the body and their feet; [`peaks`]: peaks and seat-off.
//! - [`plausibility`]: the motion against published bands (joint ranges, forces, lean);
//!   [`search_record`]: the starts of a multi-start search.
//! - [`muscle_files`]: the muscle-driven trajectory's `.sto` table and time series.
//! - [`summary`]: the contents of `summary.json`; [`muscle_settings`]: its muscle
//!   settings (activation dynamics and tendon per muscle).

pub mod error;
pub mod layout;
pub mod moments;
pub mod muscle_files;
pub mod muscle_settings;
mod nullable;
mod number;
pub mod peaks;
pub mod plausibility;
pub mod search_record;
pub mod series;
pub mod shape;
pub mod side;
pub mod sto;
pub mod summary;

pub use error::{OutputError, Result};
pub use layout::{read_sto, write_sto, MocoLayout};
pub use moments::joint_moments;
pub use muscle_settings::{MuscleSetting, MuscleSettings};
pub use peaks::{motion_figures, seat_off_time, side_peaks, MotionFigures, SidePeaks};
pub use plausibility::Plausibility;
pub use search_record::{SearchSummary, StartRecord};
pub use series::{body_weight, TimeSeries};
pub use side::{ContactGroups, Side};
pub use sto::{Block, MocoTable};
pub use summary::{RunInfo, Summary};

#[cfg(test)]
mod tests {
    use super::*;
    use upright_model::{read_file, ReadOptions};
    use upright_ocp::Trajectory;

    /// Writes `solution.sto` and `timeseries.csv` of a small constant trajectory of the
    /// left amputee model (its default, sitting posture), and `coupled.sto` of upright-model's
    /// verification model (coupler constraints), into the directory named by
    /// `UPRIGHT_WRITE_REFERENCE`, for `tools/opensim-reference/check_sto.py`; does
    /// nothing without it.
    #[test]
    fn write_reference_files() {
        let Some(dir) = std::env::var_os("UPRIGHT_WRITE_REFERENCE") else {
            return;
        };
        let dir = std::path::Path::new(&dir);
        std::fs::create_dir_all(dir).unwrap();
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../models/sts_amputee_left.osim"
        );
        let m = read_file(path, ReadOptions::default()).unwrap();
        let mut x = m.default_q();
        x.extend(m.default_u());
        let c = vec![0.0; m.actuators.len() + m.ndof()];
        let traj = Trajectory {
            times: vec![0.0, 0.5, 1.0],
            states: vec![x; 3],
            controls: vec![c; 3],
            parameters: Vec::new(),
        };
        let meta = vec![("status".to_string(), "constant".to_string())];
        write_sto(&dir.join("solution.sto"), &m, &traj, &meta).unwrap();
        let sides = [Side::new("amputated", "_l"), Side::new("intact", "_r")];
        let groups = ContactGroups::new(&m, &sides).unwrap();
        let series = TimeSeries::compute(&m, &traj, &groups).unwrap();
        series.write_csv(&dir.join("timeseries.csv")).unwrap();
        assert_eq!(read_sto(&dir.join("solution.sto"), &m).unwrap(), traj);
        // A model with coupler constraints (dependent coordinates are OpenSim states too).
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../upright-model/tests/fixtures/verification.osim"
        );
        let m = read_file(path, ReadOptions::default()).unwrap();
        let mut x = m.default_q();
        x.extend(m.default_u());
        let c = vec![0.0; m.actuators.len() + m.ndof()];
        let traj = Trajectory {
            times: vec![0.0, 1.0],
            states: vec![x; 2],
            controls: vec![c; 2],
            parameters: Vec::new(),
        };
        write_sto(&dir.join("coupled.sto"), &m, &traj, &[]).unwrap();
        // Every value distinct: row i, column j of the states holds 1000 i + j, of the
        // controls (actuators, then accelerations) 1000 i + 100 + j.
        let m = read_file(
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../models/sts_amputee_left.osim"
            ),
            ReadOptions::default(),
        )
        .unwrap();
        let (nx, nc) = (2 * m.ndof(), m.actuators.len() + m.ndof());
        let traj = Trajectory {
            times: vec![0.0, 0.25, 0.5],
            states: (0..3)
                .map(|i| (0..nx).map(|j| (1000 * i + j) as f64).collect())
                .collect(),
            controls: (0..3)
                .map(|i| (0..nc).map(|j| (1000 * i + 100 + j) as f64).collect())
                .collect(),
            parameters: Vec::new(),
        };
        write_sto(&dir.join("numbered.sto"), &m, &traj, &[]).unwrap();
    }
}
