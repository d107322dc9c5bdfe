//! Compare's rows: every training-free method on the clip, scored, plus the GAN's row when the
//! page asks for it.

use motif_bvh as bvh;
use motif_methods::{self as methods, Method};
use motif_metrics as metrics;
use motif_motion::Motion;
use motif_protocol::CompareRow;
use motif_protocol::clock::now_ms;

/// Runs every method and scores it, in the engine worker (motion matching alone takes hundreds of
/// ms); the rows cross to the page as BVH text and numbers.
pub fn run(original: &Motion, frames: usize, seed: u64, gan: Option<(Motion, f64)>) -> Vec<CompareRow> {
    let row = |name: &str, label: &str, motion: &Motion, millis| CompareRow {
        name: name.into(),
        label: label.into(),
        bvh: bvh::write(&motion.to_bvh()),
        millis,
        metrics: metrics::evaluate(original, motion).values(),
    };
    let mut rows: Vec<CompareRow> = Method::ALL
        .into_iter()
        .map(|method| {
            let start = now_ms();
            let motion = methods::run(method, original, frames, seed);
            row(method.name(), method.label(), &motion, now_ms() - start)
        })
        .collect();
    if let Some((motion, millis)) = gan {
        rows.push(row("gan", "Pyramid GAN (Motif)", &motion, millis));
    }
    rows
}
