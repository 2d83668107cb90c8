//! The same physics in dual numbers: exact derivatives agree with central differences;
//! mass matrix and forward dynamics are consistent with inverse dynamics.

mod common;

use num_dual::DualSVec64;
use upright_model::dynamics::{forward_dynamics, inverse_dynamics, mass_matrix, ForceSet};
use upright_model::{read_file, Model, ReadOptions};

fn model() -> Model {
    read_file(
        common::own_models().join("sts_healthy_planar.osim"),
        ReadOptions::default(),
    )
    .expect("model")
}

/// A state with the feet on the floor and the pelvis on the seat (the default sitting
/// pose), moving a little.
fn state(m: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = m.ndof();
    let mut q = m.default_q();
    q[m.dof_index("pelvis_ty").expect("ty")] -= 0.004; // indent the spheres a few mm
    let u: Vec<f64> = (0..n).map(|i| 0.05 * ((i as f64) * 0.7).sin()).collect();
    let a: Vec<f64> = (0..n).map(|i| 1.5 * ((i as f64) * 1.3).cos()).collect();
    (q, u, a)
}

fn id(m: &Model, q: &[f64], u: &[f64], a: &[f64]) -> Vec<f64> {
    inverse_dynamics(m, q, u, a, None, ForceSet::default()).generalized_forces
}

#[test]
fn contact_is_active_in_the_test_state() {
    let m = model();
    let (q, u, a) = state(&m);
    let r = inverse_dynamics(&m, &q, &u, &a, None, ForceSet::default());
    let up: f64 = r.contact.pairs.iter().map(|p| p.normal.y).sum();
    assert!(up > 100.0, "total normal force {up}");
}

#[test]
fn dual_jacobian_of_inverse_dynamics_matches_central_differences() {
    const N: usize = 10;
    let m = model();
    let (q, u, a) = state(&m);
    // Seed the duals on q.
    let qd: Vec<DualSVec64<N>> = (0..N)
        .map(|i| DualSVec64::<N>::from_re(q[i]).derivative(i))
        .collect();
    let ud: Vec<DualSVec64<N>> = u.iter().map(|&v| DualSVec64::<N>::from_re(v)).collect();
    let ad: Vec<DualSVec64<N>> = a.iter().map(|&v| DualSVec64::<N>::from_re(v)).collect();
    let tau = inverse_dynamics(&m, &qd, &ud, &ad, None, ForceSet::default()).generalized_forces;
    let f0 = id(&m, &q, &u, &a);
    let h = 1e-6;
    let mut worst = 0.0_f64;
    for j in 0..N {
        let mut qp = q.clone();
        let mut qm = q.clone();
        qp[j] += h;
        qm[j] -= h;
        let (fp, fm) = (id(&m, &qp, &u, &a), id(&m, &qm, &u, &a));
        for i in 0..N {
            assert!(
                (tau[i].re - f0[i]).abs() <= 1e-12 * (1.0 + f0[i].abs()),
                "value part equals f64"
            );
            let exact = tau[i].eps.0.map(|e| e[j]).unwrap_or(0.0);
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            let scale = 1.0 + exact.abs();
            worst = worst.max((exact - fd).abs() / scale);
        }
    }
    assert!(worst < 1e-5, "worst relative difference {worst:e}");
}

#[test]
fn mass_matrix_is_symmetric_positive_and_matches_inverse_dynamics() {
    let m = model();
    let (q, u, a) = state(&m);
    let mm = mass_matrix(&m, &q);
    let n = m.ndof();
    for (i, row) in mm.iter().enumerate() {
        assert!(row[i] > 0.0);
        for (j, v) in row.iter().enumerate() {
            assert!(
                (v - mm[j][i]).abs() < 1e-12 * (1.0 + v.abs()),
                "M[{i}][{j}]"
            );
        }
    }
    // ID is affine in udot with slope M.
    let z = vec![0.0; n];
    let bias = id(&m, &q, &u, &z);
    let full = id(&m, &q, &u, &a);
    for i in 0..n {
        let ma: f64 = (0..n).map(|j| mm[i][j] * a[j]).sum();
        assert!((full[i] - bias[i] - ma).abs() < 1e-9 * (1.0 + full[i].abs()));
    }
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let m = model();
    let (q, u, _) = state(&m);
    let controls: Vec<f64> = (0..m.actuators.len())
        .map(|k| 20.0 * (k as f64 - 3.0))
        .collect();
    let udot = forward_dynamics(&m, &q, &u, Some(&controls), ForceSet::default()).expect("regular");
    // With those accelerations, the actuators already supply everything: residual zero.
    let r = inverse_dynamics(&m, &q, &u, &udot, Some(&controls), ForceSet::default())
        .generalized_forces;
    for v in r {
        assert!(v.abs() < 1e-8, "residual {v}");
    }
}

#[test]
fn derivatives_in_hyper_duals_match_differences_of_first() {
    use num_dual::HyperDual64;
    let m = model();
    let (q, u, a) = state(&m);
    let (i, j) = (
        m.dof_index("hip_flexion_l").expect("hip"),
        m.dof_index("pelvis_ty").expect("ty"),
    );
    let lift =
        |v: &[f64]| -> Vec<HyperDual64> { v.iter().map(|&x| HyperDual64::from_re(x)).collect() };
    let mut qh = lift(&q);
    qh[i] = HyperDual64::new(q[i], 1.0, 0.0, 0.0);
    qh[j] = HyperDual64::new(q[j], 0.0, 1.0, 0.0);
    let tau = inverse_dynamics(&m, &qh, &lift(&u), &lift(&a), None, ForceSet::default())
        .generalized_forces;
    // d/dq_j of the exact first derivative along q_i, by central differences of duals.
    let first = |qj: f64| -> Vec<f64> {
        let mut qd: Vec<DualSVec64<1>> = q.iter().map(|&x| DualSVec64::<1>::from_re(x)).collect();
        qd[i] = DualSVec64::<1>::from_re(q[i]).derivative(0);
        qd[j] = DualSVec64::<1>::from_re(qj);
        let ud: Vec<DualSVec64<1>> = u.iter().map(|&x| DualSVec64::<1>::from_re(x)).collect();
        let ad: Vec<DualSVec64<1>> = a.iter().map(|&x| DualSVec64::<1>::from_re(x)).collect();
        inverse_dynamics(&m, &qd, &ud, &ad, None, ForceSet::default())
            .generalized_forces
            .iter()
            .map(|t| t.eps.0.map(|e| e[0]).unwrap_or(0.0))
            .collect()
    };
    let h = 1e-6;
    let (fp, fm) = (first(q[j] + h), first(q[j] - h));
    for k in 0..m.ndof() {
        let fd = (fp[k] - fm[k]) / (2.0 * h);
        let exact = tau[k].eps1eps2;
        assert!(
            (exact - fd).abs() < 1e-4 * (1.0 + exact.abs()),
            "d2 tau[{k}]: {exact} vs {fd}"
        );
    }
}

#[test]
fn reused_workspace_gives_the_same_forces() {
    use upright_model::dynamics::{inverse_dynamics_into, InverseDynamics};
    let m = model();
    let (q, u, a) = state(&m);
    let fresh = id(&m, &q, &u, &a);
    let mut ws = InverseDynamics::workspace();
    let mut q2 = q.clone();
    q2[0] += 0.3;
    inverse_dynamics_into(&m, &q2, &u, &a, None, ForceSet::default(), &mut ws);
    let again = inverse_dynamics_into(&m, &q, &u, &a, None, ForceSet::default(), &mut ws).to_vec();
    assert_eq!(fresh, again);
    assert_eq!(ws.contact.pairs.len(), m.contacts.len());
}
