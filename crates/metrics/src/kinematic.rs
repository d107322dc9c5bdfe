//! Physical plausibility metrics on world joint positions (`frames × joints`; `up` is the world
//! axis the character stands along, the other two span the floor).
//!
//! All are plain means, in the clip's own units per second; `Metrics` divides by skeleton height.

use glam::Vec3;

/// Mean speed of every joint over every frame step, units per second.
pub fn mean_joint_speed(positions: &[Vec3], joints: usize, frame_time: f64) -> f64 {
    let speeds = joint_speeds(positions, joints, frame_time);
    speeds.iter().sum::<f64>() / speeds.len().max(1) as f64
}

/// Each joint's mean speed over every frame step, units per second (0 for fewer than 2 frames).
pub fn joint_speeds(positions: &[Vec3], joints: usize, frame_time: f64) -> Vec<f64> {
    let frames = positions.len() / joints.max(1);
    let mut speeds = vec![0.0; joints];
    if frames < 2 {
        return speeds;
    }
    for (a, b) in positions.chunks_exact(joints).zip(positions.chunks_exact(joints).skip(1)) {
        for ((speed, p), q) in speeds.iter_mut().zip(a).zip(b) {
            *speed += (*q - *p).length() as f64;
        }
    }
    speeds.iter_mut().for_each(|s| *s /= (frames - 1) as f64 * frame_time);
    speeds
}

/// Mean magnitude of the third finite difference (jerk) over all joints, units per second³.
pub fn mean_jerk(positions: &[Vec3], joints: usize, frame_time: f64) -> f64 {
    let jerks = joint_jerks(positions, joints, frame_time);
    jerks.iter().map(|j| j.mean).sum::<f64>() / jerks.len().max(1) as f64
}

/// One joint's jerk over a motion, units per second³.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jerk {
    pub mean: f64,
    pub peak: f64,
    /// The frame the peak is at (the last of the four it spans).
    pub peak_frame: usize,
}

/// Each joint's jerk (third finite difference of its position); zero for fewer than 4 frames.
pub fn joint_jerks(positions: &[Vec3], joints: usize, frame_time: f64) -> Vec<Jerk> {
    let frames = positions.len() / joints.max(1);
    let mut out = vec![Jerk::default(); joints];
    if frames < 4 {
        return out;
    }
    let at = |t: usize, j: usize| positions[t * joints + j];
    let scale = frame_time.powi(3);
    for t in 3..frames {
        for (j, jerk) in out.iter_mut().enumerate() {
            let v = (at(t, j) - 3.0 * at(t - 1, j) + 3.0 * at(t - 2, j) - at(t - 3, j)).length() as f64 / scale;
            jerk.mean += v / (frames - 3) as f64;
            if v > jerk.peak {
                (jerk.peak, jerk.peak_frame) = (v, t);
            }
        }
    }
    out
}

/// Length of `v` along the floor.
pub fn horizontal_length(v: Vec3, up: usize) -> f64 {
    let mut flat = v;
    flat[up] = 0.0;
    flat.length() as f64
}

/// Diagonal of the floor-plane bounding box of one joint's path, the box stretched along the
/// path's net travel by `further` times that travel: 0 measures the path as it is, 1 as if it
/// went on as far again (a walk twice as long covers twice the ground, a dance on the spot
/// hardly more).
pub fn horizontal_extent(positions: &[Vec3], joints: usize, joint: usize, up: usize, further: f64) -> f64 {
    let mut path = positions.iter().skip(joint).step_by(joints.max(1));
    let Some(&first) = path.next() else { return 0.0 };
    let (mut lo, mut hi, mut last) = (first, first, first);
    for &p in path {
        lo = lo.min(p);
        hi = hi.max(p);
        last = p;
    }
    horizontal_length(hi - lo + (last - first).abs() * further as f32, up)
}

/// A foot is planted while it is within `tolerance` of its ground height; ground heights are
/// given per foot (the lowest height that foot reaches in the original clip).
pub struct Ground<'a> {
    pub up: usize,
    pub feet: &'a [usize],
    pub heights: &'a [f32],
    pub tolerance: f32,
}

/// Mean horizontal speed of feet over the frame steps where they stay planted, units per second
/// (0 when no foot is ever planted).
pub fn foot_skating(positions: &[Vec3], joints: usize, frame_time: f64, ground: &Ground) -> f64 {
    let frames = positions.len() / joints.max(1);
    let (mut total, mut steps) = (0.0f64, 0usize);
    for (&foot, &floor) in ground.feet.iter().zip(ground.heights) {
        let planted = |p: Vec3| p[ground.up] <= floor + ground.tolerance;
        for t in 1..frames {
            let (a, b) = (positions[(t - 1) * joints + foot], positions[t * joints + foot]);
            if planted(a) && planted(b) {
                total += horizontal_length(b - a, ground.up);
                steps += 1;
            }
        }
    }
    if steps == 0 { 0.0 } else { total / steps as f64 / frame_time }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two feet stepping in place; `slide` moves the planted foot forward while it is down.
    fn stepping(frames: usize, slide: f32) -> Vec<Vec3> {
        (0..frames)
            .flat_map(|t| {
                let phase = (t as f32 / 20.0 * std::f32::consts::TAU).sin();
                let (left_up, right_up) = (phase.max(0.0) * 0.1, (-phase).max(0.0) * 0.1);
                let left = Vec3::new(0.2 + if left_up == 0.0 { slide * t as f32 } else { 0.0 }, left_up, 0.0);
                [Vec3::new(0.0, 1.0, 0.0), left, Vec3::new(-0.2, right_up, 0.0)]
            })
            .collect()
    }

    #[test]
    fn sliding_planted_foot_skates_and_clean_steps_do_not() {
        let feet = [1, 2];
        let clean = stepping(200, 0.0);
        let heights = motif_motion::contacts::floor_heights(&clean, 3, &feet, 1);
        let ground = Ground { up: 1, feet: &feet, heights: &heights, tolerance: 0.01 };
        assert!(foot_skating(&clean, 3, 1.0 / 30.0, &ground) < 1e-9);
        let sliding = stepping(200, 0.01);
        let skate = foot_skating(&sliding, 3, 1.0 / 30.0, &ground);
        assert!(skate > 0.05, "{skate}");
    }

    #[test]
    fn speed_halves_when_the_same_path_takes_twice_the_frames() {
        let path = |n: usize| (0..n).map(|t| Vec3::new((t as f32 / (n - 1) as f32 * 3.0).sin(), 0.0, 0.0)).collect::<Vec<_>>();
        let ratio = mean_joint_speed(&path(401), 1, 0.01) / mean_joint_speed(&path(201), 1, 0.01);
        assert!((ratio - 0.5).abs() < 0.01, "{ratio}");
    }

    #[test]
    fn jerk_is_zero_on_constant_acceleration_and_extent_measures_the_box() {
        let path: Vec<Vec3> = (0..50).map(|t| Vec3::new((t * t) as f32, 0.0, 2.0 * t as f32)).collect();
        assert!(mean_jerk(&path, 1, 0.1) < 1e-3);
        let extent = horizontal_extent(&path, 1, 0, 1, 0.0);
        assert!((extent - (49.0f64 * 49.0).hypot(98.0)).abs() < 1e-3);
        // Z up: the floor is x/y, and this path runs straight up.
        assert!((horizontal_extent(&path, 1, 0, 2, 0.0) - 49.0 * 49.0).abs() < 1e-3);
        // Going on as far again along a path that only goes one way doubles the box.
        assert!((horizontal_extent(&path, 1, 0, 1, 1.0) - 2.0 * extent).abs() < 1e-3);
        // A path that comes back where it started has no travel to stretch the box along.
        let there_and_back: Vec<Vec3> = (0..50).map(|t| Vec3::new((t as f32 / 49.0 * 6.3).sin(), 0.0, 0.0)).collect();
        let as_is = horizontal_extent(&there_and_back, 1, 0, 1, 0.0);
        assert!((horizontal_extent(&there_and_back, 1, 0, 1, 3.0) - as_is).abs() < 0.05 * as_is);
    }
}
