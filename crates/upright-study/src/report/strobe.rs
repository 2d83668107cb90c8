//! A still of the motion for print: the stick figure at a few normalised times side by
//! side (a film strip), with floor, seat and contact-force arrows, as standalone SVG.

use super::html::{escape, num};
use super::page::ARROW_METRES_PER_BW;
use super::result::ReportResult;
use std::fmt::Write;

/// Pixels per metre of the strip.
const SCALE: f64 = 180.0;

/// The figure's points at time `t` (linear between samples) and the nearest sample.
fn at_time(r: &ReportResult, t: f64) -> (Vec<[f64; 2]>, usize) {
    let f = &r.figure;
    let n = f.times.len();
    let k = f.times.partition_point(|&x| x <= t).clamp(1, n.max(2) - 1);
    let (a, b) = (k - 1, k.min(n - 1));
    let span = f.times[b] - f.times[a];
    let w = if span > 0.0 {
        ((t - f.times[a]) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let pts = f.points[a]
        .iter()
        .zip(&f.points[b])
        .map(|(p, q)| [p[0] + w * (q[0] - p[0]), p[1] + w * (q[1] - p[1])])
        .collect();
    (pts, if w < 0.5 { a } else { b })
}

/// The strip of `r` at normalised times `percents`.
pub fn strobe_svg(r: &ReportResult, percents: &[f64]) -> String {
    let f = &r.figure;
    if f.points.is_empty() {
        return String::new();
    }
    let b = f.bounds();
    let (x_lo, x_hi) = (b[0] - 0.1, b[2] + 0.1);
    let (y_lo, y_hi) = (b[1].min(0.0) - 0.05, b[3] + 0.08);
    let cell = x_hi - x_lo;
    let label_h = 34.0;
    let width = cell * SCALE * percents.len() as f64;
    let height = (y_hi - y_lo) * SCALE + label_h;
    let mut s = String::new();
    let _ = write!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" class="strobe" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Helvetica, Arial, sans-serif" font-size="12"><rect width="100%" height="100%" fill="#ffffff"/>"##,
        w = num(width),
        h = num(height)
    );
    let px = |k: usize, x: f64| (k as f64 * cell + x - x_lo) * SCALE;
    let py = |y: f64| (y_hi - y) * SCALE;
    for (k, &p) in percents.iter().enumerate() {
        let t = r.window.seconds(p);
        let (pts, sample) = at_time(r, t);
        for l in &f.scenery {
            // Clip the scenery to this cell.
            let (mut a, mut c) = (l.from, l.to);
            let clip = |q: &mut [f64; 2], o: [f64; 2]| {
                let x = q[0].clamp(x_lo, x_hi);
                if (o[0] - q[0]).abs() > 0.0 {
                    q[1] += (x - q[0]) * (o[1] - q[1]) / (o[0] - q[0]);
                }
                q[0] = x;
            };
            let (a0, c0) = (a, c);
            clip(&mut a, c0);
            clip(&mut c, a0);
            let _ = write!(
                s,
                r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#666" stroke-width="2"/>"##,
                num(px(k, a[0])),
                num(py(a[1])),
                num(px(k, c[0])),
                num(py(c[1]))
            );
        }
        for (i, seg) in f.segments.iter().enumerate() {
            let far = f.layers.get(i).is_some_and(|&l| l >= 2);
            let (p, q) = (pts[seg[0]], pts[seg[1]]);
            let _ = write!(
                s,
                r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#000" stroke-opacity="{}" stroke-width="{}" stroke-linecap="round"/>"##,
                num(px(k, p[0])),
                num(py(p[1])),
                num(px(k, q[0])),
                num(py(q[1])),
                if far { "0.4" } else { "1" },
                if far { "2.5" } else { "3.5" }
            );
        }
        for &(i, radius) in &f.circles {
            let _ = write!(
                s,
                r##"<circle cx="{}" cy="{}" r="{}" fill="none" stroke="#000" stroke-width="1"/>"##,
                num(px(k, pts[i][0])),
                num(py(pts[i][1])),
                num(radius * SCALE)
            );
        }
        for a in f.arrows[sample].iter().flatten() {
            let (x, y) = (a.at[0], a.at[1]);
            let (dx, dy) = (
                a.force_bw[0] * ARROW_METRES_PER_BW,
                a.force_bw[1] * ARROW_METRES_PER_BW,
            );
            let _ = write!(
                s,
                r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#b00020" stroke-width="2"/>"##,
                num(px(k, x)),
                num(py(y)),
                num(px(k, x + dx)),
                num(py(y + dy))
            );
        }
        let _ = write!(
            s,
            r##"<text x="{}" y="{}" text-anchor="middle" fill="#111">{} % ({:.2} s)</text>"##,
            num(px(k, (x_lo + x_hi) / 2.0)),
            num(height - 12.0),
            num(p),
            t
        );
    }
    let _ = write!(
        s,
        r##"<title>{}</title></svg>"##,
        escape(&format!(
            "{}: the motion at {} %",
            r.label,
            percents
                .iter()
                .map(|p| num(*p))
                .collect::<Vec<_>>()
                .join(", ")
        ))
    );
    s
}
