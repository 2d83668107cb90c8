//! `∫ Σ_j τ_p,j² dt` over the model's passive joint moments: its
//! `ExpressionBasedCoordinateForce`s and `CoordinateLimitForce`s (ligaments, capsules
//! and other tissue resisting the ends of a joint's range; a device's spring, a
//! `SpringGeneralizedForce`, is not one of them).
//!
//! Without such a term an effort-minimising optimum takes the passive moments as free
//! torque and hangs the body on the ends of its ranges (measured in models/README.md: the
//! trunk of the sit-to-stand optimum rests on the lumbar stop, 130-220 N·m, through the
//! rise). Falisse et al. (2019, J R Soc Interface 16:20190402) predicted human-like gaits
//! by minimising, among their terms, the squared passive joint torques.

use super::{weight_and_scale, Goal, GoalContext, GoalPoint};
use serde::Deserialize;
use upright_scalar::Scalar;

/// The study file's `passive-moments` goal.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassiveMoments {
    /// Weight of the goal.
    pub weight: f64,
    /// Scale factor (default 1).
    #[serde(default = "super::one")]
    pub scale: f64,
    /// The forces summed, by name (default: every `ExpressionBasedCoordinateForce` and
    /// `CoordinateLimitForce` of the model).
    #[serde(default)]
    pub forces: Option<Vec<String>>,
}

/// One passive moment of the model, by kind and index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Passive {
    /// `model.expression_forces[i]`.
    Expression(usize),
    /// `model.limit_forces[i]`.
    Limit(usize),
}

impl Goal for PassiveMoments {
    const NAME: &'static str = "passive_moments";
    type Bound = Vec<Passive>;

    weight_and_scale!();

    fn bind(&self, context: &GoalContext<'_>) -> Result<Vec<Passive>, String> {
        let m = context.model;
        let all: Vec<(String, Passive)> = m
            .expression_forces
            .iter()
            .enumerate()
            .map(|(i, e)| (e.name.clone(), Passive::Expression(i)))
            .chain(
                m.limit_forces
                    .iter()
                    .enumerate()
                    .map(|(i, l)| (l.name.clone(), Passive::Limit(i))),
            )
            .collect();
        if all.is_empty() {
            return Err(format!(
                "model `{}` has no passive joint moment (an ExpressionBasedCoordinateForce \
                 or a CoordinateLimitForce) for a passive-moments goal to sum",
                m.name
            ));
        }
        let Some(names) = &self.forces else {
            return Ok(all.into_iter().map(|(_, p)| p).collect());
        };
        if names.is_empty() {
            return Err("forces = [] names no force; leave it out to sum them all".into());
        }
        names
            .iter()
            .map(|name| {
                all.iter()
                    .find(|(n, _)| n == name)
                    .map(|&(_, p)| p)
                    .ok_or_else(|| {
                        format!(
                            "model `{}` has no passive joint moment named `{name}`; it has: {}",
                            m.name,
                            all.iter()
                                .map(|(n, _)| n.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        )
                    })
            })
            .collect()
    }

    fn integrand<S: Scalar>(&self, bound: &Vec<Passive>, p: &GoalPoint<'_, S>) -> S {
        bound.iter().fold(S::cst(0.0), |a, &f| {
            let t = match f {
                Passive::Expression(i) => {
                    let e = &p.model.expression_forces[i];
                    e.force(p.q[e.coordinate], p.speeds[e.coordinate])
                }
                Passive::Limit(i) => {
                    let l = &p.model.limit_forces[i];
                    l.force(p.q[l.coordinate], p.speeds[l.coordinate])
                }
            };
            a + t * t
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use upright_model::{read_file, ReadOptions};

    fn model() -> upright_model::Model {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../models/sts_amputee_left.osim");
        read_file(p, ReadOptions::default()).unwrap()
    }

    fn goal(forces: Option<Vec<&str>>) -> PassiveMoments {
        PassiveMoments {
            weight: 1.0,
            scale: 1.0,
            forces: forces.map(|f| f.into_iter().map(String::from).collect()),
        }
    }

    /// Anderson's double exponential as models/README.md tabulates it (N·m, q in rad).
    fn anderson(k: [f64; 6], q: f64) -> f64 {
        let [k1, k2, k3, k4, t1, t2] = k;
        k1 * (k2 * (q - t2)).exp() + k3 * (k4 * (q - t1)).exp()
    }

    #[test]
    fn integrand_is_the_sum_of_the_squared_passive_moments() {
        let m = model();
        let context = GoalContext {
            model: &m,
            controls: &[],
            control_kind: "actuator",
        };
        let g = goal(Some(vec!["passive_lumbar", "passive_knee_angle_r"]));
        let bound = g.bind(&context).unwrap();
        let mut q = m.default_q();
        let lumbar = m.coordinate_index("lumbar").unwrap();
        let knee = m.coordinate_index("knee_angle_r").unwrap();
        q[lumbar] = -0.9;
        q[knee] = -2.3;
        let speeds = vec![0.0; q.len()];
        let point = GoalPoint {
            model: &m,
            time: 0.0,
            q: &q,
            speeds: &speeds,
            accelerations: &speeds,
            effort_controls: &[],
            muscles: None,
            control_rates: None,
        };
        let want = anderson(
            [
                -0.35,
                30.72,
                0.25,
                -20.36,
                -std::f64::consts::FRAC_PI_6,
                0.17,
            ],
            -0.9,
        )
        .powi(2)
            + anderson([-6.09, 33.94, 11.03, -11.33, -2.4, 0.13], -2.3).powi(2);
        let got = g.integrand(&bound, &point);
        assert!((got - want).abs() < 1e-6 * want, "{got} vs {want}");
        // Every passive moment by default: one per biological joint (lumbar, two hips, two
        // knees, the intact ankle).
        assert_eq!(goal(None).bind(&context).unwrap().len(), 6);
    }

    #[test]
    fn unknown_and_empty_names_are_refused() {
        let m = model();
        let context = GoalContext {
            model: &m,
            controls: &[],
            control_kind: "actuator",
        };
        let e = goal(Some(vec!["passive_elbow"]))
            .bind(&context)
            .unwrap_err();
        assert!(
            e.contains("passive_elbow") && e.contains("passive_lumbar"),
            "{e}"
        );
        let e = goal(Some(vec![])).bind(&context).unwrap_err();
        assert!(e.contains("forces = []"), "{e}");
    }
}
