//! What the model's benches (and the profiling example) share: timing, the squat model,
//! dual numbers seeded on the first coordinates.
#![allow(dead_code)]

use num_dual::DualSVec64;
use std::path::PathBuf;
use std::time::Instant;
use upright_model::{read_file, Model, ReadOptions};

/// Best of five runs of `iters` calls of `f`, seconds per call.
pub fn best_of_five(iters: u32, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        for _ in 0..iters {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() / f64::from(iters));
    }
    best
}

/// The shared squat-to-stand model (`../shared/models/squatToStand_3dof9musc.osim`),
/// or `None` with a message when it cannot be read.
pub fn squat_model() -> Option<Model> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/models/squatToStand_3dof9musc.osim");
    match read_file(&path, ReadOptions::default()) {
        Ok(m) => Some(m),
        Err(e) => {
            eprintln!("cannot load {}: {e}", path.display());
            None
        }
    }
}

/// `q` as dual numbers carrying the derivatives with respect to its first eight entries.
pub fn seeded(q: &[f64]) -> Vec<DualSVec64<8>> {
    type D = DualSVec64<8>;
    q.iter()
        .enumerate()
        .map(|(i, &v)| match i < 8 {
            true => D::from_re(v).derivative(i),
            false => D::from_re(v),
        })
        .collect()
}
