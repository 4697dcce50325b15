//! The tree-sitter scanner's character tables (`editors/tree-sitter/common/unicode.h`) are
//! Rust's `char::is_alphabetic`, `is_numeric` and `is_whitespace`, which skel's lexer uses:
//! this test computes them and compares. After a Rust release with a new Unicode version it
//! fails; `SKEL_UPDATE_UNICODE=1 cargo test -p skel-tree-sitter --test unicode` writes the
//! file again (then regenerate nothing else: the grammars include it as it is).

use std::fmt::Write;
use std::path::PathBuf;

fn header_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../editors/tree-sitter/common/unicode.h")
}

/// The code points where `property` holds, as inclusive ranges.
fn ranges(property: fn(char) -> bool) -> Vec<(u32, u32)> {
    let mut ranges: Vec<(u32, u32)> = Vec::new();
    for c in (0..=char::MAX as u32).filter_map(char::from_u32) {
        if !property(c) {
            continue;
        }
        let c = c as u32;
        match ranges.last_mut() {
            // Surrogates are no chars: a range may not bridge them, which is fine.
            Some(last) if last.1 + 1 == c => last.1 = c,
            _ => ranges.push((c, c)),
        }
    }
    ranges
}

fn table(out: &mut String, name: &str, what: &str, property: fn(char) -> bool) {
    let ranges = ranges(property);
    writeln!(out, "// {what}: {} ranges.", ranges.len()).unwrap();
    writeln!(out, "static const int32_t {name}[][2] = {{").unwrap();
    for chunk in ranges.chunks(4) {
        let line: Vec<String> = chunk
            .iter()
            .map(|(a, b)| format!("{{0x{a:x}, 0x{b:x}}}"))
            .collect();
        writeln!(out, "  {},", line.join(", ")).unwrap();
    }
    writeln!(out, "}};\n").unwrap();
}

fn expected_header() -> String {
    let (major, minor, update) = char::UNICODE_VERSION;
    let mut out = format!(
        "// Rust's character classes, which skel's lexer uses (Unicode {major}.{minor}.{update}),\n\
         // for the tree-sitter scanner (scanner.h). Written by\n\
         // crates/skel-tree-sitter/tests/unicode.rs, which checks it: do not edit.\n\n\
         #ifndef SKEL_TREE_SITTER_UNICODE_H\n#define SKEL_TREE_SITTER_UNICODE_H\n\n\
         #include <stdint.h>\n\n"
    );
    table(
        &mut out,
        "skel_alphabetic",
        "char::is_alphabetic",
        char::is_alphabetic,
    );
    table(
        &mut out,
        "skel_numeric",
        "char::is_numeric",
        char::is_numeric,
    );
    table(
        &mut out,
        "skel_white_space",
        "char::is_whitespace",
        char::is_whitespace,
    );
    out.push_str("#endif\n");
    out
}

#[test]
fn the_scanner_tables_are_rusts_character_classes() {
    let expected = expected_header();
    let path = header_path();
    if std::env::var_os("SKEL_UPDATE_UNICODE").is_some() {
        std::fs::write(&path, &expected).expect("write unicode.h");
    }
    let actual = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        actual == expected,
        "{} is not Rust's character classes (Unicode {:?}): run \
         `SKEL_UPDATE_UNICODE=1 cargo test -p skel-tree-sitter --test unicode`",
        path.display(),
        char::UNICODE_VERSION
    );
}

/// The tables are used through the scanner, on characters the agreement test's files hardly
/// have: spot checks that the ranges mean what they say.
#[test]
fn the_ranges_hold_what_rust_says() {
    let alphabetic = ranges(char::is_alphabetic);
    let holds = |c: char| {
        alphabetic
            .iter()
            .any(|&(a, b)| a <= c as u32 && c as u32 <= b)
    };
    for c in ['a', 'Z', 'é', 'ß', 'Ж', '中', 'ª'] {
        assert!(holds(c), "{c:?} is alphabetic");
    }
    for c in ['0', '_', '-', ' ', '→', '\u{FFFD}', '٣'] {
        assert!(!holds(c), "{c:?} is not alphabetic");
    }
    let spaces = ranges(char::is_whitespace);
    assert!(spaces.contains(&(0x9, 0xd)) && spaces.contains(&(0x3000, 0x3000)));
}
