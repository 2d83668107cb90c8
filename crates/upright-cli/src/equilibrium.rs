//! `upright equilibrium`: static sitting and standing postures.

use crate::CliError;
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;
use upright_model::{read_file, ReadOptions};
use upright_sim::{equilibrium_model, ContactSelection, EquilibriumOptions, Method};
use upright_study::study::{Phase, Study};

/// Method as typed on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Simulate the fall onto the supports until at rest (the seed's method).
    FreeFall,
    /// Newton on the static residual of the free coordinates.
    Static,
    /// Both, and their largest coordinate difference.
    Both,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::FreeFall => Method::FreeFall,
            MethodArg::Static => Method::Static,
            MethodArg::Both => Method::Both,
        }
    }
}

/// End of the motion, for a study file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PhaseArg {
    /// The start posture (`[postures.initial]`).
    Initial,
    /// The end posture (`[postures.final]`).
    Final,
}

/// Arguments of `upright equilibrium`.
#[derive(Debug, Args)]
pub struct EquilibriumArgs {
    /// The `.osim` model, or a study file (`.toml`) with `[postures.initial]` and
    /// `[postures.final]` (then `--phase` chooses one, and its locks, guesses, contacts and
    /// method are used).
    pub model: PathBuf,
    /// With a study file: which posture.
    #[arg(long, value_enum)]
    pub phase: Option<PhaseArg>,
    /// Locked coordinates, `name=value[deg]` separated by commas (radians or metres
    /// unless `deg` follows), e.g. `lumbar=-35deg,hip_flexion_l=60deg`.
    #[arg(long, default_value = "")]
    pub lock: String,
    /// Start values of free coordinates, in the same form (e.g. `pelvis_tilt=-5deg` for
    /// standing, since the project models' defaults are the sitting pose).
    #[arg(long, default_value = "")]
    pub guess: String,
    /// Contacts in play: half-space, sphere or pair names separated by commas
    /// (`ground` also names a half-space called `floor`); default all.
    #[arg(long)]
    pub contacts: Option<String>,
    /// Method (default: both for a model, the study's choice or free-fall for a study).
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// Output folder for `equilibrium.json` and the `.sto` files.
    #[arg(long)]
    pub out: PathBuf,
    /// No progress display.
    #[arg(long)]
    pub quiet: bool,
}

/// Parses `name=value[deg],...` into SI values.
pub fn parse_assignments(what: &str, text: &str) -> Result<Vec<(String, f64)>, CliError> {
    let mut out = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let Some((name, value)) = item.split_once('=') else {
            return Err(format!(
                "--{what}: `{item}` is not `name=value` (e.g. hip_flexion_l=60deg)"
            )
            .into());
        };
        let (number, scale) = match value.trim().strip_suffix("deg") {
            Some(v) => (v, std::f64::consts::PI / 180.0),
            None => (value.trim(), 1.0),
        };
        let v: f64 = number.trim().parse().map_err(|_| {
            format!("--{what}: value `{value}` of `{name}` is not a number (radians, metres, or a number followed by deg)")
        })?;
        if !v.is_finite() {
            return Err(format!("--{what}: value of `{name}` must be finite").into());
        }
        out.push((name.trim().to_string(), v * scale));
    }
    Ok(out)
}

/// What to solve: model, locks, guesses, contacts and method, from the command line or a
/// study file.
struct Request {
    model: PathBuf,
    locks: Vec<(String, f64)>,
    guess: Vec<(String, f64)>,
    contacts: ContactSelection,
    method: Method,
}

fn request(args: &EquilibriumArgs) -> Result<Request, CliError> {
    let is_study = args.model.extension().is_some_and(|e| e == "toml");
    if is_study {
        let Some(phase) = args.phase else {
            return Err(format!(
                "{} is a study file: give --phase initial or --phase final",
                args.model.display()
            )
            .into());
        };
        if !args.lock.is_empty() || !args.guess.is_empty() || args.contacts.is_some() {
            return Err("with a study file the locks, guesses and contacts come from the study; drop --lock, --guess and --contacts".into());
        }
        let study = Study::read(&args.model)?;
        let p = study.postures()?.get(match phase {
            PhaseArg::Initial => Phase::Initial,
            PhaseArg::Final => Phase::Final,
        });
        let where_ = |e: String| format!("{}: postures: {e}", args.model.display());
        return Ok(Request {
            model: study.model_path(),
            locks: p.locks().map_err(where_)?,
            guess: p.guesses().map_err(where_)?,
            contacts: p.contact_selection(),
            method: args
                .method
                .map(Method::from)
                .or(p.method)
                .unwrap_or(Method::FreeFall),
        });
    }
    if args.phase.is_some() {
        return Err("--phase needs a study file (.toml) instead of a model".into());
    }
    Ok(Request {
        model: args.model.clone(),
        locks: parse_assignments("lock", &args.lock)?,
        guess: parse_assignments("guess", &args.guess)?,
        contacts: match &args.contacts {
            None => ContactSelection::All,
            Some(list) => ContactSelection::Only(
                list.split(',')
                    .map(str::trim)
                    .filter(|s| !s.is_empty())
                    .map(String::from)
                    .collect(),
            ),
        },
        method: args.method.map(Method::from).unwrap_or(Method::Both),
    })
}

/// Runs `upright equilibrium`.
pub fn run(args: &EquilibriumArgs) -> Result<ExitCode, CliError> {
    let Request {
        model,
        locks,
        guess,
        contacts,
        method,
    } = request(args)?;
    let model = read_file(&model, ReadOptions::default())?;
    let options = EquilibriumOptions {
        guess,
        ..Default::default()
    };
    let quiet = args.quiet;
    let mut last = Instant::now();
    let mut progress = |p: &upright_sim::Progress| {
        if !quiet && last.elapsed().as_secs_f64() > 0.25 {
            eprint!(
                "\rfree fall: t = {:8.4} s  step {:.2e} s  {:>7} steps  fastest speed {:.2e}   ",
                p.time, p.step, p.steps, p.max_speed
            );
            last = Instant::now();
        }
    };
    let report = equilibrium_model(
        model,
        &locks,
        &contacts,
        method,
        &options,
        Some(&args.out),
        &mut progress,
    );
    if !quiet {
        eprintln!();
    }
    let report = report?;
    println!("{}", report.table());
    println!("written: {}", args.out.join("equilibrium.json").display());
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assignments_in_degrees_and_si() {
        let v = parse_assignments("lock", "lumbar=-35deg, pelvis_ty=0.9").unwrap();
        assert_eq!(v[0].0, "lumbar");
        assert!((v[0].1 + 35f64.to_radians()).abs() < 1e-15);
        assert_eq!(v[1], ("pelvis_ty".to_string(), 0.9));
        assert!(parse_assignments("lock", "lumbar").is_err());
        let e = parse_assignments("lock", "knee=abc")
            .unwrap_err()
            .to_string();
        assert!(e.contains("knee") && e.contains("abc"), "{e}");
        assert!(parse_assignments("lock", "").unwrap().is_empty());
    }
}
