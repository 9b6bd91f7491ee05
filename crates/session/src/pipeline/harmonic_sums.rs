//! Partial sums of the order tracker's Fourier integrals (docs/model.md §8).
//!
//! A window of the tracker is its opening point, its last sample, and the
//! samples between, each weighted by half the mesh-phase span of its two
//! neighbours. Those inner weights never change once a sample's successor has
//! arrived, and successive windows share most of their samples, so the inner
//! samples are summed once, in chunks of consecutive samples, when their
//! successor is pushed; a window adds the chunks it covers and sums only its
//! ragged ends sample by sample.

use std::collections::VecDeque;

use rustfft::num_complex::Complex;

/// Σ w y e^{−2πinΦ} over some samples of N channels, for harmonics
/// n = 1..=count, real and imaginary parts apart.
#[derive(Debug, Clone)]
pub(super) struct HarmonicSums<const N: usize> {
    /// (Re, Im) of harmonic n at row n − 1.
    rows: Vec<([f64; N], [f64; N])>,
}

impl<const N: usize> HarmonicSums<N> {
    /// Zero sums of harmonics 1..=count.
    pub(super) fn zero(count: usize) -> Self {
        HarmonicSums {
            rows: vec![([0.0; N], [0.0; N]); count],
        }
    }

    /// Add `weight` (cycles) × `values` × twiddle^n for every harmonic n, where
    /// `twiddle` = e^{−2πiΦ} of the sample's phase Φ.
    #[inline]
    pub(super) fn add(&mut self, twiddle: Complex<f64>, values: &[f64; N], weight: f64) {
        let mut power = twiddle;
        for row in self.rows.iter_mut() {
            let (a, b) = (power.re * weight, power.im * weight);
            let (mut re, mut im) = *row;
            for c in 0..N {
                re[c] = a.mul_add(values[c], re[c]);
                im[c] = b.mul_add(values[c], im[c]);
            }
            *row = (re, im);
            power *= twiddle;
        }
    }

    /// Add the first rows of `other` (which has at least as many harmonics).
    fn add_sums(&mut self, other: &Self) {
        for (mine, theirs) in self.rows.iter_mut().zip(&other.rows) {
            for c in 0..N {
                mine.0[c] += theirs.0[c];
                mine.1[c] += theirs.1[c];
            }
        }
    }

    /// The sums times `scale`, as complex amplitudes per harmonic.
    pub(super) fn amplitudes(&self, scale: f64) -> Vec<[Complex<f64>; N]> {
        self.rows
            .iter()
            .map(|(re, im)| std::array::from_fn(|c| Complex::new(re[c] * scale, im[c] * scale)))
            .collect()
    }

    fn reset(&mut self) {
        self.rows.fill(([0.0; N], [0.0; N]));
    }

    fn harmonics(&self) -> usize {
        self.rows.len()
    }
}

/// The inner-sample sums of consecutive chunks of samples, by global sample
/// index (the count of samples pushed before it).
#[derive(Debug, Clone)]
pub(super) struct ChunkSums<const N: usize> {
    /// Harmonics summed.
    harmonics: usize,
    /// Samples per chunk: chunk c holds indices [c·len, (c+1)·len).
    len: u64,
    /// Chunk index of `done[0]`; `done` holds consecutive complete chunks.
    first: u64,
    done: VecDeque<HarmonicSums<N>>,
    /// The chunk being summed, and how many of its samples it has.
    open: HarmonicSums<N>,
    open_chunk: u64,
    open_count: u64,
}

impl<const N: usize> ChunkSums<N> {
    /// Chunk sums of harmonics 1..=harmonics. A chunk (16·N bytes per
    /// harmonic) spans at least 8 samples per harmonic, so the kept sums take
    /// at most 2·N bytes per sample of the window.
    pub(super) fn new(harmonics: usize) -> Self {
        ChunkSums {
            harmonics,
            len: (8 * harmonics as u64).max(64),
            first: 0,
            done: VecDeque::new(),
            open: HarmonicSums::zero(harmonics),
            open_chunk: u64::MAX,
            open_count: 0,
        }
    }

    /// Add sample `index` (increasing from call to call, gaps allowed) with
    /// its inner weight.
    pub(super) fn push(&mut self, index: u64, twiddle: Complex<f64>, values: &[f64; N], w: f64) {
        let chunk = index / self.len;
        if chunk != self.open_chunk {
            self.open.reset();
            (self.open_chunk, self.open_count) = (chunk, 0);
        }
        self.open.add(twiddle, values, w);
        self.open_count += 1;
        if self.open_count == self.len {
            if self.first + self.done.len() as u64 != chunk {
                self.done.clear();
                self.first = chunk;
            }
            self.done.push_back(self.open.clone());
            self.open_chunk = u64::MAX;
        }
    }

    /// Forget the chunks that start before sample `index`.
    pub(super) fn forget_before(&mut self, index: u64) {
        while !self.done.is_empty() && self.first * self.len < index {
            self.done.pop_front();
            self.first += 1;
        }
    }

    /// Forget everything.
    pub(super) fn clear(&mut self) {
        self.done.clear();
        self.open_chunk = u64::MAX;
    }

    /// Add to `acc` (of at most `harmonics` rows) the chunks inside the
    /// samples [from, to), if every one is kept; the samples they cover.
    pub(super) fn add_inside(
        &self,
        acc: &mut HarmonicSums<N>,
        from: u64,
        to: u64,
    ) -> Option<(u64, u64)> {
        let (a, b) = (from.div_ceil(self.len), to / self.len);
        let kept = self.first..self.first + self.done.len() as u64;
        if acc.harmonics() > self.harmonics || a >= b || !kept.contains(&a) || b > kept.end {
            return None;
        }
        for chunk in self
            .done
            .range((a - self.first) as usize..(b - self.first) as usize)
        {
            acc.add_sums(chunk);
        }
        Some((a * self.len, b * self.len))
    }
}
