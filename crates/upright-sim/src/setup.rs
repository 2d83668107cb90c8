//! What a simulation holds fixed, prescribes and drives: locked coordinates, prescribed
//! coordinates, actuator controls and the contact pairs in play.

use upright_model::function::Function;

/// Which contact pairs take part.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum ContactSelection {
    /// Every pair of the model.
    #[default]
    All,
    /// Only the pairs matching one of these names. A name matches a half-space (then every
    /// pair against it), a sphere or a pair. `ground` also matches a half-space named
    /// `floor` or `ground`, however the file spells it (OpenSim models call the floor
    /// either way). An empty list means no contact at all.
    Only(Vec<String>),
}

/// A coordinate following a function of time: value `f(t)`, speed `f'(t)`, acceleration
/// `f''(t)` (any OpenSim function: constant, linear, piecewise linear, polynomial, spline).
#[derive(Clone, Debug, PartialEq)]
pub struct Prescribed {
    /// Coordinate name.
    pub coordinate: String,
    /// Its value (rad or m) as a function of time (s).
    pub function: Function,
}

/// An actuator control as a function of time.
#[derive(Clone, Debug, PartialEq)]
pub struct Control {
    /// Actuator name (as in the model's `ForceSet`).
    pub actuator: String,
    /// Its control as a function of time (s); the force is `control × optimal_force`.
    pub function: Function,
}

/// Everything a simulation holds besides the model.
///
/// Coordinates neither locked nor prescribed are free: they are the state. A coordinate
/// the file marks `<locked>true</locked>` is locked at its default value unless it is
/// given here. Controls not given are zero. Passive forces (springs, limit forces) and
/// gravity always act.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Setup {
    /// Coordinates held at a value (name, value in rad or m).
    pub locks: Vec<(String, f64)>,
    /// Coordinates following a function of time.
    pub prescribed: Vec<Prescribed>,
    /// Actuator controls as functions of time.
    pub controls: Vec<Control>,
    /// The contact pairs in play.
    pub contacts: ContactSelection,
}
