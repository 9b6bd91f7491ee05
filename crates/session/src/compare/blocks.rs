//! Where the blocks of a recorded stream without `header.stamp` start, from
//! their log (receive) times, with the whole recording at hand: the offline
//! counterpart of [`BlockCount`], which can only look back (the node's).
//!
//! A block's receive time is its true end plus a latency ≥ 0. Within a run
//! of the publisher, R_k − (samples counted up to block k's end) / fs is the
//! run's start plus the samples of blocks lost before k plus block k's
//! latency: a staircase (one step per lost block) plus latency. Its lower
//! envelope (the minimum over the blocks still to come) removes the latency,
//! and its steps, rounded to whole blocks, are the blocks lost. A jump of
//! more than [`MAX_COUNT_DRIFT_NS`] either way, or a change of rate, starts a
//! new run (a restart of the publisher). Exact when the latency of at least
//! one block of each stretch between losses is zero and every latency is
//! below half a block.

/// One headerless block: receive time (ns), samples, rate (Hz).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Received {
    /// Log time, ns.
    pub received_ns: i64,
    /// Samples in the block.
    pub samples: usize,
    /// Its sample rate, Hz.
    pub fs: f64,
}

/// Where [`place`] put the blocks.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Placement {
    /// Start of each block, ns (in the order given).
    pub starts: Vec<i64>,
    /// Blocks inferred lost between received ones (their samples are a gap).
    pub lost_blocks: u64,
    /// Runs after the first (restarts of the count).
    pub restarts: usize,
}

/// Places `blocks`; see the [module docs](self).
pub fn place(blocks: &[Received]) -> Placement {
    let mut order: Vec<usize> = (0..blocks.len()).collect();
    order.sort_by_key(|&i| blocks[i].received_ns);
    let mut out = Placement {
        starts: vec![0; blocks.len()],
        ..Placement::default()
    };
    let mut k = 0;
    while k < order.len() {
        // One run: blocks k..end, with y_j = R_j − counted-end_j.
        let fs = blocks[order[k]].fs;
        let mut counted = 0u64;
        let mut ys: Vec<(usize, u64, i64)> = Vec::new();
        let mut floor = i64::MAX;
        let mut end = k;
        while end < order.len() {
            let b = blocks[order[end]];
            let after = counted + b.samples as u64;
            let y = b.received_ns.saturating_sub(samples_ns(after, fs));
            let jump = if ys.is_empty() { 0 } else { y.abs_diff(floor) };
            if b.fs != fs || jump > MAX_COUNT_DRIFT_NS as u64 {
                break;
            }
            floor = floor.min(y);
            ys.push((order[end], counted, y));
            counted = after;
            end += 1;
        }
        // Lower envelope from the end of the run.
        let mut envelope = vec![0i64; ys.len()];
        let mut low = i64::MAX;
        for (j, &(_, _, y)) in ys.iter().enumerate().rev() {
            low = low.min(y);
            envelope[j] = low;
        }
        let base = envelope[0];
        let mut lost_samples = 0u64;
        for (j, &(i, before, _)) in ys.iter().enumerate() {
            let n = blocks[i].samples.max(1) as u64;
            let steps = ((envelope[j] - base) as f64 * fs / 1e9 / n as f64).round() as u64;
            if steps * n > lost_samples {
                out.lost_blocks += (steps * n - lost_samples) / n;
                lost_samples = steps * n;
            }
            out.starts[i] = base.saturating_add(samples_ns(before + lost_samples, fs));
        }
        if k > 0 {
            out.restarts += 1;
        }
        k = end;
    }
    out
}

/// A headerless block further than this from where the count of samples puts it
/// (a gap, a restart of the publisher) restarts the count at its receive time, ns.
pub const MAX_COUNT_DRIFT_NS: i64 = 250_000_000;

/// Nanoseconds of `samples` samples at `fs` Hz, rounded.
pub(crate) fn samples_ns(samples: u64, fs: f64) -> i64 {
    (samples as f64 * 1e9 / fs).round() as i64
}

/// Where the blocks of a stream without `header.stamp` start: a block ends
/// when it is received, and the next follows on by the count of samples
/// (exact spacing, whatever the receive jitter) while that stays within
/// [`MAX_COUNT_DRIFT_NS`] of its own receive time. The same rule live (the
/// node's comparison) and offline (`compare` on the recording). Integer
/// throughout: the start of block k is the anchor (ns) plus the samples
/// counted since it, converted once, so nothing accumulates in rounding.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BlockCount {
    /// Start of the count (ns) and the rate it counts at (Hz).
    anchor: Option<(i64, f64)>,
    /// Samples counted since the anchor.
    counted: u64,
}

impl BlockCount {
    /// The start (ns) of a block of `samples` samples at `fs` Hz received at `received_ns`.
    pub fn start(&mut self, received_ns: i64, samples: usize, fs: f64) -> i64 {
        let n = samples as u64;
        let duration = samples_ns(n, fs);
        if let Some((anchor, rate)) = self.anchor {
            let start = anchor.saturating_add(samples_ns(self.counted, fs));
            let drift = start.saturating_add(duration).abs_diff(received_ns);
            if rate == fs && drift <= MAX_COUNT_DRIFT_NS as u64 {
                self.counted += n;
                return start;
            }
        }
        let start = received_ns.saturating_sub(duration);
        self.anchor = Some((start, fs));
        self.counted = n;
        start
    }
}
