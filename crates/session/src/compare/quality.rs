//! Bad input in a stream as it becomes a [`super::Signal`]: non-finite
//! samples, overlapping pieces, stamps going backwards, a given sample rate
//! the stamps disagree with. Each kind is one warning line with its count and
//! the time span it covers (on the bag's clock); the samples concerned are
//! gaps (NaN), so no window that touches them is analysed. A stream with no
//! usable sample left is an error.

use super::CompareError;

/// Relative disagreement between a given rate and the stamps' rate that is
/// reported, 1 %.
pub const RATE_TOLERANCE: f64 = 0.01;

/// How many of something, and the span of time (ns) they cover.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tally {
    /// How many.
    pub count: u64,
    first: i64,
    last: i64,
}

impl Tally {
    /// Adds `count` more over `first`–`last` ns.
    pub fn add(&mut self, count: u64, first: i64, last: i64) {
        if self.count == 0 {
            (self.first, self.last) = (first, last);
        }
        self.count += count;
        self.first = self.first.min(first);
        self.last = self.last.max(last);
    }

    /// `"{stream}: {count} {what} in a–b s{consequence}"`, if any.
    pub fn line(&self, stream: &str, what: &str, consequence: &str) -> Option<String> {
        (self.count > 0).then(|| {
            format!(
                "{stream}: {} {what} in {:.3}–{:.3} s{consequence}",
                self.count,
                self.first as f64 * 1e-9,
                self.last as f64 * 1e-9
            )
        })
    }
}

/// One piece of a stream: stamp (ns), block rate, first value, count.
pub type Piece = (i64, Option<f64>, usize, usize);

/// Places `sorted` pieces (by stamp; `arrival` is their recorded order) of
/// `values` at `fs` Hz onto `len` samples from `t0` (ns), with `index` the
/// sample index of a stamp. Returns the samples and the warnings.
pub fn place(
    name: &str,
    (sorted, arrival): (&[Piece], &[Piece]),
    values: &[f64],
    (fs, t0, len): (f64, i64, usize),
    index: impl Fn(i64) -> f64,
) -> Result<(Vec<f64>, Vec<String>), CompareError> {
    let mut samples = vec![f64::NAN; len];
    let mut written = vec![false; len];
    let (mut nan, mut overlap, mut backwards) =
        (Tally::default(), Tally::default(), Tally::default());
    let at = |i: usize| t0 + (i as f64 * 1e9 / fs).round() as i64;
    for &(t, _, start, n) in sorted {
        let i0 = index(t) as usize;
        let end = (i0 + n).min(len);
        for (i, &v) in (i0..end).zip(&values[start..]) {
            if written[i] {
                overlap.add(1, at(i), at(i));
                samples[i] = f64::NAN;
                continue;
            }
            written[i] = true;
            if v.is_finite() {
                samples[i] = v;
            } else {
                nan.add(1, at(i), at(i));
            }
        }
    }
    let mut latest = i64::MIN;
    for &(t, ..) in arrival {
        if t < latest {
            backwards.add(1, t, latest);
        }
        latest = latest.max(t);
    }
    if !samples.iter().any(|v| v.is_finite()) {
        return Err(CompareError::Signal {
            stream: name.to_owned(),
            reason: format!(
                "no usable sample: {} non-finite, {} overlapping; accepted finite samples that do not overlap",
                nan.count, overlap.count
            ),
        });
    }
    let warnings = [
        nan.line(name, "non-finite samples", " (gaps)"),
        overlap.line(
            name,
            "samples covered twice by overlapping messages",
            " (gaps)",
        ),
        backwards.line(
            name,
            "messages stamped before an earlier-recorded one (time going backwards)",
            " (placed by their stamps)",
        ),
    ];
    Ok((samples, warnings.into_iter().flatten().collect()))
}

/// A warning when the stamps' rate `from_stamps` (Hz) disagrees with the
/// given `fs` by more than [`RATE_TOLERANCE`]: the count and time span of
/// the messages concerned (`span`), and which rate the levels follow.
pub fn rate_warning(
    name: &str,
    fs: f64,
    from_stamps: f64,
    option: &str,
    span: Tally,
) -> Option<String> {
    if (from_stamps / fs - 1.0).abs() <= RATE_TOLERANCE {
        return None;
    }
    span.line(
        name,
        "messages",
        &format!(
            ": the stamps are spaced for {from_stamps:.1} Hz, {option} says {fs} Hz (levels and times follow {option})"
        ),
    )
}

/// A warning when stamped blocks `sorted` (by stamp) are spaced for another
/// rate than the `fs` they are read at (`option` names where it is from):
/// the median over consecutive blocks of one block's samples over the time
/// to the next (robust to lost and repeated blocks), counting the blocks
/// spaced more than [`RATE_TOLERANCE`] off `fs`.
pub fn block_rate_warning(name: &str, sorted: &[Piece], fs: f64, option: &str) -> Option<String> {
    let spacing: Vec<(i64, f64)> = sorted
        .windows(2)
        .filter(|w| w[1].0 > w[0].0 && w[0].3 > 0)
        .map(|w| (w[0].0, w[0].3 as f64 * 1e9 / (w[1].0 - w[0].0) as f64))
        .collect();
    let mut rates: Vec<f64> = spacing.iter().map(|s| s.1).collect();
    rates.sort_by(f64::total_cmp);
    let median = *rates.get(rates.len() / 2)?;
    let mut off = Tally::default();
    for &(t, r) in &spacing {
        if (r / fs - 1.0).abs() > RATE_TOLERANCE {
            off.add(1, t, t);
        }
    }
    rate_warning(name, fs, median, option, off)
}
