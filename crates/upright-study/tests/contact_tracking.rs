//! The `contact-tracking` goal in a prediction: its term is its definition (Moco's
//! MocoContactTrackingGoal: the squared projected error between each group's summed
//! sphere forces and its measured force, over the model's weight), recomputed from the
//! solution with the measured forces read again from an ExternalLoads set-up. The forces
//! of the definition come from the same contact function the goal calls: this checks
//! the goal's sums, projection, normalisation and quadrature, not the contact law.

use std::fmt::Write as _;
use upright_analysis::process::read_table;
use upright_analysis::process::spline::CubicSpline;
use upright_model::dynamics::{contact_forces, kinematics};
use upright_problem::goal::contact_tracking::{ContactGroup, ContactTracking, Projection};
use upright_problem::goal::AnyGoal;
use upright_problem::Formulation;
use upright_study::prepare::prepare;

mod common;

const INTACT: [&str; 6] = ["IF1", "IF2", "IF3", "IF4", "IF5", "IF6"];
const PROSTHETIC: [&str; 6] = ["PF1", "PF2", "PF3", "PF4", "PF5", "PF6"];

#[test]
fn the_contact_tracking_term_is_its_definition_recomputed_from_the_solution() {
    let (mut study, p, first) = common::nominal_on_ten_intervals();
    let model = p.transcription.ocp().functions().model().clone();
    let n = model.ndof();
    let pairs = |names: &[&str]| -> Vec<usize> {
        names
            .iter()
            .map(|s| model.contact_index(s).unwrap())
            .collect()
    };
    let feet = [pairs(&INTACT), pairs(&PROSTHETIC)];
    // The feet's forces at the solution's grid points (N, ground).
    let forces = |tr: &upright_ocp::Trajectory| -> Vec<[[f64; 3]; 2]> {
        tr.states
            .iter()
            .map(|x| {
                let kin = kinematics(&model, &x[..n], &x[n..2 * n], &vec![0.0; n]);
                let c = contact_forces(&model, &kin);
                feet.clone().map(|foot| {
                    let mut f = [0.0; 3];
                    for i in foot {
                        let v = c.pairs[i].total();
                        f[0] += v.x;
                        f[1] += v.y;
                        f[2] += v.z;
                    }
                    f
                })
            })
            .collect()
    };

    // The "measurement": the first optimum's forces, 10 % larger and 20 N further
    // forward, as OpenSim's ExternalLoads files hold them.
    let tr = first.trajectory().unwrap();
    let measured = forces(tr);
    let dir = std::env::temp_dir().join(format!("upright-contact-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut mot = String::from(
        "grf\nversion=1\ninDegrees=no\nendheader\ntime\tr_vx\tr_vy\tr_vz\tl_vx\tl_vy\tl_vz\n",
    );
    for (t, f) in tr.times.iter().zip(&measured) {
        write!(mot, "{t}").unwrap();
        for foot in f {
            write!(
                mot,
                "\t{}\t{}\t{}",
                1.1 * foot[0] + 20.0,
                1.1 * foot[1],
                foot[2]
            )
            .unwrap();
        }
        mot.push('\n');
    }
    std::fs::write(dir.join("grf.mot"), &mot).unwrap();
    let force = |name: &str, body: &str, id: &str| {
        format!(
            "<ExternalForce name=\"{name}\"><applied_to_body>{body}</applied_to_body>\
             <force_expressed_in_body>ground</force_expressed_in_body>\
             <point_expressed_in_body>ground</point_expressed_in_body>\
             <force_identifier>{id}</force_identifier></ExternalForce>"
        )
    };
    let xml = format!(
        "<?xml version=\"1.0\"?><OpenSimDocument Version=\"40000\"><ExternalLoads name=\"grf\"><objects>{}{}</objects><datafile>grf.mot</datafile></ExternalLoads></OpenSimDocument>",
        force("intact", "calcn_r", "r_v"),
        force("prosthetic", "prosthetic_foot_l", "l_v")
    );
    let setup = dir.join("grf.xml");
    std::fs::write(&setup, xml).unwrap();

    study.goals.push(AnyGoal::ContactTracking(ContactTracking {
        weight: 1.0,
        scale: 1.0,
        external_loads: setup,
        groups: vec![
            ContactGroup {
                spheres: INTACT.iter().map(|s| s.to_string()).collect(),
                force: "intact".into(),
                alternative_bodies: vec![],
            },
            ContactGroup {
                spheres: PROSTHETIC.iter().map(|s| s.to_string()).collect(),
                force: "prosthetic".into(),
                alternative_bodies: vec![],
            },
        ],
        projection: Projection::Plane,
        projection_vector: Some([0.0, 0.0, 2.0]),
        time_offset: 0.0,
    }));
    let p = prepare(&study, &[]).unwrap();
    let sol = p.solve(Some(tr), None).unwrap();
    assert!(sol.converged(), "{}", sol.status);
    let term = sol
        .term("contact_tracking")
        .expect("a contact_tracking term");

    // The definition: the data read again, splined; the sagittal-plane error (x and y);
    // over m g; Hermite-Simpson quadrature on the solution's grid.
    let table = read_table(&dir.join("grf.mot")).unwrap();
    let spline = |c: &str| CubicSpline::new(&table.time, table.column(c).unwrap()).unwrap();
    let data = [
        [spline("r_vx"), spline("r_vy")],
        [spline("l_vx"), spline("l_vy")],
    ];
    let s = sol.trajectory().unwrap();
    let model_forces = forces(s);
    let g = model.gravity;
    let weight = model.total_mass() * (g.x * g.x + g.y * g.y + g.z * g.z).sqrt();
    let integrand = |k: usize| -> f64 {
        let mut sum = 0.0;
        for (foot, splines) in model_forces[k].iter().zip(&data) {
            for (axis, sp) in splines.iter().enumerate() {
                sum += (foot[axis] - sp.eval(s.times[k]).0).powi(2);
            }
        }
        sum / weight
    };
    let want = common::hermite_simpson(&sol, integrand);
    assert!(want > 1.0, "the changed forces cost something: {want}");
    assert!(
        (term - want).abs() <= 1e-9 * want,
        "term {term} against the definition {want}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
