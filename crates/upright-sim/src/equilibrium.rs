//! The library entry point of `upright equilibrium`: lock the chosen coordinates, find the
//! static posture by free fall, by the direct static solve, or both, and report it.

use crate::error::{Result, SimError};
use crate::free_fall::{free_fall, FreeFallOptions};
use crate::lift::drop_onto_supports;
use crate::report::{coordinate_kinds, evaluate, EquilibriumReport, MethodDetails};
use crate::setup::{ContactSelection, Setup};
use crate::simulate::Progress;
use crate::statics::{solve_static, Stability, StaticOptions};
use crate::system::System;
use crate::trajectory::Trajectory;
use std::path::Path;
use std::time::Instant;
use upright_model::{read_file, Model, ReadOptions};

/// Which method(s) to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The seed's free fall to rest.
    FreeFall,
    /// Newton on the static residual.
    Static,
    /// Both, and their largest coordinate difference.
    Both,
}

/// Settings of both methods.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EquilibriumOptions {
    /// Start values of free coordinates (name, rad or m) replacing the model's defaults
    /// (e.g. `pelvis_tilt = 0` for standing: the project models' defaults are the
    /// sitting pose).
    pub guess: Vec<(String, f64)>,
    /// Free-fall settings.
    pub free_fall: FreeFallOptions,
    /// Static-solve settings.
    pub statics: StaticOptions,
}

/// Read the model at `model_path` and run [`equilibrium_model`] with default options.
///
/// `locks`: coordinate name and value (rad or m; convert degrees at the edge);
/// `contacts`: the pairs in play (e.g. `ContactSelection::Only(vec!["seat".into(),
/// "ground".into()])`); `out_dir`: if given, created and filled with `equilibrium.json`,
/// `free_fall_states.sto`, `free_fall_contact_forces.sto`, `static_states.sto` (for the
/// methods run); `progress`: called after every free-fall step with the simulated time and
/// step size.
pub fn equilibrium(
    model_path: &Path,
    locks: &[(String, f64)],
    contacts: &ContactSelection,
    method: Method,
    out_dir: Option<&Path>,
    progress: &mut dyn FnMut(&Progress),
) -> Result<EquilibriumReport> {
    let model = read_file(model_path, ReadOptions::default())?;
    equilibrium_model(
        model,
        locks,
        contacts,
        method,
        &EquilibriumOptions::default(),
        out_dir,
        progress,
    )
}

/// [`equilibrium`] on a model already read, with explicit options.
///
/// Free fall starts from the model's default coordinates (locks applied) lifted clear of
/// every contact. The static solve starts from the same defaults lowered onto the
/// supports; coordinates it finds neutral (any value is an equilibrium, such as the
/// horizontal position on frictionless-at-rest floors) keep their default value, or, with
/// [`Method::Both`], take the free fall's value so the two postures compare. An unstable
/// static equilibrium is an error (a free fall cannot rest there); a singular one is
/// reported in its details.
pub fn equilibrium_model(
    model: Model,
    locks: &[(String, f64)],
    contacts: &ContactSelection,
    method: Method,
    opts: &EquilibriumOptions,
    out_dir: Option<&Path>,
    progress: &mut dyn FnMut(&Progress),
) -> Result<EquilibriumReport> {
    let setup = Setup {
        locks: locks.to_vec(),
        contacts: contacts.clone(),
        ..Setup::default()
    };
    let sys = System::new(model, &setup)?;
    let mut guess = sys.model.default_q();
    for (name, v) in &opts.guess {
        let Some(i) = sys.model.dof_index(name) else {
            return Err(SimError::UnknownName {
                file: sys.model.file.clone(),
                what: "coordinate",
                name: name.clone(),
                hint: format!("give one of {}", sys.free_names().join(", ")),
            });
        };
        guess[i] = *v;
    }
    let mut runs = Vec::new();
    let mut trajectory = None;
    if method != Method::Static {
        let t = Instant::now();
        let ff = free_fall(&sys, &guess, &opts.free_fall, progress)?;
        let wall = t.elapsed().as_secs_f64();
        let o = &ff.outcome;
        let details = MethodDetails::FreeFall {
            simulated_seconds: o.time,
            steps: o.steps,
            rejected_steps: o.rejected,
            evaluations: o.evaluations,
            jacobians: o.jacobians,
        };
        runs.push(evaluate(
            &sys,
            "free-fall",
            &o.q,
            &o.u,
            wall,
            Some(o.settle_time),
            details,
        ));
        trajectory = Some(ff.outcome.trajectory);
    }
    if method != Method::FreeFall {
        let t = Instant::now();
        let (q, _, _) = sys.fill(
            0.0,
            &sys.free_part(&guess),
            &vec![0.0; sys.nfree()],
            &vec![0.0; sys.nfree()],
        );
        let start = drop_onto_supports(&sys, &q)?;
        let sol = solve_static(&sys, &start, &opts.statics)?;
        let wall = t.elapsed().as_secs_f64();
        if let Stability::Unstable { negative, along } = &sol.stability {
            return Err(SimError::NoEquilibrium {
                file: sys.model.file.clone(),
                method: "static",
                reason: format!(
                    "the equilibrium found is unstable ({negative} negative stiffness \
                     eigenvalue(s), most unstable mode mainly along '{along}'; eigenvalues \
                     {:?}): a free fall would not come to rest there",
                    sol.eigenvalues
                ),
            });
        }
        let mut q = sol.q.clone();
        if let Some(ff) = runs.first() {
            for name in &sol.neutral {
                if let Some(i) = sys.model.dof_index(name) {
                    q[i] = ff.q[i];
                }
            }
        }
        let details = MethodDetails::Static {
            iterations: sol.iterations,
            residual: sol.residual,
            neutral_coordinates: sol.neutral,
            stiffness_eigenvalues: sol.eigenvalues,
            stability: sol.stability,
        };
        let zeros = vec![0.0; q.len()];
        runs.push(evaluate(&sys, "static", &q, &zeros, wall, None, details));
    }
    let max_coordinate_difference = (runs.len() == 2).then(|| {
        runs[0]
            .q
            .iter()
            .zip(&runs[1].q)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()))
    });
    let names = sys.model.dof_names();
    let report = EquilibriumReport {
        model: sys.model.file.clone(),
        locks: sys
            .locked()
            .iter()
            .map(|&(i, v)| (names[i].to_string(), v))
            .collect(),
        free_coordinates: sys.free_names(),
        contacts: sys.model.contacts.iter().map(|c| c.name.clone()).collect(),
        runs,
        max_coordinate_difference,
        coordinate_kinds: coordinate_kinds(&sys),
    };
    if let Some(dir) = out_dir {
        write_outputs(&sys, &report, trajectory.as_ref(), dir)?;
    }
    Ok(report)
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> SimError + '_ {
    move |source| SimError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Write `equilibrium.json` and the `.sto` files into `dir` (created if missing).
pub fn write_outputs(
    sys: &System,
    report: &EquilibriumReport,
    trajectory: Option<&Trajectory>,
    dir: &Path,
) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let json = dir.join("equilibrium.json");
    let text = serde_json::to_string_pretty(report).map_err(|e| SimError::Io {
        path: json.display().to_string(),
        source: std::io::Error::other(e),
    })?;
    std::fs::write(&json, text).map_err(io(&json))?;
    if let Some(t) = trajectory {
        t.write(
            &sys.model,
            &dir.join("free_fall_states.sto"),
            &dir.join("free_fall_contact_forces.sto"),
        )?;
    }
    if let Some(st) = report.runs.iter().find(|r| r.method == "static") {
        let mut t = Trajectory::default();
        t.push(0.0, st.q.clone(), vec![0.0; st.q.len()], Vec::new());
        t.states_table(&sys.model, "upright_static_equilibrium")
            .write(&dir.join("static_states.sto"))?;
    }
    Ok(())
}
