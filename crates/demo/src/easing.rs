//! Easing curves the moves are timed with.

use std::f32::consts::{PI, TAU};

pub fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// sin²(πs): 0 with zero slope at both ends, 1 in the middle.
pub fn hump(s: f32) -> f32 {
    (PI * s).sin().powi(2)
}

/// Position along 0..1 of a motion whose speed ramps up and down with half-cosines over the
/// first and last `ramp` share of the time (0 < ramp ≤ 0.5) and is constant in between.
pub fn ease_trapezoid(x: f32, ramp: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    let speed = 1.0 / (1.0 - ramp);
    let ramp_up = |x: f32| speed * (x / 2.0 - ramp / TAU * (PI * x / ramp).sin());
    if x < ramp {
        ramp_up(x)
    } else if x <= 1.0 - ramp {
        speed * (ramp / 2.0 + x - ramp)
    } else {
        1.0 - ramp_up(1.0 - x)
    }
}

/// Smoothstep interpolation of values given at whole beats 0, 1, 2, …
pub fn keyframes(values: &[f32], beats: f32) -> f32 {
    let last = values.len() - 1;
    let k = (beats.max(0.0).floor() as usize).min(last);
    let next = (k + 1).min(last);
    values[k] + (values[next] - values[k]) * smoothstep(beats - k as f32)
}

/// Smooth minimum (C¹), never above `min(a, b)`.
pub fn smooth_min(a: f32, b: f32, k: f32) -> f32 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k / 4.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn easing_helpers() {
        for ramp in [0.1, 0.2, 0.5] {
            assert_eq!(ease_trapezoid(0.0, ramp), 0.0);
            assert!((ease_trapezoid(1.0, ramp) - 1.0).abs() < 1e-6);
            assert!((ease_trapezoid(0.5, ramp) - 0.5).abs() < 1e-6);
            // Continuous where the pieces meet.
            let x = ramp;
            assert!((ease_trapezoid(x - 1e-4, ramp) - ease_trapezoid(x + 1e-4, ramp)).abs() < 1e-3);
        }
        assert!(smooth_min(1.0, 5.0, 3.0) == 1.0);
        assert!(smooth_min(2.0, 2.0, 3.0) < 2.0);
    }
}
