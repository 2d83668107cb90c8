//! Model files in OpenSim's layouts before 4.0 (document versions 20303 and 30000) read as
//! the same model as OpenSim 4.6's own re-save of them (`tests/fixtures/legacy/*_v4.osim`,
//! written by `tools/opensim-reference/upgrade_models.py`): the same summary (what `model
//! info --json` prints, file names and line numbers aside), and the same body poses, marker
//! positions, mass matrix and inverse dynamics at random states, to 1e-12.

mod common;

use upright_model::dynamics::marker_positions;
use upright_model::dynamics::{inverse_dynamics, kinematics, mass_matrix, ForceSet};
use upright_model::report::summary;
use upright_model::{parse_str, read_file, Model, ModelError, ReadOptions};

const PAIRS: [(&str, &str); 3] = [
    ("gait2354/gait2354_simbody.osim", "gait2354_simbody_v4.osim"),
    (
        "gait2354/ik_test_subject01_simbody.osim",
        "ik_test_subject01_simbody_v4.osim",
    ),
    (
        "marker_tracking_10dof/subject01.osim",
        "marker_tracking_10dof_v4.osim",
    ),
];

/// A small deterministic generator (the states need only be spread, not good random).
struct Lcg(u64);

impl Lcg {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn summary_json(m: &Model) -> serde_json::Value {
    let mut v = serde_json::to_value(summary(m)).unwrap();
    let o = v.as_object_mut().unwrap();
    o.remove("file");
    // Skipped elements carry line numbers of their own file.
    for u in o["unsupported"].as_array_mut().unwrap() {
        u.as_object_mut().unwrap().remove("line");
    }
    v
}

fn close(a: f64, b: f64, what: &str) {
    let tol = 1e-12 * (1.0 + a.abs().max(b.abs()));
    assert!((a - b).abs() <= tol, "{what}: {a} against {b}");
}

fn pair(old: &str, new: &str) -> Option<(Model, Model)> {
    let data = common::shared_data()?;
    let opts = ReadOptions::default();
    let a = read_file(data.join(old), opts).unwrap_or_else(|e| panic!("{old}: {e}"));
    let b = read_file(common::fixtures().join("legacy").join(new), opts)
        .unwrap_or_else(|e| panic!("{new}: {e}"));
    Some((a, b))
}

#[test]
fn old_files_give_the_same_summary_as_their_upgrade() {
    for (old, new) in PAIRS {
        let Some((a, b)) = pair(old, new) else {
            return;
        };
        assert_eq!(summary_json(&a), summary_json(&b), "{old} against {new}");
        // The generic gait2354 model has an empty MarkerSet; the other two have markers.
        let markers = if old.contains("gait2354_simbody") {
            0
        } else {
            39
        };
        assert_eq!(a.markers.len(), markers, "{old}");
    }
}

#[test]
fn old_files_give_the_same_kinematics_and_dynamics_as_their_upgrade() {
    let mut rng = Lcg(20303);
    for (old, new) in PAIRS {
        let Some((a, b)) = pair(old, new) else {
            return;
        };
        assert_eq!(a.dof_names(), b.dof_names(), "{old}");
        let n = a.ndof();
        for state in 0..24 {
            let q: Vec<f64> = a
                .dofs()
                .iter()
                .map(|&c| {
                    let [lo, hi] = a.coordinates[c].range;
                    rng.uniform(lo.max(-2.0), hi.min(2.0))
                })
                .collect();
            let u: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let du: Vec<f64> = (0..n).map(|_| rng.uniform(-5.0, 5.0)).collect();
            let (ka, kb) = (kinematics(&a, &q, &u, &du), kinematics(&b, &q, &u, &du));
            for (i, body) in a.bodies.iter().enumerate() {
                let j = b.body_index(&body.name).expect("same bodies");
                let (pa, pb) = (ka.bodies[i].pose, kb.bodies[j].pose);
                for k in 0..3 {
                    let what = format!("{old} state {state} body {}", body.name);
                    close(pa.p.to_array()[k], pb.p.to_array()[k], &what);
                    close(
                        ka.bodies[i].a.to_array()[k],
                        kb.bodies[j].a.to_array()[k],
                        &what,
                    );
                    for l in 0..3 {
                        close(pa.r.m[k][l], pb.r.m[k][l], &what);
                    }
                }
            }
            let (ma, mb) = (marker_positions(&a, &ka), marker_positions(&b, &kb));
            for (i, m) in a.markers.iter().enumerate() {
                let j = b.marker_index(&m.name).expect("same markers");
                for k in 0..3 {
                    let what = format!("{old} state {state} marker {}", m.name);
                    close(ma[i].to_array()[k], mb[j].to_array()[k], &what);
                }
            }
            let (mma, mmb) = (mass_matrix(&a, &q), mass_matrix(&b, &q));
            let set = ForceSet::default();
            let ida = inverse_dynamics(&a, &q, &u, &du, None, set).generalized_forces;
            let idb = inverse_dynamics(&b, &q, &u, &du, None, set).generalized_forces;
            for r in 0..n {
                close(ida[r], idb[r], &format!("{old} state {state} ID {r}"));
                for c in 0..n {
                    close(
                        mma[r][c],
                        mmb[r][c],
                        &format!("{old} state {state} M {r} {c}"),
                    );
                }
            }
        }
    }
}

/// A pendulum in the 3.x layout, with `extra` inside its joint.
fn old_pendulum(extra: &str, parent: &str) -> String {
    format!(
        r#"<OpenSimDocument Version="30000"><Model name="p"><BodySet><objects>
  <Body name="ground"><mass>0</mass><Joint/></Body>
  <Body name="bob"><mass>1</mass><mass_center>0 -0.5 0</mass_center>
    <inertia_xx>0.1</inertia_xx><inertia_yy>0.2</inertia_yy><inertia_zz>0.3</inertia_zz>
    <Joint><PinJoint name="pin">
      <parent_body>{parent}</parent_body>
      <location_in_parent>0 1 0</location_in_parent>
      <orientation_in_parent>0 0 0.5</orientation_in_parent>
      <location>0 0.1 0</location><orientation>0 0 0</orientation>
      <CoordinateSet><objects><Coordinate name="theta"/></objects></CoordinateSet>
      {extra}
    </PinJoint></Joint>
  </Body></objects></BodySet>
  <MarkerSet><objects><Marker name="tip"><body>bob</body><location>0 -1 0</location></Marker></objects></MarkerSet>
</Model></OpenSimDocument>"#
    )
}

#[test]
fn an_old_pendulum_reads_with_its_frames_inertia_and_marker() {
    let m = parse_str(
        &old_pendulum("", "ground"),
        "p.osim",
        ReadOptions::default(),
    )
    .unwrap();
    assert_eq!(m.bodies.len(), 2);
    assert_eq!(m.bodies[1].inertia.m[2][2], 0.3);
    // OpenSim's upgrade keeps six significant digits of the old inertia scalars.
    let text = old_pendulum("", "ground").replace("0.3</inertia_zz>", "0.123456789</inertia_zz>");
    let m6 = parse_str(&text, "p.osim", ReadOptions::default()).unwrap();
    assert_eq!(m6.bodies[1].inertia.m[2][2], 0.123457);
    // A scalar the body leaves out is OpenSim's unit default (checked with OpenSim 4.6:
    // a 3.x body giving only inertia_xx and inertia_zz has moments (xx, 1, zz)).
    let text = old_pendulum("", "ground").replace("<inertia_yy>0.2</inertia_yy>", "");
    let m1 = parse_str(&text, "p.osim", ReadOptions::default()).unwrap();
    assert_eq!(m1.bodies[1].inertia.m[1][1], 1.0);
    assert_eq!(m1.bodies[1].inertia.m[0][0], 0.1);
    assert_eq!(m.ndof(), 1);
    // At theta = 0 the marker is 1.1 m below the joint frame's origin along its -y
    // axis, which is turned 0.5 rad about z from ground's; the joint is 1 m up.
    let k = kinematics(&m, &[0.0], &[0.0], &[0.0]);
    let p = marker_positions(&m, &k)[0];
    close(p.x, 1.1 * 0.5f64.sin(), "marker x");
    close(p.y, 1.0 - 1.1 * 0.5f64.cos(), "marker y");
}

#[test]
fn an_old_joint_naming_no_body_or_reversed_is_an_error_naming_it() {
    let e = parse_str(
        &old_pendulum("", "nowhere"),
        "p.osim",
        ReadOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, ModelError::NotFound { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("p.osim:") && text.contains("nowhere"),
        "{text}"
    );
    let e = parse_str(
        &old_pendulum("<reverse>true</reverse>", "ground"),
        "p.osim",
        ReadOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("reverse") && e.contains("pin"), "{e}");
}
