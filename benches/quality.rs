//! The GAN's quality table: does it make new motion, not copies? For every clip and training
//! seed it trains on flex (one thread per job), then scores with `motif_metrics`:
//! - the model's **noise floor**: its reconstruction of the clip from z*, scored as a result (a
//!   perfect copy scores 0 diversity, so anything above the floor is what counts);
//! - `samples` random samples at 2× and 0.5× as shipped (drift control and foot fix on), and at
//!   2× without them (what the post-processing changes);
//! - inter-sample diversity between the 2× samples (0 = they copy each other);
//! - foot skate and jitter over the original's, speed ratio, root drift.
//!
//! Means ± standard deviation over training seeds.
//!
//! `cargo bench --bench quality -- [clips=walk,dance,hop,jump] [seeds=5] [samples=4] [jobs=2]
//! [preset=balanced] [save=DIR] [key=value ...]`, `save` keeps each trained model; keys as in `Config` (critic, fresh, replay, pool, znoise=
//! sample|channel, scaling=channel|rotations, iterations, lr, hidden=64,128,128).

mod common;

use burn::prelude::Device;
use motif_gan::{Config, GenerateOptions, Model, Prepared, Preset, ReconstructionNoise, Scaling, Trainer};
use motif_metrics::{Metrics, evaluate, inter_sample_diversity};
use motif_motion::Motion;
use motif_motion::features::FeatureOptions;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

const CLIPS: [(&str, &str); 5] = [
    ("walk", "cmu_12_01_walk_pybvh.bvh"),
    ("dance", "rokoko_jesse_dance.bvh"),
    ("hop", "cmu_131_03_3dsmax_friendly.bvh"),
    ("jump", "fair1_jumping.bvh"),
    ("long", "cmu_01_01_fairmotion.bvh"),
];

/// Figures of one training run, each a mean over its samples.
#[derive(Clone, Debug, Default)]
struct Run {
    train_s: f64,
    /// CPU seconds of the training thread: fair when jobs share the machine.
    train_cpu_s: f64,
    floor: [f64; 3],
    long: [f64; 7],
    long_raw: [f64; 3],
    short: [f64; 7],
    inter: f64,
}

/// Means of coverage, global and local diversity, foot skate / original's, jitter / original's,
/// speed ratio and root drift.
fn summary(original: &Motion, results: &[Motion]) -> [f64; 7] {
    let reference = evaluate(original, original);
    let mut sums = [0.0; 7];
    for result in results {
        let m = evaluate(original, result);
        let p = m.patch;
        let values = [
            p.coverage.unwrap_or(f64::NAN),
            p.global_diversity.unwrap_or(f64::NAN),
            p.local_diversity.unwrap_or(f64::NAN),
            ratio(m.foot_skating, reference.foot_skating),
            ratio(m.jitter, reference.jitter),
            m.speed_ratio,
            m.root_drift,
        ];
        for (s, v) in sums.iter_mut().zip(values) {
            *s += v / results.len() as f64;
        }
    }
    sums
}

fn ratio(a: f64, b: f64) -> f64 {
    if b > 1e-9 { a / b } else { f64::NAN }
}

fn patch(m: &Metrics) -> [f64; 3] {
    let p = m.patch;
    [p.coverage, p.global_diversity, p.local_diversity].map(|v| v.unwrap_or(f64::NAN))
}

fn run(original: &Motion, config: Config, samples: u64, save: Option<std::path::PathBuf>) -> Run {
    let device = Device::flex();
    let prepared = Prepared::new(original, FeatureOptions::default()).unwrap();
    let (start, cpu) = (Instant::now(), common::cpu_seconds("/proc/thread-self/stat"));
    let mut trainer = Trainer::new(prepared.train_data(), config, &device).unwrap();
    while !trainer.is_done() {
        pollster::block_on(trainer.step(50)).unwrap();
    }
    let model: Model = prepared.into_model(trainer.finish().unwrap());
    if let Some(path) = save {
        std::fs::write(&path, model.to_bytes()).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    let (train_s, train_cpu_s) = (start.elapsed().as_secs_f64(), common::cpu_seconds("/proc/thread-self/stat") - cpu);
    let rec = pollster::block_on(model.reconstruct_async(&device)).unwrap();
    let frames = |r: f64| (original.frames() as f64 * r).round() as usize;
    let draw = |frames: usize, shipped: bool| -> Vec<Motion> {
        let options = |seed| GenerateOptions { seed, drift_control: shipped, foot_fix: shipped, ..Default::default() };
        (0..samples).map(|seed| model.generate(&device, frames, &options(seed)).unwrap()).collect()
    };
    let long = draw(frames(2.0), true);
    let long_raw = draw(frames(2.0), false);
    let short = draw(frames(0.5), true);
    let raw = summary(original, &long_raw);
    Run {
        train_s,
        train_cpu_s,
        floor: patch(&evaluate(original, &rec)),
        long: summary(original, &long),
        long_raw: [raw[1], raw[2], raw[3]],
        short: summary(original, &short),
        inter: inter_sample_diversity(&long).unwrap_or(f64::NAN),
    }
}

fn configure(config: &mut Config, key: &str, value: &str) {
    let number = |v: &str| v.parse::<f64>().unwrap_or_else(|_| panic!("{key}={v}: not a number"));
    match key {
        "preset" => *config = Config { seed: config.seed, ..Config::preset(Preset::parse(value).expect("a preset name")) },
        "hidden" => config.hidden = value.split(',').map(|v| v.parse().unwrap()).collect(),
        "iterations" => config.iterations = number(value) as usize,
        "critic" => config.critic_steps = number(value) as usize,
        "fresh" => config.fresh_fakes = value == "1" || value == "true",
        "replay" => config.replay = number(value) as usize,
        "pool" => config.pool = number(value) as usize,
        "lr" => config.learning_rate = number(value),
        "rec" => config.lambda_rec = number(value) as f32,
        "contact" => config.lambda_contact = number(value) as f32,
        "znoise" => {
            config.reconstruction_noise = match value {
                "sample" => ReconstructionNoise::SampleLike,
                "channel" => ReconstructionNoise::PerChannel,
                _ => panic!("znoise=sample|channel"),
            }
        }
        "scaling" => {
            config.scaling = match value {
                "channel" => Scaling::PerChannel,
                "rotations" => Scaling::SharedRotations,
                _ => panic!("scaling=channel|rotations"),
            }
        }
        _ => panic!("unknown setting {key}"),
    }
}

fn mean_sd(values: impl Iterator<Item = f64>) -> String {
    let v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return "–".into();
    }
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len().max(2) - 1) as f64).sqrt();
    format!("{mean:.2} ± {sd:.2}")
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let (mut clips, mut seeds, mut samples, mut jobs) = (vec!["walk", "dance", "hop", "jump"], 5u64, 4u64, 2usize);
    let mut save = None;
    let mut config = Config::preset(Preset::Balanced);
    for arg in &args {
        let (key, value) = arg.split_once('=').unwrap_or_else(|| panic!("{arg}: expected key=value"));
        match key {
            "clips" => clips = value.split(',').collect(),
            "seeds" => seeds = value.parse().unwrap(),
            "samples" => samples = value.parse().unwrap(),
            "jobs" => jobs = value.parse().unwrap(),
            "save" => save = Some(std::path::PathBuf::from(value)),
            _ => configure(&mut config, key, value),
        }
    }
    println!("config: {config:?}");
    let mut loaded = vec![];
    for name in &clips {
        let file = CLIPS.iter().find(|(short, _)| short == name).map_or(*name, |(_, file)| file);
        let Some(text) = motif_testdata::text(file) else { continue };
        let motion = Motion::from_bvh(&motif_bvh::read(&text).expect("shared clip parses")).without_reference_pose();
        loaded.push((name.to_string(), motion));
    }
    let work: Vec<(usize, u64)> = (0..loaded.len()).flat_map(|c| (0..seeds).map(move |s| (c, s))).collect();
    let next = AtomicUsize::new(0);
    let results = Mutex::new(vec![]);
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1) {
            scope.spawn(|| {
                while let Some(&(clip, seed)) = work.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let (name, motion) = &loaded[clip];
                    let path = save.as_ref().map(|dir| dir.join(format!("{name}-{seed}.model")));
                    let r = run(motion, Config { seed, ..config.clone() }, samples, path);
                    println!(
                        "{name} seed {seed}: {:.1} s ({:.1} s CPU); floor {:.2}/{:.2}; 2x cov {:.1}% div {:.2}/{:.2} inter {:.2} skate {:.2} jitter {:.2} speed {:.2} drift {:.2} (raw div {:.2} skate {:.2}); 0.5x cov {:.1}% div {:.2}/{:.2} speed {:.2}",
                        r.train_s, r.train_cpu_s, r.floor[1], r.floor[2], r.long[0] * 100.0, r.long[1], r.long[2], r.inter, r.long[3], r.long[4], r.long[5], r.long[6],
                        r.long_raw[0], r.long_raw[2], r.short[0] * 100.0, r.short[1], r.short[2], r.short[5]
                    );
                    results.lock().unwrap().push((clip, r));
                }
            });
        }
    });
    let results = results.into_inner().unwrap();
    println!(
        "\n| clip | training CPU s | floor global / local | 2× coverage | 2× global div. | 2× local div. | inter-sample | skate ×orig | jitter ×orig | speed | drift | 2× raw global div. | raw skate ×orig | 0.5× coverage | 0.5× global div. | 0.5× speed |"
    );
    println!("|---|{}", "---:|".repeat(15));
    for (c, (name, _)) in loaded.iter().enumerate() {
        let runs: Vec<&Run> = results.iter().filter(|(k, _)| *k == c).map(|(_, r)| r).collect();
        let col = |f: &dyn Fn(&Run) -> f64| mean_sd(runs.iter().map(|r| f(r)));
        println!(
            "| {name} ({} seeds) | {} | {} / {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            runs.len(),
            col(&|r| r.train_cpu_s),
            col(&|r| r.floor[1]),
            col(&|r| r.floor[2]),
            col(&|r| r.long[0] * 100.0),
            col(&|r| r.long[1]),
            col(&|r| r.long[2]),
            col(&|r| r.inter),
            col(&|r| r.long[3]),
            col(&|r| r.long[4]),
            col(&|r| r.long[5]),
            col(&|r| r.long[6]),
            col(&|r| r.long_raw[0]),
            col(&|r| r.long_raw[2]),
            col(&|r| r.short[0] * 100.0),
            col(&|r| r.short[1]),
            col(&|r| r.short[5]),
        );
    }
}
