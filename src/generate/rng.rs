//! Small deterministic generators, so that generated maps are the same for a
//! seed on every platform and Rust version; a crate would add a dependency
//! (and its version's stream) for a few dozen lines.
//!
//! - [`Rng`]: splitmix64 (Steele, Lea, Flood 2014), for the synthetic and
//!   simulated maps and the randomised tests.
//! - [`Xoshiro256`]: xoshiro256** (Blackman, Vigna, ACM TOMS 47 (4), 2021;
//!   <https://prng.di.unimi.it/>) from `rand_xoshiro`, with unbiased bounded
//!   integers, for the basic-structures benchmark and the fit's restarts.
//!
//! Each keeps its own stream: the documented benchmark maps depend on it (a
//! test pins the first outputs). splitmix64 stays by hand: it is six lines,
//! and the seeds of every synthetic and simulated map are defined by it.

/// One step of splitmix64: advances `state` and returns the next output.
pub fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Mixes several words into one seed (for per-map seeds derived from
/// structure, level and repetition).
pub fn mix_seed(parts: &[u64]) -> u64 {
    let mut state = 0x6772_6964_6C6F_7265; // "gridlore"
    let mut out = 0;
    for &p in parts {
        state ^= p;
        out = splitmix64(&mut state);
    }
    out
}

/// splitmix64 as a generator.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// The generator whose first output is splitmix64's first after `seed`.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        splitmix64(&mut self.0)
    }

    /// Uniform in `lo..=hi` (`lo` when `hi < lo`), without modulo bias: a draw
    /// below 2^64 mod n (n = hi − lo + 1) is rejected, so the draws kept are a
    /// whole number of copies of `0..n` (the rejection method Lemire, ACM TOMACS 29 (1), 2019, compares).
    /// The rejected zone is below n / 2^64 of the draws, so for the small ranges
    /// of the generators the values are those of a plain `% n` for any seed in
    /// practice: the documented maps stay as they were.
    pub fn range(&mut self, lo: u64, hi: u64) -> u64 {
        if hi < lo {
            return lo;
        }
        let n = (hi - lo).wrapping_add(1);
        if n == 0 {
            // The whole u64 range.
            return self.next_u64();
        }
        let threshold = n.wrapping_neg() % n;
        loop {
            let x = self.next_u64();
            if x >= threshold {
                return lo + x % n;
            }
        }
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

/// xoshiro256**: 256 bits of state, period 2^256 − 1 (`rand_xoshiro`'s
/// generator), with the bounded draws the benchmark maps are made of.
#[derive(Clone, Debug)]
pub struct Xoshiro256 {
    inner: rand_xoshiro::Xoshiro256StarStar,
}

impl Xoshiro256 {
    /// Seeds the four state words from splitmix64, as the authors recommend
    /// (this can never produce the all-zero state); `rand_xoshiro` seeds so.
    pub fn seed_from_u64(seed: u64) -> Xoshiro256 {
        use rand_xoshiro::rand_core::SeedableRng;
        Xoshiro256 { inner: rand_xoshiro::Xoshiro256StarStar::seed_from_u64(seed) }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        use rand_xoshiro::rand_core::Rng as _;
        self.inner.next_u64()
    }

    /// A uniform float in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.next_f64() < p
    }

    /// A uniform integer in `0..n` without modulo bias (Lemire's method with
    /// rejection).
    ///
    /// # Panics
    /// When `n` is 0: `0..0` holds no integer.
    pub fn below(&mut self, n: u64) -> u64 {
        assert!(n > 0, "Xoshiro256::below(0)");
        let threshold = n.wrapping_neg() % n;
        loop {
            let m = (self.next_u64() as u128) * (n as u128);
            if (m as u64) >= threshold {
                return (m >> 64) as u64;
            }
        }
    }

    /// A uniform index into a slice of length `len` (> 0).
    pub fn index(&mut self, len: usize) -> usize {
        self.below(len as u64) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Outputs of an independent Python transcription of the reference C code
    /// (splitmix64.c and xoshiro256starstar.c from prng.di.unimi.it).
    #[test]
    fn matches_reference_outputs() {
        let mut sm = 0u64;
        assert_eq!(splitmix64(&mut sm), SPLITMIX_0[0]);
        assert_eq!(splitmix64(&mut sm), SPLITMIX_0[1]);
        let mut rng = Xoshiro256::seed_from_u64(42);
        let got: Vec<u64> = (0..3).map(|_| rng.next_u64()).collect();
        assert_eq!(got, XOSHIRO_42);
    }

    const SPLITMIX_0: [u64; 2] = [16294208416658607535, 7960286522194355700];
    const XOSHIRO_42: [u64; 3] = [1546998764402558742, 6990951692964543102, 12544586762248559009];

    /// With n = 3·2^62, a plain `x % n` gives the values below 2^62 twice the
    /// weight of the others (half the draws instead of a third).
    #[test]
    fn range_has_no_modulo_bias() {
        let n = 3u64 << 62;
        let mut rng = Rng::new(11);
        let draws = 6000;
        let low = (0..draws).filter(|_| rng.range(0, n - 1) < 1u64 << 62).count();
        let share = low as f64 / draws as f64;
        assert!((share - 1.0 / 3.0).abs() < 0.03, "{share}");
    }

    #[test]
    fn range_covers_its_ends_and_the_whole_u64_range() {
        let mut rng = Rng::new(3);
        let mut seen = [false; 4];
        for _ in 0..200 {
            let v = rng.range(5, 8);
            assert!((5..=8).contains(&v));
            seen[(v - 5) as usize] = true;
        }
        assert!(seen.iter().all(|&s| s));
        assert_eq!(rng.range(9, 9), 9);
        assert_eq!(rng.range(9, 2), 9);
        let mut a = Rng::new(4);
        let mut b = Rng::new(4);
        assert_eq!(a.range(0, u64::MAX), b.next_u64());
    }

    /// For a small range the first draw is all but always kept, so the values
    /// are those of a plain modulo (the generated maps do not change).
    #[test]
    fn small_ranges_give_the_plain_modulo_values() {
        let mut a = Rng::new(99);
        let mut b = Rng::new(99);
        for _ in 0..1000 {
            assert_eq!(a.range(10, 30), 10 + b.next_u64() % 21);
        }
    }

    #[test]
    fn below_stays_in_range_and_hits_every_value() {
        let mut rng = Xoshiro256::seed_from_u64(7);
        let mut seen = [false; 5];
        for _ in 0..200 {
            let v = rng.below(5);
            assert!(v < 5);
            seen[v as usize] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }
}
