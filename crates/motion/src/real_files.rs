//! Tests on the real BVH files in `../shared/bvh` (skipped, saying so, when the folder is absent).

use super::Motion;
use super::contacts::{feet_by_motion, feet_by_name, find_feet_in};
use super::features::{FeatureOptions, Features};
use super::rotation::angle_between;
use glam::Vec3;
use motif_bvh::{self as bvh, Bvh};

/// Every shared file by name, parsed; empty where the folder is absent (see `motif_testdata`).
fn shared_files() -> Vec<(String, Bvh)> {
    let parse = |(name, text): (String, String)| {
        let bvh = bvh::read(&text).unwrap_or_else(|e| panic!("{name}:{}: {}", e.line, e.message));
        (name, bvh)
    };
    motif_testdata::all().into_iter().map(parse).collect()
}

/// World positions of joints and end sites, `frames × (joints + end sites)`.
fn points(motion: &Motion) -> Vec<Vec3> {
    let mut points = motion.world_positions();
    points.extend(motion.world_end_sites().into_iter().flatten());
    points
}

/// Largest distance between corresponding points, in skeleton heights.
fn max_error(a: &Motion, b: &Motion) -> f32 {
    let (pa, pb) = (points(a), points(b));
    assert_eq!(pa.len(), pb.len());
    pa.iter().zip(&pb).map(|(p, q)| p.distance(*q)).fold(0.0, f32::max) / a.skeleton.height()
}

/// Frame-to-frame jumps of a rotation channel by more than 180°.
fn wraps(bvh: &Bvh) -> usize {
    let mut count = 0;
    for joint in &bvh.joints {
        for (n, channel) in joint.channels.iter().enumerate() {
            let c = joint.first_channel + n;
            if channel.is_rotation() {
                count += (1..bvh.frames()).filter(|&f| (bvh.frame(f)[c] - bvh.frame(f - 1)[c]).abs() > 180.0).count();
            }
        }
    }
    count
}

#[test]
fn features_round_trip_keeps_world_positions() {
    for (name, bvh) in shared_files() {
        let motion = Motion::from_bvh(&bvh);
        let features = Features::encode(&motion, &FeatureOptions::default()).unwrap();
        let back = features.decode(&features.data, features.frames);
        // Through Euler angles as well: what a written file would hold.
        let reread = Motion::from_bvh(&back.to_bvh());
        let (direct, written) = (max_error(&motion, &back), max_error(&motion, &reread));
        let animated = features.layout.animated_joints().len();
        println!(
            "{name}: {animated}/{} joints animated, {} channels, up axis {}; max error {direct:.2e} (decoded), {written:.2e} (via Euler) × height {:.3}",
            motion.skeleton.len(),
            features.layout.channels,
            features.layout.up,
            motion.skeleton.height()
        );
        assert!(direct <= 1e-4 && written <= 1e-4, "{name}: {direct:e}, {written:e}");
    }
}

#[test]
fn to_bvh_gives_back_the_file() {
    for (name, bvh) in shared_files() {
        let motion = Motion::from_bvh(&bvh);
        let written = motion.to_bvh();
        // The same hierarchy, but for a root OFFSET that its position channels give (`convert`).
        let mut joints = bvh.joints.clone();
        for axis in joints[0].channels.iter().filter(|c| !c.is_rotation()).map(|c| c.axis()).collect::<Vec<_>>() {
            joints[0].offset[axis] = 0.0;
        }
        assert_eq!(written.joints, joints, "{name}");
        assert_eq!((written.channels_per_frame, written.frame_time), (bvh.channels_per_frame, bvh.frame_time));
        let again = Motion::from_bvh(&written);
        let error = max_error(&motion, &again);
        let rotation = motion.rotations.iter().zip(&again.rotations).map(|(a, b)| angle_between(*a, *b)).fold(0.0, f32::max);
        // Values differ only where the file held another of the equivalent angle triples.
        let mut same = 0;
        let mut rotation_values = 0;
        for joint in &bvh.joints {
            for (n, channel) in joint.channels.iter().enumerate() {
                let c = joint.first_channel + n;
                for f in 0..bvh.frames() {
                    let (a, b) = (bvh.frame(f)[c], written.frame(f)[c]);
                    if channel.is_rotation() {
                        rotation_values += 1;
                        same += usize::from((a - b).abs() <= 1e-3);
                    } else {
                        assert_eq!(a, b, "{name}: frame {f} channel {c}");
                    }
                }
            }
        }
        println!(
            "{name}: max error {error:.2e} × height, rotation {rotation:.2e} rad; {same}/{rotation_values} angles equal; \
             jumps over 180°: {} in the file, {} written",
            wraps(&bvh),
            wraps(&written)
        );
        assert!(error <= 1e-4 && rotation <= 1e-4, "{name}");
        assert_eq!(wraps(&written), 0, "{name}: written angles jump");
        // Writing what was written changes nothing.
        let rewritten = again.to_bvh();
        let drift = rewritten.values.iter().zip(&written.values).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
        assert!(drift <= 1e-3, "{name}: rewrite drifts by {drift}°");
    }
}

#[test]
fn feet_found_by_name_on_every_file() {
    let expected: &[(&str, &[&str])] = &[
        ("cmu_01_01_fairmotion.bvh", &["LeftFoot", "LeftToeBase", "RightFoot", "RightToeBase"]),
        ("cmu_12_01_walk_pybvh.bvh", &["LeftFoot", "LeftToeBase", "RightFoot", "RightToeBase"]),
        ("cmu_131_03_3dsmax_friendly.bvh", &["LeftAnkle", "LeftToe", "RightAnkle", "RightToe"]),
        ("fair1_jumping.bvh", &["RightFoot", "RightToeBase", "LeftFoot", "LeftToeBase"]),
        ("makehuman_benchmark_pose.bvh", &["foot.R", "toe1-1.R", "foot.L", "toe1-1.L"]),
        ("makehuman_face-poseunits.bvh", &["foot.L", "toe1-1.L", "foot.R", "toe1-1.R"]),
        ("pybvh_bvh_example_mixed_orders.bvh", &["RightFoot", "RightToeBase", "LeftFoot", "LeftToeBase"]),
        ("rokoko_jesse_dance.bvh", &["LeftFoot", "LeftToeBase", "RightFoot", "RightToeBase"]),
    ];
    for (name, bvh) in shared_files() {
        let motion = Motion::from_bvh(&bvh);
        let skeleton = &motion.skeleton;
        let feet: Vec<&str> = feet_by_name(skeleton).iter().map(|&j| skeleton.joints[j].name.as_str()).collect();
        let (_, want) = expected.iter().find(|(file, _)| *file == name).unwrap_or_else(|| panic!("no expectation for {name}"));
        let mut want = want.to_vec();
        want.sort_by_key(|n| skeleton.find(n).unwrap());
        assert_eq!(feet, want, "{name}");
        // People rest on their feet only: the motion finds no other leg.
        assert_eq!(find_feet_in(&motion), feet_by_name(skeleton), "{name}");
        let by_motion = feet_by_motion(&motion);
        let found: Vec<&str> = by_motion.iter().map(|&j| skeleton.joints[j].name.as_str()).collect();
        println!("{name}: feet {feet:?}; by motion {found:?}");
        // Two legs, each giving a toe (or a foot with several toes) and perhaps the joint above
        // it, all on the named feet.
        assert!((2..=4).contains(&by_motion.len()), "{name}: the motion found {found:?}");
        let on_a_foot = |j: usize| skeleton.chain(j).iter().any(|a| feet.contains(&skeleton.joints[*a].name.as_str()));
        assert!(by_motion.iter().all(|&j| on_a_foot(j)), "{name}: the motion found {found:?}");
    }
}

/// Per frame, whether each side (foot or toe) is planted.
fn planted(features: &Features, sides: [[usize; 2]; 2]) -> Vec<[bool; 2]> {
    let layout = &features.layout;
    (0..features.frames)
        .map(|f| {
            let row = &features.data[f * layout.channels..(f + 1) * layout.channels];
            sides.map(|side| side.iter().any(|&n| row[layout.contacts + n] == 1.0))
        })
        .collect()
}

fn runs(values: impl Iterator<Item = bool>) -> usize {
    let mut previous = false;
    let mut count = 0;
    for v in values {
        count += usize::from(v && !previous);
        previous = v;
    }
    count
}

#[test]
fn walk_contacts_alternate() {
    let Some(text) = motif_testdata::text("cmu_12_01_walk_pybvh.bvh") else { return };
    let full = Motion::from_bvh(&bvh::read(&text).unwrap());
    // cgspeed files start with a T-pose reference frame.
    let walk = full.slice(1..full.frames());
    for motion in [walk.clone(), walk.resample_fps(30.0)] {
        let features = Features::encode(&motion, &FeatureOptions::default()).unwrap();
        let names: Vec<&str> = features.layout.feet.iter().map(|&j| motion.skeleton.joints[j].name.as_str()).collect();
        assert_eq!(names, ["LeftFoot", "LeftToeBase", "RightFoot", "RightToeBase"]);
        let sides = planted(&features, [[0, 1], [2, 3]]);
        let left_runs = runs(sides.iter().map(|s| s[0]));
        let right_runs = runs(sides.iter().map(|s| s[1]));
        let airborne = sides.iter().filter(|s| !s[0] && !s[1]).count();
        // Single support switches sides: L, R, L, … .
        let mut support: Vec<usize> = sides.iter().filter(|s| s[0] != s[1]).map(|s| usize::from(s[1])).collect();
        support.dedup();
        let line: String = sides
            .iter()
            .map(|s| match s {
                [true, true] => 'B',
                [true, false] => 'L',
                [false, true] => 'R',
                _ => '-',
            })
            .collect();
        println!("{:.0} fps: {line}", motion.fps());
        println!(
            "left runs {left_runs}, right runs {right_runs}, both airborne {airborne}/{}, support switches {}",
            sides.len(),
            support.len() - 1
        );
        assert!(left_runs >= 3 && right_runs >= 3, "both feet plant repeatedly");
        assert!(support.len() >= 5, "single support alternates between the feet");
        assert!(airborne * 20 <= sides.len(), "a walk is almost never airborne");
    }
}
