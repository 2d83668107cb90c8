//! The marker Jacobian against central differences of the marker positions, on the
//! synthetic 3-D verification model (custom joints with oblique axes and functions of
//! their coordinates, a coupler across joints), with a marker on every body.

mod common;

use upright_model::dynamics::kinematics;
use upright_model::dynamics::{marker_jacobian, marker_positions};
use upright_model::marker::Marker;
use upright_model::math::Vec3;
use upright_model::{read_file, ReadOptions};

#[test]
fn marker_jacobian_matches_central_differences() {
    let mut m = read_file(
        common::fixtures().join("verification.osim"),
        ReadOptions::default(),
    )
    .unwrap();
    assert!(!m.couplers.is_empty(), "the model exercises a coupler");
    for b in 1..m.bodies.len() {
        m.markers.push(Marker {
            name: format!("on_{}", m.bodies[b].name),
            body: b,
            location: Vec3::new(0.1 * b as f64, -0.2, 0.05),
            fixed: false,
        });
    }
    let n = m.ndof();
    let zeros = vec![0.0; n];
    let mut worst: f64 = 0.0;
    for s in 0..6 {
        let q: Vec<f64> = (0..n)
            .map(|i| 0.3 * ((i * 7 + s * 3) as f64).sin())
            .collect();
        let kin = kinematics(&m, &q, &zeros, &zeros);
        let jac = marker_jacobian(&m, &kin);
        let h = 1e-6;
        for d in 0..n {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[d] += h;
            qm[d] -= h;
            let pp = marker_positions(&m, &kinematics(&m, &qp, &zeros, &zeros));
            let pm = marker_positions(&m, &kinematics(&m, &qm, &zeros, &zeros));
            for (k, row) in jac.iter().enumerate() {
                let fd = (pp[k] - pm[k]).scale_f(0.5 / h);
                let e = (row[d] - fd).norm();
                worst = worst.max(e);
                assert!(
                    e < 1e-7,
                    "state {s} marker {k} dof {d}: {:?} against {fd:?}",
                    row[d]
                );
            }
        }
    }
    eprintln!("worst difference from central differences: {worst:.1e}");
}
