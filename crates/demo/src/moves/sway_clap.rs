//! Wide stance, hips swaying side to side, a clap on every beat.

use super::wide_stance;
use crate::easing::hump;
use crate::pose::{Pose, sides};
use crate::schedule::{Scheduled, lead};
use crate::steps::FootPlan;
use glam::Vec3;
use std::f32::consts::PI;

pub fn plan(m: &Scheduled, feet: &mut [FootPlan; 2]) {
    wide_stance(m, feet, 1 - lead(m.side), 22.0);
}

pub fn pose(m: &Scheduled, u: f32) -> Pose {
    let a = m.amp;
    let mut pose = Pose::neutral();
    // Hips sway one side a beat; hands clap in front of the face on every beat, following the sway.
    let sway = (PI * u).sin();
    let clap = (PI * u).cos().powi(2);
    pose.pelvis = Vec3::new(7.0 * a * sway, -5.0 - 2.0 * a * hump(u), 0.0);
    pose.hips.z = -0.08 * sway;
    pose.spine.z = 0.12 * sway;
    pose.head.x = 0.1 * clap;
    let centre = 10.0 * sway;
    let half_gap = 1.5 + 13.0 * (1.0 - clap);
    // Shoulder joints sit 17 cm either side of the chest centre.
    pose.hands[0] = Vec3::new(centre + half_gap - 17.0, 8.0, 28.0);
    pose.hands[1] = Vec3::new(centre - half_gap + 17.0, 8.0, 28.0);
    pose.elbows = sides(Vec3::new(1.0, -1.0, 0.0));
    pose.wrists = [-0.2; 2];
    pose
}
