//! Issue 15's quality bar on the nominal left and right amputee predictions, on a mesh
//! as coarse as keeps it true (25 intervals, each solved on 12 first as the studies
//! ask): no coordinate on a bound for more than 2 % of the motion, lumbar and pelvis
//! inside their cited ranges, hip flexion rising above its sitting value before
//! seat-off, the seat at most 1.1 BW, each foot under 1 BW, the centre of mass moving
//! forward, the intact foot's peak above the prosthetic one's, and the left and right
//! models giving nearly the same motion. Read from the plausibility block the prediction
//! writes (its definitions are tested in `output::plausibility`).

use std::path::PathBuf;
use upright_study::output::plausibility::Check;
use upright_study::output::Summary;
use upright_study::prepare::prepare;
use upright_study::results::write_results;
use upright_study::search::search;
use upright_study::study::Study;

fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
}

fn predict(file: &str) -> Summary {
    let mut study = Study::read(&repo(file)).unwrap();
    study.mesh.as_mut().unwrap().intervals = 25;
    assert!(
        study.search.coarse_first,
        "{file} solves on a coarse mesh first"
    );
    let p = prepare(&study, &[]).unwrap();
    let (sol, _) = search(&p, 1, &|_, _, _| {}, &|_, _, _| {}).unwrap();
    assert!(
        sol.converged(),
        "{file}: {} after {} its",
        sol.status,
        sol.iterations
    );
    let dir = std::env::temp_dir().join(format!(
        "upright-quality-{}-{}",
        std::process::id(),
        file.replace('/', "_")
    ));
    let s = write_results(&dir, &p, &sol).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    s
}

fn check<'a>(s: &'a Summary, quantity: &str, at: Option<&str>) -> &'a Check {
    let p = s.plausibility.as_ref().expect("a plausibility block");
    p.checks
        .iter()
        .find(|c| c.quantity == quantity && (at.is_none() || c.at.as_deref() == at))
        .unwrap_or_else(|| panic!("no check {quantity} {at:?}: {:?}", p.checks))
}

fn bar(s: &Summary, amputated: &str, intact: &str) {
    let v = |q: &str| check(s, q, None).value[0];
    assert!(
        v("time_on_bounds_percent") <= 2.0,
        "{:?}",
        check(s, "time_on_bounds_percent", None)
    );
    for c in ["range_deg.lumbar", "range_deg.pelvis_tilt"] {
        assert!(check(s, c, None).inside, "{:?}", check(s, c, None));
    }
    assert!(v("hip_flexion_rise_before_seat_off_deg") > 0.0);
    assert!(
        v("seat_force_peak_bw") <= 1.1,
        "{}",
        v("seat_force_peak_bw")
    );
    let foot = |f: &str| check(s, "foot_force_peak_bw", Some(f)).value[0];
    assert!(
        foot(amputated) < 1.0 && foot(intact) < 1.0,
        "{} {}",
        foot(amputated),
        foot(intact)
    );
    assert!(
        foot(intact) > foot(amputated),
        "the intact foot bears the larger peak"
    );
    assert!(v("com_forward_velocity_min_mps") >= -0.01);
}

#[test]
fn nominal_left_and_right_predictions_meet_the_quality_bar() {
    let left = predict("studies/sts_amputee_left.toml");
    let right = predict("studies/sts_amputee_right.toml");
    let feet = |s: &Summary| {
        let p = s.plausibility.as_ref().unwrap();
        p.checks
            .iter()
            .filter(|c| c.quantity == "foot_force_peak_bw")
            .filter_map(|c| c.at.clone())
            .collect::<Vec<_>>()
    };
    // Feet are labelled by side: amputated and intact.
    for s in [&left, &right] {
        let f = feet(s);
        assert!(
            f.contains(&"amputated".to_string()) && f.contains(&"intact".to_string()),
            "{f:?}"
        );
        bar(s, "amputated", "intact");
    }
    // Mirrored models: the same motion within a few percent.
    let rel = (left.objective - right.objective).abs() / left.objective;
    assert!(
        rel < 0.02,
        "left {} right {}",
        left.objective,
        right.objective
    );
}
