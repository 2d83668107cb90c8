//! A multi-start search gives the same result with one thread and with two, and lists
//! every start with its strategy.

use std::path::PathBuf;
use upright_study::prepare::prepare;
use upright_study::search::search;
use upright_study::study::Study;

#[test]
fn a_search_does_not_depend_on_its_threads() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../studies/sts_amputee_left.toml");
    let mut study = Study::read(&path).unwrap();
    study.mesh.as_mut().unwrap().intervals = 10;
    study.search.starts = 2;
    study.search.strategies = vec!["via".into()];
    study.search.coarse_first = false;
    // Determinism is the point, not convergence: keep the solves short.
    study.solver.max_iterations = 150;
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
