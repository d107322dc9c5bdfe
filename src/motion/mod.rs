//! The one motion type that flows through Motif, its skeleton, and the maths on it.
//!
//! A [`Motion`] holds local rotations and translations per frame and joint; `rotation` converts
//! between Euler angles, quaternions, matrices and 6D; `features` builds the per-frame vectors the
//! engines learn from, and back.

use crate::bvh::Joint;
use glam::{Quat, Vec3};

/// Joints in parent-before-child order, with everything needed to write them back to BVH.
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    pub joints: Vec<Joint>,
}

/// A clip: `frames × joints` local rotations and translations on one skeleton.
///
/// Translations are the joint's local offset from its parent; for joints without position
/// channels they equal the skeleton's OFFSET on every frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    pub skeleton: Skeleton,
    /// Seconds per frame.
    pub frame_time: f64,
    /// Row-major `frames × joints`.
    pub rotations: Vec<Quat>,
    /// Row-major `frames × joints`.
    pub translations: Vec<Vec3>,
}
