//! Inverse kinematics on synthetic trials of the 10-DOF model (its OpenSim 4.6 re-save,
//! upright-model's fixture): markers placed by the model itself at known coordinates are
//! tracked back to those coordinates; missing markers, locked and clamped coordinates
//! and bad task sets behave as OpenSim's tool does, or fail with a clear message.

use std::fmt::Write as _;
use std::path::PathBuf;
use upright_analysis::process::{parse_trc, MarkerTable};
use upright_lab::ik::setup::MarkerTask;
use upright_lab::ik::{frames_in, read_tasks, solve_trial, IkProblem, TaskSet};
use upright_lab::lsq::Options;
use upright_model::dynamics::kinematics;
use upright_model::dynamics::marker_positions;
use upright_model::{read_file, Model, ReadOptions};

fn model() -> Model {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../upright-model/tests/fixtures/legacy/marker_tracking_10dof_v4.osim");
    read_file(p, ReadOptions::default()).unwrap()
}

/// Generalised coordinates of frame `k`: a smooth walk-like motion.
fn truth(m: &Model, k: usize) -> Vec<f64> {
    let t = k as f64 * 0.01;
    m.dof_names()
        .iter()
        .enumerate()
        .map(|(i, n)| match *n {
            "pelvis_tx" => 0.5 + 1.2 * t,
            "pelvis_ty" => 0.95 + 0.02 * (7.0 * t).sin(),
            _ => 0.3 * ((i as f64) + 5.0 * t).sin(),
        })
        .collect()
}

/// A `.trc` of the model's own markers at [`truth`], in mm; `blank(frame, marker)`
/// leaves a marker out.
fn trial(m: &Model, frames: usize, blank: impl Fn(usize, &str) -> bool) -> MarkerTable {
    let n = m.markers.len();
    let mut s = String::from("PathFileType\t4\t(X/Y/Z)\tsynthetic.trc\n");
    s.push_str("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n");
    let _ = writeln!(s, "100\t100\t{frames}\t{n}\tmm");
    s.push_str("Frame#\tTime");
    for mk in &m.markers {
        let _ = write!(s, "\t{}\t\t", mk.name);
    }
    s.push_str("\n\t");
    for i in 1..=n {
        let _ = write!(s, "\tX{i}\tY{i}\tZ{i}");
    }
    s.push_str("\n\n");
    for k in 0..frames {
        let q = truth(m, k);
        let z = vec![0.0; q.len()];
        let p = marker_positions(m, &kinematics(m, &q, &z, &z));
        let _ = write!(s, "{}\t{}", k + 1, k as f64 * 0.01);
        for (mk, x) in m.markers.iter().zip(&p) {
            if blank(k, &mk.name) {
                s.push_str("\t\t\t");
            } else {
                let _ = write!(s, "\t{}\t{}\t{}", 1e3 * x.x, 1e3 * x.y, 1e3 * x.z);
            }
        }
        s.push('\n');
    }
    parse_trc(&s, "synthetic.trc").unwrap()
}

fn all_markers(m: &Model) -> TaskSet {
    TaskSet {
        markers: m
            .markers
            .iter()
            .map(|k| MarkerTask {
                name: k.name.clone(),
                apply: true,
                weight: 1.0,
            })
            .collect(),
        coordinates: Vec::new(),
    }
}

fn dof_value(m: &Model, q_full: &[f64], name: &str) -> f64 {
    q_full[m.coordinate_index(name).unwrap()]
}

#[test]
fn markers_placed_by_the_model_give_back_its_coordinates() {
    let m = model();
    let data = trial(&m, 8, |_, _| false);
    let p = IkProblem::new(&m, &all_markers(&m), &data, "synthetic.trc", None).unwrap();
    let frames = frames_in(&data, "synthetic.trc", None).unwrap();
    let r = solve_trial(&p, &data, &frames, Options::default(), |_, _| {});
    for (k, f) in r.frames.iter().enumerate() {
        assert!(f.converged);
        for (name, v) in m.dof_names().iter().zip(truth(&m, k)) {
            let got = dof_value(&m, &f.q, name);
            assert!(
                (got - v).abs() < 1e-7,
                "frame {k} {name}: {got} against {v}"
            );
        }
        assert!(f.rms_error() < 1e-7, "frame {k}: {}", f.rms_error());
    }
}

#[test]
fn a_missing_marker_is_left_out_of_its_frames_and_counted() {
    let m = model();
    let lost = m.markers[3].name.clone();
    let data = trial(&m, 6, |k, n| n == lost && (k == 2 || k == 3));
    let p = IkProblem::new(&m, &all_markers(&m), &data, "synthetic.trc", None).unwrap();
    let frames = frames_in(&data, "synthetic.trc", None).unwrap();
    let r = solve_trial(&p, &data, &frames, Options::default(), |_, _| {});
    let at = r.markers.iter().position(|n| *n == lost).unwrap();
    assert_eq!(r.missing[at], 2);
    assert!(r.frames[2].marker_errors[at].is_none());
    assert!(r.frames[1].marker_errors[at].is_some());
    // The other markers still pin the pose.
    for (name, v) in m.dof_names().iter().zip(truth(&m, 2)) {
        assert!(
            (dof_value(&m, &r.frames[2].q, name) - v).abs() < 1e-6,
            "{name}"
        );
    }
}

#[test]
fn locked_coordinates_hold_and_clamped_ones_stay_in_range() {
    let mut m = model();
    let knee = m.coordinate_index("knee_angle_r").unwrap();
    m.coordinates[knee].locked = true;
    m.coordinates[knee].default_value = -0.2;
    let hip = m.coordinate_index("hip_flexion_l").unwrap();
    let data = trial(&model(), 3, |_, _| false);
    let hip_truth: Vec<f64> = (0..3)
        .map(|k| {
            truth(&m, k)[m
                .dof_names()
                .iter()
                .position(|n| *n == "hip_flexion_l")
                .unwrap()]
        })
        .collect();
    let cap = hip_truth.iter().copied().fold(f64::INFINITY, f64::min) - 0.05;
    m.coordinates[hip].clamped = true;
    m.coordinates[hip].range = [-1.0, cap];
    let p = IkProblem::new(&m, &all_markers(&m), &data, "synthetic.trc", None).unwrap();
    let frames = frames_in(&data, "synthetic.trc", None).unwrap();
    let r = solve_trial(&p, &data, &frames, Options::default(), |_, _| {});
    for f in &r.frames {
        assert_eq!(f.q[knee], -0.2, "the locked knee keeps its default");
        assert!(f.q[hip] <= cap, "the clamped hip stays in range");
        assert!(
            (f.q[hip] - cap).abs() < 1e-9,
            "and rests on its bound: {}",
            f.q[hip]
        );
    }
}

#[test]
fn bad_tasks_and_ranges_are_errors_naming_what_is_wrong() {
    let m = model();
    let data = trial(&m, 3, |_, _| false);
    let mut tasks = all_markers(&m);
    tasks.markers.push(MarkerTask {
        name: "Nowhere".into(),
        apply: true,
        weight: 1.0,
    });
    let e = IkProblem::new(&m, &tasks, &data, "synthetic.trc", None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("'Nowhere'") && e.contains("neither the model"),
        "{e}"
    );
    let e = frames_in(&data, "synthetic.trc", Some([5.0, 6.0]))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("5 to 6 s") && e.contains("from 0 to 0.02 s"),
        "{e}"
    );
    let dir = std::env::temp_dir().join(format!("upright-ik-tasks-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("tasks.xml");
    std::fs::write(
        &f,
        "<OpenSimDocument><IKTaskSet><objects>\n<IKMarkerTask name=\"A\"/>\n\
         <IKForceTask name=\"B\"/>\n</objects></IKTaskSet></OpenSimDocument>",
    )
    .unwrap();
    let e = read_tasks(&f).unwrap_err().to_string();
    assert!(
        e.contains("tasks.xml:3:") && e.contains("IKForceTask"),
        "{e}"
    );
    std::fs::write(
        &f,
        "<IKTaskSet><objects><IKCoordinateTask name=\"k\"><value_type>guess</value_type>\
         </IKCoordinateTask></objects></IKTaskSet>",
    )
    .unwrap();
    let e = read_tasks(&f).unwrap_err().to_string();
    assert!(
        e.contains("value_type 'guess'") && e.contains("manual_value"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
