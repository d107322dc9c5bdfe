//! `motif compare IN (--frames N | --seconds S | --ratio R)`: every method on one clip at one length, the GAN
//! included, with all metrics and wall times, as a markdown table (the teaching table).

use super::eval::read_motion;
use super::resize::{GanArgs, gan_resize};
use super::{Failure, Length};
use motif_methods::{Method, run as run_method};
use motif_metrics::{Metrics, evaluate};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    pub input: PathBuf,
    #[command(flatten)]
    pub length: Length,
    /// Also write each result as DIR/<input>_<method>.bvh.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Leave the GAN out (it trains first, unless --model gives a trained one).
    #[arg(long)]
    pub no_gan: bool,
    /// The seed is every method's; the other options are the GAN's.
    #[command(flatten)]
    pub gan: GanArgs,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let original = read_motion(&args.input)?;
    let frames = args.length.frames_for(&original)?;
    let stem = args.input.file_stem().map_or("clip".into(), |s| s.to_string_lossy().into_owned());
    println!(
        "{}: {} → {} frames at {:.0} fps, seed {}\n",
        args.input.display(),
        original.frames(),
        frames,
        original.fps(),
        args.gan.seed
    );
    let header: Vec<&str> = Metrics::COLUMNS.iter().map(|c| c.label).collect();
    println!("| method | time (ms) | {} |", header.join(" | "));
    println!("|---|---:|{}", "---:|".repeat(header.len()));
    let row = |label: &str, ms: String, metrics: &Metrics| println!("| {label} | {ms} | {} |", metrics.formatted().join(" | "));
    row("original (reference)", "–".into(), &evaluate(&original, &original));
    let write = |name: &str, result: &motif_motion::Motion| match &args.out {
        Some(dir) => {
            let path = dir.join(format!("{stem}_{name}.bvh"));
            std::fs::write(&path, motif_bvh::write(&result.to_bvh())).map_err(|e| Failure::io(&path, e))
        }
        None => Ok(()),
    };
    for method in Method::ALL {
        let start = Instant::now();
        let result = run_method(method, &original, frames, args.gan.seed);
        let ms = start.elapsed().as_secs_f64() * 1e3;
        row(method.label(), format!("{ms:.1}"), &evaluate(&original, &result));
        write(method.name(), &result)?;
    }
    if !args.no_gan {
        let start = Instant::now();
        let result = gan_resize(&original, frames, &args.gan, &Default::default())?;
        let ms = start.elapsed().as_secs_f64() * 1e3;
        let label = match args.gan.model {
            Some(_) => "Pyramid GAN (trained model loaded)".to_string(),
            None => format!("Pyramid GAN ({} preset, time includes training)", args.gan.preset),
        };
        row(&label, format!("{ms:.0}"), &evaluate(&original, &result));
        write("gan", &result)?;
    }
    Ok(())
}
