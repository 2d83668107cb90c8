//! De Groote-Fregly 2016 muscles against OpenSim 4.6 itself: fixtures made by
//! `tools/opensim-reference/make_muscle_fixtures.py` (see that script for what they hold).
//!
//! - Every DGF property upright reads (or converts from Millard muscles, as Moco's
//!   `replaceMuscles`) equals OpenSim's exactly.
//! - At OpenSim's muscle-tendon length and lengthening speed (so these tests do not
//!   depend on upright's paths) and the activation, normalised tendon force and
//!   derivative the script set, every output agrees to [`RTOL`] relative, in rigid,
//!   explicit and implicit tendon modes, with the study-style changes of each variant.
//! - da/dt agrees to [`RTOL`] relative at random excitations and activations.
//! - The equilibrium normalised tendon force agrees with `computeInitialFiberEquilibrium`
//!   to [`RTOL`], and where OpenSim finds none upright finds none.
//!
//! Relative errors are taken against `max(|OpenSim's value|, floor)`, the floor being a
//! tiny scale per quantity (1e-9 of the maximum isometric force for forces, 1e-9 of the
//! optimal fibre length or speed for lengths and velocities, 1e-9 for dimensionless
//! values and 1e-9 1/s for rates; for the equilibrium residual, a difference of two
//! normalised forces, the normalised tendon force) so that values that are zero in exact
//! arithmetic are compared on a meaningful scale.

mod common;

use serde_json::Value;
use std::collections::BTreeMap;
use upright_model::muscle::{DeGrooteFregly, MuscleOutputs, MuscleState, TendonDynamicsMode};
use upright_model::{read_file, Model, ReadOptions};

const RTOL: f64 = 1e-6;

fn load(fixture: &str) -> Option<(Model, Value)> {
    let path = common::fixtures().join(fixture);
    let data: Value = serde_json::from_str(&std::fs::read_to_string(&path).expect("fixture"))
        .expect("fixture JSON");
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let model_path = repo.join(data["source"].as_str().expect("source"));
    if !model_path.exists() {
        eprintln!(
            "\n*** SKIPPED {fixture}: {} not found ***\n",
            model_path.display()
        );
        return None;
    }
    let model = read_file(&model_path, ReadOptions::default()).expect("model loads");
    Some((model, data))
}

fn f(v: &Value) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("number expected, got {v}"))
}

/// The DGF properties of every muscle of the model, converted if the fixture says so.
fn dgf_of(model: &Model, data: &Value) -> BTreeMap<String, DeGrooteFregly> {
    let convert = data["converted_with_replace_muscles"]
        .as_bool()
        .expect("flag");
    model
        .muscles
        .iter()
        .map(|m| {
            let d = m.de_groote_fregly(convert).expect("DGF properties");
            (m.name.clone(), d.clone())
        })
        .collect()
}

fn check_properties(model: &Model, data: &Value) {
    let ours = dgf_of(model, data);
    let theirs = data["muscles"].as_object().expect("muscles");
    assert_eq!(ours.len(), theirs.len(), "number of muscles");
    for (name, p) in theirs {
        let d = &ours[name];
        let json = serde_json::to_value(d).expect("serialise");
        for (key, v) in p.as_object().expect("properties") {
            let mine = &json[key];
            match key.as_str() {
                "tendon_compliance_dynamics_mode" => {
                    assert_eq!(
                        d.tendon_compliance_dynamics_mode.as_str(),
                        v.as_str().expect("mode"),
                        "{name}.{key}"
                    )
                }
                _ if v.is_boolean() => assert_eq!(mine, v, "{name}.{key}"),
                _ => assert_eq!(f(mine), f(v), "{name}.{key}"),
            }
        }
    }
}

/// The variant's settings applied as a study would.
fn apply(d: &mut DeGrooteFregly, name: &str, settings: &Value) {
    if let Some(b) = settings["ignore_tendon_compliance"].as_bool() {
        d.ignore_tendon_compliance = b;
    }
    match settings["tendon_compliance_dynamics_mode"].as_str() {
        Some("explicit") => d.tendon_compliance_dynamics_mode = TendonDynamicsMode::Explicit,
        Some("implicit") => d.tendon_compliance_dynamics_mode = TendonDynamicsMode::Implicit,
        Some(other) => panic!("mode {other}"),
        None => {}
    }
    if let Some(s) = settings["max_isometric_force_scale"].as_f64() {
        d.max_isometric_force *= s;
    }
    if let Some(s) = settings["active_force_width_scale"].as_f64() {
        d.active_force_width_scale = s;
    }
    if let Some(list) = settings["ignore_passive_fiber_force"].as_array() {
        if list.iter().any(|v| v.as_str() == Some(name)) {
            d.ignore_passive_fiber_force = true;
        }
    }
    d.validate().expect("valid after the variant's changes");
}

/// One output column: its value and the floor of its relative error.
fn column(o: &MuscleOutputs<f64>, d: &DeGrooteFregly, key: &str) -> Option<(f64, f64)> {
    let force = 1e-9 * d.max_isometric_force;
    let length = 1e-9 * d.optimal_fiber_length;
    let speed = 1e-9 * d.max_contraction_speed();
    Some(match key {
        "tendon_force" => (o.tendon_force, force),
        "normalized_tendon_force" => (o.normalized_tendon_force, 1e-9),
        "tendon_length" => (o.tendon_length, length),
        "fiber_length" => (o.fiber_length, length),
        "normalized_fiber_length" => (o.normalized_fiber_length, 1e-9),
        "fiber_velocity" => (o.fiber_velocity, speed),
        "normalized_fiber_velocity" => (o.normalized_fiber_velocity, 1e-9),
        "pennation_angle" => (o.pennation_angle, 1e-9),
        "active_force_length_multiplier" => (o.active_force_length_multiplier, 1e-9),
        "passive_force_multiplier" => (o.passive_force_multiplier, 1e-9),
        "force_velocity_multiplier" => (o.force_velocity_multiplier, 1e-9),
        "active_fiber_force" => (o.active_fiber_force, force),
        "passive_fiber_force" => (o.passive_fiber_force, force),
        "passive_fiber_elastic_force" => (o.passive_fiber_elastic_force, force),
        "passive_fiber_damping_force" => (o.passive_fiber_damping_force, force),
        "fiber_force" => (o.fiber_force, force),
        "normalized_tendon_force_derivative" => (o.normalized_tendon_force_derivative, 1e-9),
        // A difference of two normalised forces: on the scale of the tendon force.
        "equilibrium_residual" => (
            o.equilibrium_residual,
            o.normalized_tendon_force.abs().max(1e-9),
        ),
        _ => return None,
    })
}

#[derive(Default)]
struct Worst(BTreeMap<String, (f64, String)>);

impl Worst {
    fn note(&mut self, key: &str, err: f64, at: impl FnOnce() -> String) {
        let e = self
            .0
            .entry(key.to_string())
            .or_insert((0.0, String::new()));
        if err > e.0 || e.1.is_empty() {
            *e = (err, at());
        }
    }

    fn print_and_check(&self, fixture: &str) {
        eprintln!("{fixture}: worst relative errors vs OpenSim");
        for (k, (e, at)) in &self.0 {
            eprintln!("  {k:36} {e:9.2e}  ({at})");
        }
        let bad: Vec<_> = self
            .0
            .iter()
            .filter(|(_, (e, _))| e.is_nan() || *e > RTOL)
            .collect();
        assert!(bad.is_empty(), "{fixture}: above {RTOL:e}: {bad:?}");
    }
}

fn compare(fixture: &str) {
    let Some((model, data)) = load(fixture) else {
        return;
    };
    check_properties(&model, &data);
    let base = dgf_of(&model, &data);
    let columns: Vec<&str> = data["columns"]
        .as_array()
        .expect("columns")
        .iter()
        .map(|c| c.as_str().expect("name"))
        .collect();
    let mut worst = Worst::default();
    let mut modes = std::collections::BTreeSet::new();
    let mut no_equilibrium = 0;
    for variant in data["variants"].as_array().expect("variants") {
        let vname = variant["name"].as_str().expect("name");
        let mut count = 0;
        let samples = variant["samples"].as_object().expect("samples");
        for (mname, rows) in samples {
            let n = rows.as_array().expect("rows").len();
            assert!(n >= 25, "{fixture}/{vname}/{mname}: only {n} samples");
            let mut d = base[mname].clone();
            apply(&mut d, mname, &variant["settings"]);
            modes.insert(format!("{:?}", d.tendon()));
            for (k, row) in rows.as_array().expect("rows").iter().enumerate() {
                // null (no equilibrium found by OpenSim) becomes NaN.
                let r: Vec<f64> = row
                    .as_array()
                    .expect("row")
                    .iter()
                    .map(|v| if v.is_null() { f64::NAN } else { f(v) })
                    .collect();
                let state = MuscleState {
                    length: r[0],
                    lengthening_speed: r[1],
                    activation: r[2],
                    normalized_tendon_force: r[3],
                    normalized_tendon_force_derivative: r[4],
                };
                let o = d.outputs(&state);
                for (c, &key) in columns.iter().enumerate().skip(5) {
                    if d.ignore_tendon_compliance
                        && matches!(
                            key,
                            "equilibrium_residual" | "equilibrium_normalized_tendon_force"
                        )
                    {
                        continue; // not defined for a rigid tendon
                    }
                    if key == "equilibrium_normalized_tendon_force" {
                        let ours = d.equilibrium_normalized_tendon_force(
                            state.length,
                            state.lengthening_speed,
                            state.activation,
                        );
                        let theirs = r[c];
                        if theirs.is_nan() {
                            assert_eq!(ours, None, "{vname}/{mname} sample {k}: equilibrium");
                            no_equilibrium += 1;
                            continue;
                        }
                        let ours = ours.unwrap_or_else(|| {
                            panic!("{vname}/{mname} sample {k}: no equilibrium, OpenSim {theirs}")
                        });
                        let err = (ours - theirs).abs() / theirs.abs().max(1e-9);
                        worst.note(key, err, || {
                            format!("{vname}/{mname} sample {k}: ours {ours:e}, OpenSim {theirs:e}")
                        });
                        continue;
                    }
                    let (ours, floor) =
                        column(&o, &d, key).unwrap_or_else(|| panic!("column {key}"));
                    let theirs = r[c];
                    let err = (ours - theirs).abs() / theirs.abs().max(floor);
                    worst.note(key, err, || {
                        format!("{vname}/{mname} sample {k}: ours {ours:e}, OpenSim {theirs:e}")
                    });
                }
                count += 1;
            }
        }
        let poses = data["poses"].as_u64().expect("poses") as usize;
        assert!(poses >= 50, "{fixture}: {poses} poses");
        assert!(
            count * 10 >= poses * samples.len() * 7,
            "{fixture}/{vname}: only {count} samples"
        );
    }
    assert_eq!(modes.len(), 3, "{fixture}: tendon models covered {modes:?}");
    eprintln!(
        "{fixture}: {no_equilibrium} samples without equilibrium in both OpenSim and upright"
    );
    for table in data["activation"].as_array().expect("activation") {
        let b = f(&table["smoothing"]);
        for (mname, rows) in table["samples"].as_object().expect("samples") {
            let mut d = base[mname].clone();
            d.activation_dynamics_smoothing = b;
            for row in rows.as_array().expect("rows") {
                let r: Vec<f64> = row.as_array().expect("row").iter().map(f).collect();
                let ours = d.activation_derivative(r[0], r[1]);
                let err = (ours - r[2]).abs() / r[2].abs().max(1e-9);
                worst.note(&format!("activation_derivative b={b}"), err, || {
                    format!(
                        "{mname} e {} a {}: ours {ours:e}, OpenSim {:e}",
                        r[0], r[1], r[2]
                    )
                });
            }
        }
    }
    worst.print_and_check(fixture);
}

#[test]
fn gait_dgf_muscles_match_opensim() {
    compare("muscles_2D_gait.json");
}

#[test]
fn squat_millard_muscles_converted_match_opensim() {
    compare("muscles_squatToStand_3dof9musc.json");
}

#[test]
fn thelen_and_millard_conversions_match_opensim() {
    compare("muscles_converted_muscles.json");
}

/// The squat model's Millard muscles are not DGF muscles unless conversion is asked for.
#[test]
fn conversion_must_be_asked_for() {
    let Some(dir) = common::shared_models() else {
        return;
    };
    let model = read_file(
        dir.join("squatToStand_3dof9musc.osim"),
        ReadOptions::default(),
    )
    .expect("model loads");
    let m = &model.muscles[0];
    match m.de_groote_fregly(false) {
        Err(e @ upright_model::ModelError::NotConverted { .. }) => {
            let text = e.to_string();
            assert!(text.contains("Millard2012EquilibriumMuscle"), "{text}");
            assert!(text.contains(&m.name), "{text}");
        }
        other => panic!("expected NotConverted, got {other:?}"),
    }
    assert!(m.de_groote_fregly(true).is_ok());
}
