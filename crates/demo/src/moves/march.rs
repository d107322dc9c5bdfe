//! High-knee march forward four steps and back four, arms swinging.

use crate::STANCE_X;
use crate::easing::hump;
use crate::pose::{Pose, mirror, sides};
use crate::schedule::{Scheduled, lead};
use crate::skeleton::SIDE;
use crate::steps::{FootPlan, Style};
use glam::Vec3;
use std::f32::consts::PI;

pub fn plan(m: &Scheduled, feet: &mut [FootPlan; 2]) {
    let (lead, trail) = (lead(m.side), 1 - lead(m.side));
    // Forward 20, 40, 60, close; back 40, 20, 0, close.
    let pattern = [20.0, 40.0, 60.0, 60.0, 40.0, 20.0, 0.0, 0.0];
    for (k, z) in pattern.into_iter().enumerate() {
        let foot = if k % 2 == 0 { lead } else { trail };
        let k = k as f32;
        let style = Style::step(22.0 * m.amp, 0.35);
        m.step(feet, foot, k + 0.1, k + 0.8, m.plant(SIDE[foot] * STANCE_X, z), style);
    }
}

pub fn pose(m: &Scheduled, u: f32) -> Pose {
    let (d, a) = (m.side, m.amp);
    let mut pose = Pose::neutral();
    // Arms swing against the legs: the leading arm goes back as the leading leg lifts.
    let swing = -(PI * u).sin();
    pose.pelvis.y = -2.0 * a * hump(u);
    pose.hips.y = 0.08 * d * swing;
    pose.spine = Vec3::new(0.05, -0.1 * d * swing, 0.0);
    let arm = |s: f32| Vec3::new(-2.0, -38.0, 6.0 + 20.0 * s);
    let lead = lead(d);
    pose.hands[lead] = arm(swing);
    pose.hands[1 - lead] = arm(-swing);
    pose.hands[1] = mirror(pose.hands[1]);
    pose.elbows = sides(Vec3::new(0.1, -0.3, -1.0));
    pose
}
