//! Feet and their ground contacts, on any number of legs.
//!
//! Feet are found from the motion and the tree ([`feet_by_motion`]): the joints that regularly
//! rest on the floor, whatever their names, so a quadruped's or a crab's every leg counts. Names
//! are a hint on top ([`feet_by_name`]: `LeftFoot`, `RightToeBase`, `mixamorig:LeftToe_End`,
//! `foot.L`, `l_ankle`, `Bip01 R Toe0`, …): where a leg has named feet, those are its feet. A
//! foot is in contact while its speed stays under a threshold given in skeleton heights per
//! second, so one setting fits any unit and frame rate.

use super::{Motion, Skeleton};
use glam::Vec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    Left,
    Right,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Part {
    Foot,
    Toe,
    ToeEnd,
}

/// Lower-case words of a joint name: the namespace (`mixamorig:`) dropped, split at punctuation,
/// case changes (`LeftFoot`, `LFoot`) and digits, and a glued side prefix (`leftfoot`) separated.
fn words(name: &str) -> Vec<String> {
    let name = name.rsplit([':', '|']).next().unwrap_or(name);
    let chars: Vec<char> = name.chars().collect();
    let mut words = Vec::new();
    let mut current = String::new();
    for (n, &c) in chars.iter().enumerate() {
        if !c.is_alphanumeric() {
            words.push(std::mem::take(&mut current));
            continue;
        }
        if let Some(&prev) = n.checked_sub(1).and_then(|p| chars.get(p)) {
            let next_lower = chars.get(n + 1).is_some_and(|x| x.is_lowercase());
            let boundary = (prev.is_lowercase() && c.is_uppercase())
                || (prev.is_uppercase() && c.is_uppercase() && next_lower)
                || (prev.is_alphanumeric() && prev.is_ascii_digit() != c.is_ascii_digit());
            if boundary {
                words.push(std::mem::take(&mut current));
            }
        }
        current.extend(c.to_lowercase());
    }
    words.push(current);
    let mut split = Vec::new();
    for word in words.into_iter().filter(|w| !w.is_empty()) {
        let glued = ["left", "right", "l", "r"]
            .into_iter()
            .find(|side| word.strip_prefix(side).is_some_and(|rest| rest.len() > 1 && part_word(rest).is_some()));
        match glued {
            Some(side) => {
                split.push(side.to_string());
                split.push(word[side.len()..].to_string());
            }
            None => split.push(word),
        }
    }
    split
}

fn part_word(word: &str) -> Option<Part> {
    match word {
        "foot" | "ankle" => Some(Part::Foot),
        "toe" | "toes" | "toebase" => Some(Part::Toe),
        _ => None,
    }
}

/// What a joint name says about it being a foot: its side and part.
fn classify(name: &str) -> Option<(Side, Part)> {
    let words = words(name);
    let has = |w: &str| words.iter().any(|x| x == w);
    // Rig helpers that happen to mention a foot are not feet.
    if ["ik", "fk", "pole", "target", "ctrl", "control", "roll", "mch"].iter().any(|w| has(w)) {
        return None;
    }
    let side = if has("left") || has("l") {
        Side::Left
    } else if has("right") || has("r") {
        Side::Right
    } else {
        return None;
    };
    let mut part = words.iter().filter_map(|w| part_word(w)).max()?;
    if ["end", "tip", "nub", "site"].iter().any(|w| has(w)) {
        part = Part::ToeEnd;
    }
    Some((side, part))
}

/// Feet found by name, in skeleton order: per side the foot (or ankle) joint nearest the root and
/// the nearest toe below it (a toe end only when there is no toe; among equally near toes the
/// first by name, the big toe `toe1` on MakeHuman rigs). Empty when no name matches.
pub fn feet_by_name(skeleton: &Skeleton) -> Vec<usize> {
    let classes: Vec<Option<(Side, Part)>> = skeleton.joints.iter().map(|j| classify(&j.name)).collect();
    let nearest = |side: Side, part: Part, under: Option<usize>| {
        (0..skeleton.len())
            .filter(|&j| classes[j] == Some((side, part)))
            .filter(|&j| under.is_none_or(|foot| skeleton.chain(j).contains(&foot)))
            .min_by_key(|&j| (skeleton.depth(j), &skeleton.joints[j].name))
    };
    let mut feet = Vec::new();
    for side in [Side::Left, Side::Right] {
        let foot = nearest(side, Part::Foot, None);
        let toe = nearest(side, Part::Toe, foot).or_else(|| nearest(side, Part::ToeEnd, foot));
        feet.extend(foot);
        feet.extend(toe);
    }
    feet.sort_unstable();
    feet
}

/// How far above the floor (in skeleton heights) a joint still counts as on the ground: an ankle
/// stands about 0.05 above it, a knee 0.25.
const GROUND_BAND: f32 = 0.10;
/// Share of the frames a joint must rest on the ground to be a contact ("regularly"; the feet of
/// the shared Rokoko dance rest in 6 to 21 % of its frames).
const RESTING_SHARE: f32 = 0.05;
/// Speed in skeleton heights per second under which a foot rests (≈ 0.4 m/s for a person: planted
/// feet and toes on the CMU walk stay under it at 30 and 120 fps while swinging feet reach ≈ 2.3).
pub const CONTACT_SPEED: f32 = 0.25;

/// The floor a clip stands on along `up`: the lowest joint of each frame, at its 2nd percentile
/// so a stray frame does not sink it.
fn floor_level(positions: &[Vec3], joints: usize, up: usize) -> f32 {
    let mut lows: Vec<f32> =
        positions.chunks(joints).map(|pose| pose.iter().map(|p| p[up]).fold(f32::INFINITY, f32::min)).collect();
    lows.sort_by(f32::total_cmp);
    lows.get(lows.len() / 50).copied().unwrap_or(0.0)
}

/// Feet found from the motion and the tree, on any number of legs: the joints that rest on the
/// ground (within [`GROUND_BAND`] of the floor and slower than [`CONTACT_SPEED`]) in at least
/// [`RESTING_SHARE`] of the frames, the root aside. Each connected part of such joints is one
/// foot; it gives the joint where its chain ends or branches (a toe, or a foot with several toes)
/// and that joint's parent when it rests too (the ankle above the toe). One frame says nothing of
/// resting (a lone pose may lie on the floor): a clip of fewer than two frames is read as its rest
/// pose held still, when that pose stands.
pub fn feet_by_motion(motion: &Motion) -> Vec<usize> {
    let skeleton = &motion.skeleton;
    let n = skeleton.len();
    let held;
    let motion = if motion.frames() >= 2 {
        motion
    } else if skeleton.rest_pose_stands() {
        held = rest_pose_held(skeleton);
        &held
    } else {
        return Vec::new();
    };
    let frames = motion.frames();
    let positions = motion.world_positions();
    let up = motion.up_axis();
    let height = skeleton.height();
    let floor = floor_level(&positions, n, up);
    let all: Vec<usize> = (0..n).collect();
    let speeds = speeds_of(&positions, n, &all, motion.fps() as f32);
    let rests = |f: usize, j: usize| {
        positions[f * n + j][up] <= floor + GROUND_BAND * height && speeds[f * n + j] < CONTACT_SPEED * height
    };
    let resting: Vec<bool> = (0..n)
        .map(|j| {
            skeleton.parent(j).is_some() && (0..frames).filter(|&f| rests(f, j)).count() as f32 >= RESTING_SHARE * frames as f32
        })
        .collect();
    let children = skeleton.children();
    let mut feet = Vec::new();
    for top in (0..n).filter(|&j| resting[j] && !skeleton.parent(j).is_some_and(|p| resting[p])) {
        let mut end = top;
        while let [only] = children[end].iter().copied().filter(|&c| resting[c]).collect::<Vec<_>>()[..] {
            end = only;
        }
        feet.push(end);
        if end != top {
            feet.extend(skeleton.parent(end));
        }
    }
    feet.sort_unstable();
    feet
}

/// A one-frame motion holding the rest pose.
fn rest_pose_held(skeleton: &Skeleton) -> Motion {
    Motion {
        skeleton: skeleton.clone(),
        frame_time: 1.0,
        rotations: vec![glam::Quat::IDENTITY; skeleton.len()],
        translations: skeleton.joints.iter().map(|j| j.offset).collect(),
    }
}

/// The feet of every leg: those [`feet_by_name`] finds, and those [`feet_by_motion`] finds on
/// the other legs (a motion foot above or below a named one is on a named leg). Names are only a
/// hint: a quadruped rigged as a biped names its hind feet and its front feet `Hand`.
pub fn find_feet_in(motion: &Motion) -> Vec<usize> {
    let skeleton = &motion.skeleton;
    let named = feet_by_name(skeleton);
    let on_a_named_leg = |j: usize| named.iter().any(|&f| skeleton.chain(j).contains(&f) || skeleton.chain(f).contains(&j));
    let mut feet: Vec<usize> = feet_by_motion(motion).into_iter().filter(|&j| !on_a_named_leg(j)).collect();
    feet.extend(&named);
    feet.sort_unstable();
    feet
}

/// `feet` grouped by leg, in skeleton order: feet on one path from the root (a toe and its
/// ankle) are one leg.
pub fn legs_of(skeleton: &Skeleton, feet: &[usize]) -> Vec<Vec<usize>> {
    let mut legs: Vec<Vec<usize>> = Vec::new();
    for &foot in feet {
        let same_path = |other: &usize| skeleton.chain(foot).contains(other) || skeleton.chain(*other).contains(&foot);
        match legs.iter_mut().find(|leg| leg.iter().any(same_path)) {
            Some(leg) => leg.push(foot),
            None => legs.push(vec![foot]),
        }
    }
    legs
}

/// Speed of each foot in units per second, row-major `frames × feet`: central differences inside
/// the clip, one-sided at its ends, 0 for a single frame.
pub fn foot_speeds(motion: &Motion, feet: &[usize]) -> Vec<f32> {
    let positions = motion.world_positions();
    speeds_of(&positions, motion.skeleton.len(), feet, motion.fps() as f32)
}

/// Speeds from world positions (`frames × joints`, `joints` per frame).
pub(crate) fn speeds_of(positions: &[Vec3], joints: usize, feet: &[usize], fps: f32) -> Vec<f32> {
    let frames = positions.len().checked_div(joints).unwrap_or(0);
    let at = |f: usize, j: usize| positions[f * joints + j];
    let mut speeds = Vec::with_capacity(frames * feet.len());
    for f in 0..frames {
        let (before, after) = (f.saturating_sub(1), (f + 1).min(frames - 1));
        let steps = (after - before) as f32;
        for &j in feet {
            let speed = if steps == 0.0 { 0.0 } else { (at(after, j) - at(before, j)).length() / steps * fps };
            speeds.push(speed);
        }
    }
    speeds
}

/// A foot is on the floor within this many skeleton heights of the lowest point it reaches in its
/// clip (the metrics' foot skating and the GAN's foot fix use the same rule).
pub const PLANT_TOLERANCE: f32 = 0.03;

/// Lowest height each foot reaches along `up`: the floor a clip stands on.
pub fn floor_heights(positions: &[Vec3], joints: usize, feet: &[usize], up: usize) -> Vec<f32> {
    feet.iter().map(|&f| positions.iter().skip(f).step_by(joints.max(1)).map(|p| p[up]).fold(f32::INFINITY, f32::min)).collect()
}

/// Row-major `frames × feet`: the foot is within [`PLANT_TOLERANCE`] of `floors` and moves slower
/// than `speed` skeleton heights per second, i.e. it stands on the floor.
pub fn standing(motion: &Motion, feet: &[usize], floors: &[f32], up: usize, speed: f32) -> Vec<bool> {
    let height = motion.skeleton.height();
    let positions = motion.world_positions();
    let speeds = speeds_of(&positions, motion.skeleton.len(), feet, motion.fps() as f32);
    let n = motion.skeleton.len();
    speeds
        .iter()
        .enumerate()
        .map(|(i, &s)| {
            let (frame, k) = (i / feet.len(), i % feet.len());
            s < speed * height && positions[frame * n + feet[k]][up] <= floors[k] + PLANT_TOLERANCE * height
        })
        .collect()
}

/// Contact labels, row-major `frames × feet`: a foot touches the ground while its speed is under
/// `speed` skeleton heights per second.
pub fn contact_labels(motion: &Motion, feet: &[usize], speed: f32) -> Vec<bool> {
    let limit = speed * motion.skeleton.height();
    foot_speeds(motion, feet).into_iter().map(|s| s < limit).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skeleton::tests::{joint, skeleton};

    #[test]
    fn words_split_names_the_exporters_write() {
        assert_eq!(words("mixamorig:LeftToe_End"), ["left", "toe", "end"]);
        assert_eq!(words("LFoot"), ["l", "foot"]);
        assert_eq!(words("toe1-1.L"), ["toe", "1", "1", "l"]);
        assert_eq!(words("Bip01 R Toe0"), ["bip", "01", "r", "toe", "0"]);
        assert_eq!(words("rightfoot"), ["right", "foot"]);
        assert_eq!(words("RightToeBase"), ["right", "toe", "base"]);
    }

    #[test]
    fn classify_names() {
        use Part::*;
        use Side::*;
        let cases = [
            ("LeftFoot", Some((Left, Foot))),
            ("RightAnkle", Some((Right, Foot))),
            ("mixamorig:RightToeBase", Some((Right, Toe))),
            ("LeftToe_End", Some((Left, ToeEnd))),
            ("foot.L", Some((Left, Foot))),
            ("toe1-1.R", Some((Right, Toe))),
            ("l_ankle", Some((Left, Foot))),
            ("R_Toe", Some((Right, Toe))),
            ("LeftFootIK", None),
            ("LeftHand", None),
            ("Foot", None),
            ("LHipJoint", None),
            ("Lower", None),
        ];
        for (name, expected) in cases {
            assert_eq!(classify(name), expected, "{name}");
        }
    }

    /// Hips with two legs (hip, knee, foot, toe) and a spine.
    fn biped(names: [&str; 4]) -> Skeleton {
        let mut joints = vec![joint("Hips", None, [0.0, 1.0, 0.0], &[]), joint("Spine", Some(0), [0.0, 0.6, 0.0], &[])];
        for (side, x) in [("L", 0.1f32), ("R", -0.1)] {
            let base = joints.len();
            for (n, name) in names.iter().enumerate() {
                let offset = [[x, -0.05, 0.0], [0.0, -0.45, 0.0], [0.0, -0.45, 0.0], [0.0, -0.05, 0.1]][n];
                let parent = if n == 0 { 0 } else { base + n - 1 };
                joints.push(joint(&format!("{side}{name}"), Some(parent), offset, &[]));
            }
            joints.last_mut().unwrap().end_site = Some(Vec3::new(0.0, 0.0, 0.05));
        }
        skeleton(joints)
    }

    #[test]
    fn feet_by_name_and_by_motion() {
        let named = biped(["UpLeg", "Leg", "Foot", "ToeBase"]);
        assert_eq!(feet_by_name(&named), vec![4, 5, 8, 9]);
        assert_eq!(find_feet_in(&rest_pose_held(&named)), vec![4, 5, 8, 9]);
        // Anonymous names: the resting toes and the ankles above them are found.
        let mut anonymous = named.clone();
        for (n, joint) in anonymous.joints.iter_mut().enumerate() {
            joint.name = format!("j{n}");
        }
        assert!(feet_by_name(&anonymous).is_empty());
        let held = rest_pose_held(&anonymous);
        assert_eq!(find_feet_in(&held), vec![4, 5, 8, 9]);
        // Without frames, the rest pose stands in for them.
        assert_eq!(find_feet_in(&held.slice(0..0)), vec![4, 5, 8, 9]);
        // A lone frame lying down says nothing either: the rest pose stands in for it too.
        let mut lying = held.clone();
        lying.rotations[0] = glam::Quat::from_rotation_x(std::f32::consts::FRAC_PI_2);
        assert_eq!(find_feet_in(&lying), vec![4, 5, 8, 9]);
        // A rest pose with every bone along +X says nothing: the frames stand the rig up.
        let mut flat = anonymous.clone();
        for joint in &mut flat.joints[1..] {
            joint.offset = Vec3::new(joint.offset.length(), 0.0, 0.0);
        }
        assert!(!flat.rest_pose_stands());
        let mut standing = rest_pose_held(&flat);
        // Two frames (rotations would do it in a real file; local translations are simpler here).
        standing.rotations = standing.rotations.repeat(2);
        standing.translations = held.translations.repeat(2);
        assert_eq!(find_feet_in(&standing), vec![4, 5, 8, 9]);
        assert!(find_feet_in(&standing.slice(0..0)).is_empty());
    }

    /// Joints of leg `k` in [`walker`]: hip, knee, ankle, toe.
    fn leg_joints(k: usize) -> [usize; 4] {
        let hip = 2 + 4 * k;
        [hip, hip + 1, hip + 2, hip + 3]
    }

    /// A body (root, head) on `legs` legs of hip, knee, ankle and toe, stepping in place for 80
    /// frames at 30 fps: each leg rests for half of a 20-frame cycle and lifts its foot 0.3 units
    /// during the other half, the legs' phases spread over the cycle. `names` names leg `k`.
    fn walker(legs: usize, names: impl Fn(usize) -> [String; 4]) -> Motion {
        let mut joints = vec![joint("Body", None, [0.0, 1.0, 0.0], &[]), joint("Head", Some(0), [0.0, 0.3, 0.3], &[])];
        joints[1].end_site = Some(Vec3::new(0.0, 0.1, 0.1));
        for k in 0..legs {
            // Pairs of legs 0.4 apart, centred under the body.
            let (side, z) = (if k % 2 == 0 { 1.0 } else { -1.0 }, 0.2 * (legs / 2 - 1) as f32 - 0.4 * (k / 2) as f32);
            let [hip, knee, ankle, toe] = leg_joints(k);
            let name = names(k);
            joints.push(joint(&name[0], Some(0), [0.2 * side, 0.0, z], &[]));
            joints.push(joint(&name[1], Some(hip), [0.2 * side, -0.4, 0.0], &[]));
            joints.push(joint(&name[2], Some(knee), [0.0, -0.55, 0.0], &[]));
            joints.push(joint(&name[3], Some(ankle), [0.0, -0.05, 0.1], &[]));
            joints[toe].end_site = Some(Vec3::new(0.0, 0.0, 0.05));
        }
        let skeleton = skeleton(joints);
        let rest: Vec<Vec3> = skeleton.joints.iter().map(|j| j.offset).collect();
        let mut translations = Vec::new();
        for f in 0..80 {
            let mut pose = rest.clone();
            for k in 0..legs {
                let cycle = (f + 20 * k / legs) % 20;
                let lift = if cycle < 10 { 0.0 } else { 0.3 * (std::f32::consts::PI * (cycle - 10) as f32 / 10.0).sin() };
                pose[leg_joints(k)[2]].y += lift;
            }
            translations.extend(pose);
        }
        Motion { frame_time: 1.0 / 30.0, rotations: vec![glam::Quat::IDENTITY; translations.len()], skeleton, translations }
    }

    fn anonymous(k: usize) -> [String; 4] {
        ["Hip", "Knee", "Ankle", "Claw"].map(|part| format!("Leg{k}{part}"))
    }

    #[test]
    fn every_resting_leg_is_found_whatever_the_count() {
        for legs in [2, 4, 6, 8] {
            let motion = walker(legs, anonymous);
            let want: Vec<usize> = (0..legs).flat_map(|k| leg_joints(k)[2..].to_vec()).collect();
            assert_eq!(find_feet_in(&motion), want, "{legs} legs");
            let grouped = legs_of(&motion.skeleton, &want);
            assert_eq!(grouped, (0..legs).map(|k| leg_joints(k)[2..].to_vec()).collect::<Vec<_>>());
        }
        // A leg held up (a raised claw) never rests on the floor: it is no foot.
        let mut raised = walker(6, anonymous);
        let n = raised.skeleton.len();
        for f in 0..raised.frames() {
            raised.translations[f * n + leg_joints(5)[2]].y = 0.0;
        }
        let found = find_feet_in(&raised);
        assert!(!found.contains(&leg_joints(5)[2]) && !found.contains(&leg_joints(5)[3]), "{found:?}");
        assert_eq!(found.len(), 10);
    }

    #[test]
    fn names_hint_the_legs_they_name_and_motion_finds_the_rest() {
        // A quadruped rigged as a biped: hind legs named feet, front legs named hands.
        let names = |k: usize| {
            let side = ["L", "R"][k % 2];
            match k / 2 {
                0 => ["UpperArm", "Forearm", "Hand", "Finger0"].map(|p| format!("Bip01_{side}_{p}")),
                _ => ["Thigh", "Calf", "Foot", "Toe0"].map(|p| format!("Bip01_{side}_{p}")),
            }
        };
        let motion = walker(4, names);
        let skeleton = &motion.skeleton;
        let found: Vec<&str> = find_feet_in(&motion).iter().map(|&j| skeleton.joints[j].name.as_str()).collect();
        assert_eq!(
            found,
            [
                "Bip01_L_Hand",
                "Bip01_L_Finger0",
                "Bip01_R_Hand",
                "Bip01_R_Finger0",
                "Bip01_L_Foot",
                "Bip01_L_Toe0",
                "Bip01_R_Foot",
                "Bip01_R_Toe0"
            ]
        );
    }

    #[test]
    fn contacts_follow_foot_speed() {
        let s = skeleton(vec![joint("Hips", None, [0.0; 3], &[]), joint("LeftFoot", Some(0), [0.0, -1.0, 0.0], &[])]);
        // The foot stands still for 10 frames, then moves at 2 units (2 heights) per second.
        let x = |f: usize| if f < 10 { 0.0 } else { (f - 9) as f32 * 2.0 / 30.0 };
        let motion = Motion {
            skeleton: s,
            frame_time: 1.0 / 30.0,
            rotations: vec![glam::Quat::IDENTITY; 40],
            translations: (0..20).flat_map(|f| [Vec3::new(x(f), 1.0, 0.0), Vec3::new(0.0, -1.0, 0.0)]).collect(),
        };
        let labels = contact_labels(&motion, &[1], 0.5);
        assert!(labels[..9].iter().all(|&c| c));
        assert!(labels[10..].iter().all(|&c| !c));
        let speeds = foot_speeds(&motion, &[1]);
        assert!((speeds[15] - 2.0).abs() < 1e-4);
    }
}
