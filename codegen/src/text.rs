//! Text that crosses from a user's files into generated files and messages: the one
//! identifier rule, escapes for comments and TOML strings, SHA-256, bounded echoes of
//! user text, and numbers formatted for people.
//!
//! **Invariant:** a leaf module: it depends on nothing else in the crate, so
//! `description`, `symbolic` and `emit` can all use it without depending on each other.

use std::borrow::Cow;
use std::fmt::Write as _;

use sha2::{Digest, Sha256};

/// Rust's strict and reserved keywords (2021 edition), plus `gen` (2024).
const KEYWORDS: &[&str] = &[
    "abstract", "as", "async", "await", "become", "box", "break", "const", "continue", "crate",
    "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "gen", "if", "impl",
    "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub", "ref",
    "return", "self", "Self", "static", "struct", "super", "trait", "true", "try", "type",
    "typeof", "union", "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// The identifier rule: ASCII letters, digits and `_`, not starting with a digit, not
/// `_` alone. Every name from a description that becomes part of a Rust name obeys it.
pub fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    match chars.next() {
        Some(c) if c.is_ascii_alphabetic() || c == '_' => {}
        _ => return false,
    }
    s != "_" && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// True for a Rust keyword (strict or reserved).
pub fn is_keyword(name: &str) -> bool {
    KEYWORDS.contains(&name)
}

/// Turns `name` into a Rust identifier: `-`, `.` and spaces become `_`, a leading digit
/// gets a `_` prefix, a keyword gets a `_` suffix (`type` → `type_`).
///
/// # Errors
/// A message saying why when the name is empty, is `_`, starts with the generator's
/// reserved `__exodyn`, or holds other characters.
pub fn to_identifier(name: &str) -> Result<String, String> {
    if name.is_empty() {
        return Err("an empty name cannot be an identifier".into());
    }
    let mut out = String::with_capacity(name.len() + 1);
    for c in name.chars() {
        match c {
            'a'..='z' | 'A'..='Z' | '0'..='9' | '_' => out.push(c),
            '-' | '.' | ' ' => out.push('_'),
            other => {
                return Err(format!(
                    "character {} cannot appear in an identifier: use letters, digits, `_` or `-`",
                    quoted(&other.to_string(), 16)
                ))
            }
        }
    }
    if out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    if out.starts_with("__exodyn") {
        return Err(format!(
            "{} is reserved: names starting with `__exodyn` are the generator's",
            quoted(name, 64)
        ));
    }
    if out.chars().all(|c| c == '_') {
        return Err(format!(
            "{} is not usable as a name: it has no letter or digit",
            quoted(name, 64)
        ));
    }
    if is_keyword(&out) {
        out.push('_');
    }
    Ok(out)
}

/// Model names the loader rejects because the standalone crate or the generated module
/// tree would not build with them: the crate's own files (`lib`, `main`, `build`), the
/// crates it links (`core`, `std`, `alloc`, `libm`, the exodyn crates), names Cargo
/// reserves for packages or its output directories, and the items beside the module
/// (`Real`, `models`). Any name starting with `exodyn` is reserved as well.
pub const RESERVED_MODEL_NAMES: &[&str] = &[
    "lib",
    "main",
    "build",
    "core",
    "std",
    "alloc",
    "proc_macro",
    "test",
    "libm",
    "deps",
    "examples",
    "incremental",
    "models",
    "Real",
    "con",
    "prn",
    "aux",
    "nul",
];

/// Whether a model name is reserved (see [`RESERVED_MODEL_NAMES`]).
pub fn is_reserved_model_name(name: &str) -> bool {
    let lower = name.to_ascii_lowercase();
    RESERVED_MODEL_NAMES.contains(&name)
        || lower.starts_with("exodyn")
        || ["con", "prn", "aux", "nul"].contains(&lower.as_str())
        || (lower.len() == 4
            && (lower.starts_with("com") || lower.starts_with("lpt"))
            && lower.as_bytes()[3].is_ascii_digit())
}

/// A name close to `s` that obeys [`is_identifier`], for help lines.
pub fn suggest_identifier(s: &str) -> String {
    let mut out: String = s
        .chars()
        .take(64)
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if out.chars().next().is_none_or(|c| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    if out == "_" {
        out.push_str("name");
    }
    out
}

/// Whether `c` must not appear raw in a comment or a message: control characters (a
/// newline would end a `//` comment and start code) and the bidirectional-override
/// characters that make code read differently from how it compiles (CVE-2021-42574).
fn unsafe_in_text(c: char) -> bool {
    c.is_control()
        || matches!(c, '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}' | '\u{2028}' | '\u{2029}')
}

/// `s` made safe for one line of a `//` comment or a message: every control or
/// bidirectional-override character becomes its Rust escape (`\n`, `\u{202e}`).
pub fn one_line(s: &str) -> Cow<'_, str> {
    if !s.chars().any(unsafe_in_text) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if unsafe_in_text(c) {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// `s` as a TOML basic string, quotes included (TOML 1.0, §String).
pub fn toml_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if unsafe_in_text(c) => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// User text echoed in a message: made one line, and cut to `max` characters with a
/// count of what was left out, so that a megabyte name does not flood the terminal.
pub fn bounded(s: &str, max: usize) -> String {
    let total = s.chars().count();
    let shown: String = s.chars().take(max).collect();
    let shown = one_line(&shown).into_owned();
    if total > max {
        format!("{shown}… ({} more characters)", total - max)
    } else {
        shown
    }
}

/// [`bounded`] text in backticks.
pub fn quoted(s: &str, max: usize) -> String {
    format!("`{}`", bounded(s, max))
}

/// SHA-256 of `data` (FIPS 180-4), by the RustCrypto `sha2` crate.
pub fn sha256(data: &[u8]) -> [u8; 32] {
    Sha256::digest(data).into()
}

/// SHA-256 of `data` as 64 lower-case hex digits.
pub fn sha256_hex(data: &[u8]) -> String {
    let mut out = String::with_capacity(64);
    for b in sha256(data) {
        let _ = write!(out, "{b:02x}");
    }
    out
}

/// A number for people: at most four decimals, trailing zeros dropped (`59.13`, not
/// `59.129999999999995`; `-0` is `0`).
pub fn number(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_ident(input: &str, expected: &str) {
        assert_eq!(to_identifier(input).as_deref(), Ok(expected), "{input}");
    }

    #[test]
    fn valid_names_pass_through_or_are_fixed() {
        check_ident("q0", "q0");
        check_ident("left_knee", "left_knee");
        check_ident("left-knee", "left_knee");
        check_ident("hat.com", "hat_com");
        check_ident("2link", "_2link");
        check_ident("type", "type_");
        check_ident("Self", "Self_");
        check_ident("_private", "_private");
    }

    #[test]
    fn unfixable_names_are_rejected_with_the_reason() {
        assert!(to_identifier("").unwrap_err().contains("empty"));
        assert!(to_identifier("_").unwrap_err().contains("no letter"));
        assert!(to_identifier("--").unwrap_err().contains("no letter"));
        assert!(to_identifier("knee°").unwrap_err().contains('°'));
        assert!(to_identifier("__exodyn_x")
            .unwrap_err()
            .contains("reserved"));
        // A newline in a name is echoed escaped, never raw.
        let e = to_identifier("a\nb").unwrap_err();
        assert!(e.contains("\\n") && !e.contains('\n'), "{e}");
    }

    #[test]
    fn the_identifier_rule() {
        for ok in ["a", "_a", "a1", "A_b_2"] {
            assert!(is_identifier(ok), "{ok}");
        }
        for bad in ["", "_", "1a", "a-b", "a b", "é", "a.b"] {
            assert!(!is_identifier(bad), "{bad}");
        }
        assert_eq!(suggest_identifier("Left Knee"), "left_knee");
        assert_eq!(suggest_identifier("2"), "_2");
        assert_eq!(suggest_identifier(""), "_name");
    }

    #[test]
    fn comments_and_toml_are_escaped() {
        assert_eq!(one_line("a/b.yaml"), "a/b.yaml");
        assert_eq!(
            one_line("x\ncompile_error!(\"boom\");"),
            "x\\ncompile_error!(\"boom\");"
        );
        assert_eq!(one_line("a\u{202e}b"), "a\\u{202e}b");
        assert_eq!(toml_string("../runtime"), "\"../runtime\"");
        assert_eq!(toml_string("x\" }\n[patch]"), "\"x\\\" }\\n[patch]\"");
        assert_eq!(toml_string("a\\b\u{7f}"), "\"a\\\\b\\u007F\"");
    }

    #[test]
    fn echoes_are_bounded() {
        assert_eq!(bounded("short", 10), "short");
        let long = "x".repeat(1_000_000);
        let b = bounded(&long, 20);
        assert!(
            b.len() < 60 && b.ends_with("(999980 more characters)"),
            "{b}"
        );
        assert_eq!(quoted("a\tb", 10), "`a\\tb`");
    }

    #[test]
    fn numbers_for_people_drop_float_noise() {
        assert_eq!(number(59.129999999999995), "59.13");
        assert_eq!(number(2.0), "2");
        assert_eq!(number(-0.00001), "0");
        assert_eq!(number(0.12345), "0.1235");
    }

    #[test]
    fn sha256_matches_fips_180_2_vectors() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(
            sha256_hex(b""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
        assert_eq!(
            sha256_hex(b"abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1"
        );
    }
}
