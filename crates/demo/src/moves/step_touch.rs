//! Step to the side, bring the other foot in to touch; arms swing with the travel.

use crate::STANCE_X;
use crate::easing::{hump, keyframes};
use crate::pose::{Pose, sides};
use crate::schedule::{Scheduled, lead};
use crate::steps::{FootPlan, Style};
use glam::Vec3;

pub fn plan(m: &Scheduled, feet: &mut [FootPlan; 2]) {
    let d = m.side;
    let (lead, trail) = (lead(d), 1 - lead(d));
    // (foot, x): out, touch, across, touch, out, touch, home, home.
    let pattern = [
        (lead, 25.0),
        (trail, 5.0),
        (trail, -25.0),
        (lead, -5.0),
        (lead, 25.0),
        (trail, 5.0),
        (trail, -STANCE_X),
        (lead, STANCE_X),
    ];
    for (k, (foot, x)) in pattern.into_iter().enumerate() {
        let k = k as f32;
        m.step(feet, foot, k + 0.15, k + 0.75, m.plant(d * x, 0.0), Style::step(8.0, 0.2));
    }
}

pub fn pose(m: &Scheduled, u: f32) -> Pose {
    let (d, a) = (m.side, m.amp);
    let mut pose = Pose::neutral();
    // Where the feet take the body (-1..1 towards the leading side), beat by beat.
    let travel = d * keyframes(&[0.0, 0.5, 1.0, 0.0, -1.0, 0.0, 1.0, 0.5, 0.0], u);
    let dip = hump(u - 0.25);
    pose.pelvis.y = -3.0 * a * dip;
    pose.hips.z = -0.05 * travel;
    pose.spine.z = 0.06 * travel;
    pose.head.z = -0.05 * travel;
    let swing = Vec3::new(12.0 * travel, 4.0 * dip, 0.0);
    pose.hands = sides(Vec3::new(-4.0, -30.0, 24.0)).map(|h| h + swing);
    pose.elbows = sides(Vec3::new(0.5, -1.0, -0.5));
    pose.wrists = [0.3; 2];
    pose
}
