//! A motion on part of its skeleton: other tools (GANimator among them) drop static or finger
//! joints, so comparing their output with the original needs both on the joints they share.

use super::{Motion, Skeleton};
use glam::{Quat, Vec3};

impl Motion {
    /// The motion on the joints named in `names` only, in the order of `names` (names this
    /// skeleton lacks are skipped), so that two skeletons restricted to the same names list their
    /// joints alike. Each kept joint hangs from its nearest kept ancestor, which must come before
    /// it, and its local rotation and translation are recomputed from world transforms, so every
    /// kept joint's world pose is unchanged.
    pub fn restricted_to(&self, names: &[&str]) -> Result<Motion, String> {
        let joints = &self.skeleton.joints;
        let mut keep: Vec<usize> = Vec::with_capacity(names.len());
        for name in names {
            if let Some(j) = joints.iter().position(|joint| joint.name == *name).filter(|j| !keep.contains(j)) {
                keep.push(j);
            }
        }
        if keep.is_empty() {
            return Err("no joint is shared".into());
        }
        let mut new_index = vec![None; joints.len()];
        for (n, &j) in keep.iter().enumerate() {
            new_index[j] = Some(n);
        }
        // Nearest kept ancestor, and the rest-pose vector to it (rest rotations are identity).
        let mut kept = Vec::with_capacity(keep.len());
        let mut ancestors = Vec::with_capacity(keep.len());
        for (n, &j) in keep.iter().enumerate() {
            let mut offset = joints[j].offset;
            let mut parent = joints[j].parent;
            while let Some(p) = parent.filter(|&p| new_index[p].is_none()) {
                offset += joints[p].offset;
                parent = joints[p].parent;
            }
            if parent.is_none() && n > 0 {
                return Err(format!("joint {} has no shared ancestor: the shared joints are not one tree", joints[j].name));
            }
            if let Some(p) = parent.filter(|&p| new_index[p] > Some(n)) {
                return Err(format!("joint {} is listed before its ancestor {}", joints[j].name, joints[p].name));
            }
            ancestors.push(parent);
            let mut joint = joints[j].clone();
            joint.parent = parent.and_then(|p| new_index[p]);
            joint.offset = offset;
            kept.push(joint);
        }
        let mut first = 0;
        for joint in &mut kept {
            joint.first_channel = first;
            first += joint.channels.len();
        }
        let (world_rotations, world_positions) = self.world_transforms();
        let n = joints.len();
        let mut rotations = Vec::with_capacity(self.frames() * keep.len());
        let mut translations = Vec::with_capacity(self.frames() * keep.len());
        for frame in 0..self.frames() {
            let (rot, pos) = (&world_rotations[frame * n..][..n], &world_positions[frame * n..][..n]);
            for (&j, parent) in keep.iter().zip(&ancestors) {
                let (parent_rotation, parent_position) = match parent {
                    Some(p) => (rot[*p], pos[*p]),
                    None => (Quat::IDENTITY, Vec3::ZERO),
                };
                rotations.push((parent_rotation.inverse() * rot[j]).normalize());
                translations.push(parent_rotation.inverse() * (pos[j] - parent_position));
            }
        }
        Ok(Motion { skeleton: Skeleton { joints: kept }, frame_time: self.frame_time, rotations, translations })
    }

    /// The same motion with every length multiplied by `factor` (offsets, end sites, positions).
    pub fn scaled(&self, factor: f32) -> Motion {
        let mut out = self.clone();
        for joint in &mut out.skeleton.joints {
            joint.offset *= factor;
            joint.end_site = joint.end_site.map(|e| e * factor);
        }
        out.translations.iter_mut().for_each(|t| *t *= factor);
        out
    }

    /// Total bone length of the rest pose (a size that does not depend on which way it stands).
    pub fn bone_length_sum(&self) -> f32 {
        self.skeleton.joints.iter().skip(1).map(|j| j.offset.length()).sum()
    }
}

#[cfg(test)]
mod tests {
    use crate::{Motion, Skeleton};
    use glam::{Quat, Vec3};
    use motif_bvh::{Channel, Joint};

    /// A three-joint chain bending at both joints.
    fn chain() -> Motion {
        let joint = |name: &str, parent, offset: [f32; 3], first| Joint {
            name: name.into(),
            parent,
            offset: Vec3::from(offset),
            channels: vec![Channel::Zrotation, Channel::Xrotation, Channel::Yrotation],
            first_channel: first,
            end_site: None,
        };
        let joints = vec![
            joint("Root", None, [0.0, 0.0, 0.0], 0),
            joint("Mid", Some(0), [0.0, 1.0, 0.0], 3),
            joint("Tip", Some(1), [0.0, 1.0, 0.0], 6),
        ];
        let skeleton = Skeleton { joints };
        let mut rotations = vec![];
        let mut translations = vec![];
        for f in 0..10 {
            let a = f as f32 * 0.1;
            rotations.extend([Quat::from_rotation_y(a), Quat::from_rotation_z(a), Quat::from_rotation_x(2.0 * a)]);
            translations.extend(skeleton.joints.iter().map(|j| j.offset));
        }
        Motion { skeleton, frame_time: 1.0 / 30.0, rotations, translations }
    }

    #[test]
    fn dropping_a_middle_joint_keeps_the_others_where_they_were() {
        let full: Motion = chain();
        let part = full.restricted_to(&["Root", "Tip"]).unwrap();
        assert_eq!(part.skeleton.len(), 2);
        assert_eq!(part.skeleton.joints[1].parent, Some(0));
        assert_eq!(part.skeleton.joints[1].offset, Vec3::new(0.0, 2.0, 0.0));
        let (a, b) = (full.world_positions(), part.world_positions());
        let (ra, rb) = (full.world_rotations(), part.world_rotations());
        for f in 0..full.frames() {
            for (j, k) in [(0, 0), (2, 1)] {
                assert!((a[f * 3 + j] - b[f * 2 + k]).length() < 1e-5, "frame {f}");
                assert!(ra[f * 3 + j].angle_between(rb[f * 2 + k]) < 1e-4, "frame {f}");
            }
        }
        assert!(full.restricted_to(&["Mid", "Nope"]).is_ok());
        assert!(full.restricted_to(&["Nope"]).is_err());
        let error = full.restricted_to(&["Tip", "Root"]).unwrap_err();
        assert_eq!(error, "joint Tip is listed before its ancestor Root");
    }

    #[test]
    fn scaling_scales_positions_and_bones() {
        let full = chain();
        let big = full.scaled(3.0);
        assert!((big.bone_length_sum() - 3.0 * full.bone_length_sum()).abs() < 1e-5);
        let (a, b) = (full.world_positions(), big.world_positions());
        assert!(a.iter().zip(&b).all(|(p, q)| (*p * 3.0 - *q).length() < 1e-5));
    }
}
