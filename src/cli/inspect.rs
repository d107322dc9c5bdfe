//! `motif inspect` and `motif convert`.

use super::{Failure, read_bvh};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    pub file: PathBuf,
}

#[derive(clap::Args)]
pub struct ConvertArgs {
    pub input: PathBuf,
    #[arg(short, long)]
    pub output: PathBuf,
    /// Output frame rate (default: the input's).
    #[arg(long)]
    pub fps: Option<f64>,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let bvh = read_bvh(&args.file)?;
    println!("joints: {}", bvh.joints.len());
    Ok(())
}

pub fn convert(args: ConvertArgs) -> Result<(), Failure> {
    let bvh = read_bvh(&args.input)?;
    std::fs::write(&args.output, motif::bvh::write(&bvh)).map_err(|e| Failure::io(&args.output, e))
}
