//! Sides of the body (a label and a coordinate suffix), and the contact spheres of each
//! foot and of the seat.

use super::error::{OutputError, Result};
use upright_model::Model;

/// The half-space name of the seat in upright's sit-to-stand models.
pub const SEAT_HALF_SPACE: &str = "seat";

/// One side of the body: coordinates `hip_flexion{suffix}`, `knee_angle{suffix}`,
/// `ankle_angle{suffix}`; its foot is every body below the hip.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Side {
    /// Label in the outputs, e.g. `amputated`, `intact`, `left`.
    pub label: String,
    /// Suffix of the side's coordinates, e.g. `_l`.
    pub suffix: String,
}

impl Side {
    /// A side labelled `label` whose coordinates end in `suffix`.
    pub fn new(label: &str, suffix: &str) -> Self {
        Self {
            label: label.into(),
            suffix: suffix.into(),
        }
    }

    /// The left (`_l`) and right (`_r`) sides, labelled `left` and `right`.
    pub fn left_right() -> Vec<Side> {
        vec![Side::new("left", "_l"), Side::new("right", "_r")]
    }

    /// The hip flexion coordinate (flexion positive in upright's models).
    pub fn hip(&self) -> String {
        format!("hip_flexion{}", self.suffix)
    }

    /// The knee coordinate (flexion negative in upright's models).
    pub fn knee(&self) -> String {
        format!("knee_angle{}", self.suffix)
    }

    /// The ankle coordinate (dorsiflexion positive in upright's models).
    pub fn ankle(&self) -> String {
        format!("ankle_angle{}", self.suffix)
    }

    /// Generalised-coordinate index of `name` in `model`, or an error naming this side.
    pub(crate) fn dof(&self, model: &Model, name: &str) -> Result<usize> {
        model
            .dof_index(name)
            .ok_or_else(|| OutputError::UnknownCoordinate {
                model: model.name.clone(),
                side: self.label.clone(),
                name: name.into(),
                known: model.dof_names().join(", "),
            })
    }
}

/// A foot: the contact pairs (indices into [`Model::contacts`]) under one leg.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Foot {
    /// The side's label, or `other` for spheres under no given side.
    pub label: String,
    /// Contact pairs.
    pub pairs: Vec<usize>,
}

/// The contact pairs of each foot and of the seat.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ContactGroups {
    /// One foot per side, in the sides' order, then `other` if some non-seat sphere is
    /// under none of them.
    pub feet: Vec<Foot>,
    /// Pairs whose half-space is the seat ([`SEAT_HALF_SPACE`]).
    pub seat: Vec<usize>,
}

impl ContactGroups {
    /// Group the contact pairs of `model`: a pair whose half-space is named `seat` is the
    /// seat's; any other belongs to the side whose hip joint (the joint of
    /// `hip_flexion{suffix}`) has the sphere's body in the subtree of its child body.
    pub fn new(model: &Model, sides: &[Side]) -> Result<Self> {
        let mut roots = Vec::with_capacity(sides.len());
        for (k, s) in sides.iter().enumerate() {
            if sides[..k].iter().any(|o| o.label == s.label) || s.label == "other" {
                return Err(OutputError::DuplicateSide {
                    label: s.label.clone(),
                });
            }
            let dof = s.dof(model, &s.hip())?;
            let c = &model.coordinates[model.dofs()[dof]];
            roots.push(model.joints[c.joint].child);
        }
        let mut feet: Vec<Foot> = sides
            .iter()
            .map(|s| Foot {
                label: s.label.clone(),
                pairs: Vec::new(),
            })
            .collect();
        let mut other = Vec::new();
        let mut seat = Vec::new();
        for (i, pair) in model.contacts.iter().enumerate() {
            if model.half_spaces[pair.half_space].name == SEAT_HALF_SPACE {
                seat.push(i);
                continue;
            }
            let body = model.spheres[pair.sphere].body;
            match roots.iter().position(|&r| in_subtree(model, body, r)) {
                Some(k) => feet[k].pairs.push(i),
                None => other.push(i),
            }
        }
        if !other.is_empty() {
            feet.push(Foot {
                label: "other".into(),
                pairs: other,
            });
        }
        Ok(Self { feet, seat })
    }

    /// The foot labelled `label`.
    pub fn foot(&self, label: &str) -> Option<usize> {
        self.feet.iter().position(|f| f.label == label)
    }
}

/// Whether `body` is `root` or below it in the model's tree.
fn in_subtree(model: &Model, mut body: usize, root: usize) -> bool {
    // Each step goes to a parent, which comes earlier in the body list.
    for _ in 0..model.bodies.len() {
        if body == root {
            return true;
        }
        match model.bodies[body].joint {
            Some(j) => body = model.joints[j].parent,
            None => return false,
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use upright_model::{read_file, ReadOptions};

    fn model(name: &str) -> Model {
        let path = format!("{}/../../models/{name}.osim", env!("CARGO_MANIFEST_DIR"));
        read_file(path, ReadOptions::default()).unwrap()
    }

    fn spheres(m: &Model, pairs: &[usize]) -> Vec<String> {
        pairs
            .iter()
            .map(|&i| m.spheres[m.contacts[i].sphere].name.clone())
            .collect()
    }

    #[test]
    fn amputee_feet_and_seat() {
        let m = model("sts_amputee_left");
        let sides = [Side::new("amputated", "_l"), Side::new("intact", "_r")];
        let g = ContactGroups::new(&m, &sides).unwrap();
        assert_eq!(g.feet.len(), 2);
        assert_eq!(
            spheres(&m, &g.feet[0].pairs),
            ["PF1", "PF2", "PF3", "PF4", "PF5", "PF6"]
        );
        assert_eq!(
            spheres(&m, &g.feet[1].pairs),
            ["IF1", "IF2", "IF3", "IF4", "IF5", "IF6"]
        );
        assert_eq!(spheres(&m, &g.seat), ["S1", "S2"]);
        assert_eq!(g.foot("intact"), Some(1));
    }

    #[test]
    fn healthy_and_unassigned() {
        let m = model("sts_healthy_planar");
        let g = ContactGroups::new(&m, &Side::left_right()).unwrap();
        assert_eq!(spheres(&m, &g.feet[0].pairs)[0], "LF1");
        assert_eq!(spheres(&m, &g.feet[1].pairs)[5], "RF6");
        assert_eq!(spheres(&m, &g.seat), ["B1", "B2"]);
        let one = ContactGroups::new(&m, &[Side::new("left", "_l")]).unwrap();
        assert_eq!(one.feet[1].label, "other");
        assert_eq!(spheres(&m, &one.feet[1].pairs)[0], "RF1");
    }

    #[test]
    fn bad_sides() {
        let m = model("sts_amputee_left");
        let e = ContactGroups::new(&m, &[Side::new("x", "_x")]);
        assert!(
            matches!(e, Err(OutputError::UnknownCoordinate { ref name, .. }) if name == "hip_flexion_x")
        );
        let twice = [Side::new("a", "_l"), Side::new("a", "_r")];
        assert!(matches!(
            ContactGroups::new(&m, &twice),
            Err(OutputError::DuplicateSide { .. })
        ));
    }
}
