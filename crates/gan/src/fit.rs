//! What fits a GPU: the largest buffer a training or a generation allocates, from its lengths and
//! widths, checked before the run starts. A WebGPU device refuses a binding past its limit, and
//! in a browser that failure can take the tab with it; a sentence up front loses nothing.

use super::nets::PAD;
use super::pyramid;
use super::{Config, Model, Prepared};

/// WebGPU's default `maxStorageBufferBindingSize`: what a browser grants unless asked for more.
pub const DEFAULT_MAX_BINDING: u64 = 128 << 20;

/// The most bytes one buffer may hold on a wgpu device with `limits`.
pub fn max_buffer(limits: &burn::tensor::wgpu::wgpu::Limits) -> u64 {
    limits.max_storage_buffer_binding_size.min(limits.max_buffer_size)
}

/// Bytes of the largest tensor a level of `frames` frames makes: one layer's f32 activations at
/// the widest width, with its replicate padding. Nothing is bigger: resampling is two taps per
/// frame and the convolutions (kernel 5) keep no im2col copy.
pub fn largest_buffer(frames: usize, widest: usize) -> u64 {
    4 * widest as u64 * (frames + 2 * PAD) as u64
}

/// Refuses `what` (e.g. "training", "8× of this clip") at `frames` frames when its largest buffer
/// passes `limit` bytes, saying why and what would fit.
pub fn check(what: &str, frames: usize, widest: usize, limit: u64) -> Result<(), String> {
    let bytes = largest_buffer(frames, widest);
    if bytes <= limit {
        return Ok(());
    }
    let fits = (limit / (4 * widest as u64)).saturating_sub(2 * PAD as u64);
    let mib = |b: u64| b as f64 / (1 << 20) as f64;
    Err(format!(
        "{what} needs a {:.0} MiB buffer ({frames} frames × {widest} channels of 4-byte floats), past this GPU's \
         {:.0} MiB limit on one storage buffer (WebGPU's default is 128 MiB; about {fits} working-rate frames fit)",
        mib(bytes),
        mib(limit)
    ))
}

fn widest(channels: usize, hidden: &[usize]) -> usize {
    hidden.iter().copied().chain([channels]).max().unwrap_or(channels)
}

impl Prepared {
    /// Whether training with `config` fits a GPU whose buffers hold `limit` bytes (its finest
    /// level is the clip at the working rate).
    pub fn check_training(&self, config: &Config, limit: u64) -> Result<(), String> {
        check("training on this clip", self.features.frames, widest(self.features.layout.channels, &config.hidden), limit)
    }

    /// Whether a generation of `frames` input-rate frames from the model that `config` trains fits,
    /// checked before training: the pyramid it builds is known from the clip's length.
    pub fn check_generation(&self, config: &Config, frames: usize, limit: u64) -> Result<(), String> {
        let lengths = pyramid::level_lengths(self.features.frames, config.coarsest_ratio, config.growth);
        let layers = config.hidden.len() + 1;
        let work = pyramid::generated_frames(&lengths, layers, self.working_frames(frames));
        check(&format!("{frames} frames"), work, widest(self.features.layout.channels, &config.hidden), limit)
    }
}

impl Model {
    /// Whether generating `frames` input-rate frames fits a GPU whose buffers hold `limit` bytes.
    pub fn check_generation(&self, frames: usize, limit: u64) -> Result<(), String> {
        let gan = &self.gan;
        let work = pyramid::generated_frames(&gan.lengths, gan.hidden.len() + 1, self.working_frames(frames));
        check(&format!("{frames} frames"), work, widest(gan.channels, &gan.hidden), limit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_buffer_is_refused_one_frame_past_the_limit() {
        // 193 channels (the CMU walk's features): 128 MiB holds 173 857 padded frames of them.
        let (widest, limit) = (193, DEFAULT_MAX_BINDING);
        let fits = (limit / (4 * widest as u64)) as usize - 2 * PAD;
        assert!(largest_buffer(fits, widest) <= limit && largest_buffer(fits + 1, widest) > limit);
        assert_eq!(check("8×", fits, widest, limit), Ok(()));
        let refused = check("8×", fits + 1, widest, limit).unwrap_err();
        assert!(refused.starts_with(&format!("8× needs a 128 MiB buffer ({} frames × 193 channels", fits + 1)), "{refused}");
        assert!(refused.contains("128 MiB limit") && refused.contains(&format!("about {fits} working-rate")), "{refused}");
        // The hidden width counts where it is the widest.
        assert_eq!(super::widest(8, &[64, 128, 128]), 128);
        assert_eq!(super::widest(193, &[64, 128, 128]), 193);
    }
}
