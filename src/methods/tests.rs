//! Method tests, and the clips the method and metric tests share.

use super::*;
use crate::bvh::{Channel, Joint};
use crate::motion::Skeleton;
use glam::{Quat, Vec3};

/// A real clip from `../shared/bvh`, or `None` (with a message saying the test was skipped).
pub(crate) fn real_clip(file: &str) -> Option<Motion> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/bvh/").to_string() + file;
    match std::fs::read_to_string(&path) {
        Ok(text) => Some(Motion::from_bvh(&crate::bvh::read(&text).expect("shared BVH files parse"))),
        Err(_) => {
            eprintln!("skipped: {path} is absent");
            None
        }
    }
}

fn joint(name: &str, parent: Option<usize>, offset: [f32; 3], channels: &[Channel], first: usize) -> Joint {
    Joint {
        name: name.to_string(),
        parent,
        offset: Vec3::from(offset),
        channels: channels.to_vec(),
        first_channel: first,
        end_site: None,
    }
}

/// A small synthetic dance at `fps`: spine, arms and head move through a new pattern every
/// second, the hips bob, and the feet lift straight up and come down where they left (so planted
/// feet never slide), unless `slide` moves the root forward by that many units per second,
/// dragging the planted feet along.
pub(crate) fn synthetic_dance(frames: usize, fps: f64, slide: f32) -> Motion {
    use Channel::*;
    let pos_rot = [Xposition, Yposition, Zposition, Zrotation, Xrotation, Yrotation];
    let rot = [Zrotation, Xrotation, Yrotation];
    let foot = [Yposition, Zrotation, Xrotation, Yrotation];
    let joints = vec![
        joint("Hips", None, [0.0, 1.0, 0.0], &pos_rot, 0),
        joint("LeftUpLeg", Some(0), [0.1, 0.0, 0.0], &rot, 6),
        joint("LeftFoot", Some(1), [0.0, -0.9, 0.0], &foot, 9),
        joint("RightUpLeg", Some(0), [-0.1, 0.0, 0.0], &rot, 13),
        joint("RightFoot", Some(3), [0.0, -0.9, 0.0], &foot, 16),
        joint("Spine", Some(0), [0.0, 0.3, 0.0], &rot, 20),
        joint("LeftArm", Some(5), [0.2, 0.2, 0.0], &rot, 23),
        joint("RightArm", Some(5), [-0.2, 0.2, 0.0], &rot, 26),
        joint("Head", Some(5), [0.0, 0.4, 0.0], &rot, 29),
    ];
    let skeleton = Skeleton { joints };
    let mut rotations = Vec::with_capacity(frames * 9);
    let mut translations = Vec::with_capacity(frames * 9);
    for f in 0..frames {
        let t = f as f32 / fps as f32;
        let phrase = (t as usize % 4) as f32;
        let beat = t * std::f32::consts::TAU * (0.8 + 0.3 * phrase);
        let (lift_l, lift_r) = (beat.sin().max(0.0) * 0.1, (-beat.sin()).max(0.0) * 0.1);
        let root = Vec3::new(slide * t, 1.0 - 0.5 * (lift_l + lift_r), 0.0);
        let spin = |a: f32, b: f32| Quat::from_rotation_y(a) * Quat::from_rotation_x(b);
        rotations.extend([
            Quat::IDENTITY,
            Quat::IDENTITY,
            Quat::IDENTITY,
            Quat::IDENTITY,
            Quat::IDENTITY,
            spin(0.2 * beat.cos(), 0.1 * phrase * beat.sin()),
            Quat::from_rotation_z(0.5 + 0.6 * (beat + phrase).sin()),
            Quat::from_rotation_z(-0.5 - 0.6 * (beat * (1.0 + 0.2 * phrase)).cos()),
            spin(0.3 * (beat * 0.5).sin(), 0.1),
        ]);
        let offsets = skeleton.joints.iter().map(|j| j.offset);
        translations.extend(offsets.enumerate().map(|(j, offset)| match j {
            0 => root,
            2 => offset + Vec3::Y * lift_l,
            4 => offset + Vec3::Y * lift_r,
            _ => offset,
        }));
    }
    Motion { skeleton, frame_time: 1.0 / fps, rotations, translations }
}

fn assert_lengths(motion: &Motion, what: &str) {
    let n = motion.frames();
    for frames in [0, 1, 2, n / 3, n / 2, n.saturating_sub(1), n, n + 1, 2 * n, 3 * n + 7] {
        for method in Method::ALL {
            let out = run(method, motion, frames, 5);
            assert_eq!(out.frames(), frames, "{what}: {} to {frames}", method.name());
            assert_eq!(out.frame_time, motion.frame_time, "{what}: {} keeps the frame rate", method.name());
            assert!(out.rotations.iter().all(|q| q.is_finite()) && out.translations.iter().all(|p| p.is_finite()));
        }
    }
}

#[test]
fn every_method_gives_exactly_the_requested_length() {
    assert_lengths(&synthetic_dance(150, 30.0, 0.0), "synthetic");
    let empty = Motion { rotations: vec![], translations: vec![], ..synthetic_dance(1, 30.0, 0.0) };
    for method in Method::ALL {
        assert_eq!(run(method, &empty, 4, 0).frames(), 4);
    }
    // A walk, 60 unrelated face poses on a 163-joint rig, four rotation orders, one frame.
    for file in ["cmu_12_01_walk_pybvh.bvh", "makehuman_face-poseunits.bvh", "pybvh_bvh_example_mixed_orders.bvh", "makehuman_benchmark_pose.bvh"] {
        if let Some(clip) = real_clip(file) {
            assert_lengths(&clip, file);
        }
    }
}

#[test]
fn names_round_trip_and_labels_differ() {
    for method in Method::ALL {
        assert_eq!(Method::from_name(method.name()), Some(method));
    }
    assert_eq!(Method::from_name("gan2"), None);
    let labels: std::collections::HashSet<_> = Method::ALL.iter().map(|m| m.label()).collect();
    assert_eq!(labels.len(), Method::ALL.len());
}

#[test]
fn cuts_keep_the_root_moving_without_jumps() {
    // Root walks 1 unit per second in a straight line: dropping frames must not teleport it
    // across the floor (its height follows the pose, which does jump at a cut).
    let clip = synthetic_dance(300, 30.0, 1.0);
    let out = drop_frames(&clip, 100, 3);
    let step = |m: &Motion, k: usize| {
        let d = m.translations[k * 9] - m.translations[(k - 1) * 9];
        d.x.hypot(d.z)
    };
    let largest = (1..out.frames()).map(|k| step(&out, k)).fold(0.0, f32::max);
    let source = (1..clip.frames()).map(|k| step(&clip, k)).fold(0.0, f32::max);
    assert!(largest <= source * 1.01, "root steps {largest} vs source {source}");
}
