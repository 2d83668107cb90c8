//! Muscle paths and wrap objects, parsed as data (no path length yet).

use crate::function::Function;
use crate::math::{Transform, Vec3};

/// A point of a muscle path.
#[derive(Clone, Debug, PartialEq)]
pub struct PathPoint {
    /// Name in the file.
    pub name: String,
    /// Body the point is fixed on.
    pub body: usize,
    /// Location in that body (m), already through any offset frame.
    pub location: Vec3<f64>,
    /// What kind of point.
    pub kind: PathPointKind,
}

/// Kinds of path point.
#[derive(Clone, Debug, PartialEq)]
pub enum PathPointKind {
    /// `PathPoint`: always present at a fixed location.
    Fixed,
    /// `ConditionalPathPoint`: present while a coordinate is within a range (rad or m).
    Conditional {
        /// Index of the coordinate.
        coordinate: usize,
        /// Active range.
        range: [f64; 2],
    },
    /// `MovingPathPoint`: each location component a function of a coordinate.
    Moving {
        /// `(coordinate, function)` for x, y and z; `None` keeps `location`'s component.
        components: Box<[Option<(usize, Function)>; 3]>,
    },
}

/// A wrap object attached to a body.
#[derive(Clone, Debug, PartialEq)]
pub struct WrapObject {
    /// Name in the file.
    pub name: String,
    /// Body it is fixed on.
    pub body: usize,
    /// Pose in the body.
    pub pose: Transform<f64>,
    /// Shape.
    pub shape: WrapShape,
    /// `quadrant` restriction as written (`all`, `+x`, `-y`...).
    pub quadrant: String,
    /// Whether it is active.
    pub active: bool,
}

/// Wrap surface shapes.
#[derive(Clone, Debug, PartialEq)]
pub enum WrapShape {
    /// `WrapCylinder` along its z axis.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
    },
    /// `WrapSphere`.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// `WrapEllipsoid`.
    Ellipsoid {
        /// Semi-axes (m).
        dimensions: Vec3<f64>,
    },
}

/// A reference from a path to a wrap object (`PathWrap`).
#[derive(Clone, Debug, PartialEq)]
pub struct PathWrap {
    /// Name in the file.
    pub name: String,
    /// Index into the model's wrap objects.
    pub wrap_object: usize,
    /// Wrapping method as written (`hybrid`, `midpoint`, `axial`).
    pub method: String,
}

/// A muscle's path: its points and wraps.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct GeometryPath {
    /// Points, in order.
    pub points: Vec<PathPoint>,
    /// Wraps, in order.
    pub wraps: Vec<PathWrap>,
}
