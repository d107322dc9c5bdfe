//! Command-line front end over the same engines the web app uses.
//!
//! Each subcommand lives in its own file; errors print as one line `FILE:LINE: message`.

mod compare;
mod demo;
mod eval;
mod filmstrip;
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
    /// Draw clips as rows of stick figures over time (SVG), to see whether they move alike.
    Filmstrip(filmstrip::Args),
}

/// A failure to report as one line and a non-zero exit.
pub struct Failure(pub String);

impl Failure {
    /// `FILE:LINE: message` for a reader error.
    pub fn parse(path: &std::path::Path, error: &motif_bvh::ParseError) -> Self {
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
        Command::Filmstrip(args) => filmstrip::run(args),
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
pub fn read_bvh(path: &std::path::Path) -> Result<motif_bvh::Bvh, Failure> {
    let text = std::fs::read_to_string(path).map_err(|e| Failure::io(path, e))?;
    let bvh = motif_bvh::read(&text).map_err(|e| Failure::parse(path, &e))?;
    for warning in &bvh.warnings {
        eprintln!("{}:{}: warning: {}", path.display(), warning.line, warning.message);
    }
    Ok(bvh)
}

/// A target length: exactly one of `--frames`, `--seconds` or `--ratio`.
#[derive(clap::Args)]
#[group(required = true, multiple = false)]
pub struct Length {
    /// Target length in frames (at the input's frame rate).
    #[arg(long)]
    pub frames: Option<usize>,
    /// Target length in seconds.
    #[arg(long)]
    pub seconds: Option<f64>,
    /// Target length as a multiple of the input's.
    #[arg(long)]
    pub ratio: Option<f64>,
}

impl Length {
    /// The length in frames of `motion`'s rate.
    pub fn frames_for(&self, motion: &motif_motion::Motion) -> Result<usize, Failure> {
        match (self.frames, self.seconds, self.ratio) {
            (Some(n), _, _) => Ok(n),
            (_, Some(s), _) if s.is_finite() && s > 0.0 => Ok((s * motion.fps()).round() as usize + 1),
            (_, _, Some(r)) if r.is_finite() && r > 0.0 => Ok((r * motion.frames() as f64).round() as usize),
            _ => Err(Failure("--seconds and --ratio take a positive number".into())),
        }
    }
}
