//! Bounded, escaped quotes of outside text (a rejected value, a decoder's complaint) for
//! one-line messages: `/diagnostics`, `/rosout`, error lines. Whatever the input's size,
//! the quote stays short and prints no control characters.

/// Longest quote of outside text in a message (a rejected value, a reason), bytes.
pub const MAX_QUOTE_BYTES: usize = 240;
/// Longest quote of an outside name (a field), bytes.
pub const MAX_NAME_BYTES: usize = 64;

/// At most about `max_bytes` bytes of `text`, control characters escaped (`\u{1b}`, `\n`);
/// when `text` is cut, `…(N bytes)` follows, N the length of the whole text.
pub fn snippet(text: &str, max_bytes: usize) -> String {
    let mut out = String::with_capacity(max_bytes.min(text.len()) + 24);
    for (i, c) in text.char_indices() {
        if out.len() >= max_bytes {
            if i < text.len() {
                out.push_str(&format!("…({} bytes)", text.len()));
            }
            return out;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::snippet;

    #[test]
    fn short_text_is_kept_and_control_characters_are_escaped() {
        assert_eq!(snippet("measured", 64), "measured");
        assert_eq!(snippet("a\u{1b}[2Jb\n", 64), "a\\u{1b}[2Jb\\n");
        assert_eq!(snippet("", 64), "");
    }

    #[test]
    fn long_text_is_cut_and_its_length_said() {
        let s = snippet(&"é".repeat(1 << 20), 64);
        assert!(s.starts_with("éé"), "{s}");
        assert!(s.ends_with("…(2097152 bytes)"), "{s}");
        assert!(
            s.len() <= 64 + 2 + "…(2097152 bytes)".len(),
            "{} bytes",
            s.len()
        );
        // Exactly at the bound: nothing to cut.
        assert_eq!(snippet(&"x".repeat(64), 64), "x".repeat(64));
    }
}
