//! A first guess for a motion between two postures that keeps the feet planted.
//!
//! Linear interpolation of every coordinate between two postures moves the feet: the
//! interpolated leg angles do not put the foot where either end has it, and a foot that
//! sinks a few centimetres into the floor gives kilonewtons of contact force, far from
//! anything the solver can start from. Here the joint angles are interpolated and the
//! floating base's translations (the ground joint's translational coordinates) are then
//! moved, at every instant, so that the mean centre of the named spheres (the feet) stays
//! on the straight line between its two end positions.

use upright_model::coordinate::MotionType;
use upright_model::dynamics::kinematics;
use upright_model::Model;

/// Mean centre (x, y in ground, m) of `spheres` (indices into `model.spheres`) at `q`.
pub fn sphere_centroid(model: &Model, q: &[f64], spheres: &[usize]) -> [f64; 2] {
    let zeros = vec![0.0; q.len()];
    let kin = kinematics(model, q, &zeros, &zeros);
    let mut c = [0.0, 0.0];
    for &s in spheres {
        let sphere = &model.spheres[s];
        let p = kin.bodies[sphere.body].point_position(sphere.center);
        c[0] += p.x / spheres.len() as f64;
        c[1] += p.y / spheres.len() as f64;
    }
    c
}

/// The degrees of freedom (indices into `q`) that translate the whole model: the
/// translational coordinates of joints whose parent is ground.
pub fn base_translations(model: &Model) -> Vec<usize> {
    model
        .dofs()
        .iter()
        .enumerate()
        .filter(|(_, &c)| {
            let coord = &model.coordinates[c];
            coord.motion == MotionType::Translational && model.joints[coord.joint].parent == 0
        })
        .map(|(i, _)| i)
        .collect()
}

/// Moves the base translations of `q` (in place) so that the centroid of `spheres` is at
/// `target` (x, y), by Gauss-Newton on the base translations (two steps suffice: the map
/// is affine in them). Does nothing without spheres or base translations.
pub fn place_centroid(model: &Model, q: &mut [f64], spheres: &[usize], target: [f64; 2]) {
    let base = base_translations(model);
    if spheres.is_empty() || base.is_empty() {
        return;
    }
    for _ in 0..2 {
        let c = sphere_centroid(model, q, spheres);
        let r = [target[0] - c[0], target[1] - c[1]];
        // Columns of the 2 × k Jacobian, by unit steps (exact: the map is affine).
        let cols: Vec<[f64; 2]> = base
            .iter()
            .map(|&i| {
                let mut qp = q.to_vec();
                qp[i] += 1.0;
                let cp = sphere_centroid(model, &qp, spheres);
                [cp[0] - c[0], cp[1] - c[1]]
            })
            .collect();
        // Minimum-norm least squares: step = Jᵀ (J Jᵀ)⁻¹ r, with a tiny ridge.
        let mut a = [[1e-12, 0.0], [0.0, 1e-12]];
        for col in &cols {
            for (i, row) in a.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    *v += col[i] * col[j];
                }
            }
        }
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        let y = [
            (a[1][1] * r[0] - a[0][1] * r[1]) / det,
            (a[0][0] * r[1] - a[1][0] * r[0]) / det,
        ];
        for (k, &i) in base.iter().enumerate() {
            q[i] += cols[k][0] * y[0] + cols[k][1] * y[1];
        }
    }
}

/// Coordinates at the fractions `s` (0 at `q_start`, 1 at `q_end`) of a motion that
/// interpolates the joint coordinates linearly and keeps the centroid of `spheres` on
/// the line between its end positions.
pub fn planted_interpolation(
    model: &Model,
    q_start: &[f64],
    q_end: &[f64],
    spheres: &[usize],
    s: &[f64],
) -> Vec<Vec<f64>> {
    let c0 = sphere_centroid(model, q_start, spheres);
    let c1 = sphere_centroid(model, q_end, spheres);
    s.iter()
        .map(|&f| {
            let mut q: Vec<f64> = q_start
                .iter()
                .zip(q_end)
                .map(|(a, b)| a + f * (b - a))
                .collect();
            let target = [c0[0] + f * (c1[0] - c0[0]), c0[1] + f * (c1[1] - c0[1])];
            place_centroid(model, &mut q, spheres, target);
            q
        })
        .collect()
}

/// Time derivative of the rows `y[i]` sampled at `times[i]`: central differences inside,
/// one-sided at the ends (zero where two samples share a time).
pub fn central_differences(times: &[f64], y: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let k = times.len().min(y.len());
    (0..k)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(k - 1));
            let dt = times[b] - times[a];
            y[i].iter()
                .enumerate()
                .map(|(j, _)| {
                    if dt > 0.0 {
                        (y[b][j] - y[a][j]) / dt
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect()
}
