use super::*;
use motif_demo::fixtures::dance as synthetic_dance;

fn real_clip(file: &str) -> Option<Motion> {
    motif_testdata::text(file).map(|text| Motion::from_bvh(&motif_bvh::read(&text).expect("shared BVH files parse")))
}

fn clip() -> Motion {
    real_clip("cmu_12_01_walk_pybvh.bvh").unwrap_or_else(|| synthetic_dance(600, 120.0, 0.0))
}

/// The clip's `segment`-frame pieces in a scrambled order (a fixed permutation).
fn shuffled(motion: &Motion, segment: usize) -> Motion {
    let pieces = motion.frames() / segment;
    let order: Vec<usize> = (0..pieces).map(|k| (k * 7 + 3) % pieces).collect();
    assert!(pieces >= 4 && order.windows(2).all(|w| w[1] != w[0] + 1), "a real shuffle");
    let times: Vec<f64> = order.iter().flat_map(|&p| (p * segment..(p + 1) * segment).map(|f| f as f64)).collect();
    motion.sample(&times, motion.frame_time)
}

#[test]
fn a_clip_against_itself_is_fully_covered_and_not_diverse() {
    for motion in [clip(), synthetic_dance(300, 30.0, 0.0)] {
        let m = evaluate(&motion, &motion);
        assert_eq!(m.patch.coverage, Some(1.0));
        assert!(m.patch.global_diversity.unwrap() < 1e-9, "{m:?}");
        assert!(m.patch.local_diversity.unwrap() < 1e-9, "{m:?}");
        assert!((m.speed_ratio - 1.0).abs() < 1e-12 && (m.root_drift - 1.0).abs() < 1e-12);
    }
}

#[test]
fn a_longer_walk_may_go_further_but_not_sideways_nor_stand_still() {
    // The walk played twice: the second time from where the first ended is what the clip would
    // do if it went on (no drift), and so is the same ground in twice the time; the second time
    // off to the side, or no walking at all, is drift.
    let walk = clip();
    let (n, joints) = (walk.frames(), walk.skeleton.len());
    let times: Vec<f64> = (0..2 * n - 1).map(|f| (if f < n { f } else { f - (n - 1) }) as f64).collect();
    let twice = |offset: Vec3| {
        let mut twice = walk.sample(&times, walk.frame_time);
        (n..twice.frames()).for_each(|f| twice.translations[f * joints] += offset);
        evaluate(&walk, &twice).root_drift
    };
    let travel = walk.translations[(n - 1) * joints] - walk.translations[0];
    let up = walk.up_axis();
    let mut across = travel.cross(Vec3::from_array(std::array::from_fn(|a| if a == up { 1.0 } else { 0.0 })));
    across[up] = 0.0;
    assert!((twice(travel) - 1.0).abs() < 0.05, "walked on: {}", twice(travel));
    assert!(twice(travel + 3.0 * across) > 1.5, "walked off to the side: {}", twice(travel + 3.0 * across));
    let slowed = walk.sample(&(0..2 * n - 1).map(|f| f as f64 / 2.0).collect::<Vec<_>>(), walk.frame_time);
    assert!((evaluate(&walk, &slowed).root_drift - 1.0).abs() < 1e-6, "the same ground in twice the time");
    let still = walk.sample(&vec![0.0; 2 * n], walk.frame_time);
    assert!(evaluate(&walk, &still).root_drift < 0.2, "stood still");
}

#[test]
fn shuffled_segments_are_covered_but_diverse_only_below_the_copy_length() {
    // At 120 fps, 60-frame pieces are 15 frames at GANimator's 30 fps: shorter than the 30-frame
    // segments global diversity may copy, so it must pay for every piece. 120-frame pieces (30 at
    // 30 fps) can be copied whole, and by GANimator's definition cost almost nothing.
    let motion = clip();
    assert_eq!(ganimator_stride(motion.fps()), 4);
    let short = evaluate(&motion, &shuffled(&motion, 60));
    assert!(short.patch.coverage.unwrap() > 0.9, "{short:?}");
    let long = evaluate(&motion, &shuffled(&motion, 120));
    assert!(long.patch.coverage.unwrap() > 0.9, "{long:?}");
    let (g_short, g_long) = (short.patch.global_diversity.unwrap(), long.patch.global_diversity.unwrap());
    assert!(g_short > 0.1 && g_short > 3.0 * g_long, "short pieces {g_short}, long pieces {g_long}");
}

#[test]
fn uncovered_names_the_stretch_that_no_result_shows() {
    // A dance of distinct moves (a walk's second half repeats its first), at 100 fps.
    let Some(motion) = real_clip("rokoko_jesse_dance.bvh") else { return };
    assert_eq!(uncovered(&motion, std::slice::from_ref(&motion)), Some(vec![]));
    assert_eq!(uncovered(&motion, &[]), None);
    let part = |from: usize, to: usize| motion.sample(&(from..to).map(|f| f as f64).collect::<Vec<_>>(), motion.frame_time);
    let (half, frames) = (motion.frames() / 2, motion.frames());
    let working = ganimator_stride(motion.fps()) as f64 * motion.frame_time;
    let (window, seam) = (patch::COVERAGE_WINDOW as f64 * working, half as f64 * motion.frame_time);
    let within =
        |spans: &[(f64, f64)], from: f64, to: f64| spans.iter().all(|&(a, b)| a < b && a >= from - working && b <= to + working);
    // The first half shows itself: what it misses starts at most a window before its end.
    let first = uncovered(&motion, &[part(0, half)]).unwrap();
    assert!(!first.is_empty() && within(&first, seam - window, (frames - 1) as f64 * motion.frame_time), "{first:?}");
    // With the second half as well, only windows across the seam can be missed.
    let both = uncovered(&motion, &[part(0, half), part(half, frames)]).unwrap();
    assert!(within(&both, seam - window, seam + window), "{both:?} around {seam}");
}

#[test]
fn twice_as_many_frames_at_the_same_rate_halve_the_speed() {
    let motion = clip();
    let times: Vec<f64> = (0..2 * motion.frames()).map(|f| f as f64 / 2.0).collect();
    let slow = motion.sample(&times, motion.frame_time);
    let m = evaluate(&motion, &slow);
    assert!((m.speed_ratio - 0.5).abs() < 0.02, "{m:?}");
}

#[test]
fn planted_feet_that_slide_skate() {
    let clean = synthetic_dance(300, 30.0, 0.0);
    let sliding = synthetic_dance(300, 30.0, 0.5);
    let m_clean = evaluate(&clean, &clean);
    assert!(m_clean.foot_skating < 1e-4, "{m_clean:?}");
    let m_slide = evaluate(&clean, &sliding);
    assert!(m_slide.foot_skating > 0.1, "{m_slide:?}");
    // Sliding 0.5 units/s on a skeleton 1.5 units tall (feet to head end): ≈ 0.33 heights/s.
    let expected = 0.5 / clean.skeleton.height() as f64;
    assert!((m_slide.foot_skating - expected).abs() < 0.1 * expected, "{} vs {expected}", m_slide.foot_skating);
}

#[test]
fn synthetic_creatures_do_not_skate_on_any_leg() {
    for creature in motif_demo::creature::Creature::ALL {
        let walk = motif_demo::creature::generate(creature, &motif_demo::Options { seconds: 10.0, seed: 1 }).unwrap();
        let motion = Motion::from_bvh(&walk.to_bvh());
        let legs = foot_skating_per_leg(&motion, &motion);
        assert_eq!(legs.len(), walk.legs.len(), "{creature:?}: {legs:?}");
        for (leg, skate) in &legs {
            println!("{creature:?} leg {leg:?}: original skates {skate:.2e} heights/s");
            assert!(*skate < 1e-3, "{creature:?} leg {leg:?}: {skate} heights/s");
        }
        assert!(evaluate(&motion, &motion).foot_skating < 1e-3);
        // Dragging the body along drags every planted foot: each leg skates.
        let mut dragged = motion.clone();
        let n = motion.skeleton.len();
        for f in 0..motion.frames() {
            dragged.translations[f * n].x += 10.0 * f as f32 / 30.0;
        }
        for (leg, skate) in foot_skating_per_leg(&motion, &dragged) {
            assert!(skate > 0.05, "{creature:?} leg {leg:?}: {skate} heights/s");
        }
    }
}

#[test]
fn stride_follows_ganimator() {
    assert_eq!([120.0, 100.0, 60.0, 50.0, 30.0, 24.0, 119.875].map(ganimator_stride), [4, 2, 2, 1, 1, 1, 4]);
}

#[test]
fn values_round_trip() {
    let m = evaluate(&clip(), &shuffled(&clip(), 20));
    assert_eq!(Metrics::from_values(m.values()), m);
    let short = Metrics::from_values([None, None, None, None, None, Some(0.5), Some(2.0), Some(1.0), Some(1.5)]);
    assert_eq!(short.values(), [None, None, None, None, None, Some(0.5), Some(2.0), Some(1.0), Some(1.5)]);
}

/// The joint names of `motion` in another order that still lists every parent before its
/// children: each joint's children last to first.
fn branches_last_first(motion: &Motion) -> Vec<&str> {
    let children = motion.skeleton.children();
    let (mut order, mut stack) = (vec![], vec![0]);
    while let Some(j) = stack.pop() {
        order.push(motion.skeleton.joints[j].name.as_str());
        stack.extend(&children[j]);
    }
    order
}

#[test]
fn a_tool_that_drops_joints_and_rescales_is_scored_on_the_shared_ones() {
    let motion = synthetic_dance(300, 30.0, 0.0);
    let keep: Vec<&str> = motion.skeleton.joints.iter().map(|j| j.name.as_str()).filter(|n| *n != "Head").collect();
    let other_tool = motion.restricted_to(&keep).unwrap().scaled(0.01);
    let (m, shared) = evaluate_shared(&motion, &other_tool).unwrap();
    assert_eq!(shared.missing, ["Head"]);
    assert!(shared.extra.is_empty() && (shared.scale - 100.0).abs() < 1e-3, "{shared:?}");
    // A copy on fewer joints and at another scale is still a copy.
    assert!(m.patch.global_diversity.unwrap() < 1e-6 && (m.speed_ratio - 1.0).abs() < 1e-4, "{m:?}");
    assert!(m.foot_skating < 1e-4, "{m:?}");
    // Another tool may list the same joints in another order (GANimator puts the legs first).
    let reordered = motion.restricted_to(&branches_last_first(&motion)).unwrap();
    assert_ne!(joint_names(&reordered), joint_names(&motion));
    let (m, shared) = evaluate_shared(&motion, &reordered).unwrap();
    assert!(shared.missing.is_empty() && m.patch.global_diversity.unwrap() < 1e-6, "{m:?}");
    let (scaled, shared) = evaluate_shared(&motion, &motion.scaled(0.14)).unwrap();
    assert!(shared.missing.is_empty() && (shared.scale - 1.0 / 0.14).abs() < 1e-3, "{shared:?}");
    assert!((scaled.speed_ratio - 1.0).abs() < 1e-4, "the same names at another size: {scaled:?}");
    let (same, shared) = evaluate_shared(&motion, &motion).unwrap();
    assert_eq!((same, shared.scale), (evaluate(&motion, &motion), 1.0));
}

#[test]
fn samples_that_copy_each_other_have_no_inter_sample_diversity() {
    let motion = clip();
    let copies = [motion.clone(), motion.clone()];
    assert!(inter_sample_diversity(&copies).unwrap() < 1e-9);
    let shuffles = [shuffled(&motion, 60), shuffled(&motion, 40), motion.clone()];
    assert!(inter_sample_diversity(&shuffles).unwrap() > 0.1);
    assert_eq!(inter_sample_diversity(&copies[..1]), None);
}

#[test]
fn a_limb_at_three_times_the_pace_is_the_fastest_joint() {
    let motion = clip();
    assert_eq!(fastest_joint(&motion, &motion).map(|(_, r)| r), Some(1.0));
    // The joint with children that turns most: turning it 3× as fast moves every joint below it.
    let (n, children) = (motion.skeleton.len(), motion.skeleton.children());
    let turn = |j: usize| -> f32 {
        (1..motion.frames()).map(|f| motion.rotations[f * n + j].angle_between(motion.rotations[(f - 1) * n + j])).sum()
    };
    let limb = (1..n).filter(|&j| !children[j].is_empty()).max_by(|&a, &b| turn(a).total_cmp(&turn(b))).unwrap();
    let times: Vec<f64> = (0..motion.frames()).map(|f| ((3 * f) % motion.frames()) as f64).collect();
    let fast = motion.sample(&times, motion.frame_time);
    let mut result = motion.clone();
    for f in 0..motion.frames() {
        result.rotations[f * n + limb] = fast.rotations[f * n + limb];
    }
    let (joint, ratio) = fastest_joint(&motion, &result).unwrap();
    assert!(motion.skeleton.chain(joint).contains(&limb) && joint != limb, "joint {joint} below {limb}");
    assert!(ratio > 2.0 && ratio > 1.5 * evaluate(&motion, &result).speed_ratio, "{ratio}");
}
