//! Six jumping jacks: feet apart with hands overhead, then together with hands down.

use crate::STANCE_X;
use crate::easing::smoothstep;
use crate::pose::{Pose, sides};
use crate::schedule::Scheduled;
use crate::skeleton::SIDE;
use crate::steps::{FootPlan, Style};
use glam::Vec3;
use std::f32::consts::{PI, TAU};

/// Beat of the first take-off; one jump a beat, half a beat in the air.
const TAKEOFF: f32 = 1.25;

/// Crouch depth; the flight height follows so that take-off and landing speeds match the crouch's.
fn crouch(m: &Scheduled) -> f32 {
    12.0 * m.amp
}

fn jump_height(m: &Scheduled) -> f32 {
    PI * crouch(m) / 4.0
}

pub fn plan(m: &Scheduled, feet: &mut [FootPlan; 2]) {
    let style = Style { height: 1.4 * jump_height(m), pitch: 0.3, reach: 0.0, ballistic: true, unweight: 0.0, clear: 0.0 };
    for j in 0..6 {
        let x = if j % 2 == 0 { 24.0 } else { STANCE_X };
        let takeoff = TAKEOFF + j as f32;
        for (foot, side) in SIDE.iter().enumerate() {
            m.step(feet, foot, takeoff, takeoff + 0.5, m.plant(side * x, 0.0), style);
        }
    }
}

pub fn pose(m: &Scheduled, u: f32) -> Pose {
    let mut pose = Pose::neutral();
    pose.pelvis.y = pelvis_height(m, u);
    // Arms open on the way out and close on the way in, over the beat around each flight,
    // sweeping the frontal plane from hanging (0) to overhead (2.9 rad).
    let open = (0..6)
        .map(|j| {
            let s = smoothstep(u - TAKEOFF - j as f32 + 0.25);
            if j % 2 == 0 { s } else { -s }
        })
        .sum::<f32>();
    let angle = 2.9 * open;
    pose.hands = sides(Vec3::new(50.0 * angle.sin(), -50.0 * angle.cos(), 6.0));
    pose.elbows = sides(Vec3::new(0.0, 0.0, -1.0));
    pose.spine.x = -0.05 * open;
    pose.head.x = -0.08 * open;
    pose
}

/// Pelvis height relative to standing: a crouch into the first jump, parabolic flights, a dip
/// between landing and take-off, and a settle after the last. Each piece meets the next with the
/// same height and speed.
fn pelvis_height(m: &Scheduled, u: f32) -> f32 {
    let crouch = crouch(m);
    let flight = jump_height(m);
    let first = TAKEOFF;
    let last_landing = first + 5.5;
    if u < first - 1.0 || u >= last_landing + 1.0 {
        0.0
    } else if u < first {
        // Hermite: rest → rising at the speed of take-off (2πC per beat).
        let g = u - (first - 1.0);
        TAU * crouch * (g * g * g - g * g)
    } else if u >= last_landing {
        let g = u - last_landing;
        -TAU * crouch * (g * g * g - 2.0 * g * g + g)
    } else {
        let phase = (u - first).fract();
        if phase < 0.5 {
            let s = phase / 0.5;
            flight * 4.0 * s * (1.0 - s)
        } else {
            -crouch * (PI * (phase - 0.5) / 0.5).sin()
        }
    }
}
