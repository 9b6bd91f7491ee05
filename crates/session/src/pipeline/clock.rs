//! The block grid in integer nanoseconds: the one owner of block times for the
//! pipeline (model time) and the session (node-clock due times).
//!
//! Block k starts `round(k · N · 10⁹ / f_s)` ns after the grid's origin (N samples
//! per block at f_s Hz), so the k-th block's times never depend on how many
//! blocks were summed before it, and the session's due times are the pipeline's
//! block ends exactly (both read the same integers).

/// The block grid from the first accepted drive input.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockClock {
    /// Samples per block N.
    block_samples: u64,
    /// Output sample rate f_s, Hz.
    sample_rate_hz: f64,
    /// Start of block 0, ns since the session's epoch (None: not started).
    origin_ns: Option<i64>,
    /// Blocks run or skipped since the origin (the index of the next block).
    blocks: u64,
}

impl BlockClock {
    /// A grid of `block_samples` samples per block at `sample_rate_hz`, not started.
    pub fn new(block_samples: usize, sample_rate_hz: f64) -> Self {
        BlockClock {
            block_samples: block_samples as u64,
            sample_rate_hz,
            origin_ns: None,
            blocks: 0,
        }
    }

    /// Start the grid at `origin_s` seconds since the epoch (rounded to the ns).
    pub fn start(&mut self, origin_s: f64) {
        self.origin_ns = Some(seconds_to_ns(origin_s));
        self.blocks = 0;
    }

    /// Whether the grid has an origin.
    pub fn started(&self) -> bool {
        self.origin_ns.is_some()
    }

    /// Blocks since the origin.
    pub fn blocks(&self) -> u64 {
        self.blocks
    }

    /// Move on by `blocks` blocks.
    pub fn advance(&mut self, blocks: u64) {
        self.blocks = self.blocks.saturating_add(blocks);
    }

    /// The `j`-th block boundary from now, ns since the epoch: j = 0 is the
    /// start of the next block, j = 1 its end, j the end of the j-th block from
    /// now. None before the start, or past ±2⁶³ ns.
    pub fn boundary_ns(&self, j: u64) -> Option<i64> {
        let k = self.blocks.checked_add(j)?;
        let ns = i128::from(self.origin_ns?) + self.offset_ns(k)?;
        i64::try_from(ns).ok()
    }

    /// round(k · N · 10⁹ / f_s), ns: in integers when f_s is a whole number of
    /// Hz (exact for any k), else in f64 (exact to the ns for the first ~10⁷ s).
    fn offset_ns(&self, k: u64) -> Option<i128> {
        let rate = self.sample_rate_hz;
        if rate.fract() == 0.0 && (1.0..9.0e15).contains(&rate) {
            let rate = rate as u128;
            let num = u128::from(k)
                .checked_mul(u128::from(self.block_samples))?
                .checked_mul(1_000_000_000)?;
            i128::try_from((2 * num + rate) / (2 * rate)).ok()
        } else {
            let ns = (k as f64 * self.block_samples as f64 * 1e9 / rate).round();
            (ns.abs() < 1.0e38).then_some(ns as i128)
        }
    }

    /// [`Self::boundary_ns`] in s since the epoch (∞ past the clock).
    pub fn boundary_s(&self, j: u64) -> f64 {
        self.boundary_ns(j).map_or(f64::INFINITY, ns_to_seconds)
    }

    /// Duration of one block, s.
    pub fn block_seconds(&self) -> f64 {
        self.block_samples as f64 / self.sample_rate_hz
    }
}

/// s → ns, rounded.
pub fn seconds_to_ns(s: f64) -> i64 {
    (s * 1e9).round() as i64
}

/// ns → s.
pub fn ns_to_seconds(ns: i64) -> f64 {
    ns as f64 * 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_starts_are_the_rounded_grid_whatever_the_path_taken() {
        let mut a = BlockClock::new(512, 51_200.0);
        assert_eq!(a.boundary_ns(0), None);
        a.start(1.25);
        assert_eq!(a.boundary_ns(0), Some(1_250_000_000));
        assert_eq!(a.boundary_ns(1), Some(1_260_000_000));
        let mut b = a.clone();
        for _ in 0..1000 {
            a.advance(1);
        }
        b.advance(1000);
        assert_eq!(a, b);
        assert_eq!(a.boundary_ns(0), Some(1_250_000_000 + 10_000_000_000));
        // A rate that does not divide 10⁹: 441 samples at 44.1 kHz is still 10 ms,
        // 7 samples at 3 kHz is 2 333 333.33 ns, each block end rounded on its own.
        let mut c = BlockClock::new(7, 3000.0);
        c.start(0.0);
        assert_eq!(c.boundary_ns(1), Some(2_333_333));
        assert_eq!(c.boundary_ns(3), Some(7_000_000));
        assert_eq!(c.boundary_s(3), ns_to_seconds(7_000_000));
    }

    #[test]
    fn far_blocks_end_past_the_clock_instead_of_wrapping() {
        let mut c = BlockClock::new(512, 51_200.0);
        c.start(0.0);
        c.advance(u64::MAX - 1);
        assert_eq!(c.boundary_ns(0), None);
        assert_eq!(c.boundary_ns(5), None);
        assert_eq!(c.boundary_s(0), f64::INFINITY);
    }
}
