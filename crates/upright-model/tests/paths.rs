//! Muscle path lengths and moment arms against OpenSim 4.6: fixtures made by
//! `tools/opensim-reference/make_path_fixtures.py` (60 random poses per shared model).
//!
//! Every comparison is absolute, 1e-6 m (moment arms about rotational coordinates in m):
//! - a muscle whose path has no `PathWrap`, or whose wraps OpenSim left off the path at
//!   that pose: our length and moment arms against `getLength` and `computeMomentArm`
//!   (with a moving point on a rotated offset frame, where `computeMomentArm` is not the
//!   derivative of OpenSim's own length, against central differences of `getLength`);
//! - a muscle with wraps: against the fixture's exact-geodesic reference (OpenSim's body
//!   and wrap-object poses, closed-form shortest path with OpenSim's wrap decisions,
//!   moment arms by central differences), after checking that the reference wrapped the
//!   same objects in the same order as OpenSim and (one wrap) put the tangent points
//!   where OpenSim does seen along the cylinder axis, where OpenSim is exact. OpenSim's own wrapped values are approximate
//!   (see the script); we check that a single-wrap path is never longer than OpenSim's
//!   (the geodesic is the shortest), that a two-wrap path matches the length of OpenSim's
//!   own final path from fresh wrap-point locations, and report how far OpenSim's values
//!   are.

mod common;

use serde_json::Value;
use std::path::Path;
use upright_model::path::{moment_arms, PathPointKind, PathValues};
use upright_model::{read_file, Model, ReadOptions};

const TOL: f64 = 1e-6;

#[derive(Default)]
struct Worst {
    rows: Vec<(String, f64, String)>,
}

impl Worst {
    fn note(&mut self, what: &str, err: f64, at: String) {
        match self.rows.iter_mut().find(|(w, _, _)| w == what) {
            Some(row) => {
                if err > row.1 {
                    row.1 = err;
                    row.2 = at;
                }
            }
            None => self.rows.push((what.to_string(), err, at)),
        }
    }
}

fn load(fixture: &str) -> Option<(Model, Value)> {
    let path = common::fixtures().join(fixture);
    let data: Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("fixture")).expect("json");
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let model_path = repo.join(data["source"].as_str().expect("source"));
    if !model_path.exists() {
        eprintln!(
            "\n*** SKIPPED {fixture}: {} not found ***\n",
            model_path.display()
        );
        return None;
    }
    let model = read_file(&model_path, ReadOptions::default()).expect("model loads");
    Some((model, data))
}

fn num(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

/// True if the muscle's path has a `MovingPathPoint` on a frame rotated in its body.
fn moving_on_rotated_frame(muscle: &upright_model::muscle::Muscle) -> bool {
    muscle
        .path
        .points
        .iter()
        .any(|p| matches!(&p.kind, PathPointKind::Moving { frame, .. } if !frame.r.is_identity()))
}

fn compare(fixture: &str) -> Option<Worst> {
    let (model, data) = load(fixture)?;
    let dofs = model.dof_names();
    let names: Vec<&str> = data["independent_coordinates"]
        .as_array()
        .expect("coordinates")
        .iter()
        .map(|v| v.as_str().expect("name"))
        .collect();
    assert_eq!(names.len(), dofs.len(), "same generalised coordinates");
    let poses = data["poses"].as_array().expect("poses");
    assert!(poses.len() >= 50, "at least 50 poses");
    let mut worst = Worst::default();
    let (mut straight, mut wrapped) = (0, 0);
    for (k, pose) in poses.iter().enumerate() {
        let q: Vec<f64> = dofs.iter().map(|n| num(&pose["q"][*n])).collect();
        let u: Vec<f64> = dofs.iter().map(|n| num(&pose["u"][*n])).collect();
        let vals = PathValues::new(&model, &q, &u);
        if k == 0 {
            // The generic (Dual<S>) moment arms agree with the chunked f64 evaluation.
            let generic = moment_arms(&model, &q);
            for (a, b) in generic.iter().zip(&vals.moment_arms) {
                for (x, y) in a.iter().zip(b) {
                    assert!((x - y).abs() < 1e-13);
                }
            }
        }
        for (m, muscle) in model.muscles.iter().enumerate() {
            let rec = &pose["muscles"][muscle.name.as_str()];
            let at = format!("{} pose {k}", muscle.name);
            let ours_l = vals.lengths[m];
            // Lengthening speed is the moment arms against the speeds.
            let speed: f64 = -(0..q.len())
                .map(|i| vals.moment_arms[m][i] * u[i])
                .sum::<f64>();
            assert!((vals.speeds[m] - speed).abs() < 1e-12, "{at}: speed");
            let os_l = num(&rec["length"]);
            let os_r: Vec<f64> = dofs.iter().map(|n| num(&rec["moment_arms"][*n])).collect();
            let has_wraps = !muscle.path.wraps.is_empty();
            let os_wrapped = has_wraps && rec["wraps_active"].as_u64().expect("wraps") > 0;
            let os_v = num(&rec["speed"]);
            let dot = |r: &Value| -> f64 {
                -dofs
                    .iter()
                    .zip(&u)
                    .map(|(n, ui)| num(&r[*n]) * ui)
                    .sum::<f64>()
            };
            if !os_wrapped {
                straight += 1;
                let e = (ours_l - os_l).abs();
                assert!(e <= TOL, "{at}: length ours {ours_l} OpenSim {os_l}");
                worst.note("length vs OpenSim", e, at.clone());
                // Speeds against getLengtheningSpeed, moving points on rotated frames
                // included (OpenSim's point velocities are right there).
                let ours_v = vals.speeds[m];
                let e = (ours_v - os_v).abs();
                assert!(e <= TOL, "{at}: speed ours {ours_v} OpenSim {os_v}");
                worst.note("speed vs OpenSim (m/s)", e, at.clone());
                // OpenSim's computeMomentArm is not the derivative of its own length for
                // a moving point on a rotated offset frame (see the script): there the
                // reference is central differences of OpenSim's length.
                let rotated = moving_on_rotated_frame(muscle);
                for (i, n) in dofs.iter().enumerate() {
                    let ours = vals.moment_arms[m][i];
                    if rotated {
                        let fd = num(&rec["fd_moment_arms"][*n]);
                        let e = (ours - fd).abs();
                        assert!(e <= TOL, "{at}: moment arm about {n}: ours {ours} FD {fd}");
                        worst.note("moment arm vs OpenSim length FD", e, at.clone());
                        let off = (ours - os_r[i]).abs();
                        worst.note("|moment arm - computeMomentArm| rot.", off, at.clone());
                        continue;
                    }
                    let e = (ours - os_r[i]).abs();
                    assert!(
                        e <= TOL,
                        "{at}: moment arm about {n}: ours {ours} OpenSim {}",
                        os_r[i]
                    );
                    worst.note("moment arm vs OpenSim", e, at.clone());
                    if let Some(fd) = rec["fd_moment_arms"][*n].as_f64() {
                        // Unrotated moving points: computeMomentArm and differences agree.
                        worst.note(
                            "moment arm vs OpenSim length FD",
                            (ours - fd).abs(),
                            at.clone(),
                        );
                    }
                }
            }
            if has_wraps {
                // The reference's wraps are OpenSim's: the same wraps in the same order,
                // and (with one wrap) the same tangent points seen along the axis.
                assert_eq!(rec["same_wraps"].as_bool(), Some(true), "{at}: other wraps");
                if let Some(e) = rec["tangent_xy_error"].as_f64() {
                    if muscle.path.wraps.len() == 1 {
                        assert!(e <= 1e-12, "{at}: tangent points {e:e} from OpenSim's");
                        worst.note("ref tangent points vs OpenSim", e, at.clone());
                    }
                }
                let g_l = num(&rec["geodesic_length"]);
                let e = (ours_l - g_l).abs();
                assert!(e <= TOL, "{at}: length ours {ours_l} geodesic {g_l}");
                worst.note("length vs geodesic ref", e, at.clone());
                for (i, n) in dofs.iter().enumerate() {
                    let g = num(&rec["geodesic_moment_arms"][*n]);
                    let e = (vals.moment_arms[m][i] - g).abs();
                    assert!(
                        e <= TOL,
                        "{at}: moment arm about {n}: ours {} geodesic {g}",
                        vals.moment_arms[m][i]
                    );
                    worst.note("moment arm vs geodesic ref", e, at.clone());
                }
            }
            if has_wraps {
                let g_v = dot(&rec["geodesic_moment_arms"]);
                let e = (vals.speeds[m] - g_v).abs();
                assert!(
                    e <= TOL,
                    "{at}: speed ours {} geodesic {g_v}",
                    vals.speeds[m]
                );
                worst.note("speed vs geodesic ref (m/s)", e, at.clone());
            }
            if os_wrapped {
                wrapped += 1;
                worst.note(
                    "|speed - OpenSim| wrapped (m/s)",
                    (vals.speeds[m] - os_v).abs(),
                    at.clone(),
                );
                let dl = os_l - ours_l;
                if muscle.path.wraps.len() == 1 {
                    assert!(dl >= -1e-9, "{at}: shorter than the shortest path");
                    worst.note("OpenSim longer (1 wrap)", dl, at.clone());
                } else {
                    worst.note("|OpenSim - ours| (2 wraps)", dl.abs(), at.clone());
                    // OpenSim's own final path, from fresh wrap-point locations (its
                    // getLength mixes cached ones): the same path as ours.
                    let cp = num(&rec["current_path_length"]);
                    let e = (cp - ours_l).abs();
                    assert!(e <= TOL, "{at}: ours {ours_l} OpenSim's final path {cp}");
                    worst.note("OpenSim final path (2 wraps)", e, at.clone());
                }
                let what = if muscle.path.wraps.len() == 1 {
                    "|moment arm - OpenSim| (1 wrap)"
                } else {
                    "|moment arm - OpenSim| (2 wraps)"
                };
                for (ours, theirs) in vals.moment_arms[m].iter().zip(&os_r) {
                    worst.note(what, (ours - theirs).abs(), at.clone());
                }
            }
        }
    }
    eprintln!(
        "{fixture}: {} poses, {straight} muscle-poses straight in OpenSim, {wrapped} wrapped",
        poses.len()
    );
    for (w, e, at) in &worst.rows {
        eprintln!("  {w:<32} {e:.2e}  ({at})");
    }
    Some(worst)
}

#[test]
fn gait_2d_paths_match_opensim() {
    // Conditional and moving path points, no wraps.
    compare("paths_2D_gait.json");
}

#[test]
fn squat_to_stand_paths_match_opensim() {
    // Cylinder wraps, a patella moved by a coupled coordinate, a SimmSpline knee.
    compare("paths_squatToStand_3dof9musc.json");
}

#[test]
fn verification_model_paths_match_opensim() {
    // Synthetic: moving and conditional points on rotated offset frames, a wrap range,
    // +x / -x / all quadrants on cylinders at 3-D angles, two wraps on one path.
    compare("paths_verification.json");
}
