//! The report in a real browser: headless Chromium opens the page of a real prediction,
//! the page raises no console error, the animation advances when Play is clicked, and a
//! screenshot is saved (`target/report-screenshot.png`). Without Chromium the test says
//! loudly that it skipped, unless `UPRIGHT_REQUIRE_BROWSER=1` (set by `.ci/run` once it
//! has installed Chromium), which makes a missing browser a failure.

mod common;

use common::cdp::{base64_decode, find_chromium, Browser};
use common::{repo, temp, upright};
use serde_json::json;
use std::time::Duration;

#[test]
fn the_report_plays_in_headless_chromium_without_errors() {
    let Some(chromium) = find_chromium() else {
        if std::env::var("UPRIGHT_REQUIRE_BROWSER").as_deref() == Ok("1") {
            panic!("UPRIGHT_REQUIRE_BROWSER=1 but no Chromium was found (set UPRIGHT_CHROMIUM)");
        }
        eprintln!("\n*** SKIPPED: report browser test: no Chromium found (install Debian's `chromium` or set UPRIGHT_CHROMIUM) ***\n");
        return;
    };
    let dir = temp("report-browser");
    let result = dir.join("nominal");
    let o = upright(&[
        "predict",
        &repo("studies/sts_amputee_left.toml"),
        "--intervals",
        "12",
        "--out",
        result.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    let html = dir.join("report.html");
    let o = upright(&[
        "report",
        result.to_str().unwrap(),
        "--out",
        html.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let mut b = Browser::start(&chromium).unwrap();
    for domain in ["Runtime.enable", "Log.enable", "Page.enable"] {
        b.call(domain, json!({})).unwrap();
    }
    let url = format!("file://{}", std::fs::canonicalize(&html).unwrap().display());
    b.call("Page.navigate", json!({"url": url})).unwrap();
    b.wait_for("Page.loadEventFired", Duration::from_secs(30))
        .unwrap();
    assert_eq!(b.eval("typeof window.uprightReport").unwrap(), "object");
    assert_eq!(b.eval("window.uprightReport.time()").unwrap(), 0.0);
    let first_line = "document.querySelector('#world line.segment').getAttribute('x1')";
    let x_before = b.eval(first_line).unwrap();
    let plots = b
        .eval("document.querySelectorAll('svg.plot').length")
        .unwrap();
    assert!(plots.as_u64().unwrap() >= 20, "{plots} plots");
    b.eval("document.getElementById('play').click()").unwrap();
    b.eval("new Promise(r => setTimeout(r, 1200))").unwrap();
    let t = b
        .eval("window.uprightReport.time()")
        .unwrap()
        .as_f64()
        .unwrap();
    assert!(
        t > 0.3,
        "the animation did not advance: t = {t} s after 1.2 s of play"
    );
    let label = b
        .eval("document.getElementById('time').textContent")
        .unwrap();
    assert_ne!(label, "0.000 s");
    assert_eq!(
        b.eval("document.getElementById('play').textContent")
            .unwrap(),
        "Pause"
    );
    assert_ne!(
        b.eval(first_line).unwrap(),
        x_before,
        "the figure did not move"
    );
    // The cursor follows in the plots.
    assert_eq!(
        b.eval("document.querySelector('svg.plot line.cursor').getAttribute('visibility')")
            .unwrap(),
        "visible"
    );
    let shot = b
        .call("Page.captureScreenshot", json!({"format": "png"}))
        .unwrap();
    let png = base64_decode(shot["data"].as_str().unwrap()).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let shot_path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("report-screenshot.png");
    std::fs::write(&shot_path, &png).unwrap();
    eprintln!("screenshot: {}", shot_path.display());
    let errors = b.errors();
    assert!(errors.is_empty(), "the page raised errors: {errors:#?}");
    drop(b);
    std::fs::remove_dir_all(&dir).ok();
}
