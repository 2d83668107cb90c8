//! `upright inverse-dynamics`: joint moments of a recorded motion with measured external
//! loads (OpenSim's InverseDynamicsTool problem), writing `inverse_dynamics.sto` and the
//! kinematics it used (`kinematics.sto`).

use crate::CliError;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;
use upright_analysis::process::read_table;
use upright_lab::id::{id_table, inverse_dynamics_of, motion_from_table, motion_table};
use upright_lab::loads::{read_external_loads, AppliedLoads};
use upright_model::{read_file, ReadOptions};

/// Arguments of `upright inverse-dynamics`.
#[derive(Args, Debug)]
pub struct InverseDynamicsArgs {
    /// The model (`.osim`, any OpenSim version); muscles and forces upright cannot build
    /// yet are left out (listed).
    pub model: PathBuf,
    /// The motion: a coordinates file (`.mot`/`.sto`, e.g. `upright ik`'s `ik.mot`;
    /// degrees when its header says `inDegrees=yes`).
    #[arg(long)]
    pub coordinates: PathBuf,
    /// OpenSim's ExternalLoads set-up (`ExternalForce`s and their `datafile`).
    #[arg(long)]
    pub external_loads: Option<PathBuf>,
    /// Low-pass the coordinates at this cut-off (Hz; zero-lag fourth-order Butterworth,
    /// as `upright process`) before differentiating; default: no filtering.
    #[arg(long)]
    pub cutoff: Option<f64>,
    /// Time range (s); default: the whole motion.
    #[arg(long, num_args = 2, value_names = ["START", "END"])]
    pub time: Option<Vec<f64>>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `upright inverse-dynamics`.
pub fn run(a: &InverseDynamicsArgs) -> Result<ExitCode, CliError> {
    let started = Instant::now();
    let model = read_file(
        &a.model,
        ReadOptions {
            skip_unsupported: true,
        },
    )?;
    for s in &model.skipped {
        eprintln!(
            "note: {}:{}: <{}> '{}' is not read (left out of inverse dynamics)",
            model.file, s.line, s.element, s.name
        );
    }
    if !model.muscles.is_empty() {
        eprintln!(
            "note: {} muscles are excluded (as OpenSim's ID tool excludes them by default)",
            model.muscles.len()
        );
    }
    let table = read_table(&a.coordinates)?;
    let file = a.coordinates.display().to_string();
    let range = a.time.as_ref().map(|t| [t[0], t[1]]);
    if let Some([s, e]) = range {
        if s.partial_cmp(&e).is_none_or(|o| o.is_gt()) {
            return Err(format!("--time {s} {e}: the start must not be after the end").into());
        }
    }
    let motion = motion_from_table(&model, &table, &file, a.cutoff, range)?;
    let loads = match &a.external_loads {
        None => None,
        Some(p) => {
            let setup = read_external_loads(p)?;
            let data = setup.datafile.clone().ok_or_else(|| {
                format!(
                    "{}: the ExternalLoads set-up names no <datafile>",
                    p.display()
                )
            })?;
            let grf = read_table(&data)?;
            Some(AppliedLoads::new(
                &model,
                &setup,
                &grf,
                &data.display().to_string(),
            )?)
        }
    };
    let solve = Instant::now();
    let r = inverse_dynamics_of(&model, &motion, loads.as_ref())?;
    let solve_s = solve.elapsed().as_secs_f64();
    std::fs::create_dir_all(&a.out).map_err(|e| format!("{}: {e}", a.out.display()))?;
    id_table(&r).write(&a.out.join("inverse_dynamics.sto"))?;
    motion_table(&model, &motion).write(&a.out.join("kinematics.sto"))?;
    println!(
        "inverse dynamics: {} frames, {} coordinates, {} external forces, in {:.3} s (dynamics {:.2} ms)",
        r.time.len(),
        r.names.len(),
        loads.as_ref().map_or(0, AppliedLoads::count),
        started.elapsed().as_secs_f64(),
        1e3 * solve_s
    );
    println!("wrote {}", a.out.join("inverse_dynamics.sto").display());
    Ok(ExitCode::SUCCESS)
}
