//! Method tests.

use super::*;
use motif_demo::fixtures::dance as synthetic_dance;

/// A real clip from `../shared/bvh`, or `None` where it is absent (see `motif_testdata`).
fn real_clip(file: &str) -> Option<Motion> {
    motif_testdata::text(file).map(|text| Motion::from_bvh(&motif_bvh::read(&text).expect("shared BVH files parse")))
}

fn assert_lengths(motion: &Motion, what: &str) {
    let n = motion.frames();
    for frames in [0, 1, 2, n / 3, n / 2, n.saturating_sub(1), n, n + 1, 2 * n, 3 * n + 7] {
        for method in Method::ALL {
            let out = run(method, motion, frames, 5);
            assert_eq!(out.frames(), frames, "{what}: {} to {frames}", method.name());
            assert_eq!(out.frame_time, motion.frame_time, "{what}: {} keeps the frame rate", method.name());
            assert!(out.is_finite());
        }
    }
}

#[test]
fn every_method_gives_exactly_the_requested_length() {
    assert_lengths(&synthetic_dance(150, 30.0, 0.0), "synthetic");
    let empty = Motion { rotations: vec![], translations: vec![], ..synthetic_dance(1, 30.0, 0.0) };
    for method in Method::ALL {
        assert_eq!(run(method, &empty, 4, 0).frames(), 4);
    }
    // A walk, 60 unrelated face poses on a 163-joint rig, four rotation orders, one frame.
    for file in [
        "cmu_12_01_walk_pybvh.bvh",
        "makehuman_face-poseunits.bvh",
        "pybvh_bvh_example_mixed_orders.bvh",
        "makehuman_benchmark_pose.bvh",
    ] {
        if let Some(clip) = real_clip(file) {
            assert_lengths(&clip, file);
        }
    }
}

#[test]
fn names_round_trip_and_labels_differ() {
    for method in Method::ALL {
        assert_eq!(Method::from_name(method.name()), Some(method));
    }
    assert_eq!(Method::from_name("gan2"), None);
    let labels: std::collections::HashSet<_> = Method::ALL.iter().map(|m| m.label()).collect();
    assert_eq!(labels.len(), Method::ALL.len());
}

#[test]
fn cuts_keep_the_root_moving_without_jumps() {
    // Root walks 1 unit per second in a straight line: dropping frames must not teleport it
    // across the floor (its height follows the pose, which does jump at a cut).
    let clip = synthetic_dance(300, 30.0, 1.0);
    let out = drop_frames(&clip, 100, 3);
    let step = |m: &Motion, k: usize| {
        let d = m.translations[k * 9] - m.translations[(k - 1) * 9];
        d.x.hypot(d.z)
    };
    let largest = (1..out.frames()).map(|k| step(&out, k)).fold(0.0, f32::max);
    let source = (1..clip.frames()).map(|k| step(&clip, k)).fold(0.0, f32::max);
    assert!(largest <= source * 1.01, "root steps {largest} vs source {source}");
}

#[test]
fn matching_keeps_locks_verbatim_and_closes_loops_on_shared_clips() {
    use motif_metrics::score_constraints;
    use motif_motion::locks::{Constraints, Lock};
    for file in ["cmu_12_01_walk_pybvh.bvh", "rokoko_jesse_dance.bvh"] {
        let Some(clip) = real_clip(file) else { continue };
        let clip = clip.without_reference_pose();
        let frames = clip.frames();
        for (length, constraints) in motif_testdata::lock_cases(frames) {
            let out = motion_matching_constrained(&clip, length, 3, &constraints).unwrap();
            let back = Motion::from_bvh(&motif_bvh::read(&motif_bvh::write(&out.to_bvh())).unwrap());
            assert_eq!(back.frames(), length);
            let placements = constraints.place(frames, length).unwrap();
            let scores = score_constraints(&clip, &back, &placements, constraints.looping.is_some());
            assert!(scores.locked_error < 1e-4, "{file} {constraints:?}: locked frames off by {} rad", scores.locked_error);
            assert!(
                scores.pops().is_empty(),
                "{file} {constraints:?}: {:?} (largest {})",
                scores.pops(),
                scores.original_largest_change
            );
            assert_eq!(
                scores.seams.len(),
                placements.iter().map(|p| usize::from(p.at > 0) + usize::from(p.result().end < length)).sum::<usize>()
                    + usize::from(constraints.looping.is_some())
            );
        }
        let overlapping = Constraints {
            locks: vec![Lock { frames: 0..30, at: Some(0) }, Lock { frames: 40..60, at: Some(20) }],
            looping: None,
        };
        assert!(motion_matching_constrained(&clip, frames, 3, &overlapping).unwrap_err().contains("overlap"));
    }
}
