//! What fits: the largest buffer a training or a generation allocates, from its lengths and
//! widths, checked before the run starts. A WebGPU device refuses a binding past its limit, and
//! wasm32 has 4 GiB of memory in all; in a browser either failure can take the tab (or the engine
//! worker) with it, so a sentence up front loses nothing.

use super::nets::PAD;
use super::pyramid;
use super::{Config, Model, Prepared};

/// WebGPU's default `maxStorageBufferBindingSize`: what a browser grants unless asked for more.
pub const DEFAULT_MAX_BINDING: u64 = 128 << 20;

/// All the memory a wasm32 module can address.
pub const WASM_MEMORY: u64 = 4 << 30;

/// A training or a generation: on the CPU path they hold different numbers of buffers at once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Run {
    Training,
    Generation,
}

impl Run {
    /// Buffers of the largest size a run holds at its peak on flex (peak memory over the largest
    /// buffer, as `benches/memory.rs` measures them: the autodiff tape of both networks and the
    /// gradient penalty in training, a few layers' activations in generation), doubled for the
    /// allocator's fragmentation and the worker's copies of the clip and the result.
    fn live_buffers(self) -> u64 {
        match self {
            Run::Training => 128,
            Run::Generation => 16,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Run::Training => "a training",
            Run::Generation => "a generation",
        }
    }
}

/// What bounds the largest buffer of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// A GPU whose storage buffers hold at most this many bytes.
    Gpu(u64),
    /// burn's CPU backend compiled to wasm32: every buffer lives in the module's 4 GiB.
    Wasm,
}

impl Limit {
    /// The limit of a wgpu device with `limits`.
    pub fn gpu(limits: &burn::tensor::wgpu::wgpu::Limits) -> Limit {
        Limit::Gpu(limits.max_storage_buffer_binding_size.min(limits.max_buffer_size))
    }

    /// The most bytes one buffer of `run` may hold.
    fn bytes(self, run: Run) -> u64 {
        match self {
            Limit::Gpu(bytes) => bytes,
            Limit::Wasm => WASM_MEMORY / run.live_buffers(),
        }
    }

    fn describe(self, run: Run) -> String {
        match self {
            Limit::Gpu(bytes) => {
                format!("this GPU's {} limit on one storage buffer (WebGPU's default is 128 MiB)", mib(bytes))
            }
            Limit::Wasm => format!(
                "the {} one buffer may take when {} runs on the CPU, which keeps it within WebAssembly's 4 GiB of memory",
                mib(self.bytes(run)),
                run.name()
            ),
        }
    }
}

fn mib(bytes: u64) -> String {
    format!("{:.1} MiB", bytes as f64 / (1 << 20) as f64)
}

/// Bytes of the largest tensor a level of `frames` frames makes: one layer's f32 activations at
/// the widest width, with its replicate padding. Nothing is bigger: resampling is two taps per
/// frame and the convolutions (kernel 5) keep no im2col copy.
pub fn largest_buffer(frames: usize, widest: usize) -> u64 {
    4 * widest as u64 * (frames + 2 * PAD) as u64
}

/// The most frames a level of `run` may have for its largest buffer to fit `limit`.
fn largest_fitting(widest: usize, limit: Limit, run: Run) -> usize {
    (limit.bytes(run) / (4 * widest as u64)).saturating_sub(2 * PAD as u64) as usize
}

/// Refuses `what` (e.g. "training on this clip"), a `run` at `frames` frames, when its largest
/// buffer passes `limit`, saying by how much and, through `fitting` (given the most frames that
/// fit), what would fit instead.
fn check(
    (what, run): (&str, Run),
    frames: usize,
    widest: usize,
    limit: Limit,
    fitting: impl FnOnce(usize) -> String,
) -> Result<(), String> {
    let bytes = largest_buffer(frames, widest);
    if bytes <= limit.bytes(run) {
        return Ok(());
    }
    Err(format!(
        "{what} needs a {} buffer ({frames} frames × {widest} channels of 4-byte floats), past {}: {}",
        mib(bytes),
        limit.describe(run),
        fitting(largest_fitting(widest, limit, run))
    ))
}

fn widest(channels: usize, hidden: &[usize]) -> usize {
    hidden.iter().copied().chain([channels]).max().unwrap_or(channels)
}

/// The most output frames, up to `upper`, whose run (`work` of them) stays within `fits` frames;
/// `work` grows with its argument.
fn most_frames(upper: usize, fits: usize, work: impl Fn(usize) -> usize) -> usize {
    let (mut low, mut high) = (0, upper);
    while low < high {
        let mid = low + (high - low).div_ceil(2);
        if work(mid) <= fits { low = mid } else { high = mid - 1 }
    }
    low
}

/// What `fitting` says of a generation from a clip of `clip` input-rate frames.
fn fitting_output(clip: usize, most: usize) -> String {
    match most >= clip.div_ceil(4) {
        true => format!("at most {most} frames ({:.2}× the clip) fit", most as f64 / clip as f64),
        false => "no length of this clip fits: train on a shorter one".into(),
    }
}

impl Prepared {
    /// Whether training with `config` fits `limit` (its finest level is the clip at the working rate).
    pub fn check_training(&self, config: &Config, limit: Limit) -> Result<(), String> {
        let frame_time = self.features.template.frame_time;
        check(
            ("training on this clip", Run::Training),
            self.features.frames,
            widest(self.features.layout.channels, &config.hidden),
            limit,
            |fits| {
                let seconds = motif_motion::length::duration(fits, frame_time);
                format!("clips of at most {fits} frames at {:.0} fps ({seconds:.0} s) fit", 1.0 / frame_time)
            },
        )
    }

    /// Whether a generation of `frames` input-rate frames from the model that `config` trains fits,
    /// checked before training: the pyramid it builds is known from the clip's length.
    pub fn check_generation(&self, config: &Config, frames: usize, limit: Limit) -> Result<(), String> {
        let lengths = pyramid::level_lengths(self.features.frames, config.coarsest_ratio, config.growth);
        let layers = config.hidden.len() + 1;
        let work = |frames| pyramid::generated_frames(&lengths, layers, self.working_frames(frames));
        let widest = widest(self.features.layout.channels, &config.hidden);
        check((&format!("a result of {frames} frames"), Run::Generation), work(frames), widest, limit, |fits| {
            fitting_output(self.input_frames(), most_frames(frames, fits, work))
        })
    }
}

impl Model {
    /// Whether generating `frames` input-rate frames fits `limit`.
    pub fn check_generation(&self, frames: usize, limit: Limit) -> Result<(), String> {
        let gan = &self.gan;
        let work = |frames| pyramid::generated_frames(&gan.lengths, gan.hidden.len() + 1, self.working_frames(frames));
        check(
            (&format!("a result of {frames} frames"), Run::Generation),
            work(frames),
            widest(gan.channels, &gan.hidden),
            limit,
            |fits| fitting_output(self.input_frames(), most_frames(frames, fits, work)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GPU: Limit = Limit::Gpu(DEFAULT_MAX_BINDING);

    #[test]
    fn the_largest_buffer_is_refused_one_frame_past_the_limit() {
        // 193 channels (the CMU walk's features): 128 MiB holds 173 857 padded frames of them.
        let widest = 193;
        let fits = largest_fitting(widest, GPU, Run::Generation);
        assert_eq!(fits, (DEFAULT_MAX_BINDING / (4 * 193)) as usize - 2 * PAD);
        assert_eq!(largest_fitting(widest, GPU, Run::Training), fits, "a GPU's limit is on one buffer");
        assert!(largest_buffer(fits, widest) <= DEFAULT_MAX_BINDING && largest_buffer(fits + 1, widest) > DEFAULT_MAX_BINDING);
        let fitting = |n: usize| format!("{n} fit");
        assert_eq!(check(("8×", Run::Generation), fits, widest, GPU, fitting), Ok(()));
        let refused = check(("8×", Run::Generation), fits + 1, widest, GPU, fitting).unwrap_err();
        assert!(refused.starts_with(&format!("8× needs a 128.0 MiB buffer ({} frames × 193 channels", fits + 1)), "{refused}");
        assert!(refused.contains("this GPU's 128.0 MiB limit") && refused.ends_with(&format!(": {fits} fit")), "{refused}");
        // The hidden width counts where it is the widest.
        assert_eq!(super::widest(8, &[64, 128, 128]), 128);
        assert_eq!(super::widest(193, &[64, 128, 128]), 193);
    }

    #[test]
    fn the_cpu_path_in_a_browser_is_held_to_a_share_of_wasm_memory() {
        // The GPU's rule, with the budget that keeps every buffer a run holds within 4 GiB.
        let widest = 193;
        for run in [Run::Training, Run::Generation] {
            let bytes = Limit::Wasm.bytes(run);
            assert_eq!(bytes * run.live_buffers(), WASM_MEMORY);
            let fits = largest_fitting(widest, Limit::Wasm, run);
            assert!(largest_buffer(fits, widest) <= bytes && largest_buffer(fits + 1, widest) > bytes);
            assert_eq!(check(("it", run), fits, widest, Limit::Wasm, |n| format!("{n} fit")), Ok(()));
            let refused = check(("it", run), fits + 1, widest, Limit::Wasm, |n| format!("{n} fit")).unwrap_err();
            let limit = format!("the {} one buffer may take when {} runs on the CPU, which keeps it", mib(bytes), run.name());
            assert!(refused.contains(&limit) && refused.ends_with(&format!("4 GiB of memory: {fits} fit")), "{refused}");
        }
        // A generation holds fewer buffers at once than a training: longer ones fit.
        assert!(Limit::Wasm.bytes(Run::Generation) > Limit::Wasm.bytes(Run::Training));
    }

    #[test]
    fn what_fits_is_the_longest_output_whose_run_fits() {
        // A run 10 frames longer than its output (an expansion's margins), 100 frames fit.
        let work = |frames: usize| frames + 10;
        assert_eq!(most_frames(1000, 100, work), 90);
        assert_eq!(most_frames(50, 100, work), 50);
        assert_eq!(most_frames(1000, 5, work), 0);
        assert_eq!(fitting_output(40, 90), "at most 90 frames (2.25× the clip) fit");
        assert_eq!(fitting_output(40, 9), "no length of this clip fits: train on a shorter one");
    }

    #[test]
    fn the_length_said_to_fit_is_the_longest_that_does() {
        use crate::{Prepared, Preset};
        let prepared = Prepared::new(&motif_demo::fixtures::walk(400), Default::default()).unwrap();
        let config = Config::preset(Preset::Balanced);
        // A limit that 8× of the clip passes: what fits is read off the sentence, then tried.
        let limit = Limit::Gpu(largest_buffer(5 * 400, 128));
        assert_eq!(prepared.check_training(&config, limit), Ok(()));
        let refused = prepared.check_generation(&config, 8 * 400, limit).unwrap_err();
        assert!(refused.starts_with("a result of 3200 frames needs a "), "{refused}");
        let most: usize = refused.rsplit("at most ").next().and_then(|t| t.split(' ').next()?.parse().ok()).unwrap();
        assert!((4 * 400..5 * 400).contains(&most), "{refused}");
        assert_eq!(prepared.check_generation(&config, most, limit), Ok(()));
        assert!(prepared.check_generation(&config, most + 1, limit).is_err());
        // Training refused says how long a clip fits.
        let refused = prepared.check_training(&config, Limit::Gpu(largest_buffer(100, 128))).unwrap_err();
        assert!(refused.ends_with("clips of at most 100 frames at 30 fps (3 s) fit"), "{refused}");
    }
}
