//! The shortest path of one straight path segment over a `WrapCylinder`.
//!
//! In the cylinder's frame (axis z, centred on the origin, radius `R`) the shortest path
//! from `P1` round the cylinder to `P2` is a straight line to a tangent point `T1`, a helix
//! on the surface to `T2`, and a straight line to `P2`. Unrolled onto a plane it is one
//! straight line, so with
//! - `d1 = sqrt(rho1^2 - R^2)`, `d2` likewise (tangent lengths seen along the axis),
//! - `theta` the angle turned round the axis from `T1` to `T2` (in the sense of travel),
//! - `H = d1 + R theta + d2` (unrolled length across the axis) and `V = z2 - z1`,
//!
//! the whole length is `sqrt(H^2 + V^2)`, the tangent points sit at heights
//! `z1 + V d1 / H` and `z1 + V (d1 + R theta) / H`, and the helix is
//! `R theta sqrt(1 + (V / H)^2)` long. Seen along the axis, `T1` and `T2` are where the
//! lines from `P1` and `P2` touch the circle; these are the same tangent points OpenSim's
//! `WrapCylinder` starts from, but OpenSim then slides them along the axis by an
//! iteration that stops within 0.1 degree of tangency, while the heights here are exact.
//!
//! When the segment wraps, and on which side, follow OpenSim's `WrapCylinder` (read in
//! opensim-core 4.6, `WrapCylinder::wrapLine`); these are decisions on the real part only:
//! - no wrap if either end is inside the radius;
//! - `quadrant = all`: the segment wraps only when its straight line crosses the cylinder
//!   (between the two ends) and then goes the shorter way round;
//! - a constrained quadrant (`-y`, ...) picks the side from where the candidate tangent
//!   points lie relative to that half-space; when an end is on the allowed side the
//!   segment wraps if its straight line crosses the cylinder, or if the ends lie on both
//!   sides of the dividing plane and the line passes on the forbidden side; when neither
//!   end is on the allowed side it always wraps;
//! - no wrap if both tangent points lie beyond the cylinder's ends (`|z| > length / 2`;
//!   tested on the exact heights, OpenSim tests its approximate ones, so right at a
//!   cylinder's end the two can disagree).
//!
//! # Smoothness
//! Within one decision branch every quantity is a smooth function of the end points.
//! Where the straight line lifts off the cylinder (it becomes tangent, `theta -> 0`), the
//! wrapped length tends to the straight length with the same first derivative: the length
//! is C1 there (its second derivative jumps). A constrained quadrant adds branches where
//! OpenSim switches from "no wrap" to "wrap round the far side"; there the length jumps,
//! as in OpenSim, and nothing here smooths it.

use super::Quadrant;
use crate::math::Vec3;
use std::f64::consts::TAU;
use upright_scalar::Scalar;

/// A wrapped segment: tangent points and the length on the surface between them.
#[derive(Clone, Copy, Debug)]
pub struct Geodesic<S> {
    /// Tangent point nearest the first end (cylinder frame, m).
    pub t1: Vec3<S>,
    /// Tangent point nearest the second end (cylinder frame, m).
    pub t2: Vec3<S>,
    /// Length of the helix from `t1` to `t2` on the surface (m).
    pub arc: S,
    /// True when the straight segment crosses the cylinder (OpenSim's "mandatory" wrap,
    /// which takes precedence over other segments of the path).
    pub mandatory: bool,
}

/// What happens to one segment.
#[derive(Clone, Copy, Debug)]
pub enum CylinderWrap<S> {
    /// The segment stays straight.
    None,
    /// An end point is inside the cylinder's radius: no wrap (OpenSim's `insideRadius`).
    Inside,
    /// The segment wraps.
    Wrapped(Geodesic<S>),
}

/// Which way round the axis the path travels from the first end to the second.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Sense {
    /// Counter-clockwise seen from +z.
    Ccw,
    /// Clockwise.
    Cw,
}

fn comp(v: Vec3<f64>, axis: usize) -> f64 {
    match axis {
        0 => v.x,
        1 => v.y,
        _ => v.z,
    }
}

/// OpenSim's sign of a coordinate: +1 for zero and above, -1 below.
fn side(v: f64) -> i8 {
    if v >= 0.0 {
        1
    } else {
        -1
    }
}

/// Tangent point (x, y) on the circle of radius `r` from the point `(x, y)`, turned by
/// `+acos(r / rho)` (`ahead`) or `-acos(r / rho)` from the point's direction.
fn tangent<S: Scalar>(x: S, y: S, r: f64, ahead: bool) -> (S, S) {
    let rho2 = x * x + y * y;
    let d = (rho2 - r * r).sqrt();
    let k = rho2.recip() * r;
    if ahead {
        (k * (x * r - d * y), k * (y * r + d * x))
    } else {
        (k * (x * r + d * y), k * (y * r - d * x))
    }
}

/// Angle turned from `a` to `b` (2-D) in the given sense, in `[0, 2 pi)`.
fn turn<S: Scalar>(a: (S, S), b: (S, S), sense: Sense) -> S {
    let cross = a.0 * b.1 - a.1 * b.0;
    let dot = a.0 * b.0 + a.1 * b.1;
    let cross = if sense == Sense::Ccw { cross } else { -cross };
    let t = cross.atan2(dot);
    // A turn a rounding error below zero is a zero turn, not a full one.
    if t.value() < -1e-12 {
        t + TAU
    } else {
        t
    }
}

/// The wrap of the segment from `p1` to `p2` (both in the cylinder's frame, m) over a
/// cylinder of `radius` and `length` (m) along z, restricted to `quadrant`.
pub fn wrap_cylinder<S: Scalar>(
    p1: Vec3<S>,
    p2: Vec3<S>,
    radius: f64,
    length: f64,
    quadrant: Quadrant,
) -> CylinderWrap<S> {
    let r = radius;
    let (a, b) = (p1.value(), p2.value());
    if a.x * a.x + a.y * a.y < r * r || b.x * b.x + b.y * b.y < r * r {
        return CylinderWrap::Inside;
    }
    // Closest approach of the segment's line to the axis: seen along the axis.
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let den = dx * dx + dy * dy;
    let t12 = if den > 0.0 {
        -(a.x * dx + a.y * dy) / den
    } else {
        f64::NAN
    };
    let near = a + (b - a).scale_f(t12);
    let hit = near.x * near.x + near.y * near.y < r * r && t12 > 0.0 && t12 < 1.0;
    // Candidate tangent points (real parts) for both senses.
    let c1_ccw = tangent(a.x, a.y, r, true);
    let c1_cw = tangent(a.x, a.y, r, false);
    let c2_cw = tangent(b.x, b.y, r, true);
    let c2_ccw = tangent(b.x, b.y, r, false);
    let (sense, mandatory) = match quadrant {
        Quadrant::All => {
            if !hit {
                return CylinderWrap::None;
            }
            let ccw = turn(c1_ccw, c2_ccw, Sense::Ccw);
            let cw = turn(c1_cw, c2_cw, Sense::Cw);
            (if ccw <= cw { Sense::Ccw } else { Sense::Cw }, true)
        }
        Quadrant::Side { axis, positive } => {
            let sign: i8 = if positive { 1 } else { -1 };
            let (s1, s2) = (side(comp(a, axis)), side(comp(b, axis)));
            let mandatory = if s1 == sign || s2 == sign {
                if hit {
                    true
                } else if s1 != s2 && side(comp(near, axis)) != sign {
                    false
                } else {
                    return CylinderWrap::None;
                }
            } else {
                false
            };
            let on = |c: (f64, f64), z: f64| {
                let v = Vec3::new(c.0, c.1, z);
                side(comp(v, axis)) == sign
            };
            let (on1_ccw, on1_cw) = (on(c1_ccw, a.z), on(c1_cw, a.z));
            let (on2_cw, on2_ccw) = (on(c2_cw, b.z), on(c2_ccw, b.z));
            let sense = match (on1_ccw, on1_cw) {
                (true, true) => {
                    if on2_cw {
                        Sense::Cw
                    } else {
                        Sense::Ccw
                    }
                }
                (true, false) => Sense::Ccw,
                (false, true) => Sense::Cw,
                (false, false) => {
                    if on2_cw {
                        Sense::Cw
                    } else if on2_ccw {
                        Sense::Ccw
                    } else {
                        // Neither side allowed: the wider-apart pair, as OpenSim does.
                        let angle = |u: (f64, f64), v: (f64, f64)| {
                            ((u.0 * v.0 + u.1 * v.1) / (r * r)).clamp(-1.0, 1.0).acos()
                        };
                        if angle(c1_ccw, c2_ccw) > angle(c1_cw, c2_cw) {
                            Sense::Ccw
                        } else {
                            Sense::Cw
                        }
                    }
                }
            };
            (sense, mandatory)
        }
    };
    let geo = geodesic(p1, p2, r, sense, mandatory);
    let half = 0.5 * length;
    if geo.t1.z.value().abs() > half && geo.t2.z.value().abs() > half {
        return CylinderWrap::None;
    }
    CylinderWrap::Wrapped(geo)
}

/// The shortest path from `p1` to `p2` round the cylinder in the given sense.
fn geodesic<S: Scalar>(
    p1: Vec3<S>,
    p2: Vec3<S>,
    r: f64,
    sense: Sense,
    mandatory: bool,
) -> Geodesic<S> {
    let ccw = sense == Sense::Ccw;
    let t1 = tangent(p1.x, p1.y, r, ccw);
    let t2 = tangent(p2.x, p2.y, r, !ccw);
    let theta = turn(t1, t2, sense);
    let d1 = (p1.x * p1.x + p1.y * p1.y - r * r).sqrt();
    let d2 = (p2.x * p2.x + p2.y * p2.y - r * r).sqrt();
    let around = theta * r;
    let h = d1 + around + d2;
    let v = p2.z - p1.z;
    let slope = v / h;
    let z1 = p1.z + slope * d1;
    let z2 = p1.z + slope * (d1 + around);
    Geodesic {
        t1: Vec3::new(t1.0, t1.1, z1),
        t2: Vec3::new(t2.0, t2.1, z2),
        arc: around * (slope * slope + 1.0).sqrt(),
        mandatory,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn len(p1: Vec3<f64>, p2: Vec3<f64>, g: &Geodesic<f64>) -> f64 {
        (g.t1 - p1).norm() + g.arc + (p2 - g.t2).norm()
    }

    /// The closed form is the shortest over the tangent points' heights: a brute-force
    /// search over both heights (the helix between them as a straight line unrolled)
    /// finds nothing shorter.
    #[test]
    fn closed_form_is_the_shortest() {
        let p1 = Vec3::new(0.09, -0.05, -0.03);
        let p2 = Vec3::new(-0.07, 0.02, 0.05);
        let r = 0.04;
        let CylinderWrap::Wrapped(g) = wrap_cylinder(p1, p2, r, 1.0, Quadrant::All) else {
            panic!("should wrap");
        };
        let ours = len(p1, p2, &g);
        // R theta from the helix length and its rise.
        let around = (g.arc * g.arc - (g.t2.z - g.t1.z).powi(2)).sqrt();
        let mut best = f64::INFINITY;
        let n = 400;
        for i in 0..=n {
            for j in 0..=n {
                let z1 = -0.05 + 0.1 * i as f64 / n as f64;
                let z2 = -0.05 + 0.1 * j as f64 / n as f64;
                let a = Vec3::new(g.t1.x, g.t1.y, z1);
                let b = Vec3::new(g.t2.x, g.t2.y, z2);
                let helix = (around.powi(2) + (z2 - z1).powi(2)).sqrt();
                best = best.min((a - p1).norm() + helix + (p2 - b).norm());
            }
        }
        assert!(ours <= best + 1e-12, "ours {ours} best {best}");
        assert!(best - ours < 1e-6, "grid near the optimum");
        // Tangency: the straight parts continue the helix (same slope to the axis).
        let dir1 = g.t1 - p1;
        let s1 = dir1.z / (dir1.x * dir1.x + dir1.y * dir1.y).sqrt();
        let s_helix = (g.t2.z - g.t1.z) / around;
        assert!((s1 - s_helix).abs() < 1e-12);
    }

    #[test]
    fn misses_and_inside() {
        let r = 0.05;
        let a = Vec3::new(0.1, 0.1, 0.0);
        let b = Vec3::new(-0.1, 0.1, 0.0);
        assert!(matches!(
            wrap_cylinder(a, b, r, 1.0, Quadrant::All),
            CylinderWrap::None
        ));
        let inside = Vec3::new(0.01, 0.0, 0.0);
        assert!(matches!(
            wrap_cylinder(inside, b, r, 1.0, Quadrant::All),
            CylinderWrap::Inside
        ));
        // Beyond the ends.
        let a = Vec3::new(0.1, 0.01, 2.0);
        let b = Vec3::new(-0.1, 0.01, 2.0);
        assert!(matches!(
            wrap_cylinder(a, b, r, 1.0, Quadrant::All),
            CylinderWrap::None
        ));
    }

    /// A segment passing on the +y side of the axis wraps over +y with `all`, and is
    /// forced round the -y side (more than half a turn) with `-y`.
    #[test]
    fn quadrant_picks_the_side() {
        let r = 0.05;
        let a = Vec3::new(0.1, 0.02, 0.0);
        let b = Vec3::new(-0.1, 0.02, 0.0);
        let CylinderWrap::Wrapped(all) = wrap_cylinder(a, b, r, 1.0, Quadrant::All) else {
            panic!("wraps");
        };
        assert!(all.t1.y > 0.0 && all.t2.y > 0.0);
        let neg_y = Quadrant::Side {
            axis: 1,
            positive: false,
        };
        let CylinderWrap::Wrapped(far) = wrap_cylinder(a, b, r, 1.0, neg_y) else {
            panic!("wraps");
        };
        assert!(far.t1.y < 0.0 && far.t2.y < 0.0);
        assert!(far.arc > 2.0 * all.arc);
        // Both ends on the forbidden side, line clear of the cylinder: still wraps round -y.
        let a = Vec3::new(0.1, 0.08, 0.0);
        let b = Vec3::new(-0.1, 0.08, 0.0);
        assert!(matches!(
            wrap_cylinder(a, b, r, 1.0, Quadrant::All),
            CylinderWrap::None
        ));
        assert!(matches!(
            wrap_cylinder(a, b, r, 1.0, neg_y),
            CylinderWrap::Wrapped(_)
        ));
    }
}
