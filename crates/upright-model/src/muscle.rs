//! Muscles: their data as read, and the De Groote-Fregly 2016 force model
//! ([`DeGrooteFregly`]), generic over the scalar.
//!
//! - [`curves`]: the model's normalised curves.
//! - [`DeGrooteFregly`]: the properties, with [`DeGrooteFregly::activation_derivative`],
//!   [`DeGrooteFregly::rigid_tendon`], [`DeGrooteFregly::explicit_tendon`],
//!   [`DeGrooteFregly::implicit_tendon`], and [`DeGrooteFregly::outputs`] choosing among
//!   the three from the properties ([`MuscleState`] in, [`MuscleOutputs`] out), and
//!   [`DeGrooteFregly::equilibrium_normalized_tendon_force`] for initial states.
//! - [`Muscle::de_groote_fregly`]: a muscle's DGF properties, converted from
//!   `Millard2012EquilibriumMuscle` or `Thelen2003Muscle` as Moco's `replaceMuscles`
//!   does when asked to.
//!
//! ```
//! use upright_model::muscle::{DeGrooteFregly, MuscleState, TendonDynamicsMode};
//!
//! // opensim-core's default muscle (1000 N, 0.1 m fibres, 0.2 m tendon), rigid tendon.
//! let rigid = DeGrooteFregly { ignore_tendon_compliance: true, ..DeGrooteFregly::default() };
//! let state = MuscleState {
//!     length: 0.3_f64, // tendon slack length + optimal fibre length
//!     lengthening_speed: 0.0,
//!     activation: 0.5,
//!     normalized_tendon_force: 0.0,            // unused with a rigid tendon
//!     normalized_tendon_force_derivative: 0.0, // unused with a rigid tendon
//! };
//! let o = rigid.outputs(&state);
//! assert!((o.normalized_fiber_length - 1.0).abs() < 1e-12);
//! assert!((o.active_fiber_force - 500.0).abs() < 1e-9); // a × f_L(1) × f_V(0) × 1000 N
//!
//! // Implicit compliant tendon: normalised tendon force is a state, its derivative a
//! // control, and the residual a path constraint; start from equilibrium.
//! let implicit = DeGrooteFregly {
//!     tendon_compliance_dynamics_mode: TendonDynamicsMode::Implicit,
//!     ..DeGrooteFregly::default()
//! };
//! let f = implicit.equilibrium_normalized_tendon_force(0.305, 0.0, 0.5).unwrap();
//! let o = implicit.outputs(&MuscleState { normalized_tendon_force: f, length: 0.305, ..state });
//! assert!(o.equilibrium_residual.abs() < 1e-12);
//!
//! // Activation dynamics (b = activation_dynamics_smoothing, 0.1 by default).
//! assert!(implicit.activation_derivative(1.0, 0.5) > 0.0);
//! ```

mod activation;
mod convert;
pub mod curves;
mod equilibrium;
mod explicit;
mod fiber;
mod implicit;
mod outputs;
mod properties;
mod rigid;

pub(crate) use convert::{carried, Source, CARRIED_FLAGS};
pub use outputs::{MuscleOutputs, MuscleState};
pub use properties::{DeGrooteFregly, PropertyProblem, Tendon, TendonDynamicsMode};
pub(crate) use properties::{FLAGS, NUMBERS};

use crate::error::{ModelError, Result};
use crate::path::GeometryPath;
use std::collections::BTreeMap;

/// The muscle model of a muscle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum MuscleKind {
    /// `DeGrooteFregly2016Muscle`.
    DeGrooteFregly2016,
    /// `Millard2012EquilibriumMuscle`.
    Millard2012Equilibrium,
    /// `Thelen2003Muscle`.
    Thelen2003,
}

/// A muscle: its parameters, path and De Groote-Fregly properties. The multibody dynamics
/// does not apply its force yet (that needs its path length and moment arms).
#[derive(Clone, Debug, PartialEq)]
pub struct Muscle {
    /// Name in the file.
    pub name: String,
    /// Muscle model.
    pub kind: MuscleKind,
    /// Maximum isometric force (N).
    pub max_isometric_force: f64,
    /// Optimal fibre length (m).
    pub optimal_fiber_length: f64,
    /// Tendon slack length (m).
    pub tendon_slack_length: f64,
    /// Pennation angle at optimal fibre length (rad).
    pub pennation_angle_at_optimal: f64,
    /// Every other scalar property of the element, by tag (numbers and booleans as 1/0).
    pub parameters: BTreeMap<String, f64>,
    /// The path.
    pub path: GeometryPath,
    /// Its De Groote-Fregly 2016 properties: as read for a `DeGrooteFregly2016Muscle`;
    /// for the other models, the values Moco's `replaceMuscles` would give (use
    /// [`Muscle::de_groote_fregly`], which refuses them unless conversion is asked for).
    pub dgf: DeGrooteFregly,
}

impl Muscle {
    /// The De Groote-Fregly 2016 properties of this muscle. A
    /// `Millard2012EquilibriumMuscle` or `Thelen2003Muscle` is converted as Moco's
    /// `DeGrooteFregly2016Muscle::replaceMuscles` does when `convert` is true, and is an
    /// error otherwise.
    pub fn de_groote_fregly(&self, convert: bool) -> Result<&DeGrooteFregly> {
        if self.kind == MuscleKind::DeGrooteFregly2016 || convert {
            Ok(&self.dgf)
        } else {
            Err(ModelError::NotConverted {
                name: self.name.clone(),
                class: self.kind.class_name(),
            })
        }
    }
}

impl MuscleKind {
    /// The OpenSim class name.
    pub fn class_name(self) -> &'static str {
        match self {
            Self::DeGrooteFregly2016 => "DeGrooteFregly2016Muscle",
            Self::Millard2012Equilibrium => "Millard2012EquilibriumMuscle",
            Self::Thelen2003 => "Thelen2003Muscle",
        }
    }
}
