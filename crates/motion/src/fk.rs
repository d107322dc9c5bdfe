//! Forward kinematics: local rotations and translations → world rotations and positions.
//!
//! `world_rotation[j] = world_rotation[parent] * local_rotation[j]` and
//! `world_position[j] = world_position[parent] + world_rotation[parent] * local_translation[j]`;
//! a joint without a parent takes its local transform as its world transform.

use super::{Motion, Skeleton};
use crate::contacts::feet_by_name;
use crate::skeleton::{extent, up_axis_of};
use glam::{Quat, Vec3};

/// World transforms of one pose: `rotations` and `translations` are local, one per joint;
/// results go into `world_rotations` and `world_positions` (same length).
pub fn forward_kinematics(
    skeleton: &Skeleton,
    rotations: &[Quat],
    translations: &[Vec3],
    world_rotations: &mut [Quat],
    world_positions: &mut [Vec3],
) {
    for (j, joint) in skeleton.joints.iter().enumerate() {
        match joint.parent {
            Some(p) => {
                world_rotations[j] = (world_rotations[p] * rotations[j]).normalize();
                world_positions[j] = world_positions[p] + world_rotations[p] * translations[j];
            }
            None => {
                world_rotations[j] = rotations[j];
                world_positions[j] = translations[j];
            }
        }
    }
}

impl Motion {
    /// World rotations and positions, each row-major `frames × joints`.
    pub fn world_transforms(&self) -> (Vec<Quat>, Vec<Vec3>) {
        let n = self.skeleton.len();
        let mut rotations = vec![Quat::IDENTITY; self.rotations.len()];
        let mut positions = vec![Vec3::ZERO; self.rotations.len()];
        for frame in 0..self.frames() {
            let range = frame * n..(frame + 1) * n;
            forward_kinematics(
                &self.skeleton,
                &self.rotations[range.clone()],
                &self.translations[range.clone()],
                &mut rotations[range.clone()],
                &mut positions[range],
            );
        }
        (rotations, positions)
    }

    /// World joint positions, row-major `frames × joints`.
    pub fn world_positions(&self) -> Vec<Vec3> {
        self.world_transforms().1
    }

    /// World joint rotations, row-major `frames × joints`.
    pub fn world_rotations(&self) -> Vec<Quat> {
        self.world_transforms().0
    }

    /// The world axis the character stands along, Y (1) or Z (2), over (up to 64 evenly spaced)
    /// frames. A figure with human-named feet (see `contacts::feet_by_name`) stands along
    /// `up_axis_of` the joints' extent: people are taller than wide or deep. Other figures (a dog,
    /// a crab) may be longer than tall, so there it is the axis along which the leaf joints (feet,
    /// head, tail) lie furthest from the root on average: the legs hang down it; the extent
    /// decides a tie. A clip without frames uses its rest pose.
    pub fn up_axis(&self) -> usize {
        let (frames, n) = (self.frames(), self.skeleton.len());
        if frames == 0 {
            return self.skeleton.up_axis();
        }
        let positions = &self.world_positions();
        let sampled = || (0..frames).step_by(frames.div_ceil(64));
        let by_extent = || up_axis_of(sampled().map(|f| extent(&positions[f * n..(f + 1) * n])).sum());
        if !feet_by_name(&self.skeleton).is_empty() {
            return by_extent();
        }
        let children = self.skeleton.children();
        let leaves: Vec<usize> = (1..n).filter(|&j| children[j].is_empty()).collect();
        let hang: Vec3 = sampled().flat_map(|f| leaves.iter().map(move |&j| positions[f * n + j] - positions[f * n])).sum();
        let (y, z) = (hang.y.abs(), hang.z.abs());
        if (y - z).abs() <= 1e-3 * (y + z) {
            return by_extent();
        }
        if z > y { 2 } else { 1 }
    }

    /// World positions of the end sites, row-major `frames × joints` (`None` where a joint has
    /// no end site).
    pub fn world_end_sites(&self) -> Vec<Option<Vec3>> {
        let (rotations, positions) = self.world_transforms();
        let n = self.skeleton.len();
        (0..rotations.len())
            .map(|at| self.skeleton.joints[at % n].end_site.map(|end| positions[at] + rotations[at] * end))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use crate::Motion;
    use crate::skeleton::tests::{joint, skeleton};
    use glam::{Quat, Vec3};
    use motif_bvh::Channel::*;

    #[test]
    fn chain_positions() {
        let mut s = skeleton(vec![
            joint("root", None, [0.0, 0.0, 0.0], &[Xposition, Yposition, Zposition, Yrotation]),
            joint("arm", Some(0), [1.0, 0.0, 0.0], &[Zrotation]),
            joint("hand", Some(1), [1.0, 0.0, 0.0], &[]),
        ]);
        s.joints[2].end_site = Some(Vec3::new(0.5, 0.0, 0.0));
        let half = std::f32::consts::FRAC_PI_2;
        let motion = Motion {
            skeleton: s,
            frame_time: 0.1,
            rotations: vec![Quat::from_rotation_y(half), Quat::from_rotation_z(half), Quat::IDENTITY],
            translations: vec![Vec3::new(0.0, 2.0, 0.0), Vec3::X, Vec3::X],
        };
        let positions = motion.world_positions();
        // Yaw 90° sends +X to −Z; the arm's 90° about Z then bends the hand up (+Y).
        let expected = [Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.0, 2.0, -1.0), Vec3::new(0.0, 3.0, -1.0)];
        for (got, want) in positions.iter().zip(expected) {
            assert!((*got - want).length() < 1e-6, "{got} vs {want}");
        }
        let end = motion.world_end_sites()[2].unwrap();
        assert!((end - Vec3::new(0.0, 3.5, -1.0)).length() < 1e-6);
        assert!(motion.world_end_sites()[0].is_none());
    }

    #[test]
    fn up_axis_follows_the_frames_not_the_rest_pose() {
        // Rest pose along Y; the root's rotation lays it along Z in every frame, as a Z-up export.
        let s = skeleton(vec![
            joint("root", None, [0.0; 3], &[Xrotation]),
            joint("head", Some(0), [0.0, 1.0, 0.0], &[]),
            joint("foot", Some(0), [0.1, -0.8, 0.0], &[]),
        ]);
        assert_eq!(s.up_axis(), 1);
        let still = |root: Quat| Motion {
            skeleton: s.clone(),
            frame_time: 0.1,
            rotations: [root, Quat::IDENTITY, Quat::IDENTITY].repeat(3),
            translations: s.joints.iter().map(|j| j.offset).collect::<Vec<_>>().repeat(3),
        };
        assert_eq!(still(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2)).up_axis(), 2);
        assert_eq!(still(Quat::IDENTITY).up_axis(), 1);
        assert_eq!(still(Quat::IDENTITY).slice(0..0).up_axis(), 1);
    }
}
