//! Joint moments: what the actuators and the passive elements apply to each coordinate.

use upright_model::dynamics::{coordinate_forces, expand, reduce, ForceSet};
use upright_model::Model;

/// The generalised force the model's own elements apply to each generalised coordinate
/// (N·m, or N for a translation) at values `q` and speeds `u` (one per generalised
/// coordinate) with actuator `controls` (one per [`Model::actuators`] entry): the
/// actuators' `optimal_force × control` plus the springs' and coordinate limit forces'.
/// A dependent coordinate's forces reach its independent one as in inverse dynamics.
///
/// When the dynamics residual of the implicit formulation is zero, this equals the
/// moment the motion requires: inverse dynamics without passive forces and actuators.
/// Callers pass slices of the model's sizes (checked by
/// [`super::shape::check_torque_driven`] for trajectories).
pub fn joint_moments(model: &Model, q: &[f64], u: &[f64], controls: &[f64]) -> Vec<f64> {
    let zero = vec![0.0; q.len()];
    let state = expand(model, q, u, &zero);
    let set = ForceSet {
        gravity: false,
        contact: false,
        passive: true,
    };
    let full = coordinate_forces(model, &state, Some(controls), set);
    reduce(model, &state.q, &full)
}

#[cfg(test)]
mod tests {
    use super::*;
    use upright_model::dynamics::inverse_dynamics;
    use upright_model::{read_file, ReadOptions};

    fn model(name: &str) -> Model {
        let path = format!("{}/../../models/{name}.osim", env!("CARGO_MANIFEST_DIR"));
        read_file(path, ReadOptions::default()).unwrap()
    }

    /// A moving, loaded posture of the model (feet near the floor, body over the seat).
    fn state(m: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = m.ndof();
        let mut q = m.default_q();
        let set = |q: &mut Vec<f64>, name: &str, v: f64| {
            if let Some(i) = m.dof_index(name) {
                q[i] = v;
            }
        };
        set(&mut q, "pelvis_ty", 0.55);
        set(&mut q, "hip_flexion_l", 1.0);
        set(&mut q, "hip_flexion_r", 1.1);
        set(&mut q, "knee_angle_l", -1.4);
        set(&mut q, "knee_angle_r", -1.5);
        set(&mut q, "ankle_angle_l", 0.2);
        set(&mut q, "ankle_angle_r", 0.15);
        set(&mut q, "lumbar", -0.5);
        let u: Vec<f64> = (0..n).map(|i| 0.3 * (i as f64 - 4.0)).collect();
        let udot: Vec<f64> = (0..n).map(|i| 1.1 * (3.0 - i as f64)).collect();
        let c: Vec<f64> = (0..m.actuators.len())
            .map(|k| 20.0 * k as f64 - 45.0)
            .collect();
        (q, u, udot, c)
    }

    /// Actuator + passive = required − residual at any state, so they are equal where the
    /// residual is zero; required is inverse dynamics without passive forces or controls.
    #[test]
    fn actuator_plus_passive_is_the_required_moment() {
        for name in [
            "sts_amputee_left",
            "sts_amputee_right",
            "sts_healthy_planar",
        ] {
            let m = model(name);
            let (q, u, udot, c) = state(&m);
            let moments = joint_moments(&m, &q, &u, &c);
            let residual = inverse_dynamics(&m, &q, &u, &udot, Some(&c), ForceSet::default())
                .generalized_forces;
            let no_passive = ForceSet {
                passive: false,
                ..ForceSet::default()
            };
            let required = inverse_dynamics(&m, &q, &u, &udot, None, no_passive).generalized_forces;
            for i in 0..m.ndof() {
                let scale = 1.0 + required[i].abs();
                assert!(
                    (moments[i] - (required[i] - residual[i])).abs() < 1e-10 * scale,
                    "{name} {}: {} vs {}",
                    m.dof_names()[i],
                    moments[i],
                    required[i] - residual[i]
                );
            }
            // Controls that zero the residual of every actuated coordinate make the
            // moment there equal to the required one.
            let mut zeroing = c.clone();
            for (k, a) in m.actuators.iter().enumerate() {
                let d = m.dofs().iter().position(|&x| x == a.coordinate).unwrap();
                zeroing[k] = c[k] + residual[d] / a.optimal_force;
            }
            let moments = joint_moments(&m, &q, &u, &zeroing);
            let residual = inverse_dynamics(&m, &q, &u, &udot, Some(&zeroing), ForceSet::default())
                .generalized_forces;
            for a in &m.actuators {
                let d = m.dofs().iter().position(|&x| x == a.coordinate).unwrap();
                assert!(residual[d].abs() < 1e-9 * (1.0 + required[d].abs()));
                assert!((moments[d] - required[d]).abs() < 1e-9 * (1.0 + required[d].abs()));
            }
        }
    }

    #[test]
    fn prosthetic_ankle_is_its_spring() {
        let m = model("sts_amputee_left");
        let (q, u, _, c) = state(&m);
        let d = m.dof_index("ankle_angle_l").unwrap();
        let moments = joint_moments(&m, &q, &u, &c);
        // stiffness 400 N·m/rad, viscosity 0.5 N·m·s/rad, rest 0, no actuator.
        assert!((moments[d] - (-400.0 * q[d] - 0.5 * u[d])).abs() < 1e-12);
        let k = m.dof_index("knee_angle_r").unwrap();
        let a = m
            .actuators
            .iter()
            .position(|a| a.name == "knee_angle_r_act")
            .unwrap();
        // Actuator plus the knee's passive moment (Anderson 1999 as in models/README.md).
        let qk = q[k];
        let passive = -6.09 * (33.94 * (qk - 0.13)).exp() + 11.03 * (-11.33 * (qk + 2.4)).exp();
        assert!((moments[k] - c[a] - passive).abs() < 1e-12);
        let ty = m.dof_index("pelvis_ty").unwrap();
        assert_eq!(moments[ty], 0.0);
    }
}
