//! How good is a resized clip? GANimator's patch metrics (coverage, global and local diversity)
//! plus physical checks (foot skating, jitter, speed ratio, root drift), native and wasm.
//!
//! Patch metrics compare per-frame features (6D local rotation of every joint + foot contacts; no
//! root position) at GANimator's working rate (frames dropped until about 30 fps), so figures
//! compare with its paper. The physical metrics use world positions at the clip's own rate and
//! are divided by the skeleton height, so they read the same for centimetres or metres.

pub mod cost;
pub mod kinematic;
pub mod patch;
pub mod seams;

pub use patch::{PatchScores, patch_scores};
pub use seams::{ConstraintScores, SeamKind, SeamScore, score_constraints};

use glam::Vec3;
use motif_motion::Motion;
use motif_motion::contacts::{contact_labels, find_feet_in, floor_heights, legs_of};
use motif_motion::features::FeatureOptions;
use motif_motion::rotation::quat_to_6d;

pub use motif_motion::contacts::PLANT_TOLERANCE;
/// Root paths shorter than this (skeleton heights) count as this long in the drift ratio, so a
/// dance on the spot does not turn a few centimetres into a huge ratio.
pub const MIN_ROOT_EXTENT: f64 = 0.05;

/// Every metric of one result against its original.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Metrics {
    pub patch: PatchScores,
    /// Mean horizontal speed of planted feet, skeleton heights per second.
    pub foot_skating: f64,
    /// Mean jerk of all joints, skeleton heights per second³.
    pub jitter: f64,
    /// Mean joint speed of the result over the original's (1 = same speed).
    pub speed_ratio: f64,
    /// Horizontal extent of the root path against the space the clip allows: from its own extent
    /// to that extent stretched along its net travel to the result's duration (a longer walk may
    /// go further, a dance on the spot may not wander off), as the GAN's drift control holds it.
    /// 1 = within that space; below, over the clip's extent; above, over the stretched one.
    pub root_drift: f64,
}

/// How many columns a metrics table has.
pub const COLUMN_COUNT: usize = 9;

/// One column of a metrics table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Column {
    /// Identifier for CSV and code.
    pub name: &'static str,
    /// Header text.
    pub label: &'static str,
    /// What a good value looks like, for a tooltip or a legend.
    pub reading: &'static str,
}

impl Metrics {
    pub const COLUMNS: [Column; COLUMN_COUNT] = [
        Column {
            name: "coverage",
            label: "coverage",
            reading: "share of the original's 30-frame windows found in the result; higher is better",
        },
        Column {
            name: "global_diversity",
            label: "global div.",
            reading: "cost of explaining the result by copied ≥30-frame segments; 0 = a copy, higher = more new",
        },
        Column {
            name: "local_diversity",
            label: "local div.",
            reading: "cost of each 15-frame window's nearest original window; 0 = copied snippets",
        },
        Column {
            name: "order",
            label: "order kept",
            reading: "rank correlation of where each 15-frame window comes from in the original; 1 = its order stretched, ≈ 0 = reordered",
        },
        Column {
            name: "ends",
            label: "ends copied",
            reading: "share of the result's two ends that copy the original's first or last moment; 0 = new openings and endings",
        },
        Column {
            name: "foot_skating",
            label: "foot skate (h/s)",
            reading: "speed of planted feet in skeleton heights per second; lower is better",
        },
        Column { name: "jitter", label: "jitter (h/s³)", reading: "mean jerk; compare with the original's" },
        Column { name: "speed_ratio", label: "speed ratio", reading: "mean joint speed over the original's; 1 keeps the tempo" },
        Column {
            name: "root_drift",
            label: "root drift",
            reading: "extent of the root path against the original's, up to it stretched along its travel to the result's length; 1 stays in that space",
        },
    ];

    /// Values in [`Metrics::COLUMNS`] order; `None` where a clip is too short for a window.
    pub fn values(&self) -> [Option<f64>; COLUMN_COUNT] {
        [
            self.patch.coverage,
            self.patch.global_diversity,
            self.patch.local_diversity,
            self.patch.order,
            self.patch.ends,
            Some(self.foot_skating),
            Some(self.jitter),
            Some(self.speed_ratio),
            Some(self.root_drift),
        ]
    }

    /// The inverse of [`Metrics::values`] (for metrics that crossed a message as numbers); a
    /// kinematic value that is missing reads as NaN.
    pub fn from_values(v: [Option<f64>; COLUMN_COUNT]) -> Metrics {
        let number = |x: Option<f64>| x.unwrap_or(f64::NAN);
        Metrics {
            patch: PatchScores { coverage: v[0], global_diversity: v[1], local_diversity: v[2], order: v[3], ends: v[4] },
            foot_skating: number(v[5]),
            jitter: number(v[6]),
            speed_ratio: number(v[7]),
            root_drift: number(v[8]),
        }
    }

    /// Values as table text: coverage in percent, the rest with three significant-ish digits.
    pub fn formatted(&self) -> [String; COLUMN_COUNT] {
        let values = self.values();
        std::array::from_fn(|k| match values[k] {
            None => "–".to_string(),
            Some(v) if k == 0 => format!("{:.1}%", v * 100.0),
            Some(v) if v.abs() >= 100.0 => format!("{v:.0}"),
            Some(v) => format!("{v:.3}"),
        })
    }
}

/// Scores `result` against `original` (same skeleton).
pub fn evaluate(original: &Motion, result: &Motion) -> Metrics {
    let feet = find_feet_in(original);
    let height = original.skeleton.height() as f64;
    let (work_original, work_result) = (at_working_rate(original), at_working_rate(result));
    let (a, channels) = patch_features(&work_original, &feet);
    let (b, _) = patch_features(&work_result, &feet);
    let joints = original.skeleton.len();
    let (p, q) = (original.world_positions(), result.world_positions());
    let up = original.up_axis();
    let speed = kinematic::mean_joint_speed(&p, joints, original.frame_time);
    let duration = |m: &Motion| m.frames().saturating_sub(1) as f64 * m.frame_time;
    let further = (duration(result) / duration(original).max(f64::MIN_POSITIVE) - 1.0).max(0.0);
    let extent =
        |positions, further| kinematic::horizontal_extent(positions, joints, 0, up, further).max(MIN_ROOT_EXTENT * height);
    Metrics {
        patch: patch_scores(&a, &b, channels),
        foot_skating: planted_skate(original, &p, result, &q, &feet),
        jitter: kinematic::mean_jerk(&q, joints, result.frame_time) / height,
        speed_ratio: ratio_of_speeds(speed, kinematic::mean_joint_speed(&q, joints, result.frame_time)),
        root_drift: {
            let (used, own, continued) = (extent(&q, 0.0), extent(&p, 0.0), extent(&p, further));
            used / used.clamp(own, continued)
        },
    }
}

/// `result`'s mean joint speed over `original`'s (same skeleton): [`Metrics::speed_ratio`] alone.
pub fn speed_ratio(original: &Motion, result: &Motion) -> f64 {
    let joints = original.skeleton.len();
    let speed = |m: &Motion| kinematic::mean_joint_speed(&m.world_positions(), joints, m.frame_time);
    ratio_of_speeds(speed(original), speed(result))
}

/// 1 for an original that does not move: nothing to keep the tempo of.
fn ratio_of_speeds(original: f64, result: f64) -> f64 {
    if original > 0.0 { result / original } else { 1.0 }
}

/// Joints that move slower than this share of the original's mean joint speed are left out of
/// [`fastest_joint`]: a ratio over a joint that hardly moves says nothing.
const PACE_MIN_SHARE: f64 = 0.1;

/// The joint of `result` (same skeleton as `original`) that moves fastest against the same joint
/// of the original, and that ratio of mean world speeds. A model can keep the mean pace while its
/// legs run several times as fast as the clip's; this catches it.
pub fn fastest_joint(original: &Motion, result: &Motion) -> Option<(usize, f64)> {
    let joints = original.skeleton.len();
    let clip = kinematic::joint_speeds(&original.world_positions(), joints, original.frame_time);
    let sample = kinematic::joint_speeds(&result.world_positions(), joints, result.frame_time);
    let floor = PACE_MIN_SHARE * clip.iter().sum::<f64>() / joints.max(1) as f64;
    (0..joints).filter(|&j| clip[j] > floor && floor > 0.0).map(|j| (j, sample[j] / clip[j])).max_by(|a, b| a.1.total_cmp(&b.1))
}

/// One joint of a result against the same joint of its original.
#[derive(Clone, Debug, PartialEq)]
pub struct JointScores {
    pub joint: usize,
    /// Mean world speed over the original's.
    pub speed_ratio: f64,
    /// Mean jerk over the original's.
    pub jitter_ratio: f64,
    /// The result's largest jerk over the original's largest, and the frame it is at: a ratio
    /// far above the mean's is a spike (a joint that jumps in one frame).
    pub peak_ratio: f64,
    pub peak_frame: usize,
}

/// Every joint of `result` (same skeleton as `original`) against the original's: where the speed
/// and the jitter of [`evaluate`] come from.
pub fn per_joint(original: &Motion, result: &Motion) -> Vec<JointScores> {
    let joints = original.skeleton.len();
    let (p, q) = (original.world_positions(), result.world_positions());
    let speeds = |m: &Motion, x: &[Vec3]| kinematic::joint_speeds(x, joints, m.frame_time);
    let jerks = |m: &Motion, x: &[Vec3]| kinematic::joint_jerks(x, joints, m.frame_time);
    let (speed_a, speed_b, jerk_a, jerk_b) = (speeds(original, &p), speeds(result, &q), jerks(original, &p), jerks(result, &q));
    (0..joints)
        .map(|j| JointScores {
            joint: j,
            speed_ratio: speed_b[j] / speed_a[j],
            jitter_ratio: jerk_b[j].mean / jerk_a[j].mean,
            peak_ratio: jerk_b[j].peak / jerk_a[j].peak,
            peak_frame: jerk_b[j].peak_frame,
        })
        .collect()
}

/// Foot skating of `result` (same skeleton as `original`) on each leg of `original`: its
/// contacts grouped by leg ([`legs_of`]), and their skating in skeleton heights per second.
pub fn foot_skating_per_leg(original: &Motion, result: &Motion) -> Vec<(Vec<usize>, f64)> {
    let (p, q) = (original.world_positions(), result.world_positions());
    let legs = legs_of(&original.skeleton, &find_feet_in(original));
    legs.into_iter().map(|leg| (leg.clone(), planted_skate(original, &p, result, &q, &leg))).collect()
}

/// Mean speed of `result`'s `feet` (world positions `q`) where they stand on `original`'s floor
/// (positions `p`), in skeleton heights per second.
fn planted_skate(original: &Motion, p: &[Vec3], result: &Motion, q: &[Vec3], feet: &[usize]) -> f64 {
    let (joints, up, height) = (original.skeleton.len(), original.up_axis(), original.skeleton.height());
    let heights = floor_heights(p, joints, feet, up);
    let ground = kinematic::Ground { up, feet, heights: &heights, tolerance: PLANT_TOLERANCE * height };
    kinematic::foot_skating(q, joints, result.frame_time, &ground) / height as f64
}

/// How [`evaluate_shared`] matched two skeletons.
#[derive(Clone, Debug, PartialEq)]
pub struct SharedJoints {
    /// Joints scored, by name, in the original's order.
    pub used: Vec<String>,
    /// The original's joints the result lacks (a tool dropped them), and the result's extra ones.
    pub missing: Vec<String>,
    pub extra: Vec<String>,
    /// The factor the result's lengths were multiplied by to match the original's size.
    pub scale: f32,
}

/// Scores `result` against `original` on the joints they share by name, so the output of a tool
/// that drops or adds joints, or works at another scale, can be put beside Motif's
/// ([`on_shared_joints`]). Same skeleton: the same as [`evaluate`].
pub fn evaluate_shared(original: &Motion, result: &Motion) -> Result<(Metrics, SharedJoints), String> {
    let (a, b, shared) = on_shared_joints(original, result)?;
    Ok((evaluate(&a, &b), shared))
}

/// `original` and `result` both restricted to the joints they share by name (world poses kept),
/// the result scaled to the original's total bone length: two motions any metric can compare.
pub fn on_shared_joints(original: &Motion, result: &Motion) -> Result<(Motion, Motion, SharedJoints), String> {
    // Same names on another scale (GANimator's walk output) still needs the rescale below.
    let (ours, theirs) = (joint_names(original), joint_names(result));
    if original.skeleton == result.skeleton {
        return Ok((original.clone(), result.clone(), SharedJoints { used: ours, missing: vec![], extra: vec![], scale: 1.0 }));
    }
    let used: Vec<String> = ours.iter().filter(|n| theirs.contains(n)).cloned().collect();
    let missing = ours.iter().filter(|n| !used.contains(n)).cloned().collect();
    let extra = theirs.iter().filter(|n| !used.contains(n)).cloned().collect();
    if used.len() < 2 {
        return Err(format!("the two skeletons share {} joint name(s); at least 2 are needed", used.len()));
    }
    let keep: Vec<&str> = used.iter().map(String::as_str).collect();
    let a = original.restricted_to(&keep).map_err(|e| format!("original: {e}"))?;
    let b = result.restricted_to(&keep).map_err(|e| format!("result: {e}"))?;
    let size = b.bone_length_sum();
    let scale = if size > 0.0 { a.bone_length_sum() / size } else { 1.0 };
    let b = b.scaled(scale);
    Ok((a, b, SharedJoints { used, missing, extra, scale }))
}

/// Inter-sample diversity (after SinMDM): the mean, over ordered pairs of samples from one model,
/// of one sample's global diversity against the other, in GANimator's units. 0 when every sample
/// copies the others (a model that always emits the same motion, new or not); `None` for fewer
/// than two samples, samples on different skeletons, or samples too short for the segment length.
pub fn inter_sample_diversity(samples: &[Motion]) -> Option<f64> {
    let first = samples.first()?;
    if samples.iter().any(|s| joint_names(s) != joint_names(first)) {
        return None;
    }
    let feet = find_feet_in(first);
    let features: Vec<(Vec<f32>, usize)> = samples.iter().map(|s| patch_features(&at_working_rate(s), &feet)).collect();
    let mut scores = vec![];
    for (i, (a, channels)) in features.iter().enumerate() {
        for (j, (b, _)) in features.iter().enumerate() {
            if i != j {
                scores.push(patch_scores(a, b, *channels).global_diversity?);
            }
        }
    }
    (!scores.is_empty()).then(|| scores.iter().sum::<f64>() / scores.len() as f64)
}

/// The stretches of `original`, in seconds from its first frame, that none of `results` shows:
/// each runs from the start of a coverage window that every result misses to the end of the last
/// such window in a row. Empty when every window shows up somewhere; `None` for no results,
/// results on another skeleton, or clips too short for the window. Coverage says how much is
/// missing; this says which moves.
pub fn uncovered(original: &Motion, results: &[Motion]) -> Option<Vec<(f64, f64)>> {
    if results.is_empty() || results.iter().any(|r| joint_names(r) != joint_names(original)) {
        return None;
    }
    let feet = find_feet_in(original);
    let work = at_working_rate(original);
    let (a, channels) = patch_features(&work, &feet);
    let mut missed: Vec<bool> = vec![];
    for result in results {
        let (b, _) = patch_features(&at_working_rate(result), &feet);
        let covered = patch::covered_windows(&a, &b, channels)?;
        missed.resize(covered.len(), true);
        missed.iter_mut().zip(&covered).for_each(|(m, c)| *m &= !c);
    }
    let last_frame = |start: usize| (start + patch::COVERAGE_WINDOW - 1) as f64 * work.frame_time;
    let mut spans: Vec<(f64, f64)> = vec![];
    for (start, _) in missed.iter().enumerate().filter(|(_, m)| **m) {
        match spans.last_mut() {
            Some(span) if start > 0 && missed[start - 1] => span.1 = last_frame(start),
            _ => spans.push((start as f64 * work.frame_time, last_frame(start))),
        }
    }
    Some(spans)
}

/// [`uncovered`]'s stretches as text: `1.07–2.27 s, 8.00–9.13 s`.
pub fn spans_text(spans: &[(f64, f64)]) -> String {
    spans.iter().map(|(a, b)| format!("{a:.2}–{b:.2} s")).collect::<Vec<_>>().join(", ")
}

/// GANimator's frame dropping: halve the rate while the result stays at or above about 30 fps
/// (120 → 30, 100 → 50, 60 → 30, 30 stays).
pub fn ganimator_stride(fps: f64) -> usize {
    let mut stride = 1;
    while fps / (2 * stride) as f64 >= 27.0 {
        stride *= 2;
    }
    stride
}

fn joint_names(motion: &Motion) -> Vec<String> {
    motion.skeleton.joints.iter().map(|j| j.name.clone()).collect()
}

fn at_working_rate(motion: &Motion) -> Motion {
    let stride = ganimator_stride(motion.fps());
    if stride == 1 || motion.frames() == 0 { motion.clone() } else { motion.resample_fps(motion.fps() / stride as f64) }
}

/// Per frame: the 6D local rotation of every joint, then one 0/1 contact label per foot (the
/// same labels as the engines' features).
fn patch_features(motion: &Motion, feet: &[usize]) -> (Vec<f32>, usize) {
    let channels = motion.skeleton.len() * 6 + feet.len();
    let contacts = contact_labels(motion, feet, FeatureOptions::default().contact_speed);
    let mut out = Vec::with_capacity(motion.frames() * channels);
    for frame in 0..motion.frames() {
        out.extend(motion.frame_rotations(frame).iter().flat_map(|&q| quat_to_6d(q)));
        out.extend(contacts[frame * feet.len()..(frame + 1) * feet.len()].iter().map(|&c| c as u8 as f32));
    }
    (out, channels)
}

#[cfg(test)]
mod tests;
