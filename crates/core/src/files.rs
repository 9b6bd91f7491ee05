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

/// Longest piece of user data an error message quotes, bytes.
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

/// `text` for an error message: [`crate::snippet::snippet`] cut at
/// [`SNIPPET_CHARS`] bytes (control characters escaped, `…(N bytes)` when cut).
pub fn snippet(text: &str) -> String {
    crate::snippet::snippet(text, SNIPPET_CHARS)
}

/// Deepest nesting of YAML flow collections (`[`, `{`) accepted: checked
/// before parsing, in one pass, because the parser's own recursion limit is
/// reached only after quadratic work (100,000 `[` took 37 s).
pub const MAX_YAML_DEPTH: usize = 64;

/// `Ok` when `text` nests flow collections at most [`MAX_YAML_DEPTH`] deep
/// (brackets inside quotes and comments do not count); else the reason.
pub fn check_yaml_depth(text: &str) -> Result<(), String> {
    let (mut depth, mut quote, mut comment, mut prev) = (0usize, None, false, '\n');
    for (line, c) in text.chars().scan(1usize, |l, c| {
        let at = *l;
        *l += usize::from(c == '\n');
        Some((at, c))
    }) {
        match (quote, c) {
            _ if comment => comment = c != '\n',
            (None, '#') if prev.is_whitespace() => comment = true,
            // A quote opens a scalar only at a token start (`don't` is plain).
            (None, '\'' | '"') if prev.is_whitespace() || "[{,:".contains(prev) => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, '[' | '{') => {
                depth += 1;
                if depth > MAX_YAML_DEPTH {
                    return Err(format!(
                        "line {line}: nested deeper than {MAX_YAML_DEPTH} levels"
                    ));
                }
            }
            (None, ']' | '}') => depth = depth.saturating_sub(1),
            _ => {}
        }
        prev = c;
    }
    Ok(())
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
        assert_eq!(snippet(&long), "x".repeat(SNIPPET_CHARS) + "…(100 bytes)");
    }

    #[test]
    fn yaml_depth_counts_flow_brackets_outside_quotes_and_comments() {
        let deep = "[".repeat(MAX_YAML_DEPTH + 1);
        assert!(check_yaml_depth(&deep)
            .unwrap_err()
            .contains("deeper than 64"));
        let ok = "[".repeat(MAX_YAML_DEPTH) + &"]".repeat(MAX_YAML_DEPTH);
        assert_eq!(check_yaml_depth(&ok), Ok(()));
        let quoted = format!("a: '{deep}'\nb: \"{deep}\" # {deep}\nc: x#{{");
        assert_eq!(check_yaml_depth(&quoted), Ok(()));
        // An apostrophe inside a plain scalar opens no quote.
        assert!(check_yaml_depth(&format!("[don't, {deep}")).is_err());
    }
}
