//! The KKT matrices a ripopt solve writes with `kkt_dump`: the requested main-loop
//! iterations only, each the size of the primal-dual system of the problem, and the solve
//! itself unchanged by the writing.

use upright_ocp::kkt::KktDescription;
use upright_ocp::problems::cart_pole;
use upright_ocp::{Nlp, Ocp, Scheme, SolverSettings, Transcription, TranscriptionSettings};

#[test]
fn a_solve_writes_the_kkt_matrices_it_was_asked_for_and_solves_the_same() {
    // A solve leaves state in its transcription: each solve gets its own.
    let fresh = || {
        Transcription::new(
            Ocp::new(cart_pole::spec(20.0), cart_pole::CartPole::default()).unwrap(),
            TranscriptionSettings::new(Scheme::HermiteSimpson, 40),
        )
        .unwrap()
    };
    let t = fresh();
    let dir = std::env::temp_dir().join(format!("upright-kkt-dump-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let plain = t
        .solve(&cart_pole::guess(), &SolverSettings::default())
        .unwrap();
    let dumping = SolverSettings {
        kkt_dump: Some(upright_ocp::kkt::KktDump {
            dir: dir.clone(),
            iterations: vec![1, 3, 100_000],
        }),
        ..Default::default()
    };
    let dumped = fresh().solve(&cart_pole::guess(), &dumping).unwrap();
    assert!(
        plain.converged() && plain.iterations > 3,
        "{}",
        plain.status
    );
    assert_eq!(dumped.iterations, plain.iterations);
    assert_eq!(dumped.objective.to_bits(), plain.objective.to_bits());

    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "kkt_0001.json",
            "kkt_0001.mtx",
            "kkt_0003.json",
            "kkt_0003.mtx"
        ]
    );
    // The system's order: free variables, one slack per inequality row, every row.
    let (n, m) = (t.num_variables(), t.num_constraints());
    let (mut xl, mut xu) = (vec![0.0; n], vec![0.0; n]);
    t.variable_bounds(&mut xl, &mut xu);
    let (mut gl, mut gu) = (vec![0.0; m], vec![0.0; m]);
    t.constraint_bounds(&mut gl, &mut gu);
    let free = xl.iter().zip(&xu).filter(|(l, u)| l != u).count();
    let slacks = gl.iter().zip(&gu).filter(|(l, u)| l != u).count();
    let d: KktDescription =
        serde_json::from_str(&std::fs::read_to_string(dir.join("kkt_0003.json")).unwrap()).unwrap();
    assert_eq!(d.iteration, 3);
    assert_eq!(d.order, free + slacks + m);
    assert_eq!(
        (d.blocks.variables, d.blocks.slacks, d.blocks.equalities),
        (free, slacks, m - slacks)
    );
    let text = std::fs::read_to_string(dir.join("kkt_0003.mtx")).unwrap();
    let size = text.lines().find(|l| !l.starts_with('%')).unwrap();
    assert_eq!(size, format!("{0} {0} {1}", d.order, d.entries));
    // Every entry in the lower triangle, finite; the Jacobian's -1 of each slack present.
    let entries: Vec<(usize, usize, f64)> = text
        .lines()
        .filter(|l| !l.starts_with('%'))
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(' ').collect();
            (
                f[0].parse().unwrap(),
                f[1].parse().unwrap(),
                f[2].parse().unwrap(),
            )
        })
        .collect();
    assert_eq!(entries.len(), d.entries);
    assert!(entries
        .iter()
        .all(|&(r, c, v)| r >= c && r <= d.order && v.is_finite()));
    let slack_links = entries
        .iter()
        .filter(|&&(r, c, v)| v == -1.0 && c > free && c <= free + slacks && r > free + slacks)
        .count();
    assert_eq!(slack_links, slacks);
    let _ = std::fs::remove_dir_all(&dir);

    let none = SolverSettings {
        kkt_dump: Some(upright_ocp::kkt::KktDump {
            dir,
            iterations: vec![],
        }),
        ..Default::default()
    };
    let e = t.solve(&cart_pole::guess(), &none).unwrap_err().to_string();
    assert!(e.contains("kkt_dump.iterations"), "{e}");
}
