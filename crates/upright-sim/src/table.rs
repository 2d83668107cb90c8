//! The report as a plain-text table, like the seed's table 3.1: one row per coordinate
//! (degrees for angles, metres for translations; locked ones marked), then contact
//! forces, residuals and timings, one column per method.

use crate::report::{EquilibriumReport, MethodResult};

/// A summary row: label and how to read it from a method's result.
type Row = (&'static str, fn(&MethodResult) -> f64);
use std::fmt::Write as _;

impl EquilibriumReport {
    /// The table (degrees only here, at the edge; the report itself is in radians).
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = write!(s, "{:<28}", "");
        for r in &self.runs {
            let _ = write!(s, "{:>16}", r.method);
        }
        s.push('\n');
        for (name, angle) in &self.coordinate_kinds {
            let locked = if self.locks.contains_key(name) {
                " (locked)"
            } else {
                ""
            };
            let unit = if *angle { "deg" } else { "m" };
            let _ = write!(s, "{:<28}", format!("{name} [{unit}]{locked}"));
            for r in &self.runs {
                let v = r.coordinates.get(name).copied().unwrap_or(f64::NAN);
                let shown = if *angle { v.to_degrees() } else { v };
                let _ = write!(s, "{shown:>16.4}");
            }
            s.push('\n');
        }
        let spheres: Vec<&String> = self
            .runs
            .first()
            .map(|r| r.contact_forces.keys().collect())
            .unwrap_or_default();
        for sp in spheres {
            let _ = write!(s, "{:<28}", format!("{sp} vertical force [N]"));
            for r in &self.runs {
                let f = r.contact_forces.get(sp).map_or(f64::NAN, |f| f[1]);
                let _ = write!(s, "{f:>16.3}");
            }
            s.push('\n');
        }
        let rows: [Row; 6] = [
            ("net force x [N]", |r| r.net_force_newtons[0]),
            ("net force y [N]", |r| r.net_force_newtons[1]),
            ("net moment z [N·m]", |r| r.net_moment_newton_metres[2]),
            ("body weight [N]", |r| r.body_weight_newtons),
            ("settle time [s]", |r| {
                r.settle_time_seconds.unwrap_or(f64::NAN)
            }),
            ("wall time [ms]", |r| r.wall_seconds * 1e3),
        ];
        for (label, f) in rows {
            let _ = write!(s, "{label:<28}");
            for r in &self.runs {
                let _ = write!(s, "{:>16.4}", f(r));
            }
            s.push('\n');
        }
        if let Some(d) = self.max_coordinate_difference {
            let _ = writeln!(s, "largest coordinate difference: {d:.3e} (rad or m)");
        }
        s
    }
}
