//! A multi-start search gives the same result with one thread and with two, and lists
//! every start with its strategy.

use std::path::PathBuf;
use upright_study::prepare::{prepare, prepare_reusing};
use upright_study::search::search;
use upright_study::study::{Strategy, Study};

/// The nominal study on 10 intervals searched from two starts (the via guess and a
/// perturbation), solves cut at 150 iterations: determinism is the point, not convergence.
fn two_starts_on_ten_intervals(coarse_first: bool) -> Study {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../studies/sts_amputee_left.toml");
    let mut study = Study::read(&path).unwrap();
    study.mesh.as_mut().unwrap().intervals = 10;
    study.search.starts = 2;
    study.search.strategies = vec![Strategy::Via];
    study.search.coarse_first = coarse_first;
    study.solver.max_iterations = 150;
    study
}

#[test]
fn a_search_does_not_depend_on_its_threads() {
    let study = two_starts_on_ten_intervals(false);
    let p = prepare(&study, &[]).unwrap();
    let (a, sa) = search(&p, 1, &|_, _, _| {}, &|_, _, _| {}).unwrap();
    let (b, sb) = search(&p, 2, &|_, _, _| {}, &|_, _, _| {}).unwrap();
    let key = |s: &upright_study::output::SearchSummary| {
        let starts: Vec<_> = s
            .starts
            .iter()
            .map(|r| {
                (
                    r.index,
                    r.strategy.clone(),
                    r.status,
                    r.iterations,
                    r.objective.to_bits(),
                    r.optimum,
                )
            })
            .collect();
        (starts, s.best, s.optima)
    };
    assert_eq!(key(&sa), key(&sb), "timings apart, the same search");
    assert_eq!(a.objective.to_bits(), b.objective.to_bits());
    let names: Vec<&str> = sa.starts.iter().map(|r| r.strategy.as_str()).collect();
    assert_eq!(names, ["via", "perturbation"]);
    assert!(sa.starts.iter().all(|r| r.index < 2));
    let best = &sa.starts[sa.best];
    assert!(
        sa.starts
            .iter()
            .filter(|r| r.status.converged())
            .all(|r| r.objective >= best.objective - 1e-6 * best.objective.abs()),
        "{sa:?}"
    );
}

/// The `template` start passes through the template's seat-off posture: the trunk's lean
/// gained from sitting split 1:3 between the lumbar spine and the hips (La Trobe 2005,
/// data/normative/sts_template.toml), the knees at their sitting angle, at the template's
/// seat-off fraction; a search lists it by name and keeps the lower of the two starts.
#[test]
fn a_template_start_passes_through_the_published_seat_off_posture() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../studies/sts_amputee_left.toml");
    let mut study = Study::read(&path).unwrap();
    // 25 intervals: 51 rows, so the seat-off fraction 0.32 falls on row 16.
    study.mesh.as_mut().unwrap().intervals = 25;
    study.search.starts = 2;
    study.search.strategies = vec![Strategy::Via, Strategy::Template];
    study.search.coarse_first = false;
    let p = prepare(&study, &[]).unwrap();
    let template = p
        .template_path
        .as_ref()
        .expect("a template start builds its path");
    let (times, via) = &p.guess_path;
    assert_eq!(template.len(), times.len());
    let model = p.model();
    let i = |n: &str| model.dof_index(n).unwrap();
    let (sit, so) = (&template[0], &template[16]);
    assert!((times[16] / times.last().unwrap() - 0.32).abs() < 1e-12);
    let lean = |q: &[f64]| -(q[i("pelvis_tilt")] + q[i("lumbar")]);
    let change = 44.3f64.to_radians() - lean(sit);
    assert!(change > 0.0, "the trunk leans forward from sitting");
    assert!((so[i("lumbar")] - (sit[i("lumbar")] - 0.25 * change)).abs() < 1e-9);
    for s in ["_l", "_r"] {
        let (hip, knee) = (format!("hip_flexion{s}"), format!("knee_angle{s}"));
        assert!((so[i(&hip)] - (sit[i(&hip)] + 0.75 * change)).abs() < 1e-9);
        assert!((so[i(&knee)] - sit[i(&knee)]).abs() < 1e-9);
    }
    // The pelvis is free in the seat-off posture (found by free fall on the seat), so the
    // lean it ends with is the equilibrium's, not the template's 44.3 deg.
    eprintln!("template seat-off lean: {:.1} deg", lean(so).to_degrees());
    assert!(
        lean(so) > lean(sit),
        "the template leans forward from sitting"
    );
    // Not the study's own via posture (hips 95 deg, lumbar 45 deg of flexion).
    assert!((so[i("hip_flexion_l")] - via[16][i("hip_flexion_l")]).abs() > 0.05);
    // Both ends are the study's.
    assert_eq!(template[0], via[0]);
    assert_eq!(template.last(), via.last());

    // A short search on 8 intervals names both starts.
    study.mesh.as_mut().unwrap().intervals = 8;
    study.solver.max_iterations = 60;
    let p = prepare(&study, &[]).unwrap();
    let (_, s) = search(&p, 2, &|_, _, _| {}, &|_, _, _| {}).unwrap();
    let names: Vec<&str> = s.starts.iter().map(|r| r.strategy.as_str()).collect();
    assert_eq!(names, ["via", "template"]);
}

/// A strategy the search does not know is refused when the study is read, naming it and
/// the accepted ones.
#[test]
fn an_unknown_strategy_is_refused_with_the_accepted_names() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../studies/sts_amputee_left.toml");
    let text = std::fs::read_to_string(&path).unwrap().replace(
        "coarse_first = true",
        "coarse_first = true\nstrategies = [\"templat\"]",
    );
    let dir = std::env::temp_dir().join(format!("upright-strategy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.toml");
    std::fs::write(
        &file,
        text.replace(
            "\"../models/",
            &format!("\"{}/../../models/", env!("CARGO_MANIFEST_DIR")),
        ),
    )
    .unwrap();
    let e = Study::read(&file).unwrap_err().to_string();
    assert!(
        e.contains("bad.toml") && e.contains("templat") && e.contains("template"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A search's own problems (each start's, the coarse mesh's) reuse the postures the
/// study's set-up found by simulation: the same numbers, bit for bit, as a set-up from
/// scratch; a study whose postures differ is set up from scratch.
#[test]
fn a_problem_reusing_found_postures_equals_one_set_up_from_scratch() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../studies/sts_amputee_left.toml");
    let mut study = Study::read(&path).unwrap();
    study.mesh.as_mut().unwrap().intervals = 10;
    study.search.strategies = vec![Strategy::Via, Strategy::Template];
    let p = prepare(&study, &[]).unwrap();
    let mut coarse = p.study.clone();
    coarse.mesh.as_mut().unwrap().intervals = 5;
    let reused = prepare_reusing(&coarse, &p).unwrap();
    let scratch = prepare(&coarse, &[]).unwrap();
    assert!(reused.reused_postures && !scratch.reused_postures);
    assert_eq!(reused.task.q_start, scratch.task.q_start);
    assert_eq!(reused.task.q_end, scratch.task.q_end);
    assert_eq!(reused.guess_path, scratch.guess_path);
    assert_eq!(reused.template_path, scratch.template_path);
    assert_eq!(reused.guess.states, scratch.guess.states);
    // Other sitting angles: other postures, found again.
    let mut other = p.study.clone();
    let initial = &mut other.postures.as_mut().unwrap().initial;
    initial.lock.insert(
        "hip_flexion_l".into(),
        upright_study::study::Quantity::Text("65deg".into()),
    );
    initial.lock.insert(
        "hip_flexion_r".into(),
        upright_study::study::Quantity::Text("65deg".into()),
    );
    let reused = prepare_reusing(&other, &p).unwrap();
    let scratch = prepare(&other, &[]).unwrap();
    assert!(
        !reused.reused_postures,
        "other postures are simulated again"
    );
    assert_eq!(reused.task.q_start, scratch.task.q_start);
    assert_ne!(reused.task.q_start, p.task.q_start);
}

/// A start past its `iteration_budget` is given up: it ends `stopped`, marked as such,
/// and a budget spent on the coarse mesh leaves the fine solve no iteration. The count is
/// the solve's own, so the search is the same with one and two threads; a budget the
/// starts never reach changes nothing, to the bit.
#[test]
fn a_start_past_its_iteration_budget_is_given_up_the_same_way_on_any_threads() {
    let mut study = two_starts_on_ten_intervals(true);
    let key = |s: &upright_study::output::SearchSummary| {
        s.starts
            .iter()
            .map(|r| {
                (
                    r.status,
                    r.iterations,
                    r.coarse_iterations,
                    r.budget_spent,
                    r.objective.to_bits(),
                )
            })
            .collect::<Vec<_>>()
    };

    let free = prepare(&study, &[]).unwrap();
    let (_, unlimited) = search(&free, 2, &|_, _, _| {}, &|_, _, _| {}).unwrap();
    assert!(unlimited.starts.iter().all(|r| !r.budget_spent));
    assert!(
        unlimited
            .starts
            .iter()
            .all(|r| r.coarse_iterations.unwrap() > 10),
        "{unlimited:?}"
    );

    study.search.iteration_budget = Some(10);
    let tight = prepare(&study, &[]).unwrap();
    let (_, one) = search(&tight, 1, &|_, _, _| {}, &|_, _, _| {}).unwrap();
    let (_, two) = search(&tight, 2, &|_, _, _| {}, &|_, _, _| {}).unwrap();
    assert_eq!(
        key(&one),
        key(&two),
        "the budget counts iterations, not time"
    );
    for r in &one.starts {
        assert!(r.budget_spent, "{r:?}");
        assert_eq!(r.status, upright_ocp::SolveStatus::Stopped, "{r:?}");
        assert!(r.coarse_iterations.unwrap() <= 10, "{r:?}");
        assert_eq!(r.iterations, 0, "the coarse mesh spent the budget: {r:?}");
        assert_eq!(r.optimum, None);
    }

    study.search.iteration_budget = Some(100_000);
    let loose = prepare(&study, &[]).unwrap();
    let (_, roomy) = search(&loose, 2, &|_, _, _| {}, &|_, _, _| {}).unwrap();
    assert_eq!(
        key(&roomy),
        key(&unlimited),
        "a budget never reached changes nothing"
    );
}
