//! A small procedural walk (two legs with toes, a spine) for the engine's tests: seconds to train.

use crate::motion::Motion;

fn leg(side: &str, x: f32) -> String {
    format!(
        "  JOINT {side}UpLeg\n  {{\n    OFFSET {x} 0 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    JOINT {side}Leg\n    {{\n      OFFSET 0 -40 0\n      CHANNELS 3 Zrotation Xrotation Yrotation\n      JOINT {side}Foot\n      {{\n        OFFSET 0 -40 0\n        CHANNELS 3 Zrotation Xrotation Yrotation\n        JOINT {side}ToeBase\n        {{\n          OFFSET 0 -5 10\n          CHANNELS 3 Zrotation Xrotation Yrotation\n          End Site\n          {{\n            OFFSET 0 0 5\n          }}\n        }}\n      }}\n    }}\n  }}\n"
    )
}

/// `frames` frames at 30 fps of a stylised stepping in place: each foot stays planted for half of
/// a 24-frame cycle (so there are contacts) and swings during the other half.
pub fn walk_bvh(frames: usize) -> String {
    let mut text = String::from("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n");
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
    Motion::from_bvh(&crate::bvh::read(&walk_bvh(frames)).expect("the test walk parses"))
}
