//! `upright validate`: a prediction against experimental data (the seed's tables 3.2
//! and 3.3), as Markdown and JSON.

use crate::CliError;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use upright_study::analysis::{validate, Experiment};
use upright_study::process::read_table;

/// Arguments of `upright validate`.
#[derive(Debug, Args)]
#[command(
    after_help = "The experiment file is a CSV (or an OpenSim .sto) whose first column \
is `percent` (normalised time, 0 % at motion onset, 100 % at its end), then pairs of columns \
`<variable>_mean`, `<variable>_sd`, where <variable> is a column of the result's \
timeseries.csv in its units: e.g. hip_flexion_r_deg, knee_angle_l_deg, grf_intact_bw, \
seat_bw. The prediction's own onset and end are where its fastest joint first exceeds and \
last falls below 2°/s. RMSE and MAE are given in the variable's units and divided by the \
experimental SD averaged over normalised time; r is Pearson's correlation with the mean."
)]
pub struct ValidateArgs {
    /// A result folder of `upright predict` (it must have timeseries.csv).
    pub result: PathBuf,
    /// The experiment file.
    #[arg(long)]
    pub experiment: PathBuf,
    /// Folder for validation.md and validation.json (default: the result folder).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `upright validate`.
pub fn run(args: &ValidateArgs) -> Result<ExitCode, CliError> {
    let series_path = args.result.join("timeseries.csv");
    if !series_path.is_file() {
        return Err(format!(
            "{}: not a result folder: it has no timeseries.csv",
            args.result.display()
        )
        .into());
    }
    let series = read_table(&series_path)?;
    let experiment = Experiment::read(&args.experiment)?;
    let v = validate(&series, &series_path.display().to_string(), &experiment)?;
    let out = args.out.clone().unwrap_or_else(|| args.result.clone());
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: cannot create: {e}", out.display()))?;
    let md = v.to_markdown();
    for (name, text) in [
        ("validation.md", md.clone()),
        ("validation.json", v.to_json() + "\n"),
    ] {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|e| format!("{}: cannot write: {e}", p.display()))?;
    }
    print!("{md}");
    println!("written: {}/validation.md, validation.json", out.display());
    Ok(ExitCode::SUCCESS)
}
