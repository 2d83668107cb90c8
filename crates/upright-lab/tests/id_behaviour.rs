//! Inverse dynamics with external loads on a pendulum whose answer is known by hand, and
//! the errors of set-ups and data that do not fit.

use std::path::PathBuf;
use upright_analysis::process::table::parse_table;
use upright_lab::id::{inverse_dynamics_of, motion_from_table};
use upright_lab::loads::{read_external_loads, AppliedLoads};
use upright_model::{parse_str, Model, ReadOptions};

/// A 2 kg point pendulum, 0.5 m below a pin at the ground origin (its angle `theta` about z).
fn pendulum() -> Model {
    let osim = r#"<OpenSimDocument Version="40000"><Model name="pendulum">
      <Ground name="ground"/>
      <BodySet><objects><Body name="bob">
        <mass>2</mass><mass_center>0 -0.5 0</mass_center><inertia>0 0 0 0 0 0</inertia>
      </Body></objects></BodySet>
      <JointSet><objects><PinJoint name="pin">
        <socket_parent_frame>/ground</socket_parent_frame>
        <socket_child_frame>/bodyset/bob</socket_child_frame>
        <coordinates><Coordinate name="theta"/></coordinates>
      </PinJoint></objects></JointSet>
    </Model></OpenSimDocument>"#;
    parse_str(osim, "pendulum.osim", ReadOptions::default()).unwrap()
}

struct Dir(PathBuf);

impl Dir {
    fn new(tag: &str) -> Self {
        let d = std::env::temp_dir().join(format!("upright-lab-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        Self(d)
    }
    fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.0).ok();
    }
}

const LOADS: &str = r#"<OpenSimDocument Version="40000"><ExternalLoads name="l"><objects>
  <ExternalForce name="push">
    <applied_to_body>bob</applied_to_body>
    <force_expressed_in_body>ground</force_expressed_in_body>
    <point_expressed_in_body>ground</point_expressed_in_body>
    <force_identifier>f_v</force_identifier>
    <point_identifier>f_p</point_identifier>
  </ExternalForce></objects>
  <datafile>push.mot</datafile></ExternalLoads></OpenSimDocument>"#;

/// A force data file: a horizontal push of `fx` N at the bob's centre (held at rest at 90
/// degrees, the bob is at (0.5, 0, 0)), over 0..1 s.
fn push(fx: f64) -> String {
    let mut s = String::from("push\nversion=1\nnRows=11\nnColumns=7\ninDegrees=no\nendheader\n");
    s.push_str("time\tf_vx\tf_vy\tf_vz\tf_px\tf_py\tf_pz\n");
    for k in 0..11 {
        s.push_str(&format!("{}\t{fx}\t0\t0\t0.5\t0\t0\n", k as f64 * 0.1));
    }
    s
}

/// The pendulum held still at 90 degrees (bob straight out along +x), over 0..1 s.
fn held() -> String {
    let mut s = String::from("held\nversion=1\nnRows=11\nnColumns=2\ninDegrees=yes\nendheader\n");
    s.push_str("time\ttheta\n");
    for k in 0..11 {
        s.push_str(&format!("{}\t90\n", k as f64 * 0.1));
    }
    s
}

#[test]
fn a_measured_force_enters_as_its_moment_about_the_joint() {
    let m = pendulum();
    let d = Dir::new("push");
    d.write("push.mot", &push(0.0));
    let setup = read_external_loads(&d.write("loads.xml", LOADS)).unwrap();
    let motion = motion_from_table(
        &m,
        &parse_table(&held(), "held.mot").unwrap(),
        "held.mot",
        None,
        None,
    )
    .unwrap();
    // Without loads: holding the bob out takes m g l = 2 * 9.80665 * 0.5 N m.
    let free = inverse_dynamics_of(&m, &motion, None).unwrap();
    assert_eq!(free.names, ["theta_moment"]);
    let mgl = 2.0 * 9.80665 * 0.5;
    assert!(
        (free.values[3][0] - mgl).abs() < 1e-9,
        "{}",
        free.values[3][0]
    );
    // An upward force of m g under the bob (expressed in ground) does that work instead;
    // a horizontal push through the pin's line does nothing.
    for (fx, fy, want) in [(0.0, 2.0 * 9.80665, 0.0), (50.0, 0.0, mgl)] {
        let text = push(fx).replace("\t0\t0\t0.5", &format!("\t{fy}\t0\t0.5"));
        let grf = parse_table(&text, "push.mot").unwrap();
        let loads = AppliedLoads::new(&m, &setup, &grf, "push.mot").unwrap();
        let r = inverse_dynamics_of(&m, &motion, Some(&loads)).unwrap();
        for row in &r.values {
            assert!((row[0] - want).abs() < 1e-9, "fx {fx} fy {fy}: {}", row[0]);
        }
    }
}

#[test]
fn forces_and_points_expressed_in_the_body_turn_with_it() {
    // At 90 degrees the bob's x axis points up (ground +y) and its -y axis out along +x:
    // a force of m g along the bob's x at the bob's (0, -0.5, 0) holds it up, whatever the
    // frame the data are in, so the joint needs no moment.
    let m = pendulum();
    let d = Dir::new("body");
    let text = LOADS
        .replace(
            "<force_expressed_in_body>ground",
            "<force_expressed_in_body>bob",
        )
        .replace(
            "<point_expressed_in_body>ground",
            "<point_expressed_in_body>bob",
        );
    let setup = read_external_loads(&d.write("loads.xml", &text)).unwrap();
    let mg = 2.0 * 9.80665;
    let data = push(mg).replace("\t0\t0\t0.5\t0\t0", "\t0\t0\t0\t-0.5\t0");
    let grf = parse_table(&data, "push.mot").unwrap();
    let loads = AppliedLoads::new(&m, &setup, &grf, "push.mot").unwrap();
    let motion = motion_from_table(
        &m,
        &parse_table(&held(), "held.mot").unwrap(),
        "held.mot",
        None,
        None,
    )
    .unwrap();
    let r = inverse_dynamics_of(&m, &motion, Some(&loads)).unwrap();
    for row in &r.values {
        assert!(row[0].abs() < 1e-9, "{}", row[0]);
    }
}

#[test]
fn data_without_the_named_columns_or_times_is_an_error() {
    let m = pendulum();
    let d = Dir::new("bad");
    let setup = read_external_loads(&d.write("loads.xml", LOADS)).unwrap();
    let grf = parse_table(&push(1.0).replace("f_vy", "g_vy"), "push.mot").unwrap();
    let e = AppliedLoads::new(&m, &setup, &grf, "push.mot")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("loads.xml:2:") && e.contains("'push'") && e.contains("'f_vy'"),
        "{e}"
    );
    let wrong_body = LOADS.replace("<applied_to_body>bob", "<applied_to_body>foot");
    let setup2 = read_external_loads(&d.write("loads2.xml", &wrong_body)).unwrap();
    let e = AppliedLoads::new(&m, &setup2, &parse_table(&push(1.0), "p").unwrap(), "p")
        .unwrap_err()
        .to_string();
    assert!(e.contains("'foot' is no body"), "{e}");
    // A motion longer than the force data.
    let long = held().replace("nRows=11", "nRows=12") + "1.5\t90\n";
    let motion = motion_from_table(
        &m,
        &parse_table(&long, "long.mot").unwrap(),
        "long.mot",
        None,
        None,
    )
    .unwrap();
    let loads = AppliedLoads::new(&m, &setup, &parse_table(&push(1.0), "p").unwrap(), "p").unwrap();
    let e = inverse_dynamics_of(&m, &motion, Some(&loads))
        .unwrap_err()
        .to_string();
    assert!(e.contains("only from 0 to 1 s"), "{e}");
    // A motion without the model's coordinate.
    let other = held().replace("theta", "phi");
    let e = motion_from_table(
        &m,
        &parse_table(&other, "o.mot").unwrap(),
        "o.mot",
        None,
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("o.mot has no column") && e.contains("theta"),
        "{e}"
    );
    let e = motion_from_table(
        &m,
        &parse_table(&held(), "h.mot").unwrap(),
        "h.mot",
        Some(400.0),
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("cut-off 400 Hz"), "{e}");
}
