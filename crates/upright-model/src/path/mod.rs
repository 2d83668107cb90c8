//! Muscle paths (`GeometryPath`) and the wrap objects they wrap over, and their length,
//! lengthening speed and moment arms.
//!
//! - [`path_length`] evaluates one path on given [`Kinematics`](crate::dynamics::Kinematics),
//!   generic over the scalar, so dual numbers carry exact derivatives through it.
//! - [`muscle_lengths`], [`moment_arms`], [`lengthening_speeds`] and [`PathValues`] are the
//!   entry points by generalised coordinates (coupled coordinates follow their couplers, so
//!   moment arms are total derivatives).
//! - [`cylinder`] holds the geodesic over a `WrapCylinder`.
//!
//! Conventions follow OpenSim: the moment arm about a coordinate is `-dL/dq` (a muscle
//! that shortens as the coordinate grows has a positive moment arm about it).
//!
//! # Smoothness
//! Where a path starts or stops touching a cylinder the length is C1 (its second
//! derivative jumps by a finite amount); a `ConditionalPathPoint` switching in or out, and
//! OpenSim's switch from "no wrap" to "wrap round the allowed side" of a constrained
//! quadrant, make the length jump, as they do in OpenSim. Nothing is smoothed, so the
//! values are OpenSim's geometry; see [`cylinder`] for details.
//!
//! ```
//! use upright_model::path::PathValues;
//! use upright_model::{parse_str, ReadOptions};
//!
//! // A rope from the ground over a drum (radius 5 cm) on a pinned link.
//! let osim = r#"<OpenSimDocument Version="40000"><Model name="drum">
//!   <Ground name="ground"/>
//!   <BodySet><objects><Body name="link">
//!     <mass>1</mass><mass_center>0 0 0</mass_center><inertia>1 1 1 0 0 0</inertia>
//!     <WrapObjectSet><objects><WrapCylinder name="drum">
//!       <radius>0.05</radius><length>0.2</length><quadrant>all</quadrant>
//!     </WrapCylinder></objects></WrapObjectSet>
//!   </Body></objects></BodySet>
//!   <JointSet><objects><PinJoint name="pin">
//!     <socket_parent_frame>/ground</socket_parent_frame>
//!     <socket_child_frame>/bodyset/link</socket_child_frame>
//!     <coordinates><Coordinate name="theta"/></coordinates>
//!   </PinJoint></objects></JointSet>
//!   <ForceSet><objects><Thelen2003Muscle name="rope"><GeometryPath>
//!     <PathPointSet><objects>
//!       <PathPoint name="a"><socket_parent_frame>/ground</socket_parent_frame>
//!         <location>0.2 0.01 0</location></PathPoint>
//!       <PathPoint name="b"><socket_parent_frame>/bodyset/link</socket_parent_frame>
//!         <location>-0.2 0.01 0</location></PathPoint>
//!     </objects></PathPointSet>
//!     <PathWrapSet><objects><PathWrap name="w"><wrap_object>drum</wrap_object>
//!     </PathWrap></objects></PathWrapSet>
//!   </GeometryPath></Thelen2003Muscle></objects></ForceSet>
//! </Model></OpenSimDocument>"#;
//! let model = parse_str(osim, "drum.osim", ReadOptions::default())?;
//! let v = PathValues::new(&model, &[0.0_f64], &[1.0]);
//! // Over the drum it is longer than the 0.4 m straight line...
//! assert!(v.lengths[0] > 0.4);
//! // ...and turning the link (the drum turns with it) moves the far end.
//! assert!(v.moment_arms[0][0].abs() > 0.01);
//! assert_eq!(v.speeds[0], -v.moment_arms[0][0]);
//! # Ok::<(), upright_model::ModelError>(())
//! ```

pub mod cylinder;
mod evaluate;
pub mod quadrant;
mod values;

pub use evaluate::path_length;
pub use quadrant::Quadrant;
pub use values::{
    lengthening_speeds, moment_arms, muscle_lengths, partial_moment_arms, PathValues,
};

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
        /// `(coordinate, function)` for x, y and z, giving the location in the point's
        /// frame (`frame`); `None` keeps that component of the frame-local `location`
        /// given in the file.
        components: Box<[Option<(usize, Function)>; 3]>,
        /// Pose of the point's frame (`socket_parent_frame`) in the body.
        frame: Transform<f64>,
        /// The file's `location` in that frame (m), used for components without a function.
        local: Vec3<f64>,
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
    /// `quadrant`: the side of the object a path may wrap over.
    pub quadrant: Quadrant,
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

impl WrapShape {
    /// The OpenSim class name (`WrapCylinder`, `WrapSphere`, `WrapEllipsoid`).
    pub fn class(&self) -> &'static str {
        match self {
            WrapShape::Cylinder { .. } => "WrapCylinder",
            WrapShape::Sphere { .. } => "WrapSphere",
            WrapShape::Ellipsoid { .. } => "WrapEllipsoid",
        }
    }
}

/// A reference from a path to a wrap object (`PathWrap`).
#[derive(Clone, Debug, PartialEq)]
pub struct PathWrap {
    /// Name in the file.
    pub name: String,
    /// Index into the model's wrap objects.
    pub wrap_object: usize,
    /// Wrapping method as written (`hybrid`, `midpoint`, `axial`; only ellipsoids use it).
    pub method: String,
    /// First and last path point (0-based, inclusive, indices into
    /// [`GeometryPath::points`]) whose segments may wrap: OpenSim's 1-based `range`,
    /// with values below 1 meaning the first or last point.
    pub range: [usize; 2],
}

/// A muscle's path: its points and wraps.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct GeometryPath {
    /// Points, in order.
    pub points: Vec<PathPoint>,
    /// Wraps, in order.
    pub wraps: Vec<PathWrap>,
}
