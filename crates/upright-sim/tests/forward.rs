//! Forward simulation: free flight against the closed form, actuator controls,
//! prescribed coordinates, locks, the time limit and a sphere through the floor.

mod common;

use upright_model::function::{Constant, Function, Linear};
use upright_sim::{
    simulate, ContactSelection, Control, Prescribed, Setup, SimError, SimOptions, StopReason,
    System,
};

const G: f64 = 9.80665;

fn system(mass: f64, setup: &Setup) -> System {
    System::new(common::ball(mass), setup).unwrap_or_else(|e| panic!("{e}"))
}

fn run(sys: &System, q: &[f64], u: &[f64], opts: &SimOptions) -> upright_sim::Outcome {
    simulate(sys, 0.0, q, u, opts, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn free_flight_is_a_parabola() {
    let sys = system(
        2.0,
        &Setup {
            contacts: ContactSelection::Only(Vec::new()),
            ..Setup::default()
        },
    );
    let opts = SimOptions {
        time_limit: 0.5,
        rest: None,
        ..SimOptions::default()
    };
    let o = run(&sys, &[0.0, 0.0, 1.0], &[0.0, 0.3, 0.0], &opts);
    assert_eq!(o.reason, StopReason::TimeLimit);
    assert!((o.time - 0.5).abs() < 1e-12);
    let y = 1.0 - 0.5 * G * 0.25;
    assert!((o.q[2] - y).abs() < 1e-9, "y {} vs {y}", o.q[2]);
    assert!((o.u[2] + G * 0.5).abs() < 1e-9);
    assert!((o.q[1] - 0.15).abs() < 1e-9);
    assert!(o.trajectory.times.len() == o.steps + 1);
}

#[test]
fn a_control_equal_to_the_weight_holds_the_ball() {
    let mass = 3.0;
    let sys = system(
        mass,
        &Setup {
            contacts: ContactSelection::Only(Vec::new()),
            controls: vec![Control {
                actuator: "lift".into(),
                function: Function::Constant(Constant { value: mass * G }),
            }],
            ..Setup::default()
        },
    );
    let o = run(&sys, &[0.0, 0.0, 1.0], &[0.0; 3], &SimOptions::default());
    assert_eq!(o.reason, StopReason::AtRest);
    assert!((o.q[2] - 1.0).abs() < 1e-9);
}

#[test]
fn prescribed_and_locked_coordinates_follow_their_values() {
    let sys = system(
        1.0,
        &Setup {
            contacts: ContactSelection::Only(Vec::new()),
            locks: vec![("tilt".into(), 0.25)],
            prescribed: vec![Prescribed {
                coordinate: "x".into(),
                function: Function::Linear(Linear {
                    slope: 0.2,
                    intercept: -0.1,
                }),
            }],
            ..Setup::default()
        },
    );
    assert_eq!(sys.free_names(), vec!["y".to_string()]);
    let opts = SimOptions {
        time_limit: 0.4,
        rest: None,
        ..SimOptions::default()
    };
    let o = run(&sys, &[1.0], &[0.0], &opts);
    assert!((o.q[0] - 0.25).abs() < 1e-15 && o.u[0] == 0.0);
    assert!((o.q[1] - (0.2 * 0.4 - 0.1)).abs() < 1e-12);
    assert!((o.u[1] - 0.2).abs() < 1e-12);
    assert!((o.q[2] - (1.0 - 0.5 * G * 0.16)).abs() < 1e-9);
}

#[test]
fn a_crushing_weight_falls_through_the_floor() {
    let sys = system(1e5, &Setup::default());
    let r = simulate(
        &sys,
        0.0,
        &[0.0, 0.0, 0.06],
        &[0.0; 3],
        &SimOptions::default(),
        &mut |_| {},
    );
    match r {
        Err(SimError::FellThrough { sphere, .. }) => assert_eq!(sphere, "S"),
        other => panic!("expected FellThrough, got {other:?}"),
    }
}

#[test]
fn bad_names_are_clear_errors() {
    let bad = |setup: Setup, needle: &str| match System::new(common::ball(1.0), &setup) {
        Err(e) => {
            let s = e.to_string();
            assert!(s.contains("ball.osim") && s.contains(needle), "{s}");
        }
        Ok(_) => panic!("accepted {needle}"),
    };
    bad(
        Setup {
            locks: vec![("knee".into(), 0.0)],
            ..Setup::default()
        },
        "knee",
    );
    bad(
        Setup {
            locks: vec![("y".into(), f64::NAN)],
            ..Setup::default()
        },
        "not finite",
    );
    bad(
        Setup {
            contacts: ContactSelection::Only(vec!["seat".into()]),
            ..Setup::default()
        },
        "seat",
    );
    bad(
        Setup {
            locks: vec![("y".into(), 0.0), ("y".into(), 1.0)],
            ..Setup::default()
        },
        "already locked",
    );
}
