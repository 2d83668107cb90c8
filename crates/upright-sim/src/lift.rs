//! Moving the whole model up or down along its free vertical translation: clear of every
//! contact (the start of a free fall), or just down onto its supports (the start of a
//! static solve).

use crate::error::{Result, SimError};
use crate::system::System;
use num_dual::Dual64;
use upright_model::dynamics::{contact_forces, kinematics};
use upright_model::math::Vec3;
use upright_model::Scalar;

/// Unit vector opposite to gravity (`+y` if gravity is zero).
fn up(sys: &System) -> Vec3<f64> {
    let g = sys.model.gravity;
    let n = g.norm();
    if n > 0.0 {
        g.scale_f(-1.0 / n)
    } else {
        Vec3::new(0.0, 1.0, 0.0)
    }
}

/// The free coordinate (index into [`System::free`]) that translates the whole model
/// straight up at `q` (every body origin moves by `dq` along the up direction), if any.
pub fn vertical_coordinate(sys: &System, q: &[f64]) -> Option<usize> {
    let m = &sys.model;
    let upv = up(sys);
    let n = m.ndof();
    sys.free().iter().position(|&i| {
        let qd: Vec<Dual64> = (0..n)
            .map(|k| {
                let x = Dual64::from_re(q[k]);
                if k == i {
                    x.derivative()
                } else {
                    x
                }
            })
            .collect();
        let z = vec![Dual64::from_re(0.0); n];
        let kin = kinematics(m, &qd, &z, &z);
        kin.bodies.iter().skip(1).all(|b| {
            let d = Vec3::new(b.pose.p.x.eps, b.pose.p.y.eps, b.pose.p.z.eps);
            (d - upv).norm() < 1e-12
        })
    })
}

/// Indentation of every selected contact pair at `q` (m; negative when apart).
pub fn indentations(sys: &System, q: &[f64]) -> Vec<f64> {
    let z = vec![0.0; q.len()];
    let kin = kinematics(&sys.model, q, &z, &z);
    contact_forces(&sys.model, &kin)
        .pairs
        .iter()
        .map(|p| p.indentation.value())
        .collect()
}

fn no_vertical(sys: &System, what: &str) -> SimError {
    SimError::NoEquilibrium {
        file: sys.model.file.clone(),
        method: "free-fall",
        reason: format!(
            "cannot {what}: no free coordinate translates the whole model vertically (free: {})",
            sys.free_names().join(", ")
        ),
    }
}

/// `q` with the model raised along its vertical coordinate so that every selected
/// sphere is clear of its half-space by more than its radius plus `margin` (m), as the
/// free-fall method starts. Only raises; a model already clear is unchanged.
pub fn lift_clear(sys: &System, q: &[f64], margin: f64) -> Result<Vec<f64>> {
    let Some(v) = vertical_coordinate(sys, q) else {
        return Err(no_vertical(sys, "lift the model clear of its contacts"));
    };
    let i = sys.free()[v];
    let m = &sys.model;
    // Raising by Δ changes each indentation by -c Δ, c = -(normal · up); exact for a
    // translation, taken from two evaluations one metre apart.
    let d0 = indentations(sys, q);
    let mut q1 = q.to_vec();
    q1[i] += 1.0;
    let d1 = indentations(sys, &q1);
    let mut lift: f64 = 0.0;
    for (k, c) in m.contacts.iter().enumerate() {
        let slope = d0[k] - d1[k];
        if slope > 1e-9 {
            let need = d0[k] + m.spheres[c.sphere].radius + margin;
            lift = lift.max(need / slope);
        }
    }
    let mut out = q.to_vec();
    out[i] += lift;
    Ok(out)
}

/// `q` moved along the vertical coordinate until the free vertical generalised force
/// vanishes at zero speed (the contacts carry the weight, every other coordinate held),
/// by bisection from a clear start to 0.1 µm; a cheap, robust start for the Newton solve.
pub fn drop_onto_supports(sys: &System, q: &[f64]) -> Result<Vec<f64>> {
    let Some(v) = vertical_coordinate(sys, q) else {
        return Err(no_vertical(sys, "lower the model onto its supports"));
    };
    let i = sys.free()[v];
    let mut ws = upright_model::dynamics::InverseDynamics::workspace();
    let nf = sys.nfree();
    let zero = vec![0.0; nf];
    let mut force_at = |x: f64| {
        let mut qq = q.to_vec();
        qq[i] = x;
        let qf = sys.free_part(&qq);
        sys.residual(0.0, &qf, &zero, &zero, &mut ws)[v]
    };
    let top = lift_clear(sys, q, 0.0)?[i];
    let r_top = force_at(top);
    let unsupported = |what: String| SimError::NoEquilibrium {
        file: sys.model.file.clone(),
        method: "static",
        reason: what,
    };
    if r_top <= 0.0 {
        return Err(unsupported(format!(
            "with every contact clear the vertical generalised force is {r_top:.4} N: the \
             model would not fall onto its supports"
        )));
    }
    // Lower in growing steps until the supports push back more than the weight.
    let max_r = sys
        .model
        .contacts
        .iter()
        .map(|c| sys.model.spheres[c.sphere].radius)
        .fold(0.0, f64::max);
    let mut hi = top;
    let mut step = 1e-3;
    let mut lo = loop {
        let lo = hi - step;
        if force_at(lo) < 0.0 {
            break lo;
        }
        hi = lo;
        step *= 2.0;
        if top - lo > 3.0 * max_r + 1.0 {
            return Err(unsupported(format!(
                "lowering '{}' by {:.3} m below contact does not support the weight \
                 ({:.2} N still unsupported): nothing holds the model up",
                sys.free_names()[v],
                top - lo,
                force_at(lo)
            )));
        }
    };
    for _ in 0..200 {
        let mid = 0.5 * (hi + lo);
        if hi - lo < 1e-7 || mid == hi || mid == lo {
            break;
        }
        if force_at(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let mut out = q.to_vec();
    out[i] = 0.5 * (hi + lo);
    Ok(out)
}
