//! Which `.mcap` files make a bag, and whether they fit together: the listing of
//! `metadata.yaml` (or of the directory), deduplicated, and the log-time overlap check.

use std::path::{Component, Path, PathBuf};

use super::metadata::{BagMetadata, Span};
use super::reader::Damage;
use super::METADATA_FILE;
use crate::error::{RecordingError, Result};

/// The files of the bag at `path` (a directory or one `.mcap`), in order, without duplicates,
/// and its parsed `metadata.yaml` when it was used. Tolerant: an unreadable `metadata.yaml`,
/// or one listing files that are missing, is noted in `damage` and the directory's `.mcap`
/// files are read instead.
pub(crate) fn bag_files(
    path: &Path,
    tolerant: bool,
    damage: &mut Vec<Damage>,
) -> Result<(Vec<PathBuf>, Option<BagMetadata>)> {
    if path.is_file() {
        return Ok((vec![path.to_path_buf()], None));
    }
    if !path.is_dir() {
        return Err(RecordingError::new(
            path,
            None,
            "no such bag directory or file",
        ));
    }
    let meta_path = path.join(METADATA_FILE);
    let metadata = if meta_path.exists() {
        match BagMetadata::read(&meta_path) {
            Ok(m) => Some(m),
            Err(e) if tolerant => {
                damage.push(Damage::of_error(e));
                None
            }
            Err(e) => return Err(e),
        }
    } else {
        None
    };
    let Some(m) = metadata else {
        return Ok((mcap_files(path)?, None));
    };
    let mut listed: Vec<PathBuf> = Vec::new();
    let mut missing = Vec::new();
    for rel in &m.relative_file_paths {
        // Older rosbag2 versions wrote `<bag>/<file>`; rosbags keeps the name.
        // A listing never reaches outside the bag directory (an absolute path
        // or `..` is looked up by its file name inside it).
        let inside = Path::new(rel)
            .components()
            .all(|c| matches!(c, Component::Normal(_) | Component::CurDir));
        let mut p = if inside {
            path.join(rel)
        } else {
            PathBuf::new()
        };
        if !p.is_file() {
            if let Some(name) = Path::new(rel).file_name() {
                p = path.join(name);
            }
        }
        if !p.is_file() {
            missing.push(p);
        } else if !listed.iter().any(|q| same_file(q, &p)) {
            // A file listed twice is read once.
            listed.push(p);
        }
    }
    if missing.is_empty() {
        return Ok((listed, Some(m)));
    }
    if !tolerant {
        return Err(RecordingError::new(
            &missing[0],
            None,
            "listed in metadata.yaml but missing",
        ));
    }
    for p in missing {
        damage.push(Damage {
            path: p,
            offset: None,
            reason: format!(
                "listed in {METADATA_FILE} but missing: the directory's .mcap files are read instead"
            ),
        });
    }
    Ok((mcap_files(path)?, None))
}

/// True when `a` and `b` name the same file (compared canonically when both resolve).
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

/// Lists `*.mcap` in `dir`, ordered by the split index of `<name>_<i>.mcap`, then by name.
pub(crate) fn mcap_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let rd = std::fs::read_dir(dir)
        .map_err(|e| RecordingError::new(dir, None, format!("cannot list: {e}")))?;
    let mut v: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "mcap"))
        .collect();
    let key = |p: &PathBuf| {
        let stem = p
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let n = stem
            .rsplit('_')
            .next()
            .and_then(|n| n.parse::<u64>().ok())
            .unwrap_or(u64::MAX);
        (n, stem)
    };
    v.sort_by_key(key);
    Ok(v)
}

/// The first file of `spans` (in order) whose log times overlap those of an earlier one, as
/// (its index, the earlier one's index, the reason). The split files of one bag follow each
/// other in log time: a file may start at the very time the one before ends (a split between
/// two messages of one time stamp), but never earlier. An overlap means that files of
/// different recordings, or the same file twice, were put in one bag.
pub(crate) fn first_overlap(spans: &[(&Path, Span)]) -> Option<(usize, usize, String)> {
    for (i, (_, s)) in spans.iter().enumerate() {
        let Some((a0, a1)) = s.bounds else { continue };
        for (j, (other, t)) in spans[..i].iter().enumerate() {
            let Some((b0, b1)) = t.bounds else { continue };
            if a0 < b1 && b0 < a1 {
                let reason = format!(
                    "log times {a0}..{a1} ns overlap those of {} ({b0}..{b1} ns): the files of one bag never overlap (the same recording twice?)",
                    other.display()
                );
                return Some((i, j, reason));
            }
        }
    }
    None
}
