//! The coverage search: choosing a sample's coarsest noise so that the sample shows more of the
//! clip's moves.
//!
//! An independent draw leaves moves out by chance: a 2× sample that strings together 2n of a
//! non-repeating clip's n moves, each drawn on its own, misses about e⁻² of them (issue 9's notes).
//! The search redraws stretches of the coarsest noise and keeps a redraw when the coarsest level's
//! output comes closer to holding every window of the clip (GenMM's completeness term, on that
//! level only: finer levels refine it locally, so a move the coarsest level leaves out the sample
//! leaves out). The motion stays the generator's own; the search only chooses among its draws.
//!
//! A redraw is scored on the frames it can change: the coarsest generator sees [`PAD`] frames to
//! each side per layer, so the rest of its output stays as it was and only that stretch is run.

use super::generate::PinBlend;
use super::model::Gan;
use super::nets::{Net, PAD, constant, read_async};
use super::pyramid;
use super::rng::{Draws, Rng, stream};
use super::train::residual;
use burn::prelude::*;
use motif_metrics::cost::{squared_distances, window_sums};
use motif_metrics::patch::COVERAGE_WINDOW;
use motif_motion::locks::Pin;
use std::ops::Range;

/// Redraws tried together in each round of the search (one batched pass of the coarsest generator).
const CANDIDATES: usize = 8;

/// The most clip-by-output distance cells a search scores in all (a candidate scores one per clip
/// frame and kept frame): rounds beyond it are left out, so that the work of a search over a long
/// clip at 8×, which grows with the square of the length, stays bounded.
const MAX_CELLS: usize = 500_000_000;

/// The label of the search's random stream under a sample's seed.
const SEARCH_STREAM: u64 = 0x5EA2C4;

/// One sample's coarsest level: the frames it generates and the part of them the sample keeps.
pub(crate) struct Coarsest<'a> {
    pub frames: usize,
    pub kept: Range<usize>,
    pub pins: &'a [Pin],
    /// Frames of the finest output the pins are placed in.
    pub finest: usize,
}

/// A redraw of `normals` at frames `start..start + normals.len()` of the noise row.
struct Redraw {
    start: usize,
    normals: Vec<f32>,
}

/// A candidate output (pinned, channel-major), its distances to the clip and its incompleteness.
#[derive(Default)]
struct Scored {
    out: Vec<f32>,
    distances: Vec<f32>,
    cost: f32,
}

/// Where a search stands: its noise row, the coarsest level's output from it (pinned,
/// channel-major) and the distances of the clip's frames to its kept frames (clip × kept).
struct Search<'a> {
    gan: &'a Gan,
    device: &'a Device,
    /// The coarsest generator, on the device once for the whole search.
    generator: Net,
    level: &'a Coarsest<'a>,
    /// The clip at the coarsest level's length, frame-major.
    real: Vec<f32>,
    window: usize,
    blend: Option<PinBlend>,
    row: Vec<f32>,
    out: Vec<f32>,
    distances: Vec<f32>,
}

impl Gan {
    /// The coarsest noise row (one standard normal per frame, repeated on every channel when
    /// used) after the coverage search from the seed's own draw: `rounds_per_window` rounds for
    /// each coverage window the sample keeps, up to [`MAX_CELLS`]. Each round redraws one
    /// window's stretch in each of [`CANDIDATES`] copies of the row and keeps the best redraw
    /// that leaves less of the clip out, then each next best that still does, taken with those
    /// kept, and lies far enough from them for the outputs to add up exactly.
    pub(crate) async fn searched_noise(
        &self,
        device: &Device,
        level: &Coarsest<'_>,
        seed: u64,
        rounds_per_window: usize,
    ) -> Result<Vec<f32>, String> {
        let row = Rng::new(seed).normals(level.frames);
        let window = self.coverage_window();
        if rounds_per_window == 0 || level.kept.len() < window || level.frames < window {
            return Ok(row);
        }
        let mut search = Search::start(self, device, level, row).await?;
        let mut best = search.incompleteness(&search.distances);
        let mut rng = stream(seed, SEARCH_STREAM);
        let cells = CANDIDATES * search.real_frames() * level.kept.len();
        let rounds = (rounds_per_window * level.kept.len().div_ceil(window)).min(MAX_CELLS / cells);
        for _ in 0..rounds {
            let redraws: Vec<Redraw> = (0..CANDIDATES)
                .map(|_| {
                    // `unit` is below 1 in f64 but may round up to 1 as f32: clamp to the last start.
                    let start = ((rng.unit() * (level.frames - window + 1) as f32) as usize).min(level.frames - window);
                    Redraw { start, normals: rng.normals(window) }
                })
                .collect();
            let mut scored = search.score(&redraws).await?;
            let mut improving: Vec<usize> = (0..CANDIDATES).filter(|&i| scored[i].cost < best).collect();
            improving.sort_by(|&a, &b| scored[a].cost.total_cmp(&scored[b].cost));
            // The best redraw, then each next one far enough from those taken for their outputs
            // to add up exactly, while together they leave less out.
            let mut taken: Vec<usize> = Vec::new();
            for i in improving {
                if !taken.iter().all(|&j| search.apart(&redraws[i], &redraws[j])) {
                    continue;
                }
                let candidate = if taken.is_empty() {
                    std::mem::take(&mut scored[i])
                } else {
                    search.evaluate(search.spliced(search.changed(&redraws[i]), &scored[i].out, 0, level.frames))
                };
                if candidate.cost < best {
                    best = candidate.cost;
                    search.accept(&redraws[i], candidate);
                    taken.push(i);
                }
            }
        }
        Ok(search.row)
    }

    /// The coverage window at the coarsest level's rate.
    fn coverage_window(&self) -> usize {
        let scaled = COVERAGE_WINDOW as f64 * self.lengths[0] as f64 / self.frames() as f64;
        (scaled.round() as usize).clamp(2, self.lengths[0])
    }

    /// How far the coarsest generator sees to each side: an output frame depends on the input
    /// frames within this many of it.
    fn reach(&self) -> usize {
        (self.hidden.len() + 1) * PAD
    }
}

impl<'a> Search<'a> {
    async fn start(gan: &'a Gan, device: &'a Device, level: &'a Coarsest<'a>, row: Vec<f32>) -> Result<Search<'a>, String> {
        let (c, window) = (gan.channels, gan.coverage_window());
        let coarse = pyramid::resample(&gan.original, c, gan.frames(), gan.lengths[0]);
        let real = pyramid::to_frame_major(&coarse, gan.lengths[0], c);
        let blend = gan.pin_blend(level.pins, level.finest, level.frames);
        let generator = gan.generator(0, device);
        let mut search = Search { gan, device, generator, level, real, window, blend, row, out: vec![], distances: vec![] };
        let mut out = search.run(std::slice::from_ref(&search.row)).await?;
        search.pin(&mut out, 0..level.frames);
        let mut distances = vec![0.0; search.real_frames() * level.kept.len()];
        search.measure(&mut distances, &out, level.kept.clone());
        (search.out, search.distances) = (out, distances);
        Ok(search)
    }

    fn real_frames(&self) -> usize {
        self.real.len() / self.gan.channels
    }

    /// The coarsest generator's outputs (channel-major) for noise rows of one length.
    async fn run(&self, rows: &[Vec<f32>]) -> Result<Vec<f32>, String> {
        let (c, amplitude) = (self.gan.channels, self.gan.amplitudes[0]);
        let frames = rows[0].len();
        let values: Vec<f32> =
            rows.iter().flat_map(|row| row.iter().map(|v| v * amplitude).collect::<Vec<_>>().repeat(c)).collect();
        let noise = constant::<3, Float>(TensorData::new(values, [rows.len(), c, frames]), self.device);
        read_async(residual(&self.generator, noise, None)).await
    }

    /// Applies the level's pins to `frames` of `out` (channel-major, the whole level).
    fn pin(&self, out: &mut [f32], frames: Range<usize>) {
        let Some(PinBlend { keep, values }) = &self.blend else { return };
        let n = self.level.frames;
        for channel in 0..self.gan.channels {
            for t in frames.clone() {
                let i = channel * n + t;
                out[i] = out[i] * keep[t] + values[i];
            }
        }
    }

    /// Refreshes the columns of `distances` for the kept frames among `frames` of `out`.
    fn measure(&self, distances: &mut [f32], out: &[f32], frames: Range<usize>) {
        let (c, n, kept) = (self.gan.channels, self.level.frames, &self.level.kept);
        let frames = frames.start.max(kept.start)..frames.end.min(kept.end);
        if frames.is_empty() {
            return;
        }
        let columns: Vec<f32> = frames.clone().flat_map(|t| (0..c).map(move |channel| out[channel * n + t])).collect();
        let fresh = squared_distances(&self.real, &columns, c);
        let width = kept.len();
        for (row, fresh) in distances.chunks_exact_mut(width).zip(fresh.chunks_exact(frames.len())) {
            for (d, &f) in row[frames.start - kept.start..frames.end - kept.start].iter_mut().zip(fresh) {
                *d = f.sqrt();
            }
        }
    }

    /// How much of the clip the kept output leaves out: the mean over the clip's windows of the
    /// cost per frame of the nearest window of the output.
    fn incompleteness(&self, distances: &[f32]) -> f32 {
        let (real, kept, w) = (self.real_frames(), self.level.kept.len(), self.window);
        let sums = window_sums(distances, real, kept, w);
        let nearest = sums.chunks_exact(kept - w + 1).map(|row| row.iter().copied().fold(f32::INFINITY, f32::min));
        nearest.sum::<f32>() / (real - w + 1) as f32 / w as f32
    }

    /// The output frames a redraw can change: its stretch and the generator's reach around it.
    fn changed(&self, redraw: &Redraw) -> Range<usize> {
        let reach = self.gan.reach();
        redraw.start.saturating_sub(reach)..(redraw.start + redraw.normals.len() + reach).min(self.level.frames)
    }

    /// Whether two redraws are far enough apart that neither's changed frames see the other's
    /// stretch, so that their outputs add up exactly.
    fn apart(&self, a: &Redraw, b: &Redraw) -> bool {
        let gap = 2 * self.gan.reach();
        a.start + a.normals.len() + gap <= b.start || b.start + b.normals.len() + gap <= a.start
    }

    /// Each redraw's output, distances and incompleteness, from one batched pass over the
    /// stretches they can change.
    async fn score(&self, redraws: &[Redraw]) -> Result<Vec<Scored>, String> {
        let (n, reach, w) = (self.level.frames, self.gan.reach(), self.window);
        let length = n.min(w + 4 * reach);
        let crop = |r: &Redraw| r.start.saturating_sub(2 * reach).min(n - length);
        let rows: Vec<Vec<f32>> = redraws
            .iter()
            .map(|r| {
                let mut row = self.row.clone();
                row[r.start..r.start + w].copy_from_slice(&r.normals);
                row[crop(r)..crop(r) + length].to_vec()
            })
            .collect();
        let outputs = self.run(&rows).await?;
        let c = self.gan.channels;
        Ok(redraws
            .iter()
            .zip(outputs.chunks_exact(c * length))
            .map(|(r, cropped)| {
                let (mut out, changed) = self.spliced(self.changed(r), cropped, crop(r), length);
                self.pin(&mut out, changed.clone());
                self.evaluate((out, changed))
            })
            .collect())
    }

    /// The current output with frames `changed` taken from `source`, `length` frames of the
    /// level from frame `offset` on (channel-major); and those frames.
    fn spliced(&self, changed: Range<usize>, source: &[f32], offset: usize, length: usize) -> (Vec<f32>, Range<usize>) {
        let n = self.level.frames;
        let mut out = self.out.clone();
        for channel in 0..self.gan.channels {
            let from = &source[channel * length + changed.start - offset..][..changed.len()];
            out[channel * n + changed.start..][..changed.len()].copy_from_slice(from);
        }
        (out, changed)
    }

    /// An output that differs from the current one only at frames `changed`, scored.
    fn evaluate(&self, (out, changed): (Vec<f32>, Range<usize>)) -> Scored {
        let mut distances = self.distances.clone();
        self.measure(&mut distances, &out, changed);
        let cost = self.incompleteness(&distances);
        Scored { out, distances, cost }
    }

    fn accept(&mut self, redraw: &Redraw, scored: Scored) {
        self.row[redraw.start..redraw.start + redraw.normals.len()].copy_from_slice(&redraw.normals);
        (self.out, self.distances) = (scored.out, scored.distances);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Config, Preset, TrainData, Trainer};

    /// A clip of three sections that move differently (slow, fast, a different shape), so that a
    /// sample can leave one out.
    fn sections(frames: usize, channels: usize) -> TrainData {
        let value = |t: usize, c: usize| {
            let (x, c) = (t as f32, c as f32);
            match 3 * t / frames {
                0 => (x * 0.1 + c).sin(),
                1 => (x * 0.45 + c).sin(),
                _ => (x * 0.2 + c).cos() * 0.5 + 0.8,
            }
        };
        let data = (0..frames).flat_map(|t| (0..channels).map(move |c| value(t, c))).collect();
        TrainData { frames, channels, data, contact: None, rotation_channels: 0 }
    }

    fn trained(config: Config, frames: usize, channels: usize) -> Gan {
        let mut trainer = Trainer::new(sections(frames, channels), config, &Device::flex()).unwrap();
        while !trainer.is_done() {
            pollster::block_on(trainer.step(50)).unwrap();
        }
        trainer.finish().unwrap()
    }

    /// How much of the clip the coarsest level leaves out from `row`, run over the whole level.
    fn incompleteness(gan: &Gan, level: &Coarsest, row: &[f32]) -> f32 {
        let device = Device::flex();
        let search = pollster::block_on(Search::start(gan, &device, level, row.to_vec())).unwrap();
        search.incompleteness(&search.distances)
    }

    #[test]
    fn the_search_keeps_only_redraws_that_show_more_of_the_clip() {
        let config = Config { hidden: vec![16, 16], iterations: 60, coarsest_ratio: 0.3, ..Config::preset(Preset::Tiny) };
        let gan = trained(config, 90, 6);
        let frames = 2 * gan.lengths[0];
        let level = Coarsest { frames, kept: 0..frames, pins: &[], finest: frames };
        let mut improved = 0;
        for seed in 0..6 {
            let search = |rounds| pollster::block_on(gan.searched_noise(&Device::flex(), &level, seed, rounds)).unwrap();
            let draw = search(0);
            assert_eq!(draw, Rng::new(seed).normals(frames), "no rounds: the seed's own draw");
            let (before, after) = (incompleteness(&gan, &level, &draw), incompleteness(&gan, &level, &search(2)));
            assert!(after <= before, "seed {seed}: the search left more out ({after} > {before})");
            improved += usize::from(after < before);
        }
        assert!(improved >= 4, "the search improved only {improved} of 6 draws");
    }

    const PINS: [Pin; 1] = [Pin { source: 10.0, at: 120.0, span: 12.0 }];

    /// A small model and its coarsest level at 3× the clip, with a pin and margins cut off: where
    /// scoring only the frames a redraw can change must match running the whole level.
    fn pinned() -> (Gan, Coarsest<'static>) {
        let config = Config { hidden: vec![16, 16], iterations: 20, coarsest_ratio: 0.3, ..Config::preset(Preset::Tiny) };
        let gan = trained(config, 90, 5);
        let frames = 3 * gan.lengths[0];
        let level = Coarsest { frames, kept: 4..frames - 3, pins: &PINS, finest: 3 * 90 };
        (gan, level)
    }

    #[test]
    fn a_redraw_scored_on_the_frames_it_reaches_scores_as_the_whole_level_run_again() {
        // Redraws at both ends and inside, on a level with a pin and margins cut off: the
        // stretch the generator's reach covers must be all that changes.
        let (gan, level) = pinned();
        let (frames, window, device) = (level.frames, gan.coverage_window(), Device::flex());
        let row = Rng::new(5).normals(frames);
        let search = pollster::block_on(Search::start(&gan, &device, &level, row.clone())).unwrap();
        let mut rng = Rng::new(9);
        let redraws: Vec<Redraw> =
            [0, 3, frames / 2, frames - window].into_iter().map(|start| Redraw { start, normals: rng.normals(window) }).collect();
        let scored = pollster::block_on(search.score(&redraws)).unwrap();
        for (redraw, Scored { cost, .. }) in redraws.iter().zip(scored) {
            let mut redrawn = row.clone();
            redrawn[redraw.start..redraw.start + window].copy_from_slice(&redraw.normals);
            let whole = incompleteness(&gan, &level, &redrawn);
            assert!((cost - whole).abs() <= 1e-5 * whole, "redraw at {}: {cost} scored, {whole} run whole", redraw.start);
        }
    }

    #[test]
    fn redraws_far_enough_apart_add_up_to_the_whole_level_run_again() {
        let (gan, level) = pinned();
        let (frames, window, device) = (level.frames, gan.coverage_window(), Device::flex());
        let row = Rng::new(5).normals(frames);
        let mut search = pollster::block_on(Search::start(&gan, &device, &level, row.clone())).unwrap();
        let mut rng = Rng::new(11);
        let redraws =
            [Redraw { start: 1, normals: rng.normals(window) }, Redraw { start: frames - window, normals: rng.normals(window) }];
        assert!(search.apart(&redraws[0], &redraws[1]));
        assert!(!search.apart(&redraws[0], &Redraw { start: 1 + window, normals: vec![0.0; window] }));
        let mut scored = pollster::block_on(search.score(&redraws)).unwrap();
        let second = std::mem::take(&mut scored[1]);
        search.accept(&redraws[0], std::mem::take(&mut scored[0]));
        let merged = search.evaluate(search.spliced(search.changed(&redraws[1]), &second.out, 0, frames));
        let mut both = row.clone();
        for r in &redraws {
            both[r.start..r.start + window].copy_from_slice(&r.normals);
        }
        let whole = incompleteness(&gan, &level, &both);
        assert!((merged.cost - whole).abs() <= 1e-5 * whole, "{} merged, {whole} run whole", merged.cost);
    }

    #[test]
    fn no_rounds_leave_a_generation_as_drawn_and_some_change_it() {
        let config = Config { hidden: vec![16], iterations: 20, coarsest_ratio: 0.5, ..Config::preset(Preset::Tiny) };
        let gan = trained(config, 60, 4);
        let device = Device::flex();
        let plain = pollster::block_on(gan.generate_pinned_features(&device, 90, 3, 0, &[], 0)).unwrap();
        assert_eq!(plain, pollster::block_on(gan.generate_features(&device, 90, 3, 0)).unwrap());
        let searched = pollster::block_on(gan.generate_pinned_features(&device, 90, 3, 0, &[], 2)).unwrap();
        assert_eq!(searched.len(), plain.len());
        assert_ne!(searched, plain, "two rounds per window of the search kept none of their redraws");
    }
}
