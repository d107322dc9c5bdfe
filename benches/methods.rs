//! Wall time of every length-changing method and of the metrics on 1000-frame clips (native).
//!
//! `cargo bench --bench methods`. Two clips from `../shared/bvh`: the CMU 131_03 capture (31
//! joints, 120 fps, first 1000 frames: matching runs at 30 fps on 250 frames) and the first 1000
//! frames of CMU 01_01 relabelled as 30 fps, so matching works on all 1000 frames (the browser
//! target: ≤ 1 s).

use burn::tensor::{Device, Tensor, TensorData};
use motif_methods::{Method, run};
use motif_metrics::cost::dot_products;
use motif_metrics::evaluate;
use motif_motion::Motion;
use std::time::Instant;

fn clip(file: &str, frames: usize, fps: Option<f64>) -> Option<Motion> {
    let text = motif_testdata::text(file)?;
    let mut motion = Motion::from_bvh(&motif_bvh::read(&text).expect("shared BVH files parse"));
    let joints = motion.skeleton.len();
    // CMU 01_01 starts with a T-pose reference frame: not part of the motion.
    let skip = usize::from(file.starts_with("cmu_01_01"));
    motion.rotations = motion.rotations[skip * joints..(skip + frames) * joints].to_vec();
    motion.translations = motion.translations[skip * joints..(skip + frames) * joints].to_vec();
    if let Some(fps) = fps {
        motion.frame_time = 1.0 / fps;
    }
    Some(motion)
}

/// Best of `repeats` runs, in milliseconds (the machine is shared: the minimum is the signal).
fn best_ms<T>(repeats: usize, mut work: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..repeats {
        let start = Instant::now();
        let out = work();
        best = best.min(start.elapsed().as_secs_f64() * 1e3);
        last = Some(out);
    }
    (best, last.unwrap())
}

/// Motion matching's inner product at its largest level (2000 synthesis × 1000 example frames):
/// plain Rust against burn's flex backend, with the 32 projected dimensions matching uses and with
/// the ≈190 raw feature channels of a 31-joint clip.
fn kernels() {
    println!("| a·bᵀ, 2000 × 1000 frames | plain Rust (ms) | burn flex matmul + read (ms) |");
    println!("|---|---:|---:|");
    let device = Device::flex();
    for dims in [32, 190] {
        let (n, m) = (2000, 1000);
        let fill = |len: usize, k: usize| (0..len).map(|i| ((i * k) % 101) as f32 * 0.01).collect::<Vec<f32>>();
        let (a, b) = (fill(n * dims, 7), fill(m * dims, 13));
        let (plain, _) = best_ms(3, || dot_products(&a, &b, dims));
        let (burn, _) = best_ms(3, || {
            let x = Tensor::<2>::from_data(TensorData::new(a.clone(), [n, dims]), &device);
            let y = Tensor::<2>::from_data(TensorData::new(b.clone(), [m, dims]), &device);
            x.matmul(y.transpose()).into_data()
        });
        println!("| {dims} dims | {plain:.1} | {burn:.1} |");
    }
    println!();
}

fn main() {
    kernels();
    let clips = [
        ("cmu_131_03 (1000 frames, 120 fps)", clip("cmu_131_03_3dsmax_friendly.bvh", 1000, None)),
        ("cmu_01_01 (1000 frames as 30 fps)", clip("cmu_01_01_fairmotion.bvh", 1000, Some(30.0))),
    ];
    println!("| clip | method | 0.5× (ms) | 2× (ms) | metrics of the 2× result (ms) |");
    println!("|---|---|---:|---:|---:|");
    for (name, motion) in clips {
        let Some(motion) = motion else { continue };
        let n = motion.frames();
        for method in Method::ALL {
            let (short, _) = best_ms(3, || run(method, &motion, n / 2, 1));
            let (long, result) = best_ms(3, || run(method, &motion, 2 * n, 1));
            let (metrics, _) = best_ms(3, || evaluate(&motion, &result));
            println!("| {name} | {} | {short:.1} | {long:.1} | {metrics:.1} |", method.name());
        }
    }
}
