//! Feet and their ground contacts.
//!
//! Feet are found by name (`LeftFoot`, `RightToeBase`, `mixamorig:LeftToe_End`, `foot.L`,
//! `l_ankle`, `Bip01 R Toe0`, …): per side the ankle/foot joint nearest the root and the toe below
//! it. When no name matches, the fallback is topological: the leaf joints lowest in the rest pose
//! (or in the first frame, when the rest pose does not stand) — the ends of the legs — and their
//! parents when those are near the ground too. A foot is in
//! contact while its speed stays under a threshold given in skeleton heights per second, so one
//! setting fits any unit and frame rate.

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

/// Feet by shape in one pose (`positions` and `end_sites` per joint) standing along axis `up`:
/// the leaves whose lowest point (the joint or its end site) lies within 10% of the skeleton
/// height of the lowest point of all. They are grouped by leg (their nearest ancestor more than
/// 25% of the height up), and each leg gives its lowest leaf and that leaf's parent when the
/// parent lies within 15% too (toe and ankle). The root is never a foot.
fn feet_by_topology(skeleton: &Skeleton, positions: &[Vec3], end_sites: &[Option<Vec3>], up: usize) -> Vec<usize> {
    let children = skeleton.children();
    let lowest = |j: usize| end_sites[j].map_or(positions[j][up], |e: Vec3| positions[j][up].min(e[up]));
    let Some(ground) = (0..skeleton.len()).map(lowest).min_by(f32::total_cmp) else {
        return Vec::new();
    };
    let height = skeleton.height();
    let above = |j: usize| positions[j][up] - ground;
    let leg = |leaf: usize| skeleton.chain(leaf).into_iter().rev().find(|&a| above(a) > 0.25 * height);
    let leaves = (0..skeleton.len()).filter(|&j| children[j].is_empty() && skeleton.parent(j).is_some());
    let mut best: Vec<(Option<usize>, usize)> = Vec::new();
    for leaf in leaves.filter(|&j| lowest(j) - ground <= 0.10 * height) {
        match best.iter_mut().find(|(l, _)| *l == leg(leaf)) {
            Some(entry) if lowest(leaf) < lowest(entry.1) => entry.1 = leaf,
            Some(_) => {}
            None => best.push((leg(leaf), leaf)),
        }
    }
    let mut feet = Vec::new();
    for (_, leaf) in best {
        feet.push(leaf);
        if let Some(parent) = skeleton.parent(leaf).filter(|&p| skeleton.parent(p).is_some())
            && above(parent) <= 0.15 * height
        {
            feet.push(parent);
        }
    }
    feet.sort_unstable();
    feet.dedup();
    feet
}

fn rest_pose(skeleton: &Skeleton) -> (Vec<Vec3>, Vec<Option<Vec3>>) {
    let rest = skeleton.rest_positions();
    let ends = skeleton.joints.iter().zip(&rest).map(|(j, at)| j.end_site.map(|e| *at + e)).collect();
    (rest, ends)
}

/// Feet by name, or by topology in the rest pose (along [`Skeleton::up_axis`]) when no name
/// matches. Prefer [`find_feet_in`] when there is a motion.
pub fn find_feet(skeleton: &Skeleton) -> Vec<usize> {
    let by_name = feet_by_name(skeleton);
    if !by_name.is_empty() {
        return by_name;
    }
    let (positions, ends) = rest_pose(skeleton);
    feet_by_topology(skeleton, &positions, &ends, skeleton.up_axis())
}

/// Feet by name, or by topology when no name matches: in the rest pose, or — when the rest pose
/// does not stand (see [`Skeleton::rest_pose_stands`]) — in the motion's first frame along
/// [`Motion::up_axis`].
pub fn find_feet_in(motion: &Motion) -> Vec<usize> {
    let skeleton = &motion.skeleton;
    if skeleton.rest_pose_stands() || motion.frames() == 0 || !feet_by_name(skeleton).is_empty() {
        return find_feet(skeleton);
    }
    let first = motion.slice(0..1);
    feet_by_topology(skeleton, &first.world_positions(), &first.world_end_sites(), motion.up_axis())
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

    /// A one-frame motion holding the rest pose.
    fn still(skeleton: Skeleton) -> Motion {
        let n = skeleton.len();
        let translations = skeleton.joints.iter().map(|j| j.offset).collect();
        Motion { skeleton, frame_time: 1.0 / 30.0, rotations: vec![glam::Quat::IDENTITY; n], translations }
    }

    #[test]
    fn feet_by_name_and_by_topology() {
        let named = biped(["UpLeg", "Leg", "Foot", "ToeBase"]);
        assert_eq!(feet_by_name(&named), vec![4, 5, 8, 9]);
        assert_eq!(find_feet(&named), vec![4, 5, 8, 9]);
        // Anonymous names: the lowest leaves (toes) and their parents (ankles) are found.
        let mut anonymous = named.clone();
        for (n, joint) in anonymous.joints.iter_mut().enumerate() {
            joint.name = format!("j{n}");
        }
        assert!(feet_by_name(&anonymous).is_empty());
        assert_eq!(find_feet(&anonymous), vec![4, 5, 8, 9]);
        assert_eq!(find_feet_in(&still(anonymous.clone())), vec![4, 5, 8, 9]);
        // A rest pose with every bone along +X says nothing: the first frame stands the rig up.
        let mut flat = anonymous.clone();
        for joint in &mut flat.joints[1..] {
            joint.offset = Vec3::new(joint.offset.length(), 0.0, 0.0);
        }
        assert!(!flat.rest_pose_stands());
        // (Rotations would do it in a real file; local translations are simpler here.)
        let mut standing = still(flat);
        standing.translations = anonymous.joints.iter().map(|j| j.offset).collect();
        assert_eq!(find_feet_in(&standing), vec![4, 5, 8, 9]);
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
