//! Generation from a trained pyramid: noise at the level it starts from, then one pass up.

use super::model::Gan;
use super::nets::{constant, read_async, upload};
use super::pyramid;
use super::rng::{Draws, Rng};
use super::search::Coarsest;
use super::train::{Upsampler, residual, scaled};
use burn::prelude::*;
use motif_motion::locks::{Pin, pinned_frames, pulled_frames};

/// One level of the pyramid as it generates, `frames × channels` features (un-normalised).
#[derive(Clone, Debug, PartialEq)]
pub struct LevelFeatures {
    pub frames: usize,
    /// The standard deviation of the noise this level's generator gets.
    pub amplitude: f32,
    pub reconstruction: Vec<f32>,
    pub sample: Vec<f32>,
}

/// What `synthesise` does at every level besides generating: frames to pin to the original, and
/// where to keep each level's output (the pyramid view).
#[derive(Default)]
struct Levels<'a> {
    pins: &'a [Pin],
    capture: Option<&'a mut Vec<Vec<f32>>>,
}

/// A structure level to generate from (`keep_structure`) must name a level of a pyramid of
/// `levels`: a larger one is refused, not quietly taken as the finest.
pub fn check_structure(level: usize, levels: usize) -> Result<(), String> {
    if level >= levels {
        let top = levels.saturating_sub(1);
        return Err(format!("structure level {level} is past the pyramid's finest level, {top} (0 = free generation)"));
    }
    Ok(())
}

impl Gan {
    /// `frames × channels` features (un-normalised) for an output of `frames` frames.
    ///
    /// `keep_structure = 0` starts from noise at the coarsest level; `k > 0` starts at level `k`
    /// from the original brought to the target length (its order and content kept, details
    /// re-synthesised). Only the start level gets noise, as GANimator samples: each level above it
    /// refines the one below from zero noise, as in the reconstruction its generator was trained
    /// on. Their own noise, tried too, added mostly jitter and model error, not new moves, and
    /// made unstable models wander (issue 9's notes; `benches/quality.rs`).
    /// Levels beyond those trained are filled by linear resampling, so a model from a cancelled
    /// run still gives the right length.
    ///
    /// A generation from noise runs `edge_margin` frames longer at each end and the margins are
    /// cut off: the generators know where a sequence ends (padding), and in training the clip's
    /// ends were always its first and last poses, so without the margin samples tend to open and
    /// close on them (benches/quality.rs: "ends copied"), and a summary, all ends, held still.
    pub async fn generate_features(
        &self,
        device: &Device,
        frames: usize,
        seed: u64,
        keep_structure: usize,
    ) -> Result<Vec<f32>, String> {
        self.generate_pinned_features(device, frames, seed, keep_structure, &[], 0).await
    }

    /// [`Gan::generate_features`] with the original's frames pinned where `pins` say (working-rate
    /// frames of the output): at every level the pinned frames of that level's output are replaced
    /// by the original's (and those next to them pulled toward the original's, [`PIN_HALO`]), so
    /// the finer levels inpaint around them, as GANimator's key-frame editing fixes parts of the
    /// coarse input. A generation from noise chooses its coarsest noise by `search` rounds of the
    /// coverage search per coverage window ([`crate::search`]); 0 keeps the seed's own draw.
    pub async fn generate_pinned_features(
        &self,
        device: &Device,
        frames: usize,
        seed: u64,
        keep_structure: usize,
        pins: &[Pin],
        search: usize,
    ) -> Result<Vec<f32>, String> {
        if frames < 2 {
            return Err(format!("cannot generate {frames} frames (at least 2)"));
        }
        check_structure(keep_structure, self.generators.len())?;
        let start = keep_structure;
        let run = if start == 0 { pyramid::generated_frames(&self.lengths, self.hidden.len() + 1, frames) } else { frames };
        let margin = (run - frames) / 2;
        let targets = pyramid::target_lengths(&self.lengths, run);
        let pins: Vec<Pin> = pins.iter().map(|p| p.shifted(margin as f64)).collect();
        let row = if start == 0 {
            let to_coarsest = |t: usize| (t as f64 * targets[0] as f64 / run as f64).round() as usize;
            let kept = to_coarsest(margin)..to_coarsest(margin + frames).min(targets[0]);
            let level = Coarsest { frames: targets[0], kept, pins: &pins, finest: run };
            self.searched_noise(device, &level, seed, search).await?
        } else {
            Rng::new(seed).normals(targets[start])
        };
        let noise = scaled(&row.repeat(self.channels), self.amplitudes[start]);
        let out = self.synthesise(device, &targets, start, &noise, Levels { pins: &pins, capture: None }).await?;
        Ok(out[margin * self.channels..(margin + frames) * self.channels].to_vec())
    }

    /// The pyramid's reconstruction of the original from the fixed noise map z*.
    pub async fn reconstruct_features(&self, device: &Device) -> Result<Vec<f32>, String> {
        self.synthesise(device, &self.lengths, 0, &self.z_star, Levels::default()).await
    }

    /// Every trained level's reconstruction of the original (from z*) and a sample from fresh
    /// noise (`seed`), as that level outputs them: the pyramid view. Both at the pyramid's own
    /// lengths (no end margins), so level `k` has `lengths[k]` frames.
    pub async fn level_features(&self, device: &Device, seed: u64) -> Result<Vec<LevelFeatures>, String> {
        let mut reconstructions = Vec::new();
        self.synthesise(device, &self.lengths, 0, &self.z_star, Levels { pins: &[], capture: Some(&mut reconstructions) })
            .await?;
        let noise = scaled(&Rng::new(seed).noise_map(self.channels, self.lengths[0]), self.amplitudes[0]);
        let mut samples = Vec::new();
        self.synthesise(device, &self.lengths, 0, &noise, Levels { pins: &[], capture: Some(&mut samples) }).await?;
        let levels = reconstructions.into_iter().zip(samples).enumerate();
        Ok(levels
            .map(|(level, (reconstruction, sample))| LevelFeatures {
                frames: self.lengths[level],
                amplitude: self.amplitudes[level],
                reconstruction,
                sample,
            })
            .collect())
    }

    /// `noise` is the first level's input; the levels above `start` get none. `Levels::capture`,
    /// when given, receives each trained level's output from `start` on (un-normalised,
    /// frame-major).
    async fn synthesise(
        &self,
        device: &Device,
        targets: &[usize],
        start: usize,
        noise: &[f32],
        Levels { pins, capture: mut levels }: Levels<'_>,
    ) -> Result<Vec<f32>, String> {
        let trained = self.generators.len();
        let c = self.channels;
        let frames = *targets.last().unwrap();
        let noise = upload(noise, c, targets[start], device);
        let mut x = if start == 0 {
            residual(&self.generator(0, device), noise, None)
        } else {
            let coarse = pyramid::resample(&self.original, c, self.frames(), self.lengths[start - 1]);
            let prev = pyramid::resample(&coarse, c, self.lengths[start - 1], targets[start]);
            residual(&self.generator(start, device), noise, Some(upload(&prev, c, targets[start], device)))
        };
        x = self.pin(x, pins, frames, device);
        self.capture(levels.as_deref_mut(), &x, targets[start]).await?;
        for level in start + 1..trained {
            let prev = Upsampler::new(targets[level - 1], targets[level], device).apply(x);
            let noise = Tensor::zeros(prev.dims(), device);
            x = self.pin(residual(&self.generator(level, device), noise, Some(prev)), pins, frames, device);
            self.capture(levels.as_deref_mut(), &x, targets[level]).await?;
        }
        let mut out = read_async(x).await?;
        let reached = targets[trained - 1];
        if reached != frames {
            out = pyramid::resample(&out, c, reached, frames);
            for (t, source) in pinned_frames(pins, frames, frames) {
                for (channel, value) in self.original_at(source).into_iter().enumerate() {
                    out[channel * frames + t] = value;
                }
            }
        }
        Ok(self.norm.invert(&pyramid::to_frame_major(&out, frames, c)))
    }

    /// Appends one level's output `x` of `frames` frames to `levels`, when asked for.
    async fn capture(&self, levels: Option<&mut Vec<Vec<f32>>>, x: &Tensor<3>, frames: usize) -> Result<(), String> {
        if let Some(levels) = levels {
            let out = read_async(x.clone()).await?;
            levels.push(self.norm.invert(&pyramid::to_frame_major(&out, frames, self.channels)));
        }
        Ok(())
    }
}

/// A level's pins as a blend: `output · keep[t] + values` (channel-major `channels × frames`).
pub(crate) struct PinBlend {
    pub keep: Vec<f32>,
    pub values: Vec<f32>,
}

/// Working frames on each side of a pin over which every level's output is pulled toward the
/// original's own frames next to the locked range: the generated motion then arrives at a lock
/// moving as the original does there, and the seam's blend has less to hide. Narrower halos left
/// jerkier seams, wider ones cost diversity outside the locks (issue 12's note has the figures).
const PIN_HALO: f64 = 8.0;

impl Gan {
    /// `x` (one level's output standing for `finest` output frames) with its pinned frames
    /// replaced by the original's, and the frames within [`PIN_HALO`] of a pin pulled toward the
    /// original's frames as far from the locked range.
    fn pin(&self, x: Tensor<3>, pins: &[Pin], finest: usize, device: &Device) -> Tensor<3> {
        let [_, c, level] = x.dims();
        match self.pin_blend(pins, finest, level) {
            Some(PinBlend { keep, values }) => {
                let keep = constant::<3, Float>(TensorData::new(keep, [1, 1, level]), device);
                x * keep + upload(&values, c, level, device)
            }
            None => x,
        }
    }

    /// What [`Gan::pin`] does to a level of `level` frames: each frame's output is scaled by
    /// `keep[t]` and `values` (channel-major) added; `None` where no frame is pinned or pulled.
    pub(crate) fn pin_blend(&self, pins: &[Pin], finest: usize, level: usize) -> Option<PinBlend> {
        let pulled = pulled_frames(pins, finest, level, PIN_HALO, self.frames());
        if pulled.is_empty() {
            return None;
        }
        let mut keep = vec![1.0f32; level];
        let mut values = vec![0.0f32; self.channels * level];
        for &(t, source, weight) in &pulled {
            keep[t] = 1.0 - weight;
            for (channel, value) in self.original_at(source).into_iter().enumerate() {
                values[channel * level + t] = weight * value;
            }
        }
        Some(PinBlend { keep, values })
    }

    /// The normalised original at fractional finest frame `t`, linearly interpolated (as the
    /// pyramid's levels are made), one value per channel.
    fn original_at(&self, t: f64) -> Vec<f32> {
        let frames = self.frames();
        let t = t.clamp(0.0, (frames - 1) as f64);
        let i = (t.floor() as usize).min(frames - 1);
        let j = (i + 1).min(frames - 1);
        let w = (t - i as f64) as f32;
        self.original.chunks_exact(frames).map(|row| row[i] * (1.0 - w) + row[j] * w).collect()
    }
}

#[cfg(test)]
mod tests {
    use crate::nets::{read, upload};
    use crate::train::{Upsampler, residual};
    use crate::{Config, Preset, TrainData, Trainer, pyramid};
    use burn::prelude::*;

    /// A clip of many smooth channels: enough input noise dimensions for a generator to memorise
    /// its reconstruction noise if every channel draws its own. It holds its first and last pose
    /// for `hold` frames, as captured clips often do.
    fn waves(frames: usize, channels: usize, hold: usize) -> TrainData {
        let data = (0..frames)
            .map(|t| t.clamp(hold, frames - 1 - hold) as f32)
            .flat_map(|t| (0..channels).map(move |c| (t * (0.15 + 0.04 * c as f32) + c as f32).sin()))
            .collect();
        TrainData { frames, channels, data, contact: None, rotation_channels: 0 }
    }

    /// How fast samples of `out` frames move, over the clip's own frame-to-frame change after the
    /// coarsest level (what a perfect coarsest level gives), from a model whose coarsest level
    /// alone is trained. Mean over six seeds.
    fn pace(frames: usize, hold: usize, out: usize) -> f32 {
        let device = Device::flex();
        let channels = 32;
        let clip = || waves(frames, channels, hold);
        let config = Config { hidden: vec![32, 32, 32], iterations: 100, coarsest_ratio: 0.4, ..Config::preset(Preset::Fast) };
        let mut trainer = Trainer::new(clip(), config, &device).unwrap();
        while trainer.progress().level < 1 {
            pollster::block_on(trainer.step(20)).unwrap();
        }
        let gan = trainer.trained_so_far().unwrap();
        let step_rms = |v: &[f32]| {
            let v = gan.norm.apply(v);
            let steps: Vec<f32> = (channels..v.len()).map(|i| v[i] - v[i - channels]).collect();
            (steps.iter().map(|d| d * d).sum::<f32>() / steps.len() as f32).sqrt()
        };
        let coarse = gan.lengths[0];
        let cm = pyramid::to_channel_major(&clip().data, frames, channels);
        let round_trip = pyramid::resample(&pyramid::resample(&cm, channels, frames, coarse), channels, coarse, frames);
        let original = step_rms(&pyramid::to_frame_major(&round_trip, frames, channels));
        let sample = |seed: u64| pollster::block_on(gan.generate_features(&device, out, 100 + seed, 0)).unwrap();
        (0..6).map(|seed| step_rms(&sample(seed))).sum::<f32>() / 6.0 / original
    }

    #[test]
    fn samples_from_fresh_noise_keep_the_originals_motion() {
        // Regression: with independent noise per channel the coarsest generator learnt z* → clip
        // and mapped any other noise to nearly the mean pose, so samples barely moved.
        let ratio = pace(60, 0, 60);
        assert!(ratio > 0.6, "samples move at {ratio:.2} of the original's frame-to-frame change");
    }

    #[test]
    fn summaries_move_at_the_clips_pace() {
        // Regression: a summary ran without end margins, so every frame of its coarsest level was
        // within the generator's view of an end, where the clip holds still (0.66 then, 0.79 now).
        let ratio = pace(80, 12, 40);
        assert!(ratio > 0.72, "a half-length sample moves at {ratio:.2} of the original's frame-to-frame change");
    }

    #[test]
    fn only_the_start_level_gets_noise() {
        // Regression: every level drew noise of its own, which added jitter and model error more
        // than new moves. Each finer level must be its generator's refinement of the one below.
        let device = Device::flex();
        let (frames, channels) = (40, 8);
        let config =
            Config { hidden: vec![16, 16], iterations: 10, coarsest_ratio: 0.5, growth: 1.5, ..Config::preset(Preset::Tiny) };
        let mut trainer = Trainer::new(waves(frames, channels, 0), config, &device).unwrap();
        while !trainer.is_done() {
            pollster::block_on(trainer.step(50)).unwrap();
        }
        let gan = trainer.finish().unwrap();
        let levels = pollster::block_on(gan.level_features(&device, 7)).unwrap();
        assert!(levels.len() >= 2);
        let normalised = |k: usize| pyramid::to_channel_major(&gan.norm.apply(&levels[k].sample), levels[k].frames, channels);
        for k in 1..levels.len() {
            let (from, to) = (levels[k - 1].frames, levels[k].frames);
            let prev = Upsampler::new(from, to, &device).apply(upload(&normalised(k - 1), channels, from, &device));
            let refined = read(residual(&gan.generator(k, &device), Tensor::zeros(prev.dims(), &device), Some(prev)));
            let error = refined.iter().zip(normalised(k)).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
            assert!(error < 1e-3 * gan.amplitudes[0], "level {k} is {error} off its refinement of level {}", k - 1);
        }
    }
}
