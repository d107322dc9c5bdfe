//! Motif: train a small multi-scale GAN on one motion clip and generate it at any length.
//!
//! The modules follow the pipeline: `bvh` (files) → `motion` (skeleton, FK, features) → engines.

pub mod bvh;
pub mod demo;
pub mod motion;
pub mod gan;
pub mod methods;
pub mod metrics;
pub mod rng;

#[cfg(target_arch = "wasm32")]
pub mod app;
