//! A small mutational fuzzer (stable Rust, no instrumentation): seeded mutants of a corpus
//! (bit flips, interesting values, inserts, deletes, duplicated and spliced ranges,
//! truncation) are fed to a harness; a panic is a crash, minimised and reported. Not
//! coverage-guided: the corpus (valid inputs of each format) steers it instead.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

pub use super::harnesses::Harness;

/// xorshift64* (a fixed seed gives the same mutants on every machine).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in 0..n (n ≥ 1).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const INTERESTING: [u64; 12] = [
    0,
    1,
    2,
    3,
    0x7f,
    0x80,
    0xff,
    0x7fff,
    0xffff,
    0x7fff_ffff,
    0xffff_ffff,
    u64::MAX,
];

/// A random range [a, b) of `len` bytes (a ≤ b).
fn range(rng: &mut Rng, len: usize) -> (usize, usize) {
    let a = rng.below(len + 1);
    let b = a + rng.below(len - a + 1).min(64);
    (a, b)
}

/// One to four mutations of `input`; `other` is another corpus entry to splice from.
pub fn mutate(rng: &mut Rng, input: &[u8], other: &[u8], max_len: usize) -> Vec<u8> {
    let mut out = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let len = out.len();
        match rng.below(10) {
            0 if len > 0 => {
                let i = rng.below(len);
                out[i] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let i = rng.below(len);
                out[i] = rng.next() as u8;
            }
            2 if len > 0 => {
                let v = INTERESTING[rng.below(INTERESTING.len())].to_le_bytes();
                let width = [1, 2, 4, 8][rng.below(4)];
                let i = rng.below(len);
                for (k, b) in v.iter().take(width).enumerate() {
                    if let Some(slot) = out.get_mut(i + k) {
                        *slot = *b;
                    }
                }
            }
            3 => {
                let i = rng.below(len + 1);
                let n = 1 + rng.below(8);
                let bytes: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
                out.splice(i..i, bytes);
            }
            4 => {
                let (a, b) = range(rng, len);
                out.drain(a..b);
            }
            5 if len > 0 => {
                let (a, b) = range(rng, len);
                let piece = out[a..b].to_vec();
                let i = rng.below(len + 1);
                out.splice(i..i, piece);
            }
            6 => out.truncate(rng.below(len + 1)),
            7 if !other.is_empty() => {
                let (a, b) = range(rng, other.len());
                let i = rng.below(len + 1);
                out.splice(i..i, other[a..b].iter().copied());
            }
            8 if len > 0 && !other.is_empty() => {
                let (a, b) = range(rng, other.len());
                let i = rng.below(len);
                for (k, byte) in other[a..b].iter().enumerate() {
                    if let Some(slot) = out.get_mut(i + k) {
                        *slot = *byte;
                    }
                }
            }
            _ if len > 0 => {
                let i = rng.below(len);
                let delta = 1 + rng.below(16) as u8;
                out[i] = if rng.below(2) == 0 {
                    out[i].wrapping_add(delta)
                } else {
                    out[i].wrapping_sub(delta)
                };
            }
            _ => out.push(rng.next() as u8),
        }
    }
    out.truncate(max_len);
    out
}

/// Whether `input` makes the harness panic, and the panic message.
pub fn panics(h: &Harness, input: &[u8]) -> Option<String> {
    catch_unwind(AssertUnwindSafe(|| (h.run)(input)))
        .err()
        .map(|p| {
            p.downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "non-string panic".into())
        })
}

/// The smallest input still panicking found by removing ranges of `input` (bounded work).
pub fn minimise(h: &Harness, input: &[u8]) -> Vec<u8> {
    let mut best = input.to_vec();
    let mut chunk = best.len() / 2;
    let mut tries = 0;
    while chunk >= 1 && tries < 4000 {
        let mut i = 0;
        let mut shrunk = false;
        while i + chunk <= best.len() && tries < 4000 {
            let mut cand = best.clone();
            cand.drain(i..i + chunk);
            tries += 1;
            if panics(h, &cand).is_some() {
                best = cand;
                shrunk = true;
            } else {
                i += chunk;
            }
        }
        if !shrunk {
            chunk /= 2;
        }
    }
    best
}

/// What a run of a harness did.
#[derive(Debug)]
pub struct Outcome {
    pub cases: u64,
    /// Minimised crashers with their panic messages (the first few).
    pub crashes: Vec<(Vec<u8>, String)>,
    /// The slowest case and its length.
    pub slowest: (Duration, usize),
    pub elapsed: Duration,
}

/// Runs `cases` mutants (seeded by `seed`) of the harness's corpus, the corpus itself
/// first, stopping early after `budget` of wall time.
pub fn fuzz(h: &Harness, cases: u64, seed: u64, budget: Duration) -> Outcome {
    let start = Instant::now();
    let mut rng = Rng::new(seed);
    let mut out = Outcome {
        cases: 0,
        crashes: Vec::new(),
        slowest: (Duration::ZERO, 0),
        elapsed: Duration::ZERO,
    };
    let mut seen = std::collections::HashSet::new();
    let mut check = |input: &[u8], out: &mut Outcome| {
        let t = Instant::now();
        let crashed = panics(h, input);
        let took = t.elapsed();
        if took > out.slowest.0 {
            out.slowest = (took, input.len());
        }
        out.cases += 1;
        if let Some(msg) = crashed {
            let key: String = msg.chars().take(80).collect();
            if out.crashes.len() < 5 && seen.insert(key) {
                out.crashes.push((minimise(h, input), msg));
            }
        }
    };
    for seed_input in &h.corpus {
        check(seed_input, &mut out);
    }
    while out.cases < cases && start.elapsed() < budget {
        let a = &h.corpus[rng.below(h.corpus.len())];
        let b = &h.corpus[rng.below(h.corpus.len())];
        let input = mutate(&mut rng, a, b, h.max_len);
        check(&input, &mut out);
    }
    out.elapsed = start.elapsed();
    out
}
