//! Where a row comes from: the provenance columns of every table.

use std::path::Path;

use gearnoise_core::config::ParamSet;
use gearnoise_recording::BagReader;
use gearnoise_session::error::Result;

use crate::columns::Table;

/// The provenance of one run: repeated on each of its rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// The gearnoise command that made the rows (`analyze`, `sweep`, …).
    pub command: String,
    /// The bag the run read, as given (None for commands without a bag).
    pub bag_path: Option<String>,
    /// Log time of the bag's first message, ns since the Unix epoch.
    pub bag_start_ns: Option<i64>,
    /// The gearnoise version (`CARGO_PKG_VERSION`).
    pub version: String,
}

impl Provenance {
    /// A run of `command` without a bag.
    pub fn of_command(command: &str) -> Self {
        Provenance {
            command: command.to_string(),
            bag_path: None,
            bag_start_ns: None,
            version: env!("CARGO_PKG_VERSION").to_string(),
        }
    }
}

impl Provenance {
    /// A run of `command` on the bag (directory or `.mcap` file) at `bag`:
    /// its path as given and the log time of its first message.
    pub fn of_bag(command: &str, bag: &Path) -> Result<Self> {
        Ok(Provenance::of_open_bag(
            command,
            bag,
            &BagReader::open(bag)?,
        ))
    }

    /// [`Self::of_bag`] of a bag already open (`reader`).
    pub fn of_open_bag(command: &str, bag: &Path, reader: &BagReader) -> Self {
        let start = reader.time_range().map(|(first, _)| first);
        Provenance {
            bag_path: Some(bag.display().to_string()),
            bag_start_ns: start.and_then(|ns| i64::try_from(ns).ok()),
            ..Provenance::of_command(command)
        }
    }
}

/// The parameter columns of one parameter set, made once for all its rows.
pub(crate) struct ParamsColumns {
    text: String,
    hash: String,
}

impl ParamsColumns {
    pub(crate) fn of(params: &ParamSet) -> Self {
        let text = params_text(params);
        let hash = hash_of(&text);
        ParamsColumns { text, hash }
    }
}

/// The provenance columns of one row, the last of every table.
pub(crate) fn push_provenance(t: &mut Table, provenance: &Provenance, params: &ParamsColumns) {
    t.text("bag_path", provenance.bag_path.as_deref());
    t.time_ns("bag_start_time", provenance.bag_start_ns);
    t.text("params_hash", Some(&params.hash));
    t.text("params_text", Some(&params.text));
    t.text("gearnoise_version", Some(&provenance.version));
}

/// The parameter set as text: the flat JSON object of every parameter by
/// dotted name, keys sorted (`params_text`).
pub fn params_text(params: &ParamSet) -> String {
    params.to_json().to_string()
}

/// FNV-1a (64 bit) of [`params_text`], 16 lowercase hex digits
/// (`params_hash`): equal parameter sets give equal hashes on every machine.
pub fn params_hash(params: &ParamSet) -> String {
    hash_of(&params_text(params))
}

fn hash_of(text: &str) -> String {
    format!("{:016x}", fnv1a64(text.as_bytes()))
}

fn fnv1a64(bytes: &[u8]) -> u64 {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u64::from(b)).wrapping_mul(PRIME))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_its_published_test_vectors() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn the_hash_follows_the_parameters() {
        let a = ParamSet::nasa_glenn();
        let mut b = a.clone();
        assert_eq!(params_hash(&a), params_hash(&b));
        b.apply_set("operating.speed_rpm=3000").unwrap();
        assert_ne!(params_hash(&a), params_hash(&b));
        assert_eq!(params_hash(&a).len(), 16);
    }
}
