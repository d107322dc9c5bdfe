//! Everything but the feet: the pose each move sets at each beat, blended across moves.

use glam::Vec3;

/// Everything but the feet, in the dancer's facing frame (x left, y up, z forward).
#[derive(Clone, Copy, Debug)]
pub struct Pose {
    /// Pelvis offset from its place over the feet (y from the standing height).
    pub pelvis: Vec3,
    /// Pelvis pitch (x, + forward), yaw (y, + left) and roll (z, + towards the right), radians.
    pub hips: Vec3,
    /// Spine bend, twist and side bend in the same convention, spread over three joints.
    pub spine: Vec3,
    pub head: Vec3,
    /// Wrist targets relative to each shoulder joint, in the chest's frame.
    pub hands: [Vec3; 2],
    /// Directions the elbows point to, in the chest's frame.
    pub elbows: [Vec3; 2],
    /// Wrist flex about the elbow's hinge axis, radians.
    pub wrists: [f32; 2],
}

impl Pose {
    /// Arms hanging, elbows a little back.
    pub fn neutral() -> Pose {
        Pose {
            pelvis: Vec3::ZERO,
            hips: Vec3::ZERO,
            spine: Vec3::new(0.03, 0.0, 0.0),
            head: Vec3::ZERO,
            hands: sides(Vec3::new(4.0, -50.0, 5.0)),
            elbows: sides(Vec3::new(0.2, 0.0, -1.0)),
            wrists: [0.0; 2],
        }
    }

    /// `self += w · other`: poses are blended as weighted sums whose weights add up to one.
    pub fn add_weighted(&mut self, other: &Pose, w: f32) {
        self.pelvis += w * other.pelvis;
        self.hips += w * other.hips;
        self.spine += w * other.spine;
        self.head += w * other.head;
        for i in 0..2 {
            self.hands[i] += w * other.hands[i];
            self.elbows[i] += w * other.elbows[i];
            self.wrists[i] += w * other.wrists[i];
        }
    }

    pub fn zero() -> Pose {
        Pose {
            pelvis: Vec3::ZERO,
            hips: Vec3::ZERO,
            spine: Vec3::ZERO,
            head: Vec3::ZERO,
            hands: [Vec3::ZERO; 2],
            elbows: [Vec3::ZERO; 2],
            wrists: [0.0; 2],
        }
    }
}

/// A left-side value and its mirror image for the right.
pub fn sides(left: Vec3) -> [Vec3; 2] {
    [left, mirror(left)]
}

/// The same vector on the other side (x is left).
pub fn mirror(v: Vec3) -> Vec3 {
    Vec3::new(-v.x, v.y, v.z)
}
