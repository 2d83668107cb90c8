//! upright's inverse kinematics of the Gait2354 walking trial against OpenSim 4.6's
//! InverseKinematicsTool on the same set-up (fixtures/opensim/, written by
//! tools/opensim-reference/run_ik.py): joint angles within 0.1° RMS per coordinate over
//! the trial, and each frame's marker RMS error within 1 % of OpenSim's or lower.

mod common;

use upright_analysis::process::read_trc;
use upright_lab::ik::{frames_in, read_setup, solve_trial, IkProblem};
use upright_lab::lsq::Options;
use upright_model::{read_file, ReadOptions};

#[test]
fn walking_trial_matches_opensim() {
    let Some(dir) = common::data() else {
        return;
    };
    let model = read_file(
        dir.join("ik_test_subject01_simbody.osim"),
        ReadOptions {
            skip_unsupported: true,
        },
    )
    .unwrap();
    let setup = read_setup(&dir.join("subject01_Setup_IK.xml")).unwrap();
    let trc = read_trc(&dir.join("subject01_walk1.trc")).unwrap();
    let problem = IkProblem::new(&model, &setup.tasks, &trc, "subject01_walk1.trc", None).unwrap();
    assert_eq!(problem.markers.len(), 31);
    let frames = frames_in(&trc, "trc", setup.time_range).unwrap();
    assert_eq!(frames.len(), 73);
    let r = solve_trial(&problem, &trc, &frames, Options::default(), |_, _| {});
    assert!(r.frames.iter().all(|f| f.converged));
    let theirs = common::fixture("opensim/subject01_walk1_ik.mot");
    assert_eq!(theirs.in_degrees, Some(true));
    let written = upright_lab::ik::output::motion_table(&r);
    assert_eq!(
        written.labels, theirs.names,
        "ik.mot has OpenSim's columns, in its order"
    );
    assert_eq!(theirs.time.len(), r.frames.len());
    let mut worst = (0.0, String::new());
    for (c, name) in r.coordinates.iter().enumerate() {
        let col = theirs
            .column(name)
            .unwrap_or_else(|| panic!("OpenSim has {name}"));
        let scale = if r.rotational[c] {
            1f64.to_degrees()
        } else {
            1.0
        };
        let ss: f64 = r
            .frames
            .iter()
            .zip(col)
            .map(|(f, o)| (f.q[c] * scale - o).powi(2))
            .sum();
        let rms = (ss / col.len() as f64).sqrt();
        // Translations in mm against the same 0.1 bar.
        let rms = if r.rotational[c] { rms } else { 1e3 * rms };
        if rms > worst.0 {
            worst = (rms, name.clone());
        }
        assert!(rms < 0.1, "{name}: {rms:.4} deg (or mm) RMS from OpenSim");
    }
    eprintln!(
        "largest RMS difference from OpenSim: {:.4} ({})",
        worst.0, worst.1
    );
    let errors = common::fixture("opensim/subject01_ik_marker_errors.sto");
    let rms_theirs = errors.column("marker_error_RMS").unwrap();
    for (f, o) in r.frames.iter().zip(rms_theirs) {
        let ours = f.rms_error();
        assert!(
            ours <= 1.01 * o,
            "t = {}: RMS {ours} against OpenSim's {o}",
            f.time
        );
    }
}
