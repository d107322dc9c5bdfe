//! The pyramid GAN engine: a SinGAN/GANimator-style stack of small 1D convolutional GANs trained
//! on one clip, coarse to fine, then sampled at any length.
//!
//! `train` advances training in chunks ([`Trainer`]), `generate` samples a trained [`Gan`];
//! `penalty` holds the exact gradient penalty, `contact` the differentiable foot-contact loss.

pub mod bytes;
pub mod clip;
mod clock;
pub mod config;
pub mod contact;
pub mod device;
pub mod drift;
pub mod footfix;
pub mod generate;
pub mod losses;
pub mod model;
pub mod nets;
pub mod penalty;
pub mod pyramid;
pub mod rng;
pub mod train;
#[cfg(test)]
mod test_clip;

pub use clip::{GenerateOptions, Model, Prepared};
pub use config::{Config, Preset};
pub use model::Gan;
pub use train::{Losses, Progress, TrainData, TrainError, Trainer};
