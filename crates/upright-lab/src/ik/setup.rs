//! OpenSim's inverse-kinematics set-up (`InverseKinematicsTool`) and task-set
//! (`IKTaskSet`) XML files, read as they are.
//!
//! A set-up names the model, the marker file, an optional coordinate file, the time range
//! and the output motion file (paths relative to the set-up's folder), and holds its task
//! set inline or names a task-set file (`<IKTaskSet file="...">`). A task set lists
//! `IKMarkerTask`s (`apply`, `weight`) and `IKCoordinateTask`s (`apply`, `weight`,
//! `value_type` = `default_value`, `manual_value` with `value`, or `from_file`).

use crate::error::{IkError, Result};
use roxmltree::{Document, Node};
use std::path::{Path, PathBuf};

/// A marker task: track this marker with this weight.
#[derive(Clone, Debug, PartialEq)]
pub struct MarkerTask {
    /// Marker name (in the model and the marker file).
    pub name: String,
    /// Whether the task is used.
    pub apply: bool,
    /// Weight of the marker's squared distance.
    pub weight: f64,
}

/// Where a coordinate task's target comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum CoordinateValue {
    /// The coordinate's default value in the model.
    Default,
    /// A fixed value, in the coordinate's internal unit (rad or m), as OpenSim uses it.
    Manual(f64),
    /// The coordinate's column of the set-up's coordinate file, over time.
    FromFile,
}

/// A coordinate task: keep this coordinate near a value with this weight.
#[derive(Clone, Debug, PartialEq)]
pub struct CoordinateTask {
    /// Coordinate name.
    pub name: String,
    /// Whether the task is used.
    pub apply: bool,
    /// Weight of the squared difference (rad² or m²).
    pub weight: f64,
    /// The target.
    pub value: CoordinateValue,
}

/// The tasks of an inverse-kinematics problem.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TaskSet {
    /// Marker tasks, in file order.
    pub markers: Vec<MarkerTask>,
    /// Coordinate tasks, in file order.
    pub coordinates: Vec<CoordinateTask>,
}

/// An `InverseKinematicsTool` set-up.
#[derive(Clone, Debug, PartialEq)]
pub struct IkSetup {
    /// The set-up file.
    pub file: PathBuf,
    /// `model_file`, resolved against the set-up's folder.
    pub model_file: Option<PathBuf>,
    /// `marker_file`, resolved.
    pub marker_file: Option<PathBuf>,
    /// `coordinate_file`, resolved (absent when empty).
    pub coordinate_file: Option<PathBuf>,
    /// `time_range` (s).
    pub time_range: Option<[f64; 2]>,
    /// `output_motion_file`, resolved.
    pub output_motion_file: Option<PathBuf>,
    /// `accuracy` (OpenSim's assembler tolerance; upright solves each frame to its
    /// optimum instead).
    pub accuracy: Option<f64>,
    /// The tasks.
    pub tasks: TaskSet,
}

/// The tool's element names: OpenSim's and the misspelling of its 2.x files.
const TOOL_TAGS: [&str; 2] = ["InverseKinematicsTool", "InverseKinemtaticsTool"];

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| IkError::Io {
        path: path.display().to_string(),
        source,
    })
}

struct Xml<'a> {
    file: &'a str,
    doc: &'a Document<'a>,
}

impl Xml<'_> {
    fn line(&self, n: Node) -> u32 {
        self.doc.text_pos_at(n.range().start).row
    }

    fn err(&self, n: Node, message: String) -> IkError {
        IkError::Setup {
            file: self.file.to_string(),
            line: self.line(n),
            message,
        }
    }

    fn text<'n, 'i>(&self, n: Node<'n, 'i>, tag: &str) -> Option<(Node<'n, 'i>, &'n str)> {
        let c = n
            .children()
            .find(|c| c.is_element() && c.tag_name().name() == tag)?;
        Some((c, c.text().unwrap_or("").trim()))
    }

    fn number(&self, n: Node, tag: &str, default: f64) -> Result<f64> {
        match self.text(n, tag) {
            None => Ok(default),
            Some((c, t)) => t
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| self.err(c, format!("<{tag}> = '{t}' is not a finite number"))),
        }
    }

    fn bool(&self, n: Node, tag: &str, default: bool) -> Result<bool> {
        match self.text(n, tag) {
            None => Ok(default),
            Some((_, "true")) => Ok(true),
            Some((_, "false")) => Ok(false),
            Some((c, t)) => Err(self.err(c, format!("<{tag}> = '{t}': expected true or false"))),
        }
    }
}

/// Reads an `InverseKinematicsTool` set-up file.
pub fn read_setup(path: &Path) -> Result<IkSetup> {
    let text = read(path)?;
    let file = path.display().to_string();
    let doc = parse_xml(&text, &file)?;
    let x = Xml {
        file: &file,
        doc: &doc,
    };
    let tool = doc
        .descendants()
        .find(|n| n.is_element() && TOOL_TAGS.contains(&n.tag_name().name()))
        .ok_or_else(|| {
            x.err(
                doc.root_element(),
                "no <InverseKinematicsTool> in this file".into(),
            )
        })?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let file_of = |tag: &str| -> Option<PathBuf> {
        x.text(tool, tag)
            .map(|(_, t)| t)
            .filter(|t| !t.is_empty() && *t != "Unassigned")
            .map(|t| dir.join(t))
    };
    let time_range = match x.text(tool, "time_range") {
        None => None,
        Some((c, t)) => {
            let v: Vec<f64> = t
                .split_whitespace()
                .map(|s| s.parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| x.err(c, format!("<time_range> = '{t}' is not two numbers")))?;
            match v[..] {
                [a, b] if a <= b && a.is_finite() && b.is_finite() => Some([a, b]),
                _ => {
                    return Err(x.err(
                        c,
                        format!("<time_range> = '{t}': expected two finite times, start <= end"),
                    ))
                }
            }
        }
    };
    let tasks = match tool
        .children()
        .find(|c| c.is_element() && c.tag_name().name() == "IKTaskSet")
    {
        None => TaskSet::default(),
        Some(set) => match set.attribute("file") {
            Some(f) if !f.trim().is_empty() => read_tasks(&dir.join(f.trim()))?,
            _ => tasks_of(&x, set)?,
        },
    };
    Ok(IkSetup {
        file: path.to_path_buf(),
        model_file: file_of("model_file"),
        marker_file: file_of("marker_file"),
        coordinate_file: file_of("coordinate_file"),
        time_range,
        output_motion_file: file_of("output_motion_file"),
        accuracy: match x.text(tool, "accuracy") {
            Some(_) => Some(x.number(tool, "accuracy", 0.0)?),
            None => None,
        },
        tasks,
    })
}

/// Reads a task-set file (an `IKTaskSet`, alone or inside an `OpenSimDocument`).
pub fn read_tasks(path: &Path) -> Result<TaskSet> {
    let text = read(path)?;
    let file = path.display().to_string();
    let doc = parse_xml(&text, &file)?;
    let x = Xml {
        file: &file,
        doc: &doc,
    };
    let set = doc
        .descendants()
        .find(|n| n.is_element() && n.tag_name().name() == "IKTaskSet")
        .ok_or_else(|| x.err(doc.root_element(), "no <IKTaskSet> in this file".into()))?;
    tasks_of(&x, set)
}

fn parse_xml<'a>(text: &'a str, file: &str) -> Result<Document<'a>> {
    Document::parse(text).map_err(|e| IkError::Setup {
        file: file.to_string(),
        line: e.pos().row,
        message: format!("not well-formed XML: {e}"),
    })
}

fn tasks_of(x: &Xml, set: Node) -> Result<TaskSet> {
    let mut out = TaskSet::default();
    let Some(objects) = set
        .children()
        .find(|c| c.is_element() && c.tag_name().name() == "objects")
    else {
        return Ok(out);
    };
    for t in objects.children().filter(|c| c.is_element()) {
        let name = t.attribute("name").unwrap_or("").trim().to_string();
        if name.is_empty() {
            return Err(x.err(t, format!("<{}> without a name", t.tag_name().name())));
        }
        let apply = x.bool(t, "apply", true)?;
        let weight = x.number(t, "weight", 1.0)?;
        if weight < 0.0 {
            return Err(x.err(
                t,
                format!("task '{name}': weight {weight} must not be negative"),
            ));
        }
        match t.tag_name().name() {
            "IKMarkerTask" => {
                if out.markers.iter().any(|m| m.name == name) {
                    return Err(x.err(t, format!("marker task '{name}' is listed twice")));
                }
                out.markers.push(MarkerTask {
                    name,
                    apply,
                    weight,
                });
            }
            "IKCoordinateTask" => {
                if out.coordinates.iter().any(|c| c.name == name) {
                    return Err(x.err(t, format!("coordinate task '{name}' is listed twice")));
                }
                let kind = x
                    .text(t, "value_type")
                    .map(|(_, v)| v)
                    .unwrap_or("default_value");
                let value = match kind {
                    "default_value" => CoordinateValue::Default,
                    "manual_value" => CoordinateValue::Manual(x.number(t, "value", 0.0)?),
                    "from_file" => CoordinateValue::FromFile,
                    other => {
                        return Err(x.err(
                            t,
                            format!(
                                "task '{name}': value_type '{other}'; expected default_value, \
                                 manual_value or from_file"
                            ),
                        ))
                    }
                };
                out.coordinates.push(CoordinateTask {
                    name,
                    apply,
                    weight,
                    value,
                });
            }
            other => {
                return Err(x.err(
                    t,
                    format!("<{other}> in a task set; expected IKMarkerTask or IKCoordinateTask"),
                ))
            }
        }
    }
    Ok(out)
}
