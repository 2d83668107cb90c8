//! The `state-tracking` goal in a prediction: its term is its definition, recomputed
//! from the solution (Hermite-Simpson quadrature of the weighted squared distances to
//! the splined reference, speeds included), and a study names its reference relative to
//! the study file.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use upright_analysis::process::read_table;
use upright_analysis::process::spline::CubicSpline;
use upright_model::coordinate::MotionType;
use upright_problem::goal::state_tracking::StateTracking;
use upright_problem::goal::AnyGoal;
use upright_problem::Formulation;
use upright_study::prepare::prepare;
use upright_study::study::Study;

mod common;

#[test]
fn the_tracking_term_is_its_definition_recomputed_from_the_solution() {
    let (mut study, p, first) = common::nominal_on_ten_intervals();
    let model = p.transcription.ocp().functions().model().clone();
    let names = model.dof_names();

    // The reference: the first optimum's coordinates in degrees and metres, shifted by
    // 2 degrees (angles) so that tracking it costs something, as a motion file.
    let tr = first.trajectory().unwrap();
    let rotational: Vec<bool> = names
        .iter()
        .map(|n| {
            let c = model.coordinate_index(n).unwrap();
            model.coordinates[c].motion == MotionType::Rotational
        })
        .collect();
    let mut text = String::from("reference\nversion=1\ninDegrees=yes\nendheader\ntime");
    for n in &names {
        text.push('\t');
        text.push_str(n);
    }
    text.push('\n');
    for (t, x) in tr.times.iter().zip(&tr.states) {
        write!(text, "{t}").unwrap();
        for (j, r) in rotational.iter().enumerate() {
            let v = if *r { x[j].to_degrees() + 2.0 } else { x[j] };
            write!(text, "\t{v}").unwrap();
        }
        text.push('\n');
    }
    let dir = std::env::temp_dir().join(format!("upright-tracking-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let reference = dir.join("reference.mot");
    std::fs::write(&reference, &text).unwrap();

    let mut weights = BTreeMap::new();
    weights.insert("pelvis_tx".to_string(), 0.0);
    weights.insert("lumbar".to_string(), 4.0);
    study.goals.push(AnyGoal::StateTracking(StateTracking {
        weight: 50.0,
        scale: 1.0,
        reference: reference.clone(),
        weights: weights.clone(),
        default_weight: 1.0,
        speeds: Some(true),
        in_degrees: None,
        time_offset: 0.0,
        lowpass_hz: None,
        allow_unused_columns: false,
    }));
    let p = prepare(&study, &[]).unwrap();
    let sol = p.solve(Some(tr), None).unwrap();
    assert!(sol.converged(), "{}", sol.status);
    let term = sol.term("state_tracking").expect("a state_tracking term");

    // The definition, from the table read again and the solution's grid.
    let table = read_table(&reference).unwrap();
    let s = sol.trajectory().unwrap();
    let n = names.len();
    let integrand = |k: usize| -> f64 {
        let mut sum = 0.0;
        for (j, name) in names.iter().enumerate() {
            let w = weights.get(*name).copied().unwrap_or(1.0);
            if w == 0.0 {
                continue;
            }
            let f = if rotational[j] {
                1f64.to_radians()
            } else {
                1.0
            };
            let y: Vec<f64> = table.column(name).unwrap().iter().map(|v| v * f).collect();
            let (r, dr) = CubicSpline::new(&table.time, &y).unwrap().eval(s.times[k]);
            sum += w * ((s.states[k][j] - r).powi(2) + (s.states[k][n + j] - dr).powi(2));
        }
        sum
    };
    let want = common::hermite_simpson(&sol, integrand);
    assert!(want > 1e-3, "the shifted reference costs something: {want}");
    assert!(
        (term - want).abs() <= 1e-9 * want,
        "term {term} against the definition {want}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_study_names_its_reference_relative_to_the_study_file() {
    let dir = std::env::temp_dir().join(format!("upright-tracking-rel-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("data")).unwrap();
    let text = std::fs::read_to_string(common::repo("studies/sts_amputee_left.toml"))
        .unwrap()
        .replace(
            "../models/",
            &format!("{}/", common::repo("models").display()),
        )
        + "\n[[goals]]\ntype = \"state-tracking\"\nweight = 1.0\nreference = \"data/ik.mot\"\n";
    let file = dir.join("study.toml");
    std::fs::write(&file, text).unwrap();
    let study = Study::read(&file).unwrap();
    let Some(AnyGoal::StateTracking(g)) = study.goals.last() else {
        panic!("the last goal is the tracking goal");
    };
    assert_eq!(g.reference, dir.join("data/ik.mot"));
    // Preparing names the missing file.
    let e = prepare(&study, &[]).unwrap_err();
    assert!(e.contains("data/ik.mot"), "{e}");
    // A reference shorter than the motion is refused with both spans.
    std::fs::write(
        dir.join("data/ik.mot"),
        "r\ninDegrees=yes\nendheader\ntime\tlumbar\n0\t-30\n0.5\t-40\n1.0\t-20\n1.2\t-10\n",
    )
    .unwrap();
    let e = prepare(&study, &[]).unwrap_err();
    assert!(
        e.contains("data/ik.mot covers t = 0 to 1.2 s") && e.contains("0 to 1.5 s"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
