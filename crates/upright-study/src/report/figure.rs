//! The stick figure of a trajectory in the sagittal (ground x-y) plane: one point per
//! joint centre, segments from each body's joint centre to its children's, to its contact
//! spheres (feet) or, for a body with neither (trunk, head), through its centre of mass
//! to twice that distance; contact spheres as circles; the ground and seat half-spaces as
//! lines; and per contact group (each foot, the seat) the total contact force as an arrow
//! from its centre of pressure.

use crate::output::{ContactGroups, Side};
use upright_model::dynamics::{contact_forces, kinematics};
use upright_model::math::Vec3;
use upright_model::Model;
use upright_ocp::Trajectory;

/// A force arrow at one time: application point (m) and force in body weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrow {
    /// Centre of pressure x, y (m).
    pub at: [f64; 2],
    /// Force x, y divided by body weight.
    pub force_bw: [f64; 2],
}

/// A line of the scenery (m).
#[derive(Debug, Clone, PartialEq)]
pub struct SceneLine {
    /// What it is (`floor`, `seat`, or the half-space's name).
    pub name: String,
    /// End points.
    pub from: [f64; 2],
    /// End points.
    pub to: [f64; 2],
}

/// The stick figure over time.
#[derive(Debug, Clone, PartialEq)]
pub struct StickFigure {
    /// Times (s).
    pub times: Vec<f64>,
    /// Per time, every point's x, y (m).
    pub points: Vec<Vec<[f64; 2]>>,
    /// Segments as pairs of point indices.
    pub segments: Vec<[usize; 2]>,
    /// Per segment: 0 for the trunk, `k + 1` for a segment of side `k`'s leg (so that the
    /// far leg can be drawn lighter where the legs overlap in the sagittal view).
    pub layers: Vec<usize>,
    /// Contact spheres: point index and radius (m).
    pub circles: Vec<(usize, f64)>,
    /// Labels of the force groups (feet, then `seat`).
    pub force_groups: Vec<String>,
    /// Per time, per force group, the arrow (`None` when the force is below 1 N).
    pub arrows: Vec<Vec<Option<Arrow>>>,
    /// Floor and seat.
    pub scenery: Vec<SceneLine>,
}

/// What each point of the figure follows: a point fixed on a body (body, location in it).
#[derive(Debug, Clone, Copy)]
struct Anchor(usize, Vec3<f64>);

impl StickFigure {
    /// The figure of `traj` (states `q` then `u` of `model`, one column per coordinate
    /// degree of freedom), forces grouped by `groups`, scaled by `body_weight` (N).
    pub fn compute(
        model: &Model,
        traj: &Trajectory,
        groups: &ContactGroups,
        sides: &[Side],
        body_weight: f64,
    ) -> Self {
        let nb = model.bodies.len();
        let layer_of = body_layers(model, sides);
        let mut anchors: Vec<Anchor> = Vec::new();
        // The joint centre of each body (its joint's M frame origin).
        let mut centre: Vec<Option<usize>> = vec![None; nb];
        for j in &model.joints {
            centre[j.child] = Some(anchors.len());
            anchors.push(Anchor(j.child, j.x_bm.p));
        }
        let mut segments = Vec::new();
        let mut layers = Vec::new();
        let mut circles = Vec::new();
        let mut sphere_point = vec![None; model.spheres.len()];
        for (b, body) in model.bodies.iter().enumerate().skip(1) {
            let Some(own) = centre[b] else { continue };
            let children: Vec<usize> = model
                .joints
                .iter()
                .filter(|j| j.parent == b)
                .filter_map(|j| centre[j.child])
                .collect();
            for j in model.joints.iter().filter(|j| j.parent == b) {
                if let Some(c) = centre[j.child] {
                    segments.push([own, c]);
                    layers.push(layer_of[j.child]);
                }
            }
            let spheres: Vec<usize> = (0..model.spheres.len())
                .filter(|&s| model.spheres[s].body == b)
                .collect();
            let mut sphere_points = Vec::new();
            for &s in &spheres {
                let k = anchors.len();
                anchors.push(Anchor(b, model.spheres[s].center));
                circles.push((k, model.spheres[s].radius));
                sphere_point[s] = Some(k);
                sphere_points.push((model.spheres[s].center.x, k));
            }
            if children.is_empty() {
                if sphere_points.is_empty() {
                    let Anchor(_, origin) = anchors[own];
                    let tip = origin + (body.com - origin).scale(2.0);
                    segments.push([own, anchors.len()]);
                    layers.push(layer_of[b]);
                    anchors.push(Anchor(b, tip));
                } else {
                    // A foot: the joint centre to each sphere, the spheres heel to toe.
                    sphere_points.sort_by(|a, b| a.0.total_cmp(&b.0));
                    for &(_, k) in &sphere_points {
                        segments.push([own, k]);
                        layers.push(layer_of[b]);
                    }
                    for w in sphere_points.windows(2) {
                        segments.push([w[0].1, w[1].1]);
                        layers.push(layer_of[b]);
                    }
                }
            }
        }
        let n = model.ndof();
        let na = model.actuators.len();
        let mut force_groups: Vec<String> = groups.feet.iter().map(|f| f.label.clone()).collect();
        let mut pair_groups: Vec<&[usize]> =
            groups.feet.iter().map(|f| f.pairs.as_slice()).collect();
        if !groups.seat.is_empty() {
            force_groups.push("seat".into());
            pair_groups.push(&groups.seat);
        }
        let mut points: Vec<Vec<[f64; 2]>> = Vec::with_capacity(traj.len());
        let mut arrows = Vec::with_capacity(traj.len());
        for (x, c) in traj.states.iter().zip(&traj.controls) {
            let (q, u) = x.split_at(n.min(x.len()));
            let udot = c.get(na..).unwrap_or(&[]);
            let zeros = vec![0.0; n];
            let udot = if udot.len() == n { udot } else { &zeros };
            let kin = kinematics(model, q, u, udot);
            points.push(
                anchors
                    .iter()
                    .map(|&Anchor(b, p)| {
                        let g = kin.bodies[b].point_position(p);
                        [g.x, g.y]
                    })
                    .collect(),
            );
            let contact = contact_forces(model, &kin);
            arrows.push(
                pair_groups
                    .iter()
                    .map(|pairs| {
                        let (mut f, mut at, mut wsum) = ([0.0; 2], [0.0; 2], 0.0);
                        for p in pairs.iter().filter_map(|&i| contact.pairs.get(i)) {
                            let t = p.total();
                            f[0] += t.x;
                            f[1] += t.y;
                            let w = t.y.abs();
                            at[0] += w * p.point.x;
                            at[1] += w * p.point.y;
                            wsum += w;
                        }
                        (f[0].hypot(f[1]) >= 1.0 && wsum > 0.0).then(|| Arrow {
                            at: [at[0] / wsum, at[1] / wsum],
                            force_bw: [f[0] / body_weight, f[1] / body_weight],
                        })
                    })
                    .collect(),
            );
        }
        let seat_points: Vec<usize> = groups
            .seat
            .iter()
            .filter_map(|&i| model.contacts.get(i))
            .filter_map(|c| sphere_point[c.sphere])
            .collect();
        let seat_x = points
            .first()
            .filter(|_| !seat_points.is_empty())
            .map(|f| seat_points.iter().map(|&k| f[k][0]).sum::<f64>() / seat_points.len() as f64);
        let scenery = scenery(model, groups, &points, seat_x);
        Self {
            times: traj.times.clone(),
            points,
            segments,
            layers,
            circles,
            force_groups,
            arrows,
            scenery,
        }
    }

    /// Smallest and largest x and y over every point and circle of every time (m).
    pub fn bounds(&self) -> [f64; 4] {
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for frame in &self.points {
            for p in frame {
                b[0] = b[0].min(p[0]);
                b[1] = b[1].min(p[1]);
                b[2] = b[2].max(p[0]);
                b[3] = b[3].max(p[1]);
            }
        }
        b
    }
}

/// Per body: 0, or `k + 1` when it is in the subtree of side `k`'s hip joint.
fn body_layers(model: &Model, sides: &[Side]) -> Vec<usize> {
    let roots: Vec<Option<usize>> = sides
        .iter()
        .map(|s| {
            let dof = model.dof_index(&s.hip())?;
            let c = model.coordinates.get(*model.dofs().get(dof)?)?;
            Some(model.joints.get(c.joint)?.child)
        })
        .collect();
    (0..model.bodies.len())
        .map(|b| {
            let mut at = b;
            // Climb to the ground; the first side root met decides.
            for _ in 0..model.bodies.len() {
                if let Some(k) = roots.iter().position(|r| *r == Some(at)) {
                    return k + 1;
                }
                match model.bodies[at].joint.map(|j| model.joints[j].parent) {
                    Some(p) if p != at => at = p,
                    _ => break,
                }
            }
            0
        })
        .collect()
}

/// The ground-fixed half-spaces as lines: the seat from 0.25 m behind to 0.1 m in front of
/// `seat_x` (its spheres' mean x at the first time), any other 1 m either side of the
/// figure.
fn scenery(
    model: &Model,
    groups: &ContactGroups,
    points: &[Vec<[f64; 2]>],
    seat_x: Option<f64>,
) -> Vec<SceneLine> {
    let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in points.iter().flatten() {
        xmin = xmin.min(p[0]);
        xmax = xmax.max(p[0]);
    }
    if !xmin.is_finite() {
        (xmin, xmax) = (-1.0, 1.0);
    }
    let mut lines = Vec::new();
    for (h, hs) in model.half_spaces.iter().enumerate() {
        if hs.body != 0 {
            continue;
        }
        // The plane through the frame origin, normal to its x axis.
        let normal = hs.pose.r.mul_vec_f(Vec3::new(1.0, 0.0, 0.0));
        let o = hs.pose.p;
        let tangent = [-normal.y, normal.x];
        if tangent[0].abs() < 1e-9 {
            continue; // A plane seen edge-on in neither direction of the drawing.
        }
        let is_seat = groups
            .seat
            .iter()
            .any(|&i| model.contacts.get(i).is_some_and(|c| c.half_space == h));
        let (a, b) = match (is_seat, seat_x) {
            (true, Some(x)) => (x - 0.25, x + 0.1),
            _ => (xmin - 1.0, xmax + 1.0),
        };
        // Points of the plane at ground x = a and x = b.
        let at = |x: f64| {
            let s = (x - o.x) / tangent[0];
            [x, o.y + s * tangent[1]]
        };
        lines.push(SceneLine {
            name: hs.name.clone(),
            from: at(a),
            to: at(b),
        });
    }
    lines
}
