//! `upright ioc STUDY --identifiability`: instead of searching the weights, how much the
//! prediction at the true weights sees each direction of weight space
//! ([`upright_ioc::identifiability`]); writes `identifiability.json` and prints a table.

use crate::CliError;
use serde_json::json;
use std::path::Path;
use upright_ioc::identifiability::{sensitivity, Sensitivity};

/// A residual map of weights (its norm an RMS).
pub type ResidualFn<'a> = dyn Fn(&[f64]) -> Result<Vec<f64>, String> + Sync + 'a;

/// What the case supplies: the truth, the residual and the units and noise it is read in.
pub struct Probe<'a> {
    /// The true weights (where the sensitivity is taken).
    pub truth: &'a [f64],
    /// The names of the weights, in order.
    pub names: Vec<String>,
    /// The residual map (its norm is an RMS in `units`).
    pub residual: &'a ResidualFn<'a>,
    /// What the residual's RMS is measured in.
    pub units: &'a str,
    /// The measurement noise in those units, if the data have any.
    pub noise: Option<f64>,
}

/// Computes, prints and writes the sensitivity at the truth with central-difference `step`.
pub fn run(out: &Path, step: f64, jobs: usize, quiet: bool, p: &Probe<'_>) -> Result<(), CliError> {
    if !quiet {
        eprintln!(
            "identifiability: {} solves at w = {:?} ± {step} along the simplex's tangent basis ...",
            2 * (p.truth.len() - 1),
            p.truth
        );
    }
    let t = std::time::Instant::now();
    let s = sensitivity(p.truth, step, jobs, p.residual)?;
    let seconds = t.elapsed().as_secs_f64();
    let text = report(&s, p);
    print!("{text}");
    println!("{} solves in {seconds:.1} s", 2 * (p.truth.len() - 1));
    let v = json!({
        "at": s.at,
        "step": s.step,
        "goals": p.names,
        "units": p.units,
        "noise": p.noise,
        "indistinct_weight_error": p.noise.map(|n| s.indistinct_error(n)),
        "directions": s.directions.iter().map(|d| json!({
            "weights": d.weights,
            "singular_value": d.singular_value,
            "indistinct_step": p.noise.map(|n| n / d.singular_value.max(f64::MIN_POSITIVE)),
        })).collect::<Vec<_>>(),
        "seconds": seconds,
    });
    let path = out.join("identifiability.json");
    std::fs::write(&path, serde_json::to_string_pretty(&v)?)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(())
}

/// The table: one row per direction, most visible first.
fn report(s: &Sensitivity, p: &Probe<'_>) -> String {
    let mut t =
        format!(
        "Sensitivity of the prediction to the weights at w = ({}), central differences of {}.\n\
         Singular value: RMS change ({}) per unit step of the weights along the direction.\n\n\
         | Direction ({}) | Singular value |{}\n|---|---|{}\n",
        p.truth.iter().map(|w| format!("{w}")).collect::<Vec<_>>().join(", "),
        s.step,
        p.units,
        p.names.join(", "),
        if p.noise.is_some() { " Step that moves it by the noise |" } else { "" },
        if p.noise.is_some() { "---|" } else { "" },
    );
    for d in &s.directions {
        let w: Vec<String> = d.weights.iter().map(|v| format!("{v:+.3}")).collect();
        t += &format!("| ({}) | {:.4e} |", w.join(", "), d.singular_value);
        if let Some(n) = p.noise {
            t += &format!(" {:.4} |", n / d.singular_value.max(f64::MIN_POSITIVE));
        }
        t += "\n";
    }
    if let Some(n) = p.noise {
        t += &format!(
            "\nNoise {n:.4} {}: along the least visible direction, weights {:.1} % apart (|Δw| / |w|) predict motions no further apart than the noise.\n",
            p.units,
            100.0 * s.indistinct_error(n)
        );
    }
    t
}
