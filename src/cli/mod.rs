//! Command-line front end over the same engines the web app uses.
//!
//! Each subcommand lives in its own file; errors print as one line `FILE:LINE: message`.

mod compare;
mod demo;
mod eval;
mod inspect;
pub mod resize;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "motif", version, about = "Resize a motion-capture clip with a single-clip GAN")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print a BVH file's joints, channels, frames, feet, static joints and warnings.
    Inspect(inspect::Args),
    /// Rewrite a BVH file, optionally at another frame rate.
    Convert(inspect::ConvertArgs),
    /// Train the GAN on a clip and write it at a new length.
    Resize(resize::Args),
    /// Print every quality metric of RESULT against ORIGINAL.
    Eval(eval::Args),
    /// Run every method on one clip and print a markdown table of metrics and wall times.
    Compare(compare::Args),
    /// Write the synthetic demo dance (a seeded sequence of distinct moves) as a BVH file.
    Demo(demo::Args),
}

/// A failure to report as one line and a non-zero exit.
pub struct Failure(pub String);

impl Failure {
    /// `FILE:LINE: message` for a reader error.
    pub fn parse(path: &std::path::Path, error: &motif::bvh::ParseError) -> Self {
        Failure(format!("{}:{}: {}", path.display(), error.line, error.message))
    }

    pub fn io(path: &std::path::Path, error: std::io::Error) -> Self {
        Failure(format!("{}: {}", path.display(), error))
    }
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Inspect(args) => inspect::run(args),
        Command::Convert(args) => inspect::convert(args),
        Command::Resize(args) => resize::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Demo(args) => demo::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(message)) => {
            eprintln!("{message}");
            ExitCode::FAILURE
        }
    }
}

/// Reads and parses a BVH file, printing its warnings to stderr.
pub fn read_bvh(path: &std::path::Path) -> Result<motif::bvh::Bvh, Failure> {
    let text = std::fs::read_to_string(path).map_err(|e| Failure::io(path, e))?;
    let bvh = motif::bvh::read(&text).map_err(|e| Failure::parse(path, &e))?;
    for warning in &bvh.warnings {
        eprintln!("{}:{}: warning: {}", path.display(), warning.line, warning.message);
    }
    Ok(bvh)
}

/// The target length from `--frames` or `--ratio` (exactly one is given).
pub fn target_frames(source: usize, frames: Option<usize>, ratio: Option<f64>) -> Result<usize, Failure> {
    match (frames, ratio) {
        (Some(frames), _) => Ok(frames),
        (None, Some(ratio)) if ratio.is_finite() && ratio > 0.0 => Ok((source as f64 * ratio).round() as usize),
        (None, Some(ratio)) => Err(Failure(format!("--ratio must be a positive number, got {ratio}"))),
        (None, None) => Err(Failure("give --frames N or --ratio R".into())),
    }
}
