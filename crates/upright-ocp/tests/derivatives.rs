//! Exact derivatives against central differences, on a problem with nonlinear dynamics,
//! time dependence, a parameter, path constraints, free final time, endpoint costs and
//! endpoint constraints, for every scheme.

use upright_ocp::{
    Bounds, Derivatives, Endpoints, MidpointControls, Nlp, Ocp, OcpFunctions, OcpSpec, Point,
    Scalar, Scheme, Transcription, TranscriptionSettings,
};

#[derive(Clone, Copy)]
struct Rocket;

impl OcpFunctions for Rocket {
    fn dynamics<S: Scalar>(&self, p: &Point<'_, S>, xdot: &mut [S]) {
        let (h, v, m) = (p.x[0], p.x[1], p.x[2]);
        let u = p.u[0];
        xdot[0] = v;
        xdot[1] = (u - p.p[0] * v * v * (-h).exp()) / m - h.sin() + p.t.cos() * p.u[1];
        xdot[2] = -u * 0.5 - p.u[1] * p.u[1] * m;
    }
    fn path_constraints<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        out[0] = p.u[0] * p.x[1] + p.x[0] * p.x[0] * p.x[2];
        out[1] = (p.x[1] * p.t).sin() + p.p[0] * p.u[1];
    }
    fn integrands<S: Scalar>(&self, p: &Point<'_, S>, out: &mut [S]) {
        out[0] = p.u[0] * p.u[0] + p.x[0].sin() * p.x[1];
        out[1] = p.u[1] * p.u[1] * p.t;
    }
    fn endpoint_costs<S: Scalar>(&self, e: &Endpoints<'_, S>, out: &mut [S]) {
        out[0] = e.tf * e.tf + e.xf[0] * e.x0[1];
    }
    fn endpoint_constraints<S: Scalar>(&self, e: &Endpoints<'_, S>, out: &mut [S]) {
        out[0] = e.xf[1] * e.p[0] + e.x0[2] * e.uf[0] + e.t0;
        out[1] = e.xf[2].exp() * e.u0[1];
    }
}

fn spec(free_t0: bool) -> OcpSpec {
    let mut s = OcpSpec::new(0.0, 2.0)
        .state("h", Bounds::free())
        .state("v", Bounds::free())
        .state("m", Bounds::new(0.1, 10.0))
        .control("thrust", Bounds::new(0.0, 2.0))
        .control("steer", Bounds::free())
        .parameter("drag", Bounds::new(0.0, 1.0))
        .free_final_time(Bounds::new(0.5, 5.0))
        .path_constraint("power", Bounds::new(-5.0, 5.0))
        .path_constraint("wobble", Bounds::new(-1.0, 1.0))
        .endpoint_constraint("mix", Bounds::fixed(0.3))
        .endpoint_constraint("mass", Bounds::new(0.0, 4.0))
        .integral_cost("effort", 1.3)
        .integral_cost("steering", 0.4)
        .endpoint_cost("time", 0.7);
    if free_t0 {
        s.initial_time = Bounds::new(-1.0, 0.4);
    }
    s
}

/// A small deterministic generator in [-1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

fn random_point(t: &Transcription<Rocket>, rng: &mut Lcg) -> Vec<f64> {
    let n = Nlp::num_variables(t);
    let (mut lo, mut hi) = (vec![0.0; n], vec![0.0; n]);
    t.variable_bounds(&mut lo, &mut hi);
    (0..n)
        .map(|i| {
            let r = 0.5 + 0.4 * rng.next();
            if lo[i].is_finite() && hi[i].is_finite() {
                lo[i] + r * (hi[i] - lo[i])
            } else {
                rng.next()
            }
        })
        .collect()
}

fn grad_lagrangian(t: &Transcription<Rocket>, x: &[f64], sigma: f64, lambda: &[f64]) -> Vec<f64> {
    let n = Nlp::num_variables(t);
    let mut g = vec![0.0; n];
    assert!(t.gradient(x, &mut g));
    let (r, c) = t.jacobian_structure();
    let mut v = vec![0.0; r.len()];
    assert!(t.jacobian_values(x, &mut v));
    let mut out: Vec<f64> = g.iter().map(|gi| sigma * gi).collect();
    for k in 0..r.len() {
        out[c[k]] += lambda[r[k]] * v[k];
    }
    out
}

fn check(scheme: Scheme, midpoints: MidpointControls, path_at_mid: bool, free_t0: bool) {
    for mode in [Derivatives::Duals, Derivatives::Tape] {
        check_mode(scheme, midpoints, path_at_mid, free_t0, false, mode);
    }
}

fn check_with(
    scheme: Scheme,
    midpoints: MidpointControls,
    path_at_mid: bool,
    free_t0: bool,
    sparse: bool,
) -> usize {
    let mode = TranscriptionSettings::new(scheme, 3).derivatives;
    check_mode(scheme, midpoints, path_at_mid, free_t0, sparse, mode)
}

fn check_mode(
    scheme: Scheme,
    midpoints: MidpointControls,
    path_at_mid: bool,
    free_t0: bool,
    sparse: bool,
    mode: Derivatives,
) -> usize {
    let mut ts = TranscriptionSettings::new(scheme, 3);
    ts.sparse_local_patterns = sparse;
    ts.derivatives = mode;
    ts.mesh = upright_ocp::Mesh::Fractions(vec![0.0, 0.2, 0.65, 1.0]);
    ts.midpoint_controls = midpoints;
    ts.path_constraints_at_midpoints = path_at_mid;
    let t = Transcription::new(Ocp::new(spec(free_t0), Rocket).unwrap(), ts).unwrap();
    let n = Nlp::num_variables(&t);
    let m = Nlp::num_constraints(&t);
    let mut rng = Lcg(42);
    let x = random_point(&t, &mut rng);
    let lambda: Vec<f64> = (0..m).map(|_| rng.next()).collect();
    let sigma = 0.7;
    let h = 1e-6;
    let label = format!(
        "{scheme:?} {midpoints:?} mid-path {path_at_mid} free-t0 {free_t0} sparse {sparse} \
         {mode:?}"
    );

    // Gradient.
    let mut g = vec![0.0; n];
    assert!(t.gradient(&x, &mut g));
    for i in 0..n {
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[i] += h;
        xm[i] -= h;
        let fd = (t.objective(&xp).unwrap() - t.objective(&xm).unwrap()) / (2.0 * h);
        assert!(
            (fd - g[i]).abs() < 1e-6 * (1.0 + fd.abs()),
            "{label}: gradient {i}: {} vs fd {fd}",
            g[i]
        );
    }

    // Jacobian.
    let (rows, cols) = t.jacobian_structure();
    let mut seen = std::collections::HashSet::new();
    for k in 0..rows.len() {
        assert!(
            seen.insert((rows[k], cols[k])),
            "{label}: duplicate Jacobian entry"
        );
    }
    let mut vals = vec![0.0; rows.len()];
    assert!(t.jacobian_values(&x, &mut vals));
    let mut dense = vec![0.0; m * n];
    for k in 0..rows.len() {
        dense[rows[k] * n + cols[k]] = vals[k];
    }
    for i in 0..n {
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[i] += h;
        xm[i] -= h;
        let (mut gp, mut gm) = (vec![0.0; m], vec![0.0; m]);
        assert!(t.constraints(&xp, &mut gp) && t.constraints(&xm, &mut gm));
        for r in 0..m {
            let fd = (gp[r] - gm[r]) / (2.0 * h);
            let an = dense[r * n + i];
            assert!(
                (fd - an).abs() < 1e-6 * (1.0 + fd.abs()),
                "{label}: Jacobian ({r}, {i}): {an} vs fd {fd}"
            );
        }
    }

    // Hessian of the Lagrangian.
    let (hr, hc) = t.hessian_structure();
    let mut hv = vec![0.0; hr.len()];
    assert!(t.hessian_values(&x, sigma, &lambda, &mut hv));
    let mut hd = vec![0.0; n * n];
    for k in 0..hr.len() {
        assert!(hr[k] >= hc[k], "{label}: Hessian entry above the diagonal");
        hd[hr[k] * n + hc[k]] = hv[k];
        hd[hc[k] * n + hr[k]] = hv[k];
    }
    for i in 0..n {
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[i] += h;
        xm[i] -= h;
        let gp = grad_lagrangian(&t, &xp, sigma, &lambda);
        let gm = grad_lagrangian(&t, &xm, sigma, &lambda);
        for j in 0..n {
            let fd = (gp[j] - gm[j]) / (2.0 * h);
            let an = hd[j * n + i];
            assert!(
                (fd - an).abs() < 1e-5 * (1.0 + fd.abs()),
                "{label}: Hessian ({j}, {i}): {an} vs fd {fd}"
            );
        }
    }
    rows.len() + hr.len()
}

/// With sparse local patterns every derivative still matches central differences (an
/// entry left out of the pattern would read as zero), with fewer structural nonzeros.
#[test]
fn derivatives_with_sparse_local_patterns() {
    for (scheme, mid) in [
        (Scheme::HermiteSimpson, MidpointControls::Free),
        (Scheme::HermiteSimpson, MidpointControls::Interpolated),
        (Scheme::Trapezoidal, MidpointControls::Interpolated),
    ] {
        for free_t0 in [false, true] {
            let dense = check_with(scheme, mid, true, free_t0, false);
            let sparse = check_with(scheme, mid, true, free_t0, true);
            assert!(sparse < dense, "{scheme:?}: {sparse} vs {dense} nonzeros");
        }
    }
}

#[test]
fn derivatives_euler() {
    check(Scheme::Euler, MidpointControls::Interpolated, false, false);
    check(Scheme::Euler, MidpointControls::Interpolated, false, true);
}

#[test]
fn derivatives_trapezoidal() {
    check(
        Scheme::Trapezoidal,
        MidpointControls::Interpolated,
        false,
        false,
    );
    check(
        Scheme::Trapezoidal,
        MidpointControls::Interpolated,
        false,
        true,
    );
}

#[test]
fn derivatives_hermite_simpson() {
    for mid in [MidpointControls::Interpolated, MidpointControls::Free] {
        for path in [false, true] {
            check(Scheme::HermiteSimpson, mid, path, false);
        }
    }
    check(Scheme::HermiteSimpson, MidpointControls::Free, true, true);
}

/// The largest relative difference between the Hessians of the Lagrangian computed on a
/// tape and in dual numbers, at three random points and multipliers.
fn tape_against_duals<F: OcpFunctions + Clone>(
    spec: &OcpSpec,
    functions: &F,
    ts: &TranscriptionSettings,
    rng: &mut Lcg,
) -> f64 {
    let make = |mode| {
        let mut ts = ts.clone();
        ts.derivatives = mode;
        Transcription::new(Ocp::new(spec.clone(), functions.clone()).unwrap(), ts).unwrap()
    };
    let (tape, duals) = (make(Derivatives::Tape), make(Derivatives::Duals));
    let (n, m) = (Nlp::num_variables(&tape), Nlp::num_constraints(&tape));
    let (mut lo, mut hi) = (vec![0.0; n], vec![0.0; n]);
    tape.variable_bounds(&mut lo, &mut hi);
    let mut worst = 0.0_f64;
    for _ in 0..3 {
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let r = 0.5 + 0.4 * rng.next();
                if lo[i].is_finite() && hi[i].is_finite() {
                    lo[i] + r * (hi[i] - lo[i])
                } else {
                    2.0 * rng.next()
                }
            })
            .collect();
        let lambda: Vec<f64> = (0..m).map(|_| rng.next()).collect();
        let sigma = 0.5 + rng.next().abs();
        let nh = tape.hessian_structure().0.len();
        let (mut a, mut b) = (vec![0.0; nh], vec![0.0; nh]);
        assert!(tape.hessian_values(&x, sigma, &lambda, &mut a));
        assert!(duals.hessian_values(&x, sigma, &lambda, &mut b));
        for (x, y) in a.iter().zip(&b) {
            worst = worst.max((x - y).abs() / (1.0 + y.abs()));
        }
    }
    worst
}

/// Both ways of computing second derivatives give the same Hessian to rounding, on the
/// problem above (every scheme, free initial time or not) and on the small problems of
/// the crate.
#[test]
fn tape_and_dual_hessians_agree() {
    use upright_ocp::problems::{cart_pole, ioc_lower};
    let mut rng = Lcg(7);
    for scheme in [Scheme::Euler, Scheme::Trapezoidal, Scheme::HermiteSimpson] {
        for free_t0 in [false, true] {
            let mut ts = TranscriptionSettings::new(scheme, 4);
            ts.path_constraints_at_midpoints = true;
            let d = tape_against_duals(&spec(free_t0), &Rocket, &ts, &mut rng);
            assert!(d < 1e-10, "rocket {scheme:?} free-t0 {free_t0}: {d:e}");
        }
    }
    let ts = TranscriptionSettings::new(Scheme::HermiteSimpson, 5);
    let d = tape_against_duals(
        &cart_pole::spec(20.0),
        &cart_pole::CartPole::default(),
        &ts,
        &mut rng,
    );
    assert!(d < 1e-10, "cart-pole: {d:e}");
    let w = [1.0, 2.0, 0.5, 0.1];
    let d = tape_against_duals(&ioc_lower::spec(w), &ioc_lower::IocLower, &ts, &mut rng);
    assert!(d < 1e-10, "ioc lower level: {d:e}");
}
