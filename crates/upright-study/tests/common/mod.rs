//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// A path of the repository.
pub fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
}

/// Whether the shared squat model is beside the checkout. When it is not, the test says
/// it skipped; with `UPRIGHT_REQUIRE_SHARED` set (as `.ci/run` does when the shared models
/// are there) a missing model fails the test instead, so that a wrong path cannot
/// silently skip it.
pub fn shared_squat_model() -> bool {
    let path = repo("../shared/models/squatToStand_3dof9musc.osim");
    if path.exists() {
        return true;
    }
    assert!(
        std::env::var_os("UPRIGHT_REQUIRE_SHARED").is_none(),
        "{} not found, and UPRIGHT_REQUIRE_SHARED is set",
        path.display()
    );
    eprintln!("SKIPPED: shared squat model {} not found", path.display());
    false
}

/// The nominal amputee study on 10 intervals, full mesh only, and its optimum: the
/// starting point of the tracking goals' tests (which then track what it reached).
pub fn nominal_on_ten_intervals() -> (
    upright_study::study::Study,
    upright_study::prepare::Prepared,
    upright_ocp::Solution,
) {
    let mut study =
        upright_study::study::Study::read(&repo("studies/sts_amputee_left.toml")).unwrap();
    study.mesh.as_mut().unwrap().intervals = 10;
    study.search.coarse_first = false;
    let p = upright_study::prepare::prepare(&study, &[]).unwrap();
    let first = p.solve(None, None).unwrap();
    assert!(first.converged(), "{}", first.status);
    (study, p, first)
}

/// `∫ f dt` by Hermite-Simpson quadrature on the grid of `sol` (mesh points and
/// midpoints), `f(k)` the integrand at grid point `k`.
pub fn hermite_simpson(sol: &upright_ocp::Solution, f: impl Fn(usize) -> f64) -> f64 {
    let times = &sol.trajectory().expect("a converged solution").times;
    let mesh = sol.mesh_points();
    let (mut sum, mut k) = (0.0, 0);
    while k + 2 < times.len() {
        assert!(
            mesh[k] && !mesh[k + 1] && mesh[k + 2],
            "Hermite-Simpson grid"
        );
        let h = times[k + 2] - times[k];
        sum += h / 6.0 * (f(k) + 4.0 * f(k + 1) + f(k + 2));
        k += 2;
    }
    sum
}
