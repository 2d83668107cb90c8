//! How smooth a wrapped path is where it touches or leaves a cylinder, measured in exact
//! derivatives (dual numbers), and moment arms and speeds against central differences.

mod common;

use num_dual::{Dual64, HyperDual64};
use upright_model::math::Vec3;
use upright_model::path::cylinder::{wrap_cylinder, CylinderWrap};
use upright_model::path::{lengthening_speeds, moment_arms, muscle_lengths, PathValues, Quadrant};
use upright_model::{read_file, ReadOptions, Scalar};

const R: f64 = 0.05;

/// Length of one segment from a fixed point to a point moved by `y`, wrapped over a
/// cylinder of radius 5 cm when its line crosses it; and whether it wrapped.
fn segment<S: Scalar>(y: S, quadrant: Quadrant) -> (S, bool) {
    let p1 = Vec3::new(S::cst(0.12), S::cst(0.0), S::cst(-0.02));
    let p2 = Vec3::new(S::cst(-0.12), y, S::cst(0.03));
    let straight = (p2 - p1).norm_sqr().sqrt();
    match wrap_cylinder(p1, p2, R, 1.0, quadrant) {
        CylinderWrap::Wrapped(g) => {
            let a = (g.t1 - p1).norm_sqr().sqrt();
            let b = (p2 - g.t2).norm_sqr().sqrt();
            (a + g.arc + b, true)
        }
        _ => (straight, false),
    }
}

/// The `y` where the segment's line becomes tangent to the cylinder (wraps below it).
fn lift_off(quadrant: Quadrant) -> f64 {
    let (mut lo, mut hi) = (0.0, 0.3);
    assert!(segment(lo, quadrant).1 && !segment(hi, quadrant).1);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if segment(mid, quadrant).1 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

fn d1(y: f64, quadrant: Quadrant) -> f64 {
    segment(Dual64::from_re(y).derivative(), quadrant).0.eps
}

fn d2(y: f64, quadrant: Quadrant) -> f64 {
    let x = HyperDual64::from_re(y).derivative1().derivative2();
    segment(x, quadrant).0.eps1eps2
}

/// At lift-off the length and its first derivative are continuous (C1): the differences
/// across the touching point, at `y0 - h` and `y0 + h`, shrink in proportion to `h`
/// (no jump left as `h -> 0`). The second derivative has a finite jump: its limits from
/// the wrapped and the straight side differ (about 5.3 and 3.1 m^-1 here).
#[test]
fn lift_off_is_c1() {
    for quadrant in [
        Quadrant::All,
        Quadrant::Side {
            axis: 0,
            positive: true,
        },
    ] {
        let y0 = lift_off(quadrant);
        let mut prev_jump = f64::INFINITY;
        eprintln!("quadrant {quadrant:?}: lift-off at y = {y0:.15}");
        eprintln!("        h      jump L      jump dL/dy   d2L/dy2 wrapped  straight");
        for e in 3..=9 {
            let h = 10f64.powi(-e);
            let (lw, w) = segment(y0 - h, quadrant);
            let (ls, s) = segment(y0 + h, quadrant);
            assert!(w && !s);
            let jump_l = (lw - ls).abs();
            let jump_d = (d1(y0 - h, quadrant) - d1(y0 + h, quadrant)).abs();
            let (cw, cs) = (d2(y0 - h, quadrant), d2(y0 + h, quadrant));
            eprintln!("  {h:.0e}  {jump_l:.3e}  {jump_d:.3e}   {cw:.3e}  {cs:.3e}");
            // Continuity of L and dL/dy: both differences shrink in proportion to h.
            assert!(jump_l < 1.0 * h, "length jump {jump_l:e} at h {h:e}");
            assert!(
                jump_d < 0.2 * prev_jump,
                "dL/dy jump not shrinking at h {h:e}"
            );
            assert!(jump_d < 20.0 * h, "dL/dy jump {jump_d:e} at h {h:e}");
            prev_jump = jump_d;
            // A finite curvature jump, the same from h = 1e-5 down.
            if h <= 1e-5 {
                assert!(cw.is_finite() && cs.is_finite() && (cw - cs).abs() > 1.0);
            }
        }
    }
}

/// A constrained quadrant has a switch where OpenSim's rule goes from "wrap round the
/// allowed side" to "no wrap": with both ends on the forbidden side the segment always
/// wraps (round the allowed side); once an end crosses onto the allowed side with the
/// line clear of the cylinder and passing it on the allowed side, it does not. The length
/// jumps there (as in OpenSim); this measures by how much.
#[test]
fn quadrant_switch_jumps() {
    let neg_y = Quadrant::Side {
        axis: 1,
        positive: false,
    };
    let len = |y2: f64| {
        let p1 = Vec3::new(0.3, 0.2, 0.0);
        let p2 = Vec3::new(0.1, y2, 0.0);
        match wrap_cylinder(p1, p2, R, 1.0, neg_y) {
            CylinderWrap::Wrapped(g) => (g.t1 - p1).norm() + g.arc + (p2 - g.t2).norm(),
            _ => (p2 - p1).norm(),
        }
    };
    let before = len(1e-9);
    let after = len(-1e-9);
    eprintln!("quadrant -y switch: length {before:.6} m -> {after:.6} m");
    assert!(before - after > 0.05, "a jump of several centimetres");
}

/// Moment arms and lengthening speeds from dual numbers against central differences of
/// the length, on the squat model (wraps, coupled patella) at a few poses.
#[test]
fn derivatives_match_central_differences() {
    let Some(dir) = common::shared_models() else {
        return;
    };
    let model = read_file(
        dir.join("squatToStand_3dof9musc.osim"),
        ReadOptions::default(),
    )
    .expect("loads");
    let names = model.dof_names();
    let poses = [
        [
            ("hip_flexion_r", -1.2),
            ("knee_angle_r", -1.0),
            ("ankle_angle_r", 0.2),
        ],
        [
            ("hip_flexion_r", -0.3),
            ("knee_angle_r", -0.4),
            ("ankle_angle_r", -0.3),
        ],
        [
            ("hip_flexion_r", -1.9),
            ("knee_angle_r", -1.8),
            ("ankle_angle_r", 0.5),
        ],
    ];
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for pose in poses {
        let q: Vec<f64> = names
            .iter()
            .map(|n| pose.iter().find(|(p, _)| p == n).expect("coordinate").1)
            .collect();
        let u: Vec<f64> = vec![0.7, -1.1, 0.4];
        let vals = PathValues::new(&model, &q, &u);
        for j in 0..q.len() {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[j] += h;
            qm[j] -= h;
            let (lp, lm) = (muscle_lengths(&model, &qp), muscle_lengths(&model, &qm));
            for m in 0..model.muscles.len() {
                let fd = -(lp[m] - lm[m]) / (2.0 * h);
                let e = (vals.moment_arms[m][j] - fd).abs();
                assert!(
                    e < 1e-8,
                    "{} about {}: {e:e}",
                    model.muscles[m].name,
                    names[j]
                );
                worst = worst.max(e);
            }
        }
        // Speed: d/dt L(q + t u) at t = 0.
        let qp: Vec<f64> = q.iter().zip(&u).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(&u).map(|(a, b)| a - h * b).collect();
        let (lp, lm) = (muscle_lengths(&model, &qp), muscle_lengths(&model, &qm));
        let generic = lengthening_speeds(&model, &q, &u);
        for m in 0..model.muscles.len() {
            let fd = (lp[m] - lm[m]) / (2.0 * h);
            assert!((vals.speeds[m] - fd).abs() < 1e-8);
            assert!((generic[m] - vals.speeds[m]).abs() < 1e-13);
        }
    }
    eprintln!("moment arms vs central differences: worst {worst:.2e} m");
}

/// Moment arms are generic too: in `Dual64` their derivative part is the second
/// derivative of the length (what an exact Hessian needs), checked against central
/// differences of the `f64` moment arms.
#[test]
fn moment_arm_derivatives_in_nested_duals() {
    let Some(dir) = common::shared_models() else {
        return;
    };
    let model = read_file(
        dir.join("squatToStand_3dof9musc.osim"),
        ReadOptions::default(),
    )
    .expect("loads");
    let q = [-1.1, -0.9, 0.25];
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for k in 0..q.len() {
        let qd: Vec<Dual64> = q
            .iter()
            .enumerate()
            .map(|(i, &v)| Dual64::new(v, if i == k { 1.0 } else { 0.0 }))
            .collect();
        let r = moment_arms(&model, &qd);
        // PathValues in the same dual scalar: the same moment arms, and lengths whose
        // derivative is minus the moment arm.
        let ud = vec![Dual64::from(0.0); q.len()];
        let pv = PathValues::new(&model, &qd, &ud);
        for ((len, row), r_row) in pv.lengths.iter().zip(&pv.moment_arms).zip(&r) {
            assert!((len.eps + row[k].re).abs() < 1e-12);
            for (a, b) in row.iter().zip(r_row) {
                assert!((a.eps - b.eps).abs() < 1e-12);
            }
        }
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[k] += h;
        qm[k] -= h;
        let (rp, rm) = (moment_arms(&model, &qp), moment_arms(&model, &qm));
        for m in 0..model.muscles.len() {
            for j in 0..q.len() {
                let fd = (rp[m][j] - rm[m][j]) / (2.0 * h);
                let e = (r[m][j].eps - fd).abs();
                assert!(
                    e < 1e-6,
                    "{} d r_{j} / d q_{k}: {} vs {fd}",
                    model.muscles[m].name,
                    r[m][j].eps
                );
                worst = worst.max(e);
            }
        }
    }
    eprintln!("d(moment arm)/dq vs central differences: worst {worst:.2e}");
}

/// Where, inside the squat model's coordinate ranges, a path length jumps: along 300
/// random straight lines through the coordinate box, 2000 steps each, a change between
/// neighbouring steps far above what the moment arms allow is a jump. The squat model's
/// wraps switch on and off smoothly (C1) inside the ranges; this test fails if any
/// muscle's length jumps, and prints the largest step-to-step change seen.
#[test]
fn squat_model_lengths_do_not_jump_in_range() {
    let Some(dir) = common::shared_models() else {
        return;
    };
    let model = read_file(
        dir.join("squatToStand_3dof9musc.osim"),
        ReadOptions::default(),
    )
    .expect("loads");
    let ranges: Vec<[f64; 2]> = model
        .dofs()
        .iter()
        .map(|&c| model.coordinates[c].range)
        .collect();
    let mut seed = 12345u64;
    let mut rand = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let steps = 2000;
    let mut worst = (0.0_f64, String::new());
    for _ in 0..300 {
        let a: Vec<f64> = ranges
            .iter()
            .map(|r| r[0] + rand() * (r[1] - r[0]))
            .collect();
        let b: Vec<f64> = ranges
            .iter()
            .map(|r| r[0] + rand() * (r[1] - r[0]))
            .collect();
        let at = |t: f64| -> Vec<f64> { a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect() };
        let mut prev = muscle_lengths(&model, &at(0.0));
        for s in 1..=steps {
            let q = at(s as f64 / steps as f64);
            let now = muscle_lengths(&model, &q);
            let dq: f64 = a.iter().zip(&b).map(|(x, y)| (y - x).abs()).sum::<f64>() / steps as f64;
            for (m, (l0, l1)) in prev.iter().zip(&now).enumerate() {
                // A moment arm of 10 cm at most: a smooth change stays under 0.1 * dq.
                let rate = (l1 - l0).abs() / dq.max(1e-12);
                if rate > worst.0 {
                    worst = (rate, format!("{} near q = {q:?}", model.muscles[m].name));
                }
                assert!(
                    rate < 0.1,
                    "{}: length jumps by {:.3e} m near q = {q:?}",
                    model.muscles[m].name,
                    (l1 - l0).abs()
                );
            }
            prev = now;
        }
    }
    eprintln!(
        "largest |dL| / |dq|_1 between steps: {:.4} m ({})",
        worst.0, worst.1
    );
}
