//! The tables of a sweep: `sweep.csv` (one row per member) and `sweep.md` (the seed's
//! table 3.4 layout: peaks per side, members as columns, with the percentage change
//! against the first member; and its figure 3.11 as a table of peak vertical ground
//! reaction force per side).

use crate::output::SidePeaks;
use crate::sweep_run::MemberResult;
use std::fmt::Write;

/// The peak figures, with their labels and units.
pub const PEAKS: [(&str, &str, &str); 6] = [
    ("hip_extension_moment", "Peak hip extension moment", "N·m"),
    ("knee_extension_moment", "Peak knee extension moment", "N·m"),
    (
        "ankle_plantarflexion_moment",
        "Peak ankle plantarflexion moment",
        "N·m",
    ),
    (
        "grf_vertical_peak_bw",
        "Peak vertical ground reaction force",
        "BW",
    ),
    (
        "ankle_dorsiflexion_peak_deg",
        "Peak ankle dorsiflexion",
        "deg",
    ),
    ("hip_flexion_peak_deg", "Peak hip flexion", "deg"),
];

/// The value of peak `key` in `p`.
pub fn peak(p: &SidePeaks, key: &str) -> f64 {
    match key {
        "hip_extension_moment" => p.hip_extension_moment,
        "knee_extension_moment" => p.knee_extension_moment,
        "ankle_plantarflexion_moment" => p.ankle_plantarflexion_moment,
        "grf_vertical_peak_bw" => p.grf_vertical_peak_bw,
        "ankle_dorsiflexion_peak_deg" => p.ankle_dorsiflexion_peak_deg,
        "hip_flexion_peak_deg" => p.hip_flexion_peak_deg,
        _ => f64::NAN,
    }
}

/// Percentage change of `v` against `base`.
pub fn change_pct(v: f64, base: f64) -> f64 {
    100.0 * (v - base) / base.abs()
}

fn sides(results: &[MemberResult]) -> Vec<String> {
    results
        .first()
        .map(|r| r.summary.peaks.keys().cloned().collect())
        .unwrap_or_default()
}

fn member_label(r: &MemberResult) -> String {
    r.member
        .iter()
        .map(|(k, v)| format!("{k} = {}", crate::sweep_run::short_value(*v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `sweep.csv`: parameters, outcome, and every peak per side with its change against the
/// first member.
pub fn sweep_csv(results: &[MemberResult]) -> String {
    let mut out = String::new();
    let names: Vec<String> = results
        .first()
        .map(|r| r.member.iter().map(|(k, _)| k.clone()).collect())
        .unwrap_or_default();
    let sides = sides(results);
    let mut header: Vec<String> = names.clone();
    header.extend(
        [
            "status",
            "converged",
            "iterations",
            "objective",
            "solve_seconds",
            "seat_off_time",
        ]
        .map(String::from),
    );
    for s in &sides {
        for (k, _, _) in PEAKS {
            header.push(format!("{s}.{k}"));
            header.push(format!("{s}.{k}.change_pct"));
        }
    }
    let _ = writeln!(out, "{}", header.join(","));
    let base = results.first();
    for r in results {
        let mut row: Vec<String> = r.member.iter().map(|(_, v)| format!("{v}")).collect();
        let s = &r.summary;
        row.push(s.status.to_string());
        row.push(s.converged.to_string());
        row.push(s.iterations.to_string());
        row.push(format!("{}", s.objective));
        row.push(format!("{}", s.solve_seconds));
        row.push(s.seat_off_time.map_or(String::new(), |t| format!("{t}")));
        for side in &sides {
            for (k, _, _) in PEAKS {
                let v = s.peaks.get(side).map_or(f64::NAN, |p| peak(p, k));
                let b = base
                    .and_then(|b| b.summary.peaks.get(side))
                    .map_or(f64::NAN, |p| peak(p, k));
                row.push(format!("{v}"));
                row.push(format!("{:.3}", change_pct(v, b)));
            }
        }
        let _ = writeln!(out, "{}", row.join(","));
    }
    out
}

/// `sweep.md`: the peaks table (members as columns, change against the first member in
/// brackets), the peak vertical force per side, and each member's outcome.
pub fn sweep_md(title: &str, results: &[MemberResult]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# {title}\n");
    let sides = sides(results);
    let cols: Vec<String> = results.iter().map(member_label).collect();
    let _ = writeln!(
        out,
        "Peaks per side; in brackets the change against `{}`.\n",
        cols.first().cloned().unwrap_or_default()
    );
    let _ = writeln!(out, "| quantity | side | {} |", cols.join(" | "));
    let _ = writeln!(out, "|---|---|{}", "---|".repeat(cols.len()));
    for (k, label, unit) in PEAKS {
        for side in &sides {
            let base = results
                .first()
                .and_then(|b| b.summary.peaks.get(side))
                .map_or(f64::NAN, |p| peak(p, k));
            let cells: Vec<String> = results
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    let v = r.summary.peaks.get(side).map_or(f64::NAN, |p| peak(p, k));
                    if i == 0 {
                        format!("{v:.3}")
                    } else {
                        format!("{v:.3} ({:+.1} %)", change_pct(v, base))
                    }
                })
                .collect();
            let _ = writeln!(out, "| {label} ({unit}) | {side} | {} |", cells.join(" | "));
        }
    }
    let _ = writeln!(
        out,
        "\n## Peak vertical ground reaction force per side (BW)\n"
    );
    let _ = writeln!(out, "| member | {} |", sides.join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(sides.len()));
    for r in results {
        let cells: Vec<String> = sides
            .iter()
            .map(|s| {
                r.summary
                    .peaks
                    .get(s)
                    .map_or("—".into(), |p| format!("{:.3}", p.grf_vertical_peak_bw))
            })
            .collect();
        let _ = writeln!(out, "| {} | {} |", member_label(r), cells.join(" | "));
    }
    let _ = writeln!(out, "\n## Solves\n");
    let _ = writeln!(
        out,
        "| member | status | iterations | objective | solve (s) | seat-off (s) | optimum from |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|");
    for r in results {
        let s = &r.summary;
        let _ = writeln!(
            out,
            "| {} | {}{} | {} | {:.6} | {:.2} | {} | {} |",
            member_label(r),
            s.status,
            if s.converged {
                ""
            } else {
                " **(not converged)**"
            },
            s.iterations,
            s.objective,
            s.solve_seconds,
            s.seat_off_time.map_or("—".into(), |t| format!("{t:.3}")),
            s.origin.as_deref().unwrap_or("its own starts")
        );
    }
    let order = feasible_set_order(results);
    if !order.is_empty() {
        let _ = writeln!(out, "\n## Feasible sets\n");
        for line in order {
            let _ = writeln!(out, "- {line}");
        }
    }
    out
}

/// Whether member `a`'s feasible set contains `b`'s: they differ only in coordinate
/// bounds (`bounds.<coordinate>.min`/`.max`), each of `a`'s at least as loose.
fn contains(a: &[(String, f64)], b: &[(String, f64)]) -> bool {
    a.len() == b.len()
        && a != b
        && a.iter().zip(b).all(|((na, va), (nb, vb))| {
            na == nb
                && if na.starts_with("bounds.") && na.ends_with(".max") {
                    va >= vb
                } else if na.starts_with("bounds.") && na.ends_with(".min") {
                    va <= vb
                } else {
                    va == vb
                }
        })
}

/// For sweeps over coordinate bounds: every pair of converged members where one's
/// feasible set contains the other's, checked that the looser one costs no more; a line
/// per pair that breaks it (the looser member stopped in a worse local optimum), or one
/// line saying the order holds.
pub fn feasible_set_order(results: &[MemberResult]) -> Vec<String> {
    let mut lines = Vec::new();
    let mut pairs = 0;
    for a in results.iter().filter(|r| r.summary.converged) {
        for b in results.iter().filter(|r| r.summary.converged) {
            if !contains(&a.member, &b.member) {
                continue;
            }
            pairs += 1;
            let (ja, jb) = (a.summary.objective, b.summary.objective);
            if ja > jb + 1e-9 * jb.abs() {
                lines.push(format!(
                    "**{}** contains the feasible set of {} but ends costlier ({ja:.6} > {jb:.6}): a worse local optimum",
                    member_label(a),
                    member_label(b)
                ));
            }
        }
    }
    if pairs > 0 && lines.is_empty() {
        lines.push(format!(
            "objectives do not decrease as the bounds tighten ({pairs} nested pairs checked)"
        ));
    }
    lines
}

/// Writes `sweep.csv` and `sweep.md` (titled `title`) of `results` into `out`; returns the
/// markdown.
pub fn write_tables(
    out: &std::path::Path,
    title: &str,
    results: &[MemberResult],
) -> Result<String, String> {
    let csv = out.join("sweep.csv");
    std::fs::write(&csv, sweep_csv(results)).map_err(|e| format!("{}: {e}", csv.display()))?;
    let md = sweep_md(title, results);
    let path = out.join("sweep.md");
    std::fs::write(&path, &md).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(md)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::summary::NlpSize;
    use crate::output::Summary;
    use std::collections::BTreeMap;

    fn result(k: f64, knee: f64, grf: f64) -> MemberResult {
        let p = SidePeaks {
            hip_extension_moment: 30.0,
            knee_extension_moment: knee,
            ankle_plantarflexion_moment: 50.0,
            grf_vertical_peak_bw: grf,
            ankle_dorsiflexion_peak_deg: 8.0,
            hip_flexion_peak_deg: 110.0,
        };
        MemberResult {
            member: vec![("prosthesis.stiffness".into(), k)],
            dir: std::path::PathBuf::from("x"),
            summary: Summary {
                status: upright_ocp::SolveStatus::Optimal,
                converged: true,
                iterations: 10,
                objective: 100.0,
                goals: BTreeMap::new(),
                solve_seconds: 1.0,
                nlp: NlpSize {
                    variables: 1,
                    constraints: 1,
                },
                body_weight_newtons: 600.0,
                seat_off_time: Some(0.5),
                peaks: [("amputated".to_string(), p), ("intact".to_string(), p)].into(),
                parameters: BTreeMap::new(),
                worst_violations: vec![],
                run: None,
                muscles: None,
                plausibility: None,
                search: None,
                origin: None,
            },
        }
    }

    #[test]
    fn a_looser_member_that_costs_more_is_reported() {
        let member = |max: f64, objective: f64| {
            let mut r = result(400.0, 50.0, 1.0);
            r.member = vec![("bounds.ankle_angle_l.max".into(), max)];
            r.summary.objective = objective;
            r
        };
        // 15 deg contains 10 deg contains 5 deg.
        let ok = vec![
            member(0.26, 100.0),
            member(0.17, 110.0),
            member(0.09, 120.0),
        ];
        let lines = feasible_set_order(&ok);
        assert_eq!(lines.len(), 1);
        assert!(lines[0].contains("3 nested pairs"), "{lines:?}");
        let bad = vec![
            member(0.26, 100.0),
            member(0.17, 130.0),
            member(0.09, 120.0),
        ];
        let lines = feasible_set_order(&bad);
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert!(
            lines[0].contains("ends costlier (130.000000 > 120.000000)"),
            "{lines:?}"
        );
        // Other parameters: no nesting, nothing said.
        assert!(feasible_set_order(&[result(400.0, 1.0, 1.0), result(600.0, 1.0, 1.0)]).is_empty());
    }

    #[test]
    fn tables_give_changes_against_the_first_member() {
        let r = vec![result(400.0, 50.0, 1.0), result(800.0, 55.0, 0.9)];
        let csv = sweep_csv(&r);
        let lines: Vec<&str> = csv.lines().collect();
        let header: Vec<&str> = lines[0].split(',').collect();
        let row: Vec<&str> = lines[2].split(',').collect();
        let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
        assert_eq!(row[col("prosthesis.stiffness")], "800");
        assert_eq!(
            row[col("intact.knee_extension_moment.change_pct")],
            "10.000"
        );
        assert_eq!(
            row[col("amputated.grf_vertical_peak_bw.change_pct")],
            "-10.000"
        );
        let md = sweep_md("t", &r);
        assert!(
            md.contains(
                "| Peak knee extension moment (N·m) | intact | 50.000 | 55.000 (+10.0 %) |"
            ),
            "{md}"
        );
        assert!(
            md.contains("| prosthesis.stiffness = 800 | 0.900 | 0.900 |"),
            "{md}"
        );
    }
}
