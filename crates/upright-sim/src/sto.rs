//! OpenSim `.sto` tables in the MocoTrajectory layout: a name line, `key=value` header
//! lines ending with `inDegrees` and `endheader`, a tab-separated label row starting
//! with `time`, then one row per time.

use crate::error::{Result, SimError};
use std::fmt::Write as _;
use std::path::Path;

/// A table to write: `labels` excludes `time`; each row is `(time, values)`.
pub struct StoTable<'a> {
    /// First line of the file.
    pub name: &'a str,
    /// Extra header entries (`num_states=...`), written before `inDegrees=no`.
    pub header: Vec<(&'a str, String)>,
    /// Column labels after `time`.
    pub labels: Vec<String>,
    /// Rows: time (s) and one value per label.
    pub rows: Vec<(f64, Vec<f64>)>,
    /// The `inDegrees` header: whether rotational columns are in degrees (OpenSim's
    /// motion files, `.mot`) or radians (MocoTrajectory tables).
    pub in_degrees: bool,
}

impl StoTable<'_> {
    /// The file's text.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "{}", self.name);
        let _ = writeln!(s, "version=1");
        let _ = writeln!(s, "nRows={}", self.rows.len());
        let _ = writeln!(s, "nColumns={}", self.labels.len() + 1);
        for (k, v) in &self.header {
            let _ = writeln!(s, "{k}={v}");
        }
        let _ = writeln!(s, "DataType=double");
        let _ = writeln!(
            s,
            "inDegrees={}",
            if self.in_degrees { "yes" } else { "no" }
        );
        let _ = writeln!(s, "endheader");
        s.push_str("time");
        for l in &self.labels {
            s.push('\t');
            s.push_str(l);
        }
        s.push('\n');
        for (t, row) in &self.rows {
            let _ = write!(s, "{t:.17e}");
            for v in row {
                let _ = write!(s, "\t{v:.17e}");
            }
            s.push('\n');
        }
        s
    }

    /// Write to `path`.
    pub fn write(&self, path: &Path) -> Result<()> {
        std::fs::write(path, self.to_text()).map_err(|source| SimError::Io {
            path: path.display().to_string(),
            source,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout() {
        let t = StoTable {
            name: "x",
            header: vec![("num_states", "1".into())],
            labels: vec!["/jointset/j/q/value".into()],
            rows: vec![(0.0, vec![1.5])],
            in_degrees: false,
        };
        let text = t.to_text();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "x");
        assert!(lines.contains(&"inDegrees=no") && lines.contains(&"num_states=1"));
        let end = lines.iter().position(|l| *l == "endheader").unwrap_or(0);
        assert_eq!(lines[end + 1], "time\t/jointset/j/q/value");
        assert!(lines[end + 2].starts_with("0.0"));
    }
}
