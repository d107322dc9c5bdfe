//! Generation from a trained pyramid: one pass, noise only at the starting level.

use super::model::Gan;
use super::nets::{read_async, upload};
use super::pyramid;
use super::rng::{Draws, Rng};
use super::train::{Upsampler, residual, scaled};
use burn::prelude::*;

impl Gan {
    /// `frames × channels` features (un-normalised) for an output of `frames` frames.
    ///
    /// `keep_structure = 0` starts from noise at the coarsest level; `k > 0` starts at level `k`
    /// from the original brought to the target length (its order and content kept, details
    /// re-synthesised), with noise only there. Levels beyond those trained are filled by linear
    /// resampling, so a model from a cancelled run still gives the right length.
    pub async fn generate_features(
        &self,
        device: &Device,
        frames: usize,
        seed: u64,
        keep_structure: usize,
    ) -> Result<Vec<f32>, String> {
        if frames < 2 {
            return Err(format!("cannot generate {frames} frames (at least 2)"));
        }
        let targets = pyramid::target_lengths(&self.lengths, frames);
        let start = keep_structure.min(self.generators.len() - 1);
        let noise = Rng::new(seed).normals(self.channels * targets[start]);
        self.synthesise(device, &targets, start, &noise).await
    }

    /// The pyramid's reconstruction of the original from the fixed noise map z*.
    pub async fn reconstruct_features(&self, device: &Device) -> Result<Vec<f32>, String> {
        self.synthesise(device, &self.lengths, 0, &self.z_star).await
    }

    async fn synthesise(&self, device: &Device, targets: &[usize], start: usize, noise: &[f32]) -> Result<Vec<f32>, String> {
        let trained = self.generators.len();
        let c = self.channels;
        let frames = *targets.last().unwrap();
        let noise = upload(&scaled(noise, self.amplitudes[start]), c, targets[start], device);
        let mut x = if start == 0 {
            residual(&self.generator(0, device), noise, None)
        } else {
            let coarse = pyramid::resample(&self.original, c, self.frames(), self.lengths[start - 1]);
            let prev = pyramid::resample(&coarse, c, self.lengths[start - 1], targets[start]);
            residual(&self.generator(start, device), noise, Some(upload(&prev, c, targets[start], device)))
        };
        for level in start + 1..trained {
            let prev = Upsampler::new(targets[level - 1], targets[level], device).apply(x);
            x = residual(&self.generator(level, device), Tensor::zeros(prev.dims(), device), Some(prev));
        }
        let mut out = read_async(x).await?;
        let reached = targets[trained - 1];
        if reached != frames {
            out = pyramid::resample(&out, c, reached, frames);
        }
        Ok(self.norm.invert(&pyramid::to_frame_major(&out, frames, c)))
    }
}
