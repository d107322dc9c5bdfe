//! GAN engine figures: iterations/s per level (flex and wgpu, per preset), full balanced training
//! wall time on flex, generation time per 1000 frames, foot-fix time.
//!
//! `cargo bench --bench gan [-- quick]`: `quick` stops after the flex iteration rates. flex runs
//! single-threaded; times are wall clock, trainings also report CPU seconds (fair under load).

mod common;

use burn::prelude::Device;
use motif_gan::footfix::{Ground, fix_foot_skate};
use motif_gan::{Config, GenerateOptions, Model, Prepared, Preset, Trainer};
use motif_motion::Motion;
use motif_motion::features::FeatureOptions;
use std::time::Instant;

fn load(name: &str) -> Option<Motion> {
    let text = motif_testdata::text(name)?;
    Some(Motion::from_bvh(&motif_bvh::read(&text).expect("test clip parses")))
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

/// The trained model, wall seconds and CPU seconds.
fn full_training(prepared: &Prepared, config: Config, device: &Device) -> (Model, f64, f64) {
    let mut trainer = Trainer::new(prepared.train_data(), config, device).unwrap();
    let (start, cpu) = (Instant::now(), common::cpu_seconds("/proc/self/stat"));
    while !trainer.is_done() {
        pollster::block_on(trainer.step(50)).unwrap();
    }
    let (wall, cpu) = (start.elapsed().as_secs_f64(), common::cpu_seconds("/proc/self/stat") - cpu);
    (prepared.clone().into_model(trainer.finish().unwrap()), wall, cpu)
}

fn reconstruction_rmse(model: &Model, device: &Device) -> f32 {
    let rec = pollster::block_on(model.gan.reconstruct_features(device)).unwrap();
    let (a, b) = (model.gan.norm.apply(&rec), model.gan.norm.apply(&model.features.data));
    (a.iter().zip(&b).map(|(x, y)| (x - y).powi(2)).sum::<f32>() / a.len() as f32).sqrt()
}

/// Means over `seeds` samples at 2× and at 0.5× of coverage, diversities, foot skating, speed
/// ratio and root drift against the original (drift control and foot fix on, as shipped).
fn quality(model: &Model, original: &Motion, seeds: u64) -> String {
    let device = Device::flex();
    let mut rows = vec![];
    for ratio in [2.0, 0.5] {
        let frames = (original.frames() as f64 * ratio).round() as usize;
        let mut sums = [0.0; 6];
        for seed in 0..seeds {
            let out = model.generate(&device, frames, &GenerateOptions { seed, ..Default::default() }).unwrap();
            let m = motif_metrics::evaluate(original, &out);
            let p = m.patch;
            let values = [p.coverage, p.global_diversity, p.local_diversity].map(|v| v.unwrap_or(f64::NAN));
            for (s, v) in sums.iter_mut().zip(values.into_iter().chain([m.foot_skating, m.speed_ratio, m.root_drift])) {
                *s += v / seeds as f64;
            }
        }
        rows.push(format!(
            "{ratio}×: coverage {:.1}%, global/local diversity {:.2}/{:.2}, foot skate {:.3}, speed ratio {:.3}, root drift {:.3}",
            sums[0] * 100.0,
            sums[1],
            sums[2],
            sums[3],
            sums[4],
            sums[5]
        ));
    }
    rows.join("; ")
}

/// `tune [preset=balanced] hidden=64,128,128 iterations=150 critic=2 lr=1e-4 [clip=FILE]`: one
/// training and its quality.
fn tune(args: &[String]) {
    let mut config = Config::preset(Preset::Fast);
    let mut clip = "cmu_12_01_walk_pybvh.bvh".to_string();
    for arg in args {
        let (key, value) = arg.split_once('=').expect("key=value");
        match key {
            "preset" => config = Config::preset(Preset::parse(value).expect("fast, balanced or quality")),
            "hidden" => config.hidden = value.split(',').map(|v| v.parse().unwrap()).collect(),
            "iterations" => config.iterations = value.parse().unwrap(),
            "critic" => config.critic_steps = value.parse().unwrap(),
            "lr" => config.learning_rate = value.parse().unwrap(),
            "clip" => clip = value.to_string(),
            _ => panic!("unknown setting {key}"),
        }
    }
    let Some(motion) = load(&clip) else { return };
    let prepared = Prepared::new(&motion, FeatureOptions::default()).unwrap();
    let flex = Device::flex();
    let (model, wall, cpu) = full_training(&prepared, config.clone(), &flex);
    println!(
        "{clip} {:?} it {} critic {} lr {}: {wall:.1} s wall, {cpu:.1} s CPU; rec RMSE {:.4}; {}",
        config.hidden,
        config.iterations,
        config.critic_steps,
        config.learning_rate,
        reconstruction_rmse(&model, &flex),
        quality(&model, &motion, 8)
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    if args.first().map(String::as_str) == Some("tune") {
        return tune(&args[1..]);
    }
    let quick = args.iter().any(|a| a == "quick");
    let Some(walk) = load("cmu_12_01_walk_pybvh.bvh") else { return };
    let walk = Prepared::new(&walk, FeatureOptions::default()).unwrap();
    println!(
        "walk: {} frames × {} channels at {:.0} fps",
        walk.features.frames,
        walk.features.layout.channels,
        walk.features.template.fps()
    );
    let flex = Device::flex();
    let wgpu = motif_gan::device::wgpu().map(|gpu| {
        println!("wgpu adapter: {}", gpu.adapter);
        gpu.device
    });
    let per_preset = |name: &str, device: &Device| {
        for preset in [Preset::Fast, Preset::Balanced, Preset::Quality] {
            let levels = per_level(&walk, preset, device, 5);
            let row: Vec<String> = levels.iter().map(|(len, s)| format!("{len}f {:.1}", 1.0 / s)).collect();
            println!("{preset:>8} {name}: it/s per level: {}", row.join(", "));
        }
    };
    per_preset("flex", &flex);
    if quick {
        return;
    }
    for clip in ["cmu_12_01_walk_pybvh.bvh", "rokoko_jesse_dance.bvh"] {
        let Some(original) = load(clip) else { continue };
        let prepared = Prepared::new(&original, FeatureOptions::default()).unwrap();
        let (model, wall, cpu) = full_training(&prepared, Config::preset(Preset::Balanced), &flex);
        println!(
            "balanced training on flex, {clip} ({} frames at 30 fps): {wall:.1} s wall, {cpu:.1} s CPU; reconstruction RMSE {:.4} (normalised; level-0 amplitude {:.3}); {}",
            prepared.features.frames,
            reconstruction_rmse(&model, &flex),
            model.gan.amplitudes[0],
            quality(&model, &original, 8)
        );
        let frames = 1000;
        let start = Instant::now();
        let out = model
            .generate(&flex, frames.min(model.input_frames() * 8), &GenerateOptions { foot_fix: false, ..Default::default() })
            .unwrap();
        let per_1000 = start.elapsed().as_secs_f64() * 1000.0 / out.frames() as f64;
        let contacts: Vec<bool> = (0..out.frames() * model.features.layout.feet.len()).map(|i| (i / 7) % 3 != 0).collect();
        let mut fixed = out.clone();
        let start = Instant::now();
        let feet = &model.features.layout.feet;
        fix_foot_skate(&mut fixed, feet, &contacts, &Ground::of(&model.features.template, feet));
        let fix = start.elapsed().as_secs_f64() * 1000.0;
        println!("  generation: {per_1000:.2} s per 1000 frames; foot fix of {} frames: {fix:.2} ms", out.frames());
    }
    // Last: lavapipe is slow (a CPU rasteriser compiling shaders), and only a check that wgpu runs.
    if let Ok(device) = &wgpu {
        per_preset("wgpu", device);
    }
}
