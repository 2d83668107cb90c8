//! Rough split of inverse-dynamics time into kinematics, contact and the rest.
//!
//! Run: `cargo run --release -p upright-model --example profile_parts`.

use num_dual::DualSVec64;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;
use upright_model::dynamics::{contact_forces, inverse_dynamics, kinematics, ForceSet};
use upright_model::{read_file, Model, ReadOptions, Scalar};

#[path = "../benches/support/mod.rs"]
mod support;

fn per_call(iters: u32, mut f: impl FnMut()) -> f64 {
    let t = Instant::now();
    for _ in 0..iters {
        f();
    }
    t.elapsed().as_secs_f64() / f64::from(iters) * 1e6
}

fn split<S: Scalar>(label: &str, m: &Model, q: &[S], u: &[S], a: &[S]) {
    let n = 5000;
    let k = per_call(n, || {
        black_box(kinematics(m, black_box(q), u, a));
    });
    let kin = kinematics(m, q, u, a);
    let c = per_call(n, || {
        black_box(contact_forces(m, black_box(&kin)));
    });
    let all = per_call(n, || {
        black_box(inverse_dynamics(
            m,
            black_box(q),
            u,
            a,
            None,
            ForceSet::default(),
        ));
    });
    println!("{label:<14} kinematics {k:7.2} us, contact {c:7.2} us, total ID {all:7.2} us");
}

fn main() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/sts_healthy_planar.osim");
    let Ok(m) = read_file(&path, ReadOptions::default()) else {
        eprintln!("cannot load {}", path.display());
        return;
    };
    let n = m.ndof();
    let q = m.default_q();
    let u: Vec<f64> = (0..n).map(|i| 0.05 * (i as f64).sin()).collect();
    let a: Vec<f64> = (0..n).map(|i| (i as f64).cos()).collect();
    split("f64", &m, &q, &u, &a);
    type D = DualSVec64<8>;
    let qd: Vec<D> = support::seeded(&q);
    let ud: Vec<D> = u.iter().map(|&v| D::from_re(v)).collect();
    let ad: Vec<D> = a.iter().map(|&v| D::from_re(v)).collect();
    split("DualSVec64<8>", &m, &qd, &ud, &ad);
}
