//! `motif demo`: writes the synthetic demo dance as a BVH file.

use super::Failure;
use motif_demo::{self as demo, Options};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    #[arg(short, long)]
    pub output: PathBuf,
    /// Clip length in seconds (from 4 to 600).
    #[arg(long, default_value_t = demo::DEFAULT_SECONDS, allow_negative_numbers = true)]
    pub seconds: f64,
    /// Picks the order, sides and sizes of the moves; the same seed gives the same clip.
    #[arg(long, default_value_t = demo::DEFAULT_SEED, allow_negative_numbers = true)]
    pub seed: u64,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let dance =
        demo::generate(&Options { seconds: args.seconds, seed: args.seed }).map_err(|why| Failure::flag("seconds", why))?;
    let text = motif_bvh::write(&dance.to_bvh());
    std::fs::write(&args.output, &text).map_err(|e| Failure::io(&args.output, e))?;
    let moves: Vec<&str> = dance.segments.iter().map(|s| s.kind.name()).collect();
    println!(
        "{}: {} frames at {} fps, {} bytes; moves: {}",
        args.output.display(),
        dance.motion.frames(),
        demo::FPS,
        text.len(),
        moves.join(", ")
    );
    Ok(())
}
