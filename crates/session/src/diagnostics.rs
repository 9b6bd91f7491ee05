//! Health of the running node on `/diagnostics`: real-time factor, block compute time,
//! overruns, input age and the rejected-input counters per field (STALE without input; WARN
//! for rejected or undecodable input in the period, quoted as bounded, escaped snippets),
//! and the live comparison's measured-stream counters ([`annotate`]). The node publishes
//! the report; composing it needs no DDS.

use std::time::Duration;

use crate::compare::short_number;
use crate::compare::signal::RATE_FIELD;
use crate::messages::{DiagnosticArray, DiagnosticStatus, Header, KeyValue, Time};
use crate::session::compare::MeasuredStats;
use crate::session::record::TapStats;
use crate::session::{Health, Rejected};
use crate::snippet::{snippet, MAX_NAME_BYTES, MAX_QUOTE_BYTES};

/// Name of the node's diagnostic status.
pub const STATUS_NAME: &str = "gearnoise: virtual sensor";

/// Timing of the loop over one reporting period.
#[derive(Debug, Clone, Default)]
pub struct LoopStats {
    /// Wall time of the period.
    pub wall: Duration,
    /// Model time advanced over the period, s.
    pub model_s: f64,
    /// Blocks computed (fresh or stale) over the period.
    pub blocks: u64,
    /// Total and largest wall time of one block's computation.
    pub compute_total: Duration,
    pub compute_max: Duration,
    /// Blocks computed more than one block duration after their end, since the start.
    pub overruns: u64,
    /// Input messages that could not be decoded (wrong type on the topic, malformed or
    /// truncated CDR), since the start.
    pub undecodable: u64,
    /// Of those, over the period, and why the last one failed.
    pub undecodable_in_period: u64,
    pub last_undecodable: Option<String>,
    /// Rejections over the period (the last one is reported).
    pub rejected: u64,
    pub last_rejection: Option<Rejected>,
}

impl LoopStats {
    /// Adds the computation of `blocks` blocks that took `took` of wall time.
    pub fn computed(&mut self, blocks: u64, took: Duration) {
        if blocks == 0 {
            return;
        }
        self.blocks += blocks;
        self.compute_total += took;
        self.compute_max = self.compute_max.max(took / blocks as u32);
    }

    /// Counts `n` undecodable input messages, `why` the last one failed (if any).
    pub fn undecodable_messages(&mut self, n: u64, why: Option<String>) {
        self.undecodable += n;
        self.undecodable_in_period += n;
        if let Some(why) = why {
            self.last_undecodable = Some(snippet(&why, MAX_QUOTE_BYTES));
        }
    }

    /// Starts a new period (the overrun count carries on).
    pub fn next_period(&mut self) {
        *self = LoopStats {
            overruns: self.overruns,
            undecodable: self.undecodable,
            ..LoopStats::default()
        };
    }
}

/// `kind.field: reason` of a rejection, field and reason bounded and escaped.
fn quote(r: &Rejected) -> String {
    format!(
        "{}.{}: {}",
        r.topic_kind,
        snippet(&r.field, MAX_NAME_BYTES),
        snippet(&r.reason, MAX_QUOTE_BYTES)
    )
}

/// The diagnostics report at `stamp` for `health` and the period's `stats`.
pub fn report(stamp: Time, health: &Health, stats: &LoopStats, block_s: f64) -> DiagnosticArray {
    let mean_ms = if stats.blocks > 0 {
        stats.compute_total.as_secs_f64() * 1e3 / stats.blocks as f64
    } else {
        0.0
    };
    let rtf = if stats.wall.as_secs_f64() > 0.0 {
        stats.model_s / stats.wall.as_secs_f64()
    } else {
        0.0
    };
    let (level, message) = if health.stale {
        let age = if health.input_age_s.is_finite() {
            format!("{:.3} s", health.input_age_s)
        } else {
            "never".to_string()
        };
        (
            DiagnosticStatus::STALE,
            format!("no speed input (last: {age}); outputs stopped"),
        )
    } else if stats.last_rejection.is_some() || stats.undecodable_in_period > 0 {
        let mut parts = Vec::new();
        if let Some(r) = &stats.last_rejection {
            parts.push(format!(
                "{} input(s) rejected; last: {}",
                stats.rejected,
                quote(r)
            ));
        }
        if stats.undecodable_in_period > 0 {
            let why = stats.last_undecodable.as_deref().unwrap_or("not decodable");
            parts.push(format!(
                "{} undecodable input message(s); last: {why}",
                stats.undecodable_in_period
            ));
        }
        (DiagnosticStatus::WARN, parts.join("; "))
    } else {
        (DiagnosticStatus::OK, "running".to_string())
    };
    let mut values = vec![
        KeyValue::new("real_time_factor", format!("{rtf:.3}")),
        KeyValue::new("block_compute_ms_mean", format!("{mean_ms:.4}")),
        KeyValue::new(
            "block_compute_ms_max",
            format!("{:.4}", stats.compute_max.as_secs_f64() * 1e3),
        ),
        KeyValue::new("block_duration_ms", format!("{:.4}", block_s * 1e3)),
        KeyValue::new("overruns", stats.overruns),
        KeyValue::new("undecodable_messages", stats.undecodable),
        KeyValue::new("input_age_s", format!("{:.4}", health.input_age_s)),
        KeyValue::new("blocks", health.blocks),
        KeyValue::new("stale_blocks", health.stale_blocks),
    ];
    for (field, n) in &health.rejected {
        values.push(KeyValue::new(format!("rejected.{field}"), n));
    }
    if let Some(r) = &stats.last_rejection {
        values.push(KeyValue::new("last_rejection", quote(r)));
    }
    DiagnosticArray {
        header: Header::new(stamp, ""),
        status: vec![DiagnosticStatus {
            level,
            name: STATUS_NAME.to_string(),
            message,
            hardware_id: "gearnoise".to_string(),
            values,
        }],
    }
}

/// Adds the measured stream's counters `s` to the node's status in `d`; bad messages,
/// and blocks whose own sample rate `compare.sample_rate_hz` replaced, since the last
/// report (`reported`: the counters then) raise an OK status to WARN.
pub fn annotate(d: &mut DiagnosticArray, s: &MeasuredStats, reported: &mut MeasuredStats) {
    let Some(status) = d.status.first_mut() else {
        return;
    };
    status.values.extend([
        KeyValue::new("compare.measured_messages", s.messages),
        KeyValue::new("compare.bad_measured_messages", s.bad),
        KeyValue::new("compare.comparisons", s.comparisons),
        KeyValue::new("compare.replaced_rate_blocks", s.replaced_rate_blocks),
    ]);
    let mut warnings = Vec::new();
    if let Some(why) = &s.last_bad {
        status
            .values
            .push(KeyValue::new("compare.last_bad_measured", why));
        if s.bad > reported.bad {
            warnings.push(format!(
                "{} bad measured message(s); last: {why}",
                s.bad - reported.bad
            ));
        }
    }
    if let Some((own, given)) = s.last_replaced_rate_hz {
        if s.replaced_rate_blocks > reported.replaced_rate_blocks {
            warnings.push(format!(
                "{} measured block(s) whose own {RATE_FIELD} ({} Hz) compare.sample_rate_hz {} Hz replaces (levels and times follow compare.sample_rate_hz)",
                s.replaced_rate_blocks - reported.replaced_rate_blocks,
                short_number(own),
                short_number(given)
            ));
        }
    }
    if !warnings.is_empty() && status.level == DiagnosticStatus::OK {
        status.level = DiagnosticStatus::WARN;
        status.message = warnings.join("; ");
    }
    *reported = s.clone();
}

/// Adds the live view's counters `s` to the node's status in `d`; messages it dropped
/// since the last report (`reported`: the counters then) raise an OK status to WARN.
pub fn annotate_live(d: &mut DiagnosticArray, s: &TapStats, reported: &mut TapStats) {
    let Some(status) = d.status.first_mut() else {
        return;
    };
    status.values.extend([
        KeyValue::new("live.forwarded_messages", s.forwarded),
        KeyValue::new("live.dropped_messages", s.dropped),
        KeyValue::new("live.clients", s.clients),
        KeyValue::new("live.refused_connections", s.refused),
    ]);
    if s.dropped > reported.dropped && status.level == DiagnosticStatus::OK {
        status.level = DiagnosticStatus::WARN;
        status.message = format!(
            "live view dropped {} message(s): its queue was full",
            s.dropped - reported.dropped
        );
    }
    *reported = *s;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn running() -> Health {
        Health {
            input_age_s: 0.01,
            ..Health::default()
        }
    }

    fn status(stats: &LoopStats) -> DiagnosticStatus {
        report(Time::from_nanos(0), &running(), stats, 0.01)
            .status
            .remove(0)
    }

    #[test]
    fn undecodable_input_in_the_period_turns_the_status_warn() {
        let mut stats = LoopStats::default();
        assert_eq!(status(&stats).level, DiagnosticStatus::OK);
        stats.undecodable_messages(3, Some("CDR: unexpected end of input".into()));
        let s = status(&stats);
        assert_eq!(s.level, DiagnosticStatus::WARN, "{}", s.message);
        assert!(s.message.contains("3 undecodable"), "{}", s.message);
        assert!(s.message.contains("unexpected end"), "{}", s.message);
        // The next period without any: OK again, the total carries on.
        stats.next_period();
        let s = status(&stats);
        assert_eq!(s.level, DiagnosticStatus::OK, "{}", s.message);
        let total = s.values.iter().find(|kv| kv.key == "undecodable_messages");
        assert_eq!(total.map(|kv| kv.value.as_str()), Some("3"));
    }

    #[test]
    fn a_huge_rejection_reason_is_bounded_in_message_and_values() {
        let mut stats = LoopStats {
            rejected: 1,
            last_rejection: Some(Rejected {
                receive_ns: 0,
                topic_kind: "surface_profile",
                field: "x".repeat(1 << 20),
                reason: "\u{7}y".repeat(1 << 19),
            }),
            ..LoopStats::default()
        };
        stats.undecodable_messages(1, Some("z".repeat(1 << 20)));
        let s = status(&stats);
        assert_eq!(s.level, DiagnosticStatus::WARN);
        assert!(
            s.message.len() < 1000,
            "message of {} bytes",
            s.message.len()
        );
        assert!(!s.message.contains('\u{7}'), "control character echoed");
        for kv in &s.values {
            assert!(
                kv.value.len() < 1000,
                "{} of {} bytes",
                kv.key,
                kv.value.len()
            );
        }
    }

    /// An OK status annotated with `stats`.
    fn annotated(stats: &MeasuredStats, reported: &mut MeasuredStats) -> DiagnosticStatus {
        let mut d = DiagnosticArray {
            status: vec![DiagnosticStatus::default()],
            ..DiagnosticArray::default()
        };
        annotate(&mut d, stats, reported);
        d.status.remove(0)
    }

    #[test]
    fn bad_measured_messages_turn_an_ok_status_warn_once() {
        let mut stats = MeasuredStats {
            messages: 12,
            bad: 2,
            last_bad: Some("the field holds no samples".into()),
            comparisons: 3,
            ..MeasuredStats::default()
        };
        let mut reported = MeasuredStats::default();
        let s = &annotated(&stats, &mut reported);
        assert_eq!(s.level, DiagnosticStatus::WARN);
        assert!(s
            .message
            .starts_with("2 bad measured message(s); last: the field"));
        let value = |k: &str| {
            s.values
                .iter()
                .find(|v| v.key == k)
                .map(|v| v.value.clone())
        };
        assert_eq!(value("compare.measured_messages").as_deref(), Some("12"));
        assert_eq!(value("compare.comparisons").as_deref(), Some("3"));
        // No new bad message: OK again, the counters stay.
        assert_eq!(annotated(&stats, &mut reported).level, DiagnosticStatus::OK);
        stats.bad += 1;
        assert!(annotated(&stats, &mut reported)
            .message
            .starts_with("1 bad"));
    }

    #[test]
    fn a_replaced_block_rate_turns_an_ok_status_warn_once() {
        let mut stats = MeasuredStats {
            messages: 5,
            replaced_rate_blocks: 5,
            last_replaced_rate_hz: Some((25_600.0, 51_200.0)),
            ..MeasuredStats::default()
        };
        let mut reported = MeasuredStats::default();
        let s = &annotated(&stats, &mut reported);
        assert_eq!(s.level, DiagnosticStatus::WARN);
        assert_eq!(
            s.message,
            "5 measured block(s) whose own sample_rate_hz (25600 Hz) compare.sample_rate_hz 51200 Hz replaces (levels and times follow compare.sample_rate_hz)"
        );
        assert!(s
            .values
            .iter()
            .any(|v| v.key == "compare.replaced_rate_blocks" && v.value == "5"));
        assert_eq!(annotated(&stats, &mut reported).level, DiagnosticStatus::OK);
        stats.replaced_rate_blocks += 2;
        assert!(annotated(&stats, &mut reported)
            .message
            .starts_with("2 measured block(s)"));
    }
}
