//! `upright process`: measured joint angles to a normalised mean ± SD ground truth.

use crate::CliError;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use upright_analysis::process::{process_trials, read_table, ProcessSettings, Table};
use upright_model::coordinate::MotionType;
use upright_model::{read_file, Model, ReadOptions};

/// Arguments of `upright process`.
#[derive(Debug, Args)]
pub struct ProcessArgs {
    /// Trials: `.sto`, `.mot` or CSV files of joint angles over time (first column `time`).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Output folder: `processed.csv` (percent, `<name>_mean`, `<name>_sd`) and `trials.csv`.
    #[arg(long)]
    pub out: PathBuf,
    /// Low-pass cut-off of the zero-lag 4th-order Butterworth filter (Hz).
    #[arg(long, default_value_t = 6.0)]
    pub cutoff: f64,
    /// Joint speed marking motion onset (any joint above) and end (all below), deg/s.
    #[arg(long, default_value_t = 2.0)]
    pub threshold: f64,
    /// Points of the normalised time axis (0-100 %).
    #[arg(long, default_value_t = 101)]
    pub points: usize,
    /// The angles are in radians (default: the `inDegrees` header, degrees for CSV).
    #[arg(long)]
    pub radians: bool,
    /// The model the motion files are of (e.g. `upright ik`'s `ik.mot`): its coordinates
    /// are named as predictions name them (`<coordinate>_deg` for angles, in degrees;
    /// `<coordinate>_m` for the others), so that the result feeds `upright validate` and
    /// `upright report --experiment`.
    #[arg(long)]
    pub model: Option<PathBuf>,
}

/// Runs `upright process`.
pub fn run(args: &ProcessArgs) -> Result<ExitCode, CliError> {
    if args.cutoff.is_nan()
        || args.cutoff <= 0.0
        || args.threshold.is_nan()
        || args.threshold <= 0.0
    {
        return Err("--cutoff and --threshold must be greater than zero".into());
    }
    let model = args
        .model
        .as_ref()
        .map(|p| {
            read_file(
                p,
                ReadOptions {
                    skip_unsupported: true,
                },
            )
        })
        .transpose()?;
    let mut tables = Vec::new();
    for f in &args.files {
        let mut table = read_table(f)?;
        if let Some(m) = &model {
            let degrees = !args.radians && table.in_degrees.unwrap_or(true);
            name_as_predictions(m, &mut table, degrees);
        }
        tables.push((f.display().to_string(), table));
    }
    let settings = ProcessSettings {
        cutoff_hz: args.cutoff,
        threshold_deg_per_s: args.threshold,
        points: args.points,
        degrees: if model.is_some() {
            Some(true)
        } else {
            args.radians.then_some(false)
        },
        cut: None,
    };
    let (trials, summary) = process_trials(&tables, &settings)?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let processed = args.out.join("processed.csv");
    std::fs::write(&processed, summary.to_csv())
        .map_err(|e| format!("cannot write {}: {e}", processed.display()))?;
    let mut t = String::from("file,onset_s,end_s,duration_s\n");
    println!(
        "{:<40} {:>9} {:>9} {:>9}",
        "trial", "onset s", "end s", "duration"
    );
    for ((label, _), tr) in tables.iter().zip(&trials) {
        t += &format!("{label},{},{},{}\n", tr.onset, tr.end, tr.end - tr.onset);
        println!(
            "{label:<40} {:>9.3} {:>9.3} {:>9.3}",
            tr.onset,
            tr.end,
            tr.end - tr.onset
        );
    }
    let list = args.out.join("trials.csv");
    std::fs::write(&list, t).map_err(|e| format!("cannot write {}: {e}", list.display()))?;
    println!(
        "{} trial(s), {} variable(s), {} points: {}",
        summary.trials,
        summary.names.len(),
        summary.percent.len(),
        processed.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Renames the columns of `table` that are coordinates of `model` as predictions'
/// `timeseries.csv` names them (`<coordinate>_deg`, angles converted to degrees when the
/// file has radians; `<coordinate>_m` for the others); other columns keep their names.
fn name_as_predictions(model: &Model, table: &mut Table, degrees: bool) {
    for (name, col) in table.names.iter_mut().zip(table.columns.iter_mut()) {
        let Some(c) = model.coordinate_index(name) else {
            continue;
        };
        if model.coordinates[c].motion == MotionType::Rotational {
            if !degrees {
                col.iter_mut().for_each(|v| *v = v.to_degrees());
            }
            *name = format!("{name}_deg");
        } else {
            *name = format!("{name}_m");
        }
    }
    table.in_degrees = Some(true);
}
