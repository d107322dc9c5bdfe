//! Four front kicks, alternating legs, arms out for balance.

use crate::STANCE_X;
use crate::easing::hump;
use crate::pose::{Pose, mirror, sides};
use crate::schedule::{Scheduled, lead};
use crate::skeleton::SIDE;
use crate::steps::{FootPlan, Style};
use glam::Vec3;

pub fn plan(m: &Scheduled, feet: &mut [FootPlan; 2]) {
    let (lead, trail) = (lead(m.side), 1 - lead(m.side));
    for k in 0..4 {
        let foot = if k % 2 == 0 { lead } else { trail };
        let k = 2.0 * k as f32;
        let style = Style {
            // Ankle 70 cm up and 78 forward: the leg nearly straight.
            height: 62.0,
            pitch: 0.9,
            reach: 78.0,
            ballistic: false,
            unweight: 0.97,
            clear: 0.0,
        };
        m.step(feet, foot, k + 0.2, k + 1.8, m.plant(SIDE[foot] * STANCE_X, 0.0), style);
    }
}

pub fn pose(m: &Scheduled, u: f32) -> Pose {
    let (d, a) = (m.side, m.amp);
    let mut pose = Pose::neutral();
    // Lean back into each kick; the arm opposite the kicking leg swings forward.
    let k = ((u - 0.2) / 2.0).floor().clamp(0.0, 3.0);
    let lean = hump(((u - 0.2 - 2.0 * k) / 1.6).clamp(0.0, 1.0));
    let kicking = if (k as usize).is_multiple_of(2) { lead(d) } else { 1 - lead(d) };
    pose.pelvis.y = -2.0 * lean;
    pose.hips.x = -0.12 * a * lean;
    pose.spine.x = -0.06 * lean;
    for arm in 0..2 {
        let forward = if arm == kicking { 0.0 } else { 16.0 * lean };
        let hand = Vec3::new(34.0, -22.0 + 10.0 * lean, 14.0 + forward);
        pose.hands[arm] = if arm == 0 { hand } else { mirror(hand) };
    }
    pose.elbows = sides(Vec3::new(0.0, -1.0, -0.3));
    pose
}
