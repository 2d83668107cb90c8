//! The project's own sit-to-stand models have the structure the studies rely on.

mod common;

use upright_model::dynamics::{inverse_dynamics, ForceSet};
use upright_model::{read_file, Model, ReadOptions};

fn load(name: &str) -> Model {
    let path = common::own_models().join(name);
    read_file(&path, ReadOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn sphere_names(m: &Model) -> Vec<String> {
    m.spheres.iter().map(|s| s.name.clone()).collect()
}

#[test]
fn healthy_model_structure() {
    let m = load("sts_healthy_planar.osim");
    assert_eq!(m.ndof(), 10);
    assert_eq!(m.spheres.len(), 14);
    assert_eq!(m.contacts.len(), 14);
    let names = sphere_names(&m);
    for n in ["LF1", "LF6", "RF1", "RF6", "B1", "B2"] {
        assert!(names.iter().any(|s| s == n), "sphere {n}");
    }
    let driven: Vec<&str> = m
        .actuators
        .iter()
        .map(|a| m.coordinates[a.coordinate].name.as_str())
        .collect();
    assert_eq!(driven.len(), 7);
    assert!(driven.contains(&"ankle_angle_l") && driven.contains(&"lumbar"));
    assert!(m.muscles.is_empty() && m.springs.is_empty());
    // Each pair acts on its own half-space: feet on the floor, pelvis on the seat.
    for c in &m.contacts {
        let s = &m.spheres[c.sphere].name;
        let h = &m.half_spaces[c.half_space].name;
        assert_eq!(h == "seat", s.starts_with('B'), "{s} against {h}");
    }
}

#[test]
fn amputee_models_structure() {
    for (file, side, intact) in [
        ("sts_amputee_left.osim", "l", "r"),
        ("sts_amputee_right.osim", "r", "l"),
    ] {
        let m = load(file);
        assert_eq!(m.ndof(), 10);
        let names = sphere_names(&m);
        for n in ["IF1", "IF6", "PF1", "PF6", "S1", "S2"] {
            assert!(names.iter().any(|s| s == n), "{file}: sphere {n}");
        }
        let ankle = format!("ankle_angle_{side}");
        assert!(
            !m.actuators
                .iter()
                .any(|a| m.coordinates[a.coordinate].name == ankle),
            "{file}: no active prosthetic ankle"
        );
        assert!(m
            .actuators
            .iter()
            .any(|a| m.coordinates[a.coordinate].name == format!("ankle_angle_{intact}")));
        assert_eq!(m.springs.len(), 1);
        let s = &m.springs[0];
        assert_eq!(m.coordinates[s.coordinate].name, ankle);
        assert_eq!((s.stiffness, s.viscosity), (400.0, 0.5));
        let pf = m.spheres.iter().find(|s| s.name == "PF1").expect("PF1");
        assert_eq!(m.bodies[pf.body].name, format!("prosthetic_foot_{side}"));
        assert!(m.total_mass() < load("sts_healthy_planar.osim").total_mass());
    }
}

#[test]
fn prosthetic_ankle_spring_enters_inverse_dynamics() {
    let m = load("sts_amputee_left.osim");
    let n = m.ndof();
    let ankle = m.dof_index("ankle_angle_l").expect("ankle");
    let mut q = m.default_q();
    let u = vec![0.0; n];
    let a = vec![0.0; n];
    let set = ForceSet {
        contact: false,
        gravity: false,
        passive: true,
    };
    q[ankle] = 0.0;
    let base = inverse_dynamics(&m, &q, &u, &a, None, set).generalized_forces[ankle];
    q[ankle] = 0.1;
    let bent = inverse_dynamics(&m, &q, &u, &a, None, set).generalized_forces[ankle];
    // The residual an actuator must add grows by k * 0.1 = 40 N·m (the spring resists).
    assert!((bent - base - 40.0).abs() < 1e-9, "{}", bent - base);
}
