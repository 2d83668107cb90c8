//! The nominal sit-to-stand prediction on a coarse mesh: convergence and what the
//! results must satisfy (issue 5's checks), from the files written.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use upright_model::dynamics::{inverse_dynamics, ForceSet};
use upright_model::{read_file, ReadOptions};
use upright_study::output::Summary;
use upright_study::prepare::prepare;
use upright_study::results::write_results;
use upright_study::study::{solve_posture, Study};

fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
}

/// Columns of a CSV file by header name.
fn read_csv(path: &Path) -> HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols: HashMap<String, Vec<f64>> = header.iter().map(|h| (h.clone(), vec![])).collect();
    for l in lines {
        for (h, v) in header.iter().zip(l.split(',')) {
            cols.get_mut(h).unwrap().push(v.parse().unwrap());
        }
    }
    cols
}

#[test]
fn nominal_amputee_study_on_a_coarse_mesh() {
    let mut study = Study::read(&repo("studies/sts_amputee_left.toml")).unwrap();
    study.mesh.as_mut().unwrap().intervals = 10;
    let p = prepare(&study, &[]).unwrap();
    let sol = p.solve(None, None).unwrap();
    let dir = std::env::temp_dir().join(format!("upright-predict-test-{}", std::process::id()));
    let summary = write_results(&dir, &p, &sol).unwrap();
    assert!(
        sol.converged(),
        "status {} after {} iterations",
        sol.status,
        sol.iterations
    );
    let back = Summary::read(&dir.join("summary.json")).unwrap();
    assert_eq!(back.status, upright_ocp::SolveStatus::Optimal);
    assert!(back.converged);
    assert_eq!(back.peaks.len(), 2, "amputated and intact");
    assert!((back.objective - summary.objective).abs() < 1e-9);

    // End postures equal the equilibrium postures (found here again, independently of
    // the prediction's set-up); the pelvis's horizontal end position is free.
    let raw = read_file(study.model_path(), ReadOptions::default()).unwrap();
    let mut model = raw.clone();
    study
        .prosthesis
        .as_ref()
        .unwrap()
        .apply(&mut model)
        .unwrap();
    let q0 = solve_posture(&model, &study.postures.as_ref().unwrap().initial).unwrap();
    let q1 = solve_posture(&model, &study.postures.as_ref().unwrap().end).unwrap();
    let traj = sol.reached();
    let n = model.ndof();
    let free = model.dof_index("pelvis_tx").unwrap();
    let (first, last) = (&traj.states[0], traj.states.last().unwrap());
    for i in 0..n {
        assert!(
            (first[i] - q0[i]).abs() < 1e-6,
            "start {}: {} vs {}",
            model.dof_names()[i],
            first[i],
            q0[i]
        );
        if i != free {
            assert!(
                (last[i] - q1[i]).abs() < 1e-6,
                "end {}: {} vs {}",
                model.dof_names()[i],
                last[i],
                q1[i]
            );
        }
        assert!(
            first[n + i].abs() < 1e-8 && last[n + i].abs() < 1e-8,
            "speed of {} at the ends",
            model.dof_names()[i]
        );
    }

    // The sphere-force bounds hold at every mesh point (and midpoint), in newtons.
    let pm = p.model();
    let na = pm.actuators.len();
    for (k, t) in traj.times.iter().enumerate() {
        let (x, c) = (&traj.states[k], &traj.controls[k]);
        let id = inverse_dynamics(
            pm,
            &x[..n],
            &x[n..],
            &c[na..],
            Some(&c[..na]),
            ForceSet::default(),
        );
        for name in ["IF1", "IF5", "PF1", "PF5"] {
            let i = pm
                .contacts
                .iter()
                .position(|cp| pm.spheres[cp.sphere].name == name)
                .unwrap();
            let f = id.contact.pairs[i].total().y;
            assert!(
                (3.0 - 1e-3..=500.0 + 1e-3).contains(&f),
                "{name} at t = {t}: {f} N"
            );
        }
    }

    // The seat lets go and stays clear: after seat-off (plus one mesh interval) the seat
    // carries nothing.
    let ts = read_csv(&dir.join("timeseries.csv"));
    let seat_off = back.seat_off_time.expect("a seat-off");
    let duration = *traj.times.last().unwrap();
    assert!(
        seat_off > 0.05 * duration && seat_off < 0.9 * duration,
        "seat-off at {seat_off}"
    );
    assert!(
        ts["seat_bw"][0] > 0.3,
        "sitting on the seat at the start: {}",
        ts["seat_bw"][0]
    );
    for (t, s) in ts["time"].iter().zip(&ts["seat_bw"]) {
        if *t > seat_off + duration / 10.0 {
            assert!(
                s.abs() < 1e-3,
                "seat force {s} BW at t = {t} after seat-off at {seat_off}"
            );
        }
    }

    // Joint moments reported = actuator + passive: the prosthetic ankle is its spring-damper
    // alone, each actuated joint its actuator's torque plus the joint's passive moment
    // (Anderson's double exponential, models/README.md, recomputed here from its table).
    let pros = study.prosthesis.as_ref().unwrap();
    for (k, _) in ts["time"].iter().enumerate() {
        let th = ts["ankle_angle_l_deg"][k].to_radians();
        let om = traj.states[k][n + model.dof_index("ankle_angle_l").unwrap()];
        let want = -pros.stiffness * th - pros.damping * om;
        let got = ts["ankle_angle_l_moment_Nm"][k];
        assert!(
            (got - want).abs() < 1e-6 * (1.0 + want.abs()),
            "prosthetic ankle: {got} vs {want}"
        );
        for (a, act) in pm.actuators.iter().enumerate() {
            let coord = &pm.coordinates[act.coordinate].name;
            let q = traj.states[k][model.dof_index(coord).unwrap()];
            let key = coord.trim_end_matches("_l").trim_end_matches("_r");
            let (k1, k2, k3, k4, th1, th2) = match key {
                "hip_flexion" => (-2.44, 5.05, 1.51, -21.88, -0.6981, 1.81),
                "knee_angle" => (-6.09, 33.94, 11.03, -11.33, -2.4, 0.13),
                "ankle_angle" => (-2.03, 38.11, 0.18, -12.12, -0.74, 0.52),
                "lumbar" => (-0.35, 30.72, 0.25, -20.36, -0.5235987755982988, 0.17),
                other => panic!("no passive moment for {other}"),
            };
            let passive = k1 * (k2 * (q - th2)).exp() + k3 * (k4 * (q - th1)).exp();
            let want = traj.controls[k][a] * act.optimal_force + passive;
            let got = ts[&format!("{coord}_moment_Nm")][k];
            assert!(
                (got - want).abs() < 1e-6 * (1.0 + want.abs()),
                "{coord}: {got} vs {want}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
