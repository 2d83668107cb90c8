//! Every command's output files and printed summary, on coarse meshes, against the
//! fixtures in `tests/fixtures/outputs/` (written by upright at 26a8b2e, before the
//! prediction pipeline was restructured): byte for byte apart from timings and the
//! checkout's folders (see `common/masked.rs`); files over 200 kB are kept as a hash.
//!
//! After a change that is meant to change results, rewrite the fixtures with
//! `UPRIGHT_BLESS_OUTPUTS=1 cargo test --release -p upright-cli --test outputs_unchanged`
//! and say why in the commit. The fixtures are this machine's floating point: a libm or
//! CPU that rounds differently changes the last digits.

mod common;
#[path = "common/masked.rs"]
mod masked;

use common::{repo, shared_model, temp};
use masked::{mask, Places};
use std::path::{Path, PathBuf};

/// The fixtures' folder.
fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/outputs")
}

/// The folders replaced by names in the outputs of a run into `out`.
fn places(out: &Path) -> Places {
    let canonical = |p: PathBuf| std::fs::canonicalize(&p).unwrap_or(p);
    let root = canonical(PathBuf::from(repo("")));
    let shared = canonical(root.join("../shared"));
    Places(vec![
        (out.display().to_string(), "$OUT"),
        (root.display().to_string(), "$REPO"),
        (shared.display().to_string(), "$SHARED"),
    ])
}

/// Every file under `dir` (relative paths, sorted).
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if let Ok(rel) = p.strip_prefix(dir) {
                out.push(rel.to_path_buf());
            }
        }
    }
    out.sort();
    out
}

/// Files longer than this (bytes, masked) are kept in the fixtures as a hash.
const LARGE: usize = 200_000;

/// The length and FNV-1a 64-bit hash of `text`, as a line.
fn hashed(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{} bytes, fnv1a64 {h:016x}\n", text.len())
}

/// One command of a group: its name (also its output folder under `$OUT`) and its
/// arguments, where `$OUT` stands for the group's folder.
struct Case {
    name: &'static str,
    args: Vec<String>,
}

fn case(name: &'static str, args: &[&str]) -> Case {
    Case {
        name,
        args: args.iter().map(|a| a.to_string()).collect(),
    }
}

/// Runs `cases` in order from the repository root into a fresh folder for `group`, then
/// compares (or, with `UPRIGHT_BLESS_OUTPUTS`, writes) every output file and each
/// command's stdout, masked, against `fixtures/outputs/<group>/`.
fn check(group: &str, cases: &[Case]) {
    let out = temp(&format!("outputs-{group}"));
    std::fs::create_dir_all(&out).unwrap();
    let out = std::fs::canonicalize(&out).unwrap();
    let places = places(&out);
    let mut printed = Vec::new();
    for c in cases {
        let args: Vec<String> = c
            .args
            .iter()
            .map(|a| a.replace("$OUT", &out.display().to_string()))
            .collect();
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_upright"))
            .args(&args)
            .current_dir(repo(""))
            .output()
            .expect("the binary runs");
        let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
        assert!(
            o.status.code().is_some_and(|c| c <= 1),
            "{}: {stdout}\n{}",
            c.name,
            String::from_utf8_lossy(&o.stderr)
        );
        printed.push((
            format!("{}.stdout", c.name),
            format!("{stdout}exit {:?}\n", o.status.code()),
        ));
    }
    let mut actual: Vec<(String, String)> = printed;
    for f in files(&out) {
        let Ok(text) = std::fs::read_to_string(out.join(&f)) else {
            continue; // PNG and other binary files are not compared.
        };
        actual.push((f.display().to_string(), text));
    }
    let mut actual: Vec<(String, String)> = actual
        .into_iter()
        .map(|(name, text)| {
            let masked = mask(&name, &places.apply(&text));
            if masked.len() > LARGE {
                (format!("{name}.hash"), hashed(&masked))
            } else {
                (name, masked)
            }
        })
        .collect();
    actual.sort();
    let expected_dir = fixtures().join(group);
    if std::env::var_os("UPRIGHT_BLESS_OUTPUTS").is_some() {
        let _ = std::fs::remove_dir_all(&expected_dir);
        for (name, text) in &actual {
            let p = expected_dir.join(name);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(&p, text).unwrap();
        }
        eprintln!("BLESSED: {}", expected_dir.display());
    }
    let mut expected: Vec<String> = files(&expected_dir)
        .iter()
        .map(|p| p.display().to_string())
        .collect();
    expected.sort();
    let names: Vec<&String> = actual.iter().map(|(n, _)| n).collect();
    assert_eq!(
        names.iter().map(|n| n.as_str()).collect::<Vec<_>>(),
        expected.iter().map(|n| n.as_str()).collect::<Vec<_>>(),
        "{group}: the files written differ from the fixtures' (left: written)"
    );
    let mut differ = Vec::new();
    for (name, text) in &actual {
        let want = std::fs::read_to_string(expected_dir.join(name)).unwrap_or_default();
        if *text != want {
            let line = text
                .lines()
                .zip(want.lines())
                .position(|(a, b)| a != b)
                .unwrap_or(text.lines().count().min(want.lines().count()));
            let got = text.lines().nth(line).unwrap_or("");
            let exp = want.lines().nth(line).unwrap_or("");
            differ.push(format!(
                "{name} line {}:\n  written {}\n  fixture {}",
                line + 1,
                &got[..got.len().min(300)],
                &exp[..exp.len().min(300)]
            ));
        }
    }
    assert!(
        differ.is_empty(),
        "{group}: {} file(s) differ from the fixtures:\n{}",
        differ.len(),
        differ.join("\n")
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// Torque-driven predictions, their validation and report.
#[test]
fn torque_driven_predictions() {
    let exp = fixtures().join("../experiment.csv");
    let exp = exp.to_str().unwrap();
    check(
        "torque",
        &[
            case(
                "predict_sts",
                &[
                    "predict",
                    "studies/sts_amputee_left.toml",
                    "--intervals",
                    "8",
                    "--out",
                    "$OUT/predict_sts",
                    "--quiet",
                ],
            ),
            case(
                "predict_set",
                &[
                    "predict",
                    "studies/sts_amputee_right.toml",
                    "--intervals",
                    "6",
                    "--set",
                    "prosthesis.stiffness=600,task.duration=1.4",
                    "--out",
                    "$OUT/predict_set",
                    "--quiet",
                ],
            ),
            case(
                "validate",
                &[
                    "validate",
                    "$OUT/predict_sts",
                    "--experiment",
                    exp,
                    "--out",
                    "$OUT/validate",
                ],
            ),
            case(
                "report",
                &[
                    "report",
                    "$OUT/predict_sts",
                    "--experiment",
                    exp,
                    "--out",
                    "$OUT/report/report.html",
                    "--svg",
                    "$OUT/report/svg",
                ],
            ),
        ],
    );
}

/// A sweep with polishing, and its report.
#[test]
fn sweep_and_its_report() {
    check(
        "sweep",
        &[
            case(
                "sweep",
                &[
                    "sweep",
                    "studies/sts_stiffness_sweep.toml",
                    "--set",
                    "prosthesis.stiffness=400,800",
                    "--intervals",
                    "6",
                    "--jobs",
                    "1",
                    "--polish-rounds",
                    "1",
                    "--out",
                    "$OUT/sweep",
                    "--quiet",
                ],
            ),
            case(
                "report",
                &["report", "$OUT/sweep", "--out", "$OUT/report.html"],
            ),
        ],
    );
}

/// Muscle-driven predictions (rigid and compliant tendons) and a static posture.
#[test]
fn muscle_driven_predictions() {
    if shared_model("squatToStand_3dof9musc.osim").is_none() {
        return;
    }
    check(
        "muscle",
        &[
            case(
                "predict_effort",
                &[
                    "predict",
                    "studies/squat_to_stand_effort.toml",
                    "--intervals",
                    "8",
                    "--out",
                    "$OUT/predict_effort",
                    "--quiet",
                ],
            ),
            case(
                "predict_eq56",
                &[
                    "predict",
                    "studies/squat_to_stand_eq56.toml",
                    "--intervals",
                    "6",
                    "--out",
                    "$OUT/predict_eq56",
                    "--quiet",
                ],
            ),
            case(
                "static",
                &[
                    "static",
                    "studies/squat_to_stand_eq56.toml",
                    "--posture",
                    "end",
                    "--out",
                    "$OUT/static",
                ],
            ),
            case(
                "report",
                &["report", "$OUT/predict_eq56", "--out", "$OUT/report.html"],
            ),
        ],
    );
}

/// Inverse optimal control: the general case (with identifiability) and the squat case,
/// small, and the report of the general case.
#[test]
fn inverse_optimal_control() {
    let general = fixtures().join("../ioc_general_small.toml");
    let general = general.to_str().unwrap();
    let mut cases = vec![
        case(
            "ioc_general",
            &["ioc", general, "--out", "$OUT/ioc_general", "--quiet"],
        ),
        case(
            "identifiability",
            &[
                "ioc",
                general,
                "--identifiability",
                "--out",
                "$OUT/identifiability",
                "--quiet",
            ],
        ),
        case(
            "report",
            &["report", "$OUT/ioc_general", "--out", "$OUT/report.html"],
        ),
    ];
    if shared_model("squatToStand_3dof9musc.osim").is_some() {
        let squat = fixtures().join("../ioc_squat_small.toml");
        let squat = squat.to_str().unwrap().to_string();
        cases.push(Case {
            name: "ioc_squat",
            args: ["ioc", &squat, "--out", "$OUT/ioc_squat", "--quiet"]
                .iter()
                .map(|a| a.to_string())
                .collect(),
        });
    }
    check("ioc", &cases);
}

/// Equilibrium postures and the processing of measured angles.
#[test]
fn postures_processing_and_examples() {
    let trials = fixtures().join("..");
    let t0 = trials.join("trial0.csv");
    let t1 = trials.join("trial1.csv");
    check(
        "other",
        &[
            case(
                "equilibrium_study",
                &[
                    "equilibrium",
                    "studies/sts_amputee_left.toml",
                    "--phase",
                    "final",
                    "--out",
                    "$OUT/equilibrium_study",
                ],
            ),
            case(
                "equilibrium_model",
                &[
                    "equilibrium",
                    "models/sts_amputee_left.osim",
                    "--lock",
                    "lumbar=-35deg,hip_flexion_l=60deg,hip_flexion_r=60deg,knee_angle_l=-85deg,knee_angle_r=-85deg",
                    "--contacts",
                    "seat,ground",
                    "--method",
                    "both",
                    "--out",
                    "$OUT/equilibrium_model",
                ],
            ),
            case(
                "process",
                &[
                    "process",
                    t0.to_str().unwrap(),
                    t1.to_str().unwrap(),
                    "--out",
                    "$OUT/process",
                ],
            ),
        ],
    );
}
