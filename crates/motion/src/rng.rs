//! A small deterministic random number generator (SplitMix64), so that tests, the demo generator
//! and the engines can draw reproducible numbers without a `rand` dependency.

/// SplitMix64: fast, 64-bit state, good enough statistical quality for noise and tests.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
}

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng { state: seed }
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1), with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u = 1.0 - self.next_f64(); // (0, 1]: keeps ln finite
        let v = self.next_f64();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }

    /// Uniform integer in [0, n); `n` must be positive.
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::Rng;

    /// Share links and saved seeds replay this exact stream: any change to it must fail here.
    #[test]
    fn stream_matches_splitmix64_reference() {
        // Vigna's splitmix64.c, and Rosetta Code's seed 1234567 vector.
        let first3 = |seed| {
            let mut rng = Rng::new(seed);
            [rng.next_u64(), rng.next_u64(), rng.next_u64()]
        };
        assert_eq!(first3(0), [0xE220_A839_7B1D_CDAF, 0x6E78_9E6A_A1B9_65F4, 0x06C4_5D18_8009_454F]);
        assert_eq!(first3(1), [0x910A_2DEC_8902_5CC1, 0xBEEB_8DA1_658E_EC67, 0xF893_A2EE_FB32_555E]);
        assert_eq!(first3(1_234_567), [6_457_827_717_110_365_317, 3_203_168_211_198_807_973, 9_817_491_932_198_370_423]);
    }

    #[test]
    fn derived_draws_match_known_values() {
        let mut rng = Rng::new(7);
        assert_eq!([rng.next_f64(), rng.next_f64()], [0.389_829_748_391_271_5, 0.016_788_294_528_156_11]);
        let mut rng = Rng::new(7);
        assert_eq!((0..8).map(|_| rng.below(10)).collect::<Vec<_>>(), [3, 0, 9, 5, 4, 2, 4, 3]);
        // ln and cos may differ in the last bit between libms (native, wasm).
        let mut rng = Rng::new(7);
        for expected in [0.988_474_332_318_735_3, -1.864_255_806_731_227_4, 0.003_920_207_215_189_34] {
            let x = rng.normal();
            assert!((x - expected).abs() < 1e-12, "normal {x}, expected {expected}");
        }
    }

    #[test]
    fn draws_stay_in_range() {
        let mut rng = Rng::new(7);
        for _ in 0..1000 {
            assert!((0.0..1.0).contains(&rng.next_f64()));
            assert!(rng.below(5) < 5);
            let x = rng.uniform(-2.0, 3.0);
            assert!((-2.0..3.0).contains(&x), "uniform {x}");
        }
        let mean = (0..20000).map(|_| rng.normal()).sum::<f64>() / 20000.0;
        assert!(mean.abs() < 0.05, "normal mean {mean}");
    }
}
