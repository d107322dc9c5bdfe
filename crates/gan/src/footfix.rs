//! Foot-skate cleanup: while a foot's contact label is on, hold it at the contact run's mean
//! position with leg IK ([`motif_motion::ik`]: two-bone for hip, knee and ankle, FABRIK for longer
//! legs), blending in and out with a smoothstep over a few frames. Runs on the host in milliseconds.

use glam::{Quat, Vec3};
use motif_motion::locks::smoothstep;
use motif_motion::{Motion, ik};

/// Frames over which a plant blends in before and out after a contact run.
pub const BLEND_FRAMES: usize = 5;

/// FABRIK's passes per frame, and how near (in leg lengths) its end must come.
const FABRIK_ITERATIONS: usize = 32;
const FABRIK_TOLERANCE: f32 = 1e-4;

/// Fixes `motion` in place. `contacts` is `frames × feet.len()`, row-major; each foot must have
/// a leg of two bones or more above it ([`leg_chain`]) for the IK, others are left alone.
pub fn fix_foot_skate(motion: &mut Motion, feet: &[usize], contacts: &[bool]) {
    let frames = motion.frames();
    let n = motion.skeleton.joints.len();
    if frames == 0 || feet.is_empty() || contacts.len() != frames * feet.len() {
        return;
    }
    let (world_rot, world_pos) = motion.world_transforms();
    for (f, &ankle) in feet.iter().enumerate() {
        let Some(chain) = leg_chain(motion, ankle) else { continue };
        // A toe below another listed foot is carried by that foot's fix.
        if chain[..chain.len() - 1].iter().any(|j| feet.contains(j)) {
            continue;
        }
        let on: Vec<bool> = (0..frames).map(|t| contacts[t * feet.len() + f]).collect();
        let targets = plant_targets(&on, |t| world_pos[t * n + ankle]);
        for (t, target) in targets.iter().enumerate() {
            let Some((target, weight)) = *target else { continue };
            let at = |j: usize| t * n + j;
            let desired = world_pos[at(ankle)].lerp(target, weight);
            if chain.len() > 3 {
                let pose = Pose { rotations: &world_rot[at(0)..at(n)], positions: &world_pos[at(0)..at(n)] };
                let local = longer_leg_ik(motion, &chain, pose, desired);
                for (&j, q) in chain.iter().zip(local) {
                    motion.rotations[at(j)] = q;
                }
                continue;
            }
            let (hip, knee) = (chain[0], chain[1]);
            let (hip_local, knee_local) = two_bone_ik(
                [world_pos[at(hip)], world_pos[at(knee)], world_pos[at(ankle)]],
                [world_rot[at(hip)], world_rot[at(knee)]],
                motion.skeleton.joints[hip].parent.map(|p| world_rot[at(p)]).unwrap_or(Quat::IDENTITY),
                desired,
            );
            // Keep the foot's world orientation: its local rotation absorbs the leg's change.
            let knee_world =
                motion.skeleton.joints[hip].parent.map(|p| world_rot[at(p)]).unwrap_or(Quat::IDENTITY) * hip_local * knee_local;
            motion.rotations[at(hip)] = hip_local;
            motion.rotations[at(knee)] = knee_local;
            motion.rotations[at(ankle)] = (knee_world.inverse() * world_rot[at(ankle)]).normalize();
        }
    }
}

/// The joints of the leg above `ankle`, top first and `ankle` last, that the fix may turn: up to
/// where the tree branches into the body, less the top joints that never turn in the clip (a
/// rigid hip socket, an insect's fixed coxa). `None` where fewer than two bones are left.
fn leg_chain(motion: &Motion, ankle: usize) -> Option<Vec<usize>> {
    let skeleton = &motion.skeleton;
    let children = skeleton.children();
    let mut chain = vec![ankle];
    while let Some(parent) = skeleton.parent(chain[chain.len() - 1]) {
        if children[parent].len() > 1 || skeleton.parent(parent).is_none() {
            // The body: a joint above has the leg's top, and the root moves the whole figure.
            break;
        }
        chain.push(parent);
    }
    let (frames, n) = (motion.frames(), skeleton.len());
    let turns = |j: usize| (1..frames).any(|t| motion.rotations[t * n + j].angle_between(motion.rotations[j]) > 1e-4);
    while chain.len() > 3 && !turns(chain[chain.len() - 1]) {
        chain.pop();
    }
    chain.reverse();
    (chain.len() >= 3).then_some(chain)
}

/// One frame's world rotations and positions, `joints` long.
struct Pose<'a> {
    rotations: &'a [Quat],
    positions: &'a [Vec3],
}

/// New local rotations of `chain`'s joints (top first, ankle last) that put the ankle at
/// `target`, by FABRIK from the leg's own pose; the ankle keeps its world orientation.
fn longer_leg_ik(motion: &Motion, chain: &[usize], pose: Pose, target: Vec3) -> Vec<Quat> {
    let mut points: Vec<Vec3> = chain.iter().map(|&j| pose.positions[j]).collect();
    let length: f32 = points.windows(2).map(|w| w[0].distance(w[1])).sum();
    ik::fabrik(&mut points, target, FABRIK_TOLERANCE * length, FABRIK_ITERATIONS);
    let mut above = motion.skeleton.parent(chain[0]).map(|p| pose.rotations[p]).unwrap_or(Quat::IDENTITY);
    let mut local = Vec::with_capacity(chain.len());
    for (i, &j) in chain.iter().enumerate() {
        // Each bone turns the least that takes it from its old direction onto its new one.
        let turn = match i + 1 < chain.len() {
            true => {
                let (old, new) = (pose.positions[chain[i + 1]] - pose.positions[j], points[i + 1] - points[i]);
                old.try_normalize().zip(new.try_normalize()).map(|(a, b)| Quat::from_rotation_arc(a, b)).unwrap_or(Quat::IDENTITY)
            }
            false => Quat::IDENTITY,
        };
        let world = turn * pose.rotations[j];
        local.push((above.inverse() * world).normalize());
        above = world;
    }
    local
}

/// Per frame: the planted position and blend weight, or `None` where the foot is free.
fn plant_targets(on: &[bool], position: impl Fn(usize) -> Vec3) -> Vec<Option<(Vec3, f32)>> {
    let frames = on.len();
    let mut out: Vec<Option<(Vec3, f32)>> = vec![None; frames];
    let mut t = 0;
    while t < frames {
        if !on[t] {
            t += 1;
            continue;
        }
        let start = t;
        while t < frames && on[t] {
            t += 1;
        }
        let mean = (start..t).map(&position).sum::<Vec3>() / (t - start) as f32;
        for (i, slot) in out.iter_mut().enumerate().take((t + BLEND_FRAMES).min(frames)).skip(start.saturating_sub(BLEND_FRAMES))
        {
            let distance = if i < start { start - i } else { (i + 1).saturating_sub(t) };
            let w = smoothstep(1.0 - distance as f32 / (BLEND_FRAMES + 1) as f32);
            // Where two runs' blends overlap, the stronger plant wins.
            if slot.is_none_or(|(_, old)| old < w) {
                *slot = Some((mean, w));
            }
        }
    }
    out
}

/// New local rotations of hip and knee that put the ankle at `target` (as near as the leg's
/// length allows), keeping the knee's hinge as near its current axis as the new leg allows.
fn two_bone_ik(pos: [Vec3; 3], world: [Quat; 2], hip_parent: Quat, target: Vec3) -> (Quat, Quat) {
    let [h, k, a] = pos;
    let (l1, l2) = ((k - h).length(), (a - k).length());
    if l1 < 1e-6 || l2 < 1e-6 {
        return ((hip_parent.inverse() * world[0]).normalize(), (world[0].inverse() * world[1]).normalize());
    }
    let (thigh, shin) = ((k - h) / l1, (a - k) / l2);
    // Oriented as `ik::two_bone` gives it. A leg too straight for the cross product to be
    // precise bends about the knee's own x axis.
    let bent = shin.cross(thigh);
    let hinge = if bent.length() > 1e-3 { bent.normalize() } else { world[1] * Vec3::X };
    // Exactly across each bone, or `aim` would shear.
    let across = |bone: Vec3| hinge.reject_from_normalized(bone).try_normalize().unwrap_or_else(|| bone.any_orthonormal_vector());
    let leg = ik::two_bone(h, target, [l1, l2], hinge.cross(target - h));
    let hip_world = ik::aim(thigh, across(thigh), (leg.mid - h).normalize(), leg.hinge) * world[0];
    let knee_world = ik::aim(shin, across(shin), (leg.end - leg.mid).normalize(), leg.hinge) * world[1];
    ((hip_parent.inverse() * hip_world).normalize(), (hip_world.inverse() * knee_world).normalize())
}

#[cfg(test)]
mod tests {
    use super::*;
    use motif_demo::creature::{self, Creature};
    use motif_motion::contacts::{contact_labels, find_feet_in, legs_of};
    use motif_motion::features::FeatureOptions;

    /// Per contact run of each foot the fix moves: how far the ankle strays from where the run
    /// started (the largest distance over the run).
    fn run_drifts(motion: &Motion, feet: &[usize], contacts: &[bool]) -> Vec<f32> {
        let (frames, n) = (motion.frames(), motion.skeleton.len());
        let positions = motion.world_positions();
        let mut drifts = Vec::new();
        for (k, &foot) in feet.iter().enumerate() {
            let knee = motion.skeleton.parent(foot);
            if knee
                .is_some_and(|knee| feet.contains(&knee) || motion.skeleton.parent(knee).is_some_and(|hip| feet.contains(&hip)))
            {
                continue;
            }
            let mut t = 0;
            while t < frames {
                let start = t;
                while t < frames && contacts[t * feet.len() + k] {
                    t += 1;
                }
                if t > start {
                    let from = positions[start * n + foot];
                    drifts.push((start..t).map(|f| positions[f * n + foot].distance(from)).fold(0.0, f32::max));
                }
                t += 1;
            }
        }
        drifts
    }

    #[test]
    fn holds_the_shared_walks_planted_feet() {
        let Some(text) = motif_testdata::text("cmu_12_01_walk_pybvh.bvh") else { return };
        let walk = Motion::from_bvh(&motif_bvh::read(&text).unwrap());
        let feet = find_feet_in(&walk);
        let contacts = contact_labels(&walk, &feet, FeatureOptions::default().contact_speed);
        let height = walk.skeleton.height();
        // As captured, and with the body dragged forward half a percent of its height a frame so
        // every planted foot slides and the IK has to bend the legs.
        let mut dragged = walk.clone();
        let n = walk.skeleton.len();
        for t in 0..walk.frames() {
            dragged.translations[t * n].z += 0.005 * height * t as f32;
        }
        for (name, input) in [("as captured", walk), ("dragged", dragged)] {
            let mut fixed = input.clone();
            fix_foot_skate(&mut fixed, &feet, &contacts);
            let [before, after] = [&input, &fixed].map(|m| run_drifts(m, &feet, &contacts));
            let mean = |d: &[f32]| d.iter().sum::<f32>() / d.len() as f32 / height;
            let max = |d: &[f32]| d.iter().copied().fold(0.0, f32::max) / height;
            eprintln!(
                "{name}: {} runs, drift per run in skeleton heights: mean {:.3e} -> {:.3e}, max {:.3e} -> {:.3e}",
                after.len(),
                mean(&before),
                mean(&after),
                max(&before),
                max(&after)
            );
            assert!(!after.is_empty());
            // The ends of a stance are out of the leg's reach from the run's mean, so some drift stays.
            assert!(mean(&after) < 0.7 * mean(&before) && max(&after) < max(&before), "{name}: the fix does not hold the feet");
        }
    }

    /// Drags `motion`'s body forward half a percent of its height a frame, so every planted foot
    /// slides, fixes it with the contacts found on `motion`, and checks that every leg is held.
    fn assert_every_leg_held(what: &str, motion: &Motion) {
        let feet = find_feet_in(motion);
        let contacts = contact_labels(motion, &feet, FeatureOptions::default().contact_speed);
        let (height, n) = (motion.skeleton.height(), motion.skeleton.len());
        let mut dragged = motion.clone();
        for t in 0..motion.frames() {
            dragged.translations[t * n].z += 0.005 * height * t as f32;
        }
        let mut fixed = dragged.clone();
        fix_foot_skate(&mut fixed, &feet, &contacts);
        for leg in legs_of(&motion.skeleton, &feet) {
            let columns: Vec<usize> = leg.iter().map(|j| feet.iter().position(|f| f == j).unwrap()).collect();
            let on: Vec<bool> = contacts.chunks(feet.len()).flat_map(|row| columns.iter().map(move |&c| row[c])).collect();
            let [before, after] = [&dragged, &fixed].map(|m| run_drifts(m, &leg, &on));
            let mean = |d: &[f32]| d.iter().sum::<f32>() / d.len() as f32 / height;
            let names: Vec<&str> = leg.iter().map(|&j| motion.skeleton.joints[j].name.as_str()).collect();
            eprintln!(
                "{what} {names:?}: {} runs, mean drift per run {:.3e} -> {:.3e} skeleton heights",
                after.len(),
                mean(&before),
                mean(&after)
            );
            assert!(!after.is_empty() && mean(&after) < 0.3 * mean(&before), "{what} {names:?}: the fix does not hold the leg");
        }
    }

    #[test]
    fn holds_every_leg_of_the_synthetic_creatures() {
        for kind in Creature::ALL {
            let motion = creature::generate(kind, &motif_demo::Options { seconds: 10.0, seed: 1 }).unwrap().motion;
            assert_every_leg_held(&format!("{kind:?}"), &motion);
        }
    }

    #[test]
    fn legs_of_three_moving_bones_are_held_by_fabrik() {
        let mut motion = creature::generate(Creature::Hexapod, &motif_demo::Options { seconds: 10.0, seed: 1 }).unwrap().motion;
        // The coxae swing a little, as a real insect's do: each leg is then three turning bones.
        let n = motion.skeleton.len();
        let coxae: Vec<usize> = (0..n).filter(|&j| motion.skeleton.joints[j].name.ends_with("Coxa")).collect();
        for t in 0..motion.frames() {
            for (k, &coxa) in coxae.iter().enumerate() {
                motion.rotations[t * n + coxa] = Quat::from_rotation_y(0.15 * (0.1 * t as f32 + k as f32).sin());
            }
        }
        let feet = find_feet_in(&motion);
        let ankles: Vec<usize> = feet.iter().copied().filter(|j| motion.skeleton.joints[*j].name.ends_with("Tarsus")).collect();
        assert_eq!(ankles.len(), 6);
        for ankle in ankles {
            let chain = leg_chain(&motion, ankle).unwrap();
            assert!(chain.len() == 4 && coxae.contains(&chain[0]), "{chain:?}");
        }
        assert_every_leg_held("hexapod with swinging coxae", &motion);
    }
}
