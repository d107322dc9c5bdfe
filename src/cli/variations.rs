//! `motif resize … --variations N -o OUT.bvh`: N results with consecutive seeds (one trained
//! model), written as OUT-1.bvh … OUT-N.bvh, and a table of each one's metrics to pick from.

use super::Failure;
use super::resize::{Args, ResizeMethod, gan_generate, gan_model, other_resize};
use motif_metrics::{Metrics, evaluate, inter_sample_diversity};
use motif_motion::Motion;
use motif_motion::locks::Constraints;
use motif_protocol::variations::{ms_per_thousand_frames, seeds};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub fn run(original: &Motion, frames: usize, count: usize, args: &Args, constraints: &Constraints) -> Result<(), Failure> {
    // Refused before anything trains.
    let seeds = seeds(args.gan.seed, count).map_err(|why| Failure::flag("variations", why))?;
    let mut make: Box<dyn FnMut(u64) -> Result<Motion, Failure>> = match args.method {
        ResizeMethod::Gan => {
            let (model, device) = gan_model(original, frames, &args.gan)?;
            Box::new(move |seed| gan_generate(&model, &device, frames, seed, &args.gan, (original, constraints)))
        }
        ResizeMethod::Other(method) => Box::new(move |seed| other_resize(method, original, frames, seed, constraints)),
    };
    println!("| file | seed | ms | ms / 1000 frames | {} |", Metrics::COLUMNS.map(|c| c.label).join(" | "));
    println!("|---|---:|---:|---:|{}", "---:|".repeat(Metrics::COLUMNS.len()));
    let mut results = Vec::with_capacity(seeds.len());
    for (k, seed) in (1..).zip(seeds) {
        let start = Instant::now();
        let result = make(seed)?;
        let millis = start.elapsed().as_secs_f64() * 1e3;
        let path = numbered(&args.output, k);
        std::fs::write(&path, motif_bvh::write(&result.to_bvh())).map_err(|e| Failure::io(&path, e))?;
        let per_thousand = ms_per_thousand_frames(millis, result.frames());
        let metrics = evaluate(original, &result).formatted().join(" | ");
        println!("| {} | {seed} | {millis:.1} | {per_thousand:.1} | {metrics} |", path.display());
        results.push(result);
    }
    match inter_sample_diversity(&results) {
        Some(d) => println!("\ninter-sample diversity {d:.3}   mean global diversity of each variation against each other one"),
        None => println!("\ninter-sample diversity –   (one variation, or too short)"),
    }
    Ok(())
}

/// `out.bvh` → `out-3.bvh`: the `k`th variation's file, beside `output`.
fn numbered(output: &Path, k: usize) -> PathBuf {
    let stem = output.file_stem().map_or("out".into(), |s| s.to_string_lossy().into_owned());
    let name = match output.extension() {
        Some(extension) => format!("{stem}-{k}.{}", extension.to_string_lossy()),
        None => format!("{stem}-{k}"),
    };
    output.with_file_name(name)
}

#[cfg(test)]
mod tests {
    use super::numbered;
    use std::path::{Path, PathBuf};

    #[test]
    fn each_variation_is_numbered_beside_the_output() {
        assert_eq!(numbered(Path::new("runs/out.bvh"), 3), PathBuf::from("runs/out-3.bvh"));
        assert_eq!(numbered(Path::new("out"), 12), PathBuf::from("out-12"));
        assert_eq!(numbered(Path::new("a.b.bvh"), 1), PathBuf::from("a.b-1.bvh"));
    }
}
