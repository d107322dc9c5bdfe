//! Peak memory and time of training and of generation at 0.25×, 1× and 8×, on a 60-s and a 5-min
//! clip (the CMU 01_01 walk brought to 30 fps and looped), on flex and on wgpu held to WebGPU's
//! default limits (lavapipe here: its buffers are host memory, so the process's RSS counts them).
//!
//! `cargo bench --bench memory [-- seconds=60,300 devices=flex,wgpu iterations=3 long_iterations=1]`:
//! a markdown table. Each case runs in a fresh child process (this binary, `case …`), since the
//! peak RSS (`VmHWM`) only grows; "device only" is a child that opens the device and reads the
//! clip, the floor under every other row. Training uses the balanced widths with `iterations` per
//! level on flex's shortest clip and `long_iterations` on the longer clips and on wgpu (so that a
//! run of every row stays short): memory does not depend on how many, time does.

use burn::prelude::Device;
use motif_gan::{Config, GenerateOptions, Model, Prepared, Preset, Trainer};
use motif_motion::Motion;
use motif_motion::features::FeatureOptions;
use std::process::Command;
use std::time::Instant;

const RATIOS: [f64; 3] = [0.25, 1.0, 8.0];

/// Peak resident memory of this process so far, in MB.
fn peak_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kb =
        status.lines().find_map(|l| l.strip_prefix("VmHWM:")).and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok());
    kb.unwrap_or(f64::NAN) / 1024.0
}

fn open(device: &str) -> Device {
    match device {
        "flex" => Device::flex(),
        _ => motif_gan::device::wgpu_default_limits().expect("a wgpu device").device,
    }
}

/// The walk at 30 fps, looped to `seconds` (the seams jump; memory does not care).
fn clip(seconds: usize) -> Motion {
    let text = motif_testdata::text("cmu_01_01_fairmotion.bvh").expect("the shared clip");
    let walk = Motion::from_bvh(&motif_bvh::read(&text).unwrap()).resample_fps(30.0);
    let values = seconds * 30 * walk.skeleton.joints.len();
    Motion { rotations: cycle(&walk.rotations, values), translations: cycle(&walk.translations, values), ..walk }
}

fn cycle<T: Copy>(v: &[T], n: usize) -> Vec<T> {
    v.iter().copied().cycle().take(n).collect()
}

/// Where a training child leaves its model for the generation children (named by the parent).
fn model_path() -> std::path::PathBuf {
    std::env::var_os("MOTIF_BENCH_MODEL").expect("MOTIF_BENCH_MODEL").into()
}

/// One case, in this (child) process: prints `peak_mb seconds`.
fn case(what: &str, seconds: usize, device_name: &str, arg: &str) {
    let device = open(device_name);
    let motion = clip(seconds);
    let start = Instant::now();
    match what {
        "idle" => {}
        "train" => {
            let prepared = Prepared::new(&motion, FeatureOptions::default()).unwrap();
            let config = Config { iterations: arg.parse().unwrap(), ..Config::preset(Preset::Balanced) };
            let mut trainer = Trainer::new(prepared.train_data(), config, &device).unwrap();
            while !trainer.is_done() {
                pollster::block_on(trainer.step(10)).unwrap();
            }
            let model = prepared.into_model(trainer.finish().unwrap());
            std::fs::write(model_path(), model.to_bytes()).unwrap();
        }
        _ => {
            let model = Model::from_bytes(&std::fs::read(model_path()).unwrap()).unwrap();
            let frames = (motion.frames() as f64 * arg.parse::<f64>().unwrap()).round() as usize;
            let out = model.generate(&device, frames, &GenerateOptions::default()).unwrap();
            assert_eq!(out.frames(), frames);
        }
    }
    println!("{} {}", peak_mb(), start.elapsed().as_secs_f64());
}

/// Runs one case in a child; its peak MB and seconds, or why it failed.
fn child(args: &[&str], model: &std::path::Path) -> Result<(f64, f64), String> {
    let out = Command::new(std::env::current_exe().unwrap())
        .arg("case")
        .args(args)
        .env("MOTIF_BENCH_MODEL", model)
        .output()
        .map_err(|e| e.to_string())?;
    let text = String::from_utf8_lossy(&out.stdout);
    let parsed = text.lines().last().and_then(|l| l.split_once(' ')).and_then(|(a, b)| Some((a.parse().ok()?, b.parse().ok()?)));
    match (out.status.success(), parsed) {
        (true, Some(found)) => Ok(found),
        _ => {
            let err = String::from_utf8_lossy(&out.stderr);
            Err(err.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("no output").to_string())
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    if args.first().map(String::as_str) == Some("case") {
        return case(&args[1], args[2].parse().unwrap(), &args[3], args.get(4).map_or("", String::as_str));
    }
    let mut seconds = vec!["60".to_string(), "300".to_string()];
    let mut devices = vec!["flex".to_string(), "wgpu".to_string()];
    let mut iterations = "3".to_string();
    let mut long_iterations = "1".to_string();
    for arg in &args {
        let (key, value) = arg.split_once('=').expect("key=value");
        let list = || value.split(',').map(String::from).collect();
        match key {
            "seconds" => seconds = list(),
            "devices" => devices = list(),
            "iterations" => iterations = value.to_string(),
            "long_iterations" => long_iterations = value.to_string(),
            _ => panic!("unknown setting {key}"),
        }
    }
    if motif_testdata::text("cmu_01_01_fairmotion.bvh").is_none() {
        return;
    }
    if devices.iter().any(|d| d == "wgpu") && motif_gan::device::wgpu_default_limits().is_err() {
        motif_testdata::absent("a wgpu device for the wgpu rows");
        devices.retain(|d| d != "wgpu");
    }
    let shortest = seconds.iter().filter_map(|s| s.parse::<usize>().ok()).min();
    println!(
        "Training: balanced widths, {iterations} iterations per level on the {}-s clip on flex, {long_iterations} on \
         longer clips and on wgpu (peak memory does not depend on the count; time does).\n",
        shortest.unwrap_or(0)
    );
    println!("| clip | device | case | output frames | peak RSS (MB) | time (s) |");
    println!("|---|---|---|---|---|---|");
    for s in &seconds {
        let frames: usize = s.parse::<usize>().unwrap() * 30;
        for device in &devices {
            let model = std::env::temp_dir().join(format!("motif-memory-{}-{s}s-{device}.model", std::process::id()));
            let row = |case: String, output: String, args: &[&str]| {
                let cell = match child(args, &model) {
                    Ok((mb, secs)) => format!("{mb:.0} | {secs:.1}"),
                    Err(e) => format!("failed: {e} | –"),
                };
                println!("| {s} s ({frames} f at 30 fps) | {device} | {case} | {output} | {cell} |");
            };
            row("device only".into(), "–".into(), &["idle", s, device]);
            let count = if device == "flex" && s.parse().ok() == shortest { &iterations } else { &long_iterations };
            row(format!("train, balanced widths, {count} it/level"), "–".into(), &["train", s, device, count]);
            for ratio in RATIOS {
                let out = (frames as f64 * ratio).round();
                row(format!("generate {ratio}×"), format!("{out}"), &["generate", s, device, &ratio.to_string()]);
            }
            let _ = std::fs::remove_file(&model);
        }
    }
}
