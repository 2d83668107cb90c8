//! Time per inverse-dynamics call of the 10-DOF sit-to-stand model with 14 contact
//! spheres, in f64 and in first-order duals of width 8.
//!
//! Run: `cargo bench -p upright-model --bench inverse_dynamics`.

use num_dual::DualSVec64;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;
use upright_model::dynamics::{inverse_dynamics, inverse_dynamics_into, ForceSet, InverseDynamics};
use upright_model::{read_file, Model, ReadOptions, Scalar};

#[path = "support/mod.rs"]
mod support;

/// Best of five runs of `iters` calls: (fresh result each call, reused workspace), s/call.
fn time<S: Scalar>(model: &Model, q: &[S], u: &[S], a: &[S], iters: u32) -> (f64, f64) {
    let set = ForceSet::default();
    let mut ws = InverseDynamics::workspace();
    let (mut fresh, mut reused) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..5 {
        let t = Instant::now();
        for _ in 0..iters {
            black_box(inverse_dynamics(model, black_box(q), u, a, None, set));
        }
        fresh = fresh.min(t.elapsed().as_secs_f64() / f64::from(iters));
        let t = Instant::now();
        for _ in 0..iters {
            black_box(inverse_dynamics_into(
                model,
                black_box(q),
                u,
                a,
                None,
                set,
                &mut ws,
            ));
        }
        reused = reused.min(t.elapsed().as_secs_f64() / f64::from(iters));
    }
    (fresh, reused)
}

fn main() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/sts_healthy_planar.osim");
    let model = match read_file(&path, ReadOptions::default()) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("cannot load {}: {e}", path.display());
            return;
        }
    };
    let n = model.ndof();
    let mut q = model.default_q();
    if let Some(i) = model.dof_index("pelvis_ty") {
        q[i] -= 0.003;
    }
    let u: Vec<f64> = (0..n).map(|i| 0.05 * (i as f64).sin()).collect();
    let a: Vec<f64> = (0..n).map(|i| (i as f64).cos()).collect();
    let t64 = time(&model, &q, &u, &a, 20_000);
    type D = DualSVec64<8>;
    let qd: Vec<D> = support::seeded(&q);
    let ud: Vec<D> = u.iter().map(|&v| D::from_re(v)).collect();
    let ad: Vec<D> = a.iter().map(|&v| D::from_re(v)).collect();
    let td = time(&model, &qd, &ud, &ad, 5_000);
    println!(
        "inverse dynamics, {} ({} dof, {} bodies, {} contact spheres):",
        model.name,
        n,
        model.bodies.len() - 1,
        model.contacts.len()
    );
    println!("                 fresh result   reused workspace");
    println!(
        "  f64            {:8.3} us      {:8.3} us",
        t64.0 * 1e6,
        t64.1 * 1e6
    );
    println!(
        "  DualSVec64<8>  {:8.3} us      {:8.3} us   ({:.1}x f64)",
        td.0 * 1e6,
        td.1 * 1e6,
        td.1 / t64.1
    );
}
