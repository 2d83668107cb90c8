use super::*;
use crate::goal::AnyGoal;
use upright_model::{read_file, ReadOptions};
use upright_scalar::Scalar;

fn model() -> Model {
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/sts_amputee_left.osim");
    read_file(p, ReadOptions::default()).unwrap()
}

/// A reference table in a fresh temporary file; its path.
fn table(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("upright-state-tracking-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `knee_angle_r = sin t` and `hip_flexion_r = cos t` (degrees when `deg`), 41 rows.
fn motion(deg: bool) -> String {
    let f = if deg {
        180.0 / std::f64::consts::PI
    } else {
        1.0
    };
    let mut s = format!(
        "ref\nversion=1\ninDegrees={}\nendheader\ntime\tknee_angle_r\t/jointset/hip_r/hip_flexion_r/value\n",
        if deg { "yes" } else { "no" }
    );
    for k in 0..41 {
        let t = 0.05 * k as f64;
        s.push_str(&format!("{t}\t{}\t{}\n", t.sin() * f, t.cos() * f));
    }
    s
}

fn goal(reference: PathBuf) -> StateTracking {
    StateTracking {
        weight: 1.0,
        scale: 1.0,
        reference,
        weights: BTreeMap::new(),
        default_weight: 1.0,
        speeds: false,
        lowpass_hz: None,
    }
}

fn context(m: &Model) -> GoalContext<'_> {
    GoalContext {
        model: m,
        controls: &[],
        control_kind: "actuator",
    }
}

/// The integrand at time `t` with the coordinates and speeds `q`, `u`.
fn integrand(g: &StateTracking, b: &References, m: &Model, t: f64, q: &[f64], u: &[f64]) -> f64 {
    let point = GoalPoint {
        model: m,
        time: t,
        q,
        speeds: u,
        accelerations: u,
        effort_controls: &[],
        muscles: None,
        control_rates: None,
    };
    g.integrand(b, &point)
}

#[test]
fn integrand_is_the_weighted_squared_distance_to_the_splined_reference() {
    let m = model();
    let (knee, hip) = (
        m.dof_index("knee_angle_r").unwrap(),
        m.dof_index("hip_flexion_r").unwrap(),
    );
    for deg in [false, true] {
        let mut g = goal(table(&format!("m{deg}.sto"), &motion(deg)));
        g.weights.insert("hip_flexion_r".into(), 3.0);
        let b = g.bind(&context(&m)).unwrap();
        assert_eq!(b.tracked.len(), 2, "only the columns the table holds");
        assert_eq!(b.span, (0.0, 2.0));
        let mut q = vec![0.0; m.ndof()];
        let u = vec![0.0; m.ndof()];
        q[knee] = 0.3;
        q[hip] = -0.2;
        let t: f64 = 0.737;
        // The spline of 41 samples of sin and cos is within 1e-6 of them.
        let want = (0.3 - t.sin()).powi(2) + 3.0 * (-0.2 - t.cos()).powi(2);
        let got = integrand(&g, &b, &m, t, &q, &u);
        assert!((got - want).abs() < 1e-5, "deg {deg}: {got} against {want}");
        // At the samples the reference is the table's value.
        let at = integrand(&g, &b, &m, 0.5, &q, &u);
        let exact = (0.3 - 0.5f64.sin()).powi(2) + 3.0 * (-0.2 - 0.5f64.cos()).powi(2);
        assert!((at - exact).abs() < 1e-12, "{at} against {exact}");
    }
}

#[test]
fn speeds_track_the_derivative_of_the_reference() {
    let m = model();
    let knee = m.dof_index("knee_angle_r").unwrap();
    let mut g = goal(table("speeds.sto", &motion(false)));
    g.speeds = true;
    g.weights.insert("hip_flexion_r".into(), 0.0);
    let b = g.bind(&context(&m)).unwrap();
    assert_eq!(b.tracked.len(), 2, "the knee's value and speed");
    let t: f64 = 1.3;
    let mut q = vec![0.0; m.ndof()];
    let mut u = vec![0.0; m.ndof()];
    q[knee] = t.sin();
    u[knee] = t.cos() + 0.1;
    let got = integrand(&g, &b, &m, t, &q, &u);
    assert!((got - 0.01).abs() < 1e-4, "{got}");
}

#[test]
fn the_integrand_is_the_same_in_dual_numbers_and_its_time_derivative_is_exact() {
    use num_dual::Dual64;
    let m = model();
    let knee = m.dof_index("knee_angle_r").unwrap();
    let g = goal(table("dual.sto", &motion(false)));
    let b = g.bind(&context(&m)).unwrap();
    let mut q = vec![Dual64::from_re(0.0); m.ndof()];
    q[knee] = Dual64::from_re(0.4);
    let u = vec![Dual64::from_re(0.0); m.ndof()];
    let t = 0.91;
    let point = GoalPoint {
        model: &m,
        time: Dual64::from_re(t).derivative(),
        q: &q,
        speeds: &u,
        accelerations: &u,
        effort_controls: &[],
        muscles: None,
        control_rates: None,
    };
    let d = g.integrand(&b, &point);
    let qf: Vec<f64> = q.iter().map(|v| v.re).collect();
    let uf = vec![0.0; m.ndof()];
    let h = 1e-6;
    let fd = (integrand(&g, &b, &m, t + h, &qf, &uf) - integrand(&g, &b, &m, t - h, &qf, &uf))
        / (2.0 * h);
    assert_eq!(d.value(), integrand(&g, &b, &m, t, &qf, &uf));
    assert!((d.eps - fd).abs() < 1e-6, "{} against {fd}", d.eps);
}

#[test]
fn bad_input_names_the_file_the_key_and_what_is_accepted() {
    let m = model();
    let ok = table("ok.sto", &motion(false));
    let mut g = goal(ok.clone());
    g.weights.insert("no_such".into(), 1.0);
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("`weights.no_such`") && e.contains("knee_angle_r"),
        "{e}"
    );

    let mut g = goal(ok.clone());
    g.weights.insert("lumbar".into(), 2.0);
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("ok.sto") && e.contains("no column for `lumbar`"),
        "{e}"
    );

    let g = goal(table(
        "none.sto",
        "x\nendheader\ntime\tfoo\n0\t1\n1\t2\n2\t3\n3\t4\n",
    ));
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("none.sto") && e.contains("no column names a coordinate"),
        "{e}"
    );

    let g = goal(PathBuf::from("/no/such/file.sto"));
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(e.contains("/no/such/file.sto"), "{e}");

    let mut g = goal(ok.clone());
    g.lowpass_hz = Some(100.0);
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("`lowpass_hz` = 100") && e.contains("10 Hz"),
        "{e}"
    );

    let mut g = goal(ok.clone());
    g.default_weight = -1.0;
    assert!(g.check().unwrap_err().contains("`default_weight` = -1"));

    let parsed: Result<AnyGoal, _> = toml::from_str(
        "type = \"state-tracking\"\nweight = 1\nreference = \"a.sto\"\nspeed = true\n",
    );
    assert!(parsed.unwrap_err().to_string().contains("speed"));
}

#[test]
fn a_filtered_reference_is_smoother_than_the_raw_one() {
    let m = model();
    let knee = m.dof_index("knee_angle_r").unwrap();
    // sin t with a 0.05 rad alternating jitter, sampled at 20 Hz.
    let mut text = String::from("x\nendheader\ntime\tknee_angle_r\n");
    for k in 0..41 {
        let t = 0.05 * k as f64;
        let jitter = if k % 2 == 0 { 0.05 } else { -0.05 };
        text.push_str(&format!("{t}\t{}\n", t.sin() + jitter));
    }
    let raw = goal(table("jitter.sto", &text));
    let mut smooth = raw.clone();
    smooth.lowpass_hz = Some(3.0);
    let q = vec![0.0; m.ndof()];
    let u = q.clone();
    let (br, bs) = (
        raw.bind(&context(&m)).unwrap(),
        smooth.bind(&context(&m)).unwrap(),
    );
    let err = |b: &References| -> f64 {
        (10..30)
            .map(|k| {
                let t = 0.05 * k as f64;
                (b.tracked[0].at(t) - t.sin()).abs()
            })
            .fold(0.0, f64::max)
    };
    assert!(err(&br) > 0.049, "the raw spline passes through the jitter");
    assert!(err(&bs) < 0.01, "filtered: {}", err(&bs));
    assert_eq!(br.tracked[0].dof, knee);
    let _ = integrand(&smooth, &bs, &m, 1.0, &q, &u);
}
