//! How solutions are shown: a short human summary, or one JSON object.

use serde_json::json;
use upright_ocp::Solution;

/// The JSON object printed by `--json`.
pub fn solution_json(s: &Solution) -> serde_json::Value {
    json!({
        "status": s.status.name(),
        "converged": s.converged(),
        "backend_status": s.backend_status,
        "solver": s.backend,
        "transcription": s.scheme.name(),
        "intervals": s.intervals,
        "iterations": s.iterations,
        "objective": s.objective,
        "terms": s.terms.iter().map(|t| json!({
            "name": t.name, "weight": t.weight, "value": t.value, "weighted": t.weighted
        })).collect::<Vec<_>>(),
        "solve_seconds": s.timings.total_seconds,
        "timings": s.timings,
        "max_violation": s.max_violation,
        "worst_violations": s.worst_violations,
        "nlp": {"variables": s.nlp_variables, "constraints": s.nlp_constraints},
    })
}

/// The human summary.
pub fn solution_human(s: &Solution) {
    println!(
        "status      {} ({} via {}, backend said {})",
        s.status,
        s.scheme.name(),
        s.backend,
        s.backend_status
    );
    println!("iterations  {}", s.iterations);
    println!("objective   {:.10}", s.objective);
    for t in &s.terms {
        println!(
            "  {:<20} {:>14.8}  (weight {}, value {:.8})",
            t.name, t.weighted, t.weight, t.value
        );
    }
    println!(
        "time        {:.4} s  (set-up {:.4}, functions+derivatives {:.4}, solver {:.4})",
        s.timings.total_seconds,
        s.timings.setup_seconds,
        s.timings.evaluation_seconds,
        s.timings.solver_seconds
    );
    println!(
        "nlp         {} variables, {} constraints, {} intervals",
        s.nlp_variables, s.nlp_constraints, s.intervals
    );
    println!("violation   {:.3e} (largest)", s.max_violation);
    if !s.converged() {
        println!("worst constraints:");
        for v in &s.worst_violations {
            println!("  {v}");
        }
    }
}
