//! The per-frame feature vectors the engines learn from, and their exact inverse.
//!
//! # Layout
//! This is the one place the layout is defined. Each frame is `layout.channels` values, in four
//! consecutive groups:
//!
//! 1. **Rotations**, from channel 0: for each *animated* joint in skeleton order, 6 values, the
//!    first two rows of its local rotation matrix (GANimator's 6D, see [`super::rotation`]);
//!    `layout.joints[j].rotation` is where joint `j`'s six start. Decode `(a, b)` as rows
//!    `r0 = a/|a|`, `r1 = (b − (r0·b) r0)/|…|`, `r2 = r0 × r1`; the matrix acts on column vectors
//!    (world = parent_world · local, position = parent_position + parent_world · translation).
//! 2. **Translations**, from `layout.translations`: for each joint other than the root whose local
//!    translation moves during the clip (non-root position channels that really change), 3
//!    values, its translation in its parent's frame (x, y, z, file units);
//!    `layout.joints[j].translation` is where they start. Non-root position channels that hold
//!    still are not features: the decoder writes them back from the template.
//! 3. **Root**, at `layout.root`: 3 values, one per world axis x, y, z. The up axis
//!    (`layout.up`, see [`Motion::up_axis`]: 1 for BVH's usual Y-up, 2 for Z-up exports) holds
//!    the root's absolute height; the two ground axes hold the root's displacement to the next
//!    frame in the **world frame**, `p[t+1] − p[t]` in file units per frame (the last frame
//!    repeats the one before it; a 1-frame clip has 0). For Y-up that is `[vx, y, vz]`. The
//!    decoder integrates the displacements from the template's first root position.
//! 4. **Contacts**, at `layout.contacts`: one per foot, `layout.feet[n]` at `contacts + n`: 1.0 when
//!    the foot is on the ground (speed under [`FeatureOptions::contact_speed`]), else 0.0.
//!
//! A joint is animated when it has rotation channels, is not excluded by name, and its rotation
//! leaves its first frame's by more than [`FeatureOptions::static_epsilon`] somewhere in the clip
//! (so a 1-frame clip has no animated joints). For everything that is not a feature the decoder
//! writes the template's values: frame by frame when decoding the template's own length (which
//! makes `decode(encode(m))` give back `m`), else its first frame.
//!
//! For a differentiable FK of the feet (the GAN's contact loss), everything is here: per joint on
//! `layout.chains[n]` (root → `feet[n]`), its rotation is the 6D at `joints[j].rotation` or else
//! [`Features::static_rotation`]; its translation is at `joints[j].translation` or else
//! [`Features::static_translation`]; the root's position is [`Features::root_start`] plus the
//! running sum of the displacements before the current frame, with the height as is.
//! [`Features::foot_positions`] is the reference result.

use super::contacts::{CONTACT_SPEED, contact_labels, find_feet_in};
use super::rotation::{angle_between, quat_from_6d, quat_to_6d};
use super::{Motion, Skeleton};
use glam::{Quat, Vec3};
use std::fmt;

/// Choices for [`Features::encode`].
#[derive(Clone, Debug, PartialEq)]
pub struct FeatureOptions {
    /// Joint names to use as feet for the contact labels; `None` finds them (see `contacts`).
    pub feet: Option<Vec<String>>,
    /// Joint names to leave out of the features; their values come from the template.
    pub exclude: Vec<String>,
    /// A rotation that never leaves its first frame's by more than this angle (radians) is static;
    /// a non-root translation that stays within this many skeleton heights of its first frame's
    /// is static too.
    pub static_epsilon: f32,
    /// A foot is in contact while its speed is under this many skeleton heights per second
    /// ([`CONTACT_SPEED`] by default).
    pub contact_speed: f32,
}

impl Default for FeatureOptions {
    fn default() -> Self {
        FeatureOptions { feet: None, exclude: Vec::new(), static_epsilon: 1e-5, contact_speed: CONTACT_SPEED }
    }
}

/// A joint name in [`FeatureOptions`] that the skeleton does not have.
#[derive(Clone, Debug, PartialEq)]
pub struct FeatureError {
    pub joint: String,
}

impl fmt::Display for FeatureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "no joint named `{}` in the skeleton", self.joint)
    }
}

impl std::error::Error for FeatureError {}

/// Where one joint's values sit in a feature frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct JointChannels {
    /// First of its six 6D values, when its rotation is a feature.
    pub rotation: Option<usize>,
    /// First of its three translation values, when its translation is a feature (never the root).
    pub translation: Option<usize>,
}

/// The meaning of every channel of a feature frame (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct FeatureLayout {
    /// Values per frame.
    pub channels: usize,
    /// One entry per skeleton joint.
    pub joints: Vec<JointChannels>,
    /// Start of the translation group (= number of rotation channels).
    pub translations: usize,
    /// Start of the root group: one value per world axis, see `up`.
    pub root: usize,
    /// The world axis (0, 1, 2) whose root value is the absolute height; the other two root
    /// values are per-frame displacements.
    pub up: usize,
    /// Start of the contact labels, one per foot.
    pub contacts: usize,
    /// Foot joints, in contact-channel order.
    pub feet: Vec<usize>,
    /// For each foot, the joints from the root down to it.
    pub chains: Vec<Vec<usize>>,
}

impl FeatureLayout {
    /// Joints whose rotation is a feature, in channel order.
    pub fn animated_joints(&self) -> Vec<usize> {
        (0..self.joints.len()).filter(|&j| self.joints[j].rotation.is_some()).collect()
    }

    /// A readable name for a channel, e.g. `LeftFoot.6d[2]`, `root.vx`, `root.y` (height),
    /// `contact.LeftToeBase`.
    pub fn channel_name(&self, skeleton: &Skeleton, channel: usize) -> String {
        if channel >= self.contacts {
            return format!("contact.{}", skeleton.joints[self.feet[channel - self.contacts]].name);
        }
        if channel >= self.root {
            let axis = channel - self.root;
            return format!("root.{}{}", if axis == self.up { "" } else { "v" }, ["x", "y", "z"][axis]);
        }
        let within = |start: Option<usize>, width: usize| start.filter(|&s| (s..s + width).contains(&channel));
        for (j, entry) in self.joints.iter().enumerate() {
            let name = &skeleton.joints[j].name;
            if let Some(start) = within(entry.rotation, 6) {
                return format!("{name}.6d[{}]", channel - start);
            }
            if let Some(start) = within(entry.translation, 3) {
                return format!("{name}.{}", ["x", "y", "z"][channel - start]);
            }
        }
        unreachable!("channel {channel} lies in no group of a {}-channel layout", self.channels)
    }
}

/// A motion as feature frames, with what is needed to turn frames back into a motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Features {
    pub layout: FeatureLayout,
    pub frames: usize,
    /// Row-major `frames × layout.channels`.
    pub data: Vec<f32>,
    /// The encoded motion: source of everything that is not a feature.
    pub template: Motion,
}

/// Flags per joint: `true` where the rotation stays within `epsilon` radians of its first frame
/// over the whole clip (every joint of a clip with fewer than two frames).
pub fn static_joints(motion: &Motion, epsilon: f32) -> Vec<bool> {
    let n = motion.skeleton.len();
    if motion.frames() == 0 {
        return vec![true; n];
    }
    (0..n)
        .map(|j| {
            let first = motion.rotations[j];
            (1..motion.frames()).all(|f| angle_between(motion.rotations[f * n + j], first) <= epsilon)
        })
        .collect()
}

fn joint_indices(skeleton: &Skeleton, names: &[String]) -> Result<Vec<usize>, FeatureError> {
    names.iter().map(|name| skeleton.find(name).ok_or_else(|| FeatureError { joint: name.clone() })).collect()
}

impl Features {
    /// Feature frames of `motion` (see the module documentation for the layout).
    pub fn encode(motion: &Motion, options: &FeatureOptions) -> Result<Features, FeatureError> {
        let skeleton = &motion.skeleton;
        let n = skeleton.len();
        let frames = motion.frames();
        let excluded = joint_indices(skeleton, &options.exclude)?;
        let feet = match &options.feet {
            Some(names) => joint_indices(skeleton, names)?,
            None => find_feet_in(motion),
        };
        let still = static_joints(motion, options.static_epsilon);
        let reach = options.static_epsilon * skeleton.height();

        let mut joints = vec![JointChannels::default(); n];
        let mut next = 0;
        for j in 0..n {
            let rotates = skeleton.joints[j].channels.iter().any(|c| c.is_rotation());
            if rotates && !still[j] && !excluded.contains(&j) {
                joints[j].rotation = Some(next);
                next += 6;
            }
        }
        let translations = next;
        for (j, joint) in joints.iter_mut().enumerate().skip(1) {
            let moves =
                (1..frames).any(|f| (motion.translations[f * n + j] - motion.translations[j]).abs().max_element() > reach);
            if moves && !excluded.contains(&j) {
                joint.translation = Some(next);
                next += 3;
            }
        }
        let root = next;
        let contacts = root + 3;
        let channels = contacts + feet.len();
        let chains = feet.iter().map(|&foot| skeleton.chain(foot)).collect();
        let up = motion.up_axis();
        let layout = FeatureLayout { channels, joints, translations, root, up, contacts, feet, chains };

        let labels = contact_labels(motion, &layout.feet, options.contact_speed);
        let mut data = Vec::with_capacity(frames * channels);
        for f in 0..frames {
            let rotations = motion.frame_rotations(f);
            let local = motion.frame_translations(f);
            for (j, entry) in layout.joints.iter().enumerate() {
                if entry.rotation.is_some() {
                    data.extend(quat_to_6d(rotations[j]));
                }
            }
            for (j, entry) in layout.joints.iter().enumerate() {
                if entry.translation.is_some() {
                    data.extend(local[j].to_array());
                }
            }
            let here = local[0];
            let velocity = match frames {
                1 => Vec3::ZERO,
                _ if f + 1 < frames => motion.translations[(f + 1) * n] - here,
                _ => here - motion.translations[(f - 1) * n],
            };
            data.extend((0..3).map(|axis| if axis == up { here[axis] } else { velocity[axis] }));
            data.extend(labels[f * layout.feet.len()..(f + 1) * layout.feet.len()].iter().map(|&c| f32::from(u8::from(c))));
        }
        Ok(Features { layout, frames, data, template: motion.clone() })
    }

    /// The motion that `frames` feature frames describe (`data` is `frames × channels`), on the
    /// template's skeleton and frame time. Contact channels are not needed to rebuild a pose.
    pub fn decode(&self, data: &[f32], frames: usize) -> Motion {
        let layout = &self.layout;
        assert_eq!(data.len(), frames * layout.channels, "decode: data is not {frames} frames of {} channels", layout.channels);
        let n = self.template.skeleton.len();
        let own_length = frames == self.frames;
        let mut rotations = Vec::with_capacity(frames * n);
        let mut translations = Vec::with_capacity(frames * n);
        // f64 keeps the integrated root path from drifting over long clips.
        let mut ground = self.root_start().to_array().map(f64::from);
        for f in 0..frames {
            let row = &data[f * layout.channels..(f + 1) * layout.channels];
            let source = if own_length { f } else { 0 };
            for (j, entry) in layout.joints.iter().enumerate() {
                let rotation = match entry.rotation {
                    Some(c) => quat_from_6d(&row[c..c + 6]),
                    None => self.template.rotations[source * n + j],
                };
                let translation = match entry.translation {
                    Some(c) => Vec3::from_slice(&row[c..c + 3]),
                    None => self.template.translations[source * n + j],
                };
                rotations.push(rotation);
                translations.push(translation);
            }
            let root = &row[layout.root..layout.root + 3];
            translations[f * n] =
                Vec3::from_array(std::array::from_fn(|axis| if axis == layout.up { root[axis] } else { ground[axis] as f32 }));
            for axis in (0..3).filter(|&axis| axis != layout.up) {
                ground[axis] += f64::from(root[axis]);
            }
        }
        Motion { skeleton: self.template.skeleton.clone(), frame_time: self.template.frame_time, rotations, translations }
    }

    /// The root's position in the template's first frame: where decoding starts the root path.
    pub fn root_start(&self) -> Vec3 {
        self.template.translations.first().copied().unwrap_or(Vec3::ZERO)
    }

    /// The rotation a joint without rotation features takes (the template's first frame).
    pub fn static_rotation(&self, joint: usize) -> Quat {
        self.template.rotations[joint]
    }

    /// The translation a joint without translation features takes (the template's first frame).
    pub fn static_translation(&self, joint: usize) -> Vec3 {
        self.template.translations[joint]
    }

    /// World positions of the feet, row-major `frames × feet`, for `frames` feature frames: the
    /// reference for a differentiable FK of the contact loss.
    pub fn foot_positions(&self, data: &[f32], frames: usize) -> Vec<Vec3> {
        let positions = self.decode(data, frames).world_positions();
        let n = self.template.skeleton.len();
        let positions = &positions;
        (0..frames).flat_map(|f| self.layout.feet.iter().map(move |&j| positions[f * n + j])).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;
    use crate::skeleton::tests::{joint, skeleton};
    use motif_bvh::Channel::*;

    /// A walking-ish biped: root moving forward and turning, legs swinging, a still finger, a
    /// sliding (position-channel) joint and a joint without channels.
    fn clip(frames: usize) -> Motion {
        let rot = [Zrotation, Xrotation, Yrotation];
        let s = skeleton(vec![
            joint("Hips", None, [0.0, 1.0, 0.0], &[Xposition, Yposition, Zposition, Zrotation, Xrotation, Yrotation]),
            joint("LeftUpLeg", Some(0), [0.1, -0.05, 0.0], &rot),
            joint("LeftLeg", Some(1), [0.0, -0.45, 0.0], &rot),
            joint("LeftFoot", Some(2), [0.0, -0.45, 0.0], &rot),
            joint("RightUpLeg", Some(0), [-0.1, -0.05, 0.0], &rot),
            joint("RightLeg", Some(4), [0.0, -0.45, 0.0], &rot),
            joint("RightFoot", Some(5), [0.0, -0.45, 0.0], &rot),
            joint("Spine", Some(0), [0.0, 0.2, 0.0], &[Xposition, Yposition, Zposition, Zrotation, Xrotation, Yrotation]),
            joint("Finger", Some(7), [0.3, 0.3, 0.0], &rot),
            joint("Head", Some(7), [0.0, 0.4, 0.0], &[]),
        ]);
        let mut rng = Rng::new(9);
        let finger = Quat::from_rotation_z(0.3);
        let mut rotations = Vec::new();
        let mut translations = Vec::new();
        for f in 0..frames {
            let t = f as f32 / 30.0;
            let swing = (t * 6.0).sin();
            let wobble = rng.uniform(-0.01, 0.01) as f32;
            rotations.extend([
                Quat::from_rotation_y(t * 2.0) * Quat::from_rotation_x(wobble),
                Quat::from_rotation_x(0.5 * swing),
                Quat::from_rotation_x(0.3 + 0.2 * swing),
                Quat::IDENTITY,
                Quat::from_rotation_x(-0.5 * swing),
                Quat::from_rotation_x(0.3 - 0.2 * swing),
                Quat::IDENTITY,
                Quat::from_rotation_z(0.1 * swing),
                finger,
                Quat::IDENTITY,
            ]);
            let mut local: Vec<Vec3> = s.joints.iter().map(|j| j.offset).collect();
            local[0] = Vec3::new(t, 1.0 + 0.02 * swing, 0.5 * t);
            local[7] = Vec3::new(0.0, 0.2 + 0.01 * swing, 0.0);
            translations.extend(local);
        }
        Motion { skeleton: s, frame_time: 1.0 / 30.0, rotations, translations }
    }

    #[test]
    fn layout_groups_and_names() {
        let motion = clip(60);
        let features = Features::encode(&motion, &FeatureOptions::default()).unwrap();
        let layout = &features.layout;
        // Animated: Hips, LeftUpLeg, LeftLeg, RightUpLeg, RightLeg, Spine. Static: feet, Finger.
        assert_eq!(layout.animated_joints(), vec![0, 1, 2, 4, 5, 7]);
        assert_eq!(layout.translations, 36);
        assert_eq!(layout.joints[7].translation, Some(36));
        assert_eq!((layout.root, layout.up), (39, 1));
        assert_eq!(layout.feet, vec![3, 6]);
        assert_eq!(layout.contacts, 42);
        assert_eq!(layout.channels, 44);
        assert_eq!(layout.chains, vec![vec![0, 1, 2, 3], vec![0, 4, 5, 6]]);
        assert_eq!(features.data.len(), 60 * 44);
        assert_eq!(layout.channel_name(&motion.skeleton, 8), "LeftUpLeg.6d[2]");
        assert_eq!(layout.channel_name(&motion.skeleton, 37), "Spine.y");
        assert_eq!(layout.channel_name(&motion.skeleton, 40), "root.y");
        assert_eq!(layout.channel_name(&motion.skeleton, 41), "root.vz");
        assert_eq!(layout.channel_name(&motion.skeleton, 43), "contact.RightFoot");
        // Root velocity is the world displacement to the next frame.
        let row = &features.data[10 * 44..11 * 44];
        assert!((row[39] - 1.0 / 30.0).abs() < 1e-6 && (row[41] - 0.5 / 30.0).abs() < 1e-6);
    }

    #[test]
    fn decode_inverts_encode() {
        let motion = clip(90);
        let features = Features::encode(&motion, &FeatureOptions::default()).unwrap();
        let back = features.decode(&features.data, features.frames);
        let (a, b) = (motion.world_positions(), back.world_positions());
        let worst = a.iter().zip(&b).map(|(p, q)| (*p - *q).length()).fold(0.0, f32::max);
        assert!(worst < 1e-5, "worst world position error {worst}");
        for (p, q) in motion.rotations.iter().zip(&back.rotations) {
            assert!(angle_between(*p, *q) < 1e-5);
        }
        // Another length keeps the static joints' first-frame values and integrates the root.
        let longer = features.decode(&features.data[..30 * 44].repeat(2), 60);
        assert_eq!(longer.frames(), 60);
        assert_eq!(longer.rotations[59 * 10 + 8], Quat::from_rotation_z(0.3));
        let foot = features.foot_positions(&features.data, features.frames);
        assert!((foot[2 * 40] - a[40 * 10 + 3]).length() < 1e-5);
    }

    #[test]
    fn options_exclude_and_override_feet() {
        let motion = clip(30);
        let options = FeatureOptions {
            feet: Some(vec!["LeftLeg".into()]),
            exclude: vec!["Spine".into(), "RightLeg".into()],
            ..FeatureOptions::default()
        };
        let features = Features::encode(&motion, &options).unwrap();
        assert_eq!(features.layout.animated_joints(), vec![0, 1, 2, 4]);
        assert_eq!(features.layout.joints[7].translation, None);
        assert_eq!(features.layout.feet, vec![2]);
        // Excluded joints keep their own animation when the length matches.
        let back = features.decode(&features.data, 30);
        assert_eq!(back.rotations[5 * 10 + 5], motion.rotations[5 * 10 + 5]);
        let unknown = FeatureOptions { exclude: vec!["Tail".into()], ..FeatureOptions::default() };
        let error = Features::encode(&motion, &unknown).unwrap_err();
        assert_eq!(error.to_string(), "no joint named `Tail` in the skeleton");
    }

    #[test]
    fn z_up_clips_keep_height_absolute() {
        // The same clip turned Z-up: the root's height moves to the z channel.
        let mut motion = clip(40);
        let turn = Quat::from_rotation_x(std::f32::consts::FRAC_PI_2);
        for f in 0..40 {
            motion.rotations[f * 10] = turn * motion.rotations[f * 10];
            motion.translations[f * 10] = turn * motion.translations[f * 10];
        }
        let features = Features::encode(&motion, &FeatureOptions::default()).unwrap();
        let layout = &features.layout;
        assert_eq!(layout.up, 2);
        assert_eq!(layout.channel_name(&motion.skeleton, layout.root + 1), "root.vy");
        let row = &features.data[5 * layout.channels..6 * layout.channels];
        assert_eq!(row[layout.root + 2], motion.translations[50].z);
        let back = features.decode(&features.data, 40);
        let worst = motion.world_positions().iter().zip(back.world_positions()).map(|(a, b)| a.distance(b)).fold(0.0, f32::max);
        assert!(worst < 1e-5);
    }

    #[test]
    fn single_frame_and_empty_clips() {
        let pose = clip(1);
        let features = Features::encode(&pose, &FeatureOptions::default()).unwrap();
        assert!(features.layout.animated_joints().is_empty());
        assert_eq!(&features.data[..3], &[0.0, pose.translations[0].y, 0.0]);
        assert_eq!(features.decode(&features.data, 1), pose);
        let empty = Motion { rotations: vec![], translations: vec![], ..pose };
        let features = Features::encode(&empty, &FeatureOptions::default()).unwrap();
        assert_eq!(features.decode(&[], 0).frames(), 0);
    }

    #[test]
    fn contacts_mark_planted_feet() {
        let mut motion = clip(60);
        // Hold the root still so that the static left foot really stands.
        for f in 0..60 {
            motion.translations[f * 10] = Vec3::new(0.0, 1.0, 0.0);
            motion.rotations[f * 10] = Quat::IDENTITY;
            for j in [1, 2] {
                motion.rotations[f * 10 + j] = Quat::IDENTITY;
            }
        }
        let features = Features::encode(&motion, &FeatureOptions::default()).unwrap();
        let c = features.layout.contacts;
        let channels = features.layout.channels;
        let left: Vec<f32> = (0..60).map(|f| features.data[f * channels + c]).collect();
        let right: Vec<f32> = (0..60).map(|f| features.data[f * channels + c + 1]).collect();
        assert!(left.iter().all(|&v| v == 1.0));
        assert!(right.contains(&0.0), "the swinging right foot moves");
    }
}
