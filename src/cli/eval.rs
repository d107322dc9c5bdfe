//! `motif eval ORIGINAL RESULT`: every metric of a result against its original.

use super::{Failure, read_bvh};
use motif_metrics::{Metrics, evaluate};
use motif_motion::Motion;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// The clip the result was made from.
    pub original: PathBuf,
    /// The resized clip, on the same skeleton.
    pub result: PathBuf,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let original = read_motion(&args.original)?;
    let result = read_motion(&args.result)?;
    if !same_skeleton(&original, &result) {
        return Err(Failure(format!(
            "{}: not on the skeleton of {} (joint names differ)",
            args.result.display(),
            args.original.display()
        )));
    }
    let metrics = evaluate(&original, &result);
    for (column, value) in Metrics::COLUMNS.iter().zip(metrics.formatted()) {
        println!("{:<18} {:>10}   {}", column.label, value, column.reading);
    }
    Ok(())
}

/// The performance in a BVH file: a leading T-pose reference frame is not part of it.
pub fn read_motion(path: &Path) -> Result<Motion, Failure> {
    Ok(Motion::from_bvh(&read_bvh(path)?).without_reference_pose())
}

fn same_skeleton(a: &Motion, b: &Motion) -> bool {
    let names = |m: &Motion| m.skeleton.joints.iter().map(|j| j.name.clone()).collect::<Vec<_>>();
    names(a) == names(b)
}
