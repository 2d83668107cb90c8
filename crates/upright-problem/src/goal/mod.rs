//! Goals: the terms of a prediction's objective, one file each, behind [`Goal`].
//!
//! A goal is a plain description, as a study writes it in a `[[goals]]` table (`type`,
//! `weight`, its scale and parameters, deserialised into [`AnyGoal`]). It says which
//! formulations can take it ([`Goal::REQUIRES`]), checks its own parameters, binds itself
//! to a formulation (names resolved against the model, [`Goal::bind`]) and computes its
//! integrand at one point, generic over the scalar ([`Goal::integrand`]). The framework
//! turns it into a cost term: `weight × scale × ∫ integrand dt` ([`BoundGoal::factor`]);
//! neither the goal nor the study multiplies.
//!
//! Adding a goal: a file here with its description struct and its `impl Goal`, and one
//! line in the `registry!` list at the end of this file.

pub mod com_base_of_support;
pub mod contact_tracking;
pub mod control_effort;
pub mod passive_moments;
pub mod reference_spline;
pub mod squared_accelerations;
pub mod squared_activations;
pub mod squared_tendon_force_derivatives;
pub mod squared_tendon_forces;
pub mod state_tracking;
pub mod torque_rate;

use crate::capability::Capability;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use upright_model::Model;
use upright_scalar::Scalar;

/// What a goal's integrand reads at one point (values or dual numbers).
pub struct GoalPoint<'a, S> {
    /// The model.
    pub model: &'a Model,
    /// Time (s).
    pub time: S,
    /// Generalised coordinates (rad or m).
    pub q: &'a [S],
    /// Generalised speeds (rad/s or m/s).
    pub speeds: &'a [S],
    /// Generalised accelerations (rad/s² or m/s²).
    pub accelerations: &'a [S],
    /// The controls a control effort sums over: the muscles' excitations (muscle-driven
    /// problems), then the coordinate actuators' controls.
    pub effort_controls: &'a [S],
    /// Muscle states and forces (muscle-driven problems only).
    pub muscles: Option<&'a dyn MuscleValues<S>>,
    /// Rates of change of the coordinate actuators' torques, when the formulation makes
    /// the torques states (a goal that requires [`Capability::ControlRates`]).
    pub control_rates: Option<&'a [S]>,
}

/// The time a goal's data covers (see [`Goal::time_span`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Span {
    /// First time (s).
    pub from: f64,
    /// Last time (s).
    pub to: f64,
    /// Where the data come from (a file), for messages.
    pub source: String,
}

/// The muscle quantities a goal can read at one point.
pub trait MuscleValues<S> {
    /// Every muscle's activation (model order).
    fn activations(&self) -> &[S];
    /// Every muscle's tendon force over its maximum isometric force (model order).
    fn normalized_tendon_forces(&self) -> Vec<S>;
    /// `dF̃ᵀ/dt` of every muscle with an implicit compliant tendon (state order).
    fn tendon_force_derivatives(&self) -> &[S];
}

/// What a goal binds against: the model and the formulation's effort controls.
pub struct GoalContext<'a> {
    /// The model.
    pub model: &'a Model,
    /// Names of the effort controls ([`GoalPoint::effort_controls`]), in order.
    pub controls: &'a [String],
    /// What those controls are, for messages (`actuator`, `muscle or actuator`).
    pub control_kind: &'a str,
}

/// One goal: a description with a weight and a scale, and its integrand.
pub trait Goal: Clone + std::fmt::Debug + PartialEq + Send + Sync {
    /// The name the cost term and the results carry (snake case), e.g.
    /// `squared_accelerations`; the study file's `type` is the same in kebab case.
    const NAME: &'static str;
    /// What the formulation must offer.
    const REQUIRES: &'static [Capability] = &[];
    /// What the integrand reads besides the point, resolved at binding (e.g. weights per
    /// control, in the formulation's order); `()` for most goals.
    type Bound: Clone + std::fmt::Debug + Default + Send + Sync;
    /// The weight (≥ 0).
    fn weight(&self) -> f64;
    /// The weight, to change it (sweeps, inverse optimal control).
    fn weight_mut(&mut self) -> &mut f64;
    /// The fixed factor that brings the term to a comparable size (> 0).
    fn scale(&self) -> f64;
    /// Checks the goal's own parameters (weight and scale are checked by the framework);
    /// the message names the parameter, its value and what is accepted.
    fn check(&self) -> Result<(), String> {
        Ok(())
    }
    /// Resolves the file paths the goal names (relative to the study file) with
    /// `resolve`. By default the goal names none.
    fn resolve_paths(&mut self, _resolve: &dyn Fn(&Path) -> PathBuf) {}
    /// The time span the bound goal covers (a reference table's), if it is limited: a
    /// motion outside it is refused. By default unlimited.
    fn time_span(_bound: &Self::Bound) -> Option<Span> {
        None
    }
    /// Resolves the goal against a formulation; the message names what is missing and
    /// what the model has. By default nothing needs resolving.
    fn bind(&self, _context: &GoalContext<'_>) -> Result<Self::Bound, String> {
        Ok(Self::Bound::default())
    }
    /// The integrand at one point (unweighted).
    fn integrand<S: Scalar>(&self, bound: &Self::Bound, point: &GoalPoint<'_, S>) -> S;
}

/// The accessors of a goal whose description has the fields `weight` and `scale`.
macro_rules! weight_and_scale {
    () => {
        fn weight(&self) -> f64 {
            self.weight
        }

        fn weight_mut(&mut self) -> &mut f64 {
            &mut self.weight
        }

        fn scale(&self) -> f64 {
            self.scale
        }
    };
}
pub(crate) use weight_and_scale;

/// The default scale of most goals: 1.
pub(crate) fn one() -> f64 {
    1.0
}

/// `Σ v²` over `v`, in order.
pub(crate) fn sum_of_squares<S: Scalar>(v: &[S]) -> S {
    v.iter().fold(S::cst(0.0), |a, &c| a + c * c)
}

macro_rules! registry {
    ($($variant:ident($module:ident::$ty:ident)),* $(,)?) => {
        /// One goal as a study file gives it (`[[goals]]` with `type = "<kebab-case name>"`).
        #[derive(Debug, Clone, PartialEq, Deserialize)]
        #[serde(tag = "type", rename_all = "kebab-case")]
        pub enum AnyGoal {
            $(
                #[doc = concat!("See [`", stringify!($module), "`].")]
                $variant($module::$ty),
            )*
        }

        /// A goal bound to a formulation: its description and what its integrand reads.
        #[derive(Debug, Clone)]
        pub enum BoundGoal {
            $(
                #[doc = concat!("See [`", stringify!($module), "`].")]
                $variant($module::$ty, <$module::$ty as Goal>::Bound),
            )*
        }

        /// Every goal's name (snake case), in registry order.
        pub const GOAL_NAMES: &[&str] = &[$(<$module::$ty as Goal>::NAME),*];

        /// What every goal type requires of the formulation, in registry order.
        pub const GOAL_REQUIREMENTS: &[&[Capability]] = &[$(<$module::$ty as Goal>::REQUIRES),*];

        impl AnyGoal {
            /// The name the cost term and the results carry.
            pub fn name(&self) -> &'static str {
                match self { $(Self::$variant(_) => <$module::$ty as Goal>::NAME,)* }
            }
            /// The weight.
            pub fn weight(&self) -> f64 {
                match self { $(Self::$variant(g) => g.weight(),)* }
            }
            /// The weight, to change it.
            pub fn weight_mut(&mut self) -> &mut f64 {
                match self { $(Self::$variant(g) => g.weight_mut(),)* }
            }
            /// The scale.
            pub fn scale(&self) -> f64 {
                match self { $(Self::$variant(g) => g.scale(),)* }
            }
            /// What the formulation must offer.
            pub fn requires(&self) -> &'static [Capability] {
                match self { $(Self::$variant(_) => <$module::$ty as Goal>::REQUIRES,)* }
            }
            fn check_own(&self) -> Result<(), String> {
                match self { $(Self::$variant(g) => g.check(),)* }
            }
            /// Resolves the file paths the goal names with `resolve`.
            pub fn resolve_paths(&mut self, resolve: &dyn Fn(&Path) -> PathBuf) {
                match self { $(Self::$variant(g) => g.resolve_paths(resolve),)* }
            }
            /// Binds the goal to a formulation.
            pub fn bind(&self, context: &GoalContext<'_>) -> Result<BoundGoal, String> {
                match self {
                    $(Self::$variant(g) => Ok(BoundGoal::$variant(g.clone(), g.bind(context)?)),)*
                }
            }
        }

        impl BoundGoal {
            /// The goal's description.
            pub fn goal(&self) -> AnyGoal {
                match self { $(Self::$variant(g, _) => AnyGoal::$variant(g.clone()),)* }
            }
            /// The time span the goal covers, if limited (see [`Goal::time_span`]).
            pub fn time_span(&self) -> Option<Span> {
                match self { $(Self::$variant(_, b) => <$module::$ty as Goal>::time_span(b),)* }
            }
            /// The integrand at one point (unweighted).
            pub fn integrand<S: Scalar>(&self, point: &GoalPoint<'_, S>) -> S {
                match self { $(Self::$variant(g, b) => g.integrand(b, point),)* }
            }
        }
    };
}

impl AnyGoal {
    /// The type as written in a study file (kebab case).
    pub fn type_name(&self) -> String {
        self.name().replace('_', "-")
    }

    /// Checks the weight (finite, ≥ 0), the scale (finite, > 0) and the goal's own
    /// parameters; the message starts with `goals[index] (name)`.
    pub fn check(&self, index: usize) -> Result<(), String> {
        let name = self.name();
        let w = self.weight();
        if !(w.is_finite() && w >= 0.0) {
            return Err(format!(
                "goals[{index}] ({name}): weight {w} must be finite and >= 0"
            ));
        }
        let s = self.scale();
        if !(s.is_finite() && s > 0.0) {
            return Err(format!(
                "goals[{index}] ({name}): scale {s} must be finite and > 0"
            ));
        }
        self.check_own()
            .map_err(|e| format!("goals[{index}] ({name}): {e}"))
    }
}

impl BoundGoal {
    /// The name the cost term and the results carry.
    pub fn name(&self) -> &'static str {
        self.goal().name()
    }

    /// The factor on the goal's integral with weight `weight` (the description's, or one
    /// a bilevel loop tries): `weight × scale`.
    pub fn factor_with(&self, weight: f64) -> f64 {
        weight * self.goal().scale()
    }

    /// The factor on the goal's integral: weight × scale.
    pub fn factor(&self) -> f64 {
        let g = self.goal();
        self.factor_with(g.weight())
    }
}

/// Binds every goal of `goals` with `context`, in order.
pub fn bind_all(
    goals: &[AnyGoal],
    context: &GoalContext<'_>,
) -> Result<Vec<BoundGoal>, crate::ProblemError> {
    goals
        .iter()
        .enumerate()
        .map(|(index, g)| {
            g.bind(context)
                .map_err(|message| crate::ProblemError::Goal { index, message })
        })
        .collect()
}

/// Every goal type a study file accepts, comma-separated (kebab case).
pub fn goal_types() -> String {
    GOAL_NAMES
        .iter()
        .map(|n| n.replace('_', "-"))
        .collect::<Vec<_>>()
        .join(", ")
}

registry! {
    ControlEffort(control_effort::ControlEffort),
    SquaredAccelerations(squared_accelerations::SquaredAccelerations),
    SquaredActivations(squared_activations::SquaredActivations),
    SquaredTendonForces(squared_tendon_forces::SquaredTendonForces),
    ComBaseOfSupport(com_base_of_support::ComBaseOfSupport),
    SquaredTendonForceDerivatives(squared_tendon_force_derivatives::SquaredTendonForceDerivatives),
    TorqueRate(torque_rate::TorqueRate),
    PassiveMoments(passive_moments::PassiveMoments),
    StateTracking(state_tracking::StateTracking),
    ContactTracking(contact_tracking::ContactTracking),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize)]
    struct Goals {
        goals: Vec<AnyGoal>,
    }

    #[test]
    fn seed_scale_factors_are_the_defaults() {
        let g: Goals = toml::from_str(
            r#"
            [[goals]]
            type = "squared-activations"
            weight = 0.2
            [[goals]]
            type = "squared-tendon-forces"
            weight = 0.2
            [[goals]]
            type = "com-base-of-support"
            weight = 0.2
            base_of_support = [-0.1, 0.05]
            [[goals]]
            type = "squared-accelerations"
            weight = 0.2
            scale = 1e-2
            [[goals]]
            type = "squared-tendon-force-derivatives"
            weight = 0.2
            "#,
        )
        .unwrap();
        let scales: Vec<f64> = g.goals.iter().map(AnyGoal::scale).collect();
        assert_eq!(scales, [1.0, 1.0, 1e2, 1e-2, 0.5]);
        for (i, goal) in g.goals.iter().enumerate() {
            goal.check(i).unwrap();
            assert_eq!(goal.weight(), 0.2);
        }
    }

    #[test]
    fn bad_base_of_support_is_named() {
        let g = AnyGoal::ComBaseOfSupport(com_base_of_support::ComBaseOfSupport {
            weight: 1.0,
            scale: 1e2,
            base_of_support: [0.1, -0.1],
        });
        let e = g.check(3).unwrap_err();
        assert!(
            e.contains("goals[3]") && e.contains("base_of_support"),
            "{e}"
        );
    }

    #[test]
    fn unknown_keys_and_types_are_refused() {
        let e = toml::from_str::<Goals>(
            "[[goals]]\ntype = \"squared-accelerations\"\nweight = 1\nwieght = 2\n",
        )
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
        assert!(e.contains("wieght"), "{e}");
        let e = toml::from_str::<Goals>("[[goals]]\ntype = \"jerk\"\nweight = 1\n")
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("jerk") && e.contains("control-effort"), "{e}");
        assert!(goal_types().starts_with("control-effort, squared-accelerations"));
    }
}
