//! A sphere dropped on a half-space rests at the indentation where the model's contact
//! force (the smooth Hertz law) equals its weight, by free fall and by the static solve.

mod common;

use upright_model::math::Vec3;
use upright_model::Model;
use upright_sim::{equilibrium_model, ContactSelection, EquilibriumOptions, Method};

const MASS: f64 = 10.0;
use common::RADIUS;

/// Indentation at which the model's own contact law, at rest, carries the weight
/// (bisection on the law; it is monotonic in the indentation).
fn analytic_indentation(m: &Model) -> f64 {
    let law = m.contacts[0].law;
    let weight = MASS * 9.80665;
    let up_force = |d: f64| {
        let f = law.force(
            RADIUS,
            Vec3::new(0.0, RADIUS - d, 0.0),
            Vec3::new(0.0, -1.0, 0.0),
            Vec3::zero(),
            |_| Vec3::zero(),
            m.friction,
        );
        f.normal.y
    };
    let (mut lo, mut hi) = (0.0, RADIUS);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if up_force(mid) < weight {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // Closed form with the switch tanh(300 d) taken as 1 (0.5 % off at 9 mm):
    // (4/3) k sqrt(R k) (d² + cf)^(3/4) = m g, k = E^(2/3)/2.
    let k = 0.5 * law.stiffness.powf(2.0 / 3.0);
    let c = 4.0 / 3.0 * k * (RADIUS * k).sqrt();
    let hertz = ((weight / c).powf(4.0 / 3.0) - law.constant_contact_force).sqrt();
    assert!(
        (lo - hertz).abs() < 0.005 * hertz,
        "smooth {lo} vs Hertz {hertz}"
    );
    0.5 * (lo + hi)
}

#[test]
fn rests_where_hertz_force_equals_weight() {
    let m = common::ball(MASS);
    let d = analytic_indentation(&m);
    let r = equilibrium_model(
        m,
        &[],
        &ContactSelection::All,
        Method::Both,
        &EquilibriumOptions::default(),
        None,
        &mut |_| {},
    );
    let r = match r {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(r.runs.len(), 2);
    for run in &r.runs {
        let y = run.coordinates["y"];
        let got = RADIUS - y;
        assert!(
            (got - d).abs() < 1e-6,
            "{}: indentation {got} vs analytic {d}",
            run.method
        );
        let f = run.contact_forces["S"];
        assert!(
            (f[1] - MASS * 9.80665).abs() < 1e-3 * MASS * 9.80665,
            "{f:?}"
        );
    }
    assert!(r.max_coordinate_difference.is_some_and(|x| x < 1e-6));
}
