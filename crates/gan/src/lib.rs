//! The pyramid GAN engine: a SinGAN/GANimator-style stack of small 1D convolutional GANs trained
//! on one clip, coarse to fine, then sampled at any length.
//!
//! `train` advances training in chunks ([`Trainer`]), `generate` samples a trained [`Gan`];
//! `penalty` holds the exact gradient penalty, `contact` the differentiable foot-contact loss;
//! `motion_model` connects it to motions ([`Prepared`] before training, [`Model`] after).
//!
//! The whole flow, the same on flex, native wgpu and WebGPU (await instead of `block_on`):
//!
//! ```no_run
//! # async fn demo(motion: motif_motion::Motion) -> Result<(), String> {
//! use motif_gan::{Config, GenerateOptions, Model, Prepared, Preset, Trainer};
//! let device = burn::prelude::Device::flex(); // or motif_gan::device::wgpu_async().await?.device
//! let prepared = Prepared::new(&motion, Default::default())?;
//! let mut trainer = Trainer::new(prepared.train_data(), Config::preset(Preset::Balanced), &device)
//!     .map_err(|e| e.to_string())?;
//! while !trainer.is_done() {
//!     let progress = trainer.step(5).await.map_err(|e| e.to_string())?; // yield between chunks
//!     let _ = (progress.level, progress.fraction, progress.eta_s);
//! }
//! let model: Model = prepared.into_model(trainer.finish().map_err(|e| e.to_string())?);
//! let bytes = model.to_bytes(); // Model::from_bytes(&bytes) loads it back
//! let longer = model.generate_async(&device, motion.frames() * 2, &GenerateOptions::default()).await?;
//! # let _ = (bytes, longer); Ok(()) }
//! ```

pub mod bytes;
pub mod config;
pub mod contact;
pub mod device;
pub mod drift;
pub mod fit;
pub mod footfix;
pub mod generate;
pub mod losses;
pub mod model;
pub mod motion_model;
pub mod nets;
pub mod penalty;
pub mod pyramid;
pub mod rng;
pub mod search;
pub mod support;
pub mod train;
pub mod training;

pub use config::{Config, Preset, ReconstructionNoise, Scaling};
pub use model::Gan;
pub use motion_model::{GenerateOptions, LevelMotion, Model, Prepared, SEARCH_ROUNDS};
pub use train::{Losses, Progress, TrainData, TrainError, Trainer};
pub use training::{Pace, Training};
