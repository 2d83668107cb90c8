use super::*;
use crate::goal::AnyGoal;
use upright_model::{read_file, ReadOptions};
use upright_scalar::Scalar;

fn model() -> Model {
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/sts_amputee_left.osim");
    read_file(p, ReadOptions::default()).unwrap()
}

/// The temporary folder of the tests' tables.
fn folder() -> PathBuf {
    std::env::temp_dir().join(format!("upright-state-tracking-{}", std::process::id()))
}

/// A reference table in a temporary file (named for its test); its path.
fn table(name: &str, text: &str) -> PathBuf {
    std::fs::create_dir_all(folder()).unwrap();
    let p = folder().join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Removes a test's tables.
fn done(files: &[&PathBuf]) {
    for f in files {
        std::fs::remove_file(f).ok();
    }
    std::fs::remove_dir(folder()).ok();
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
        speeds: None,
        in_degrees: None,
        time_offset: 0.0,
        lowpass_hz: None,
        allow_unused_columns: false,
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
        assert_eq!((b.span.from, b.span.to), (0.0, 2.0));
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
        done(&[&g.reference]);
    }
}

#[test]
fn speeds_track_the_derivative_of_the_reference() {
    let m = model();
    let knee = m.dof_index("knee_angle_r").unwrap();
    let mut g = goal(table("speeds.sto", &motion(false)));
    g.speeds = Some(true);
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
    done(&[&g.reference]);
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
    // The value against the f64 spline of the same samples (another code path).
    let x: Vec<f64> = (0..41).map(|k| 0.05 * k as f64).collect();
    let spline = |f: fn(f64) -> f64| {
        let y: Vec<f64> = x.iter().map(|&v| f(v)).collect();
        CubicSpline::new(&x, &y).unwrap().eval(t).0
    };
    let (knee_ref, hip_ref) = (spline(f64::sin), spline(f64::cos));
    let want = (0.4 - knee_ref).powi(2) + hip_ref.powi(2);
    assert!(
        (d.value() - want).abs() < 1e-13,
        "{} against {want}",
        d.value()
    );
    assert!((d.eps - fd).abs() < 1e-6, "{} against {fd}", d.eps);
    done(&[&g.reference]);
}

#[test]
fn bad_input_names_the_file_the_key_and_what_is_accepted() {
    let m = model();
    let ok = table("ok.sto", &motion(false));
    let mut g = goal(ok.clone());
    g.weights.insert("no_such".into(), 1.0);
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("`weights.\"no_such\"`") && e.contains("knee_angle_r"),
        "{e}"
    );

    let mut g = goal(ok.clone());
    g.weights.insert("lumbar".into(), 2.0);
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("ok.sto") && e.contains("`lumbar`'s value") && e.contains("no column"),
        "{e}"
    );

    let none = table(
        "none.sto",
        "x\nendheader\ntime\tfoo\n0\t1\n1\t2\n2\t3\n3\t4\n",
    );
    let mut g = goal(none.clone());
    g.allow_unused_columns = true;
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("none.sto") && e.contains("no column names a coordinate"),
        "{e}"
    );
    // Without the allowance the unused column is named.
    let e = goal(none.clone()).bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("none.sto") && e.contains(": foo;") && e.contains("allow_unused_columns"),
        "{e}"
    );
    // A misspelt path is not silently dropped.
    let typo = table(
        "typo.sto",
        "x\ninDegrees=no\nendheader\ntime\tknee_angle_r\t/jointset/knee_r/knee_angl_r/value\n0\t1\t1\n1\t2\t2\n2\t3\t3\n3\t4\t4\n",
    );
    let e = goal(typo.clone()).bind(&context(&m)).unwrap_err();
    assert!(e.contains("/jointset/knee_r/knee_angl_r/value"), "{e}");
    // A CSV must say its angles' unit; a .sto's header and the key must agree.
    let csv = table("angles.csv", "time,knee_angle_r\n0,10\n1,20\n2,30\n3,40\n");
    let e = goal(csv.clone()).bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("angles.csv") && e.contains("`in_degrees = true`"),
        "{e}"
    );
    let mut g = goal(csv.clone());
    g.in_degrees = Some(true);
    let b = g.bind(&context(&m)).unwrap();
    assert!((b.tracked[0].at(1.0) - 20f64.to_radians()).abs() < 1e-12);
    let mut g = goal(ok.clone());
    g.in_degrees = Some(true);
    let e = g.bind(&context(&m)).unwrap_err();
    assert!(
        e.contains("inDegrees=no") && e.contains("`in_degrees` = true"),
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

    let mut g = goal(ok.clone());
    g.time_offset = f64::NAN;
    assert!(g.check().unwrap_err().contains("`time_offset` = NaN"));

    let parsed: Result<AnyGoal, _> = toml::from_str(
        "type = \"state-tracking\"\nweight = 1\nreference = \"a.sto\"\nspeed = true\n",
    );
    assert!(parsed.unwrap_err().to_string().contains("speed"));
    done(&[&ok, &none, &typo, &csv]);
}

#[test]
fn speed_columns_are_tracked_in_their_units_with_their_own_weights() {
    let m = model();
    let knee = m.dof_index("knee_angle_r").unwrap();
    // Values and speeds in degrees and deg/s, the motion starting 0.5 s into the table.
    let mut text = String::from(
        "r\ninDegrees=yes\nendheader\ntime\t/jointset/knee_r/knee_angle_r/value\t/jointset/knee_r/knee_angle_r/speed\n",
    );
    for k in 0..41 {
        let t = 0.05 * k as f64;
        text.push_str(&format!("{t}\t{}\t{}\n", 10.0 * t, 10.0));
    }
    let f = table("speed_columns.sto", &text);
    let mut g = goal(f.clone());
    g.time_offset = 0.5;
    g.weights
        .insert("/jointset/knee_r/knee_angle_r/speed".into(), 0.25);
    let b = g.bind(&context(&m)).unwrap();
    assert_eq!((b.span.from, b.span.to), (-0.5, 1.5));
    let signals: Vec<(Signal, f64)> = b.tracked.iter().map(|s| (s.signal, s.weight)).collect();
    assert_eq!(signals, vec![(Signal::Value, 1.0), (Signal::Speed, 0.25)]);
    let mut q = vec![0.0; m.ndof()];
    let mut u = vec![0.0; m.ndof()];
    // Motion time 0.3 s is table time 0.8 s: 8 degrees, 10 deg/s.
    q[knee] = 8f64.to_radians() + 0.1;
    u[knee] = 10f64.to_radians() - 0.2;
    let got = integrand(&g, &b, &m, 0.3, &q, &u);
    let want = 0.1f64.powi(2) + 0.25 * 0.2f64.powi(2);
    assert!((got - want).abs() < 1e-12, "{got} against {want}");
    // `speeds = false` leaves the speed column out, on purpose (no unused-column error).
    g.speeds = Some(false);
    assert_eq!(g.bind(&context(&m)).unwrap().tracked.len(), 1);
    done(&[&f]);
}

#[test]
fn a_filtered_reference_is_smoother_than_the_raw_one() {
    let m = model();
    let knee = m.dof_index("knee_angle_r").unwrap();
    // sin t with a 0.05 rad alternating jitter, sampled at 20 Hz.
    let mut text = String::from("x\ninDegrees=no\nendheader\ntime\tknee_angle_r\n");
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
