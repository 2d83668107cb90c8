//! Output files with what may change from run to run masked: timings (JSON keys
//! containing `seconds`, CSV columns named `*seconds*`, Markdown columns `solve (s)`,
//! the report's solve-time rows and IOC time column, times printed as `<n> s`) and the
//! folders of the checkout and of the test (`$REPO`, `$SHARED`, `$OUT`).

/// The folders replaced by names: (path, name), longest first.
pub struct Places(pub Vec<(String, &'static str)>);

impl Places {
    /// Every place replaced by its name in `text`.
    pub fn apply(&self, text: &str) -> String {
        let mut t = text.to_string();
        for (path, name) in &self.0 {
            t = t.replace(path.as_str(), name);
        }
        t
    }
}

/// `text` of file `name` with its timings masked.
pub fn mask(name: &str, text: &str) -> String {
    if name.ends_with(".json") {
        json(text)
    } else if name.ends_with(".csv") {
        csv(text)
    } else if name.ends_with(".md") {
        markdown(text)
    } else if name.ends_with(".html") {
        html(text)
    } else if name.ends_with(".stdout") {
        printed(&markdown(text))
    } else {
        text.to_string()
    }
}

/// The number starting at `s`'s beginning: its length in bytes.
fn number_len(s: &str) -> usize {
    s.find(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c)))
        .unwrap_or(s.len())
}

/// Values of keys containing `seconds` replaced by `T`.
fn json(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("seconds\":") {
        let head = i + "seconds\":".len();
        out.push_str(&rest[..head]);
        rest = &rest[head..];
        let spaces = rest.len() - rest.trim_start().len();
        out.push_str(&rest[..spaces]);
        rest = &rest[spaces..];
        let n = number_len(rest);
        if n > 0 {
            out.push('T');
        }
        rest = &rest[n..];
    }
    out.push_str(rest);
    out
}

/// Columns whose header contains `seconds` replaced by `T`.
fn csv(text: &str) -> String {
    let mut lines = text.split('\n');
    let Some(head) = lines.next() else {
        return String::new();
    };
    let cols: Vec<usize> = head
        .split(',')
        .enumerate()
        .filter(|(_, h)| h.contains("seconds"))
        .map(|(i, _)| i)
        .collect();
    let mut out = vec![head.to_string()];
    for l in lines {
        let mut f: Vec<&str> = l.split(',').collect();
        for &i in &cols {
            if i < f.len() {
                f[i] = "T";
            }
        }
        out.push(f.join(","));
    }
    out.join("\n")
}

/// Cells of Markdown table columns headed `solve (s)` or `*seconds*` replaced by `T`.
fn markdown(text: &str) -> String {
    let timing = |c: &str| c.contains("solve (s)") || c.contains("seconds");
    let mut cols: Vec<usize> = Vec::new();
    let mut out = Vec::new();
    for l in text.split('\n') {
        if !l.starts_with('|') {
            cols.clear();
            out.push(l.to_string());
            continue;
        }
        let mut cells: Vec<&str> = l.split('|').collect();
        if cells.iter().any(|c| timing(c)) {
            cols = (0..cells.len()).filter(|&i| timing(cells[i])).collect();
        } else if !l.chars().all(|c| "|-: ".contains(c)) {
            for &i in &cols {
                if i < cells.len() {
                    cells[i] = " T ";
                }
            }
        }
        out.push(cells.join("|"));
    }
    out.join("\n")
}

/// Every `<td>` cell of `row` replaced by `<td>T</td>`.
fn mask_row(row: &str) -> String {
    let mut out = String::new();
    let mut rest = row;
    while let Some(i) = rest.find("<td>") {
        out.push_str(&rest[..i]);
        let Some(j) = rest[i..].find("</td>") else {
            break;
        };
        out.push_str("<td>T</td>");
        rest = &rest[i + j + "</td>".len()..];
    }
    out.push_str(rest);
    out
}

/// The report's solve-time rows and the IOC table's time column masked.
fn html(text: &str) -> String {
    let mut t = text.to_string();
    for head in [
        "<th>solve time (s)</th>",
        "<th>set-up / derivatives / solver (s)</th>",
    ] {
        let mut out = String::new();
        let mut rest = t.as_str();
        while let Some(i) = rest.find(head) {
            let end = rest[i..].find("</tr>").map_or(rest.len(), |e| i + e);
            out.push_str(&rest[..i]);
            out.push_str(&mask_row(&rest[i..end]));
            rest = &rest[end..];
        }
        out.push_str(rest);
        t = out;
    }
    // The IOC table: the last cell of every body row is its time.
    if let Some(start) = t.find("<th>time (s)</th></tr></thead><tbody>") {
        let end = t[start..].find("</tbody>").map_or(t.len(), |e| start + e);
        let body: Vec<String> = t[start..end]
            .split("</td></tr>")
            .map(|r| match r.rfind("<td>") {
                Some(i) if !r[i..].contains("</tr>") => format!("{}<td>T", &r[..i]),
                _ => r.to_string(),
            })
            .collect();
        t = format!("{}{}{}", &t[..start], body.join("</td></tr>"), &t[end..]);
    }
    t
}

/// Printed durations (`in <n> s`, `solve <n> s`, `solves, <n> s`) and the
/// equilibrium's wall-time line masked.
fn printed(text: &str) -> String {
    let mut lines = Vec::new();
    for l in text.split('\n') {
        if l.starts_with("wall time [ms]") {
            lines.push("wall time [ms] T".to_string());
            continue;
        }
        let mut out = String::new();
        let mut rest = l;
        while let Some(i) = rest.find(|c: char| c.is_ascii_digit()) {
            let n = number_len(&rest[i..]);
            let after = &rest[i + n..];
            let duration = after.starts_with(" s")
                && ["in ", "solve ", "solves, "]
                    .iter()
                    .any(|b| rest[..i].ends_with(b));
            out.push_str(&rest[..i]);
            out.push_str(if duration { "T" } else { &rest[i..i + n] });
            rest = after;
        }
        out.push_str(rest);
        lines.push(out);
    }
    lines.join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_timings_only() {
        assert_eq!(
            json("{\n  \"a_seconds\": 1.5e-3,\n  \"n\": 2\n}"),
            "{\n  \"a_seconds\": T,\n  \"n\": 2\n}"
        );
        assert_eq!(csv("a,solve_seconds\n1,2.5\n"), "a,solve_seconds\n1,T\n");
        assert_eq!(
            printed("optimal after 70 iterations in 23.61 s (solve 22.11 s), objective 3.7"),
            "optimal after 70 iterations in T s (solve T s), objective 3.7"
        );
        assert_eq!(
            markdown("| m | solve (s) |\n|---|---:|\n| a | 0.77 |\n"),
            "| m | solve (s) |\n|---|---:|\n| a | T |\n"
        );
    }
}
