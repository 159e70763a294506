//! Four generator streams in SIMD lanes, for drawing four samples at once.
//!
//! A Monte Carlo chunk deals its samples to four streams in turn: sample
//! j of chunk c draws, in the order of one sample (its inputs, then its
//! model-error normals), from stream j mod 4, which is
//! `Xoshiro256PlusPlus::seed_from_u64(seed)` jumped by (4c + j mod 4)·2¹²⁸
//! draws (`mc::stream_rng`). [`Streams`] holds the four states in the
//! lanes of `wide::u64x4` and steps them together; every draw of a lane is
//! what the scalar generator of its stream gives, bit for bit (tested
//! against `rand_xoshiro` and, for whole samples, against
//! [`Inputs::sample_with_draws_into`](crate::inputs::Inputs::sample_with_draws_into)
//! on each stream alone: `crates/crash-mc/tests/streams.rs`).

use crate::ziggurat::{after_fast_test, X};
use rand_core::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use wide::{f64x4, u64x4};

/// Four xoshiro256++ states, one a lane: `s[i]` holds word i of each.
#[derive(Clone, Debug)]
pub struct Streams {
    s: [u64x4; 4],
}

/// All-ones lanes.
pub const ALL: u64x4 = u64x4::splat(u64::MAX);

/// The four words of a generator's state.
fn words(g: &Xoshiro256PlusPlus) -> [u64; 4] {
    let b = g.state();
    std::array::from_fn(|i| u64::from_le_bytes(b[8 * i..8 * i + 8].try_into().expect("8 bytes")))
}

#[inline(always)]
fn rotl(x: u64x4, k: u32) -> u64x4 {
    (x << k) | (x >> (64 - k))
}

impl Streams {
    /// The four generators' states in lanes 0 to 3.
    pub fn new(g: [&Xoshiro256PlusPlus; 4]) -> Streams {
        let w = g.map(words);
        Streams {
            s: std::array::from_fn(|i| u64x4::from(w.map(|w| w[i]))),
        }
    }

    /// Lane `l` as a scalar generator (its state now).
    pub fn lane(&self, l: usize) -> Xoshiro256PlusPlus {
        let mut bytes = [0u8; 32];
        for (i, s) in self.s.iter().enumerate() {
            bytes[8 * i..8 * i + 8].copy_from_slice(&s.as_array()[l].to_le_bytes());
        }
        // A state reached from a seed is never all zero: `from_seed` keeps it.
        Xoshiro256PlusPlus::from_seed(bytes)
    }

    /// Lane `l` set to the state of `g`.
    pub fn set_lane(&mut self, l: usize, g: &Xoshiro256PlusPlus) {
        for (s, word) in self.s.iter_mut().zip(words(g)) {
            s.as_mut_array()[l] = word;
        }
    }

    /// The next 64 bits of every lane: xoshiro256++'s step
    /// (`rand_xoshiro::Xoshiro256PlusPlus::next_u64`) in each.
    #[inline(always)]
    pub fn next_u64(&mut self) -> u64x4 {
        let [s0, s1, s2, s3] = self.s;
        let result = rotl(s0 + s3, 23) + s0;
        let t = s1 << 17;
        let s2 = s2 ^ s0;
        let s3 = s3 ^ s1;
        let s1 = s1 ^ s2;
        let s0 = s0 ^ s3;
        let s2 = s2 ^ t;
        let s3 = rotl(s3, 45);
        self.s = [s0, s1, s2, s3];
        result
    }

    /// [`Streams::next_u64`] in the lanes of `mask` (all-ones or zero lanes);
    /// the other lanes' states stay as they were (their bits returned are
    /// not to be read).
    #[inline(always)]
    pub fn next_where(&mut self, mask: u64x4) -> u64x4 {
        let old = self.s;
        let bits = self.next_u64();
        if !mask.all() {
            for (new, old) in self.s.iter_mut().zip(old) {
                *new = mask.select(*new, old);
            }
        }
        bits
    }

    /// A standard normal in each lane of `mask`, each what
    /// [`crate::ziggurat::standard_normal`] draws from that lane's stream
    /// (the ziggurat's fast test in lanes; a lane that fails it goes on
    /// alone from its state after the word, as the scalar does). Lanes
    /// outside `mask`: their streams untouched, their values not to be read.
    #[inline(always)]
    pub fn standard_normal(&mut self, mask: u64x4) -> f64x4 {
        let bits = self.next_where(mask);
        let b = bits.to_array();
        let i = b.map(|b| (b & 0xff) as usize);
        let u = f64x4::from_bits((bits >> 12) | u64x4::splat(1024 << 52)) - f64x4::splat(3.0);
        let x = u * f64x4::from(i.map(|i| X[i]));
        let fast = x.abs().simd_lt(f64x4::from(i.map(|i| X[i + 1])));
        let slow = mask & !fast.to_bits();
        if !slow.any() {
            return x;
        }
        self.slow(slow, x, bits)
    }

    /// The lanes of `slow` finished one by one (out of line: 1.5 % of
    /// draws) as the scalar draw finishes them, each from its state after
    /// its word `bits` ([`crate::ziggurat::after_fast_test`]).
    #[cold]
    #[inline(never)]
    fn slow(&mut self, slow: u64x4, x: f64x4, bits: u64x4) -> f64x4 {
        let (slow, mut x, bits) = (slow.to_array(), x.to_array(), bits.to_array());
        for l in 0..4 {
            if slow[l] != 0 {
                let (value, g) = after_fast_test(self.lane(l), bits[l]);
                x[l] = value;
                self.set_lane(l, &g);
            }
        }
        f64x4::from(x)
    }
}
