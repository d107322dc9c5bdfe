//! `motif eval ORIGINAL RESULT...`: every metric of each result against its original, and how
//! different the results are from one another.

use super::{ConstraintArgs, Failure, read_bvh};
use motif_metrics::{
    ConstraintScores, Metrics, evaluate_shared, inter_sample_diversity, score_constraints, spans_text, uncovered,
};
use motif_motion::Motion;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// The clip the results were made from.
    pub original: PathBuf,
    /// One or more results: on the original's skeleton, or on part of it (joints matched by
    /// name, e.g. another tool's output without the finger joints; lengths rescaled).
    #[arg(required = true)]
    pub results: Vec<PathBuf>,
    /// The locks and loop the results were made with: their seams are scored too.
    #[command(flatten)]
    pub constraints: ConstraintArgs,
    /// Also score each joint (results on the original's skeleton): speed and jitter over the
    /// original's, and its largest jerk, jerkiest first. Finds the joint that jumps.
    #[arg(long)]
    pub joints: bool,
}

pub fn run(args: Args) -> Result<(), Failure> {
    let original = read_motion(&args.original)?;
    let mut results = Vec::with_capacity(args.results.len());
    for path in &args.results {
        let result = read_motion(path)?;
        let (metrics, shared) = evaluate_shared(&original, &result).map_err(|e| Failure(format!("{}: {e}", path.display())))?;
        if !(shared.missing.is_empty() && shared.extra.is_empty()) {
            eprintln!(
                "{}: scored on the {} joints it shares with {} (missing: {}; extra: {}; lengths ×{:.4})",
                path.display(),
                shared.used.len(),
                args.original.display(),
                list(&shared.missing),
                list(&shared.extra),
                shared.scale
            );
        }
        results.push((path, metrics, result));
    }
    if args.joints {
        for (path, _, result) in &results {
            print_joints(path, &original, result)?;
        }
    }
    let constraints = args.constraints.resolve(&original)?;
    let mut seams = Vec::new();
    if !constraints.is_empty() {
        for (path, _, result) in &results {
            same_tree(path, &original, result, "--lock and --loop scores")?;
            let placements =
                constraints.place(original.frames(), result.frames()).map_err(|e| Failure(format!("{}: {e}", path.display())))?;
            seams.push((path, score_constraints(&original, result, &placements, constraints.looping.is_some())));
        }
    }
    if let [(_, metrics, result)] = results.as_slice() {
        for (column, value) in Metrics::COLUMNS.iter().zip(metrics.formatted()) {
            println!("{:<18} {:>10}   {}", column.label, value, column.reading);
        }
        seams.iter().for_each(|(path, scores)| print_seams(path, scores));
        print_uncovered(&original, std::slice::from_ref(result));
        return Ok(());
    }
    println!("| result | {} |", Metrics::COLUMNS.map(|c| c.label).join(" | "));
    println!("|---|{}", "---:|".repeat(Metrics::COLUMNS.len()));
    for (path, metrics, _) in &results {
        println!("| {} | {} |", path.display(), metrics.formatted().join(" | "));
    }
    seams.iter().for_each(|(path, scores)| print_seams(path, scores));
    let samples: Vec<Motion> = results.into_iter().map(|(_, _, m)| m).collect();
    print_uncovered(&original, &samples);
    match inter_sample_diversity(&samples) {
        Some(d) => println!(
            "\ninter-sample diversity {d:.3}   mean global diversity of each result against each other one; 0 = they copy each other"
        ),
        None => println!("\ninter-sample diversity –   (results on different skeletons, or too short)"),
    }
    Ok(())
}

/// Each seam's frame change and jerk against the original's, the locked frames' error and the
/// diversity outside the locks.
fn print_seams(path: &Path, scores: &ConstraintScores) {
    println!("\nseams of {} (the original's largest frame change: {:.3} rad)", path.display(), scores.original_largest_change);
    for seam in &scores.seams {
        let place = if seam.frame == 0 { "last → first".to_string() } else { format!("at frame {}", seam.frame) };
        println!(
            "  {:<12} {:<16} change {:.3} rad ({:.0}th percentile of the original's steps)   jerk {:.1} heights/s³ ({:.0}th percentile)",
            seam.kind.name(),
            place,
            seam.change,
            seam.change_percentile,
            seam.jerk,
            seam.jerk_percentile
        );
    }
    let diversity = scores.diversity_outside.map_or("–".to_string(), |d| format!("{d:.3}"));
    println!("  locked frames off by at most {:.2e} rad; local diversity outside the locks {diversity}", scores.locked_error);
}

fn list(names: &[String]) -> String {
    if names.is_empty() { "none".into() } else { names.join(", ") }
}

/// The performance in a BVH file: a leading T-pose reference frame is not part of it.
pub fn read_motion(path: &Path) -> Result<Motion, Failure> {
    Ok(Motion::from_bvh(&read_bvh(path)?).without_reference_pose())
}

/// Refuses a result on another skeleton than the original's for `what`. The same joints in the
/// same tree is enough: a written file may round its offsets.
fn same_tree(path: &Path, original: &Motion, result: &Motion, what: &str) -> Result<(), Failure> {
    let tree = |m: &Motion| m.skeleton.joints.iter().map(|j| (j.name.clone(), j.parent)).collect::<Vec<_>>();
    match tree(result) == tree(original) {
        true => Ok(()),
        false => Err(Failure(format!("{}: {what} need a result on the original's skeleton", path.display()))),
    }
}

/// `--joints`: one row per joint of `result`, jerkiest first.
fn print_joints(path: &Path, original: &Motion, result: &Motion) -> Result<(), Failure> {
    same_tree(path, original, result, "--joints scores")?;
    let mut rows = motif_metrics::per_joint(original, result);
    rows.sort_by(|a, b| b.jitter_ratio.total_cmp(&a.jitter_ratio));
    let ratio = |v: f64| if v.is_finite() { format!("{v:.2}") } else { "–".into() };
    println!("{}: per joint, over the original's (– where the original's joint is still)", path.display());
    println!("| joint | speed | jitter | peak jerk | at frame |");
    println!("|---|---:|---:|---:|---:|");
    for row in rows {
        let name = &original.skeleton.joints[row.joint].name;
        println!(
            "| {name} | {} | {} | {} | {} |",
            ratio(row.speed_ratio),
            ratio(row.jitter_ratio),
            ratio(row.peak_ratio),
            row.peak_frame
        );
    }
    Ok(())
}

/// Which stretches of the original no result shows: coverage's figure, as moves one can look up.
fn print_uncovered(original: &Motion, results: &[Motion]) {
    let Some(spans) = uncovered(original, results) else { return };
    if spans.is_empty() {
        println!("\nevery stretch of the original shows up in a result");
    } else {
        println!("\nnot in any result: {} of the original", spans_text(&spans));
    }
}
