//! OpenSim `.sto` tables of simulated motions: a name line, `key=value` header lines
//! ending with `inDegrees` and `endheader`, a tab-separated label row starting with
//! `time`, then one row per time, numbers in 17-digit scientific notation. The layout
//! itself is written by upright-analysis's `sto` module, which every table writer and
//! reader shares.

use crate::error::{Result, SimError};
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
    /// The file's text (its layout is upright-analysis's [`upright_analysis::sto`]).
    pub fn to_text(&self) -> String {
        let mut preamble = vec![
            self.name.to_string(),
            "version=1".into(),
            format!("nRows={}", self.rows.len()),
            format!("nColumns={}", self.labels.len() + 1),
        ];
        preamble.extend(self.header.iter().map(|(k, v)| format!("{k}={v}")));
        preamble.push("DataType=double".into());
        preamble.push(format!(
            "inDegrees={}",
            if self.in_degrees { "yes" } else { "no" }
        ));
        let labels = std::iter::once("time").chain(self.labels.iter().map(String::as_str));
        let rows = self.rows.iter().map(|(t, r)| (*t, r.as_slice()));
        upright_analysis::sto::write(&preamble, labels, rows, |v| format!("{v:.17e}"))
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
