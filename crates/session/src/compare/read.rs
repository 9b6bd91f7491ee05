//! Reading the requested streams of a bag in one pass ([`read_streams`]):
//! each message's field through its [`FieldReader`], headerless blocks placed
//! afterwards by [`super::blocks::place`] from all their log times.

use std::collections::HashMap;
use std::path::Path;

use super::blocks::{Placement, Received};
use super::field::{FieldReader, RATE_FIELD};
use super::quality::Tally;
use super::signal::{RawStream, Request};
use super::CompareError;
use crate::recording::BagReader;

/// A warning for headerless blocks `received` as `placed` when blocks were
/// lost, the count restarted, or the samples arrived at a rate more than
/// [`super::quality::RATE_TOLERANCE`] off their given one.
fn headerless_note(name: &str, received: &[Received], placed: &Placement) -> Option<String> {
    let (first, last) = (received.first()?, received.last()?);
    let (t0, t1) = (first.received_ns, last.received_ns);
    let samples: usize = received.iter().skip(1).map(|r| r.samples).sum();
    let arrived_hz = samples as f64 * 1e9 / (t1 - t0).max(1) as f64;
    let off = (arrived_hz / first.fs - 1.0).abs() > super::quality::RATE_TOLERANCE;
    (placed.lost_blocks > 0 || placed.restarts > 0 || (off && received.len() > 10)).then(|| {
        format!(
            "{name}: {} headerless blocks lost (gaps), {} restarts of the count, samples arriving at {arrived_hz:.1} Hz for a given {} Hz, in {:.3}–{:.3} s (lost blocks, a publisher restart or a wrong rate)",
            placed.lost_blocks,
            placed.restarts,
            first.fs,
            t0 as f64 * 1e-9,
            t1 as f64 * 1e-9
        )
    })
}

/// Blocks whose own `sample_rate_hz` a given sample rate replaced.
#[derive(Debug, Clone, Copy, Default)]
struct Replaced {
    blocks: Tally,
    /// Lowest and highest own rate, Hz.
    own: Option<(f64, f64)>,
}

impl Replaced {
    fn add(&mut self, own: f64, stamp: i64) {
        self.blocks.add(1, stamp, stamp);
        let (low, high) = self.own.unwrap_or((own, own));
        self.own = Some((low.min(own), high.max(own)));
    }

    /// The warning, if any block was concerned.
    fn line(&self, name: &str, given: Option<f64>) -> Option<String> {
        let ((low, high), given) = (self.own?, given?);
        let own = if low == high {
            format!("{low} Hz")
        } else {
            format!("{low}–{high} Hz")
        };
        self.blocks.line(
            name,
            &format!(
                "blocks whose own {RATE_FIELD} ({own}) the given sample rate {given} Hz replaces"
            ),
            " (levels and times follow the given rate)",
        )
    }
}

/// A log time (ns, unsigned) as signed ns; past 2262 it saturates.
pub fn log_time_ns(log_time: u64) -> i64 {
    i64::try_from(log_time).unwrap_or(i64::MAX)
}

/// Reads every requested stream in one pass over the bag at `path`.
pub fn read_streams(path: &Path, requests: &[Request]) -> Result<Vec<RawStream>, CompareError> {
    let reader = BagReader::open(path).map_err(CompareError::Bag)?;
    let mut jobs: HashMap<String, Vec<(usize, FieldReader)>> = HashMap::new();
    for (slot, req) in requests.iter().enumerate() {
        let topic = reader
            .topics()
            .iter()
            .find(|t| t.topic == req.spec.topic)
            .ok_or_else(|| {
                let names: Vec<&str> = reader.topics().iter().map(|t| t.topic.as_str()).collect();
                CompareError::Topic {
                    stream: req.spec.to_string(),
                    reason: format!(
                        "no topic {} in {}; it has: {}",
                        req.spec.topic,
                        path.display(),
                        names.join(", ")
                    ),
                }
            })?;
        let field = FieldReader::new(
            &topic.type_name,
            &topic.schema_text,
            req,
            "--sample-rate, --predicted-sample-rate or --tacho-sample-rate",
        )?;
        jobs.entry(topic.topic.clone())
            .or_default()
            .push((slot, field));
    }
    let mut out: Vec<RawStream> = requests
        .iter()
        .map(|r| RawStream {
            name: r.spec.to_string(),
            ..RawStream::default()
        })
        .collect();
    // Headerless blocks per stream: (piece index, as received), placed at the end.
    let mut headerless: Vec<Vec<(usize, Received)>> = vec![Vec::new(); requests.len()];
    let mut replaced = vec![Replaced::default(); requests.len()];
    for msg in reader.messages() {
        let msg = msg.map_err(CompareError::Bag)?;
        let Some(topic_jobs) = jobs.get_mut(&msg.topic.topic) else {
            continue;
        };
        for (slot, field) in topic_jobs.iter_mut() {
            let piece = field.read(&msg.data)?;
            let received = log_time_ns(msg.log_time);
            let stamp = match (piece.stamp, piece.rate) {
                (Some(s), _) => s,
                (None, Some(fs)) => {
                    headerless[*slot].push((
                        out[*slot].pieces.len(),
                        Received {
                            received_ns: received,
                            samples: piece.values.len(),
                            fs,
                        },
                    ));
                    received
                }
                (None, None) => received,
            };
            if let Some(own) = field.replaced_rate() {
                replaced[*slot].add(own, stamp);
            }
            let stream = &mut out[*slot];
            let start = stream.values.len();
            stream.values.extend_from_slice(&piece.values);
            stream
                .pieces
                .push((stamp, piece.rate, start, piece.values.len()));
        }
    }
    for ((stream, r), req) in out.iter_mut().zip(&replaced).zip(requests) {
        // The growth slack of an hour at 51.2 kHz is up to 1.5 GB per stream.
        stream.values.shrink_to_fit();
        stream
            .notes
            .extend(r.line(&stream.name, req.sampling.sample_rate_hz));
    }
    for (stream, blocks) in out.iter_mut().zip(&headerless) {
        let received: Vec<Received> = blocks.iter().map(|b| b.1).collect();
        let placed = super::blocks::place(&received);
        for ((piece, _), start) in blocks.iter().zip(&placed.starts) {
            stream.pieces[*piece].0 = *start;
        }
        stream.lost_blocks = placed.lost_blocks;
        stream.restarts = placed.restarts;
        stream
            .notes
            .extend(headerless_note(&stream.name, &received, &placed));
    }
    for (stream, req) in out.iter().zip(requests) {
        if stream.values.is_empty() {
            return Err(CompareError::Topic {
                stream: req.spec.to_string(),
                reason: "the topic has no samples".into(),
            });
        }
    }
    Ok(out)
}
