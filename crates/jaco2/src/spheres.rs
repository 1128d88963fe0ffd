//! [`Sphere`]: a collision sphere fixed on a link, and the JACO2 sphere model
//! [`JACO2_SPHERES`].

use nalgebra::Vector3;

/// A collision sphere fixed on a link: frame index (as [`Robot::fk`](crate::Robot::fk)
/// numbers them), centre in that frame (m) and radius (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Frame index: `k` is the link moved by joint `k` (1-based), `0` the base.
    pub frame: usize,
    /// Centre in the link frame (m).
    pub centre: [f64; 3],
    /// Radius (m).
    pub radius: f64,
}

impl Sphere {
    /// A sphere on frame `frame` (usable in `const`).
    pub const fn new(frame: usize, centre: [f64; 3], radius: f64) -> Self {
        Sphere {
            frame,
            centre,
            radius,
        }
    }

    /// The centre as a vector in the link frame.
    pub fn local_centre(&self) -> Vector3<f64> {
        Vector3::from(self.centre)
    }
}

/// The collision spheres of the JACO2 (j2s7s300), in the link frames of the embedded
/// URDF, in the manner of the GPMP2 and CLAMP arm models: 35 spheres.
///
/// Each link `k` carries spheres evenly spaced along the segment from its origin (the
/// axis of joint `k`) towards the origin of joint `k + 1`, the first one on the joint,
/// neighbours at most 1.2 radii apart, so that the link's axis is covered with a depth
/// of at least a third of a radius: radii 0.053 m on the shoulder links 1–2, 0.045 m on
/// the upper arm and forearm 3–4, 0.035 m on the wrist 5–6, and 0.04 m for the hand
/// body on link 7 (down to 0.09 m from joint 7). The three fingers (rigid, slightly
/// open) each carry four spheres of radius 0.02, 0.018, 0.016, 0.013 m from the finger
/// base 0.115 m below joint 7 to the fingertip 0.185 m below it (the end effector frame
/// is 0.16 m below joint 7, between the fingers). The fixed base carries none: it never
/// moves, and spheres on it would only report the table it stands on.
pub const JACO2_SPHERES: [Sphere; 35] = [
    // link 1 (shoulder yaw), towards joint 2
    Sphere::new(1, [0.0, 0.0, 0.0], 0.053),
    Sphere::new(1, [0.0, 0.0008, -0.059375], 0.053),
    // link 2 (shoulder), towards joint 3
    Sphere::new(2, [0.0, 0.0, 0.0], 0.053),
    Sphere::new(2, [0.0, -0.05125, 0.0], 0.053),
    Sphere::new(2, [0.0, -0.1025, 0.0], 0.053),
    Sphere::new(2, [0.0, -0.15375, 0.0], 0.053),
    // link 3 (upper arm), towards joint 4 (elbow)
    Sphere::new(3, [0.0, 0.0, 0.0], 0.045),
    Sphere::new(3, [0.0, 0.0, -0.05125], 0.045),
    Sphere::new(3, [0.0, 0.0, -0.1025], 0.045),
    Sphere::new(3, [0.0, 0.0, -0.15375], 0.045),
    // link 4 (forearm), towards joint 5
    Sphere::new(4, [0.0, 0.0, 0.0], 0.045),
    Sphere::new(4, [0.0, 0.051825, -0.00285], 0.045),
    Sphere::new(4, [0.0, 0.10365, -0.0057], 0.045),
    Sphere::new(4, [0.0, 0.155475, -0.00855], 0.045),
    // link 5 (wrist 1), towards joint 6
    Sphere::new(5, [0.0, 0.0, 0.0], 0.035),
    Sphere::new(5, [0.0, 0.0, -0.034583], 0.035),
    Sphere::new(5, [0.0, 0.0, -0.069167], 0.035),
    // link 6 (wrist 2), towards joint 7
    Sphere::new(6, [0.0, 0.0, 0.0], 0.035),
    Sphere::new(6, [0.0, 0.034583, 0.0], 0.035),
    Sphere::new(6, [0.0, 0.069167, 0.0], 0.035),
    // link 7: hand body
    Sphere::new(7, [0.0, 0.0, 0.0], 0.04),
    Sphere::new(7, [0.0, 0.0, -0.045], 0.04),
    Sphere::new(7, [0.0, 0.0, -0.09], 0.04),
    // finger 1
    Sphere::new(7, [0.00279, 0.03126, -0.115], 0.02),
    Sphere::new(7, [0.00302, 0.03387, -0.13833], 0.018),
    Sphere::new(7, [0.00326, 0.03647, -0.16167], 0.016),
    Sphere::new(7, [0.00349, 0.03908, -0.185], 0.013),
    // finger 2
    Sphere::new(7, [0.02226, -0.02707, -0.115], 0.02),
    Sphere::new(7, [0.02411, -0.02933, -0.13833], 0.018),
    Sphere::new(7, [0.02597, -0.03158, -0.16167], 0.016),
    Sphere::new(7, [0.02782, -0.03384, -0.185], 0.013),
    // finger 3
    Sphere::new(7, [-0.02226, -0.02707, -0.115], 0.02),
    Sphere::new(7, [-0.02411, -0.02933, -0.13833], 0.018),
    Sphere::new(7, [-0.02597, -0.03158, -0.16167], 0.016),
    Sphere::new(7, [-0.02782, -0.03384, -0.185], 0.013),
];
