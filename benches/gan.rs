//! GAN engine figures: iterations/s per level (flex and wgpu, per preset), full balanced training
//! wall time on flex, generation time per 1000 frames, foot-fix time.
//!
//! `cargo bench --bench gan [-- quick]`: `quick` skips the full trainings. flex runs single-threaded.

use burn::prelude::Device;
use motif::gan::footfix::fix_foot_skate;
use motif::gan::{Config, GenerateOptions, Model, Prepared, Preset, Trainer};
use motif::motion::Motion;
use motif::motion::features::FeatureOptions;
use std::time::Instant;

const BVH_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/bvh");

fn load(name: &str) -> Option<Motion> {
    let path = format!("{BVH_DIR}/{name}");
    let text = std::fs::read_to_string(&path).ok()?;
    Some(Motion::from_bvh(&motif::bvh::read(&text).expect("test clip parses")))
}

/// Seconds per iteration at each level, from `n` iterations per level after one warm-up.
fn per_level(prepared: &Prepared, preset: Preset, device: &Device, n: usize) -> Vec<(usize, f64)> {
    let config = Config { iterations: n + 1, ..Config::preset(preset) };
    let mut trainer = Trainer::new(prepared.train_data(), config, device).unwrap();
    let lengths = trainer.lengths().to_vec();
    let mut out = vec![];
    for &len in &lengths {
        pollster::block_on(trainer.step(1)).unwrap();
        let start = Instant::now();
        pollster::block_on(trainer.step(n)).unwrap();
        out.push((len, start.elapsed().as_secs_f64() / n as f64));
    }
    out
}

fn full_training(prepared: &Prepared, preset: Preset, device: &Device) -> (Model, f64) {
    let mut trainer = Trainer::new(prepared.train_data(), Config::preset(preset), device).unwrap();
    let start = Instant::now();
    while !trainer.is_done() {
        pollster::block_on(trainer.step(50)).unwrap();
    }
    let secs = start.elapsed().as_secs_f64();
    (prepared.clone().into_model(trainer.finish().unwrap()), secs)
}

fn reconstruction_rmse(model: &Model, device: &Device) -> f32 {
    let rec = pollster::block_on(model.gan.reconstruct_features(device)).unwrap();
    let (a, b) = (model.gan.norm.apply(&rec), model.gan.norm.apply(&model.features.data));
    (a.iter().zip(&b).map(|(x, y)| (x - y).powi(2)).sum::<f32>() / a.len() as f32).sqrt()
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let Some(walk) = load("cmu_12_01_walk_pybvh.bvh") else {
        println!("skipped: {BVH_DIR} not found");
        return;
    };
    let walk = Prepared::new(&walk, FeatureOptions::default()).unwrap();
    println!(
        "walk: {} frames × {} channels at {:.0} fps",
        walk.features.frames,
        walk.features.layout.channels,
        walk.features.template.fps()
    );
    let flex = Device::flex();
    let wgpu = motif::gan::device::wgpu().map(|(d, name)| {
        println!("wgpu adapter: {name}");
        d
    });
    for preset in [Preset::Fast, Preset::Balanced, Preset::Quality] {
        let mut devices = vec![("flex", flex.clone())];
        if let Ok(d) = &wgpu {
            devices.push(("wgpu", d.clone()));
        }
        for (name, device) in devices {
            let levels = per_level(&walk, preset, &device, 5);
            let row: Vec<String> = levels.iter().map(|(len, s)| format!("{len}f {:.1}", 1.0 / s)).collect();
            println!("{preset:>8} {name}: it/s per level: {}", row.join(", "));
        }
    }
    if quick {
        return;
    }
    for (clip, motion) in [("walk", Some(walk.clone())), ("dance", load("rokoko_jesse_dance.bvh").map(|m| Prepared::new(&m, FeatureOptions::default()).unwrap()))] {
        let Some(prepared) = motion else { continue };
        let (model, secs) = full_training(&prepared, Preset::Balanced, &flex);
        println!(
            "balanced training on flex, {clip} ({} frames): {secs:.1} s, reconstruction RMSE {:.4} (normalised; level-0 amplitude {:.3})",
            prepared.features.frames,
            reconstruction_rmse(&model, &flex),
            model.gan.amplitudes[0]
        );
        let frames = 1000;
        let start = Instant::now();
        let out = model.generate(&flex, frames.min(model.input_frames() * 8), &GenerateOptions { foot_fix: false, ..Default::default() }).unwrap();
        let per_1000 = start.elapsed().as_secs_f64() * 1000.0 / out.frames() as f64;
        let contacts: Vec<bool> = (0..out.frames() * model.features.layout.feet.len()).map(|i| (i / 7) % 3 != 0).collect();
        let mut fixed = out.clone();
        let start = Instant::now();
        fix_foot_skate(&mut fixed, &model.features.layout.feet, &contacts);
        let fix = start.elapsed().as_secs_f64() * 1000.0;
        println!("  generation: {per_1000:.2} s per 1000 frames; foot fix of {} frames: {fix:.2} ms", out.frames());
    }
}
