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
    assert_eq!(m.muscles.len(), 9);
    assert_eq!(m.wrap_objects.len(), 25);
    let wraps: usize = m.muscles.iter().map(|x| x.path.wraps.len()).sum();
    assert!(wraps > 0);
    assert_eq!(
        m.bodies[1].name, "calcn_r",
        "the foot is welded to ground, so it comes first"
    );
}
