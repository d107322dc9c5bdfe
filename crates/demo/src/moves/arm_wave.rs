//! Arms out to the sides, a wave running through them; knees bounce.

use super::wide_stance;
use crate::easing::hump;
use crate::pose::{Pose, mirror};
use crate::schedule::{Scheduled, lead};
use crate::steps::FootPlan;
use glam::Vec3;
use std::f32::consts::PI;

pub fn plan(m: &Scheduled, feet: &mut [FootPlan; 2]) {
    // The wave opens with the leading foot.
    wide_stance(m, feet, lead(m.side), 20.0);
}

pub fn pose(m: &Scheduled, u: f32) -> Pose {
    let (d, a) = (m.side, m.amp);
    let mut pose = Pose::neutral();
    // The wave starts in the leading arm; the other arm lags a quarter period, the elbow lags its
    // hand by a quarter and the wrist lags the elbow by another.
    let bounce = hump(u);
    pose.pelvis.y = -4.0 * a * bounce;
    let lead = lead(d);
    for arm in 0..2 {
        let phase = PI * u - if arm == lead { 0.0 } else { PI / 2.0 };
        let hand = Vec3::new(46.0, 14.0 * a * phase.sin(), 4.0);
        // Elbows down (as in the poses before and after) when the wave starts and ends.
        let elbow = Vec3::new(0.0, -phase.cos(), -0.4);
        pose.hands[arm] = if arm == 0 { hand } else { mirror(hand) };
        pose.elbows[arm] = if arm == 0 { elbow } else { mirror(elbow) };
        pose.wrists[arm] = 0.5 * (phase - PI).sin();
    }
    let wave = (PI * u).sin();
    pose.spine.z = 0.06 * wave;
    pose.head.z = -0.08 * wave;
    pose.head.x = -0.05;
    pose
}
