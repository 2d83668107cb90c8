//! The layout of OpenSim's table files, read and written in one place: a header of
//! `key=value` lines (and name lines without `=`) ending with `endheader`, a line of
//! column labels starting with the time column, then one row per time. `.sto` and `.mot`
//! files follow it; a CSV file is the same without the header.
//!
//! This module knows the layout only. What a header must hold (a MocoTrajectory's block
//! sizes, a motion's `inDegrees`), how numbers are checked and which columns must be
//! there belong to the readers built on it ([`crate::process::table`] and the result
//! files' `MocoTable`); how numbers are written belongs to the writers.

/// The header of a table's text.
#[derive(Debug, Clone, PartialEq)]
pub struct Header<'a> {
    /// The `key=value` lines before `endheader`, with their line (1-based), key and value
    /// trimmed, in file order.
    pub entries: Vec<(usize, &'a str, &'a str)>,
    /// Whether an `endheader` line was found (a CSV has none).
    pub ended: bool,
    /// The line (1-based) after `endheader`, or 1 when there is no header.
    pub body: usize,
}

impl Header<'_> {
    /// The value of `key`, if the header has it (the first one in the file).
    pub fn get(&self, key: &str) -> Option<&str> {
        self.entries
            .iter()
            .find(|(_, k, _)| *k == key)
            .map(|(_, _, v)| *v)
    }
}

/// Reads the header of `text`: every line up to `endheader`, or none if the text has no
/// `endheader` line.
pub fn header(text: &str) -> Header<'_> {
    let mut entries = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line == "endheader" {
            return Header {
                entries,
                ended: true,
                body: i + 2,
            };
        }
        if let Some((k, v)) = line.split_once('=') {
            entries.push((i + 1, k.trim(), v.trim()));
        }
    }
    Header {
        entries: Vec::new(),
        ended: false,
        body: 1,
    }
}

/// How the fields of a line are separated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Separator {
    /// Tabs, one per field boundary (MocoTrajectory files: labels may hold spaces).
    Tab,
    /// Runs of tabs and spaces (motion files as OpenSim's tools and other programs write
    /// them).
    Whitespace,
    /// Commas (CSV).
    Comma,
}

/// The fields of `line` (its line ending removed), split by `sep`. Tab and comma fields are
/// trimmed; whitespace runs give no empty fields.
pub fn fields(line: &str, sep: Separator) -> Vec<&str> {
    let line = line.trim_end_matches('\r');
    match sep {
        Separator::Tab => line.split('\t').map(str::trim).collect(),
        Separator::Whitespace => line.split(['\t', ' ']).filter(|s| !s.is_empty()).collect(),
        Separator::Comma => line.split(',').map(str::trim).collect(),
    }
}

/// The non-empty lines of `text` from line `from` (1-based) on, each with its line number.
pub fn lines_from(text: &str, from: usize) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .skip(from.saturating_sub(1))
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty())
}

/// A table's text: the `preamble` lines (name line and `key=value` entries, in the order
/// given), `endheader`, the tab-separated `labels` (the time column's first), then one
/// line per row, `time` and the row's values each written by `number`.
pub fn write<'a>(
    preamble: &[String],
    labels: impl IntoIterator<Item = &'a str>,
    rows: impl IntoIterator<Item = (f64, &'a [f64])>,
    number: impl Fn(f64) -> String,
) -> String {
    let mut s = String::new();
    for line in preamble {
        s.push_str(line);
        s.push('\n');
    }
    s.push_str("endheader\n");
    for (i, l) in labels.into_iter().enumerate() {
        if i > 0 {
            s.push('\t');
        }
        s.push_str(l);
    }
    s.push('\n');
    for (t, row) in rows {
        s.push_str(&number(t));
        for v in row {
            s.push('\t');
            s.push_str(&number(*v));
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_entries_lines_and_body() {
        let text = "walk\nversion=1\n inDegrees = yes \nendheader\n\ntime\tq\n0\t1\n";
        let h = header(text);
        assert!(h.ended);
        assert_eq!(
            h.entries,
            vec![(2, "version", "1"), (3, "inDegrees", "yes")]
        );
        assert_eq!(h.get("inDegrees"), Some("yes"));
        assert_eq!(h.get("nRows"), None);
        assert_eq!(h.body, 5);
        let first: Vec<_> = lines_from(text, h.body).collect();
        assert_eq!(first, vec![(6, "time\tq"), (7, "0\t1")]);
        let csv = header("time,q\n0,1\n");
        assert!(!csv.ended && csv.entries.is_empty());
        assert_eq!(csv.body, 1);
    }

    #[test]
    fn fields_by_separator() {
        assert_eq!(fields("a b\t c\r", Separator::Tab), ["a b", "c"]);
        assert_eq!(fields("a  b\t\tc", Separator::Whitespace), ["a", "b", "c"]);
        assert_eq!(fields(" a, b ,c", Separator::Comma), ["a", "b", "c"]);
    }

    #[test]
    fn written_text_reads_back() {
        let rows = [vec![1.0, 2.5], vec![3.0, -4.0]];
        let text = write(
            &["name".into(), "inDegrees=no".into()],
            ["time", "a", "b"],
            [(0.0, &rows[0][..]), (0.5, &rows[1][..])],
            |v| format!("{v}"),
        );
        assert_eq!(
            text,
            "name\ninDegrees=no\nendheader\ntime\ta\tb\n0\t1\t2.5\n0.5\t3\t-4\n"
        );
        let h = header(&text);
        assert_eq!(h.get("inDegrees"), Some("no"));
        let body: Vec<Vec<&str>> = lines_from(&text, h.body)
            .map(|(_, l)| fields(l, Separator::Tab))
            .collect();
        assert_eq!(body[0], ["time", "a", "b"]);
        assert_eq!(body[2], ["0.5", "3", "-4"]);
    }
}
