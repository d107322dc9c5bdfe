//! Seeded draws on the host (the crate's SplitMix64), so that weights and noise are bit-identical
//! on every device and every run with the same seed.

pub use motif_motion::rng::Rng;

pub trait Draws {
    /// `n` standard normals.
    fn normals(&mut self, n: usize) -> Vec<f32>;
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f32;
    /// A `channels × frames` noise map (channel-major): one row of `frames` normals repeated
    /// on every channel, as GANimator draws it. Independent noise per channel gives the coarsest
    /// generator so many input dimensions that it learns z* → clip by projection and maps any
    /// other noise to nearly the mean pose (measured on the CMU walk: samples moved at 0.13 of
    /// the clip's frame-to-frame change at level 0, 0.87 with this map).
    fn noise_map(&mut self, channels: usize, frames: usize) -> Vec<f32> {
        self.normals(frames).repeat(channels)
    }
}

impl Draws for Rng {
    fn normals(&mut self, n: usize) -> Vec<f32> {
        (0..n).map(|_| self.normal() as f32).collect()
    }

    fn unit(&mut self) -> f32 {
        self.next_f64() as f32
    }
}

/// An independent stream for `label` (a level, a purpose) under `seed`.
pub fn stream(seed: u64, label: u64) -> Rng {
    // Mixing by multiplication keeps streams apart (adding SplitMix's own increment would only shift them).
    Rng::new(seed ^ label.wrapping_add(1).wrapping_mul(0xD1B5_4A32_D192_ED03))
}
