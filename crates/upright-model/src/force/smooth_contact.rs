//! `SmoothSphereHalfSpaceForce`: smooth Hertz / Hunt-Crossley normal force and smooth
//! Coulomb-Stribeck-viscous friction between a sphere and a half-space (Serrancolí et al.
//! 2019, as Simbody implements it).

use crate::math::Vec3;
use upright_scalar::Scalar;

/// How the friction coefficient saturates with slip speed.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum FrictionModel {
    /// As OpenSim/Simbody: `min(v_r, 1)`, which has a kink at `v_r = 1` (first derivative
    /// jumps). This is the default, and the one the OpenSim fixtures check.
    #[default]
    OpenSim,
    /// `min(v_r, 1)` replaced by the smooth minimum
    /// `(v_r + 1 - sqrt((v_r - 1)² + ε²)) / 2` (`ε` dimensionless; 0.05 is a good value),
    /// which is C∞ and within `ε/2` of the kinked one.
    SmoothMin {
        /// Width ε of the rounded corner.
        epsilon: f64,
    },
}

/// Parameters of the contact law (OpenSim property names in brackets).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLaw {
    /// Plane-strain modulus E (`stiffness`, N/m²).
    pub stiffness: f64,
    /// Hunt-Crossley dissipation c (`dissipation`, s/m).
    pub dissipation: f64,
    /// Static friction coefficient (`static_friction`).
    pub static_friction: f64,
    /// Dynamic friction coefficient (`dynamic_friction`).
    pub dynamic_friction: f64,
    /// Viscous friction coefficient (`viscous_friction`, s/m).
    pub viscous_friction: f64,
    /// Slip speed of full dynamic friction (`transition_velocity`, m/s).
    pub transition_velocity: f64,
    /// Small constant keeping square roots smooth (`constant_contact_force`).
    pub constant_contact_force: f64,
    /// Steepness of the Hertz switch (`hertz_smoothing`, 1/m).
    pub hertz_smoothing: f64,
    /// Steepness of the Hunt-Crossley switch (`hunt_crossley_smoothing`, s/m).
    pub hunt_crossley_smoothing: f64,
}

impl Default for ContactLaw {
    /// OpenSim's defaults.
    fn default() -> Self {
        Self {
            stiffness: 1.0,
            dissipation: 0.0,
            static_friction: 0.0,
            dynamic_friction: 0.0,
            viscous_friction: 0.0,
            transition_velocity: 0.01,
            constant_contact_force: 1e-5,
            hertz_smoothing: 300.0,
            hunt_crossley_smoothing: 50.0,
        }
    }
}

/// One sphere / half-space pair.
#[derive(Clone, Debug, PartialEq)]
pub struct SmoothContact {
    /// Name in the file.
    pub name: String,
    /// Index of the sphere (model's contact spheres).
    pub sphere: usize,
    /// Index of the half-space.
    pub half_space: usize,
    /// Parameters.
    pub law: ContactLaw,
}

/// The force of one pair, all in ground.
#[derive(Clone, Copy, Debug)]
pub struct SphereContactForce<S> {
    /// Normal force on the sphere (N).
    pub normal: Vec3<S>,
    /// Friction force on the sphere (N).
    pub friction: Vec3<S>,
    /// Point of application (m).
    pub point: Vec3<S>,
    /// Indentation (m; negative when apart).
    pub indentation: S,
}

impl<S: Scalar> SphereContactForce<S> {
    /// Total force on the sphere (N); the half-space gets its opposite.
    pub fn total(&self) -> Vec3<S> {
        self.normal + self.friction
    }
}

/// `(1 + tanh(x)) / 2`, the law's smooth switch. Beyond `|x| = 20` it is 0 or 1 to
/// within 5e-18 (exactly so in `f64`) and is returned as that constant: dual numbers'
/// `tanh` (`sinh / cosh`) overflows to NaN derivatives past `|x| ≈ 355` (a sphere more
/// than 1.2 m from its half-space, or approaching it faster than 7 m/s).
fn switch<S: Scalar>(x: S) -> S {
    let v = x.value();
    if v > 20.0 {
        S::one()
    } else if v < -20.0 {
        S::zero()
    } else {
        x.tanh() * 0.5 + 0.5
    }
}

impl ContactLaw {
    /// Force on the sphere. `center`: sphere centre; `normal`: the half-space's unit x axis;
    /// `plane_point`: the half-space origin; all in ground. `velocity` gives the velocity of
    /// the sphere's material point at a ground point minus the half-space's there.
    pub fn force<S: Scalar>(
        &self,
        radius: f64,
        center: Vec3<S>,
        normal: Vec3<S>,
        plane_point: Vec3<S>,
        velocity: impl Fn(Vec3<S>) -> Vec3<S>,
        friction: FrictionModel,
    ) -> SphereContactForce<S> {
        let d = (center - plane_point).dot(normal) + radius;
        let point = center + normal.scale(-d * 0.5 + radius);
        let v = velocity(point);
        let vn = v.dot(normal);
        let vt = v - normal.scale(vn);
        let cf = self.constant_contact_force;
        // (4/3) k sqrt(R k) with k = E^(2/3) / 2 is (4/3) sqrt(R) E / 2^(3/2).
        let hertz =
            (4.0 / 3.0) * radius.sqrt() * self.stiffness * std::f64::consts::FRAC_1_SQRT_2 * 0.5;
        // (d² + cf)^(3/4) through square roots (cheaper than a power, also in duals).
        let r1 = (d * d + cf).sqrt();
        let fh = r1 * r1.sqrt() * hertz * switch(d * self.hertz_smoothing);
        let c = self.dissipation;
        let fhc = if c > 0.0 {
            fh * (vn * (1.5 * c) + 1.0)
                * switch((vn + 2.0 / (3.0 * c)) * self.hunt_crossley_smoothing)
        } else {
            // c -> 0+: the switch tends to 1 and the damping term vanishes.
            fh
        };
        let vslip = (vt.norm_sqr() + cf).sqrt();
        let vr = vslip * (1.0 / self.transition_velocity);
        let sat = match friction {
            FrictionModel::OpenSim => {
                if vr.value() < 1.0 {
                    vr
                } else {
                    S::one()
                }
            }
            FrictionModel::SmoothMin { epsilon } => {
                let dv = vr - 1.0;
                (vr + 1.0 - (dv * dv + epsilon * epsilon).sqrt()) * 0.5
            }
        };
        let (us, ud) = (self.static_friction, self.dynamic_friction);
        let ff = fhc
            * (sat * ((vr * vr + 1.0).recip() * (2.0 * (us - ud)) + ud)
                + vslip * self.viscous_friction);
        SphereContactForce {
            normal: normal.scale(-fhc),
            friction: vt.scale(-ff / vslip),
            point,
            indentation: d,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> ContactLaw {
        ContactLaw {
            stiffness: 3067776.0,
            dissipation: 2.0,
            static_friction: 0.8,
            dynamic_friction: 0.8,
            viscous_friction: 0.5,
            transition_velocity: 0.2,
            ..ContactLaw::default()
        }
    }

    /// Floor as in 2D_gait: x axis pointing down.
    fn floor_force(height: f64, vel: Vec3<f64>, c: f64) -> SphereContactForce<f64> {
        let l = ContactLaw {
            dissipation: c,
            ..law()
        };
        l.force(
            0.035,
            Vec3::new(0.0, height, 0.0),
            Vec3::new(0.0, -1.0, 0.0),
            Vec3::zero(),
            |_| vel,
            FrictionModel::OpenSim,
        )
    }

    #[test]
    fn pushes_up_when_indented_and_opposes_slip() {
        let f = floor_force(0.03, Vec3::new(0.5, 0.0, 0.0), 2.0);
        assert!((f.indentation - 0.005).abs() < 1e-15);
        assert!(f.normal.y > 10.0, "normal {:?}", f.normal);
        assert!(f.friction.x < 0.0);
        // Contact point half the indentation inside the sphere surface.
        assert!((f.point.y - (0.03 - 0.035 + 0.0025)).abs() < 1e-15);
    }

    #[test]
    fn hertz_value_matches_formula() {
        let f = floor_force(0.03, Vec3::zero(), 0.0);
        let k = 0.5 * 3067776.0_f64.powf(2.0 / 3.0);
        let d: f64 = 0.005;
        let expect = 4.0 / 3.0
            * k
            * (0.035 * k).sqrt()
            * (d * d + 1e-5).sqrt().powf(1.5)
            * (0.5 + 0.5 * (300.0 * d).tanh());
        assert!((f.normal.y - expect).abs() < 1e-9 * expect);
    }

    #[test]
    fn zero_dissipation_is_guarded() {
        let f = floor_force(0.03, Vec3::new(0.0, -0.3, 0.0), 0.0);
        assert!(f.normal.y.is_finite() && f.normal.y > 0.0);
    }

    #[test]
    fn negligible_when_far() {
        let f = floor_force(0.5, Vec3::zero(), 2.0);
        assert!(f.normal.y.abs() < 1e-100);
    }

    #[test]
    fn derivatives_finite_far_away_and_fast() {
        use num_dual::Dual64;
        // 2 m above the floor (Hertz switch at -600), approaching at 10 m/s (HC at -500).
        let h = Dual64::from_re(2.0).derivative();
        let f = law().force(
            0.035,
            Vec3::new(Dual64::from_re(0.0), h, Dual64::from_re(0.0)),
            Vec3::cst(Vec3::new(0.0, -1.0, 0.0)),
            Vec3::zero(),
            |_| Vec3::cst(Vec3::new(0.0, 10.0, 0.0)),
            FrictionModel::OpenSim,
        );
        assert!(f.normal.y.re.is_finite() && f.normal.y.eps.is_finite());
        assert!(switch(30.0_f64) == (30.0_f64).tanh() * 0.5 + 0.5);
        assert!(switch(-30.0_f64) == 0.0 && switch(0.0_f64) == 0.5);
    }

    #[test]
    fn smooth_friction_close_to_kinked() {
        let l = law();
        let run = |m| {
            l.force(
                0.035,
                Vec3::new(0.0, 0.03, 0.0),
                Vec3::new(0.0, -1.0, 0.0),
                Vec3::zero(),
                |_| Vec3::new(0.1, 0.0, 0.0),
                m,
            )
        };
        let a: f64 = run(FrictionModel::OpenSim).friction.x;
        let b: f64 = run(FrictionModel::SmoothMin { epsilon: 0.05 }).friction.x;
        assert!(a != b && (a - b).abs() < 0.05 * a.abs());
    }
}
