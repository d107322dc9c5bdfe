//! `motif resize`: train the pyramid GAN on a clip (or load a trained model) and write the clip
//! at a new length; `--method` picks a training-free method instead.

use super::eval::read_motion;
use super::{ConstraintArgs, Failure, Length};
use burn::prelude::Device;
use clap::ValueEnum;
use motif_gan::{Config, GenerateOptions, Model, Prepared, Preset, Progress, SEARCH_ROUNDS, Training};
use motif_methods::Method;
use motif_motion::Motion;
use motif_motion::features::FeatureOptions;
use motif_motion::locks::Constraints;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum DeviceArg {
    /// Pure-Rust CPU backend.
    Flex,
    /// GPU through wgpu (Vulkan, Metal or DX12).
    Wgpu,
    /// wgpu held to WebGPU's default limits (128 MiB per storage buffer): what fits the app in a
    /// browser that grants no more.
    Webgpu,
}

#[derive(clap::Args)]
pub struct Args {
    /// Input BVH file.
    pub input: PathBuf,
    #[command(flatten)]
    pub length: Length,
    /// gan (train the pyramid GAN), or a training-free method: match, resample, drop, seam.
    #[arg(long, default_value = "gan", value_parser = parse_method)]
    pub method: ResizeMethod,
    #[command(flatten)]
    pub gan: GanArgs,
    #[command(flatten)]
    pub constraints: ConstraintArgs,
    /// Output BVH file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Write N results (9 if N is left out) with the seeds --seed, --seed + 1, … (one trained
    /// model) as OUTPUT-1.bvh … OUTPUT-N.bvh, and print each one's metrics.
    #[arg(long, value_name = "N", num_args = 0..=1)]
    pub variations: Option<Option<usize>>,
}

/// The GAN engine's own options (shared with other commands that run it).
#[derive(clap::Args, Clone, Debug)]
pub struct GanArgs {
    /// Seed for the generated variation (same seed and device give the same output).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true)]
    pub seed: u64,
    /// fast, balanced (most variety), quality (2× slower: closer to the clip, less variety) or tiny (seconds, rough).
    #[arg(long, default_value = "balanced", value_parser = parse_preset)]
    pub preset: Preset,
    #[arg(long, value_enum, default_value = "flex")]
    pub device: DeviceArg,
    /// Keep the original's structure above this pyramid level (0 = free generation).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true)]
    pub keep_structure: usize,
    /// Rounds of the coverage search per second of the result (30 frames at the GAN's working
    /// rate), 0 to 64 (0 = the seed's own draw): more rounds show more of the clip's moves in
    /// each result, for a little less variety.
    #[arg(long, default_value_t = SEARCH_ROUNDS, value_parser = parse_search, allow_negative_numbers = true)]
    pub search: usize,
    /// Save the trained model here.
    #[arg(long, conflicts_with = "model")]
    pub save_model: Option<PathBuf>,
    /// Use this trained model instead of training.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// The contact joints, by name (e.g. `--feet LeftFoot,LeftToeBase`), instead of those found
    /// (see `motif inspect`); kept in a saved model.
    #[arg(long, value_delimiter = ',', conflicts_with = "model")]
    pub feet: Option<Vec<String>>,
    /// Print the pyramid (levels, lengths, noise amplitudes) and training details.
    #[arg(long)]
    pub verbose: bool,
}

/// What `--method` names: the GAN, or one of `motif_methods`.
#[derive(Clone, Copy, Debug)]
pub enum ResizeMethod {
    Gan,
    Other(Method),
}

fn parse_method(name: &str) -> Result<ResizeMethod, String> {
    if name == "gan" {
        return Ok(ResizeMethod::Gan);
    }
    Method::from_name(name).map(ResizeMethod::Other).ok_or_else(|| {
        let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        format!("unknown method {name:?} (gan, {})", names.join(", "))
    })
}

/// The most rounds per window `--search` takes: past about 16 the search finds little more.
const MAX_SEARCH: usize = 64;

fn parse_search(value: &str) -> Result<usize, String> {
    match value.parse() {
        Ok(rounds) if rounds <= MAX_SEARCH => Ok(rounds),
        _ => Err(format!("{value:?} is not a number of rounds from 0 to {MAX_SEARCH}")),
    }
}

fn parse_preset(name: &str) -> Result<Preset, String> {
    Preset::parse(name).ok_or_else(|| {
        let names: Vec<&str> = Preset::ALL.iter().map(|p| p.name()).collect();
        format!("unknown preset {name:?} ({})", names.join(", "))
    })
}

pub fn run(args: Args) -> Result<(), Failure> {
    let motion = read_motion(&args.input)?;
    let frames = args.length.frames_for(&motion)?;
    let constraints = args.constraints.resolve(&motion)?;
    if let ResizeMethod::Other(method) = args.method
        && method != Method::Match
        && !constraints.is_empty()
    {
        return Err(Failure(format!(
            "motif: --lock, --keep-ends and --loop work with --method gan or match, not {}",
            method.name()
        )));
    }
    if let Some(count) = args.variations {
        let count = count.unwrap_or(motif_protocol::variations::DEFAULT_COUNT);
        return super::variations::run(&motion, frames, count, &args, &constraints);
    }
    let out = match args.method {
        ResizeMethod::Gan => gan_resize(&motion, frames, &args.gan, &constraints)?,
        ResizeMethod::Other(method) => other_resize(method, &motion, frames, args.gan.seed, &constraints)?,
    };
    let text = motif_bvh::write(&out.to_bvh());
    std::fs::write(&args.output, text).map_err(|e| Failure::io(&args.output, e))
}

/// A lock or loop the engines refused, as one line.
fn constraint_failure(why: String) -> Failure {
    Failure(format!("motif: {why}"))
}

/// Trains (or loads) a model for `motion` and generates `frames` frames with it, keeping
/// `constraints` (checked before training).
pub fn gan_resize(motion: &Motion, frames: usize, args: &GanArgs, constraints: &Constraints) -> Result<Motion, Failure> {
    constraints.place(motion.frames(), frames).map_err(constraint_failure)?;
    let (model, device) = gan_model(motion, frames, args)?;
    gan_generate(&model, &device, frames, args.seed, args, (motion, constraints))
}

/// `frames` frames from `model` with `seed` and the other generation options of `args`, keeping
/// the constraints on the clip `motion`.
pub fn gan_generate(
    model: &Model,
    device: &Device,
    frames: usize,
    seed: u64,
    args: &GanArgs,
    (motion, constraints): (&Motion, &Constraints),
) -> Result<Motion, Failure> {
    let options =
        GenerateOptions { seed, keep_structure: args.keep_structure, search: args.search, ..GenerateOptions::default() };
    if constraints.is_empty() {
        return model.generate(device, frames, &options).map_err(Failure);
    }
    model.generate_constrained(device, frames, &options, motion, constraints).map_err(constraint_failure)
}

/// A training-free method's result, keeping the constraints where it can (matching).
pub fn other_resize(
    method: Method,
    motion: &Motion,
    frames: usize,
    seed: u64,
    constraints: &Constraints,
) -> Result<Motion, Failure> {
    match method {
        Method::Match => {
            motif_methods::motion_matching_constrained(motion, frames, seed, constraints).map_err(constraint_failure)
        }
        method => Ok(motif_methods::run(method, motion, frames, seed)),
    }
}

/// Trains (or loads, and saves where asked) a model for `motion` that can generate `frames`
/// frames, and the device it runs on.
pub fn gan_model(motion: &Motion, frames: usize, args: &GanArgs) -> Result<(Model, Device), Failure> {
    // A GPU refuses a buffer past its limit: what cannot fit is refused before training.
    let gpu = match args.device {
        DeviceArg::Flex => None,
        DeviceArg::Wgpu => Some(motif_gan::device::wgpu()),
        DeviceArg::Webgpu => Some(motif_gan::device::wgpu_default_limits()),
    };
    let (device, limit) = match gpu.transpose().map_err(Failure)? {
        None => (Device::flex(), None),
        Some(gpu) => {
            if args.verbose {
                eprintln!("wgpu adapter: {}", gpu.adapter);
            }
            (gpu.device, Some(gpu.limit))
        }
    };
    let model = match &args.model {
        Some(path) => {
            let bytes = std::fs::read(path).map_err(|e| Failure::io(path, e))?;
            let model = Model::from_bytes(&bytes).map_err(|e| Failure(format!("{}: {e}", path.display())))?;
            model.check_skeleton(&motion.skeleton).map_err(|e| Failure(format!("{}: {e}", path.display())))?;
            check_structure(args.keep_structure, model.gan.generators.len())?;
            if let Some(limit) = limit {
                model.check_generation(frames, limit).map_err(too_big)?;
            }
            model
        }
        None => train(motion, (frames, limit), args, &device)?,
    };
    if let Some(path) = &args.save_model {
        std::fs::write(path, model.to_bytes()).map_err(|e| Failure::io(path, e))?;
    }
    Ok((model, device))
}

/// What does not fit the GPU ([`motif_gan::fit`]), as the one line the CLI fails with.
fn too_big(why: String) -> Failure {
    Failure(format!("motif: {why}"))
}

/// `output`: the frames to generate after, and the GPU's buffer limit if there is one.
fn train(
    motion: &Motion,
    output: (usize, Option<motif_gan::fit::Limit>),
    args: &GanArgs,
    device: &Device,
) -> Result<Model, Failure> {
    if let Some(unknown) = args.feet.iter().flatten().find(|name| motion.skeleton.find(name).is_none()) {
        return Err(Failure::flag("feet", format!("the clip has no joint named {unknown:?} (see motif inspect)")));
    }
    let options = FeatureOptions { feet: args.feet.clone(), ..FeatureOptions::default() };
    let prepared = Prepared::new(motion, options).map_err(Failure)?;
    let preset = args.preset;
    let config = Config { seed: args.seed, ..Config::preset(preset) };
    if let (frames, Some(limit)) = output {
        prepared.check_training(&config, limit).map_err(too_big)?;
        prepared.check_generation(&config, frames, limit).map_err(too_big)?;
    }
    let mut training = Training::new(prepared, config, device).map_err(|e| Failure(e.to_string()))?;
    let trainer = training.trainer();
    check_structure(args.keep_structure, trainer.lengths().len())?;
    if args.verbose {
        let f = &training.prepared().features;
        eprintln!(
            "training {} frames × {} channels at {:.1} fps, preset {preset}",
            f.frames,
            f.layout.channels,
            f.template.fps()
        );
        for (k, (len, amp)) in trainer.lengths().iter().zip(trainer.amplitudes()).enumerate() {
            eprintln!("  level {k}: {len} frames, noise amplitude {amp:.4}");
        }
    }
    let bar = std::io::stderr().is_terminal();
    while !training.is_done() {
        let p = pollster::block_on(training.step(10)).map_err(|e| Failure(e.to_string()))?;
        if bar {
            draw(&p);
        }
    }
    if bar {
        eprintln!();
    }
    let p = training.trainer().progress();
    if args.verbose {
        eprintln!("trained in {:.1} s ({} restarts)", p.elapsed_s, p.restarts);
    }
    // A retrain changes what the user gets: say so even without --verbose.
    training.notes().iter().for_each(|note| eprintln!("motif: {note}"));
    training.finish().map_err(|e| Failure(e.to_string()))
}

/// `--keep-structure` names a level of the pyramid (checked before training, not after).
fn check_structure(level: usize, levels: usize) -> Result<(), Failure> {
    motif_gan::generate::check_structure(level, levels).map_err(|why| Failure::flag("keep-structure", why))
}

fn draw(p: &Progress) {
    const WIDTH: usize = 30;
    let filled = (p.fraction * WIDTH as f64).round() as usize;
    let eta = p.eta_s.map_or("?".to_string(), |s| format!("{s:.0}s"));
    eprint!(
        "\r[{}{}] {:3.0}% level {}/{} rec {:.4} eta {eta}   ",
        "#".repeat(filled),
        ".".repeat(WIDTH - filled.min(WIDTH)),
        p.fraction * 100.0,
        (p.level + 1).min(p.levels),
        p.levels,
        p.losses.reconstruction
    );
    let _ = std::io::stderr().flush();
}
