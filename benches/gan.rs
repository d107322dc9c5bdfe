//! GAN engine figures: iterations/s per level (flex and wgpu, per preset), full balanced training
//! wall time on flex, generation time per 1000 frames, foot-fix time.
//!
//! `cargo bench --bench gan [-- quick]`: `quick` stops after the flex iteration rates. flex runs
//! single-threaded; times are wall clock, trainings also report CPU seconds (fair under load).
//!
//! `-- wgpu [clip=FILE] [preset=balanced] [iterations=20]`: the headless runner: trains on wgpu
//! (a real GPU where there is one) and prints per level iterations/s and what one iteration asks
//! of the device. `-- counts [clip=FILE] [presets=fast,balanced,quality]` prints those counts for
//! each preset, with cubecl's pool reservations too (its memory log is on, so no rates).

mod common;

use burn::prelude::Device;
use cubecl_runtime::logging::{LaunchObservation, LaunchObserver};
use motif_gan::footfix::{Ground, fix_foot_skate};
use motif_gan::nets::Transfers;
use motif_gan::{Config, GenerateOptions, Model, Prepared, Preset, Trainer};
use motif_motion::Motion;
use motif_motion::features::FeatureOptions;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

fn load(name: &str) -> Option<Motion> {
    let text = motif_testdata::text(name)?;
    Some(Motion::from_bvh(&motif_bvh::read(&text).expect("test clip parses")))
}

/// Compute dispatches: every kernel launch cubecl issues, told by its launch observer, and how
/// many of each kernel.
#[derive(Default)]
struct Dispatches(AtomicUsize, std::sync::Mutex<std::collections::HashMap<&'static str, usize>>);

impl LaunchObserver for Dispatches {
    fn launched(&self, kernel: &'static str) {
        self.0.fetch_add(1, Ordering::Relaxed);
        *self.1.lock().unwrap().entry(kernel).or_default() += 1;
    }
}

impl Dispatches {
    /// The `n` most launched kernels so far, shortened names, most first.
    fn most_launched(&self, n: usize) -> String {
        let mut kernels: Vec<(&str, usize)> = self.1.lock().unwrap().iter().map(|(k, v)| (*k, *v)).collect();
        kernels.sort_by_key(|&(_, count)| std::cmp::Reverse(count));
        let short = |name: &str| name.split('<').next().unwrap_or(name).rsplit("::").next().unwrap_or(name).to_string();
        kernels.iter().take(n).map(|(k, v)| format!("{} × {v}", short(k))).collect::<Vec<_>>().join(", ")
    }
}

/// Buffers cubecl's memory pools hand out (a kernel's output, an upload): its memory log at
/// `full` says "Reserved memory …" once per reservation; routed to the `log` crate, counted here.
struct Reservations(AtomicUsize);

static RESERVATIONS: Reservations = Reservations(AtomicUsize::new(0));

impl log::Log for Reservations {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.target() == "cubecl::memory"
    }

    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) && record.args().to_string().contains("Reserved memory") {
            self.0.fetch_add(1, Ordering::Relaxed);
        }
    }

    fn flush(&self) {}
}

/// Turns cubecl's memory log on into [`RESERVATIONS`]; before the first device opens, since
/// cubecl reads its configuration once.
fn count_reservations() {
    use cubecl_runtime::config::{CubeClRuntimeConfig, RuntimeConfig, memory::MemoryLogLevel};
    let mut config = CubeClRuntimeConfig::default();
    config.memory.logger.level = MemoryLogLevel::Full;
    config.memory.logger.log = Some(cubecl_environment::config::logger::LogCrateLevel::Info);
    CubeClRuntimeConfig::set(config);
    log::set_logger(&RESERVATIONS).expect("no other logger in this bench");
    log::set_max_level(log::LevelFilter::Info);
}

/// The reservation count once cubecl's logger thread has caught up with the device (0 unless
/// [`count_reservations`] turned the log on).
fn reservations_settled() -> usize {
    if log::max_level() == log::LevelFilter::Off {
        return 0;
    }
    let mut last = RESERVATIONS.0.load(Ordering::Relaxed);
    loop {
        std::thread::sleep(Duration::from_millis(50));
        let now = RESERVATIONS.0.load(Ordering::Relaxed);
        if now == last {
            return now;
        }
        last = now;
    }
}

/// One level's length and what one of its iterations took, on average over the measured window.
struct Level {
    frames: usize,
    seconds: f64,
    /// CPU seconds of the whole process (lavapipe's threads included): fairer than wall time
    /// on a loaded machine.
    cpu_seconds: f64,
    dispatches: f64,
    reservations: f64,
    transfers: [f64; 2],
    /// The losses over the window's last check: the same seed gives the same figures whatever
    /// the device runs, so they show a change of kernels left the training alone.
    losses: motif_gan::Losses,
}

/// How a level is measured: `warm` iterations first (its kernels compile), then `n`, then one
/// more that ends the level outside the window, so a level's start and end (weights read back,
/// the next level's inputs) are not counted.
struct Window {
    warm: usize,
    n: usize,
}

impl Window {
    /// Warm-up to the first loss check, and whole checks after it: the window ends on a read
    /// that waits for the device, so the GPU's work is inside it.
    fn synced(preset: Preset, n: usize) -> Window {
        let check = Config::preset(preset).check_every;
        Window { warm: check, n: n.div_ceil(check) * check }
    }
}

/// Every level's iteration figures over `window`.
fn per_level(prepared: &Prepared, preset: Preset, device: &Device, window: Window, dispatches: &Dispatches) -> Vec<Level> {
    let Window { warm, n } = window;
    // The same count at every level, so that each level's window ends where the level does.
    let config = Config { iterations: warm + n + 1, coarse_emphasis: 0.0, ..Config::preset(preset) };
    let mut trainer = Trainer::new(prepared.train_data(), config, device).unwrap();
    let lengths = trainer.lengths().to_vec();
    let mut out = vec![];
    for &frames in &lengths {
        pollster::block_on(trainer.step(warm)).unwrap();
        let (launched, reserved, moved) = (dispatches.0.load(Ordering::Relaxed), reservations_settled(), Transfers::so_far());
        let (start, cpu) = (Instant::now(), common::cpu_seconds("/proc/self/stat"));
        let losses = pollster::block_on(trainer.step(n)).unwrap().losses;
        let seconds = start.elapsed().as_secs_f64() / n as f64;
        let cpu_seconds = (common::cpu_seconds("/proc/self/stat") - cpu) / n as f64;
        let moved = Transfers::so_far().since(moved);
        let per = |count: usize| count as f64 / n as f64;
        out.push(Level {
            frames,
            seconds,
            cpu_seconds,
            dispatches: per(dispatches.0.load(Ordering::Relaxed) - launched),
            reservations: per(reservations_settled() - reserved),
            transfers: [per(moved.writes), per(moved.reads)],
            losses,
        });
        pollster::block_on(trainer.step(1)).unwrap();
    }
    out
}

/// `wgpu` and `counts`: a markdown table per preset of each level's figures per iteration.
fn on_wgpu(args: &[String], counts: bool) {
    let mut clip = "cmu_12_01_walk_pybvh.bvh".to_string();
    let mut presets = vec![if counts { Preset::Fast } else { Preset::Balanced }];
    if counts {
        presets.extend([Preset::Balanced, Preset::Quality]);
    }
    let mut iterations = 20;
    for arg in args {
        let (key, value) = arg.split_once('=').expect("key=value");
        let preset = |name: &str| Preset::parse(name).expect("fast, balanced, quality or tiny");
        match key {
            "clip" => clip = value.to_string(),
            "preset" | "presets" => presets = value.split(',').map(preset).collect(),
            "iterations" => iterations = value.parse().expect("a count"),
            _ => panic!("unknown setting {key}"),
        }
    }
    if counts {
        count_reservations();
    }
    let dispatches = Arc::new(Dispatches::default());
    let _observing = LaunchObservation::new(dispatches.clone());
    let Some(motion) = load(&clip) else { return };
    let prepared = Prepared::new(&motion, FeatureOptions::default()).unwrap();
    let gpu = motif_gan::device::wgpu().expect("a wgpu device");
    println!(
        "{clip}: {} frames × {} channels; wgpu adapter: {}; burn fusion {}",
        prepared.features.frames,
        prepared.features.layout.channels,
        gpu.adapter,
        if cfg!(feature = "fusion") { "on" } else { "off" }
    );
    for preset in presets {
        let levels = per_level(&prepared, preset, &gpu.device, Window::synced(preset, iterations), &dispatches);
        println!("\n{preset}, per iteration:\n");
        if counts {
            println!("| level | frames | reservations | dispatches | writes | reads |\n|---|---|---|---|---|---|");
        } else {
            println!(
                "| level | frames | it/s | CPU s/it | dispatches | writes | reads | critic | reconstruction | contact |\n|---|---|---|---|---|---|---|---|---|---|"
            );
        }
        for (k, l) in levels.iter().enumerate() {
            let [writes, reads] = l.transfers;
            let middle =
                if counts { format!("{:.0}", l.reservations) } else { format!("{:.2} | {:.2}", 1.0 / l.seconds, l.cpu_seconds) };
            let losses = if counts {
                String::new()
            } else {
                let motif_gan::Losses { critic, reconstruction, contact, .. } = l.losses;
                format!(" {critic:.4} | {reconstruction:.4} | {contact:.4} |")
            };
            println!("| {k} | {} | {middle} | {:.0} | {writes:.1} | {reads:.1} |{losses}", l.frames, l.dispatches);
        }
        if counts {
            println!("\nmost launched kernels so far: {}", dispatches.most_launched(12));
        } else {
            let total = |s: fn(&Level) -> f64| levels.iter().map(s).sum::<f64>();
            println!("\none iteration at every level: {:.2} s wall, {:.2} s CPU", total(|l| l.seconds), total(|l| l.cpu_seconds));
        }
    }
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
    match args.first().map(String::as_str) {
        Some("tune") => return tune(&args[1..]),
        Some(mode @ ("wgpu" | "counts")) => return on_wgpu(&args[1..], mode == "counts"),
        _ => {}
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
            let levels = per_level(&walk, preset, device, Window { warm: 1, n: 5 }, &Dispatches::default());
            let row: Vec<String> = levels.iter().map(|l| format!("{}f {:.1}", l.frames, 1.0 / l.seconds)).collect();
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
