//! The one motion type that flows through Motif, its skeleton, and the maths on it.
//!
//! A [`Motion`] holds local rotations and translations per frame and joint; `rotation` converts
//! between Euler angles, quaternions, matrices and 6D; `fk` computes world transforms;
//! `features` builds the per-frame vectors the engines learn from, and back; `contacts` finds
//! feet and their ground contacts; `resample` changes the frame rate or length.

pub mod contacts;
mod convert;
pub mod features;
mod fk;
pub mod ik;
pub mod length;
pub mod locks;
#[cfg(test)]
mod real_files;
mod reference_pose;
pub mod resample;
pub mod rng;
pub mod rotation;
mod skeleton;
mod subset;

pub use fk::forward_kinematics;

use glam::{Quat, Vec3};
use motif_bvh::Joint;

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

impl Motion {
    /// Every rotation and translation is a number (a diverged model's output may not be).
    pub fn is_finite(&self) -> bool {
        self.rotations.iter().all(|q| q.is_finite()) && self.translations.iter().all(|p| p.is_finite())
    }

    pub fn frames(&self) -> usize {
        if self.skeleton.is_empty() { 0 } else { self.rotations.len() / self.skeleton.len() }
    }

    /// Frames per second (`1 / frame_time`).
    pub fn fps(&self) -> f64 {
        1.0 / self.frame_time
    }

    /// Seconds from the first frame to the last.
    pub fn duration(&self) -> f64 {
        length::duration(self.frames(), self.frame_time)
    }

    /// Local rotations of one frame, one per joint.
    pub fn frame_rotations(&self, frame: usize) -> &[Quat] {
        let n = self.skeleton.len();
        &self.rotations[frame * n..(frame + 1) * n]
    }

    /// Local translations of one frame, one per joint.
    pub fn frame_translations(&self, frame: usize) -> &[Vec3] {
        let n = self.skeleton.len();
        &self.translations[frame * n..(frame + 1) * n]
    }

    /// The frames in `range`, e.g. to drop an exporter's T-pose first frame.
    pub fn slice(&self, range: std::ops::Range<usize>) -> Motion {
        let n = self.skeleton.len();
        let span = range.start * n..range.end * n;
        Motion {
            skeleton: self.skeleton.clone(),
            frame_time: self.frame_time,
            rotations: self.rotations[span.clone()].to_vec(),
            translations: self.translations[span].to_vec(),
        }
    }
}
