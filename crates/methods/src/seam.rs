//! Temporal seam carving: the frames whose removal changes the pose least go first, one at a
//! time, with the neighbours' energies updated after each removal (a heap over a linked list:
//! O(n log n)). Lengthening inserts blends next to the frames that removal would pick first, as
//! seam insertion does for images, so calm stretches slow down and busy ones keep their speed.

use super::sample_with_cuts;
use motif_metrics::cost::squared_distance;
use motif_motion::Motion;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

pub fn seam_carve(motion: &Motion, frames: usize) -> Motion {
    let (descriptor, channels) = pose_descriptor(motion);
    sample_with_cuts(motion, &carve(&descriptor, channels, frames))
}

/// Per frame: every joint's world position relative to the root's ground point, so a pose change
/// counts in space and steady travel alone does not.
fn pose_descriptor(motion: &Motion) -> (Vec<f32>, usize) {
    let (joints, up) = (motion.skeleton.len(), motion.up_axis());
    let positions = motion.world_positions();
    let mut out = Vec::with_capacity(positions.len() * 3);
    for frame in positions.chunks_exact(joints) {
        let mut ground = frame[0];
        ground[up] = 0.0;
        out.extend(frame.iter().flat_map(|&p| (p - ground).to_array()));
    }
    (out, joints * 3)
}

/// Source times (fractional frame indices, non-decreasing) of a `target`-frame carve of the
/// `frames × channels` descriptors. The first and last frames are always kept.
pub fn carve(descriptor: &[f32], channels: usize, target: usize) -> Vec<f64> {
    let frames = descriptor.len() / channels.max(1);
    if target <= 1 || frames <= 1 {
        return vec![0.0; target];
    }
    if target <= frames {
        let mut removed = vec![false; frames];
        for f in removal_order(descriptor, channels, frames - target) {
            removed[f] = true;
        }
        return (0..frames).filter(|&f| !removed[f]).map(|f| f as f64).collect();
    }
    let mut times: Vec<f64> = (0..frames).map(|f| f as f64).collect();
    let mut current = descriptor.to_vec();
    while times.len() < target {
        let n = times.len();
        let wanted = (target - n).min(n - 2).max(1);
        let mut after = vec![false; n];
        if n == 2 {
            after[0] = true;
        } else {
            for f in removal_order(&current, channels, wanted) {
                after[f] = true;
            }
        }
        // Each marked frame gets a blend of itself and its successor right after it.
        let (mut new_times, mut new_rows) = (Vec::with_capacity(n + wanted), Vec::with_capacity((n + wanted) * channels));
        for f in 0..n {
            new_times.push(times[f]);
            new_rows.extend_from_slice(&current[f * channels..(f + 1) * channels]);
            if after[f] {
                new_times.push(0.5 * (times[f] + times[f + 1]));
                let (a, b) = (&current[f * channels..(f + 1) * channels], &current[(f + 1) * channels..(f + 2) * channels]);
                new_rows.extend(a.iter().zip(b).map(|(x, y)| 0.5 * (x + y)));
            }
        }
        times = new_times;
        current = new_rows;
    }
    times
}

/// The first `count` interior frames removed when each step removes the frame whose removal
/// makes the smallest jump between its neighbours.
fn removal_order(descriptor: &[f32], channels: usize, count: usize) -> Vec<usize> {
    let frames = descriptor.len() / channels;
    let row = |f: usize| &descriptor[f * channels..(f + 1) * channels];
    // Non-negative f32 bit patterns sort like the numbers.
    let energy = |a: usize, b: usize| squared_distance(row(a), row(b)).sqrt().to_bits();
    let mut prev: Vec<usize> = (0..frames).map(|f| f.saturating_sub(1)).collect();
    let mut next: Vec<usize> = (0..frames).map(|f| f + 1).collect();
    let mut version = vec![0u32; frames];
    let mut heap: BinaryHeap<Reverse<(u32, usize, u32)>> =
        (1..frames.saturating_sub(1)).map(|f| Reverse((energy(f - 1, f + 1), f, 0))).collect();
    let mut order = Vec::with_capacity(count);
    while order.len() < count {
        let Some(Reverse((_, f, v))) = heap.pop() else { break };
        if v != version[f] {
            continue; // stale: the frame was removed or its energy changed
        }
        version[f] = u32::MAX;
        order.push(f);
        let (p, q) = (prev[f], next[f]);
        next[p] = q;
        prev[q] = p;
        for g in [p, q] {
            if g != 0 && g != frames - 1 {
                version[g] += 1;
                heap.push(Reverse((energy(prev[g], next[g]), g, version[g])));
            }
        }
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn removes_the_held_frames_first() {
        // Moves 0..10, holds at 10 for ten frames, moves again.
        let track: Vec<f32> = (0..30).map(|t: i32| (t.min(10) + (t - 20).max(0)) as f32).collect();
        let times = carve(&track, 1, 21);
        assert_eq!(times.len(), 21);
        let held = times.iter().filter(|&&t| (10.0..20.0).contains(&t)).count();
        assert!(held <= 2, "the hold should shrink to a frame or two, kept {held}: {times:?}");
        assert_eq!((times[0], *times.last().unwrap()), (0.0, 29.0));
    }

    #[test]
    fn lengthening_blends_into_calm_stretches() {
        let track: Vec<f32> = (0..40).map(|t| if t < 20 { t as f32 * 0.1 } else { 2.0 + (t - 20) as f32 * 3.0 }).collect();
        for target in [41, 60, 79, 200] {
            let times = carve(&track, 1, target);
            assert_eq!(times.len(), target);
            assert!(times.windows(2).all(|w| w[0] <= w[1]));
        }
        let times = carve(&track, 1, 60);
        let calm = times.iter().filter(|&&t| t < 19.0).count();
        assert!(calm >= 35, "insertions should go to the slow half, {calm} frames there");
        assert_eq!(carve(&[1.0, 2.0], 1, 5).len(), 5);
        assert_eq!(carve(&[1.0], 1, 3), vec![0.0; 3]);
    }
}
