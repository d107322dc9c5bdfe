//! `motif compare IN (--frames N | --ratio R)`: every method on one clip at one length, with all
//! metrics and wall times, as a markdown table (the teaching table).

use super::eval::read_motion;
use super::{Failure, target_frames};
use motif::methods::{Method, run as run_method};
use motif::metrics::{Metrics, evaluate};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("length").required(true).args(["frames", "ratio"])))]
pub struct Args {
    pub input: PathBuf,
    /// Target length in frames.
    #[arg(long)]
    pub frames: Option<usize>,
    /// Target length as a multiple of the input's.
    #[arg(long)]
    pub ratio: Option<f64>,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Also write each result as DIR/<input>_<method>.bvh.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let original = read_motion(&args.input)?;
    let frames = target_frames(original.frames(), args.frames, args.ratio)?;
    let stem = args.input.file_stem().map_or("clip".into(), |s| s.to_string_lossy().into_owned());
    println!(
        "{}: {} → {} frames at {:.0} fps, seed {}\n",
        args.input.display(),
        original.frames(),
        frames,
        original.fps(),
        args.seed
    );
    let header: Vec<&str> = Metrics::COLUMNS.iter().map(|c| c.label).collect();
    println!("| method | time (ms) | {} |", header.join(" | "));
    println!("|---|---:|{}", "---:|".repeat(header.len()));
    let row = |label: &str, ms: String, metrics: &Metrics| println!("| {label} | {ms} | {} |", metrics.formatted().join(" | "));
    row("original (reference)", "–".into(), &evaluate(&original, &original));
    for method in Method::ALL {
        let start = Instant::now();
        let result = run_method(method, &original, frames, args.seed);
        let ms = start.elapsed().as_secs_f64() * 1e3;
        row(method.label(), format!("{ms:.1}"), &evaluate(&original, &result));
        if let Some(dir) = &args.out {
            let path = dir.join(format!("{stem}_{}.bvh", method.name()));
            std::fs::write(&path, motif::bvh::write(&result.to_bvh())).map_err(|e| Failure::io(&path, e))?;
        }
    }
    Ok(())
}
