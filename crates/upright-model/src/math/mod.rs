//! Small 3-D algebra generic over the scalar: vectors, rotation matrices, rigid transforms.
//!
//! Model parameters stay `f64` (`Vec3<f64>`, `Transform<f64>`); state-dependent quantities
//! use the scalar of the computation and are lifted from `f64` with [`Vec3::cst`] and
//! friends when they meet.

mod mat3;
mod transform;
mod vec3;

pub use mat3::Mat3;
pub use transform::Transform;
pub use vec3::Vec3;
