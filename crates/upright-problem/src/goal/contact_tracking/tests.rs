use super::*;
use upright_model::{read_file, Model, ReadOptions};

fn model() -> Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/sts_amputee_left.osim");
    read_file(p, ReadOptions::default()).unwrap()
}

fn context(m: &Model) -> GoalContext<'_> {
    GoalContext {
        model: m,
        controls: &[],
        control_kind: "actuator",
    }
}

/// An ExternalLoads set-up and its data in a temporary folder named `name`; the set-up.
fn setup(name: &str, datafile: Option<&str>, data: &str) -> PathBuf {
    setup_in(name, datafile, data, "ground")
}

/// The same with the force expressed in `frame`.
fn setup_in(name: &str, datafile: Option<&str>, data: &str, frame: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "upright-contact-unit-{}-{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("grf.mot"), data).unwrap();
    let datafile = datafile.map_or(String::new(), |d| format!("<datafile>{d}</datafile>"));
    let xml = format!(
        "<?xml version=\"1.0\"?><OpenSimDocument Version=\"40000\"><ExternalLoads name=\"grf\"><objects>\
         <ExternalForce name=\"right\"><applied_to_body>calcn_r</applied_to_body>\
         <force_expressed_in_body>{frame}</force_expressed_in_body>\
         <point_expressed_in_body>ground</point_expressed_in_body>\
         <force_identifier>r_v</force_identifier></ExternalForce>\
         </objects>{datafile}</ExternalLoads></OpenSimDocument>"
    );
    let p = dir.join("grf.xml");
    std::fs::write(&p, xml).unwrap();
    p
}

/// The point at time `t` in pose `q` at rest (`zeros`: a zero per coordinate).
fn at_rest<'a>(m: &'a Model, t: f64, q: &'a [f64], zeros: &'a [f64]) -> GoalPoint<'a, f64> {
    GoalPoint {
        model: m,
        time: t,
        q,
        speeds: zeros,
        accelerations: zeros,
        effort_controls: &[],
        muscles: None,
        control_rates: None,
    }
}

const DATA: &str = "grf\ninDegrees=no\nendheader\ntime\tr_vx\tr_vy\tr_vz\n0\t1\t300\t0\n0.5\t2\t310\t0\n1\t3\t320\t0\n1.5\t4\t330\t0\n";

fn goal(external_loads: PathBuf) -> ContactTracking {
    ContactTracking {
        weight: 1.0,
        scale: 1.0,
        external_loads,
        groups: vec![ContactGroup {
            spheres: vec!["IF1".into(), "IF5".into()],
            force: "right".into(),
            alternative_bodies: vec![],
        }],
        projection: Projection::None,
        projection_vector: None,
        time_offset: 0.0,
    }
}

#[test]
fn projections_keep_the_asked_part_of_the_error() {
    let e = Vec3::new(3.0, 4.0, 12.0);
    let mut m = Measured::default();
    assert_eq!(m.projected_square(e), 169.0);
    m.projection = (Projection::Vector, [0.0, 1.0, 0.0]);
    assert_eq!(m.projected_square(e), 16.0);
    m.projection = (Projection::Plane, [0.0, 0.0, 1.0]);
    assert_eq!(m.projected_square(e), 25.0);
}

#[test]
fn the_integrand_is_the_squared_error_of_the_summed_spheres_over_the_weight() {
    let m = model();
    let f = setup("integrand", Some("grf.mot"), DATA);
    let mut g = goal(f.clone());
    g.projection = Projection::Vector;
    g.projection_vector = Some([0.0, 3.0, 0.0]);
    let b = g.bind(&context(&m)).unwrap();
    assert_eq!((b.span.from, b.span.to), (0.0, 1.5));
    // The sitting default pose with the pelvis lowered into the floor's reach.
    let mut q = m.default_q();
    q[m.dof_index("pelvis_ty").unwrap()] -= 0.003;
    let zeros = vec![0.0; q.len()];
    let point = at_rest(&m, 0.5, &q, &zeros);
    let kin = kinematics(&m, &q, &zeros, &zeros);
    let c = contact_forces(&m, &kin);
    let fy: f64 = ["IF1", "IF5"]
        .iter()
        .map(|s| c.pairs[m.contact_index(s).unwrap()].total().y)
        .sum();
    assert!(fy > 50.0, "the spheres bear weight in this pose: {fy} N");
    let want = (fy - 310.0).powi(2) / (m.total_mass() * 9.80665);
    let got = g.integrand(&b, &point);
    assert!(
        (got - want).abs() < 1e-9 * want.max(1.0),
        "{got} against {want}"
    );
    std::fs::remove_dir_all(f.parent().unwrap()).ok();
}

#[test]
fn bad_input_names_the_file_the_key_and_what_is_accepted() {
    let m = model();
    let f = setup("bad", Some("grf.mot"), DATA);
    let mut g = goal(f.clone());
    g.groups[0].force = "left".into();
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("`groups[0].force` = \"left\"") && e.contains("it has: right"),
        "{e}"
    );

    let mut g = goal(f.clone());
    g.groups[0].spheres.push("XX9".into());
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("no contact pair or sphere `XX9`") && e.contains("contact_IF1 (IF1)"),
        "{e}"
    );

    // A pair named twice, by sphere and by force path.
    let mut g = goal(f.clone());
    g.groups[0].spheres.push("/forceset/contact_IF1".into());
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(e.contains("`contact_IF1` a second time"), "{e}");

    // Spheres on a body the force is not applied to.
    let mut g = goal(f.clone());
    g.groups[0].spheres = vec!["PF1".into()];
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("prosthetic_foot_l") && e.contains("applied_to_body 'calcn_r'"),
        "{e}"
    );
    g.groups[0].alternative_bodies = vec!["/bodyset/prosthetic_foot_l".into()];
    assert!(g.bind(&context(&m)).is_ok());

    // A disabled force is named as disabled.
    let off = setup("disabled", Some("grf.mot"), DATA);
    let xml = std::fs::read_to_string(&off).unwrap().replace(
        "<applied_to_body>",
        "<appliesForce>false</appliesForce><applied_to_body>",
    );
    std::fs::write(&off, xml).unwrap();
    let e = goal(off.clone()).bind(&context(&m)).unwrap_err();
    assert!(e.contains("disables that ExternalForce"), "{e}");
    std::fs::remove_dir_all(off.parent().unwrap()).ok();

    let no_data = setup("nodata", None, DATA);
    let e = goal(no_data.clone()).bind(&context(&m)).unwrap_err();
    assert!(e.contains("names no <datafile>"), "{e}");

    let short = setup("column", Some("grf.mot"), &DATA.replace("r_vz", "r_vw"));
    let e = goal(short.clone()).bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("grf.mot") && e.contains("no column `r_vz`"),
        "{e}"
    );

    let mut g = goal(f.clone());
    g.projection = Projection::Plane;
    assert!(g.check().unwrap_err().contains("needs `projection_vector`"));
    g.projection_vector = Some([0.0, 0.0, 0.0]);
    assert!(g.check().unwrap_err().contains("non-zero length"));
    g.groups.clear();
    assert!(g.check().unwrap_err().contains("at least one"));
    for p in [f, no_data, short] {
        std::fs::remove_dir_all(p.parent().unwrap()).ok();
    }
}

#[test]
fn a_force_expressed_in_a_body_is_rotated_into_ground() {
    let m = model();
    let f = setup_in("frame", Some("grf.mot"), DATA, "/bodyset/pelvis");
    let g = goal(f.clone());
    let b = g.bind(&context(&m)).unwrap();
    assert_eq!(b.groups[0].expressed_in, m.body_index("pelvis"));
    // The pelvis tilted 90 degrees: its x axis points up, its y axis backwards.
    let mut q = m.default_q();
    q[m.dof_index("pelvis_tilt").unwrap()] = std::f64::consts::FRAC_PI_2;
    q[m.dof_index("pelvis_ty").unwrap()] = 5.0;
    let zeros = vec![0.0; q.len()];
    let point = at_rest(&m, 0.0, &q, &zeros);
    // Off the floor, the spheres bear nothing: the error is the measured force, (1, 300, 0)
    // in the pelvis, (-300, 1, 0) in ground.
    let got = g.integrand(&b, &point) * m.total_mass() * 9.80665;
    assert!((got - (300.0f64.powi(2) + 1.0)).abs() < 1e-6, "{got}");
    let mut g = goal(f.clone());
    g.projection = Projection::Vector;
    g.projection_vector = Some([1.0, 0.0, 0.0]);
    let b = g.bind(&context(&m)).unwrap();
    let got = g.integrand(&b, &point) * m.total_mass() * 9.80665;
    assert!(
        (got - 300.0f64.powi(2)).abs() < 1e-6,
        "ground x is the pelvis's -y: {got}"
    );
    std::fs::remove_dir_all(f.parent().unwrap()).ok();
}
