//! Small synthetic clips for tests: seconds to train or score, and the same on every machine.

use glam::{Quat, Vec3};
use motif_bvh::{Channel, Joint};
use motif_motion::{Motion, Skeleton};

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
pub fn dance(frames: usize, fps: f64, slide: f32) -> Motion {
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

fn leg(side: &str, x: f32) -> String {
    format!(
        "  JOINT {side}UpLeg\n  {{\n    OFFSET {x} 0 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    JOINT {side}Leg\n    {{\n      OFFSET 0 -40 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n      JOINT {side}Foot\n      {{\n        OFFSET 0 -40 0\n        CHANNELS 3 Zrotation Xrotation Yrotation\n        JOINT {side}ToeBase\n        {{\n          OFFSET 0 -5 10\n          CHANNELS 3 Zrotation Xrotation Yrotation\n          End Site\n          {{\n            OFFSET 0 0 5\n          }}\n        }}\n      }}\n    }}\n  }}\n"
    )
}

/// `frames` frames at 30 fps of a stylised stepping in place: each foot stays planted for half of
/// a 24-frame cycle (so there are contacts) and swings during the other half.
/// A procedural walk (two legs with toes, a spine) in BVH text: seconds to train.
pub fn walk_bvh(frames: usize) -> String {
    let mut text = String::from(
        "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n",
    );
    text += &leg("Left", 10.0);
    text += &leg("Right", -10.0);
    text += "  JOINT Spine\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 30 0\n    }\n  }\n}\n";
    text += &format!("MOTION\nFrames: {frames}\nFrame Time: 0.0333333\n");
    for t in 0..frames {
        let phase = t as f32 * std::f32::consts::TAU / 24.0;
        let mut row = vec![0.0, 88.0, 0.0, 0.0, 3.0 * phase.sin(), 5.0 * phase.cos()];
        for shift in [0, 12] {
            let k = (t + shift) % 24;
            // 0 while planted, a smooth bump while swinging.
            let swing = if k < 12 { 0.0 } else { (std::f32::consts::PI * (k - 12) as f32 / 12.0).sin() };
            row.extend([0.0, -35.0 * swing, 0.0]);
            row.extend([0.0, 50.0 * swing, 0.0]);
            row.extend([0.0, -10.0 * swing, 0.0]);
            row.extend([0.0, 15.0 * swing, 0.0]);
        }
        row.extend([0.0, 4.0 * phase.sin(), 8.0 * phase.cos()]);
        text += &row.iter().map(|v| format!("{v:.4}")).collect::<Vec<_>>().join(" ");
        text.push('\n');
    }
    text
}

pub fn walk(frames: usize) -> Motion {
    Motion::from_bvh(&motif_bvh::read(&walk_bvh(frames)).expect("the test walk parses"))
}
