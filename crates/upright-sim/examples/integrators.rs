//! Measures the integrator choice: the sitting free fall of the healthy model by the
//! crate's Rosenbrock method and by an explicit embedded Runge-Kutta method
//! (Dormand-Prince 5(4)) at the same tolerances and rest criterion.
//!
//! Run: `cargo run --release -p upright-sim --example integrators`.

use std::path::PathBuf;
use std::time::Instant;
use upright_model::{read_file, ReadOptions};
use upright_sim::lift::lift_clear;
use upright_sim::ode::{Dynamics, Ode};
use upright_sim::{simulate, ContactSelection, Setup, SimOptions, System};

const A: [[f64; 6]; 6] = [
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const C: [f64; 6] = [0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const E: [f64; 7] = [
    35.0 / 384.0 - 5179.0 / 57600.0,
    0.0,
    500.0 / 1113.0 - 7571.0 / 16695.0,
    125.0 / 192.0 - 393.0 / 640.0,
    -2187.0 / 6784.0 + 92097.0 / 339200.0,
    11.0 / 84.0 - 187.0 / 2100.0,
    -1.0 / 40.0,
];

/// Dormand-Prince to rest: (steps, rejected, evaluations, final y).
fn dopri(ode: &mut impl Ode, y0: Vec<f64>, opts: &SimOptions) -> Option<(usize, usize, Vec<f64>)> {
    let n = y0.len();
    let (mut t, mut y, mut h) = (0.0, y0, opts.initial_step);
    let mut k0 = ode.rhs(t, &y)?;
    let (mut steps, mut rejected, mut since) = (0, 0, None::<f64>);
    let tol = opts.tolerance;
    while t < opts.time_limit {
        let mut k = vec![k0.clone()];
        for (s, a) in A.iter().enumerate() {
            let ys: Vec<f64> = (0..n)
                .map(|i| y[i] + h * (0..=s).map(|j| a[j] * k[j][i]).sum::<f64>())
                .collect();
            k.push(ode.rhs(t + C[s] * h, &ys)?);
        }
        let y1: Vec<f64> = (0..n)
            .map(|i| y[i] + h * (0..6).map(|j| A[5][j] * k[j][i]).sum::<f64>())
            .collect();
        let err = (0..n)
            .map(|i| {
                let e = h * (0..7).map(|j| E[j] * k[j][i]).sum::<f64>();
                (e / (tol.atol + tol.rtol * y[i].abs().max(y1[i].abs()))).abs()
            })
            .fold(0.0, f64::max);
        let fac = (0.9 * err.powf(-0.2)).clamp(0.2, 5.0);
        if err <= 1.0 {
            t += h;
            y = y1;
            k0 = k.swap_remove(6);
            steps += 1;
            let vmax = y[n / 2..].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            if vmax < 1e-5 {
                if t - *since.get_or_insert(t) >= 0.1 {
                    return Some((steps, rejected, y));
                }
            } else {
                since = None;
            }
        } else {
            rejected += 1;
        }
        h = (h * fac).min(opts.max_step);
    }
    None
}

fn main() {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "sts_healthy_planar.osim".into());
    let rtol: f64 = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1e-4);
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../models")
        .join(&name);
    let Ok(m) = read_file(&path, ReadOptions::default()) else {
        eprintln!("cannot read {}", path.display());
        return;
    };
    let stand = std::env::args().nth(3).is_some_and(|s| s == "stand");
    let sit = [
        ("lumbar", -35.0),
        ("hip_flexion_l", 60.0),
        ("hip_flexion_r", 60.0),
        ("knee_angle_l", -85.0),
        ("knee_angle_r", -85.0),
    ];
    // Healthy model standing at the seed's locks: ankles at 0 (see the crate's tests).
    let standing = [
        ("lumbar", -10.0),
        ("hip_flexion_l", 0.0),
        ("hip_flexion_r", 0.0),
        ("knee_angle_l", 0.0),
        ("knee_angle_r", 0.0),
        ("ankle_angle_l", 0.0),
        ("ankle_angle_r", 0.0),
    ];
    let chosen: &[(&str, f64)] = if stand { &standing } else { &sit };
    let locks: Vec<(String, f64)> = chosen
        .iter()
        .map(|(n, d)| (n.to_string(), f64::to_radians(*d)))
        .collect();
    let setup = Setup {
        locks,
        contacts: ContactSelection::Only(if stand {
            vec!["ground".into()]
        } else {
            vec!["seat".into(), "ground".into()]
        }),
        ..Setup::default()
    };
    let Ok(sys) = System::new(m.clone(), &setup) else {
        return;
    };
    let nf = sys.nfree();
    let mut guess = m.default_q();
    if stand {
        // Feet flat: the sole's heel-forefoot line rises 3.76° towards the toes.
        guess[0] = (-3.76_f64).to_radians();
    }
    let (q, _, _) = sys.fill(0.0, &sys.free_part(&guess), &vec![0.0; nf], &vec![0.0; nf]);
    let Ok(start) = lift_clear(&sys, &q, 0.005) else {
        return;
    };
    let qf = sys.free_part(&start);
    let mut opts = SimOptions::default();
    opts.tolerance.rtol = rtol;
    opts.tolerance.atol = rtol * 1e-2;
    println!(
        "{name}, {} free fall, rtol {rtol:.0e}, atol {:.0e}",
        if stand { "standing" } else { "sitting" },
        opts.tolerance.atol
    );
    let t = Instant::now();
    let ros = simulate(&sys, 0.0, &qf, &vec![0.0; nf], &opts, &mut |_| {});
    let t_ros = t.elapsed().as_secs_f64();
    if let Ok(o) = &ros {
        println!(
            "Rosenbrock (ode23s triple): {} steps, {} rejected, {} f + {} Jacobians, {:.1} ms",
            o.steps,
            o.rejected,
            o.evaluations,
            o.jacobians,
            t_ros * 1e3
        );
    }
    let mut dy = Dynamics::new(&sys);
    let mut y0 = qf.clone();
    y0.extend(vec![0.0; nf]);
    let t = Instant::now();
    let dp = dopri(&mut dy, y0, &opts);
    let t_dp = t.elapsed().as_secs_f64();
    match (dp, &ros) {
        (Some((steps, rej, y)), Ok(o)) => {
            let d = sys
                .free_part(&o.q)
                .iter()
                .zip(&y)
                .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
            println!(
                "Dormand-Prince 5(4):        {steps} steps, {rej} rejected, {} f, {:.1} ms \
                 (final postures differ by {d:.1e})",
                dy.rhs_count,
                t_dp * 1e3
            );
        }
        _ => println!("Dormand-Prince 5(4) did not reach rest"),
    }
}
