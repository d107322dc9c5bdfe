use super::*;
use motif_bvh as bvh;

fn walk() -> Option<Motion> {
    let text = motif_testdata::text("cmu_12_01_walk_pybvh.bvh")?;
    Some(Motion::from_bvh(&bvh::read(&text).unwrap()).without_reference_pose())
}

fn lock(frames: Range<usize>) -> Lock {
    Lock { frames, at: None }
}

/// The largest frame change of the original, over all joints and frames.
fn largest_change(motion: &Motion) -> f32 {
    (1..motion.frames()).map(|t| frame_change(motion, t)).fold(0.0, f32::max)
}

#[test]
fn placement_is_proportional_and_bad_locks_are_named() {
    let placed = place(&[lock(0..10), lock(90..100), lock(40..50)], 100, 200).unwrap();
    assert_eq!(placed.iter().map(|p| p.at).collect::<Vec<_>>(), vec![0, 84, 190]);
    assert_eq!(place(&[Lock { frames: 5..15, at: Some(3) }], 100, 50).unwrap()[0].result(), 3..13);
    assert_eq!(place(&[lock(0..100)], 100, 100).unwrap()[0].at, 0);
    let error = |locks: &[Lock], result| place(locks, 100, result).unwrap_err();
    assert_eq!(error(&[lock(20..20)], 100), "lock 20:20 is empty (its end must come after its start)");
    assert_eq!(error(&[lock(90..101)], 100), "lock 90:101 ends past the clip's 100 frames");
    assert_eq!(error(&[lock(0..60)], 50), "lock 0:60 (60 frames) is longer than the 50-frame result");
    assert_eq!(error(&[Lock { frames: 0..10, at: Some(45) }], 50), "lock 0:10@45 ends past the 50-frame result");
    assert_eq!(
        error(&[lock(10..40), lock(30..60)], 100),
        "locks 10:40 and 30:60 overlap in the result (frames 30–39); place them apart with @AT"
    );
    let looping = Constraints { locks: vec![lock(0..100)], looping: Some(Loop::Tile) };
    assert!(looping.place(100, 100).unwrap_err().contains("a loop needs unlocked frames"));
}

#[test]
fn kept_ends_land_on_the_results_ends() {
    let ends = Lock::ends(100, 10).unwrap();
    assert_eq!(ends, [lock(0..10), lock(90..100)]);
    let placed = place(&ends, 100, 230).unwrap();
    assert_eq!(placed.iter().map(|p| p.result()).collect::<Vec<_>>(), vec![0..10, 220..230]);
    assert_eq!(Lock::ends(100, 50).unwrap(), [lock(0..50), lock(50..100)]);
    let refusal = "51 frames at each end: at least 1 and at most half the clip's 100 frames";
    assert_eq!(Lock::ends(100, 51).unwrap_err(), refusal);
    assert!(Lock::ends(100, 0).is_err() && Lock::ends(1, 1).is_err());
}

#[test]
fn pins_cover_the_level_frames_inside_them() {
    let pin = Placement { source: 10..20, at: 30 }.pin(0.5);
    assert_eq!((pin.source, pin.at, pin.span), (5.0, 15.0, 4.5));
    // 100 finest frames at a 34-frame level: a level frame every 3 finest frames.
    let frames = pinned_frames(&[pin], 100, 34);
    assert_eq!(frames, vec![(5, 5.0), (6, 8.0)]);
}

#[test]
fn a_halo_pulls_the_frames_next_to_a_pin_toward_the_originals_neighbours() {
    // Original frames 2..12 (of 20) at result frames 20..30, a 4-frame halo.
    let pin = Placement { source: 2..12, at: 20 }.pin(1.0);
    let pulled = pulled_frames(&[pin], 60, 60, 4.0, 20);
    let frames: Vec<usize> = pulled.iter().map(|&(j, _, _)| j).collect();
    // Before the pin: only two original frames precede it; after: the halo's three frames.
    assert_eq!(frames, (18..33).collect::<Vec<_>>());
    for &(j, source, weight) in &pulled {
        assert_eq!(source, j as f64 - 18.0, "frame {j} shows the original's frame as far from the range");
        let distance = (20.0 - j as f32).max(j as f32 - 29.0).max(0.0);
        assert!((weight - (1.0 - smoothstep(distance / 4.0))).abs() < 1e-6, "frame {j}: {weight}");
    }
    assert!(pulled[2..12].iter().all(|&(_, _, w)| w == 1.0));
    // Without a halo, the pin alone.
    let hard: Vec<_> = pulled_frames(&[pin], 60, 60, 0.0, 20).into_iter().map(|(j, s, _)| (j, s)).collect();
    assert_eq!(hard, pinned_frames(&[pin], 60, 60));
}

#[test]
fn locks_are_copied_verbatim_and_flow_in_and_out() {
    let Some(original) = walk() else { return };
    let n = original.skeleton.len();
    // A stand-in for generated motion: the clip slowed to twice its length, then played backwards.
    let mut result = original.resample_frames(2 * original.frames());
    result.rotations = result.rotations.chunks(n).rev().flatten().copied().collect();
    let frames = result.frames();
    let locks = [lock(0..20), lock(60..80), Lock { frames: 100..131, at: Some(frames - 31) }];
    let placements = place(&locks, original.frames(), frames).unwrap();
    // Pasting alone would pop: the stand-in plays the other way.
    let mut pasted = result.clone();
    for p in &placements {
        pasted.rotations[p.at * n..p.result().end * n].copy_from_slice(&original.rotations[p.source.start * n..p.source.end * n]);
    }
    let largest = largest_change(&original);
    assert!(placements.iter().any(|p| p.at > 0 && frame_change(&pasted, p.at) > 2.0 * largest));
    apply(&mut result, &original, &placements);
    for p in &placements {
        for (s, t) in p.source.clone().zip(p.result()) {
            assert_eq!(result.frame_rotations(t), original.frame_rotations(s));
        }
        for seam in [p.at, p.result().end] {
            if seam > 0 && seam < frames {
                let change = frame_change(&result, seam);
                assert!(change <= largest, "seam at {seam}: {change} rad against the original's largest {largest}");
            }
        }
    }
    // No root jump anywhere: every floor step is within the original's largest.
    let step = |m: &Motion, t: usize| (m.translations[t * n] - m.translations[(t - 1) * n]).length();
    let largest_step = (1..original.frames()).map(|t| step(&original, t)).fold(0.0, f32::max);
    assert!((1..frames).all(|t| step(&result, t) <= 1.5 * largest_step));
}

/// The change from the last frame to the first, as if the first followed the last.
fn wrap_seam(motion: &Motion) -> f32 {
    let frames = motion.frames();
    let mut wrapped = motion.slice(frames - 1..frames);
    wrapped.rotations.extend_from_slice(motion.frame_rotations(0));
    wrapped.translations.extend_from_slice(motion.frame_translations(0));
    frame_change(&wrapped, 1)
}

#[test]
fn loops_close_and_in_place_loops_stay_put() {
    let Some(original) = walk() else { return };
    let n = original.skeleton.len();
    let up = original.up_axis();
    let largest = largest_change(&original);
    for mode in [Loop::Tile, Loop::InPlace] {
        for locked in [vec![], std::iter::once(0..20).collect::<Vec<_>>()] {
            let mut result = original.clone();
            assert!(wrap_seam(&result) > 2.0 * largest, "the clip does not loop by itself");
            close_loop(&mut result, &original, mode, &locked);
            let frames = result.frames();
            let seam = wrap_seam(&result);
            assert!(seam <= largest, "{mode:?} {locked:?}: seam {seam} against {largest}");
            assert!((1..frames).all(|t| frame_change(&result, t) <= largest * 1.01), "{mode:?}: a pop inside");
            for r in &locked {
                assert_eq!(&result.rotations[r.start * n..r.end * n], &original.rotations[r.start * n..r.end * n]);
            }
            if mode == Loop::InPlace {
                let after = 2.0 * result.translations[(frames - 1) * n] - result.translations[(frames - 2) * n];
                let mut travel = after - result.translations[0];
                travel[up] = 0.0;
                assert!(travel.length() < 1e-3 * original.skeleton.height(), "{locked:?}: travels {travel}");
            }
        }
    }
}
