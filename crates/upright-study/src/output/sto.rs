//! OpenSim `.sto` tables in OpenSim Moco's `MocoTrajectory` layout.
//!
//! The header holds `key=value` lines and ends with `endheader`; MocoTrajectory's file
//! constructor reads the block sizes `num_states`, `num_controls`, `num_multipliers`,
//! `num_derivatives`, `num_slacks` and `num_parameters` (all required) and, since OpenSim
//! 4.6, `num_input_controls` (optional). Then comes a tab-separated label row starting
//! with `time`, and one row per time. Columns come in blocks, in this order: states,
//! controls, input controls, multipliers, derivatives, slacks, parameters. Parameters
//! have their value in the first row and `nan` below.

use super::error::{io, OutputError, Result};
use super::number;
use std::path::Path;
use upright_analysis::sto::{self, Separator};

/// The column blocks of a MocoTrajectory, in file order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Block {
    /// State variables (`/jointset/<joint>/<coordinate>/value`, `/speed`, ...).
    States,
    /// Controls (`/forceset/<actuator>`).
    Controls,
    /// Input controls (OpenSim 4.6 `InputController`s).
    InputControls,
    /// Lagrange multipliers of kinematic constraints.
    Multipliers,
    /// Derivative variables (implicit-mode accelerations `.../accel`).
    Derivatives,
    /// Slack variables.
    Slacks,
    /// Static parameters.
    Parameters,
}

impl Block {
    /// Every block, in file order.
    pub const ALL: [Block; 7] = [
        Block::States,
        Block::Controls,
        Block::InputControls,
        Block::Multipliers,
        Block::Derivatives,
        Block::Slacks,
        Block::Parameters,
    ];

    /// The header key giving the block's size.
    pub fn header_key(self) -> &'static str {
        match self {
            Block::States => "num_states",
            Block::Controls => "num_controls",
            Block::InputControls => "num_input_controls",
            Block::Multipliers => "num_multipliers",
            Block::Derivatives => "num_derivatives",
            Block::Slacks => "num_slacks",
            Block::Parameters => "num_parameters",
        }
    }

    /// A plain name for messages ("states", "controls", ...).
    pub fn name(self) -> &'static str {
        match self {
            Block::States => "states",
            Block::Controls => "controls",
            Block::InputControls => "input controls",
            Block::Multipliers => "multipliers",
            Block::Derivatives => "derivatives",
            Block::Slacks => "slacks",
            Block::Parameters => "parameters",
        }
    }

    /// Whether MocoTrajectory can read a file whose header lacks this block's key
    /// (only `num_input_controls`, new in OpenSim 4.6).
    fn optional(self) -> bool {
        self == Block::InputControls
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// Header keys the table writes itself; extra metadata may not use them.
const RESERVED: [&str; 11] = [
    "num_states",
    "num_controls",
    "num_input_controls",
    "num_multipliers",
    "num_derivatives",
    "num_slacks",
    "num_parameters",
    "inDegrees",
    "DataType",
    "version",
    "endheader",
];

/// A MocoTrajectory table: labels per block, extra header entries and the rows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MocoTable {
    /// Column labels of each block, indexed like [`Block::ALL`].
    pub labels: [Vec<String>; 7],
    /// Header entries other than the block sizes, `inDegrees`, `DataType` and `version`
    /// (e.g. a solution's `status`), in file order.
    pub metadata: Vec<(String, String)>,
    /// Times (s).
    pub times: Vec<f64>,
    /// One row per time: every column after `time`, blocks in file order.
    pub rows: Vec<Vec<f64>>,
    /// The file line (1-based) of each row, when read from a file (else empty).
    pub lines: Vec<usize>,
}

impl MocoTable {
    /// The labels of `block`.
    pub fn block(&self, block: Block) -> &[String] {
        &self.labels[block.index()]
    }

    /// Set the labels of `block`.
    pub fn set_block(&mut self, block: Block, labels: Vec<String>) {
        self.labels[block.index()] = labels;
    }

    /// Number of columns after `time`.
    pub fn width(&self) -> usize {
        self.labels.iter().map(Vec::len).sum()
    }

    /// Index in a row of the column `name` of `block`.
    pub fn column(&self, block: Block, name: &str) -> Option<usize> {
        let start: usize = Block::ALL[..block.index()]
            .iter()
            .map(|b| self.block(*b).len())
            .sum();
        self.block(block)
            .iter()
            .position(|l| l == name)
            .map(|i| start + i)
    }

    /// The label of row column `j` (0 is the first column after `time`).
    pub fn label(&self, j: usize) -> &str {
        self.labels
            .iter()
            .flatten()
            .nth(j)
            .map_or("?", String::as_str)
    }

    /// The file line of row `i`, or 0 when the table was not read from a file.
    pub fn line(&self, i: usize) -> usize {
        self.lines.get(i).copied().unwrap_or(0)
    }

    /// The file's text, with the header as OpenSim 4.6 writes it (keys sorted, then
    /// `DataType=double`, `version=3`, `endheader`).
    pub fn to_text(&self) -> Result<String> {
        let width = self.width();
        if self.times.len() != self.rows.len() {
            return Err(OutputError::RaggedTable {
                row: 0,
                expected: self.times.len(),
                found: self.rows.len(),
            });
        }
        for (i, r) in self.rows.iter().enumerate() {
            if r.len() != width {
                return Err(OutputError::RaggedTable {
                    row: i,
                    expected: width,
                    found: r.len(),
                });
            }
        }
        let mut header: Vec<(String, String)> = vec![("inDegrees".into(), "no".into())];
        for b in Block::ALL {
            header.push((b.header_key().into(), self.block(b).len().to_string()));
        }
        for (k, v) in &self.metadata {
            check_metadata(k, v)?;
            header.push((k.clone(), v.clone()));
        }
        header.sort_by(|a, b| a.0.cmp(&b.0));
        let mut preamble: Vec<String> = header.iter().map(|(k, v)| format!("{k}={v}")).collect();
        preamble.push("DataType=double".into());
        preamble.push("version=3".into());
        let labels =
            std::iter::once("time").chain(self.labels.iter().flatten().map(String::as_str));
        let rows = self
            .times
            .iter()
            .zip(&self.rows)
            .map(|(t, r)| (*t, r.as_slice()));
        Ok(sto::write(&preamble, labels, rows, number::format))
    }

    /// Write the table to `path`.
    pub fn write(&self, path: &Path) -> Result<()> {
        std::fs::write(path, self.to_text()?).map_err(io(path))
    }

    /// Read a table from `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(io(path))?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Parse the text of a `.sto` file; `file` names it in messages. Lines before
    /// `endheader` without `=` (a name line) are ignored; labels and fields are
    /// tab-separated.
    pub fn parse(text: &str, file: &str) -> Result<Self> {
        let head = sto::header(text);
        if !head.ended {
            return Err(OutputError::NoEndHeader { file: file.into() });
        }
        let header: Vec<(usize, String, String)> = head
            .entries
            .iter()
            .map(|&(n, k, v)| (n, k.to_string(), v.to_string()))
            .collect();
        let mut lines = sto::lines_from(text, head.body);
        let mut table = MocoTable::default();
        let mut sizes = [0usize; 7];
        for b in Block::ALL {
            match header.iter().find(|(_, k, _)| k == b.header_key()) {
                Some((n, k, v)) => {
                    sizes[b.index()] = v.parse().map_err(|_| OutputError::BadHeaderValue {
                        file: file.into(),
                        line: *n,
                        key: k.clone(),
                        value: v.clone(),
                        expected: "a non-negative whole number".into(),
                    })?;
                }
                None if b.optional() => {}
                None => {
                    return Err(OutputError::MissingHeaderKey {
                        file: file.into(),
                        key: b.header_key().into(),
                    })
                }
            }
        }
        for (n, k, v) in &header {
            if k == "inDegrees" && v != "no" {
                return Err(OutputError::BadHeaderValue {
                    file: file.into(),
                    line: *n,
                    key: k.clone(),
                    value: v.clone(),
                    expected: "`no` (a MocoTrajectory is in radians and metres)".into(),
                });
            }
            if !RESERVED.contains(&k.as_str()) && k != "nRows" && k != "nColumns" {
                table.metadata.push((k.clone(), v.clone()));
            }
        }
        let Some((label_line, label_text)) = lines.next() else {
            return Err(OutputError::BadLabels {
                file: file.into(),
                line: text.lines().count() + 1,
                found: "end of file".into(),
            });
        };
        let labels = sto::fields(label_text, Separator::Tab);
        if labels.first() != Some(&"time") {
            return Err(OutputError::BadLabels {
                file: file.into(),
                line: label_line,
                found: label_text.chars().take(60).collect(),
            });
        }
        let expected: usize = sizes.iter().sum();
        if labels.len() - 1 != expected {
            return Err(OutputError::ColumnCount {
                file: file.into(),
                line: label_line,
                expected,
                found: labels.len() - 1,
            });
        }
        let mut start = 1;
        for b in Block::ALL {
            let k = sizes[b.index()];
            table.labels[b.index()] = labels[start..start + k]
                .iter()
                .map(|s| s.trim().to_string())
                .collect();
            start += k;
        }
        for (n, line) in lines {
            let fields = sto::fields(line, Separator::Tab);
            if fields.len() != labels.len() {
                return Err(OutputError::RowLength {
                    file: file.into(),
                    line: n,
                    expected: labels.len(),
                    found: fields.len(),
                });
            }
            let mut values = Vec::with_capacity(fields.len());
            for (j, f) in fields.iter().enumerate() {
                let v = number::parse(f).ok_or_else(|| OutputError::BadNumber {
                    file: file.into(),
                    line: n,
                    column: j + 1,
                    label: labels[j].trim().into(),
                    text: f.trim().chars().take(40).collect(),
                })?;
                values.push(v);
            }
            table.times.push(values[0]);
            values.remove(0);
            table.rows.push(values);
            table.lines.push(n);
        }
        Ok(table)
    }
}

/// Check that a header entry can be written and read back.
fn check_metadata(key: &str, value: &str) -> Result<()> {
    let bad = |reason: &str| {
        Err(OutputError::BadMetadata {
            key: key.into(),
            reason: reason.into(),
        })
    };
    if key.trim().is_empty() || key != key.trim() {
        return bad("keys must be non-empty without surrounding spaces");
    }
    if key.contains('=') || key.contains('\n') || key.contains('\r') {
        return bad("keys may not contain `=` or line breaks");
    }
    if value.contains('\n') || value.contains('\r') {
        return bad("values may not contain line breaks");
    }
    if RESERVED.contains(&key) || key == "nRows" || key == "nColumns" {
        return bad("the table writes this key itself");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> MocoTable {
        let mut t = MocoTable::default();
        t.set_block(
            Block::States,
            vec!["/jointset/j/q/value".into(), "/jointset/j/q/speed".into()],
        );
        t.set_block(Block::Controls, vec!["/forceset/a".into()]);
        t.set_block(Block::Derivatives, vec!["/jointset/j/q/accel".into()]);
        t.set_block(Block::Parameters, vec!["mass".into()]);
        t.metadata.push(("status".into(), "optimal".into()));
        t.times = vec![0.0, 0.5, 1.0];
        t.rows = vec![
            vec![0.1, -2.0, 3.0, 1e-9, 70.5],
            vec![0.2, -2.5, 3.5, 2e-9, f64::NAN],
            vec![1.0 / 3.0, -3.0, 4.0, 3e-9, f64::NAN],
        ];
        t
    }

    #[test]
    fn header_as_opensim_writes_it() {
        let text = small().to_text().unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            &lines[..12],
            &[
                "inDegrees=no",
                "num_controls=1",
                "num_derivatives=1",
                "num_input_controls=0",
                "num_multipliers=0",
                "num_parameters=1",
                "num_slacks=0",
                "num_states=2",
                "status=optimal",
                "DataType=double",
                "version=3",
                "endheader",
            ]
        );
        assert_eq!(
            lines[12],
            "time\t/jointset/j/q/value\t/jointset/j/q/speed\t/forceset/a\t/jointset/j/q/accel\tmass"
        );
        assert_eq!(lines[14], "0.5\t0.2\t-2.5\t3.5\t2e-9\tnan");
    }

    #[test]
    fn round_trip() {
        let t = small();
        let text = t.to_text().unwrap();
        let back = MocoTable::parse(&text, "x.sto").unwrap();
        assert_eq!(back.labels, t.labels);
        assert_eq!(back.metadata, t.metadata);
        assert_eq!(back.times, t.times);
        assert_eq!(back.lines, vec![14, 15, 16]);
        for (a, b) in back.rows.iter().zip(&t.rows) {
            for (x, y) in a.iter().zip(b) {
                assert!(x == y || (x.is_nan() && y.is_nan()));
            }
        }
        assert_eq!(
            back.column(Block::Derivatives, "/jointset/j/q/accel"),
            Some(3)
        );
        assert_eq!(back.column(Block::Controls, "/jointset/j/q/accel"), None);
        assert_eq!(back.label(4), "mass");
    }

    #[test]
    fn reads_a_file_written_by_opensim() {
        // As OpenSim 4.6's MocoTrajectory::write produced it (OpenSimVersion line kept).
        let text = "inDegrees=no\nnum_controls=1\nnum_derivatives=1\nnum_input_controls=0\n\
            num_multipliers=0\nnum_parameters=1\nnum_slacks=0\nnum_states=2\nDataType=double\n\
            version=3\nOpenSimVersion=4.6-2026-06-22-85aaf64\nendheader\n\
            time\t/jointset/j/q/value\t/jointset/j/q/speed\t/forceset/a\t/jointset/j/q/accel\tmass\n\
            0\t1.5\t1.5\t2\t3\t7\n0.5\t1.5\t1.5\t2\t3\tnan\n1\t1.5\t1.5\t2\t3\tnan\n";
        let t = MocoTable::parse(text, "probe.sto").unwrap();
        assert_eq!(t.times, vec![0.0, 0.5, 1.0]);
        assert_eq!(t.rows[0], vec![1.5, 1.5, 2.0, 3.0, 7.0]);
        assert_eq!(t.block(Block::Parameters), &["mass".to_string()]);
        assert_eq!(
            t.metadata,
            vec![("OpenSimVersion".into(), "4.6-2026-06-22-85aaf64".into())]
        );
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let text = small().to_text().unwrap();
        let bad = text.replace("0.5\t0.2\t-2.5", "0.5\t0.2\tx2.5");
        let e = MocoTable::parse(&bad, "bad.sto")
            .err()
            .map(|e| e.to_string());
        assert_eq!(
            e.as_deref(),
            Some("bad.sto, line 15, column 3 (`/jointset/j/q/speed`): `x2.5` is not a number")
        );
        let short = text.replace("\t-2.5", "");
        assert!(matches!(
            MocoTable::parse(&short, "s.sto"),
            Err(OutputError::RowLength {
                line: 15,
                expected: 6,
                found: 5,
                ..
            })
        ));
        let no_slacks = text.replace("num_slacks=0\n", "");
        assert!(matches!(
            MocoTable::parse(&no_slacks, "n.sto"),
            Err(OutputError::MissingHeaderKey { ref key, .. }) if key == "num_slacks"
        ));
        let counts = text.replace("num_states=2", "num_states=3");
        assert!(matches!(
            MocoTable::parse(&counts, "c.sto"),
            Err(OutputError::ColumnCount {
                line: 13,
                expected: 6,
                found: 5,
                ..
            })
        ));
        let degrees = text.replace("inDegrees=no", "inDegrees=yes");
        assert!(matches!(
            MocoTable::parse(&degrees, "d.sto"),
            Err(OutputError::BadHeaderValue { line: 1, .. })
        ));
        assert!(matches!(
            MocoTable::parse("a=1\n", "e.sto"),
            Err(OutputError::NoEndHeader { .. })
        ));
        // Without num_input_controls (OpenSim before 4.6) the file is still read.
        let old = text.replace("num_input_controls=0\n", "");
        assert!(MocoTable::parse(&old, "o.sto").is_ok());
    }

    #[test]
    fn rejects_bad_metadata_and_ragged_rows() {
        let mut t = small();
        t.metadata.push(("num_states".into(), "9".into()));
        assert!(matches!(t.to_text(), Err(OutputError::BadMetadata { .. })));
        let mut t = small();
        t.metadata.push(("note".into(), "two\nlines".into()));
        assert!(matches!(t.to_text(), Err(OutputError::BadMetadata { .. })));
        let mut t = small();
        t.rows[1].pop();
        assert!(matches!(
            t.to_text(),
            Err(OutputError::RaggedTable { row: 1, .. })
        ));
    }
}
