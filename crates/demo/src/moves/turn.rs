//! A full turn on the spot in small steps, hands in front of the chest.

use crate::easing::ease_trapezoid;
use crate::pose::{Pose, sides};
use crate::schedule::{Scheduled, lead};
use crate::skeleton::SIDE;
use crate::steps::{FootPlan, Plant, Style};
use crate::{ANKLE_Y, STANCE_X};
use glam::{Quat, Vec3};
use std::f32::consts::TAU;

/// Share of the turn spent speeding up, and again slowing down.
const RAMP: f32 = 0.2;

/// Facing at a number of beats: a full turn with eased speed over beats 0.25–7.25.
pub fn yaw(m: &Scheduled, beats: f32) -> f32 {
    m.yaw + m.side * TAU * ease_trapezoid((beats - 0.25) / 7.0, RAMP)
}

pub fn plan(m: &Scheduled, feet: &mut [FootPlan; 2]) {
    let (lead, trail) = (lead(m.side), 1 - lead(m.side));
    // Sixteen small steps, each landing in the neutral stance of the facing a little ahead, so
    // that the planted foot never lags the pelvis by much.
    for k in 0..16 {
        let foot = if k % 2 == 0 { lead } else { trail };
        let (lift, land) = (0.5 * k as f32 + 0.05, 0.5 * k as f32 + 0.4);
        let yaw = yaw(m, land + 0.25);
        let ankle = m.origin + Quat::from_rotation_y(yaw) * Vec3::new(SIDE[foot] * STANCE_X, 0.0, 0.0);
        let to = Plant { ankle: Vec3::new(ankle.x, ANKLE_Y, ankle.z), yaw };
        m.step(feet, foot, lift, land, to, Style { unweight: 0.5, ..Style::step(5.0, 0.15) });
    }
}

pub fn pose(m: &Scheduled, u: f32) -> Pose {
    let (d, a) = (m.side, m.amp);
    let mut pose = Pose::neutral();
    // Head and chest lead the turn; the arms open as it speeds up.
    let peak = TAU / (7.0 * (1.0 - RAMP));
    let open = (yaw(m, u + 0.05) - yaw(m, u - 0.05)).abs() / (0.1 * peak);
    pose.pelvis.y = -3.0 * a;
    pose.head.y = 0.35 * d * open;
    pose.spine.y = 0.12 * d * open;
    pose.hands = sides(Vec3::new(-13.0 + 22.0 * open, -18.0 + 6.0 * open, 26.0 - 6.0 * open));
    pose.elbows = sides(Vec3::new(1.0, -0.4, 0.0));
    pose
}
