//! How well a result keeps its locks and loop: the locked frames' distance from the original,
//! each seam's frame change and jerk against the original's distribution of the same, and the
//! local diversity of the frames outside the locks.

use super::patch::local_diversity_where;
use super::{at_working_rate, ganimator_stride, patch_features};
use motif_motion::Motion;
use motif_motion::contacts::find_feet_in;
use motif_motion::locks::{Placement, frame_change};
use motif_motion::rotation::angle_between;

/// Which kind of seam a score is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeamKind {
    IntoLock,
    OutOfLock,
    /// From the last frame back to the first.
    Loop,
}

impl SeamKind {
    pub fn name(self) -> &'static str {
        match self {
            SeamKind::IntoLock => "into lock",
            SeamKind::OutOfLock => "out of lock",
            SeamKind::Loop => "loop",
        }
    }
}

/// One seam: the step into result frame `frame` (for the loop, from the last frame into frame 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeamScore {
    pub kind: SeamKind,
    pub frame: usize,
    /// The largest joint rotation change across the seam, radians.
    pub change: f64,
    /// Percent of the original's frame steps with a smaller largest change (100: none as large).
    pub change_percentile: f64,
    /// The largest joint jerk across the seam (positions relative to the root's floor position),
    /// skeleton heights per second³.
    pub jerk: f64,
    pub jerk_percentile: f64,
}

/// Everything [`score_constraints`] measures.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstraintScores {
    pub seams: Vec<SeamScore>,
    /// The original's largest frame change (radians): a seam above it is a pop.
    pub original_largest_change: f64,
    /// The largest rotation difference between a locked frame and its original (radians).
    pub locked_error: f64,
    /// Local diversity of the result's windows clear of every lock (GANimator's units).
    pub diversity_outside: Option<f64>,
}

impl ConstraintScores {
    /// The seams whose change is larger than any step of the original: visible pops.
    pub fn pops(&self) -> Vec<&SeamScore> {
        self.seams.iter().filter(|s| s.change > self.original_largest_change).collect()
    }
}

/// Scores `result` for its `placements` of `original`'s locks and, with `looping`, its loop seam.
pub fn score_constraints(original: &Motion, result: &Motion, placements: &[Placement], looping: bool) -> ConstraintScores {
    let n = original.skeleton.len();
    let frames = result.frames();
    let height = original.skeleton.height() as f64;
    let up = original.up_axis();
    let jerks = |m: &Motion| relative_jerks(m, up, height);
    let (original_changes, original_jerks) = (changes(original), jerks(original));
    let result_jerks = jerks(result);
    let score = |kind, frame: usize, change: f64, jerk: f64| SeamScore {
        kind,
        frame,
        change,
        change_percentile: percentile(&original_changes, change),
        jerk,
        jerk_percentile: percentile(&original_jerks, jerk),
    };
    // Jerk at the step into frame t spans frames t - 2 ..= t + 1.
    let jerk_at = |t: usize| result_jerks.get(t.wrapping_sub(2)).copied().unwrap_or(0.0);
    let mut seams = vec![];
    for p in placements {
        if p.at > 0 {
            seams.push(score(SeamKind::IntoLock, p.at, frame_change(result, p.at) as f64, jerk_at(p.at)));
        }
        let end = p.result().end;
        if end < frames {
            seams.push(score(SeamKind::OutOfLock, end, frame_change(result, end) as f64, jerk_at(end)));
        }
    }
    if looping && frames >= 4 {
        // The last two frames then the first two: the seam is the middle step.
        let mut wrap = result.slice(frames - 2..frames);
        wrap.rotations.extend_from_slice(&result.rotations[..2 * n]);
        wrap.translations.extend_from_slice(&result.translations[..2 * n]);
        let jerk = jerks(&wrap).first().copied().unwrap_or(0.0);
        seams.push(score(SeamKind::Loop, 0, frame_change(&wrap, 2) as f64, jerk));
    }
    let locked_error = placements
        .iter()
        .flat_map(|p| p.source.clone().zip(p.result()))
        .flat_map(|(s, t)| (0..n).map(move |j| (s * n + j, t * n + j)))
        .map(|(a, b)| angle_between(original.rotations[a], result.rotations[b]) as f64)
        .fold(0.0, f64::max);
    ConstraintScores {
        seams,
        original_largest_change: original_changes.iter().copied().fold(0.0, f64::max),
        locked_error,
        diversity_outside: diversity_outside(original, result, placements),
    }
}

/// The largest joint change of every frame step.
fn changes(motion: &Motion) -> Vec<f64> {
    (1..motion.frames()).map(|t| frame_change(motion, t) as f64).collect()
}

/// For each run of four frames `t .. t + 4`, the largest joint jerk, with positions taken relative
/// to the root's floor position (so a loop's horizontal offset or a lock's does not count).
fn relative_jerks(motion: &Motion, up: usize, height: f64) -> Vec<f64> {
    let n = motion.skeleton.len();
    let mut positions = motion.world_positions();
    for frame in positions.chunks_mut(n) {
        let mut floor = frame[0];
        floor[up] = 0.0;
        frame.iter_mut().for_each(|p| *p -= floor);
    }
    let at = |t: usize, j: usize| positions[t * n + j];
    let scale = 1.0 / (height * motion.frame_time.powi(3));
    (3..motion.frames())
        .map(|t| {
            let jerk = |j| (at(t, j) - 3.0 * at(t - 1, j) + 3.0 * at(t - 2, j) - at(t - 3, j)).length();
            (0..n).map(jerk).fold(0.0f32, f32::max) as f64 * scale
        })
        .collect()
}

fn percentile(values: &[f64], v: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    100.0 * values.iter().filter(|&&x| x < v).count() as f64 / values.len() as f64
}

/// Local diversity over the result's windows (at the working rate) that hold no locked frame.
fn diversity_outside(original: &Motion, result: &Motion, placements: &[Placement]) -> Option<f64> {
    let feet = find_feet_in(original);
    let (a, channels) = patch_features(&at_working_rate(original), &feet);
    let (b, _) = patch_features(&at_working_rate(result), &feet);
    let stride = ganimator_stride(result.fps());
    // Working frame w shows result frame w · stride.
    let locked = |w: usize| placements.iter().any(|p| p.result().contains(&(w * stride)));
    local_diversity_where(&a, &b, channels, |w| !locked(w))
}
