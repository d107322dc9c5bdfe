//! Foot-skate cleanup: while a foot's contact label is on, hold it at the contact run's mean
//! position with leg IK ([`motif_motion::ik`]: two-bone for hip, knee and ankle, FABRIK for longer
//! legs), blending in and out with a smoothstep over a sixth of a second; a toe held below a
//! moving ankle turns the ankle to stay put. Nothing in it may change in one frame: a knee bends
//! about the leg's mean axis, its last reach is eased, plants sit no lower than their floor, and
//! overlapping blends glide from one plant to the next, and the IK's turns are smoothed where a
//! hold blends in or out (a 120 fps clip shows any step as jerk).
//! Between two plants, a foot that skims the floor is lifted as high as it swings in the clip,
//! along a sine arch, the lift smoothed over a few frames. Runs on the host in milliseconds.

use super::drift::box_blur;
use glam::{Quat, Vec3};
use motif_motion::contacts::{PLANT_TOLERANCE, floor_heights, legs_of, standing};
use motif_motion::locks::smoothstep;
use motif_motion::{Motion, ik};

/// Share of a leg's reach that [`within_soft_reach`] eases.
const SOFT_REACH: f32 = 0.02;

/// Seconds over which a plant blends in before and out after a contact run (5 frames at the
/// working rate): in frames, a blend ran 4× as fast on a 120 fps clip as on a 30 fps one.
const BLEND_SECONDS: f64 = 5.0 / 30.0;

/// [`BLEND_SECONDS`] in frames of `motion`.
fn blend_frames(motion: &Motion) -> usize {
    (BLEND_SECONDS / motion.frame_time).round().max(1.0) as usize
}

/// FABRIK's passes per frame, and how near (in leg lengths) its end must come.
const FABRIK_ITERATIONS: usize = 32;
const FABRIK_TOLERANCE: f32 = 1e-4;

/// A foot whose planted steps slide faster than this in its clip, in skeleton heights per second,
/// skims the floor on purpose (a dancer's slide, a captured heel roll): it is never lifted. A
/// clean plant-and-lift gait slides at ≈ 0 (the synthetic creatures: 1e-6).
const SKIM_SPEED: f32 = 0.02;

/// Seconds over which a swing's lift is smoothed ([`smoothed_lifts`]).
const LIFT_SMOOTHING: f64 = 2.0 / 30.0;

/// Seconds over which the IK's turns of each leg joint are smoothed ([`smoothed_rotations`]).
const CORRECTION_SMOOTHING: f64 = 1.0 / 60.0;

/// How much further from its floor, and how much faster, than a standing foot a foot may be
/// for the generator's contact label on it to be trusted. A stance the generator lets slide is
/// faster than a standing foot but slower than a swing (2× the speed dropped the hexapod's good
/// labels; 4× kept the quadruped's bad ones).
const LABEL_HEIGHT_SLACK: f32 = 2.0;
const LABEL_SPEED_SLACK: f32 = 3.0;

/// What the fix takes from the clip a result was made from: per foot, the floor it stands on and
/// how high it lifts between plants.
#[derive(Clone, Debug, PartialEq)]
pub struct Ground {
    /// Axis of up (0 x, 1 y, 2 z).
    pub up: usize,
    /// Lowest height of each foot in the clip.
    pub floors: Vec<f32>,
    /// The median peak of each foot's swings above its floor; 0 for a foot that skims (never lifted).
    swing_peaks: Vec<f32>,
    /// The longest a foot of the clip stays off the floor, in seconds: a longer gap between two
    /// plants of a result is not a step, and is left alone.
    longest_swing: f64,
    /// Half the median time a foot of the clip stays off the floor, in seconds: a shorter gap
    /// between two plants of a result is not a step ([`close_short_gaps`]).
    half_swing: f64,
}

impl Ground {
    /// `feet`'s floors and swings in `clip`.
    pub fn of(clip: &Motion, feet: &[usize]) -> Ground {
        let (n, up, height) = (clip.skeleton.len(), clip.up_axis(), clip.skeleton.height());
        let positions = clip.world_positions();
        let floors = floor_heights(&positions, n, feet, up);
        let frames = clip.frames();
        let mut swings = Vec::new();
        let swing_peaks = feet
            .iter()
            .zip(&floors)
            .map(|(&foot, &floor)| {
                let lift = |t: usize| (positions[t * n + foot][up] - floor) / height;
                let low = |t: usize| lift(t) <= PLANT_TOLERANCE;
                let (mut peaks, mut skim, mut low_steps) = (Vec::new(), 0.0f32, 0usize);
                let mut t = 0;
                while t < frames {
                    if low(t) {
                        if t > 0 && low(t - 1) {
                            let mut step = positions[t * n + foot] - positions[(t - 1) * n + foot];
                            step[up] = 0.0;
                            skim += step.length() / height / clip.frame_time as f32;
                            low_steps += 1;
                        }
                        t += 1;
                        continue;
                    }
                    let start = t;
                    while t < frames && !low(t) {
                        t += 1;
                    }
                    swings.push(t - start);
                    peaks.push((start..t).map(lift).fold(0.0, f32::max) * height);
                }
                peaks.sort_by(f32::total_cmp);
                let skims = low_steps > 0 && skim / low_steps as f32 > SKIM_SPEED;
                if skims || peaks.is_empty() { 0.0 } else { peaks[peaks.len() / 2] }
            })
            .collect();
        swings.sort_unstable();
        let seconds = |frames: usize| frames as f64 * clip.frame_time;
        let longest_swing = seconds(swings.last().copied().unwrap_or(0));
        let half_swing = seconds(swings.get(swings.len() / 2).copied().unwrap_or(0)) / 2.0;
        Ground { up, floors, swing_peaks, longest_swing, half_swing }
    }
}

/// Row-major `frames × feet`: where `motion`'s feet are to be held. Wherever a foot stands on its
/// floor in `ground` (within [`PLANT_TOLERANCE`], slower than `speed` skeleton heights per second),
/// and where `labels` (the generator's contact channels, same shape) say it is down while it is
/// within [`LABEL_HEIGHT_SLACK`] and [`LABEL_SPEED_SLACK`] times that of standing: a label on a
/// foot that swings low and fast is the generator's error (a quadruped's front paw labelled down
/// in 90 % of the frames), and holding it would leave the paw gliding where the swing lift clears
/// it. A foot the fix never lifts (its clip slides it on purpose) keeps every label: holding is
/// all the fix can do for it.
pub fn held_contacts(motion: &Motion, feet: &[usize], labels: &[bool], ground: &Ground, speed: f32) -> Vec<bool> {
    let slack = (LABEL_HEIGHT_SLACK - 1.0) * PLANT_TOLERANCE * motion.skeleton.height();
    let raised: Vec<f32> = ground.floors.iter().map(|floor| floor + slack).collect();
    let near = standing(motion, feet, &raised, ground.up, LABEL_SPEED_SLACK * speed);
    let stands = standing(motion, feet, &ground.floors, ground.up, speed);
    let lifted = |i: usize| ground.swing_peaks[i % feet.len()] > 0.0;
    let mut held: Vec<bool> = (0..labels.len()).map(|i| (labels[i] && (near[i] || !lifted(i))) || stands[i]).collect();
    let half_swing = (ground.half_swing / motion.frame_time).round() as usize;
    close_short_gaps(&mut held, feet.len(), half_swing.min(blend_frames(motion)));
    held
}

/// Fills each foot's gaps of under `shortest` frames between two holds of `held` (row-major,
/// `columns` feet): a foot up for a frame or two is not a step, and the two plants' blends,
/// overlapping in the gap, moved it from one plant's place to the other's as fast as the gap
/// (a jump's landing: 2.6 units in two frames at 120 fps, a jerk 75× the clip's).
fn close_short_gaps(held: &mut [bool], columns: usize, shortest: usize) {
    for foot in 0..columns {
        let mut last_held: Option<usize> = None;
        for t in 0..held.len() / columns {
            if !held[t * columns + foot] {
                continue;
            }
            if let Some(last) = last_held.filter(|&last| t - last > 1 && t - last - 1 < shortest) {
                (last + 1..t).for_each(|gap| held[gap * columns + foot] = true);
            }
            last_held = Some(t);
        }
    }
}

/// Fixes `motion` in place. `contacts` is `frames × feet.len()`, row-major; each foot must have
/// a leg of two bones or more above it ([`leg_chain`]) for the IK, others are left alone.
/// `ground` is [`Ground::of`] the clip `motion` was made from, on the same `feet`.
pub fn fix_foot_skate(motion: &mut Motion, feet: &[usize], contacts: &[bool], ground: &Ground) {
    let frames = motion.frames();
    let n = motion.skeleton.joints.len();
    if frames == 0 || feet.is_empty() || contacts.len() != frames * feet.len() || ground.floors.len() != feet.len() {
        return;
    }
    let (world_rot, world_pos) = motion.world_transforms();
    let blend = blend_frames(motion);
    let column = |j: usize| feet.iter().position(|&f| f == j).expect("a leg is made of feet");
    // A plant is held no lower than its foot's floor, where the swing's arch starts and ends: a
    // plant sunk into the floor dropped the foot through it in one frame as the swing ended.
    let on_floor = |t: usize, j: usize| {
        let mut p = world_pos[t * n + j];
        p[ground.up] = p[ground.up].max(ground.floors[column(j)]);
        p
    };
    for leg in legs_of(&motion.skeleton, feet) {
        // The leg's top foot is the one the IK moves; the ones below it ride on it.
        let ankle = leg[0];
        let Some(chain) = leg_chain(motion, ankle) else { continue };
        let knee = knee_axis(&chain, &world_rot, &world_pos, n);
        let on: Vec<Vec<bool>> =
            leg.iter().map(|&j| (0..frames).map(|t| contacts[t * feet.len() + column(j)]).collect()).collect();
        let plants: Vec<Vec<Option<Plant>>> =
            leg.iter().zip(&on).map(|(&j, on)| plant_targets(on, blend, |t| on_floor(t, j))).collect();
        let least = swing_floors(motion, &leg, &plants, ground, column);
        // Where each toe below the ankle was, on average, while the ankle stood: a planted foot
        // is held whole, not only at the ankle.
        let toes: Vec<Vec<Option<Plant>>> =
            leg[1..].iter().map(|&toe| plant_targets(&on[0], blend, |t| on_floor(t, toe))).collect();
        let mut targets: Vec<Option<(Vec3, Quat)>> = vec![None; frames];
        let mut lifts = vec![0.0f32; frames];
        for t in 0..frames {
            let at = |j: usize| t * n + j;
            let held = plants[0][t].map(|p| world_pos[at(ankle)].lerp(p.position, p.weight));
            if held.is_none() && least[0][t] == f32::NEG_INFINITY {
                continue;
            }
            let desired = held.unwrap_or(world_pos[at(ankle)]);
            // The ankle turns to point each toe where it stood.
            let mut ankle_world = world_rot[at(ankle)];
            for (&toe, plant) in leg[1..].iter().zip(&toes) {
                if let Some(Plant { position, weight }) = plant[t] {
                    let (from, to) = (world_pos[at(toe)] - world_pos[at(ankle)], position - desired);
                    if let (Some(from), Some(to)) = (from.try_normalize(), to.try_normalize()) {
                        ankle_world = Quat::IDENTITY.slerp(Quat::from_rotation_arc(from, to), weight) * ankle_world;
                    }
                }
            }
            // Then up, as far as the lowest-reaching foot of the leg needs.
            let turn = ankle_world * world_rot[at(ankle)].inverse();
            lifts[t] = leg
                .iter()
                .zip(&least)
                .map(|(&j, least)| least[t] - (desired + turn * (world_pos[at(j)] - world_pos[at(ankle)]))[ground.up])
                .fold(0.0, f32::max);
            targets[t] = Some((desired, ankle_world));
        }
        let free: Vec<bool> = plants[0].iter().map(|p| p.is_none_or(|p| p.weight < 1.0)).collect();
        let lifts = smoothed_lifts(&lifts, &free, (LIFT_SMOOTHING / motion.frame_time).round().max(1.0) as usize);
        // What the IK turns each joint of the chain by, per frame (identity where it leaves the leg).
        let mut corrections = vec![vec![Quat::IDENTITY; frames]; chain.len()];
        for t in 0..frames {
            let Some((mut desired, ankle_world)) = targets[t] else { continue };
            let at = |j: usize| t * n + j;
            desired[ground.up] += lifts[t];
            let pose = Pose { rotations: &world_rot[at(0)..at(n)], positions: &world_pos[at(0)..at(n)] };
            let local = match chain.len() > 3 {
                true => longer_leg_ik(motion, &chain, pose, desired, ankle_world),
                false => two_bone_leg_ik(motion, &chain, pose, (desired, ankle_world), knee),
            };
            for ((&j, q), path) in chain.iter().zip(local).zip(&mut corrections) {
                path[t] = q * motion.rotations[at(j)].inverse();
            }
        }
        let radius = (CORRECTION_SMOOTHING / motion.frame_time).round() as usize;
        for (&j, path) in chain.iter().zip(&corrections) {
            // A foot fully held keeps its exact hold; the smoothing takes over as the hold lets go.
            for (t, smooth) in smoothed_rotations(path, radius).into_iter().enumerate() {
                let held = plants[0][t].map_or(0.0, |p| p.weight);
                let c = smooth.slerp(path[t], held);
                motion.rotations[t * n + j] = (c * motion.rotations[t * n + j]).normalize();
            }
        }
    }
}

/// `path` (a rotation per frame) blurred over `radius` frames each side, twice: near a straight
/// leg the IK's knee follows the hip's smallest shake many times over, and a 120 fps clip shows
/// that as jerk; a plant's hold changes smoothly and is kept.
fn smoothed_rotations(path: &[Quat], radius: usize) -> Vec<Quat> {
    // One hemisphere along the path, so that neighbours average to their rotation between.
    let mut aligned = path.to_vec();
    for t in 1..aligned.len() {
        if aligned[t].dot(aligned[t - 1]) < 0.0 {
            aligned[t] = -aligned[t];
        }
    }
    let component = |i: usize| {
        let values: Vec<f32> = aligned.iter().map(|q| q.to_array()[i]).collect();
        box_blur(&box_blur(&values, radius), radius)
    };
    let [x, y, z, w] = [0, 1, 2, 3].map(component);
    (0..path.len()).map(|t| Quat::from_xyzw(x[t], y[t], z[t], w[t]).normalize()).collect()
}

/// `lifts` (per frame, how far a leg is raised) eased in and out over `radius` frames each side,
/// and never below the frame's own. Raw, the lift kinks wherever the arch meets the foot's own
/// path, and steps where a swing starts with a toe below its floor (a jump's push-off: 0.64 of
/// a 3-unit foot in one frame, the knee 15° to 28°). So each lift first reaches out to its
/// `free` neighbours (the ankle not fully planted) along a smoothstep ramp, and the blur then
/// rounds the ramps' kinks (reaching `2 × radius` frames into a plant, as little as it lifts there).
fn smoothed_lifts(lifts: &[f32], free: &[bool], radius: usize) -> Vec<f32> {
    let reach = 2 * radius;
    let envelope: Vec<f32> = (0..lifts.len())
        .map(|t| {
            if !free[t] {
                return lifts[t];
            }
            let ramp = |s: usize| smoothstep(1.0 - s.abs_diff(t) as f32 / (reach + 1) as f32);
            let near = t.saturating_sub(reach)..(t + reach + 1).min(lifts.len());
            near.map(|s| lifts[s] * ramp(s)).fold(lifts[t], f32::max)
        })
        .collect();
    box_blur(&box_blur(&envelope, radius), radius).into_iter().zip(lifts).map(|(smooth, &raw)| smooth.max(raw)).collect()
}

/// Per foot of `leg` (in its order) and frame, the least height it may have: within each gap
/// between frames where a foot of the leg is fully planted, a sine arch up to the foot's swing
/// peak in the clip, so that it does not skim the floor; `-inf` elsewhere. Gaps longer than twice
/// the clip's longest step are not steps, and are left alone.
fn swing_floors(
    motion: &Motion,
    leg: &[usize],
    plants: &[Vec<Option<Plant>>],
    ground: &Ground,
    column: impl Fn(usize) -> usize,
) -> Vec<Vec<f32>> {
    let frames = motion.frames();
    let mut least = vec![vec![f32::NEG_INFINITY; frames]; leg.len()];
    let planted = |t: usize| plants.iter().any(|p| p[t].is_some_and(|p| p.weight >= 1.0));
    // Frames from one plant to the next in the clip's longest step, blends included.
    let step = (ground.longest_swing / motion.frame_time).round() as usize + 2 * blend_frames(motion);
    let mut t = 0;
    while t < frames {
        if planted(t) {
            t += 1;
            continue;
        }
        let gap = t;
        while t < frames && !planted(t) {
            t += 1;
        }
        // Frames `gap..t` are free. At the clip's start or end only one plant bounds them: the
        // arch rises from that side as in a step of the clip's longest.
        let (after_plant, before_plant) = (gap > 0, t < frames);
        let span = match (after_plant, before_plant) {
            (true, true) => t + 1 - gap,
            (false, false) => continue,
            _ => step,
        };
        if span > 2 * step || t - gap >= span {
            continue;
        }
        for i in gap..t {
            let from_plant = match (after_plant, before_plant) {
                (true, true) => i + 1 - gap,
                (true, false) => (i + 1 - gap).min(span / 2),
                _ => (t - i).min(span / 2),
            };
            let arch = (std::f32::consts::PI * from_plant as f32 / span as f32).sin();
            for (least, &j) in least.iter_mut().zip(leg) {
                let k = column(j);
                least[i] = ground.floors[k] + ground.swing_peaks[k] * arch;
            }
        }
    }
    least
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
/// `target`, by FABRIK from the leg's own pose, the ankle turned to `ankle_world`.
fn longer_leg_ik(motion: &Motion, chain: &[usize], pose: Pose, target: Vec3, ankle_world: Quat) -> Vec<Quat> {
    let mut points: Vec<Vec3> = chain.iter().map(|&j| pose.positions[j]).collect();
    let length: f32 = points.windows(2).map(|w| w[0].distance(w[1])).sum();
    ik::fabrik(&mut points, target, FABRIK_TOLERANCE * length, FABRIK_ITERATIONS);
    let mut above = motion.skeleton.parent(chain[0]).map(|p| pose.rotations[p]).unwrap_or(Quat::IDENTITY);
    let mut local = Vec::with_capacity(chain.len());
    for (i, &j) in chain.iter().enumerate() {
        // Each bone turns the least that takes it from its old direction onto its new one.
        let world = match i + 1 < chain.len() {
            true => {
                let (old, new) = (pose.positions[chain[i + 1]] - pose.positions[j], points[i + 1] - points[i]);
                let turn = old.try_normalize().zip(new.try_normalize()).map(|(a, b)| Quat::from_rotation_arc(a, b));
                turn.unwrap_or(Quat::IDENTITY) * pose.rotations[j]
            }
            false => ankle_world,
        };
        local.push((above.inverse() * world).normalize());
        above = world;
    }
    local
}

/// Where a foot is held in one frame, and how strongly (1 inside a contact run, less in the blends).
#[derive(Clone, Copy, Debug)]
struct Plant {
    position: Vec3,
    weight: f32,
}

/// Per frame: the plant, or `None` where the foot is free. Where two runs' blends overlap, the
/// target moves from one run's mean to the other's as their weights cross, favouring the
/// stronger ever more as it nears 1 ([`dominance`]): a switch at the crossing would jump the
/// foot, and at 120 fps a jump of a millimetre is a jerk spike.
fn plant_targets(on: &[bool], blend: usize, position: impl Fn(usize) -> Vec3) -> Vec<Option<Plant>> {
    let frames = on.len();
    // Per frame: Σ dominance · mean, Σ dominance, the strongest weight.
    let mut sums = vec![(Vec3::ZERO, 0.0f32, 0.0f32); frames];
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
        for (i, sum) in sums.iter_mut().enumerate().take((t + blend).min(frames)).skip(start.saturating_sub(blend)) {
            let distance = if i < start { start - i } else { (i + 1).saturating_sub(t) };
            let weight = smoothstep(1.0 - distance as f32 / (blend + 1) as f32);
            let d = dominance(weight);
            *sum = (sum.0 + mean * d, sum.1 + d, sum.2.max(weight));
        }
    }
    sums.into_iter().map(|(at, total, weight)| (weight > 0.0).then(|| Plant { position: at / total, weight })).collect()
}

/// How much a plant of `weight` counts against an overlapping one: without bound as the weight
/// nears 1, so inside a run its own mean holds (to 1e-3 of the other's distance).
fn dominance(weight: f32) -> f32 {
    weight / (1.0 + 1e-3 - weight)
}

/// Where a leg of `reach` from `hip` eases the ankle towards `target` once it nears full stretch:
/// the last [`SOFT_REACH`] of the reach is approached exponentially, never arrived at. A hard
/// limit snapped the knee from 20° to straight in one frame wherever a plant went out of reach
/// (a jump's take-off), a jerk spike 2 000× the clip's.
fn within_soft_reach(hip: Vec3, target: Vec3, reach: f32) -> Vec3 {
    let (to, soft) = (target - hip, SOFT_REACH * reach);
    let (distance, start) = (to.length(), reach - soft);
    if distance <= start {
        return target;
    }
    hip + to * ((start + soft * (1.0 - (-(distance - start) / soft).exp())) / distance)
}

/// The axis the knee of a leg's first three joints bends about, in the frame of the top joint:
/// the mean over all frames of the bend axis, weighted by how far the leg bends. Taken frame by
/// frame, the axis flips where a nearly straight leg crosses over (a jump's landings), and the
/// IK swung the knee to the other side within one frame: a jerk spike 2 000× the clip's.
fn knee_axis(chain: &[usize], world_rot: &[Quat], world_pos: &[Vec3], n: usize) -> Vec3 {
    let [hip, knee, ankle] = [chain[0], chain[1], chain[2]];
    let bends = world_pos.chunks_exact(n).zip(world_rot.chunks_exact(n)).map(|(p, r)| {
        let (thigh, shin) = ((p[knee] - p[hip]).normalize_or_zero(), (p[ankle] - p[knee]).normalize_or_zero());
        r[hip].inverse() * shin.cross(thigh)
    });
    bends.sum::<Vec3>().try_normalize().unwrap_or(Vec3::X)
}

/// [`two_bone_ik`] on a chain of hip, knee and ankle: their new local rotations, the ankle at
/// `target.0` turned to `target.1`, the knee bending about `knee` ([`knee_axis`]).
fn two_bone_leg_ik(motion: &Motion, chain: &[usize], pose: Pose, target: (Vec3, Quat), knee: Vec3) -> Vec<Quat> {
    let (target, ankle_world) = target;
    let [hip, knee_joint, ankle] = [chain[0], chain[1], chain[2]];
    let hip_parent = motion.skeleton.parent(hip).map(|p| pose.rotations[p]).unwrap_or(Quat::IDENTITY);
    let (hip_local, knee_local) = two_bone_ik(
        [pose.positions[hip], pose.positions[knee_joint], pose.positions[ankle]],
        [pose.rotations[hip], pose.rotations[knee_joint]],
        (hip_parent, knee),
        target,
    );
    let knee_world = hip_parent * hip_local * knee_local;
    vec![hip_local, knee_local, (knee_world.inverse() * ankle_world).normalize()]
}

/// New local rotations of hip and knee that put the ankle at `target` (as near as the leg's
/// length allows), the knee bending about `frame.1` in the hip's frame; `frame.0` is the hip's
/// parent's world rotation.
fn two_bone_ik(pos: [Vec3; 3], world: [Quat; 2], frame: (Quat, Vec3), target: Vec3) -> (Quat, Quat) {
    let (hip_parent, knee_axis) = frame;
    let [h, k, a] = pos;
    let (l1, l2) = ((k - h).length(), (a - k).length());
    if l1 < 1e-6 || l2 < 1e-6 {
        return ((hip_parent.inverse() * world[0]).normalize(), (world[0].inverse() * world[1]).normalize());
    }
    let (thigh, shin) = ((k - h) / l1, (a - k) / l2);
    let hinge = world[0] * knee_axis;
    let target = within_soft_reach(h, target, l1 + l2);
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
    use motif_motion::contacts::{contact_labels, find_feet_in};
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
            fix_foot_skate(&mut fixed, &feet, &contacts, &Ground::of(&input, &feet));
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

    #[test]
    fn holding_a_jumps_feet_out_of_reach_keeps_the_legs_smooth() {
        let Some(text) = motif_testdata::text("fair1_jumping.bvh") else { return };
        let jump = Motion::from_bvh(&motif_bvh::read(&text).unwrap()).without_reference_pose();
        let feet = find_feet_in(&jump);
        let contacts = contact_labels(&jump, &feet, FeatureOptions::default().contact_speed);
        // The body bobs 4 % of its height at 1.5 Hz: planted feet go in and out of the legs' reach,
        // where a hard reach limit snapped the knees straight and a per-frame hinge flipped them.
        let (n, up, height) = (jump.skeleton.len(), jump.up_axis(), jump.skeleton.height());
        let mut bobbing = jump.clone();
        for t in 0..jump.frames() {
            let phase = std::f64::consts::TAU * 1.5 * t as f64 * jump.frame_time;
            bobbing.translations[t * n][up] += 0.04 * height * phase.sin() as f32;
        }
        let mut fixed = bobbing.clone();
        fix_foot_skate(&mut fixed, &feet, &contacts, &Ground::of(&jump, &feet));
        let jitter = |m: &Motion| motif_metrics::evaluate(&jump, m).jitter;
        let (before, after) = (jitter(&bobbing), jitter(&fixed));
        eprintln!("jitter in heights/s³: bobbing {before:.0}, held {after:.0}");
        // Holding feet while the body bobs bends the knees: some jerk is the fix's job. The hard
        // reach limit and the per-frame hinge made it 4×.
        assert!(after < 2.5 * before, "the fix jerks the legs: jitter {after:.0} against {before:.0}");
    }

    #[test]
    fn smoothing_the_ik_turns_takes_out_a_frame_by_frame_shake_and_keeps_a_slow_turn() {
        // A knee turning 0.01 rad a frame, shaken by ±0.05 rad from frame to frame.
        let turn = |t: usize| 0.01 * t as f32;
        let shaken: Vec<Quat> = (0..40).map(|t| Quat::from_rotation_x(turn(t) + if t % 2 == 0 { 0.05 } else { -0.05 })).collect();
        let smooth = smoothed_rotations(&shaken, 2);
        for (t, q) in smooth.iter().enumerate().take(34).skip(6) {
            let error = q.angle_between(Quat::from_rotation_x(turn(t)));
            assert!(error < 0.01, "frame {t}: {error} rad from the slow turn (the shake is 0.05)");
        }
        // q and -q are one rotation: a path that flips between them is smoothed as the same path.
        let flipped: Vec<Quat> = shaken.iter().enumerate().map(|(t, &q)| if t % 3 == 0 { -q } else { q }).collect();
        for (a, b) in smoothed_rotations(&flipped, 2).iter().zip(&smooth) {
            assert!(a.dot(*b).abs() > 1.0 - 1e-6, "a flipped sign changed the smoothed turn: {a} against {b}");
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
        fix_foot_skate(&mut fixed, &feet, &contacts, &Ground::of(motion, &feet));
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

    /// A synthetic creature's clip, its feet, their contact labels, its ground, and the same gait
    /// with every swing flattened: the ankle goes forward a tolerance's half above the floor, as
    /// a generator that blurs its steps gives it.
    fn skimming(kind: Creature) -> (Motion, Vec<usize>, Vec<bool>, Ground, Motion) {
        let clip = creature::generate(kind, &motif_demo::Options { seconds: 10.0, seed: 1 }).unwrap().motion;
        let feet = find_feet_in(&clip);
        let contacts = contact_labels(&clip, &feet, FeatureOptions::default().contact_speed);
        let ground = Ground::of(&clip, &feet);
        let (n, up, height) = (clip.skeleton.len(), clip.up_axis(), clip.skeleton.height());
        let (world_rot, world_pos) = clip.world_transforms();
        let mut skimming = clip.clone();
        for leg in legs_of(&clip.skeleton, &feet) {
            let (ankle, k) = (leg[0], feet.iter().position(|&f| f == leg[0]).unwrap());
            let chain = leg_chain(&clip, ankle).unwrap();
            let knee = knee_axis(&chain, &world_rot, &world_pos, n);
            for t in (0..clip.frames()).filter(|&t| !contacts[t * feet.len() + k]) {
                let pose = Pose { rotations: &world_rot[t * n..(t + 1) * n], positions: &world_pos[t * n..(t + 1) * n] };
                let mut low = pose.positions[ankle];
                low[up] = ground.floors[k] + 0.5 * PLANT_TOLERANCE * height;
                let local = match chain.len() > 3 {
                    true => longer_leg_ik(&clip, &chain, pose, low, world_rot[t * n + ankle]),
                    false => two_bone_leg_ik(&clip, &chain, pose, (low, world_rot[t * n + ankle]), knee),
                };
                for (&j, q) in chain.iter().zip(local) {
                    skimming.rotations[t * n + j] = q;
                }
            }
        }
        (clip, feet, contacts, ground, skimming)
    }

    #[test]
    fn feet_that_skim_the_floor_between_plants_are_lifted_smoothly() {
        use motif_metrics::{evaluate, foot_skating_per_leg};
        for kind in Creature::ALL {
            let (clip, feet, contacts, ground, skimming) = skimming(kind);
            let mut fixed = skimming.clone();
            fix_foot_skate(&mut fixed, &feet, &contacts, &ground);
            let [before, after] = [&skimming, &fixed].map(|m| foot_skating_per_leg(&clip, m));
            for ((leg, before), (_, after)) in before.iter().zip(&after) {
                eprintln!("{kind:?} leg {leg:?}: skate {before:.3} -> {after:.2e} heights/s");
                assert!(*before > 0.1 && *after < 0.01, "{kind:?} leg {leg:?}: {before} -> {after}");
            }
            // A lift that kinks where it meets the foot's path jerks the whole leg (quadruped and
            // hexapod: 2.6 and 2.5 times the clip's jitter before the lift was smoothed, 1.5 and 1.1).
            let jitter = |m: &Motion| evaluate(&clip, m).jitter;
            let lifted = jitter(&fixed) / jitter(&clip);
            eprintln!("{kind:?}: jitter {lifted:.2} times the clip's");
            assert!(lifted < 1.8, "{kind:?}: the lift jerks, {lifted:.2} times the clip's jitter");
        }
    }

    #[test]
    fn a_foot_labelled_down_while_it_swings_low_is_lifted() {
        use motif_metrics::foot_skating_per_leg;
        for kind in Creature::ALL {
            let (clip, feet, contacts, ground, skimming) = skimming(kind);
            // The generator labels the toe of one leg down in every frame, as it did the
            // quadruped's front digits: the leg is never free, so without a check of the label
            // its low swing glides.
            let leg = legs_of(&clip.skeleton, &feet).swap_remove(0);
            let toe = feet.iter().position(|&f| f == *leg.last().unwrap()).unwrap();
            let labels: Vec<bool> = contacts.iter().enumerate().map(|(i, &on)| on || i % feet.len() == toe).collect();
            let held = held_contacts(&skimming, &feet, &labels, &ground, FeatureOptions::default().contact_speed);
            let [trusted, checked] = [&labels, &held].map(|contacts| {
                let mut fixed = skimming.clone();
                fix_foot_skate(&mut fixed, &feet, contacts, &ground);
                foot_skating_per_leg(&clip, &fixed).swap_remove(0).1
            });
            eprintln!("{kind:?} leg {leg:?}, its toe labelled down throughout: skate {trusted:.2e} -> {checked:.2e} heights/s");
            assert!(checked < 0.25 * trusted, "{kind:?} leg {leg:?}: {trusted} -> {checked}");
        }
    }

    #[test]
    fn a_gap_shorter_than_a_step_is_held_and_a_step_is_not() {
        // One foot (a column of two): held, up 2 frames, held, up 6, held; the other never held.
        let on = [1, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 1];
        let mut held: Vec<bool> = on.iter().flat_map(|&on| [on == 1, false]).collect();
        close_short_gaps(&mut held, 2, 5);
        let first: Vec<u8> = held.iter().step_by(2).map(|&h| h as u8).collect();
        assert_eq!(first, [1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 1]);
        assert!(held.iter().skip(1).step_by(2).all(|&h| !h));
    }

    #[test]
    fn a_lift_that_starts_at_full_height_is_ramped_in_outside_the_plant() {
        // Planted for 10 frames, then free; the lift steps from 0 to 1 at frame 12.
        let lifts: Vec<f32> = (0..30).map(|t| if t >= 12 { 1.0 } else { 0.0 }).collect();
        let free: Vec<bool> = (0..30).map(|t| t >= 10).collect();
        let smooth = smoothed_lifts(&lifts, &free, 2);
        // The blur reaches 4 frames into the plant, the ramp none.
        assert!(smooth[..6].iter().all(|&l| l == 0.0), "the ramp reached into the plant: {smooth:?}");
        assert!(smooth.iter().zip(&lifts).all(|(s, l)| s >= l), "the lift fell below the frame's own");
        let steepest = smooth.windows(2).map(|w| w[1] - w[0]).fold(0.0, f32::max);
        assert!(steepest < 0.35, "the lift still steps by {steepest} in a frame: {smooth:?}");
    }

    #[test]
    fn a_clip_whose_feet_slide_on_purpose_is_never_lifted() {
        let Some(text) = motif_testdata::text("rokoko_jesse_dance.bvh") else { return };
        let dance = Motion::from_bvh(&motif_bvh::read(&text).unwrap());
        let feet = find_feet_in(&dance);
        let ground = Ground::of(&dance, &feet);
        assert!(ground.swing_peaks.iter().all(|&p| p == 0.0));
        // Nor are its labels second-guessed: the foot fix holds wherever the generator says.
        let labels = vec![true; dance.frames() * feet.len()];
        assert_eq!(held_contacts(&dance, &feet, &labels, &ground, FeatureOptions::default().contact_speed), labels);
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
