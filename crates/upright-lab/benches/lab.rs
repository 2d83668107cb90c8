//! Lab data of the Gait2354 walking trial (OpenSim's tutorial set-up: 73 frames, 31
//! markers, 23 coordinates, two measured ground reaction forces), median over repeats:
//! inverse kinematics (reading the model, set-up and marker file; solving the trial) and
//! inverse dynamics of the IK result with the forces (reading the force set-up and data;
//! filtering at 6 Hz and differentiating; the dynamics).
//!
//!     cargo bench -p upright-lab --bench lab [-- REPEATS]
//!
//! `tools/opensim-reference/bench_lab.py` times OpenSim 4.6's tool on the same trial side
//! by side with `upright ik`.

use std::path::PathBuf;
use std::time::Instant;
use upright_analysis::process::read_table;
use upright_analysis::process::read_trc;
use upright_lab::id::{inverse_dynamics_of, motion_from_table};
use upright_lab::ik::{frames_in, read_setup, solve_trial, IkProblem};
use upright_lab::loads::{read_external_loads, AppliedLoads};
use upright_lab::lsq::Options;
use upright_model::{read_file, ReadOptions};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let repeats: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(21);
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/opensim-core/gait2354");
    if !dir.is_dir() {
        eprintln!("{} not found: nothing to measure", dir.display());
        return;
    }
    let (mut read_s, mut solve_s) = (Vec::new(), Vec::new());
    let mut iterations = 0;
    let (mut id_read, mut id_prep, mut id_dyn) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..repeats {
        let t0 = Instant::now();
        let model = read_file(
            dir.join("ik_test_subject01_simbody.osim"),
            ReadOptions {
                skip_unsupported: true,
            },
        )
        .expect("model");
        let setup = read_setup(&dir.join("subject01_Setup_IK.xml")).expect("set-up");
        let trc = read_trc(&dir.join("subject01_walk1.trc")).expect("markers");
        let problem = IkProblem::new(&model, &setup.tasks, &trc, "trc", None).expect("tasks");
        let frames = frames_in(&trc, "trc", setup.time_range).expect("frames");
        let t1 = Instant::now();
        let r = solve_trial(&problem, &trc, &frames, Options::default(), |_, _| {});
        let t2 = Instant::now();
        iterations = r.frames.iter().map(|f| f.iterations).sum();
        read_s.push((t1 - t0).as_secs_f64());
        solve_s.push((t2 - t1).as_secs_f64());
        // Inverse dynamics of the IK result (as its ik.mot) with the measured forces.
        let ik = upright_lab::ik::output::motion_table(&r).to_text();
        let ik = upright_analysis::process::table::parse_table(&ik, "ik.mot").expect("ik");
        let t3 = Instant::now();
        let el = read_external_loads(&dir.join("subject01_walk1_grf.xml")).expect("loads");
        let grf = read_table(el.datafile.as_ref().expect("datafile")).expect("grf");
        let loads = AppliedLoads::new(&model, &el, &grf, "grf").expect("bind");
        let t4 = Instant::now();
        let motion = motion_from_table(&model, &ik, "ik.mot", Some(6.0), None).expect("motion");
        let t5 = Instant::now();
        let id = inverse_dynamics_of(&model, &motion, Some(&loads)).expect("id");
        let t6 = Instant::now();
        assert_eq!(id.time.len(), 73);
        id_read.push((t4 - t3).as_secs_f64());
        id_prep.push((t5 - t4).as_secs_f64());
        id_dyn.push((t6 - t5).as_secs_f64());
    }
    println!("Gait2354 walking trial IK, 73 frames, {iterations} iterations, median of {repeats}:");
    println!(
        "  read model, set-up and markers  {:8.2} ms",
        1e3 * median(read_s.clone())
    );
    println!(
        "  solve                           {:8.2} ms",
        1e3 * median(solve_s.clone())
    );
    let total: Vec<f64> = read_s.iter().zip(&solve_s).map(|(a, b)| a + b).collect();
    println!(
        "  total                           {:8.2} ms",
        1e3 * median(total)
    );
    println!("Inverse dynamics of that motion with the two measured forces, median of {repeats}:");
    println!(
        "  read force set-up and data      {:8.2} ms",
        1e3 * median(id_read.clone())
    );
    println!(
        "  filter 6 Hz, differentiate      {:8.2} ms",
        1e3 * median(id_prep.clone())
    );
    println!(
        "  dynamics with the forces        {:8.2} ms",
        1e3 * median(id_dyn.clone())
    );
    let id_total: Vec<f64> = (0..repeats)
        .map(|k| id_read[k] + id_prep[k] + id_dyn[k])
        .collect();
    println!(
        "  total                           {:8.2} ms",
        1e3 * median(id_total)
    );
}
