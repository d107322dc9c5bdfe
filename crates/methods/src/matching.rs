//! Generative motion matching after GenMM (Li et al. 2023): no training, only nearest patches.
//!
//! A pyramid of the example from coarse to fine; synthesis starts from the coarsest example
//! stretched to the target length plus noise, and at every level repeats: cut the synthesis into
//! all overlapping patches, replace each by its nearest example patch under a distance normalised
//! by how well that example patch is already used (completeness), and average the overlaps.

use super::pca::Basis;
use motif_metrics::cost::{squared_distances, window_sums};
use motif_metrics::ganimator_stride;
use motif_motion::Motion;
use motif_motion::features::{FeatureOptions, Features};
use motif_motion::locks::{self, Constraints, Pin, pinned_frames};
use motif_motion::rng::Rng;

/// GenMM's defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct MatchOptions {
    /// Frames per patch.
    pub patch: usize,
    /// Completeness weight α: small values push every example patch to be used.
    pub alpha: f32,
    /// Match-and-blend steps per level.
    pub steps: usize,
    /// Length ratio between consecutive levels.
    pub pyramid_factor: f64,
    /// Coarsest level length, in patches.
    pub coarse_patches: f64,
    /// Initial noise, in units of each channel's standard deviation.
    pub noise: f32,
    /// Frames are compared by their coordinates on this many principal directions (all channels
    /// when there are fewer): nearly the same nearest patches at a fraction of the cost.
    pub dims: usize,
}

impl Default for MatchOptions {
    fn default() -> Self {
        MatchOptions { patch: 11, alpha: 0.01, steps: 3, pyramid_factor: 0.75, coarse_patches: 5.0, noise: 1.0, dims: 32 }
    }
}

/// Motion matching on the clip's features at GANimator's working rate (about 30 fps, where an
/// 11-frame patch spans a third of a second), brought back to the input's frame rate.
pub fn motion_matching(motion: &Motion, frames: usize, seed: u64) -> Motion {
    matched(motion, frames, seed, &[])
}

/// [`motion_matching`] that keeps `constraints`: the locked ranges are fixed patches of the
/// synthesis at every level (GenMM-style: the patches around them match what fits next to them),
/// then copied in verbatim with their seams faded; with a loop the last frame flows into the first.
pub fn motion_matching_constrained(
    motion: &Motion,
    frames: usize,
    seed: u64,
    constraints: &Constraints,
) -> Result<Motion, String> {
    let placements = constraints.place(motion.frames(), frames)?;
    let scale = 1.0 / ganimator_stride(motion.fps()) as f64;
    let pins: Vec<Pin> = placements.iter().map(|p| p.pin(scale)).collect();
    let mut out = matched(motion, frames, seed, &pins);
    locks::apply(&mut out, motion, &placements);
    if let Some(mode) = constraints.looping {
        let locked: Vec<_> = placements.iter().map(|p| p.result()).collect();
        locks::close_loop(&mut out, motion, mode, &locked);
    }
    Ok(out)
}

/// Motion matching with `pins` in working frames of the output.
fn matched(motion: &Motion, frames: usize, seed: u64, pins: &[Pin]) -> Motion {
    let stride = ganimator_stride(motion.fps());
    let work = if stride > 1 { motion.resample_fps(motion.fps() / stride as f64) } else { motion.clone() };
    let features = Features::encode(&work, &FeatureOptions::default()).expect("default options name no joint");
    let channels = features.layout.channels;
    let weights = channel_weights(&features);
    let weighted: Vec<f32> = features.data.iter().enumerate().map(|(k, v)| v * weights[k % channels]).collect();
    // Working frames spanning the output: output frame k shows working time k / stride.
    let work_frames = if frames == 0 { 0 } else { (frames - 1).div_ceil(stride) + 1 };
    let mut data = synthesize_pinned(&weighted, channels, work_frames, seed, &MatchOptions::default(), pins);
    for (k, v) in data.iter_mut().enumerate() {
        *v /= weights[k % channels];
    }
    let times: Vec<f64> = (0..frames).map(|k| k as f64 / stride as f64).collect();
    features.decode(&data, work_frames).sample(&times, motion.frame_time)
}

/// Rotation channels (6D, unitless) count as they are; every other channel (root velocity and
/// height, moving translations, contacts) is scaled to the rotations' mean spread, so file units
/// do not decide what matches.
fn channel_weights(features: &Features) -> Vec<f32> {
    let layout = &features.layout;
    let spread = channel_spread(&features.data, layout.channels);
    let rotations = &spread[..layout.translations];
    let typical = if rotations.is_empty() { 0.0 } else { rotations.iter().sum::<f32>() / rotations.len() as f32 };
    spread
        .iter()
        .enumerate()
        .map(|(c, &s)| if c < layout.translations || s <= 1e-6 || typical <= 0.0 { 1.0 } else { typical / s })
        .collect()
}

/// Synthesises `target` frames from `example` (`frames × channels`, row-major, channels already
/// weighted by the caller so that a squared distance means what it should).
pub fn synthesize(example: &[f32], channels: usize, target: usize, seed: u64, options: &MatchOptions) -> Vec<f32> {
    synthesize_pinned(example, channels, target, seed, options, &[])
}

/// [`synthesize`] with the example's frames fixed where `pins` say (frames of the target) at
/// every level, before and after every match-and-blend step.
pub fn synthesize_pinned(
    example: &[f32],
    channels: usize,
    target: usize,
    seed: u64,
    options: &MatchOptions,
    pins: &[Pin],
) -> Vec<f32> {
    let frames = example.len() / channels.max(1);
    if target == 0 || frames == 0 {
        return vec![0.0; target * channels];
    }
    let example_lengths = pyramid_lengths(frames, options);
    let scale = target as f64 / frames as f64;
    let mut synth = {
        let coarse = resample_rows(example, channels, example_lengths[0]);
        let mut start = resample_rows(&coarse, channels, level_length(example_lengths[0], scale, target, false));
        let spread = channel_spread(example, channels);
        let mut rng = Rng::new(seed);
        for row in start.chunks_exact_mut(channels) {
            for (v, s) in row.iter_mut().zip(&spread) {
                *v += options.noise * s * rng.normal() as f32;
            }
        }
        start
    };
    let basis = Basis::fit(example, channels, options.dims, seed);
    for (level, &length) in example_lengths.iter().enumerate() {
        let last = level + 1 == example_lengths.len();
        let level_example = resample_rows(example, channels, length);
        let keys = basis.project(&level_example);
        synth = resample_rows(&synth, channels, level_length(length, scale, target, last));
        pin_rows(&mut synth, example, channels, pins, target);
        for _ in 0..options.steps {
            synth = match_and_blend(&synth, &level_example, &keys, &basis, options);
            pin_rows(&mut synth, example, channels, pins, target);
        }
    }
    synth
}

fn level_length(example_length: usize, scale: f64, target: usize, last: bool) -> usize {
    if last { target } else { ((example_length as f64 * scale).round() as usize).max(1) }
}

/// GenMM's pyramid: the coarsest level holds `coarse_patches` patches, then lengths grow by
/// `1 / pyramid_factor` up to the full clip.
fn pyramid_lengths(frames: usize, options: &MatchOptions) -> Vec<usize> {
    let coarsest = ((options.coarse_patches * options.patch as f64).round() as usize).clamp(1, frames);
    let mut lengths = vec![coarsest];
    while *lengths.last().unwrap() < frames {
        let last = *lengths.last().unwrap();
        let next = ((last as f64 / options.pyramid_factor).round() as usize).max(last + 1);
        lengths.push(next.min(frames));
    }
    lengths
}

/// Per-channel standard deviation.
fn channel_spread(data: &[f32], channels: usize) -> Vec<f32> {
    let frames = (data.len() / channels) as f64;
    let mut mean = vec![0.0f64; channels];
    let mut square = vec![0.0f64; channels];
    for row in data.chunks_exact(channels) {
        for (c, &v) in row.iter().enumerate() {
            mean[c] += v as f64;
            square[c] += (v as f64) * (v as f64);
        }
    }
    mean.iter().zip(&square).map(|(m, s)| ((s / frames - (m / frames).powi(2)).max(0.0)).sqrt() as f32).collect()
}

/// Linear interpolation in time with both ends kept (`align_corners`).
pub(crate) fn resample_rows(data: &[f32], channels: usize, target: usize) -> Vec<f32> {
    let frames = data.len() / channels.max(1);
    if frames == target {
        return data.to_vec();
    }
    let mut out = Vec::with_capacity(target * channels);
    for k in 0..target {
        let t = if target > 1 { k as f64 * (frames - 1) as f64 / (target - 1) as f64 } else { 0.0 };
        out.extend(row_at(data, channels, t));
    }
    out
}

/// The frame at fractional time `t` of `frames × channels` data, linearly interpolated.
fn row_at(data: &[f32], channels: usize, t: f64) -> impl Iterator<Item = f32> + '_ {
    let frames = data.len() / channels;
    let t = t.clamp(0.0, (frames - 1) as f64);
    let i = (t.floor() as usize).min(frames - 1);
    let j = (i + 1).min(frames - 1);
    let w = (t - i as f64) as f32;
    let (a, b) = (&data[i * channels..(i + 1) * channels], &data[j * channels..(j + 1) * channels]);
    a.iter().zip(b).map(move |(x, y)| x + (y - x) * w)
}

/// Sets the pinned frames of one level of the synthesis (standing for `target` frames) to the
/// example's frames there.
fn pin_rows(synth: &mut [f32], example: &[f32], channels: usize, pins: &[Pin], target: usize) {
    for (t, source) in pinned_frames(pins, target, synth.len() / channels) {
        for (slot, value) in synth[t * channels..(t + 1) * channels].iter_mut().zip(row_at(example, channels, source)) {
            *slot = value;
        }
    }
}

/// One GenMM step: nearest example patch for every synthesis patch under the completeness-
/// normalised distance, then the average of the overlapping patch votes per frame.
/// `example_keys` are the example's frames projected on `basis`.
fn match_and_blend(synth: &[f32], example: &[f32], example_keys: &[f32], basis: &Basis, options: &MatchOptions) -> Vec<f32> {
    let channels = basis.channels;
    let (n, m) = (synth.len() / channels, example.len() / channels);
    let p = options.patch.min(n).min(m).max(1);
    let cost = squared_distances(&basis.project(synth), example_keys, basis.dims());
    let patches = window_sums(&cost, n, m, p);
    let (rows, cols) = (n - p + 1, m - p + 1);
    // d / (α + min_synth d), with d the mean squared difference per value of the full frames.
    let mut used = vec![f32::INFINITY; cols];
    for row in patches.chunks_exact(cols) {
        for (u, &d) in used.iter_mut().zip(row) {
            *u = u.min(d);
        }
    }
    let alpha = options.alpha * (p * channels) as f32;
    let weight: Vec<f32> = used.iter().map(|&u| 1.0 / (alpha + u)).collect();
    let mut out = vec![0.0f32; n * channels];
    let mut votes = vec![0u32; n];
    for (a, row) in patches.chunks_exact(cols).enumerate().take(rows) {
        let (mut best, mut best_cost) = (0, f32::INFINITY);
        for (b, (&d, &w)) in row.iter().zip(&weight).enumerate() {
            if d * w < best_cost {
                best = b;
                best_cost = d * w;
            }
        }
        let source = &example[best * channels..(best + p) * channels];
        for (o, &s) in out[a * channels..(a + p) * channels].iter_mut().zip(source) {
            *o += s;
        }
        for v in &mut votes[a..a + p] {
            *v += 1;
        }
    }
    for (row, &v) in out.chunks_exact_mut(channels).zip(&votes) {
        let inv = 1.0 / v as f32;
        row.iter_mut().for_each(|x| *x *= inv);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use motif_metrics::patch::patch_scores;

    /// Four distinct periodic "moves" of 60 frames each, cycled: channel `c` of move `k` is a sine
    /// whose period divides 60, so every move repeats and a longer clip can be made of its pieces.
    pub(crate) fn moves(frames: usize, channels: usize) -> Vec<f32> {
        (0..frames)
            .flat_map(|t| {
                let (phrase, beat) = ((t / 60) % 4, (t % 60) as f32);
                let period = [20.0, 30.0, 60.0, 15.0][phrase];
                (0..channels).map(move |c| (beat / period * std::f32::consts::TAU + c as f32).sin() * (1.0 + phrase as f32 * 0.3))
            })
            .collect()
    }

    #[test]
    fn synthesis_has_the_requested_length_and_reuses_the_example() {
        let channels = 7;
        let example = moves(240, channels);
        for target in [0, 1, 5, 100, 240, 480, 700] {
            let out = synthesize(&example, channels, target, 3, &MatchOptions::default());
            assert_eq!(out.len(), target * channels, "target {target}");
            assert!(out.iter().all(|v| v.is_finite()));
        }
        let out = synthesize(&example, channels, 480, 3, &MatchOptions::default());
        let scores = patch_scores(&example, &out, channels);
        // Made of example pieces: much nearer to them than the same clip played at half speed.
        let slow = patch_scores(&example, &resample_rows(&example, channels, 480), channels);
        assert!(scores.local_diversity.unwrap() < 0.5 * slow.local_diversity.unwrap(), "{scores:?} vs {slow:?}");
        assert!(scores.coverage.unwrap() > 0.9, "{scores:?}");
        let again = synthesize(&example, channels, 480, 3, &MatchOptions::default());
        assert_eq!(out, again, "same seed, same result");
        assert_ne!(out, synthesize(&example, channels, 480, 4, &MatchOptions::default()));
    }

    #[test]
    fn pyramid_runs_from_five_patches_to_the_clip() {
        let lengths = pyramid_lengths(300, &MatchOptions::default());
        assert_eq!(lengths[0], 55);
        assert_eq!(*lengths.last().unwrap(), 300);
        assert!(lengths.windows(2).all(|w| w[1] > w[0]));
        assert_eq!(pyramid_lengths(20, &MatchOptions::default()), vec![20]);
    }
}
