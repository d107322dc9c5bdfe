//! Locked segments and seamless loops, shared by every engine.
//!
//! A [`Lock`] names frames of the original that a result must contain verbatim; [`place`] puts
//! each in the result (by default at the proportionally matching time). Engines condition their
//! synthesis on the placed frames ([`Pin`]), then [`apply`] copies the locked frames exactly and
//! offsets the generated frames next to them so they flow into and out of each lock without a pop.
//! [`close_loop`] does the same across the seam from the last frame back to the first.

use crate::Motion;
use crate::rotation::angle_between;
use glam::{Quat, Vec3};
use std::fmt;
use std::ops::Range;

/// A range of the original (`frames`, end exclusive) to keep verbatim, optionally starting at
/// frame `at` of the result.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Lock {
    pub frames: Range<usize>,
    pub at: Option<usize>,
}

impl Lock {
    /// The clip's first and last `frames` frames, each left at the result's matching end. A move
    /// the clip shows only at an end (a stop, a held closing pose) has nothing before or after it
    /// in the clip, so free generation never places it (`cargo bench --bench quality -- ends=1`).
    pub fn ends(clip_frames: usize, frames: usize) -> Result<[Lock; 2], String> {
        if frames == 0 || 2 * frames > clip_frames {
            return Err(format!("{frames} frames at each end: at least 1 and at most half the clip's {clip_frames} frames"));
        }
        let lock = |frames| Lock { frames, at: None };
        Ok([lock(0..frames), lock(clip_frames - frames..clip_frames)])
    }
}

impl fmt::Display for Lock {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{}:{}", self.frames.start, self.frames.end)?;
        match self.at {
            Some(at) => write!(f, "@{at}"),
            None => Ok(()),
        }
    }
}

/// How a loop's root travel repeats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Loop {
    /// The clip tiles: each repetition starts where the last ended, offset in the horizontal plane.
    Tile,
    /// The net horizontal travel is removed: the clip plays on the spot.
    InPlace,
}

/// What a result must honour beyond its length.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Constraints {
    pub locks: Vec<Lock>,
    pub looping: Option<Loop>,
}

impl Constraints {
    pub fn is_empty(&self) -> bool {
        self.locks.is_empty() && self.looping.is_none()
    }

    /// The locks placed in a result of `result` frames made from `original` frames, checked
    /// against each other and against the loop (which needs a free frame at one of the ends).
    pub fn place(&self, original: usize, result: usize) -> Result<Vec<Placement>, String> {
        let placements = place(&self.locks, original, result)?;
        if self.looping.is_some() {
            let locked = |frame: usize| placements.iter().any(|p| p.result().contains(&frame));
            if locked(0) && locked(result - 1) {
                return Err("a loop needs unlocked frames at the result's start or end to close over".into());
            }
        }
        Ok(placements)
    }
}

/// A lock placed in a result: frames `source` of the original are frames `at..at + len` of it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Placement {
    pub source: Range<usize>,
    pub at: usize,
}

impl Placement {
    pub fn len(&self) -> usize {
        self.source.len()
    }

    pub fn is_empty(&self) -> bool {
        self.source.is_empty()
    }

    /// The frames of the result it fills.
    pub fn result(&self) -> Range<usize> {
        self.at..self.at + self.len()
    }

    /// The same placement at another frame rate (an engine's working rate), as a [`Pin`]:
    /// `scale` is the input's frame time over the working one.
    pub fn pin(&self, scale: f64) -> Pin {
        Pin { source: self.source.start as f64 * scale, at: self.at as f64 * scale, span: (self.len() - 1) as f64 * scale }
    }
}

/// A placement in fractional frames of an engine's working rate: original time `source..source +
/// span` shows at result time `at..at + span`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pin {
    pub source: f64,
    pub at: f64,
    pub span: f64,
}

impl Pin {
    /// Moves the pin `frames` later in the result (an engine's margin before the output).
    pub fn shifted(self, frames: f64) -> Pin {
        Pin { at: self.at + frames, ..self }
    }
}

/// For a level of `level` frames standing for `finest` result frames (both ends kept, as a linear
/// resampling maps them): each level frame that some pin covers, with the original's (finest,
/// fractional) frame it must show.
pub fn pinned_frames(pins: &[Pin], finest: usize, level: usize) -> Vec<(usize, f64)> {
    pulled_frames(pins, finest, level, 0.0, usize::MAX).into_iter().map(|(j, source, _)| (j, source)).collect()
}

/// [`pinned_frames`] with a halo: the level frames within `halo` finest frames of a pin too, where
/// the original (of `source_frames` frames) has a frame to show there (the one as far from the
/// locked range), each with the weight that frame takes: 1 on the pin, easing to 0 `halo` away.
pub fn pulled_frames(pins: &[Pin], finest: usize, level: usize, halo: f64, source_frames: usize) -> Vec<(usize, f64, f32)> {
    let step = if level > 1 { (finest.max(1) - 1) as f64 / (level - 1) as f64 } else { 0.0 };
    let last = source_frames.saturating_sub(1) as f64;
    (0..level)
        .filter_map(|j| {
            let t = j as f64 * step;
            let pulls = pins.iter().filter_map(|p| {
                let distance = (p.at - t).max(t - (p.at + p.span));
                let weight = if distance <= 1e-6 { 1.0 } else { 1.0 - smoothstep((distance / halo) as f32) };
                // On the pin the level frame never shows a frame before the range's first.
                let source = p.source + if distance <= 1e-6 { (t - p.at).max(0.0) } else { t - p.at };
                (weight > 0.0 && (-1e-6..=last + 1e-6).contains(&source)).then_some((j, source.clamp(0.0, last), weight))
            });
            pulls.max_by(|a, b| a.2.total_cmp(&b.2))
        })
        .collect()
}

/// Places `locks` (frames of an `original`-frame clip) in a result of `result` frames, sorted by
/// where they land. A lock without `at` lands at the proportionally matching time (a lock at the
/// clip's start or end stays at the result's). Empty, out-of-range, too long and overlapping
/// locks are refused, each with a one-line reason.
pub fn place(locks: &[Lock], original: usize, result: usize) -> Result<Vec<Placement>, String> {
    let mut placements = Vec::with_capacity(locks.len());
    for lock in locks {
        let Range { start, end } = lock.frames;
        if end <= start {
            return Err(format!("lock {lock} is empty (its end must come after its start)"));
        }
        if end > original {
            return Err(format!("lock {lock} ends past the clip's {original} frames"));
        }
        let len = end - start;
        if len > result {
            return Err(format!("lock {lock} ({len} frames) is longer than the {result}-frame result"));
        }
        let at = match lock.at {
            Some(at) if at + len > result => return Err(format!("lock {lock} ends past the {result}-frame result")),
            Some(at) => at,
            None if original == len => 0,
            None => (start as f64 * (result - len) as f64 / (original - len) as f64).round() as usize,
        };
        placements.push((lock, Placement { source: lock.frames.clone(), at }));
    }
    placements.sort_by_key(|(_, p)| p.at);
    for pair in placements.windows(2) {
        let ((a, pa), (b, pb)) = (&pair[0], &pair[1]);
        if pb.at < pa.result().end {
            return Err(format!(
                "locks {a} and {b} overlap in the result (frames {}–{}); place them apart with @AT",
                pb.at,
                pa.result().end.min(pb.result().end) - 1
            ));
        }
    }
    Ok(placements.into_iter().map(|(_, p)| p).collect())
}

/// The largest rotation change of any joint from frame `t - 1` to frame `t` (radians).
pub fn frame_change(motion: &Motion, t: usize) -> f32 {
    let (a, b) = (motion.frame_rotations(t - 1), motion.frame_rotations(t));
    a.iter().zip(b).map(|(&p, &q)| angle_between(p, q)).fold(0.0, f32::max)
}

/// Per joint, the largest frame-to-frame rotation change over the clip (radians), and the same
/// for the root's height: how fast a blend may move each without standing out.
struct Limits {
    joints: Vec<f32>,
    height: f32,
}

impl Limits {
    fn of(motion: &Motion) -> Limits {
        let n = motion.skeleton.len();
        let up = motion.up_axis();
        let mut joints = vec![0.0f32; n];
        let mut height = 0.0f32;
        for t in 1..motion.frames() {
            for (j, limit) in joints.iter_mut().enumerate() {
                *limit = limit.max(angle_between(motion.rotations[(t - 1) * n + j], motion.rotations[t * n + j]));
            }
            height = height.max((motion.translations[t * n][up] - motion.translations[(t - 1) * n][up]).abs());
        }
        // A joint that hardly moves in the original must not make every blend endless.
        let floor = 0.05 * joints.iter().fold(0.0f32, |a, &b| a.max(b)).max(1e-3);
        joints.iter_mut().for_each(|l| *l = l.max(floor));
        Limits { joints, height: height.max(1e-4 * motion.skeleton.height()) }
    }

    /// Frames over which `offset` fades out with a smoothstep so that no frame gains more than a
    /// third of the original's largest change (a smoothstep over `k` frames moves at most 1.5/k
    /// per frame), at least `MIN_BLEND`, at most `available`.
    fn blend_frames(&self, offset: &Offset, available: usize) -> usize {
        let ratio = offset.rotations.iter().zip(&self.joints).map(|(q, l)| angle_between(*q, Quat::IDENTITY) / l);
        let worst = ratio.fold(offset.translations[0].length() / self.height, f32::max);
        ((4.5 * worst).ceil() as usize).max(MIN_BLEND).min(available)
    }
}

/// The fewest frames a seam's offset fades over.
const MIN_BLEND: usize = 4;

/// What takes one pose onto another: a left-multiplied rotation and an added translation per joint.
struct Offset {
    rotations: Vec<Quat>,
    translations: Vec<Vec3>,
}

impl Offset {
    /// `target ∘ pose⁻¹`, each a frame's rotations and translations.
    fn onto(pose: (&[Quat], &[Vec3]), target: (&[Quat], &[Vec3])) -> Offset {
        Offset {
            rotations: target.0.iter().zip(pose.0).map(|(&want, &have)| (want * have.inverse()).normalize()).collect(),
            translations: target.1.iter().zip(pose.1).map(|(&want, &have)| want - have).collect(),
        }
    }

    /// From frame `t` of `motion` onto `target`.
    fn between(motion: &Motion, t: usize, target: (&[Quat], &[Vec3])) -> Offset {
        Offset::onto((motion.frame_rotations(t), motion.frame_translations(t)), target)
    }

    /// Adds the offset at weight `w` to frame `t` (`w = 1`: fully).
    fn add(&self, motion: &mut Motion, t: usize, w: f32) {
        let n = motion.skeleton.len();
        for j in 0..n {
            let q = &mut motion.rotations[t * n + j];
            *q = (Quat::IDENTITY.slerp(self.rotations[j], w) * *q).normalize();
            motion.translations[t * n + j] += self.translations[j] * w;
        }
    }

    /// Half of it (both sides of a seam take half each), or its inverse.
    fn scaled(&self, s: f32) -> Offset {
        Offset {
            rotations: self.rotations.iter().map(|&q| slerp_beyond(q, s)).collect(),
            translations: self.translations.iter().map(|&v| v * s).collect(),
        }
    }

    /// Fades the offset out over `frames` frames from `seam` along `frames_from_seam` (the seam
    /// frame takes all of it).
    fn fade(&self, motion: &mut Motion, frames_from_seam: impl Iterator<Item = usize>, blend: usize) {
        for (i, t) in frames_from_seam.enumerate().take(blend) {
            self.add(motion, t, 1.0 - smoothstep(i as f32 / blend as f32));
        }
    }
}

/// `q` raised to the power `s` (s may be negative: the inverse direction).
fn slerp_beyond(q: Quat, s: f32) -> Quat {
    let q = if s < 0.0 { q.inverse() } else { q };
    Quat::IDENTITY.slerp(q, s.abs())
}

/// 0 below 0, 1 above 1, a smooth S between.
pub fn smoothstep(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Copies each placed lock of `original` into `result` verbatim (every joint's rotation and
/// translation; the root's height too, its floor position offset to continue the result's path)
/// and fades into the frames around it the difference between them and the original's own frames
/// next to the lock, so each seam steps as the original steps there. After a lock the rest of the
/// result moves with the lock's end on the floor, so the path does not jump.
pub fn apply(result: &mut Motion, original: &Motion, placements: &[Placement]) {
    let n = result.skeleton.len();
    let up = original.up_axis();
    let limits = Limits::of(original);
    let frames = result.frames();
    let floor_of = |mut v: Vec3| {
        v[up] = 0.0;
        v
    };
    // The root's floor path eases into and out of each lock over half a second.
    let floor_span = ((0.5 / original.frame_time).round() as usize).max(MIN_BLEND);
    for (k, p) in placements.iter().enumerate() {
        let free_before = p.at - placements[..k].last().map_or(0, |q| q.result().end);
        let free_after = placements.get(k + 1).map_or(frames, |q| q.at) - p.result().end;
        ease_floor(result, original, Side::Into { at: p.at, start: p.source.start }, floor_span.min(free_before), up);
        let (before, after) = (neighbour(original, p.source.start, false), neighbour(original, p.source.end - 1, true));
        // The lock's path starts one original step after where the result stands before it.
        let root_shift = match p.at {
            0 => floor_of(result.translations[0] - original.translations[p.source.start * n]),
            at => floor_of(result.translations[(at - 1) * n] - before.1[0]),
        };
        let shifted = |(rotations, mut translations): Pose| {
            translations[0] += root_shift;
            (rotations, translations)
        };
        let (before, after) = (shifted(before), shifted(after));
        let into = (p.at > 0).then(|| Offset::between(result, p.at - 1, (&before.0, &before.1)));
        let out_of = (p.result().end < frames).then(|| Offset::between(result, p.result().end, (&after.0, &after.1)));
        for (s, t) in p.source.clone().zip(p.result()) {
            let (rotations, translations) =
                shifted((original.frame_rotations(s).to_vec(), original.frame_translations(s).to_vec()));
            result.rotations[t * n..(t + 1) * n].copy_from_slice(&rotations);
            result.translations[t * n..(t + 1) * n].copy_from_slice(&translations);
        }
        if let Some(into) = into {
            let blend = limits.blend_frames(&into, free_before);
            into.fade(result, (0..p.at).rev(), blend);
        }
        if let Some(mut out_of) = out_of {
            // The floor path continues from the lock's end; the rest of the difference fades.
            ease_floor(result, original, Side::OutOf { end: p.result().end, last: p.source.end - 1 }, floor_span, up);
            out_of.translations[0] = out_of.translations[0] - floor_of(out_of.translations[0]);
            let blend = limits.blend_frames(&out_of, free_after);
            out_of.fade(result, p.result().end..frames, blend);
        }
    }
}

/// Which side of a lock [`ease_floor`] works on: the frames before result frame `at` (showing
/// original frame `start`), or those from result frame `end` on (after original frame `last`).
enum Side {
    Into { at: usize, start: usize },
    OutOf { end: usize, last: usize },
}

/// Re-integrates the root's floor path next to a lock with each step blended toward the
/// original's step at the same distance from the lock (all of it next to the lock, none `span`
/// frames away): the path meets the lock at the original's speed. Into a lock the frame `span`
/// before it stays put; out of one the path starts from the lock's last frame, and the frames
/// past the span keep their own steps.
fn ease_floor(result: &mut Motion, original: &Motion, side: Side, span: usize, up: usize) {
    let n = result.skeleton.len();
    let last = original.frames() - 1;
    let floor = |v: Vec3| {
        let mut v = v;
        v[up] = 0.0;
        v
    };
    // The original's floor step into frame `s` (its first or last step beyond its ends).
    let original_step = |s: isize| {
        let s = s.clamp(1, last.max(1) as isize) as usize;
        floor(original.translations[s.min(last) * n] - original.translations[(s - 1).min(last) * n])
    };
    let weight = |distance: usize| if span == 0 { 0.0 } else { 1.0 - smoothstep(distance as f32 / span as f32) };
    let (frames, steps): (Vec<usize>, Vec<Vec3>) = match side {
        Side::Into { at, start } if span > 1 => (at - span + 1..at)
            .map(|t| {
                let distance = at - t;
                let own = floor(result.translations[t * n] - result.translations[(t - 1) * n]);
                (t, own.lerp(original_step(start as isize - distance as isize), weight(distance)))
            })
            .unzip(),
        Side::OutOf { end, last: source } => (end..result.frames())
            .map(|t| {
                let distance = t + 1 - end;
                let own = floor(result.translations[t * n] - result.translations[(t - 1) * n]);
                (t, own.lerp(original_step((source + distance) as isize), weight(distance)))
            })
            .unzip(),
        Side::Into { .. } => return,
    };
    for (t, step) in frames.into_iter().zip(steps) {
        let height = result.translations[t * n][up];
        result.translations[t * n] = result.translations[(t - 1) * n] + step;
        result.translations[t * n][up] = height;
    }
}

/// A frame's rotations and translations, one per joint.
type Pose = (Vec<Quat>, Vec<Vec3>);

/// The original's pose next to frame `s` (after it when `forward`): its own frame where the clip
/// has one, else one step beyond its end.
fn neighbour(motion: &Motion, s: usize, forward: bool) -> Pose {
    let last = motion.frames() - 1;
    let pose = |t: usize| (motion.frame_rotations(t).to_vec(), motion.frame_translations(t).to_vec());
    match (forward, s) {
        (true, s) if s < last => pose(s + 1),
        (false, s) if s > 0 => pose(s - 1),
        _ if last == 0 => pose(s),
        (true, s) => beyond(motion, s, s - 1),
        (false, s) => beyond(motion, s, s + 1),
    }
}

/// The pose one frame past `from`, away from its neighbour `toward`, each joint carrying on at
/// the step between them.
fn beyond(motion: &Motion, from: usize, toward: usize) -> Pose {
    let (r1, r0) = (motion.frame_rotations(from), motion.frame_rotations(toward));
    let (p1, p0) = (motion.frame_translations(from), motion.frame_translations(toward));
    (
        r1.iter().zip(r0).map(|(&a, &b)| (a * (b.inverse() * a)).normalize()).collect(),
        p1.iter().zip(p0).map(|(&a, &b)| 2.0 * a - b).collect(),
    )
}

/// Makes the result's last frame flow into its first: the difference between the first frame and
/// what would follow the last (each joint carrying on at its last step) is faded into both ends
/// (all into one end when the other is locked). Frames in `locked` are left as they are. With
/// [`Loop::InPlace`] the net horizontal travel is taken out of the unlocked steps as well.
pub fn close_loop(result: &mut Motion, original: &Motion, mode: Loop, locked: &[Range<usize>]) {
    let frames = result.frames();
    if frames < 3 {
        return;
    }
    let up = original.up_axis();
    let is_locked = |t: usize| locked.iter().any(|r| r.contains(&t));
    if mode == Loop::InPlace {
        remove_travel(result, up, &is_locked);
    }
    // What would follow the last frame, taken onto the first: the offset is measured there.
    let next = beyond(result, result.frames() - 1, result.frames() - 2);
    let mut offset = Offset::onto((&next.0, &next.1), (result.frame_rotations(0), result.frame_translations(0)));
    // The floor position tiles (or was made to by `remove_travel`): only its height is matched.
    for axis in (0..3).filter(|&a| a != up) {
        offset.translations[0][axis] = 0.0;
    }
    let limits = Limits::of(original);
    let free_start = (0..frames).take_while(|&t| !is_locked(t)).count();
    let free_end = (0..frames).rev().take_while(|&t| !is_locked(t)).count();
    let (start_share, end_share) = match (free_start, free_end) {
        (0, _) => (0.0, 1.0),
        (_, 0) => (1.0, 0.0),
        _ => (0.5, 0.5),
    };
    // With no lock both fades share the one free run.
    let (start_room, end_room) = if free_start == frames { (frames / 2, frames - frames / 2) } else { (free_start, free_end) };
    if end_share > 0.0 {
        let end = offset.scaled(end_share);
        let blend = limits.blend_frames(&end, end_room);
        end.fade(result, (0..frames).rev(), blend);
    }
    if start_share > 0.0 {
        let start = offset.scaled(-start_share);
        let blend = limits.blend_frames(&start, start_room);
        start.fade(result, 0..frames, blend);
    }
}

/// Takes the net horizontal travel (from the first frame to the one after the last) out of the
/// steps between unlocked frames, evenly, so the clip ends where it started and locks stay rigid.
fn remove_travel(motion: &mut Motion, up: usize, is_locked: &dyn Fn(usize) -> bool) {
    let (frames, n) = (motion.frames(), motion.skeleton.len());
    let after = 2.0 * motion.translations[(frames - 1) * n] - motion.translations[(frames - 2) * n];
    let mut travel = after - motion.translations[0];
    travel[up] = 0.0;
    // Step t goes from frame t to t + 1; the last one is the seam back to frame 0.
    let free_step = |t: usize| !(is_locked(t) && is_locked((t + 1) % frames));
    let steps = (0..frames).filter(|&t| free_step(t)).count();
    if steps == 0 {
        return;
    }
    let mut taken = 0;
    for t in 1..frames {
        taken += usize::from(free_step(t - 1));
        motion.translations[t * n] -= travel * (taken as f32 / steps as f32);
    }
}

#[cfg(test)]
mod tests;
