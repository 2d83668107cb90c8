//! upright's inverse dynamics of the Gait2354 walking trial with its measured ground
//! reaction forces against OpenSim 4.6's InverseDynamicsSolver at exactly the same
//! kinematics (fixtures/id/, written by tools/opensim-reference/run_id.py): every
//! generalised force within 1e-6 of OpenSim's, relative to the largest force of the
//! frame. OpenSim's own tool, with its own filter and splines, is compared loosely.

mod common;

use upright_analysis::process::read_table;
use upright_lab::id::{inverse_dynamics_of, motion_from_kinematics_table, motion_from_table};
use upright_lab::loads::{read_external_loads, AppliedLoads};
use upright_model::{read_file, Model, ReadOptions};

fn setup(dir: &std::path::Path) -> (Model, AppliedLoads) {
    let model = read_file(
        dir.join("ik_test_subject01_simbody.osim"),
        ReadOptions {
            skip_unsupported: true,
        },
    )
    .unwrap();
    let el = read_external_loads(&dir.join("subject01_walk1_grf.xml")).unwrap();
    assert_eq!(el.forces.len(), 2);
    let grf = read_table(el.datafile.as_ref().unwrap()).unwrap();
    let loads = AppliedLoads::new(&model, &el, &grf, "grf").unwrap();
    (model, loads)
}

#[test]
fn walking_trial_moments_match_opensims_solver_at_the_same_kinematics() {
    let Some(dir) = common::data() else {
        return;
    };
    let (model, loads) = setup(&dir);
    let motion = motion_from_kinematics_table(
        &model,
        &common::fixture("id/kinematics.sto"),
        "kinematics.sto",
    )
    .unwrap();
    let ours = inverse_dynamics_of(&model, &motion, Some(&loads)).unwrap();
    let theirs = common::fixture("id/id_solver.sto");
    assert_eq!(theirs.time.len(), ours.time.len());
    let mut worst: f64 = 0.0;
    for (k, row) in ours.values.iter().enumerate() {
        let scale = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (c, coord) in model.coordinates.iter().enumerate() {
            let o = theirs.column(&coord.name).unwrap()[k];
            let e = (row[c] - o).abs() / scale;
            worst = worst.max(e);
            assert!(
                e < 1e-6,
                "t = {}: {} {} against {o}",
                ours.time[k],
                coord.name,
                row[c]
            );
        }
    }
    eprintln!("largest difference from OpenSim's solver: {worst:.1e} of the frame's largest force");
}

#[test]
fn the_whole_pipeline_is_near_opensims_tool() {
    let Some(dir) = common::data() else {
        return;
    };
    let (model, loads) = setup(&dir);
    let ik = common::fixture("opensim/subject01_walk1_ik.mot");
    let motion = motion_from_table(&model, &ik, "ik.mot", Some(6.0), None).unwrap();
    let ours = inverse_dynamics_of(&model, &motion, Some(&loads)).unwrap();
    let tool = common::fixture("id/id_tool.sto");
    let written = upright_lab::id::id_table(&ours);
    assert_eq!(
        written.labels, tool.names,
        "OpenSim's ID columns, in its order"
    );
    // Away from the trial's ends (where the two filters' padding differs), OpenSim's tool
    // and upright's pipeline give the same joint moments to a few percent of their range.
    for name in [
        "hip_flexion_r_moment",
        "knee_angle_r_moment",
        "ankle_angle_r_moment",
    ] {
        let c = ours.names.iter().position(|n| n == name).unwrap();
        let col = tool.column(name).unwrap();
        let range = col.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut ss = 0.0;
        let mut count = 0;
        for (k, &t) in ours.time.iter().enumerate() {
            if !(0.55..=1.45).contains(&t) {
                continue;
            }
            // The tool writes its own time grid: interpolate it linearly.
            let i = tool
                .time
                .partition_point(|&x| x <= t)
                .clamp(1, tool.time.len() - 1);
            let w = (t - tool.time[i - 1]) / (tool.time[i] - tool.time[i - 1]);
            let theirs = col[i - 1] + w * (col[i] - col[i - 1]);
            ss += (ours.values[k][c] - theirs).powi(2);
            count += 1;
        }
        let rms = (ss / count as f64).sqrt();
        eprintln!("{name}: RMS {rms:.2} N m against OpenSim's tool (range {range:.1})");
        assert!(
            rms < 0.05 * range,
            "{name}: RMS {rms} against a range of {range}"
        );
    }
}
