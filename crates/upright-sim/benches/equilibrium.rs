//! Wall time of the free fall and of the static solve, sitting (all three project models)
//! and standing (healthy model; the amputee models have no stable standing posture with
//! locked hips and knees, see the crate's tests).
//!
//! Run: `cargo bench -p upright-sim --bench equilibrium`.

use std::path::PathBuf;
use std::time::Instant;
use upright_model::{read_file, Model, ReadOptions};
use upright_sim::{equilibrium_model, ContactSelection, EquilibriumOptions, Method};

fn rad(v: &[(&str, f64)]) -> Vec<(String, f64)> {
    v.iter()
        .map(|(n, d)| (n.to_string(), d.to_radians()))
        .collect()
}

/// Median over `runs` runs of `method`: the whole call (model copy, set-up, method,
/// report) and the method alone (the report's `wall_seconds`), in seconds.
fn time(
    m: &Model,
    locks: &[(String, f64)],
    contacts: &ContactSelection,
    opts: &EquilibriumOptions,
    method: Method,
    runs: usize,
) -> Option<(f64, f64)> {
    let mut t: Vec<f64> = Vec::new();
    let mut own: Vec<f64> = Vec::new();
    for _ in 0..runs {
        let start = Instant::now();
        let r = equilibrium_model(m.clone(), locks, contacts, method, opts, None, &mut |_| {});
        let el = start.elapsed().as_secs_f64();
        match r {
            Ok(r) => own.push(r.runs.first().map_or(f64::NAN, |x| x.wall_seconds)),
            Err(e) => {
                eprintln!("{e}");
                return None;
            }
        }
        t.push(el);
    }
    t.sort_by(f64::total_cmp);
    own.sort_by(f64::total_cmp);
    Some((*t.get(t.len() / 2)?, *own.get(own.len() / 2)?))
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let sit = rad(&[
        ("lumbar", -35.0),
        ("hip_flexion_l", 60.0),
        ("hip_flexion_r", 60.0),
        ("knee_angle_l", -85.0),
        ("knee_angle_r", -85.0),
    ]);
    let stand = rad(&[
        ("lumbar", -10.0),
        ("hip_flexion_l", 0.0),
        ("hip_flexion_r", 0.0),
        ("knee_angle_l", 0.0),
        ("knee_angle_r", 0.0),
        ("ankle_angle_l", 0.0),
        ("ankle_angle_r", 0.0),
    ]);
    let seat = ContactSelection::Only(vec!["seat".into(), "ground".into()]);
    let ground = ContactSelection::Only(vec!["ground".into()]);
    let stand_opts = EquilibriumOptions {
        // Feet flat: the sole's heel-forefoot line rises 3.76° towards the toes.
        guess: vec![("pelvis_tilt".into(), (-3.76_f64).to_radians())],
        ..EquilibriumOptions::default()
    };
    let cases = [
        (
            "sts_healthy_planar.osim",
            "sitting",
            &sit,
            &seat,
            EquilibriumOptions::default(),
        ),
        (
            "sts_amputee_left.osim",
            "sitting",
            &sit,
            &seat,
            EquilibriumOptions::default(),
        ),
        (
            "sts_amputee_right.osim",
            "sitting",
            &sit,
            &seat,
            EquilibriumOptions::default(),
        ),
        (
            "sts_healthy_planar.osim",
            "standing",
            &stand,
            &ground,
            stand_opts,
        ),
    ];
    println!("median wall times; in brackets the whole call including model copy and report");
    println!(
        "{:<26} {:<9} {:>22} {:>22} {:>7}",
        "model", "posture", "free fall [ms]", "static [ms]", "ratio"
    );
    for (name, posture, locks, contacts, opts) in cases {
        let Ok(m) = read_file(root.join(name), ReadOptions::default()) else {
            eprintln!("cannot read {name}");
            continue;
        };
        let ff = time(&m, locks, contacts, &opts, Method::FreeFall, 5);
        let st = time(&m, locks, contacts, &opts, Method::Static, 50);
        match (ff, st) {
            (Some(ff), Some(st)) => println!(
                "{name:<26} {posture:<9} {:>10.2} ({:>8.2}) {:>10.3} ({:>8.3}) {:>7.0}",
                ff.1 * 1e3,
                ff.0 * 1e3,
                st.1 * 1e3,
                st.0 * 1e3,
                ff.1 / st.1
            ),
            _ => println!("{name:<26} {posture:<9} failed"),
        }
    }
}
