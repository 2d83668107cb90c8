//! The shared OpenSim models load, with the expected structure.

mod common;

use upright_model::{read_file, ReadOptions};

#[test]
fn gait_model_loads() {
    let Some(dir) = common::shared_models() else {
        return;
    };
    let m = read_file(dir.join("2D_gait.osim"), ReadOptions::default()).expect("2D_gait loads");
    assert_eq!(m.bodies.len(), 13, "ground + 12 bodies");
    assert_eq!(m.ndof(), 10);
    assert_eq!(m.muscles.len(), 18);
    assert_eq!(m.contacts.len(), 4);
    assert_eq!(m.actuators.len(), 1);
    assert!((m.gravity.y + 9.80665).abs() < 1e-12);
    assert!(m.skipped.is_empty());
    // Parents precede children.
    for j in &m.joints {
        assert!(j.parent < j.child);
    }
    let names = m.dof_names();
    assert_eq!(&names[..3], &["pelvis_tilt", "pelvis_tx", "pelvis_ty"]);
}

#[test]
fn squat_model_loads_with_coupler() {
    let Some(dir) = common::shared_models() else {
        return;
    };
    let m = read_file(
        dir.join("squatToStand_3dof9musc.osim"),
        ReadOptions::default(),
    )
    .expect("squat loads");
    assert_eq!(m.coordinates.len(), 4);
    assert_eq!(m.ndof(), 3, "the patella coordinate is eliminated");
    assert!(m.dof_index("knee_angle_r_beta").is_none());
    assert!(m.dof_index("knee_angle_r").is_some());
    assert_eq!(m.couplers.len(), 1);
    // OpenSim 4.6 names its multiplier lambda_cid4_p0 (one lock constraint per coordinate
    // comes first).
    assert_eq!(m.couplers[0].constraint_index, 4);
    assert_eq!(m.couplers[0].multiplier_name(), "lambda_cid4_p0");
    assert_eq!(m.couplers[0].velocity_correction_name(), "gamma_cid4_p0");
    assert_eq!(m.muscles.len(), 9);
    assert_eq!(m.wrap_objects.len(), 25);
    let wraps: usize = m.muscles.iter().map(|x| x.path.wraps.len()).sum();
    assert!(wraps > 0);
    assert_eq!(
        m.bodies[1].name, "calcn_r",
        "the foot is welded to ground, so it comes first"
    );
}

#[test]
fn squat_moment_arms_split_between_knee_and_patella() {
    // The moment arm about the knee (following the patella) is the part about the knee
    // alone plus d(q_patella)/d(q_knee) times the part about the patella coordinate.
    let Some(dir) = common::shared_models() else {
        return;
    };
    let m = read_file(
        dir.join("squatToStand_3dof9musc.osim"),
        ReadOptions::default(),
    )
    .expect("squat loads");
    let cp = &m.couplers[0];
    let knee = m.dof_index("knee_angle_r").expect("knee");
    for q in [[-0.3, -1.9, -1.7], [0.2, -0.4, 0.1], [0.0, -1.2, -0.9]] {
        let mut qs = vec![0.0; 3];
        for (i, name) in ["ankle_angle_r", "knee_angle_r", "hip_flexion_r"]
            .iter()
            .enumerate()
        {
            qs[m.dof_index(name).expect("dof")] = q[i];
        }
        let full = upright_model::dynamics::expand(&m, &qs, &[0.0; 3], &[0.0; 3]);
        let total = upright_model::path::moment_arms(&m, &qs);
        let about_knee = upright_model::path::partial_moment_arms(&m, &full.q, cp.independent);
        let about_patella = upright_model::path::partial_moment_arms(&m, &full.q, cp.dependent);
        let slope = cp.function.eval(full.q[cp.independent]).d1 * cp.scale;
        for k in 0..m.muscles.len() {
            let sum = about_knee[k] + slope * about_patella[k];
            assert!(
                (total[k][knee] - sum).abs() < 1e-12,
                "{}: {} against {sum}",
                m.muscles[k].name,
                total[k][knee]
            );
        }
        let vas = m
            .muscles
            .iter()
            .position(|x| x.name == "vas_int_r")
            .expect("vas_int_r");
        assert!(
            about_patella[vas].abs() > 1e-3,
            "vas_int_r pulls on the patella"
        );
    }
}
