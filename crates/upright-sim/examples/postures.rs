//! Sitting and standing postures of the project's three models by both methods, printed
//! as tables (and written to `OUT_DIR/<model>_<posture>/` if given).
//!
//! Run: `cargo run --release -p upright-sim --example postures [OUT_DIR]`; `METHOD=static`
//! runs the static solve only; `STAND_ANKLE=<deg>` sets the locked intact ankle when
//! standing (default 0°, the seed's; the start is feet flat, the body leaning forward by
//! the sole's 3.76° heel-forefoot slope plus the ankle angle).

use std::path::PathBuf;
use upright_model::{read_file, ReadOptions};
use upright_sim::{equilibrium_model, ContactSelection, EquilibriumOptions, Method};

/// The seed's postures (table 3.1) in this model's sign conventions: lumbar and knee
/// flexion are negative, hip flexion positive.
fn locks(model: &str, sitting: bool) -> Vec<(String, f64)> {
    let mut l: Vec<(String, f64)> = if sitting {
        vec![
            ("lumbar", -35.0),
            ("hip_flexion_l", 60.0),
            ("hip_flexion_r", 60.0),
            ("knee_angle_l", -85.0),
            ("knee_angle_r", -85.0),
        ]
    } else {
        vec![
            ("lumbar", -10.0),
            ("hip_flexion_l", 0.0),
            ("hip_flexion_r", 0.0),
            ("knee_angle_l", 0.0),
            ("knee_angle_r", 0.0),
        ]
    }
    .into_iter()
    .map(|(n, d)| (n.to_string(), f64::to_radians(d)))
    .collect();
    if !sitting {
        // Intact ankles locked (at 0 in the seed; STAND_ANKLE degrees here); a prosthetic
        // ankle stays free on its spring.
        let a = stand_ankle().to_radians();
        if !model.contains("amputee_left") {
            l.push(("ankle_angle_l".into(), a));
        }
        if !model.contains("amputee_right") {
            l.push(("ankle_angle_r".into(), a));
        }
    }
    l
}

/// Intact ankle angle when standing (degrees): `STAND_ANKLE`, default 0 (the seed's).
fn stand_ankle() -> f64 {
    std::env::var("STAND_ANKLE")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .unwrap_or(0.0)
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let out = std::env::args().nth(1).map(PathBuf::from);
    for model in [
        "sts_healthy_planar.osim",
        "sts_amputee_left.osim",
        "sts_amputee_right.osim",
    ] {
        for sitting in [true, false] {
            let contacts = if sitting {
                vec!["seat".to_string(), "ground".to_string()]
            } else {
                vec!["ground".to_string()]
            };
            let dir = out
                .as_ref()
                .map(|o| o.join(format!("{model}_{}", if sitting { "sit" } else { "stand" })));
            let Ok(m) = read_file(root.join(model), ReadOptions::default()) else {
                continue;
            };
            let opts = EquilibriumOptions {
                guess: if sitting {
                    Vec::new()
                } else {
                    vec![("pelvis_tilt".into(), (-3.76 - stand_ankle()).to_radians())]
                },
                ..EquilibriumOptions::default()
            };
            let mut opts = opts;
            opts.free_fall.sim.time_limit = 120.0;
            let r = equilibrium_model(
                m,
                &locks(model, sitting),
                &ContactSelection::Only(contacts),
                if std::env::var("METHOD").is_ok_and(|m| m == "static") {
                    Method::Static
                } else {
                    Method::Both
                },
                &opts,
                dir.as_deref(),
                &mut |_| {},
            );
            println!(
                "== {model} {}",
                if sitting { "sitting" } else { "standing" }
            );
            match r {
                Ok(r) => {
                    print!("{}", r.table());
                    for run in &r.runs {
                        println!("{}: {:?}", run.method, run.details);
                        println!("   net moment {:?}", run.net_moment_newton_metres);
                    }
                }
                Err(e) => println!("error: {e}"),
            }
        }
    }
}
