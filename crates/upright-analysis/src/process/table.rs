//! Time-series tables from OpenSim `.sto` / `.mot` files or CSV.

use crate::sto::{self, Separator};
use std::path::Path;

/// Errors reading a table, each naming the file and line.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum TableError {
    /// The file cannot be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// File.
        file: String,
        /// What the system said.
        message: String,
    },
    /// The content is malformed.
    #[error("{file}:{line}: {message}")]
    Format {
        /// File.
        file: String,
        /// Line (1-based).
        line: usize,
        /// What is wrong and what would be accepted.
        message: String,
    },
}

/// Columns over time.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names, time excluded.
    pub names: Vec<String>,
    /// Times (s), increasing.
    pub time: Vec<f64>,
    /// One vector per column, aligned with `time`.
    pub columns: Vec<Vec<f64>>,
    /// The `inDegrees` header of a `.sto`/`.mot` (`None` for CSV).
    pub in_degrees: Option<bool>,
}

impl Table {
    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }
}

/// Reads `.sto`, `.mot` (header ending in `endheader`, tab- or space-separated) or CSV (first
/// line the column names, first column time).
pub fn read_table(path: &Path) -> Result<Table, TableError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| TableError::Io {
        file: file.clone(),
        message: e.to_string(),
    })?;
    parse_table(&text, &file)
}

/// Parses the text of a table; `file` names it in errors.
pub fn parse_table(text: &str, file: &str) -> Result<Table, TableError> {
    parse_keyed_table(text, file, &["time"])
}

/// The line (1-based) of a table's column names: the first non-empty one after
/// `endheader` in a `.sto`/`.mot`, the first of a CSV.
pub fn names_line(text: &str) -> usize {
    let body = sto::header(text).body;
    sto::lines_from(text, body).next().map_or(body, |(n, _)| n)
}

/// Parses a table whose first column is named one of `keys` (e.g. `percent` for data over
/// normalised time) and increases; it is returned as [`Table::time`].
pub fn parse_keyed_table(text: &str, file: &str, keys: &[&str]) -> Result<Table, TableError> {
    let err = |line: usize, message: String| TableError::Format {
        file: file.to_string(),
        line,
        message,
    };
    let head = sto::header(text);
    let sep = match head.ended {
        true => Separator::Whitespace,
        false => Separator::Comma,
    };
    let in_degrees = head.get("inDegrees").map(|v| v == "yes");
    let mut body = sto::lines_from(text, head.body);
    let Some((names_at, header)) = body.next() else {
        return Err(err(
            head.body,
            "no column-name line (expected `time` then one name per column)".into(),
        ));
    };
    let names: Vec<String> = sto::fields(header, sep)
        .into_iter()
        .map(String::from)
        .collect();
    if !names.first().is_some_and(|s| keys.contains(&s.as_str())) || names.len() < 2 {
        let keys: Vec<String> = keys.iter().map(|k| format!("`{k}`")).collect();
        return Err(err(
            names_at,
            format!(
                "the first column must be {} followed by at least one column; found {names:?}",
                keys.join(" or ")
            ),
        ));
    }
    let ncol = names.len() - 1;
    let mut time = Vec::new();
    let mut columns = vec![Vec::new(); ncol];
    for (n, l) in body {
        let fields = sto::fields(l, sep);
        if fields.len() != ncol + 1 {
            return Err(err(
                n,
                format!(
                    "{} values, expected {} (time and {} columns)",
                    fields.len(),
                    ncol + 1,
                    ncol
                ),
            ));
        }
        let mut row = Vec::with_capacity(ncol + 1);
        for f in &fields {
            let v: f64 = f
                .parse()
                .map_err(|_| err(n, format!("`{f}` is not a number")))?;
            if !v.is_finite() {
                return Err(err(n, format!("`{f}` is not finite")));
            }
            row.push(v);
        }
        if let Some(&last) = time.last() {
            if row[0] <= last {
                return Err(err(
                    n,
                    format!(
                        "{} {} does not increase (previous {last})",
                        names[0], row[0]
                    ),
                ));
            }
        }
        time.push(row[0]);
        for (c, v) in columns.iter_mut().zip(&row[1..]) {
            c.push(*v);
        }
    }
    if time.len() < 4 {
        return Err(err(
            text.lines().count(),
            format!("{} data rows; at least 4 are needed", time.len()),
        ));
    }
    Ok(Table {
        names: names[1..].to_vec(),
        time,
        columns,
        in_degrees,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_sto_and_csv() {
        let sto = "name\nversion=1\ninDegrees=yes\nendheader\ntime\thip\tknee\n0\t1\t2\n0.1\t1.5\t2\n0.2\t2\t2\n0.3\t2.5\t2\n";
        let t = parse_table(sto, "a.sto").unwrap();
        assert_eq!(t.names, vec!["hip", "knee"]);
        assert_eq!(t.in_degrees, Some(true));
        assert_eq!(t.column("hip").unwrap(), &[1.0, 1.5, 2.0, 2.5]);
        let csv = "time,hip\n0,1\n1,2\n2,3\n3,4\n";
        assert_eq!(
            parse_table(csv, "b.csv").unwrap().time,
            vec![0.0, 1.0, 2.0, 3.0]
        );
    }

    #[test]
    fn errors_name_file_and_line() {
        let e = parse_table("time,hip\n0,1\n1,x\n", "c.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("c.csv:3") && e.contains("`x`"), "{e}");
        let e = parse_table("t,hip\n0,1\n", "d.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("d.csv:1") && e.contains("time"), "{e}");
        let e = parse_table("time,hip\n0,1\n0,2\n1,3\n2,3\n", "e.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("does not increase"), "{e}");
    }
}
