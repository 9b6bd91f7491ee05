//! Reading the text files users and bags name (parameter files, CSV tables,
//! traces, transfer functions, `metadata.yaml`): every read is capped, so
//! `/dev/zero`, a symlink to it or a huge file is a one-line error, not
//! unbounded memory; and error messages quote user data only as a short,
//! escaped snippet.

use std::io::Read;
use std::path::Path;

/// Largest text file any command reads, bytes (16 MiB: a measured trace of
/// 10⁵ rows per tooth is ~4 MB).
pub const MAX_TEXT_BYTES: u64 = 16 << 20;

/// Longest piece of user data an error message quotes, characters.
pub const SNIPPET_CHARS: usize = 16;

/// The UTF-8 text of the file at `path`, at most `max_bytes` long; else the
/// reason, on one line (the caller names the file).
pub fn read_text(path: &Path, max_bytes: u64) -> Result<String, String> {
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let meta = file.metadata().map_err(|e| e.to_string())?;
    if meta.is_dir() {
        return Err("is a directory, expected a file".into());
    }
    if meta.is_file() && meta.len() > max_bytes {
        return Err(too_large(max_bytes));
    }
    // Devices and pipes report no length: read one byte past the cap.
    let mut bytes = Vec::new();
    file.take(max_bytes + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large(max_bytes));
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        )
    })
}

fn too_large(max_bytes: u64) -> String {
    format!("larger than the {} MiB accepted", max_bytes >> 20)
}

/// `text` for an error message: escaped (no control characters or line
/// breaks), cut to [`SNIPPET_CHARS`] characters with `…` when longer.
pub fn snippet(text: &str) -> String {
    let mut out: String = text
        .chars()
        .take(SNIPPET_CHARS)
        .flat_map(char::escape_debug)
        .collect();
    if text.chars().nth(SNIPPET_CHARS).is_some() {
        out.push('…');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_are_capped_and_snippets_bounded() {
        let err = read_text(Path::new("/dev/zero"), 1 << 20).unwrap_err();
        assert!(err.contains("larger than the 1 MiB"), "{err}");
        assert!(read_text(Path::new("/"), 1 << 20)
            .unwrap_err()
            .contains("directory"));
        assert_eq!(snippet("a\nb"), "a\\nb");
        let long = "x".repeat(100);
        assert_eq!(snippet(&long).chars().count(), SNIPPET_CHARS + 1);
    }
}
