//! Marker trajectories in the `.trc` format of motion-capture systems (OpenSim's marker
//! files): a `PathFileType` line, a line of header keys and one of their values
//! (`DataRate`, `NumFrames`, `NumMarkers`, `Units`, ...), the marker names (each over
//! three columns, after `Frame#` and `Time`), the coordinate labels (`X1 Y1 Z1 ...`), then
//! one row per frame. A marker a camera lost in a frame is blank there (or `NaN`); rows
//! may stop before their last markers.

use super::table::TableError;
use std::path::Path;

/// Marker positions over time, in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerTable {
    /// Marker names in file order.
    pub names: Vec<String>,
    /// Frame times (s), increasing.
    pub time: Vec<f64>,
    /// Per frame, per marker: its position (m), `None` where the marker is missing.
    pub frames: Vec<Vec<Option<[f64; 3]>>>,
    /// `DataRate` of the header (Hz).
    pub rate: f64,
    /// The header's `Units` as written (`mm`, `m`, ...).
    pub units: String,
}

impl MarkerTable {
    /// Index of the marker named `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Per marker, the number of frames it is missing in.
    pub fn missing_counts(&self) -> Vec<usize> {
        (0..self.names.len())
            .map(|m| self.frames.iter().filter(|f| f[m].is_none()).count())
            .collect()
    }
}

/// Metres per unit of the `Units` header values a file may use.
fn metres_per(units: &str) -> Option<f64> {
    match units {
        "mm" => Some(1e-3),
        "cm" => Some(1e-2),
        "m" => Some(1.0),
        _ => None,
    }
}

/// Reads a `.trc` file.
pub fn read_trc(path: &Path) -> Result<MarkerTable, TableError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| TableError::Io {
        file: file.clone(),
        message: e.to_string(),
    })?;
    parse_trc(&text, &file)
}

/// Parses the text of a `.trc` file; `file` names it in errors.
pub fn parse_trc(text: &str, file: &str) -> Result<MarkerTable, TableError> {
    let err = |line: usize, message: String| TableError::Format {
        file: file.to_string(),
        line,
        message,
    };
    let lines: Vec<&str> = text.lines().map(|l| l.trim_end_matches('\r')).collect();
    let line = |i: usize| lines.get(i).copied().unwrap_or("");
    if !line(0).starts_with("PathFileType") {
        return Err(err(
            1,
            format!(
                "expected a .trc file starting with 'PathFileType', found '{}'",
                clip(line(0))
            ),
        ));
    }
    if lines.len() < 5 {
        return Err(err(
            lines.len().max(1),
            "the file ends inside its header (a .trc header has five lines: PathFileType, \
             header keys, their values, marker names, X/Y/Z labels)"
                .into(),
        ));
    }
    let keys: Vec<&str> = line(1).split('\t').map(str::trim).collect();
    let values: Vec<&str> = line(2).split('\t').map(str::trim).collect();
    let header = |key: &str| -> Result<&str, TableError> {
        let k = keys.iter().position(|k| *k == key).ok_or_else(|| {
            err(
                2,
                format!("the header has no '{key}' (its keys: {})", keys.join(", ")),
            )
        })?;
        values
            .get(k)
            .copied()
            .filter(|v| !v.is_empty())
            .ok_or_else(|| err(3, format!("no value under the header key '{key}'")))
    };
    let number = |key: &str| -> Result<f64, TableError> {
        let v = header(key)?;
        v.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| err(3, format!("{key} = '{v}' is not a number")))
    };
    let units = header("Units")?.to_string();
    let scale = metres_per(&units).ok_or_else(|| {
        err(
            3,
            format!("Units = '{units}' is not a length unit this reader knows (mm, cm or m)"),
        )
    })?;
    let rate = number("DataRate")?;
    let n_markers = number("NumMarkers")?;
    if n_markers < 0.0 || n_markers.fract() != 0.0 {
        return Err(err(3, format!("NumMarkers = {n_markers} is not a count")));
    }
    let n_markers = n_markers as usize;
    let cells: Vec<&str> = line(3).split('\t').map(str::trim).collect();
    if cells.len() < 2 || cells[0] != "Frame#" || cells[1] != "Time" {
        return Err(err(
            4,
            "expected the marker-name line to start with 'Frame#' and 'Time'".into(),
        ));
    }
    let names: Vec<String> = cells[2..]
        .iter()
        .filter(|c| !c.is_empty())
        .map(|c| c.to_string())
        .collect();
    if names.len() != n_markers {
        return Err(err(
            4,
            format!(
                "the header says NumMarkers = {n_markers} but this line names {} markers",
                names.len()
            ),
        ));
    }
    if let Some(dup) = names
        .iter()
        .enumerate()
        .find(|(i, n)| names[..*i].contains(n))
    {
        return Err(err(4, format!("marker '{}' is named twice", dup.1)));
    }
    let mut time: Vec<f64> = Vec::new();
    let mut frames = Vec::new();
    for (i, raw) in lines.iter().enumerate().skip(5) {
        if raw.trim().is_empty() {
            continue;
        }
        let at = i + 1;
        let fields: Vec<&str> = raw.split('\t').map(str::trim).collect();
        let used = fields
            .iter()
            .rposition(|f| !f.is_empty())
            .map_or(0, |k| k + 1);
        if used > 2 + 3 * n_markers {
            return Err(err(
                at,
                format!(
                    "{used} columns, but Frame#, Time and {n_markers} markers make {}",
                    2 + 3 * n_markers
                ),
            ));
        }
        let t = fields.get(1).copied().unwrap_or("");
        let t: f64 = t
            .parse()
            .ok()
            .filter(|x: &f64| x.is_finite())
            .ok_or_else(|| {
                err(
                    at,
                    format!("column 2 (Time): '{}' is not a number", clip(t)),
                )
            })?;
        if let Some(&last) = time.last() {
            if t <= last {
                return Err(err(
                    at,
                    format!("time {t} does not increase (the previous frame is at {last})"),
                ));
            }
        }
        let mut row = Vec::with_capacity(n_markers);
        for (m, name) in names.iter().enumerate() {
            let mut xyz = [0.0; 3];
            let mut blank = 0;
            for (k, v) in xyz.iter_mut().enumerate() {
                let col = 2 + 3 * m + k;
                let cell = fields.get(col).copied().unwrap_or("");
                if cell.is_empty() || cell.eq_ignore_ascii_case("nan") {
                    blank += 1;
                    continue;
                }
                let x: f64 = cell
                    .parse()
                    .ok()
                    .filter(|x: &f64| x.is_finite())
                    .ok_or_else(|| {
                        err(
                            at,
                            format!(
                                "column {} ({name} {}): '{}' is not a number",
                                col + 1,
                                ["X", "Y", "Z"][k],
                                clip(cell)
                            ),
                        )
                    })?;
                *v = x * scale;
            }
            match blank {
                0 => row.push(Some(xyz)),
                3 => row.push(None),
                _ => {
                    return Err(err(
                        at,
                        format!(
                            "marker {name} has {} of its three coordinates (a missing marker \
                             leaves all three blank or NaN)",
                            3 - blank
                        ),
                    ))
                }
            }
        }
        time.push(t);
        frames.push(row);
    }
    if frames.is_empty() {
        return Err(err(lines.len(), "the file has no frames".into()));
    }
    Ok(MarkerTable {
        names,
        time,
        frames,
        rate,
        units,
    })
}

/// At most 40 characters of `s`, for messages.
fn clip(s: &str) -> String {
    let mut out: String = s.chars().take(40).collect();
    if s.chars().count() > 40 {
        out.push_str("...");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trc(units: &str, rows: &[&str]) -> String {
        let mut s = String::from(
            "PathFileType\t4\t(X/Y/Z)\tt.trc\n\
             DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n",
        );
        s.push_str(&format!("100\t100\t{}\t2\t{units}\n", rows.len()));
        s.push_str("Frame#\tTime\tA\t\t\tB\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n");
        for r in rows {
            s.push_str(r);
            s.push('\n');
        }
        s
    }

    #[test]
    fn reads_units_and_missing_markers() {
        let t = parse_trc(
            &trc(
                "mm",
                &[
                    "1\t0.00\t1\t2\t3\t4\t5\t6",
                    "2\t0.01\t1\t2\t3\t\t\t",
                    "3\t0.02\t7\t8\t9",
                ],
            ),
            "t.trc",
        )
        .unwrap();
        assert_eq!(t.names, ["A", "B"]);
        assert_eq!(t.time, [0.0, 0.01, 0.02]);
        assert_eq!(t.frames[0][1], Some([0.004, 0.005, 0.006]));
        assert_eq!(t.frames[1][1], None);
        assert_eq!(
            t.frames[2][1], None,
            "a row may stop before its last markers"
        );
        assert_eq!(t.missing_counts(), [0, 2]);
        let m = parse_trc(&trc("m", &["1\t0\t1\t2\t3\tNaN\tnan\tNaN"]), "t.trc").unwrap();
        assert_eq!(m.frames[0], [Some([1.0, 2.0, 3.0]), None]);
    }

    #[test]
    fn bad_files_name_line_and_column() {
        let e = |text: String| parse_trc(&text, "t.trc").unwrap_err().to_string();
        let msg = e(trc("inch", &["1\t0\t1\t2\t3\t4\t5\t6"]));
        assert!(
            msg.starts_with("t.trc:3:") && msg.contains("'inch'"),
            "{msg}"
        );
        let msg = e(trc("mm", &["1\t0\t1\t2\tx\t4\t5\t6"]));
        assert!(
            msg.starts_with("t.trc:7:") && msg.contains("column 5 (A Z)"),
            "{msg}"
        );
        let msg = e(trc("mm", &["1\t0\t1\t2\t3\t4\t5\t6\t7"]));
        assert!(msg.contains("9 columns"), "{msg}");
        let msg = e(trc("mm", &["1\t0\t1\t\t3\t4\t5\t6"]));
        assert!(msg.contains("marker A has 2 of its three"), "{msg}");
        let msg = e(trc("mm", &["1\t0.1\t1\t2\t3", "2\t0.1\t1\t2\t3"]));
        assert!(
            msg.starts_with("t.trc:8:") && msg.contains("does not increase"),
            "{msg}"
        );
        let msg = e(trc("mm", &[]).replace("\t2\tmm", "\t3\tmm"));
        assert!(
            msg.contains("NumMarkers = 3 but this line names 2"),
            "{msg}"
        );
        let msg = e(trc("mm", &[]).replace("\tUnits", "\tUnitz"));
        assert!(msg.contains("no 'Units'"), "{msg}");
        let msg = e("hello".into());
        assert!(msg.contains("PathFileType"), "{msg}");
        let msg = e(trc("mm", &[]));
        assert!(msg.contains("no frames"), "{msg}");
    }
}
