//! `upright process` on synthetic trials.

use std::process::Command;

#[test]
fn two_trials_to_mean_and_sd() {
    let dir = std::env::temp_dir().join(format!("upright-process-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut files = Vec::new();
    for (k, (shift, amp)) in [(0.0, 90.0), (0.5, 80.0)].iter().enumerate() {
        let mut text = String::from("time,knee,hip\n");
        for i in 0..300 {
            let t = i as f64 * 0.01;
            let s = ((t - 0.8 - shift) / 1.2_f64).clamp(0.0, 1.0);
            let smooth = 1.0 - (3.0 * s * s - 2.0 * s * s * s);
            text += &format!("{t},{},{}\n", amp * smooth, 0.7 * amp * smooth);
        }
        let p = dir.join(format!("trial{k}.csv"));
        std::fs::write(&p, text).unwrap();
        files.push(p.to_string_lossy().into_owned());
    }
    let out = dir.join("out");
    let mut args = vec!["process".to_string()];
    args.extend(files.iter().cloned());
    args.extend(["--out".to_string(), out.to_string_lossy().into_owned()]);
    let r = Command::new(env!("CARGO_BIN_EXE_upright"))
        .args(&args)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let csv = std::fs::read_to_string(out.join("processed.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("percent,knee_mean,knee_sd,hip_mean,hip_sd")
    );
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!((first[1] - 85.0).abs() < 1.0 && first[2] > 5.0, "{first:?}");
    assert_eq!(csv.lines().count(), 102);
    let bad = Command::new(env!("CARGO_BIN_EXE_upright"))
        .args(["process", "no/such.csv", "--out", "x"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no/such.csv"));
    let _ = std::fs::remove_dir_all(&dir);
}
