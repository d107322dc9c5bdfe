//! The GAN's quality table: does it make new motion, not copies? For every clip and training
//! seed it trains on flex (one thread per job), then scores with `motif_metrics`:
//! - the model's **noise floor**: its reconstruction of the clip from z*, scored as a result (a
//!   perfect copy scores 0 diversity, so anything above the floor is what counts; its coverage
//!   tells a model that cannot fit the clip from one whose samples drop some of its moves);
//! - `samples` random samples at 2× and 0.5× as shipped (drift control and foot fix on), and at
//!   2× without them (what the post-processing changes);
//! - inter-sample diversity between the 2× samples (0 = they copy each other), and, per model,
//!   the stretches of the clip that none of them shows (`motif_metrics::uncovered`);
//! - foot skate and jitter over the original's, speed ratio (mean, and of the fastest joint), root drift.
//!
//! Means ± standard deviation over training seeds.
//!
//! Clips: the shared walk, dance, hop, jump and long (`cmu_01_01`), or the synthetic quadruped
//! and hexapod under `www/`.
//!
//! `engine=files results=DIR` scores another tool's output on the same ruler (GANimator's, from
//! `../shared/ganimator/`): `DIR/CLIP/RUN/` per trained model, holding `long-*.bvh` (2× samples as
//! shipped), `raw-*.bvh` (2× before post-processing), `short-*.bvh` (0.5×), `floor.bvh` (its
//! reconstruction of the clip) and `train_cpu_s` (a number), each optional; `DIR/CLIP/original.bvh`,
//! when there, replaces the shared clip (the same motion as the tool was given it: joints renamed, turned Y-up).
//! Results on part of the skeleton or at another scale are scored on the shared joints.
//! A list (`engine=gan,match,files`) puts every engine's rows in one table, clip by clip.
//!
//! `cargo bench --bench quality -- [clips=walk,dance,hop,jump] [seeds=5] [samples=4] [jobs=2]
//! [engine=gan,match,resample,files results=DIR] [preset=balanced,quality] [save=DIR | load=DIR] [write=DIR] [post=both|drift|fix|none] [ends=SECONDS] [pick=K] [search=ROUNDS] [trace=1] [key=value ...]`,
//! `preset` lists the GAN presets, a row each; `save` keeps each trained model as
//! `DIR/PRESET/CLIP-SEED.model`, `load` scores saved ones instead of training, `write` writes
//! each GAN model's reconstruction and samples as BVH in the files layout, `post` is the
//! post-processing of the shipped samples (drift control, foot fix), `ends` locks the clip's first
//! and last SECONDS into the shipped samples' ends, `pick` ships the best of K draws by coverage, `search` sets the coverage search's rounds, `trace` notes where each
//! level's losses ended; keys as in `Config` (critic, fresh, replay, pool, znoise=
//! sample|channel, scaling=channel|rotations, iterations, coarse (coarse_emphasis), lr, hidden=64,128,128, pace: the pace
//! check's limit, 0 = off).

mod common;

use burn::prelude::Device;
use motif_gan::{Config, GenerateOptions, Model, Prepared, Preset, ReconstructionNoise, SEARCH_ROUNDS, Scaling, Training};
use motif_methods::Method;
use motif_metrics::{Metrics, evaluate, fastest_joint, inter_sample_diversity, on_shared_joints, spans_text, uncovered};
use motif_motion::Motion;
use motif_motion::features::FeatureOptions;
use motif_motion::locks::{Constraints, Lock};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

const CLIPS: [(&str, &str); 5] = [
    ("walk", "cmu_12_01_walk_pybvh.bvh"),
    ("dance", "rokoko_jesse_dance.bvh"),
    ("hop", "cmu_131_03_3dsmax_friendly.bvh"),
    ("jump", "fair1_jumping.bvh"),
    ("long", "cmu_01_01_fairmotion.bvh"),
];
/// The synthetic creatures committed under `www/` (issue 14's quadruped and hexapod rows).
const CREATURES: [&str; 2] = ["quadruped", "hexapod"];

fn clip_text(name: &str) -> Option<String> {
    if CREATURES.contains(&name) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("www/{name}.bvh"));
        return Some(std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())));
    }
    let file = CLIPS.iter().find(|(short, _)| *short == name).map_or(name, |(_, file)| file);
    motif_testdata::text(file)
}

/// Figures of one training run, each a mean over its samples.
#[derive(Clone, Debug, Default)]
struct Run {
    /// CPU seconds of the training thread: fair when jobs share the machine.
    train_cpu_s: f64,
    floor: Scores,
    long: Scores,
    /// 2× without drift control and foot fix.
    long_raw: Scores,
    short: Scores,
    inter: f64,
    /// The pace check's retrains.
    notes: Vec<String>,
}

/// Means over samples; foot skate and jitter as multiples of the original's.
#[derive(Clone, Copy, Debug, Default)]
struct Scores {
    coverage: f64,
    global: f64,
    local: f64,
    order: f64,
    ends: f64,
    skate: f64,
    /// Skeleton heights per second: the ratio means nothing where the original's is ≈ 0.
    skate_h_s: f64,
    jitter: f64,
    speed: f64,
    /// The fastest joint's mean world speed over the same joint's in the clip.
    fastest_joint: f64,
    drift: f64,
}

impl Scores {
    const MISSING: Scores = Scores {
        coverage: f64::NAN,
        global: f64::NAN,
        local: f64::NAN,
        order: f64::NAN,
        ends: f64::NAN,
        skate: f64::NAN,
        skate_h_s: f64::NAN,
        jitter: f64::NAN,
        speed: f64::NAN,
        fastest_joint: f64::NAN,
        drift: f64::NAN,
    };
}

fn summary(original: &Motion, results: &[Motion]) -> Scores {
    if results.is_empty() {
        return Scores::MISSING;
    }
    let reference = evaluate(original, original);
    let n = results.len() as f64;
    let mut s = Scores::default();
    for result in results {
        let m: Metrics = evaluate(original, result);
        let p = m.patch;
        let value = |v: Option<f64>| v.unwrap_or(f64::NAN) / n;
        s.coverage += value(p.coverage);
        s.global += value(p.global_diversity);
        s.local += value(p.local_diversity);
        s.order += value(p.order);
        s.ends += value(p.ends);
        s.skate += ratio(m.foot_skating, reference.foot_skating) / n;
        s.skate_h_s += m.foot_skating / n;
        s.jitter += ratio(m.jitter, reference.jitter) / n;
        s.speed += m.speed_ratio / n;
        s.fastest_joint += fastest_joint(original, result).map_or(f64::NAN, |(_, r)| r) / n;
        s.drift += m.root_drift / n;
    }
    s
}

fn ratio(a: f64, b: f64) -> f64 {
    if b > 1e-9 { a / b } else { f64::NAN }
}

/// What makes the samples: the GAN trained with a config, a training-free method (its
/// "reconstruction" is the clip itself, so its floor is 0: `match`, GenMM-style motion matching,
/// or `resample`, the clip slowed down or sped up to the length, a copy at the wrong tempo), or
/// another tool whose output files are under a directory.
enum Engine {
    Gan(Preset, Config),
    Method(Method),
    Files(PathBuf),
}

impl Engine {
    fn label(&self) -> String {
        match self {
            Engine::Gan(preset, _) => format!("gan {preset}"),
            Engine::Method(method) => method.name().into(),
            Engine::Files(_) => "files".into(),
        }
    }
}

fn read_clip(path: &Path) -> Motion {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let bvh = motif_bvh::read(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Motion::from_bvh(&bvh).without_reference_pose()
}

/// The entries of `dir` that `keep` accepts, in name order (none where `dir` is missing).
fn entries(dir: &Path, keep: impl Fn(&Path) -> bool) -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> =
        std::fs::read_dir(dir).map_or(vec![], |d| d.map(|e| e.unwrap().path()).filter(|p| keep(p)).collect());
    paths.sort();
    paths
}

/// The `.bvh` files in `dir` whose names start with `prefix`.
fn files(dir: &Path, prefix: &str) -> Vec<PathBuf> {
    entries(dir, |p| p.extension().is_some_and(|e| e == "bvh") && p.file_name().unwrap().to_string_lossy().starts_with(prefix))
}

/// One model's output files (see the module's docs), each scored on the joints it shares with
/// `original`.
fn run_files(original: &Motion, dir: &Path) -> Run {
    let score = |paths: Vec<PathBuf>| -> (Scores, Vec<Motion>, Option<String>) {
        let mut pairs = paths
            .iter()
            .map(|path| on_shared_joints(original, &read_clip(path)).unwrap_or_else(|e| panic!("{}: {e}", path.display())));
        let Some((shared_original, first, _)) = pairs.next() else { return (Scores::MISSING, vec![], None) };
        let results: Vec<Motion> = std::iter::once(first).chain(pairs.map(|(_, result, _)| result)).collect();
        let note = uncovered_note(&shared_original, &results);
        (summary(&shared_original, &results), results, note)
    };
    let (long, samples, note) = score(files(dir, "long-"));
    let train_cpu_s = std::fs::read_to_string(dir.join("train_cpu_s")).map_or(f64::NAN, |t| t.trim().parse().unwrap());
    Run {
        train_cpu_s,
        floor: score(files(dir, "floor")).0,
        long,
        long_raw: score(files(dir, "raw-")).0,
        short: score(files(dir, "short-")).0,
        inter: inter_sample_diversity(&samples).unwrap_or(f64::NAN),
        notes: note.into_iter().collect(),
    }
}

/// Which stretches of the clip none of the 2× samples shows, as a note (none when all show up).
fn uncovered_note(original: &Motion, samples: &[Motion]) -> Option<String> {
    let spans = uncovered(original, samples).filter(|spans| !spans.is_empty())?;
    Some(format!("no 2× sample shows {} of the clip", spans_text(&spans)))
}

fn run_method(original: &Motion, method: Method, seed: u64, samples: u64) -> Run {
    let frames = |r: f64| (original.frames() as f64 * r).round() as usize;
    let draw = |frames: usize| -> Vec<Motion> {
        (0..samples).map(|k| motif_methods::run(method, original, frames, seed * samples + k)).collect()
    };
    let long = draw(frames(2.0));
    Run {
        floor: summary(original, std::slice::from_ref(original)),
        long: summary(original, &long),
        long_raw: summary(original, &long),
        short: summary(original, &draw(frames(0.5))),
        inter: inter_sample_diversity(&long).unwrap_or(f64::NAN),
        notes: uncovered_note(original, &long).into_iter().collect(),
        ..Run::default()
    }
}

/// Where level `k` ended: a reconstruction error well above the level's noise amplitude
/// means it stopped before it learnt the clip.
fn level_trace(training: &Training, k: usize, losses: motif_gan::Losses) -> String {
    let trainer = training.trainer();
    format!(
        "level {k} ({} frames, {} iterations): reconstruction {:.3} against amplitude {:.3}, critic {:.2}, adversarial {:.2}",
        trainer.lengths()[k],
        trainer.iterations_at(k),
        losses.reconstruction,
        trainer.amplitudes()[k],
        losses.critic,
        losses.adversarial
    )
}

/// How models are made and sampled, besides the training config.
#[derive(Clone, Default)]
struct Setup {
    samples: u64,
    /// Where trained models are written (`save=DIR`), or read instead of training (`load=DIR`).
    save: Option<PathBuf>,
    load: Option<PathBuf>,
    /// Post-processing of the shipped samples (`post=both|drift|fix|none`): drift control, foot fix.
    post: (bool, bool),
    /// `trace=1`: each trained level's last losses against its noise amplitude, as notes.
    trace: bool,
    /// `ends=SECONDS`: the shipped samples keep the clip's first and last SECONDS, locked where
    /// they fall in proportion (the result's ends), as `motif resize --keep-ends` does.
    ends: Option<f64>,
    /// `pick=K`: each shipped sample is the one of K draws that covers most of the clip.
    pick: u64,
    /// `search=ROUNDS`: the coverage search's rounds for every sample's coarsest noise.
    search: usize,
    /// `write=DIR`: each GAN model's reconstruction and samples as BVH files, in the layout that
    /// `engine=files` reads (`DIR/PRESET/CLIP/seed-S/`), to look at or draw as filmstrips.
    write: Option<PathBuf>,
}

/// Writes `bytes` as `path`, making its folder.
fn write_file(path: &Path, bytes: impl AsRef<[u8]>) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    std::fs::write(path, bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

fn write_bvh(path: &Path, motion: &Motion) {
    write_file(path, motif_bvh::write(&motion.to_bvh()));
}

/// The locks that keep `seconds` of each end of `original`.
fn kept_ends(original: &Motion, seconds: f64) -> Constraints {
    let frames = (seconds / original.frame_time).round() as usize;
    let ends = Lock::ends(original.frames(), frames).unwrap_or_else(|e| panic!("ends={seconds}: {e}"));
    Constraints { locks: ends.into(), looping: None }
}

/// The model for `name` and `config.seed`: trained (CPU seconds, the pace check's notes) or loaded,
/// as `DIR/PRESET/CLIP-SEED.model`.
fn model(original: &Motion, name: &str, (preset, config): (Preset, Config), setup: &Setup) -> (Model, f64, Vec<String>) {
    let seed = config.seed;
    let file = |dir: &PathBuf| dir.join(preset.name()).join(format!("{name}-{seed}.model"));
    if let Some(path) = setup.load.as_ref().map(file) {
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        return (Model::from_bytes(&bytes).unwrap(), f64::NAN, vec![]);
    }
    let device = Device::flex();
    let prepared = Prepared::new(original, FeatureOptions::default()).unwrap();
    let cpu = common::cpu_seconds("/proc/thread-self/stat");
    let mut training = Training::new(prepared, config, &device).unwrap();
    let mut levels = vec![];
    let mut level = 0;
    while !training.is_done() {
        let p = pollster::block_on(training.step(training.config().check_every)).unwrap();
        // The step that ends a level reports the next one, with the ended level's last losses
        // (a retrain starts again at 0, and its rejected training's last level goes untraced).
        if setup.trace && p.level == level + 1 {
            levels.push(level_trace(&training, level, p.losses));
        }
        level = p.level;
    }
    let mut notes = training.notes();
    notes.extend(levels);
    let model: Model = training.finish().unwrap();
    let train_cpu_s = common::cpu_seconds("/proc/thread-self/stat") - cpu;
    if let Some(path) = setup.save.as_ref().map(file) {
        write_file(&path, model.to_bytes());
    }
    (model, train_cpu_s, notes)
}

fn run(original: &Motion, name: &str, gan: (Preset, Config), setup: &Setup) -> Run {
    let device = Device::flex();
    let (preset, seed) = (gan.0, gan.1.seed);
    let (model, train_cpu_s, notes) = model(original, name, gan, setup);
    let rec = pollster::block_on(model.reconstruct_async(&device)).unwrap();
    let frames = |r: f64| (original.frames() as f64 * r).round() as usize;
    let draw = |frames: usize, shipped: bool| -> Vec<Motion> {
        let (drift_control, foot_fix) = if shipped { setup.post } else { (false, false) };
        let options = |seed| GenerateOptions { seed, drift_control, foot_fix, search: setup.search, ..Default::default() };
        let ends = setup.ends.filter(|_| shipped).map(|seconds| kept_ends(original, seconds));
        let sample = |seed| match &ends {
            Some(locks) => model.generate_constrained(&device, frames, &options(seed), original, locks),
            None => model.generate(&device, frames, &options(seed)),
        };
        let pick = if shipped { setup.pick.max(1) } else { 1 };
        let coverage = |m: &Motion| evaluate(original, m).patch.coverage.unwrap_or(0.0);
        let best = |seed: u64| {
            let mut draws = (seed * pick..(seed + 1) * pick).map(|s| sample(s).unwrap());
            if pick == 1 {
                return draws.next().unwrap();
            }
            draws.map(|m| (coverage(&m), m)).max_by(|a, b| a.0.total_cmp(&b.0)).unwrap().1
        };
        (0..setup.samples).map(best).collect()
    };
    let (long, raw, short) = (draw(frames(2.0), true), draw(frames(2.0), false), draw(frames(0.5), true));
    if let Some(dir) = &setup.write {
        let dir = dir.join(preset.name()).join(name).join(format!("seed-{seed}"));
        write_bvh(&dir.join("floor.bvh"), &rec);
        for (prefix, motions) in [("long", &long), ("raw", &raw), ("short", &short)] {
            motions.iter().enumerate().for_each(|(k, m)| write_bvh(&dir.join(format!("{prefix}-{}.bvh", k + 1)), m));
        }
    }
    Run {
        train_cpu_s,
        floor: summary(original, std::slice::from_ref(&rec)),
        long: summary(original, &long),
        long_raw: summary(original, &raw),
        short: summary(original, &short),
        inter: inter_sample_diversity(&long).unwrap_or(f64::NAN),
        notes: notes.into_iter().chain(uncovered_note(original, &long)).collect(),
    }
}

/// The model directories under a clip's directory.
fn model_dirs(dir: &Path) -> Vec<PathBuf> {
    entries(dir, Path::is_dir)
}

/// A `key=1` or `key=true` switch.
fn flag(value: &str) -> bool {
    value == "1" || value == "true"
}

fn configure(config: &mut Config, key: &str, value: &str) {
    let number = |v: &str| v.parse::<f64>().unwrap_or_else(|_| panic!("{key}={v}: not a number"));
    match key {
        "hidden" => config.hidden = value.split(',').map(|v| v.parse().unwrap()).collect(),
        "iterations" => config.iterations = number(value) as usize,
        "coarse" => config.coarse_emphasis = number(value) as f32,
        "critic" => config.critic_steps = number(value) as usize,
        "fresh" => config.fresh_fakes = flag(value),
        "replay" => config.replay = number(value) as usize,
        "pool" => config.pool = number(value) as usize,
        "lr" => config.learning_rate = number(value),
        "pace" => config.pace_limit = number(value),
        "tempo" => config.keep_tempo = flag(value),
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
    let (mut clips, mut seeds, mut jobs) = (vec!["walk", "dance", "hop", "jump"], 5u64, 2usize);
    let mut setup = Setup { samples: 4, post: (true, true), search: SEARCH_ROUNDS, ..Setup::default() };
    let (mut engine_names, mut results_dir) = ("gan", None);
    let (mut presets, mut overrides) = (vec![Preset::Balanced], vec![]);
    for arg in &args {
        let (key, value) = arg.split_once('=').unwrap_or_else(|| panic!("{arg}: expected key=value"));
        match key {
            "clips" => clips = value.split(',').collect(),
            "seeds" => seeds = value.parse().unwrap(),
            "samples" => setup.samples = value.parse().unwrap(),
            "jobs" => jobs = value.parse().unwrap(),
            "save" => setup.save = Some(PathBuf::from(value)),
            "load" => setup.load = Some(PathBuf::from(value)),
            "write" => setup.write = Some(PathBuf::from(value)),
            "trace" => setup.trace = flag(value),
            "search" => setup.search = value.parse().unwrap_or_else(|_| panic!("search={value}: not a count")),
            "pick" => setup.pick = value.parse().unwrap_or_else(|_| panic!("pick={value}: not a count")),
            "ends" => setup.ends = Some(value.parse().unwrap_or_else(|_| panic!("ends={value}: not a number of seconds"))),
            "post" => {
                setup.post = match value {
                    "both" => (true, true),
                    "drift" => (true, false),
                    "fix" => (false, true),
                    "none" => (false, false),
                    _ => panic!("post=both|drift|fix|none"),
                }
            }
            "engine" => engine_names = value,
            "results" => results_dir = Some(PathBuf::from(value)),
            "preset" => {
                presets = value.split(',').map(|p| Preset::parse(p).unwrap_or_else(|| panic!("{p}: not a preset"))).collect()
            }
            _ => overrides.push((key, value)),
        }
    }
    // Every GAN preset's config, with the `key=value` settings applied in their order.
    let configs = presets.iter().map(|&preset| {
        let mut config = Config::preset(preset);
        overrides.iter().for_each(|(key, value)| configure(&mut config, key, value));
        (preset, config)
    });
    let engines: Vec<Engine> = engine_names
        .split(',')
        .flat_map(|name| match name {
            "gan" => configs.clone().map(|(preset, config)| Engine::Gan(preset, config)).collect(),
            "match" => vec![Engine::Method(Method::Match)],
            "resample" => vec![Engine::Method(Method::Resample)],
            "files" => vec![Engine::Files(results_dir.clone().expect("engine=files needs results=DIR"))],
            _ => panic!("engine=gan|match|resample|files, or a list of them"),
        })
        .collect();
    for engine in &engines {
        match engine {
            Engine::Gan(preset, config) => println!("gan {preset}: {config:?}"),
            Engine::Method(method) => println!("{}: {}", method.name(), method.label()),
            Engine::Files(dir) => println!("files: the files under {}", dir.display()),
        }
    }
    // One table row per clip and engine, grouped by clip.
    let mut rows: Vec<(String, &Engine, Motion)> = vec![];
    for name in &clips {
        let Some(text) = clip_text(name) else { continue };
        let shared = Motion::from_bvh(&motif_bvh::read(&text).expect("shared clip parses")).without_reference_pose();
        for engine in &engines {
            let renamed = match engine {
                Engine::Files(dir) => Some(dir.join(name).join("original.bvh")).filter(|p| p.exists()),
                _ => None,
            };
            rows.push((name.to_string(), engine, renamed.map_or_else(|| shared.clone(), |path| read_clip(&path))));
        }
    }
    type Column = (&'static str, fn(&Run) -> f64);
    let columns: [Column; 25] = [
        ("training CPU s", |r| r.train_cpu_s),
        ("floor coverage %", |r| r.floor.coverage * 100.0),
        ("floor global div.", |r| r.floor.global),
        ("floor local div.", |r| r.floor.local),
        ("floor jitter ×orig", |r| r.floor.jitter),
        ("2× coverage %", |r| r.long.coverage * 100.0),
        ("2× global div.", |r| r.long.global),
        ("2× local div.", |r| r.long.local),
        ("2× order kept", |r| r.long.order),
        ("2× ends copied", |r| r.long.ends),
        ("inter-sample", |r| r.inter),
        ("skate ×orig", |r| r.long.skate),
        ("skate h/s", |r| r.long.skate_h_s),
        ("jitter ×orig", |r| r.long.jitter),
        ("speed", |r| r.long.speed),
        ("fastest joint", |r| r.long.fastest_joint),
        ("drift", |r| r.long.drift),
        ("2× raw global div.", |r| r.long_raw.global),
        ("raw skate ×orig", |r| r.long_raw.skate),
        ("raw jitter ×orig", |r| r.long_raw.jitter),
        ("raw fastest joint", |r| r.long_raw.fastest_joint),
        ("0.5× coverage %", |r| r.short.coverage * 100.0),
        ("0.5× global div.", |r| r.short.global),
        ("0.5× order kept", |r| r.short.order),
        ("0.5× speed", |r| r.short.speed),
    ];
    // Files: one run per model directory, whatever `seeds` says.
    let runs_of = |row: usize| -> Vec<u64> {
        match rows[row].1 {
            Engine::Files(dir) => (0..model_dirs(&dir.join(&rows[row].0)).len() as u64).collect(),
            _ => (0..seeds).collect(),
        }
    };
    let work: Vec<(usize, u64)> = (0..rows.len()).flat_map(|r| runs_of(r).into_iter().map(move |s| (r, s))).collect();
    let next = AtomicUsize::new(0);
    let results = Mutex::new(vec![]);
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1) {
            scope.spawn(|| {
                while let Some(&(row, seed)) = work.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let (name, engine, motion) = &rows[row];
                    let r = match engine {
                        Engine::Gan(preset, config) => run(motion, name, (*preset, Config { seed, ..config.clone() }), &setup),
                        Engine::Method(method) => run_method(motion, *method, seed, setup.samples),
                        Engine::Files(dir) => run_files(motion, &model_dirs(&dir.join(name))[seed as usize]),
                    };
                    let cells: Vec<String> = columns.iter().map(|(label, f)| format!("{label} {:.2}", f(&r))).collect();
                    let label = engine.label();
                    println!("{name} {label} seed {seed}: {}", cells.join(", "));
                    r.notes.iter().for_each(|note| println!("  {name} {label} seed {seed}: {note}"));
                    results.lock().unwrap().push((row, r));
                }
            });
        }
    });
    let results = results.into_inner().unwrap();
    println!("\n| clip | {} |", columns.map(|c| c.0).join(" | "));
    println!("|---|{}", "---:|".repeat(columns.len()));
    for (row, (name, engine, _)) in rows.iter().enumerate() {
        let runs: Vec<&Run> = results.iter().filter(|(k, _)| *k == row).map(|(_, r)| r).collect();
        let cells = columns.map(|(_, f)| mean_sd(runs.iter().map(|r| f(r))));
        println!("| {name} · {} ({} models) | {} |", engine.label(), runs.len(), cells.join(" | "));
    }
}
