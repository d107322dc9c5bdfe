//! Command-line front end over the same engines the web app uses.
//!
//! Each subcommand lives in its own file; errors print as one line `FILE:LINE: message`.

mod compare;
mod demo;
mod eval;
mod export;
mod filmstrip;
mod inspect;
pub mod resize;
mod variations;

use clap::{Parser, Subcommand};
use motif_motion::length::{self, Unit};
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
    /// Write a clip as animated glTF (.glb), CSV of world joint positions per frame, or BVH.
    Export(export::Args),
    /// Run every method on one clip and print a markdown table of metrics and wall times.
    Compare(compare::Args),
    /// Write the synthetic demo dance (a seeded sequence of distinct moves), or a synthetic creature's walk, as a BVH file.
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

    /// `motif: --flag: why` for a number the command line gave.
    pub fn flag(flag: &str, why: impl std::fmt::Display) -> Self {
        Failure(format!("motif: --{flag}: {why}"))
    }
}

/// Output piped into a reader that stops early (`motif eval … | head`) meets a closed pipe, and
/// `println!` panics: stop quietly with success instead, as ripgrep does.
fn quiet_on_closed_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info.payload().downcast_ref::<String>().map_or("", String::as_str);
        if message.starts_with("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(0);
        }
        default(info)
    }));
}

pub fn main() -> ExitCode {
    quiet_on_closed_pipe();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) if !error.use_stderr() => error.exit(),
        Err(error) => {
            eprintln!("motif: {}", usage_error(&error));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Inspect(args) => inspect::run(args),
        Command::Convert(args) => inspect::convert(args),
        Command::Resize(args) => resize::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Export(args) => export::run(args),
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

/// clap's message on one line: its first paragraph (which names the flag and the value), without
/// the usage block that follows.
fn usage_error(error: &clap::Error) -> String {
    let text = error.render().to_string();
    let first = text.split("\n\n").next().unwrap_or_default();
    let line = first.split_whitespace().collect::<Vec<_>>().join(" ");
    line.strip_prefix("error: ").unwrap_or(&line).to_string()
}

/// Reads and parses a BVH file, printing its warnings to stderr. A file that does not start as
/// text is refused before the rest is read (`/dev/zero` has no end).
pub fn read_bvh(path: &std::path::Path) -> Result<motif_bvh::Bvh, Failure> {
    use std::io::Read;
    let mut file = std::fs::File::open(path).map_err(|e| Failure::io(path, e))?;
    let mut bytes = Vec::new();
    file.by_ref().take(motif_bvh::SNIFF_BYTES as u64).read_to_end(&mut bytes).map_err(|e| Failure::io(path, e))?;
    motif_bvh::sniff(&bytes).map_err(|e| Failure::parse(path, &e))?;
    file.read_to_end(&mut bytes).map_err(|e| Failure::io(path, e))?;
    let bvh = motif_bvh::read_bytes(&bytes).map_err(|e| Failure::parse(path, &e))?;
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
    #[arg(long, allow_negative_numbers = true, value_parser = whole_frames)]
    pub frames: Option<usize>,
    /// Target length in seconds (from the first frame to the last).
    #[arg(long, allow_negative_numbers = true)]
    pub seconds: Option<f64>,
    /// Target length as a multiple of the input's (0.25 to 8).
    #[arg(long, allow_negative_numbers = true)]
    pub ratio: Option<f64>,
}

fn whole_frames(text: &str) -> Result<usize, String> {
    text.parse().map_err(|_| format!("{text} is not a whole number of frames"))
}

impl Length {
    /// The length in frames of `motion`'s rate, within what the engines make (`motif_motion::length`).
    pub fn frames_for(&self, motion: &motif_motion::Motion) -> Result<usize, Failure> {
        let length = match (self.frames, self.seconds, self.ratio) {
            (Some(n), _, _) => length::Length { unit: Unit::Frames, value: n as f64 },
            (_, Some(s), _) => length::Length { unit: Unit::Seconds, value: s },
            (_, _, Some(r)) => length::Length { unit: Unit::Ratio, value: r },
            // clap's group requires one of the three.
            _ => unreachable!("no length given"),
        };
        length.frames(motion.frames(), motion.frame_time).map_err(|why| Failure::flag(length.unit.name(), why))
    }
}

/// Locked segments and loops, as `resize` and `eval` take them.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct ConstraintArgs {
    /// Keep frames START:END of the original (END exclusive) verbatim in the result; seconds with
    /// an `s` suffix (`2.5s:4s`); `@AT` places it at that frame (or second) of the result, else
    /// at the proportionally matching time. Repeatable.
    #[arg(long = "lock", value_name = "START:END[@AT]", value_parser = parse_lock)]
    pub locks: Vec<LockSpec>,
    /// Keep the clip's first and last DURATION (frames, or seconds with an `s` suffix: `1s`) at the
    /// result's start and end: a move the clip shows only there (a stop, a closing pose) is one
    /// that free generation drops.
    #[arg(long, value_name = "DURATION", value_parser = Instant::parse, conflicts_with = "looping")]
    pub keep_ends: Option<Instant>,
    /// Make the result loop: its last frame flows into its first (the root path tiles).
    #[arg(long = "loop")]
    pub looping: bool,
    /// With --loop, take out the net travel so the loop plays on the spot.
    #[arg(long, requires = "looping")]
    pub in_place: bool,
}

/// A frame, or a time in seconds, as the command line gave it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Instant {
    Frame(usize),
    Seconds(f64),
}

impl Instant {
    fn parse(text: &str) -> Result<Instant, String> {
        let bad = || format!("{text:?} is not a frame number or a time in seconds (e.g. 2.5s)");
        match text.strip_suffix('s') {
            Some(seconds) => match seconds.parse::<f64>() {
                Ok(s) if s.is_finite() && s >= 0.0 => Ok(Instant::Seconds(s)),
                _ => Err(bad()),
            },
            None => text.parse().map(Instant::Frame).map_err(|_| bad()),
        }
    }

    fn frame(self, frame_time: f64) -> usize {
        match self {
            Instant::Frame(f) => f,
            Instant::Seconds(s) => (s / frame_time).round() as usize,
        }
    }
}

/// One `--lock` value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LockSpec {
    pub start: Instant,
    pub end: Instant,
    pub at: Option<Instant>,
}

fn parse_lock(text: &str) -> Result<LockSpec, String> {
    let (range, at) = match text.split_once('@') {
        Some((range, at)) => (range, Some(Instant::parse(at)?)),
        None => (text, None),
    };
    let (start, end) = range.split_once(':').ok_or_else(|| format!("{text:?} is not START:END"))?;
    Ok(LockSpec { start: Instant::parse(start)?, end: Instant::parse(end)?, at })
}

impl ConstraintArgs {
    /// The locks in frames of `original` (and of the result for `@AT`), and the loop.
    pub fn resolve(&self, original: &motif_motion::Motion) -> Result<motif_motion::locks::Constraints, Failure> {
        use motif_motion::locks::{Constraints, Lock, Loop};
        let ft = original.frame_time;
        let mut locks: Vec<Lock> = self
            .locks
            .iter()
            .map(|l| Lock { frames: l.start.frame(ft)..l.end.frame(ft), at: l.at.map(|a| a.frame(ft)) })
            .collect();
        if let Some(ends) = self.keep_ends {
            let ends = Lock::ends(original.frames(), ends.frame(ft)).map_err(|e| Failure(format!("motif: --keep-ends: {e}")))?;
            locks.extend(ends);
        }
        let looping = self.looping.then_some(if self.in_place { Loop::InPlace } else { Loop::Tile });
        Ok(Constraints { locks, looping })
    }
}
