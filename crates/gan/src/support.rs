//! The root follows the supporting foot: while a foot stands on the floor, the body moves over
//! it rather than gliding with it. A generator can pair a walk's root velocity with legs that do
//! not step (one leg held up, the other dragged along the floor); leg IK cannot hold such a foot
//! without tearing the leg, but moving the root by the foot's slip can.
//!
//! Per frame step, each leg's lowest contact joint weighs in by how near it is to the lowest of
//! them and how near its slip is to the least (a soft minimum over legs, so the supporting foot
//! leads and a swing foot passing low does not), and the root's horizontal step is corrected by the weighted mean slip while the lowest
//! foot is on its floor. In flight no foot is near the floor and nothing changes.

use crate::drift::box_blur;
use glam::Vec3;
use motif_motion::Motion;
use motif_motion::contacts::{PLANT_TOLERANCE, legs_of};
use motif_motion::locks::smoothstep;

/// How much higher than the lowest foot, in skeleton heights, a foot's weight falls by e.
const SOFTNESS: f32 = 0.005;
/// How much faster than the slowest low foot, in skeleton heights per second, a foot's weight
/// falls by e: of two feet on the floor, the one standing still bears the weight.
const SLIP_SOFTNESS: f32 = 0.06;
/// Seconds each side over which the root's correction is blurred (twice). Shorter blurs left
/// a jump's samples jerkier (the quality bench's jitter column); longer ones let the feet slip
/// a little more, which the leg IK after this holds.
const SMOOTHING: f64 = 3.0 / 30.0;

/// Moves `motion`'s root so that feet near their `floors` (one per entry of `feet`, on the `up`
/// axis) stop sliding. Rotations and the root's height are left as they are.
pub fn follow_supporting_feet(motion: &mut Motion, feet: &[usize], floors: &[f32], up: usize) {
    let (frames, n) = (motion.frames(), motion.skeleton.len());
    if frames < 2 || feet.is_empty() || floors.len() != feet.len() {
        return;
    }
    let legs: Vec<Vec<usize>> = legs_of(&motion.skeleton, feet)
        .into_iter()
        .map(|leg| leg.iter().map(|j| feet.iter().position(|f| f == j).expect("a leg is made of feet")).collect())
        .collect();
    let height = motion.skeleton.height();
    let slip_softness = SLIP_SOFTNESS * motion.frame_time as f32 * height;
    let positions = motion.world_positions();
    let at = |t: usize, k: usize| positions[t * n + feet[k]];
    let above = |t: usize, k: usize| (at(t, k)[up] - floors[k]) / height;
    let flat = Vec3::from(std::array::from_fn(|a| if a == up { 0.0 } else { 1.0 }));
    // The correction of the frame step into each frame, smoothed below before it moves the root.
    let correction = |t: usize| -> Vec3 {
        // Each leg's lowest joint over both ends of the step: the one that bears weight.
        let lift = |k: usize| above(t, k).max(above(t - 1, k));
        let lowest: Vec<(f32, usize)> =
            legs.iter().filter_map(|leg| leg.iter().map(|&k| (lift(k), k)).min_by(|a, b| a.0.total_cmp(&b.0))).collect();
        let floor = lowest.iter().map(|l| l.0).fold(f32::INFINITY, f32::min);
        // Full correction while the lowest foot is within the plant tolerance, none from twice it.
        let gate = smoothstep((2.0 * PLANT_TOLERANCE - floor) / PLANT_TOLERANCE);
        if gate <= 0.0 {
            return Vec3::ZERO;
        }
        let steps: Vec<Vec3> = lowest.iter().map(|&(_, k)| (at(t, k) - at(t - 1, k)) * flat).collect();
        let least = steps.iter().map(|s| s.length()).fold(f32::INFINITY, f32::min);
        let scores: Vec<f32> = lowest
            .iter()
            .zip(&steps)
            .map(|(&(lift, _), step)| -(lift - floor) / SOFTNESS - (step.length() - least) / slip_softness)
            .collect();
        // Weighed against the best score: where the lowest foot is not the stillest, every
        // weight alone can underflow to 0, and 0 / 0 made the root NaN from there on.
        let best = scores.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        let (mut weight, mut slip) = (0.0f32, Vec3::ZERO);
        for (&score, &step) in scores.iter().zip(&steps) {
            let w = (score - best).exp();
            weight += w;
            slip += w * step;
        }
        -gate * slip / weight
    };
    let corrections: Vec<Vec3> = (0..frames).map(|t| if t == 0 { Vec3::ZERO } else { correction(t) }).collect();
    // Which foot bears the weight changes within a frame step, and so does the correction's
    // speed: taken raw, that is a jerk in every joint. Blurred over SMOOTHING, the feet keep a
    // little slip that the leg IK after this holds.
    let radius = (SMOOTHING / motion.frame_time).round() as usize;
    let blur = |axis: usize| {
        let v: Vec<f32> = corrections.iter().map(|s| s[axis]).collect();
        box_blur(&box_blur(&v, radius), radius)
    };
    let smooth: [Vec<f32>; 3] = std::array::from_fn(blur);
    let mut shift = Vec3::ZERO;
    for (t, root) in motion.translations.iter_mut().step_by(n).enumerate().skip(1) {
        shift += Vec3::new(smooth[0][t], smooth[1][t], smooth[2][t]);
        *root += shift;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use motif_motion::contacts::{find_feet_in, floor_heights};

    /// The shared walk, its feet and their floors.
    fn walk() -> Option<(Motion, Vec<usize>, Vec<f32>)> {
        let text = motif_testdata::text("cmu_12_01_walk_pybvh.bvh")?;
        let walk = Motion::from_bvh(&motif_bvh::read(&text).unwrap()).without_reference_pose();
        let feet = find_feet_in(&walk);
        let floors = floor_heights(&walk.world_positions(), walk.skeleton.len(), &feet, walk.up_axis());
        Some((walk, feet, floors))
    }

    /// Mean horizontal speed of the lowest foot over the steps where it is on the floor.
    fn support_slip(motion: &Motion, feet: &[usize], floors: &[f32]) -> f32 {
        let (n, up, h) = (motion.skeleton.len(), motion.up_axis(), motion.skeleton.height());
        let p = motion.world_positions();
        let (mut total, mut steps) = (0.0, 0);
        for t in 1..motion.frames() {
            let lowest = (0..feet.len()).min_by(|&a, &b| p[t * n + feet[a]][up].total_cmp(&p[t * n + feet[b]][up])).unwrap();
            let (a, b) = (p[(t - 1) * n + feet[lowest]], p[t * n + feet[lowest]]);
            if b[up] - floors[lowest] < PLANT_TOLERANCE * h {
                let mut d = b - a;
                d[up] = 0.0;
                total += d.length() / h;
                steps += 1;
            }
        }
        total / steps as f32
    }

    #[test]
    fn a_gliding_walk_steps_again_and_a_clean_walk_keeps_its_path() {
        let Some((walk, feet, floors)) = walk() else { return };
        let (up, n) = (walk.up_axis(), walk.skeleton.len());
        // The captured walk barely changes: its feet already hold, so its root keeps its path.
        let mut kept = walk.clone();
        follow_supporting_feet(&mut kept, &feet, &floors, up);
        let travel = |m: &Motion| (m.translations[(m.frames() - 1) * n] - m.translations[0]).length();
        let change = (travel(&kept) - travel(&walk)).abs() / travel(&walk);
        assert!(change < 0.25, "the clean walk's travel changed by {change}");
        // The same walk dragged forward: every planted foot glides, and the correction undoes it.
        let mut glide = walk.clone();
        for t in 0..walk.frames() {
            glide.translations[t * n].z += 0.01 * walk.skeleton.height() * t as f32;
        }
        let mut fixed = glide.clone();
        follow_supporting_feet(&mut fixed, &feet, &floors, up);
        let [captured, glided, after] = [&walk, &glide, &fixed].map(|m| support_slip(m, &feet, &floors));
        eprintln!("supporting-foot slip per frame in heights: captured {captured:.4}, glided {glided:.4}, fixed {after:.4}");
        assert!(after < 0.1 * glided && after < 2.0 * captured, "the root still glides: {after} vs {glided}");
    }

    #[test]
    fn a_foot_sliding_on_its_floor_beside_a_still_raised_one_moves_the_root_finitely() {
        let Some((walk, feet, _)) = walk() else { return };
        let (up, n, h) = (walk.up_axis(), walk.skeleton.len(), walk.skeleton.height());
        let first =
            Motion { rotations: walk.rotations[..n].to_vec(), translations: walk.translations[..n].to_vec(), ..walk.clone() };
        let rest = first.world_positions();
        let legs = legs_of(&walk.skeleton, &feet);
        let lowest = |leg: &[usize]| leg.iter().copied().min_by(|&a, &b| rest[a][up].total_cmp(&rest[b][up])).unwrap();
        let (sliding, raised) = (&legs[0], &legs[1]);
        // One leg stands on its floor; the other's floor is a height below it, so it counts as
        // raised. The whole body spins about the raised foot, half a radian a frame: the standing
        // foot slides, the raised one stays. Each leg's weight alone is below f32's smallest number.
        let floors: Vec<f32> = feet.iter().map(|&f| rest[f][up] - if raised.contains(&f) { h } else { 0.0 }).collect();
        let centre = rest[lowest(raised)];
        let axis = Vec3::from(std::array::from_fn(|a| if a == up { 1.0 } else { 0.0 }));
        let mut spinning = first.clone();
        spinning.rotations.clear();
        spinning.translations.clear();
        for t in 0..60 {
            let turn = glam::Quat::from_axis_angle(axis, 0.5 * t as f32);
            let mut translations = first.translations.clone();
            translations[0] = centre + turn * (first.translations[0] - centre);
            spinning.rotations.push(turn * first.rotations[0]);
            spinning.rotations.extend_from_slice(&first.rotations[1..]);
            spinning.translations.extend(translations);
        }
        let slide = spinning.world_positions()[n + lowest(sliding)] - rest[lowest(sliding)];
        assert!(slide.length() > 0.05 * h, "the standing foot slides only {} heights a frame", slide.length() / h);
        follow_supporting_feet(&mut spinning, &feet, &floors, up);
        assert!(spinning.translations.iter().all(|v| v.is_finite()), "the root went NaN");
    }

    #[test]
    fn a_jump_in_the_air_is_left_alone() {
        let Some((walk, feet, floors)) = walk() else { return };
        let (up, n) = (walk.up_axis(), walk.skeleton.len());
        let mut flying = walk.clone();
        for t in 0..walk.frames() {
            flying.translations[t * n][up] += 0.2 * walk.skeleton.height();
        }
        let before = flying.translations.clone();
        follow_supporting_feet(&mut flying, &feet, &floors, up);
        assert_eq!(flying.translations, before);
    }
}
