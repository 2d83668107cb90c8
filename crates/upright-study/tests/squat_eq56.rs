//! The seed's eq.-5.6 squat-to-stand (five goals, section 5.2.5 end conditions) on a
//! coarse mesh: it converges; the tendon forces at both ends are the static postures';
//! excitations equal activations at the start; and two goals' reported values are
//! recomputed from the solution by Simpson's rule, independently of the integrand code.

use upright_model::dynamics::{center_of_mass, kinematics};
use upright_study::prepare::prepare;
use upright_study::study::Study;

mod common;

use common::repo;

/// ∫ f dt over Hermite-Simpson rows (knot, midpoint, knot, ...).
fn simpson(times: &[f64], f: &[f64]) -> f64 {
    (0..(times.len() - 1) / 2)
        .map(|i| {
            let (a, b) = (2 * i, 2 * i + 2);
            (times[b] - times[a]) / 6.0 * (f[a] + 4.0 * f[a + 1] + f[b])
        })
        .sum()
}

#[test]
fn eq56_study_holds_its_end_conditions_and_reports_its_goals() {
    if !common::shared_squat_model() {
        return;
    }
    let mut study = Study::read(&repo("studies/squat_to_stand_eq56.toml")).unwrap();
    study.mesh.as_mut().unwrap().intervals = 8;
    let p = prepare(&study, &[]).unwrap();
    let (start, end) = (&p.task.statics.start, &p.task.statics.end);
    let (Some(start), Some(end)) = (start, end) else {
        panic!("static postures at both ends");
    };
    let sol = p.solve(None, None).unwrap();
    assert!(sol.converged(), "{} after {}", sol.status, sol.iterations);
    let tr = sol.trajectory().unwrap();
    let m = p.model();
    let (n, nm) = (m.ndof(), m.muscles.len());
    let compliant = p.muscle().unwrap().compliant();
    assert_eq!(compliant.len(), nm);
    let last = tr.states.len() - 1;
    for (label, row, stat) in [("start", 0, start), ("end", last, end)] {
        for (j, &k) in compliant.iter().enumerate() {
            let f = tr.states[row][2 * n + nm + j];
            let want = stat.normalized_tendon_forces[k];
            assert!((f - want).abs() < 1e-9, "{label} muscle {k}: {f} vs {want}");
        }
        for d in 0..n {
            assert!(tr.states[row][n + d].abs() < 1e-9, "{label} speed {d}");
        }
    }
    for k in 0..nm {
        let (a, e) = (tr.states[0][2 * n + k], tr.controls[0][k]);
        assert!(
            (a - e).abs() < 1e-5,
            "muscle {k}: activation {a}, excitation {e}"
        );
    }
    // Goal values from the solution, against what the solve reports.
    let goal = |name: &str| {
        sol.terms
            .iter()
            .find(|t| t.name == name)
            .unwrap_or_else(|| panic!("goal {name} not reported"))
            .weighted
    };
    let names = [
        "squared_activations",
        "squared_tendon_forces",
        "com_base_of_support",
        "squared_accelerations",
        "squared_tendon_force_derivatives",
    ];
    let total: f64 = names.iter().map(|g| goal(g)).sum();
    assert!((total - sol.objective).abs() < 1e-9 * (1.0 + sol.objective));
    let acts: Vec<f64> = tr
        .states
        .iter()
        .map(|x| x[2 * n..2 * n + nm].iter().map(|a| a * a).sum())
        .collect();
    let want = 0.2 * simpson(&tr.times, &acts);
    let got = goal("squared_activations");
    assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
    let target = 0.5 * (-0.115 + 0.064);
    let com: Vec<f64> = tr
        .states
        .iter()
        .map(|x| {
            let z = vec![0.0; n];
            let kin = kinematics(m, &x[..n], &z, &z);
            (center_of_mass(m, &kin).position.x - target).powi(2)
        })
        .collect();
    let want = 0.2 * 1e2 * simpson(&tr.times, &com);
    let got = goal("com_base_of_support");
    assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
}

#[test]
fn eq56_goals_and_constraints_are_refused_by_the_torque_driven_pipeline() {
    let dir = std::env::temp_dir().join(format!("upright-eq56-refuse-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = std::fs::read_to_string(repo("studies/sts_amputee_left.toml")).unwrap();
    let models = repo("models");
    let text = src.replace("\"../models", &format!("\"{}", models.display()))
        + "\n[[goals]]\ntype = \"squared-activations\"\nweight = 1.0\n";
    let file = dir.join("bad.toml");
    std::fs::write(&file, text).unwrap();
    let study = Study::read(&file).unwrap();
    let e = match upright_study::prepare::prepare(&study, &[]) {
        Err(e) => e,
        Ok(_) => panic!("a muscle goal on a torque-driven study was accepted"),
    };
    assert!(
        e.contains("squared-activations") && e.contains("control-effort, squared-accelerations"),
        "{e}"
    );
}
