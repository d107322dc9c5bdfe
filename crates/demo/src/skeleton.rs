//! The 31-joint CMU-style skeleton the dance is made on, and the indices of the joints it poses.

use glam::Vec3;
use motif_bvh::{Channel, Joint};
use motif_motion::Skeleton;

// Joint indices in file order (parents before children), as `skeleton` builds them.
pub const HIPS: usize = 0;
/// Per side (left, right): up-leg, leg, foot.
pub const LEG: [[usize; 3]; 2] = [[2, 3, 4], [7, 8, 9]];
pub const LOWER_BACK: usize = 11;
pub const SPINE1: usize = 13;
pub const NECK1: usize = 15;
pub const HEAD: usize = 16;
/// Per side: shoulder (clavicle), arm, fore-arm, hand.
pub const ARM: [[usize; 4]; 2] = [[17, 18, 19, 20], [24, 25, 26, 27]];
/// +1 for the left side (+X), -1 for the right.
pub const SIDE: [f32; 2] = [1.0, -1.0];

/// Builds a skeleton joint by joint: the root with position and ZYX rotation channels, every
/// other joint with ZYX rotation channels (the cgspeed CMU layout).
pub(crate) struct Builder(pub Vec<Joint>);

impl Builder {
    /// Adds a joint and returns its index.
    pub fn add(&mut self, name: &str, parent: Option<usize>, offset: [f32; 3], end: Option<[f32; 3]>) -> usize {
        let first_channel = self.0.last().map_or(0, |j| j.first_channel + j.channels.len());
        let rotation = [Channel::Zrotation, Channel::Yrotation, Channel::Xrotation];
        let channels = match parent {
            None => [[Channel::Xposition, Channel::Yposition, Channel::Zposition], rotation].concat(),
            Some(_) => rotation.to_vec(),
        };
        self.0.push(Joint {
            name: name.to_string(),
            parent,
            offset: Vec3::from(offset),
            channels,
            first_channel,
            end_site: end.map(Vec3::from),
        });
        self.0.len() - 1
    }
}

/// The 31-joint CMU-style skeleton (the cgspeed names, hierarchy and channel layout).
pub fn skeleton() -> Skeleton {
    let mut b = Builder(Vec::with_capacity(31));
    let hips = b.add("Hips", None, [0.0; 3], None);
    for (side, s) in [("Left", 1.0), ("Right", -1.0)] {
        let hip = b.add(&format!("{}HipJoint", &side[..1]), Some(hips), [0.0; 3], None);
        let up = b.add(&format!("{side}UpLeg"), Some(hip), [9.0 * s, -6.0, 0.0], None);
        let leg = b.add(&format!("{side}Leg"), Some(up), [0.0, -42.0, 0.0], None);
        let foot = b.add(&format!("{side}Foot"), Some(leg), [0.0, -41.0, 0.0], None);
        b.add(&format!("{side}ToeBase"), Some(foot), [0.0, -6.0, 13.0], Some([0.0, 0.0, 6.0]));
    }
    let lower_back = b.add("LowerBack", Some(hips), [0.0; 3], None);
    let spine = b.add("Spine", Some(lower_back), [0.0, 12.0, -1.0], None);
    let chest = b.add("Spine1", Some(spine), [0.0, 14.0, 1.0], None);
    let neck = b.add("Neck", Some(chest), [0.0; 3], None);
    let neck1 = b.add("Neck1", Some(neck), [0.0, 20.0, -1.0], None);
    b.add("Head", Some(neck1), [0.0, 8.0, 1.0], Some([0.0, 18.0, 0.0]));
    for (side, s) in [("Left", 1.0), ("Right", -1.0)] {
        let shoulder = b.add(&format!("{side}Shoulder"), Some(chest), [0.0; 3], None);
        let arm = b.add(&format!("{side}Arm"), Some(shoulder), [17.0 * s, 18.0, -2.0], None);
        let fore = b.add(&format!("{side}ForeArm"), Some(arm), [28.0 * s, 0.0, 0.0], None);
        let hand = b.add(&format!("{side}Hand"), Some(fore), [25.0 * s, 0.0, 0.0], None);
        let fingers = b.add(&format!("{side}FingerBase"), Some(hand), [0.0; 3], None);
        b.add(&format!("{side}HandIndex1"), Some(fingers), [4.0 * s, 0.0, 0.0], Some([4.0 * s, 0.0, 0.0]));
        b.add(&format!("{}Thumb", &side[..1]), Some(hand), [0.0; 3], Some([2.5 * s, 0.0, 2.5]));
    }
    Skeleton { joints: b.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_indices_name_the_joints_they_pose() {
        let skeleton = skeleton();
        let name = |j: usize| skeleton.joints[j].name.as_str();
        assert_eq!([HIPS, LOWER_BACK, SPINE1, NECK1, HEAD].map(name), ["Hips", "LowerBack", "Spine1", "Neck1", "Head"]);
        for (side, word) in ["Left", "Right"].into_iter().enumerate() {
            assert_eq!(LEG[side].map(name), ["UpLeg", "Leg", "Foot"].map(|p| format!("{word}{p}")));
            assert_eq!(name(LEG[side][2] + 1), format!("{word}ToeBase"));
            assert_eq!(ARM[side].map(name), ["Shoulder", "Arm", "ForeArm", "Hand"].map(|p| format!("{word}{p}")));
        }
    }
}
