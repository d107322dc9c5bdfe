//! Training settings and the presets.

use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    Fast,
    Balanced,
    Quality,
    /// A few iterations of a narrow network: the whole pipeline in seconds, for tests and a first
    /// look on a slow device. Rough by design.
    Tiny,
}

impl Preset {
    pub const ALL: [Preset; 4] = [Preset::Fast, Preset::Balanced, Preset::Quality, Preset::Tiny];

    pub fn parse(name: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.name() == name)
    }

    pub fn name(self) -> &'static str {
        match self {
            Preset::Fast => "fast",
            Preset::Balanced => "balanced",
            Preset::Quality => "quality",
            Preset::Tiny => "tiny",
        }
    }
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How z*, the fixed input that the reconstruction loss maps onto the clip, is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReconstructionNoise {
    /// Like a sample's noise (one row on every channel, at level 0's amplitude): the loss then pins
    /// the sampling map itself to the clip.
    SampleLike,
    /// Independent N(0, 1) on every channel, unscaled (GANimator): outside the sampling
    /// distribution, so samples are free to differ from the clip.
    PerChannel,
}

/// How the features are standardised before training.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scaling {
    /// Every channel to zero mean and unit spread.
    PerChannel,
    /// Zero mean per channel; one spread for all rotation channels, so near-still joints stay
    /// small next to the noise (as in GANimator's raw features); root and contacts per channel.
    SharedRotations,
}

/// The pace check's limit: healthy models stay under it and a diverged pyramid runs its toes
/// several times over it (`cargo bench --bench quality`, column "raw fastest joint", and the
/// notes it prints when the check trains again).
pub const PACE_LIMIT: f64 = 2.5;

/// The mean joint speed, against the clip's, that samples may keep without a change of noise.
pub const TEMPO_BAND: (f64, f64) = (0.9, 1.1);

/// Everything that shapes training. `Config::preset` gives the measured defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// Coarsest level length as a fraction of the clip.
    pub coarsest_ratio: f32,
    /// Length growth from one level to the next.
    pub growth: f32,
    /// Hidden widths of both networks (the generator maps C → … → C, the critic C → … → 1).
    pub hidden: Vec<usize>,
    /// Training iterations of the finest level.
    pub iterations: usize,
    /// Coarser levels train longer: level k runs `iterations × (finest length / its length)^this`
    /// (0: the same count everywhere; 1: the same work everywhere). Coarse iterations are cheap,
    /// and a coarse level that has not learnt the clip's order holds every finer level back.
    pub coarse_emphasis: f32,
    /// Critic updates per generator update.
    pub critic_steps: usize,
    /// Each critic update sees a freshly drawn fake (GANimator), not one fake shared by all.
    pub fresh_fakes: bool,
    /// Past fakes kept for the critic (GANimator's pool of 50); 0 keeps none.
    pub replay: usize,
    pub learning_rate: f64,
    pub lambda_gp: f32,
    pub lambda_rec: f32,
    pub lambda_contact: f32,
    /// Temporal coherence (the thesis's smoothness term); 0 switches it off.
    pub lambda_coherence: f32,
    /// Generator inputs from the frozen coarser levels drawn per level, reused across iterations;
    /// 0 draws a fresh one through every trained level at each iteration (GANimator).
    pub pool: usize,
    pub reconstruction_noise: ReconstructionNoise,
    pub scaling: Scaling,
    /// Losses are read back (and checked for divergence) every this many iterations.
    pub check_every: usize,
    pub seed: u64,
    /// A finished model whose samples move any joint more than this many times as fast as the clip
    /// is trained again from another seed ([`crate::training::Training`]); 0 switches the check off.
    pub pace_limit: f64,
    /// Keep the tempo: where the kept model's samples move slower or faster than the clip (mean
    /// joint speed outside [`TEMPO_BAND`]), generation's noise is scaled until they do not
    /// ([`crate::training::Training`]).
    pub keep_tempo: bool,
}

impl Config {
    /// The measured defaults (`cargo bench --bench quality`; figures in the GAN issue's notes).
    /// `balanced` keeps the most diversity. `quality` is balanced trained 100 iterations per level
    /// instead of 60: a closer reconstruction and more coverage, less diversity. It once trained as
    /// GANimator does where it differs (three critic steps on fresh fakes with a replay pool, z*
    /// drawn per channel, fresh coarser samples; the bench's `critic=`, `fresh=`, `replay=`, `pool=`
    /// and `znoise=` keys): for the same time that fitted no closer, covered less and shook the
    /// jump. Both scale the rotations as one: per channel, a near-still joint's noise is blown up to
    /// its own spread and the samples shake. `fast` keeps per-channel scales: in its 40 iterations
    /// shared ones fit the clips worse and the pace check trains again more often (the bench's
    /// `scaling=` key).
    pub fn preset(preset: Preset) -> Config {
        // Every level does the same work (coarse_emphasis 1): the coarsest, a fifth of the clip,
        // trains five times the finest's iterations. For the cost of 100 iterations at every
        // level it fits the clip far closer (the quality bench's `coarse=` key: floor, coverage).
        let (hidden, iterations, coarse_emphasis, scaling) = match preset {
            Preset::Fast => (vec![64, 128, 128], 40, 1.0, Scaling::PerChannel),
            Preset::Balanced => (vec![64, 128, 128], 60, 1.0, Scaling::SharedRotations),
            Preset::Quality => (vec![64, 128, 128], 100, 1.0, Scaling::SharedRotations),
            Preset::Tiny => (vec![16, 16], 4, 0.0, Scaling::PerChannel),
        };
        Config {
            hidden,
            iterations,
            coarse_emphasis,
            critic_steps: 1,
            learning_rate: 5e-4,
            coarsest_ratio: 0.2,
            growth: 4.0 / 3.0,
            lambda_gp: 1.0,
            lambda_rec: 50.0,
            lambda_contact: 5.0,
            lambda_coherence: 0.0,
            fresh_fakes: false,
            replay: 0,
            pool: 16,
            reconstruction_noise: ReconstructionNoise::SampleLike,
            scaling,
            check_every: 10,
            seed: 0,
            // Tiny models are rough by design: no check.
            pace_limit: if preset == Preset::Tiny { 0.0 } else { PACE_LIMIT },
            keep_tempo: preset != Preset::Tiny,
        }
    }
}
