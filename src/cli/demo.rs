//! `motif demo`: writes the synthetic demo dance, or a synthetic creature's walk, as a BVH file.

use super::Failure;
use motif_demo::creature::{self, Creature};
use motif_demo::{self as demo, Options};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    #[arg(short, long)]
    pub output: PathBuf,
    /// Clip length in seconds (from 4 to 600).
    #[arg(long, default_value_t = demo::DEFAULT_SECONDS, allow_negative_numbers = true)]
    pub seconds: f64,
    /// Picks the order, sides and sizes of the moves (a creature's path); the same seed gives the same clip.
    #[arg(long, default_value_t = demo::DEFAULT_SEED, allow_negative_numbers = true)]
    pub seed: u64,
    /// Instead of the dance, a creature's walk: quadruped (four legs, a walk) or hexapod (six legs, a tripod gait).
    #[arg(long, value_parser = parse_creature)]
    pub creature: Option<Creature>,
}

fn parse_creature(name: &str) -> Result<Creature, String> {
    Creature::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Creature::ALL.iter().map(|c| c.name()).collect();
        format!("unknown creature {name:?} ({})", names.join(", "))
    })
}

pub fn run(args: Args) -> Result<(), Failure> {
    let options = Options { seconds: args.seconds, seed: args.seed };
    let bad_length = |why: String| Failure::flag("seconds", why);
    let (bvh, what) = match args.creature {
        None => {
            let dance = demo::generate(&options).map_err(bad_length)?;
            let moves: Vec<&str> = dance.segments.iter().map(|s| s.kind.name()).collect();
            (dance.to_bvh(), format!("moves: {}", moves.join(", ")))
        }
        Some(kind) => {
            let walk = creature::generate(kind, &options).map_err(bad_length)?;
            (walk.to_bvh(), format!("a {} on {} legs", kind.name(), walk.legs.len()))
        }
    };
    let text = motif_bvh::write(&bvh);
    std::fs::write(&args.output, &text).map_err(|e| Failure::io(&args.output, e))?;
    println!("{}: {} frames at {} fps, {} bytes; {what}", args.output.display(), bvh.frames(), demo::FPS, text.len());
    Ok(())
}
