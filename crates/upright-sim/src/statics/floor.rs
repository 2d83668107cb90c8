//! The guard that stops a static search which has gone through the floor.

use crate::system::System;
use upright_model::dynamics::{center_of_mass, InverseDynamics};

/// A sphere deeper in its half-space than its radius, or the whole-body centre of mass
/// inside a half-space in play, at the state in `ws`: the search went through the floor.
pub(crate) fn through_floor(sys: &System, ws: &InverseDynamics<f64>) -> Option<String> {
    let m = &sys.model;
    let com = center_of_mass(m, &ws.kinematics).position;
    for c in &m.contacts {
        let hs = &m.half_spaces[c.half_space];
        let pose = ws.kinematics.bodies[hs.body].frame_pose(&hs.pose);
        let depth = (com - pose.p).dot(pose.r.col(0));
        if depth > 0.0 {
            return Some(format!(
                "it went through the floor: the centre of mass is {depth:.3} m inside '{}'",
                hs.name
            ));
        }
    }
    m.contacts
        .iter()
        .zip(&ws.contact.pairs)
        .find(|(c, p)| p.indentation > m.spheres[c.sphere].radius)
        .map(|(c, p)| {
            format!(
                "it fell through the floor: sphere '{}' is {:.4} m into '{}', deeper than its \
                 radius {} m",
                m.spheres[c.sphere].name,
                p.indentation,
                m.half_spaces[c.half_space].name,
                m.spheres[c.sphere].radius
            )
        })
}
