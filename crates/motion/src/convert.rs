//! BVH channel values ↔ [`Motion`].
//!
//! Reading: a joint's rotation is the product of its rotation channels in the order the file
//! lists them (see `rotation`); its translation is its OFFSET with every position channel
//! replacing that component (Blender's reading too: the channels hold the joint's position in its
//! parent's frame, not an addition to the OFFSET).
//!
//! Writing: rotations are decomposed in each joint's own channel order and unwrapped frame to frame
//! (a continuous spin counts on past ±180° instead of jumping by 360°). A joint with fewer than
//! three rotation channels keeps only rotations about its axes; a repeated axis channel is
//! written as 0 (it composes to the identity). Translations of joints without position channels
//! are not written (BVH has nowhere to put them). A root's OFFSET is written as 0 along the axes
//! its position channels give: readers differ on whether those channels replace the OFFSET
//! (Blender, Motif) or add to it (three.js), and with 0 every reader places the root alike.

use super::rotation::{EulerOrder, axis_dquat, euler_candidates_near};
use super::{Motion, Skeleton};
use glam::{DQuat, Quat};
use motif_bvh::{Bvh, Joint};

/// Where one joint's rotation and translation channels sit in a frame.
struct ChannelMap {
    /// (axis, value index) of each rotation channel, in file order.
    rotation: Vec<(usize, usize)>,
    /// (axis, value index) of each position channel.
    translation: Vec<(usize, usize)>,
    /// The listed rotation axes (first occurrences) followed by the missing ones.
    order: EulerOrder,
    /// How many axes of `order` the file lists.
    listed_axes: usize,
}

impl ChannelMap {
    fn new(joint: &Joint) -> Self {
        let mut rotation = Vec::new();
        let mut translation = Vec::new();
        for (n, channel) in joint.channels.iter().enumerate() {
            let entry = (channel.axis(), joint.first_channel + n);
            if channel.is_rotation() { rotation.push(entry) } else { translation.push(entry) }
        }
        let mut axes: Vec<usize> = Vec::with_capacity(3);
        for &(axis, _) in &rotation {
            if !axes.contains(&axis) {
                axes.push(axis);
            }
        }
        let listed_axes = axes.len();
        axes.extend((0..3).filter(|a| !rotation.iter().any(|(b, _)| b == a)));
        let order = EulerOrder::from_axes([axes[0], axes[1], axes[2]]).expect("three distinct axes");
        ChannelMap { rotation, translation, order, listed_axes }
    }
}

impl Motion {
    /// The motion a BVH file describes, on its skeleton.
    pub fn from_bvh(bvh: &Bvh) -> Motion {
        let maps: Vec<ChannelMap> = bvh.joints.iter().map(ChannelMap::new).collect();
        let frames = bvh.frames();
        let mut rotations = Vec::with_capacity(frames * maps.len());
        let mut translations = Vec::with_capacity(frames * maps.len());
        for frame in 0..frames {
            let values = bvh.frame(frame);
            for (joint, map) in bvh.joints.iter().zip(&maps) {
                let rotation = map
                    .rotation
                    .iter()
                    .fold(DQuat::IDENTITY, |q, &(axis, index)| q * axis_dquat(axis, f64::from(values[index]).to_radians()));
                rotations.push(rotation.normalize().as_quat());
                let mut translation = joint.offset;
                for &(axis, index) in &map.translation {
                    translation[axis] = values[index];
                }
                translations.push(translation);
            }
        }
        Motion { skeleton: Skeleton { joints: bvh.joints.clone() }, frame_time: bvh.frame_time, rotations, translations }
    }

    /// BVH channel values for this motion, with the skeleton's hierarchy and channel lists.
    pub fn to_bvh(&self) -> Bvh {
        let joints = &self.skeleton.joints;
        let maps: Vec<ChannelMap> = joints.iter().map(ChannelMap::new).collect();
        let channels_per_frame = joints.iter().map(|j| j.first_channel + j.channels.len()).max().unwrap_or(0);
        let frames = self.frames();
        let mut values = vec![0.0f32; frames * channels_per_frame];
        let mut previous = vec![[0.0f32; 3]; joints.len()];
        for frame in 0..frames {
            let row = &mut values[frame * channels_per_frame..(frame + 1) * channels_per_frame];
            for (j, map) in maps.iter().enumerate() {
                let at = frame * joints.len() + j;
                if !map.rotation.is_empty() {
                    let q = self.rotations[at];
                    // The first frame takes the triple nearest zero, later ones the nearest to the
                    // frame before.
                    let angles = euler_near_listed(map, q, previous[j]);
                    previous[j] = angles;
                    let axes = map.order.axes();
                    let mut written = [false; 3];
                    for &(axis, index) in &map.rotation {
                        let slot = axes.iter().position(|&a| a == axis).unwrap();
                        row[index] = if written[axis] { 0.0 } else { angles[slot].to_degrees() };
                        written[axis] = true;
                    }
                }
                let translation = self.translations[at];
                for &(axis, index) in &map.translation {
                    row[index] = translation[axis];
                }
            }
        }
        let mut joints = joints.clone();
        for (joint, map) in joints.iter_mut().zip(&maps).filter(|(j, _)| j.parent.is_none()) {
            for &(axis, _) in &map.translation {
                joint.offset[axis] = 0.0;
            }
        }
        Bvh { joints, frame_time: self.frame_time, channels_per_frame, values, warnings: Vec::new() }
    }
}

/// The unwrapped decomposition nearest the previous frame, among those that leave the axes the
/// file does not list at zero (so nothing is written that the channels cannot hold).
fn euler_near_listed(map: &ChannelMap, q: Quat, previous: [f32; 3]) -> [f32; 3] {
    let candidates = euler_candidates_near(map.order, q, previous);
    let fits = |angles: &[f32; 3]| angles[map.listed_axes..].iter().all(|a| a.abs() < 1e-3);
    candidates.iter().find(|c| map.listed_axes == 3 || fits(c)).copied().unwrap_or(candidates[0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::angle_between;
    use crate::skeleton::tests::{joint, skeleton};
    use glam::Vec3;
    use motif_bvh::Channel::*;

    /// A three-joint chain: a 6-channel root, a ZXY joint and a joint with only Y and X rotations.
    pub(crate) fn sample_bvh(frames: usize) -> Bvh {
        let s = skeleton(vec![
            joint("Hips", None, [0.0, 10.0, 0.0], &[Xposition, Yposition, Zposition, Zrotation, Yrotation, Xrotation]),
            joint("Knee", Some(0), [0.0, -4.0, 1.0], &[Zrotation, Xrotation, Yrotation]),
            joint("Toe", Some(1), [0.0, -5.0, 0.0], &[Yrotation, Xrotation]),
        ]);
        let mut values = Vec::new();
        for f in 0..frames {
            let t = f as f32;
            values.extend([t, 10.0 + 0.1 * t, -t, 3.0 * t, 170.0 + 2.0 * t, -20.0, 10.0 * t, -45.0, 5.0, 30.0, -t]);
        }
        Bvh { joints: s.joints, frame_time: 1.0 / 30.0, channels_per_frame: 11, values, warnings: Vec::new() }
    }

    #[test]
    fn reads_channels_in_file_order() {
        let motion = Motion::from_bvh(&sample_bvh(3));
        assert_eq!(motion.frames(), 3);
        assert!((motion.fps() - 30.0).abs() < 1e-9);
        let f = 2;
        let expected = Quat::from_rotation_z(6f32.to_radians())
            * Quat::from_rotation_y(174f32.to_radians())
            * Quat::from_rotation_x((-20f32).to_radians());
        assert!(angle_between(motion.rotations[f * 3], expected) < 1e-6);
        assert_eq!(motion.translations[f * 3], Vec3::new(2.0, 10.2, -2.0));
        assert_eq!(motion.translations[f * 3 + 1], Vec3::new(0.0, -4.0, 1.0));
        let toe = Quat::from_rotation_y(30f32.to_radians()) * Quat::from_rotation_x((-2f32).to_radians());
        assert!(angle_between(motion.rotations[f * 3 + 2], toe) < 1e-6);
    }

    #[test]
    fn writes_back_the_same_values() {
        let bvh = sample_bvh(40);
        let back = Motion::from_bvh(&bvh).to_bvh();
        // The root's OFFSET (0, 10, 0) is given by its position channels, so it is written as 0.
        assert_eq!(back.joints[0].offset, Vec3::ZERO);
        assert_eq!(back.joints[1..], bvh.joints[1..]);
        assert_eq!(back.channels_per_frame, bvh.channels_per_frame);
        assert_eq!(back.frame_time, bvh.frame_time);
        for (a, b) in back.values.iter().zip(&bvh.values) {
            assert!((a - b).abs() < 1e-3, "{a} vs {b}");
        }
    }

    #[test]
    fn continuous_spin_is_unwrapped() {
        // 720° in 4° steps about each axis of a ZYX root in turn (the middle one passes gimbal
        // lock four times), the other two wobbling.
        let frames = 181;
        for spin in 3..6 {
            let mut bvh = sample_bvh(frames);
            for f in 0..frames {
                for (c, value) in (3..).zip(&mut bvh.values[f * 11 + 3..f * 11 + 6]) {
                    *value = if c == spin { 4.0 * f as f32 } else { 10.0 * (f as f32 * 0.1 + c as f32).sin() };
                }
            }
            let back = Motion::from_bvh(&bvh).to_bvh();
            for f in 0..frames {
                let (got, want) = (back.frame(f), bvh.frame(f));
                for c in 3..6 {
                    assert!((got[c] - want[c]).abs() < 1e-3, "spin {spin} frame {f} channel {c}: {} vs {}", got[c], want[c]);
                }
            }
            assert!((back.frame(frames - 1)[spin] - 720.0).abs() < 1e-3);
        }
    }

    #[test]
    fn channels_that_repeat_or_are_missing() {
        let s = skeleton(vec![joint("r", None, [0.0; 3], &[Xrotation, Yposition, Xrotation])]);
        let bvh =
            Bvh { joints: s.joints, frame_time: 0.1, channels_per_frame: 3, values: vec![10.0, 2.0, 20.0], warnings: vec![] };
        let motion = Motion::from_bvh(&bvh);
        assert!(angle_between(motion.rotations[0], Quat::from_rotation_x(30f32.to_radians())) < 1e-6);
        assert_eq!(motion.translations[0], Vec3::new(0.0, 2.0, 0.0));
        let back = motion.to_bvh();
        assert!((back.values[0] - 30.0).abs() < 1e-4 && back.values[2] == 0.0 && back.values[1] == 2.0);
    }
}
