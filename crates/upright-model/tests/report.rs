//! Summaries and inverse dynamics by name.

mod common;

use upright_model::dynamics::{inverse_dynamics, ForceSet};
use upright_model::report::{inverse_dynamics_named, summary, NamedState};
use upright_model::{read_file, ModelError, ReadOptions};

#[test]
fn summary_of_the_squat_model() {
    let Some(dir) = common::shared_models() else {
        return;
    };
    let m = read_file(
        dir.join("squatToStand_3dof9musc.osim"),
        ReadOptions::default(),
    )
    .expect("load");
    let s = summary(&m);
    assert_eq!(s.dofs, ["ankle_angle_r", "knee_angle_r", "hip_flexion_r"]);
    let beta = s
        .joints
        .iter()
        .flat_map(|j| &j.coordinates)
        .find(|c| c.name == "knee_angle_r_beta")
        .expect("beta");
    assert_eq!(beta.coupled_to.as_deref(), Some("knee_angle_r"));
    assert!(s.notes.iter().any(|n| n.contains("9 muscles")));
    assert!(s
        .forces
        .iter()
        .filter(|f| f.kind.contains("Muscle"))
        .all(|f| !f.applied));
    let json = serde_json::to_string(&s).expect("serialises");
    assert!(json.contains("\"CustomJoint\""));
}

#[test]
fn named_inverse_dynamics_matches_the_vector_form() {
    let m = read_file(
        common::own_models().join("sts_healthy_planar.osim"),
        ReadOptions::default(),
    )
    .expect("load");
    let st: NamedState = serde_json::from_str(r#"{"q": {"knee_angle_l": -0.5, "pelvis_ty": 0.63}, "u": {"hip_flexion_r": 0.4}, "udot": {"lumbar": 1.0}}"#).expect("json");
    let r = inverse_dynamics_named(&m, &st).expect("id");
    let mut q = m.default_q();
    q[m.dof_index("knee_angle_l").expect("dof")] = -0.5;
    q[m.dof_index("pelvis_ty").expect("dof")] = 0.63;
    let mut u = vec![0.0; m.ndof()];
    u[m.dof_index("hip_flexion_r").expect("dof")] = 0.4;
    let mut a = vec![0.0; m.ndof()];
    a[m.dof_index("lumbar").expect("dof")] = 1.0;
    let v = inverse_dynamics(&m, &q, &u, &a, None, ForceSet::default());
    for (i, name) in m.dof_names().iter().enumerate() {
        assert_eq!(r.generalized_forces[*name], v.generalized_forces[i]);
    }
    assert_eq!(r.contact_forces.len(), 14);
    assert!(r.contact_forces.contains_key("LF1") && r.contact_forces.contains_key("B2"));
}

#[test]
fn unknown_and_coupled_names_are_refused() {
    let Some(dir) = common::shared_models() else {
        return;
    };
    let m = read_file(
        dir.join("squatToStand_3dof9musc.osim"),
        ReadOptions::default(),
    )
    .expect("load");
    let mut st = NamedState::default();
    st.q.insert("elbow".into(), 0.1);
    assert!(matches!(
        inverse_dynamics_named(&m, &st),
        Err(ModelError::UnknownName { .. })
    ));
    let mut st = NamedState::default();
    st.u.insert("knee_angle_r_beta".into(), 0.1);
    let e = inverse_dynamics_named(&m, &st).expect_err("coupled");
    assert!(e.to_string().contains("coupled to 'knee_angle_r'"), "{e}");
}
