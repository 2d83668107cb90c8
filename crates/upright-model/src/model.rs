//! The model: bodies in tree order, joints, coordinates and forces.

use crate::body::Body;
use crate::coordinate::Coordinate;
use crate::coupler::Coupler;
use crate::force::{
    ContactHalfSpace, ContactSphere, CoordinateActuator, CoordinateLimitForce,
    ExpressionBasedCoordinateForce, FrictionModel, SmoothContact, SpringGeneralizedForce,
};
use crate::joint::Joint;
use crate::marker::Marker;
use crate::math::Vec3;
use crate::muscle::Muscle;
use crate::path::WrapObject;

/// An element the reader skipped because it is unsupported (only with
/// `ReadOptions::skip_unsupported`).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct SkippedElement {
    /// Element (class) name.
    pub element: String,
    /// Its `name` attribute.
    pub name: String,
    /// Line in the file.
    pub line: u32,
}

/// A musculoskeletal model ready for dynamics.
///
/// Bodies are stored parents before children, ground first (index 0). Body `i > 0` is the
/// child of `joints[i - 1]`. The generalised coordinates ([`Model::dofs`]) are the
/// coordinates in that tree order, without those a coupler constraint makes dependent.
#[derive(Clone, Debug)]
pub struct Model {
    /// Model name.
    pub name: String,
    /// Source file name (for messages).
    pub file: String,
    /// Gravity in ground (m/s²).
    pub gravity: Vec3<f64>,
    /// Bodies, ground first, parents before children.
    pub bodies: Vec<Body>,
    /// Joints; `joints[i]` moves `bodies[i + 1]`.
    pub joints: Vec<Joint>,
    /// Every coordinate, in tree order (including dependent ones).
    pub coordinates: Vec<Coordinate>,
    /// Coupler constraints.
    pub couplers: Vec<Coupler>,
    /// Coordinate actuators.
    pub actuators: Vec<CoordinateActuator>,
    /// Linear coordinate springs.
    pub springs: Vec<SpringGeneralizedForce>,
    /// Coordinate limit forces.
    pub limit_forces: Vec<CoordinateLimitForce>,
    /// Coordinate forces given by a formula in the coordinate's value and speed.
    pub expression_forces: Vec<ExpressionBasedCoordinateForce>,
    /// Contact spheres.
    pub spheres: Vec<ContactSphere>,
    /// Contact half-spaces.
    pub half_spaces: Vec<ContactHalfSpace>,
    /// Sphere / half-space force pairs.
    pub contacts: Vec<SmoothContact>,
    /// Muscles (data only: they apply no force yet).
    pub muscles: Vec<Muscle>,
    /// Wrap objects.
    pub wrap_objects: Vec<WrapObject>,
    /// Markers of the `MarkerSet`.
    pub markers: Vec<Marker>,
    /// Indices into [`Model::coordinates`] in the order the file lists them (OpenSim's
    /// `CoordinateSet` order, which its tools write columns in).
    pub coordinate_file_order: Vec<usize>,
    /// Elements skipped by the reader.
    pub skipped: Vec<SkippedElement>,
    /// Friction model used by every contact pair.
    pub friction: FrictionModel,
    /// Indices of the generalised (independent) coordinates, in order.
    pub(crate) dofs: Vec<usize>,
    /// For each coordinate: its generalised-coordinate index, if independent.
    pub(crate) dof_of: Vec<Option<usize>>,
    /// For each coordinate: the coupler that makes it dependent.
    pub(crate) coupler_of: Vec<Option<usize>>,
}

impl Model {
    /// OpenSim's path of coordinate `c` (an index into [`Model::coordinates`]):
    /// `/jointset/<joint>/<coordinate>`, the stem of its state names (`.../value`,
    /// `.../speed`) in `.sto` files.
    pub fn coordinate_path(&self, c: usize) -> String {
        let coord = &self.coordinates[c];
        let joint = self
            .joints
            .get(coord.joint)
            .map_or("?", |j| j.name.as_str());
        format!("/jointset/{joint}/{}", coord.name)
    }

    /// Number of generalised coordinates.
    pub fn ndof(&self) -> usize {
        self.dofs.len()
    }

    /// Indices (into [`Model::coordinates`]) of the generalised coordinates.
    pub fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    /// Names of the generalised coordinates, in state order.
    pub fn dof_names(&self) -> Vec<&str> {
        self.dofs
            .iter()
            .map(|&c| self.coordinates[c].name.as_str())
            .collect()
    }

    /// Generalised-coordinate index of a coordinate by name (`None` if unknown or
    /// dependent).
    pub fn dof_index(&self, name: &str) -> Option<usize> {
        let c = self.coordinate_index(name)?;
        self.dof_of[c]
    }

    /// Index of a coordinate by name.
    pub fn coordinate_index(&self, name: &str) -> Option<usize> {
        self.coordinates.iter().position(|c| c.name == name)
    }

    /// Index of a body by name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Index of a marker by name.
    pub fn marker_index(&self, name: &str) -> Option<usize> {
        self.markers.iter().position(|m| m.name == name)
    }

    /// Index of a contact pair by its sphere's name or the pair's name.
    pub fn contact_index(&self, name: &str) -> Option<usize> {
        self.contacts
            .iter()
            .position(|c| c.name == name || self.spheres[c.sphere].name == name)
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// Default values of the generalised coordinates.
    pub fn default_q(&self) -> Vec<f64> {
        self.dofs
            .iter()
            .map(|&c| self.coordinates[c].default_value)
            .collect()
    }

    /// Default speeds of the generalised coordinates.
    pub fn default_u(&self) -> Vec<f64> {
        self.dofs
            .iter()
            .map(|&c| self.coordinates[c].default_speed)
            .collect()
    }

    /// Set the friction model of every contact pair.
    pub fn set_friction_model(&mut self, friction: FrictionModel) {
        self.friction = friction;
    }

    /// Recompute which coordinates are generalised coordinates. The reader calls it; call
    /// it again after editing [`Model::couplers`]. Parameters (masses, stiffnesses,
    /// offsets...) can be edited freely without it.
    pub fn reindex(&mut self) {
        let n = self.coordinates.len();
        self.coupler_of = vec![None; n];
        for (k, c) in self.couplers.iter().enumerate() {
            self.coupler_of[c.dependent] = Some(k);
        }
        self.dofs = (0..n).filter(|&c| self.coupler_of[c].is_none()).collect();
        self.dof_of = vec![None; n];
        for (i, &c) in self.dofs.iter().enumerate() {
            self.dof_of[c] = Some(i);
        }
    }
}
