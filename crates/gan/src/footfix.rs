//! Foot-skate cleanup: while a foot's contact label is on, hold it at the contact run's mean
//! position with a two-bone leg IK (hip, knee, ankle), blending in and out with a smoothstep over
//! a few frames. Runs on the host in milliseconds.

use glam::{Quat, Vec3};
use motif_motion::Motion;

/// Frames over which a plant blends in before and out after a contact run.
pub const BLEND_FRAMES: usize = 5;

/// Fixes `motion` in place. `contacts` is `frames × feet.len()`, row-major; each foot must have
/// a parent (knee) and grandparent (hip) for the IK, others are left alone.
pub fn fix_foot_skate(motion: &mut Motion, feet: &[usize], contacts: &[bool]) {
    let frames = motion.frames();
    let n = motion.skeleton.joints.len();
    if frames == 0 || feet.is_empty() || contacts.len() != frames * feet.len() {
        return;
    }
    let (world_rot, world_pos) = motion.world_transforms();
    for (f, &ankle) in feet.iter().enumerate() {
        let Some(knee) = motion.skeleton.joints[ankle].parent else { continue };
        let Some(hip) = motion.skeleton.joints[knee].parent else { continue };
        // A toe below another listed foot is carried by that foot's fix.
        if feet.contains(&knee) || feet.contains(&hip) {
            continue;
        }
        let on: Vec<bool> = (0..frames).map(|t| contacts[t * feet.len() + f]).collect();
        let targets = plant_targets(&on, |t| world_pos[t * n + ankle]);
        for (t, &planted) in targets.iter().enumerate() {
            let Some((target, weight)) = planted else { continue };
            let at = |j: usize| t * n + j;
            let desired = world_pos[at(ankle)].lerp(target, weight);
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

fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// New local rotations of hip and knee that put the ankle at `target` (as near as the leg's
/// length allows), keeping the knee in its current bending plane.
fn two_bone_ik(pos: [Vec3; 3], world: [Quat; 2], hip_parent: Quat, target: Vec3) -> (Quat, Quat) {
    let [h, k, a] = pos;
    let (l1, l2) = ((k - h).length(), (a - k).length());
    let hip_local = (hip_parent.inverse() * world[0]).normalize();
    let knee_local = (world[0].inverse() * world[1]).normalize();
    if l1 < 1e-6 || l2 < 1e-6 {
        return (hip_local, knee_local);
    }
    let reach = (target - h).length().clamp((l1 - l2).abs() + 1e-4, l1 + l2 - 1e-4);
    let (u, v) = ((h - k) / l1, (a - k) / l2);
    let current = u.dot(v).clamp(-1.0, 1.0).acos();
    let wanted = ((l1 * l1 + l2 * l2 - reach * reach) / (2.0 * l1 * l2)).clamp(-1.0, 1.0).acos();
    // Bend about the plane's normal; a straight leg bends about the knee's own x axis.
    let normal = u.cross(v).try_normalize().unwrap_or_else(|| world[1] * Vec3::X);
    let bend = Quat::from_axis_angle(normal, wanted - current);
    let knee_world = (bend * world[1]).normalize();
    let ankle = k + bend * (a - k);
    let swing = Quat::from_rotation_arc((ankle - h).normalize_or(Vec3::Y), (target - h).normalize_or(Vec3::Y));
    let hip_world = (swing * world[0]).normalize();
    ((hip_parent.inverse() * hip_world).normalize(), (world[0].inverse() * knee_world).normalize())
}
