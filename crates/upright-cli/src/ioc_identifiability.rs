//! `upright ioc STUDY --identifiability`: instead of searching the weights, how much the
//! prediction at the true weights sees each direction of weight space
//! ([`upright_ioc::identifiability`]); writes `identifiability.json` and prints a table.

use crate::CliError;
use serde_json::json;
use std::path::Path;
use upright_ioc::identifiability::{sensitivity, Sensitivity};

/// A residual map of weights (its norm an RMS).
pub type ResidualFn<'a> = dyn Fn(&[f64]) -> Result<Vec<f64>, String> + Sync + 'a;

/// What the case supplies: the truth, the weights to differentiate at, the residual and the
/// units and noise it is read in.
pub struct Probe<'a> {
    /// The true weights (where the sensitivity is taken).
    pub truth: &'a [f64],
    /// Where the sensitivity is taken (the truth unless `--at` says otherwise).
    pub at: &'a [f64],
    /// The names of the weights, in order.
    pub names: Vec<String>,
    /// The residual map (its norm is an RMS in `units`).
    pub residual: &'a ResidualFn<'a>,
    /// What the residual's RMS is measured in.
    pub units: &'a str,
    /// The measurement noise in those units, if the data have any.
    pub noise: Option<f64>,
}

/// Checks weights given with `--at` against the case's `names`: one per goal, each
/// finite and non-negative, summing to 1.
pub fn check_at(at: &[f64], names: &[String]) -> Result<(), CliError> {
    if at.len() != names.len() {
        return Err(format!(
            "--at: {} weights given; the study has {} goals ({})",
            at.len(),
            names.len(),
            names.join(", ")
        )
        .into());
    }
    let sum: f64 = at.iter().sum();
    if at.iter().any(|w| !w.is_finite() || *w < 0.0) || (sum - 1.0).abs() > 1e-6 {
        return Err(format!(
            "--at {at:?}: accepted are finite weights >= 0 that sum to 1 (these sum to {sum})"
        )
        .into());
    }
    Ok(())
}

/// Computes, prints and writes the sensitivity at `p.at` with central-difference `step`.
pub fn run(out: &Path, step: f64, jobs: usize, quiet: bool, p: &Probe<'_>) -> Result<(), CliError> {
    if !quiet {
        eprintln!(
            "identifiability: {} solves at w = {:?} ± {step} along the simplex's tangent basis ...",
            2 * (p.at.len() - 1),
            p.at
        );
    }
    // A run already in the folder is read (and checked) before the solves.
    let runs = recovered_weights(out, p.truth)?;
    let t = std::time::Instant::now();
    let s = sensitivity(p.at, step, jobs, p.residual)?;
    let seconds = t.elapsed().as_secs_f64();
    let text = report(&s, p);
    print!("{text}");
    println!("{} solves in {seconds:.1} s", 2 * (p.at.len() - 1));
    let recovered = split_errors(&runs, p.truth, &s);
    if !recovered.is_empty() {
        print!("{}", recovered_table(&recovered, &s));
    }
    let v = json!({
        "at": s.at,
        "truth": p.truth,
        "step": s.step,
        "goals": p.names,
        "units": p.units,
        "noise": p.noise,
        "indistinct_weight_error": p.noise.map(|n| s.indistinct_error(n)),
        "indistinct_half_widths": p.noise.map(|n| s.indistinct_half_widths(n)),
        "directions": s.directions.iter().map(|d| json!({
            "weights": d.weights,
            "singular_value": d.singular_value,
            "indistinct_step": p.noise.map(|n| n / d.singular_value.max(f64::MIN_POSITIVE)),
        })).collect::<Vec<_>>(),
        "seconds": seconds,
        "recovered": recovered.iter().map(|r| json!({
            "seed": r.seed,
            "weights": r.weights,
            "weight_error": r.error,
            "relative_error_along_directions": r.along,
        })).collect::<Vec<_>>(),
    });
    let path = out.join("identifiability.json");
    std::fs::write(&path, serde_json::to_string_pretty(&v)?)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(())
}

/// A recovered weight vector's error split along the directions.
struct Recovered {
    seed: u64,
    weights: Vec<f64>,
    /// `|ŵ - w| / |w|`.
    error: f64,
    /// `(ŵ - w)·v_k / |w|` for each direction `v_k`.
    along: Vec<f64>,
}

/// The recovered weights (seed, weights) of an `upright ioc` run already in `out` (its
/// `summary.json`, one seed or every seed); none when there is no summary. A summary
/// with other true weights, or without weights, is an error naming the file.
fn recovered_weights(out: &Path, truth: &[f64]) -> Result<Vec<(u64, Vec<f64>)>, CliError> {
    let path = out.join("summary.json");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(Vec::new());
    };
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let numbers = |x: &serde_json::Value| -> Option<Vec<f64>> {
        x.as_array()?
            .iter()
            .map(serde_json::Value::as_f64)
            .collect()
    };
    let theirs =
        numbers(&v["truth"]).ok_or_else(|| format!("{}: no `truth` array", path.display()))?;
    if theirs.len() != truth.len() || theirs.iter().zip(truth).any(|(a, b)| (a - b).abs() > 1e-12) {
        return Err(format!(
            "{}: its truth {theirs:?} is not the study's {truth:?}; give another --out",
            path.display()
        )
        .into());
    }
    let runs: Vec<&serde_json::Value> = match v["seeds"].as_array() {
        Some(a) => a.iter().collect(),
        None => vec![&v],
    };
    runs.iter()
        .map(|r| {
            let w = numbers(&r["weights"])
                .filter(|w| w.len() == truth.len())
                .ok_or_else(|| {
                    format!("{}: a seed without {} weights", path.display(), truth.len())
                })?;
            Ok((r["seed"].as_u64().unwrap_or(0), w))
        })
        .collect::<Result<_, String>>()
        .map_err(CliError::from)
}

/// Each recovered weight vector's error against `truth` split along the directions of `s`.
fn split_errors(runs: &[(u64, Vec<f64>)], truth: &[f64], s: &Sensitivity) -> Vec<Recovered> {
    let norm = truth.iter().map(|x| x * x).sum::<f64>().sqrt();
    runs.iter()
        .map(|(seed, w)| {
            let diff: Vec<f64> = w.iter().zip(truth).map(|(a, b)| a - b).collect();
            Recovered {
                seed: *seed,
                error: diff.iter().map(|x| x * x).sum::<f64>().sqrt() / norm,
                along: s
                    .directions
                    .iter()
                    .map(|d| d.weights.iter().zip(&diff).map(|(a, b)| a * b).sum::<f64>() / norm)
                    .collect(),
                weights: w.clone(),
            }
        })
        .collect()
}

/// The recovered weights' errors along the directions, one row per seed.
fn recovered_table(r: &[Recovered], s: &Sensitivity) -> String {
    let k = s.directions.len();
    let mut t = format!(
        "\nError of the recovered weights (summary.json) along each direction, relative to |w| (the squares sum to e_r²):\n\n| Seed | e_r | {} |\n|---|---|{}\n",
        (1..=k).map(|i| format!("direction {i}")).collect::<Vec<_>>().join(" | "),
        "---|".repeat(k)
    );
    for x in r {
        t += &format!(
            "| {} | {:.3} | {} |\n",
            x.seed,
            x.error,
            x.along
                .iter()
                .map(|v| format!("{v:+.3}"))
                .collect::<Vec<_>>()
                .join(" | ")
        );
    }
    t
}

/// The table: one row per direction, most visible first.
fn report(s: &Sensitivity, p: &Probe<'_>) -> String {
    let mut t =
        format!(
        "Sensitivity of the prediction to the weights at w = ({}), central differences of {}.\n\
         Singular value: RMS change ({}) per unit step of the weights along the direction.\n\n\
         | Direction ({}) | Singular value |{}\n|---|---|{}\n",
        p.at.iter().map(|w| format!("{w}")).collect::<Vec<_>>().join(", "),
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
        t += "\nHow far each weight can move with the prediction within the noise:\n\n| Goal | Weight | ± |\n|---|---|---|\n";
        for ((name, w), h) in p.names.iter().zip(p.at).zip(s.indistinct_half_widths(n)) {
            t += &format!("| {name} | {w} | {h:.3} |\n");
        }
    }
    t
}
