//! "Any bytes in, a diagnostic out", through the checker and the tree printers: random and
//! mutated inputs (no panic, valid spans, sound figures), 100 000 levels of nesting on a small
//! stack (no recursion anywhere), megabyte names, a 100 MB file, invalid UTF-8, NUL bytes,
//! CRLF, tabs and unterminated comments.
//!
//! Rendering the same inputs (skel-report) is tested in the root package's
//! `tests/robustness.rs`: skel-model does not depend on skel-report.

// It reports what it measured on stderr (`--nocapture`); the print lints are for libraries.
#![allow(clippy::print_stderr)]

use proptest::prelude::*;
use skel_diagnostics::{Code, Diagnostic, FileId, Span};
use skel_model::display::{binary_tree, joint_tree};
use skel_model::{apply_coords_text, check_skeleton, Checked, NO_PARENT};
use skel_testkit::{fragment, mutate, mutation};
use std::time::{Duration, Instant};

const SKEL: FileId = FileId(0);
const COORDS: FileId = FileId(1);

/// Every case runs on a stack this small: an input-driven recursion would overflow it.
const SMALL_STACK: usize = 256 * 1024;

/// No case may take longer than this; the deep cases take well under a second each.
const DEADLINE: Duration = Duration::from_secs(120);

/// Depth of the deep-nesting cases.
const DEEP: usize = 100_000;

const SKELETONS: &[(&str, &str)] = &[
    ("human.skel", include_str!("../../../skeletons/human.skel")),
    (
        "dragon.skel",
        include_str!("../../../skeletons/dragon.skel"),
    ),
    ("hand.skel", include_str!("../../../skeletons/hand.skel")),
    (
        "figure1_dragon_declarations.skel",
        include_str!("../../../tests/fixtures/paper/figure1_dragon_declarations.skel"),
    ),
    (
        "figure2_human.skel",
        include_str!("../../../tests/fixtures/paper/figure2_human.skel"),
    ),
    (
        "hand_example.skel",
        include_str!("../../../tests/fixtures/paper/hand_example.skel"),
    ),
    (
        "index_limb.skel",
        include_str!("../../../tests/fixtures/paper/index_limb.skel"),
    ),
    (
        "wrist_compound.skel",
        include_str!("../../../tests/fixtures/paper/wrist_compound.skel"),
    ),
];

const COORD_FILES: &[(&str, &str)] = &[
    (
        "human.coords",
        include_str!("../../../skeletons/human.coords"),
    ),
    (
        "dragon.coords",
        include_str!("../../../skeletons/dragon.coords"),
    ),
    (
        "hand.coords",
        include_str!("../../../skeletons/hand.coords"),
    ),
];

/// Runs `f` on a small stack, within the deadline (see [`skel_testkit::bounded`]).
fn bounded<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    skel_testkit::bounded(what, SMALL_STACK, DEADLINE, f)
}

// ---- Invariants ----

fn check_span(texts: &[&str], span: Span, what: &str) -> Result<(), String> {
    let Some(text) = texts.get(span.file.0 as usize) else {
        return Err(format!("{what}: span {span:?} in an unknown file"));
    };
    let (start, end) = (span.start as usize, span.end as usize);
    if start > end || end > text.len() {
        return Err(format!(
            "{what}: span {start}..{end} outside the text (length {})",
            text.len()
        ));
    }
    if !text.is_char_boundary(start) || !text.is_char_boundary(end) {
        return Err(format!(
            "{what}: span {start}..{end} is not on character boundaries"
        ));
    }
    Ok(())
}

/// Every label within its file's text and on character boundaries; sorted.
fn check_diagnostics(texts: &[&str], diagnostics: &[Diagnostic]) -> Result<(), String> {
    for d in diagnostics {
        check_span(
            texts,
            d.primary.span,
            &format!("{} `{}` (primary)", d.code.as_str(), d.message),
        )?;
        for label in &d.secondary {
            check_span(
                texts,
                label.span,
                &format!(
                    "{} `{}` (secondary `{}`)",
                    d.code.as_str(),
                    d.message,
                    label.message
                ),
            )?;
        }
    }
    let key = |d: &Diagnostic| (d.primary.span.file, d.primary.span.start, d.code);
    if let Some(w) = diagnostics.windows(2).find(|w| key(&w[0]) > key(&w[1])) {
        return Err(format!(
            "diagnostics out of order: {:?} before {:?}",
            key(&w[0]),
            key(&w[1])
        ));
    }
    Ok(())
}

/// The figure is a well-formed pre-order tree, and the printers print all of it.
fn check_figure(texts: &[&str], checked: &Checked) -> Result<(), String> {
    let f = &checked.figure;
    let n = f.len();
    let lengths = [
        f.parent.len(),
        f.subtree_end.len(),
        f.depth.len(),
        f.axes.len(),
        f.declared_at.len(),
        f.placed_at.len(),
        f.positions.len(),
        f.coords_at.len(),
    ];
    if lengths.iter().any(|&l| l != n) {
        return Err(format!("figure arrays of different lengths: {lengths:?}"));
    }
    // A tree, or (when the top compound has no name, which is an error) a forest: roots have
    // no parent and depth 0; every other joint comes after its parent.
    let mut roots = 0;
    for j in 0..n {
        let p = f.parent[j];
        if p == NO_PARENT {
            roots += 1;
            if f.depth[j] != 0 || (j > 0 && !checked.has_errors()) {
                return Err(format!("joint {j} is a root at depth {}", f.depth[j]));
            }
        } else if p as usize >= j {
            return Err(format!("joint {j} has parent {p}: not pre-order"));
        } else if f.depth[j] != f.depth[p as usize] + 1 {
            return Err(format!(
                "joint {j}: depth {} under a parent of depth {}",
                f.depth[j], f.depth[p as usize]
            ));
        }
        let end = f.subtree_end[j] as usize;
        if end <= j || end > n {
            return Err(format!("joint {j}: subtree ends at {end}"));
        }
        check_span(texts, f.placed_at[j], "placement")?;
        if let Some(s) = f.declared_at[j] {
            check_span(texts, s, "declaration")?;
        }
        if let Some(s) = f.coords_at[j] {
            check_span(texts, s, "coordinates")?;
        }
        if f.joint(f.name(j as u32)).is_none() {
            return Err(format!(
                "joint {j} `{}` cannot be looked up",
                f.name(j as u32)
            ));
        }
    }
    let lines = joint_tree(f).lines().count();
    if lines != n {
        return Err(format!("the joint tree has {lines} lines for {n} joints"));
    }
    let binary = f.binary_tree();
    let lines = binary_tree(f).lines().count();
    if binary.nodes.len() != n + binary.extra_count() {
        return Err(format!(
            "the binary tree has {} nodes for {n} joints",
            binary.nodes.len()
        ));
    }
    // The printer shows the tree of the first root.
    if (roots <= 1 && lines != binary.nodes.len()) || lines > binary.nodes.len() {
        return Err(format!(
            "the binary tree has {lines} lines for {} nodes",
            binary.nodes.len()
        ));
    }
    Ok(())
}

/// Decodes, checks, applies coordinates and prints, checking every invariant.
fn run_all(skel: Vec<u8>, coords: Option<Vec<u8>>) -> Result<Checked, String> {
    bounded("check", move || {
        let (text, mut decode_diags) = skel_syntax::decode(&skel, SKEL);
        let mut checked = check_skeleton(&text, SKEL);
        checked.diagnostics.append(&mut decode_diags);
        skel_diagnostics::sort_diagnostics(&mut checked.diagnostics);
        check_diagnostics(&[&text], &checked.diagnostics)?;
        check_figure(&[&text], &checked)?;
        if let Some(coords) = coords {
            let (ctext, _) = skel_syntax::decode(&coords, COORDS);
            apply_coords_text(&mut checked, &ctext, COORDS);
            check_diagnostics(&[&text, &ctext], &checked.diagnostics)?;
            check_figure(&[&text, &ctext], &checked)?;
        }
        Ok(checked)
    })
}

fn codes(diagnostics: &[Diagnostic]) -> Vec<&'static str> {
    diagnostics.iter().map(|d| d.code.as_str()).collect()
}

// ---- Strategies (as in skel-syntax's tests/robustness.rs) ----

const FRAGMENTS: &[&str] = &[
    "begin",
    "end",
    "body",
    "(",
    ")",
    ":",
    ";",
    "x",
    "y",
    "z",
    "X",
    "-150",
    "0",
    "12.5",
    "1.2.3",
    "4x",
    "a-b",
    "/*",
    "*/",
    "/* c */",
    "@",
    "\0",
    "é",
    "\u{3000}",
    "\u{FFFD}",
    "\r\n",
    "\n",
    "\t",
    " ",
    "l_elbow",
    "l_knee",
    "body",
    "nan",
    "inf",
    "1e5",
    "999999999999999999999999999999",
    "0.1 0.2 0.3",
    "begin body",
    "begin body (a b c) end",
    "a: x 0 1;",
    "l_knee: 0.09 0.50 0.0;",
    "x 0 360",
    "x 10 20",
    "x 1000 -1000",
];

fn random_bytes() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        prop::collection::vec(any::<u8>(), 0..512),
        prop::collection::vec(fragment(FRAGMENTS), 0..160).prop_map(|parts| parts.concat()),
    ]
}

fn token_soup() -> impl Strategy<Value = Vec<u8>> {
    let token = prop_oneof![
        4 => prop::sample::select(vec!["begin", "end", "(", ")", ":", ";", "x", "y", "z", "/*", "*/", "@", "\0", "é", "\r\n", "\t", "body", "begin body"])
            .prop_map(str::to_string),
        3 => "[a-e]{1,2}",
        1 => "[+-]?[0-9]{1,4}(\\.[0-9]{0,3})?",
    ];
    let sep = prop::sample::select(vec![" ", " ", "\n", "\r\n", "\t", ""]);
    prop::collection::vec((token, sep), 0..200).prop_map(|parts| {
        parts
            .into_iter()
            .flat_map(|(t, s)| [t, s.to_string()])
            .collect::<String>()
            .into_bytes()
    })
}

/// A bundled skeleton and its coordinate file, each mutated (possibly not at all).
fn mutated_pair() -> impl Strategy<Value = (Vec<u8>, Vec<u8>)> {
    (
        0..COORD_FILES.len(),
        prop::collection::vec(mutation(FRAGMENTS), 0..6),
        prop::collection::vec(mutation(FRAGMENTS), 0..6),
    )
        .prop_map(|(i, ms, mc)| (mutate(SKELETONS[i].1, &ms), mutate(COORD_FILES[i].1, &mc)))
}

proptest! {
    #![proptest_config(skel_testkit::property_config(256))]

    #[test]
    fn random_bytes_check_and_print(skel in random_bytes(), coords in random_bytes()) {
        run_all(skel, Some(coords)).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn token_soup_checks_and_prints(skel in token_soup(), coords in token_soup()) {
        run_all(skel, Some(coords)).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn mutated_files_check_and_print((skel, coords) in mutated_pair()) {
        run_all(skel, Some(coords)).map_err(TestCaseError::fail)?;
    }

    /// A valid skeleton with random coordinate files, and random skeletons with valid ones.
    #[test]
    fn valid_and_random_files_together(i in 0..COORD_FILES.len(), garbage in random_bytes()) {
        run_all(SKELETONS[i].1.as_bytes().to_vec(), Some(garbage.clone())).map_err(TestCaseError::fail)?;
        run_all(garbage, Some(COORD_FILES[i].1.as_bytes().to_vec())).map_err(TestCaseError::fail)?;
    }
}

#[test]
fn bundled_figures_are_clean() {
    for i in 0..COORD_FILES.len() {
        let checked = run_all(
            SKELETONS[i].1.as_bytes().to_vec(),
            Some(COORD_FILES[i].1.as_bytes().to_vec()),
        )
        .unwrap();
        assert!(
            checked.diagnostics.is_empty(),
            "{}: {:?}",
            SKELETONS[i].0,
            codes(&checked.diagnostics)
        );
    }
}

// ---- 100 000 levels of nesting, on a small stack ----

/// Checks `text` on a small stack (and prints both trees); returns the result and the time.
fn deep(what: &str, text: String) -> (Checked, Duration) {
    let started = Instant::now();
    let checked = run_all(text.into_bytes(), None).unwrap_or_else(|e| panic!("{what}: {e}"));
    let elapsed = started.elapsed();
    eprintln!(
        "{what}: {} joints, {} diagnostics, {elapsed:?}",
        checked.figure.len(),
        checked.diagnostics.len()
    );
    (checked, elapsed)
}

fn max_depth(checked: &Checked) -> u32 {
    checked.figure.depth.iter().copied().max().unwrap_or(0)
}

#[test]
fn deep_nested_compounds() {
    // begin body begin j1 begin j2 ... begin jN leaf end ... end end
    let mut text = String::from("begin body\n");
    for i in 1..=DEEP {
        text.push_str(&format!("begin j{i} "));
    }
    text.push_str("leaf ");
    text.push_str(&"end ".repeat(DEEP));
    text.push_str("end\n");
    let (checked, _) = deep("nested compounds", text);
    assert!(
        checked.diagnostics.is_empty(),
        "{:?}",
        &codes(&checked.diagnostics)[..10.min(checked.diagnostics.len())]
    );
    assert_eq!(checked.figure.len(), DEEP + 2);
    assert_eq!(max_depth(&checked), DEEP as u32 + 1);
    assert_eq!(checked.figure.name(DEEP as u32 + 1), "leaf");
}

#[test]
fn a_limb_of_100_000_links() {
    let mut text = String::from("begin body (");
    for i in 0..DEEP {
        text.push_str(&format!(" j{i}"));
    }
    text.push_str(") end");
    let (checked, _) = deep("long limb", text);
    assert!(checked.diagnostics.is_empty());
    assert_eq!(checked.figure.len(), DEEP + 1);
    assert_eq!(max_depth(&checked), DEEP as u32);
    // The binary tree of a chain is a chain: no extra nodes.
    assert_eq!(checked.figure.binary_tree().extra_count(), 0);
}

/// `( a1 begin b1 ( a2 begin b2 ... leaf`, closed or not.
fn limbs_in_compounds(closed: bool) -> String {
    let mut text = String::from("begin body\n");
    for i in 1..=DEEP {
        text.push_str(&format!("( a{i} begin b{i} "));
    }
    text.push_str("leaf ");
    if closed {
        text.push_str(&"end ) ".repeat(DEEP));
        text.push_str("end\n");
    }
    text
}

#[test]
fn deep_limbs_in_compounds_closed() {
    let (checked, _) = deep("limbs in compounds, closed", limbs_in_compounds(true));
    assert!(
        checked.diagnostics.is_empty(),
        "{:?}",
        &codes(&checked.diagnostics)[..10.min(checked.diagnostics.len())]
    );
    assert_eq!(checked.figure.len(), 2 * DEEP + 2);
    assert_eq!(max_depth(&checked), 2 * DEEP as u32 + 1);
}

#[test]
fn deep_limbs_in_compounds_never_closed() {
    let text = limbs_in_compounds(false);
    let len = text.len() as u32;
    let (checked, _) = deep("limbs in compounds, never closed", text);
    // Ten openers reported one by one, innermost first, then one summary of the rest.
    let d = &checked.diagnostics;
    assert_eq!(d.len(), 11, "{:?}", codes(d));
    assert!(
        d.iter()
            .all(|d| matches!(d.code, Code::UnclosedCompound | Code::UnclosedLimb)),
        "{:?}",
        codes(d)
    );
    let summary = d
        .iter()
        .find(|d| d.message.contains("more compounds or limbs"))
        .expect("a summary");
    assert!(
        summary
            .message
            .starts_with(&format!("{} more", 2 * DEEP + 1 - 10)),
        "{}",
        summary.message
    );
    assert_eq!(
        summary.primary.span.start, 0,
        "the outermost is `begin body`"
    );
    // Each per-opener diagnostic points at its opener and at the end of the file.
    for d in d.iter().filter(|d| !d.message.contains("more compounds")) {
        assert_eq!(d.secondary[0].span.start, len);
    }
    // The figure still has every joint, at the right depth.
    assert_eq!(checked.figure.len(), 2 * DEEP + 2);
    assert_eq!(max_depth(&checked), 2 * DEEP as u32 + 1);
}

#[test]
fn deep_unclosed_compounds() {
    let mut text = String::from("begin body ");
    for i in 1..=DEEP {
        text.push_str(&format!("begin j{i} "));
    }
    let (checked, _) = deep("unclosed compounds", text);
    let d = &checked.diagnostics;
    assert_eq!(d.len(), 11, "{:?}", codes(d));
    assert!(d.iter().all(|d| d.code == Code::UnclosedCompound));
    assert_eq!(checked.figure.len(), DEEP + 1);
    assert_eq!(max_depth(&checked), DEEP as u32);
}

#[test]
fn unclosed_parens_at_depth() {
    for (what, text) in [
        ("100 000 `(` alone", "(".repeat(DEEP)),
        (
            "100 000 `(` in body",
            format!("begin body {}", "(".repeat(DEEP)),
        ),
        (
            "100 000 `( a` in body",
            format!("begin body {}", "( a ".repeat(DEEP)),
        ),
        ("100 000 `begin` without names", "begin ".repeat(DEEP)),
        (
            "100 000 `begin (`",
            format!("begin body {}", "begin ( ".repeat(DEEP)),
        ),
        (
            "100 000 `)`",
            format!("begin body {} end", ")".repeat(DEEP)),
        ),
        (
            "100 000 `end`",
            format!("begin body a end {}", "end ".repeat(DEEP)),
        ),
        (
            "100 000 declarations in a limb",
            format!("begin body ( {}", "a: ".repeat(DEEP)),
        ),
    ] {
        let (checked, elapsed) = deep(what, text);
        assert!(checked.has_errors(), "{what}: no error");
        assert!(elapsed < Duration::from_secs(30), "{what}: {elapsed:?}");
    }
}

#[test]
fn deep_nesting_with_errors_at_the_bottom() {
    // Every recovery at depth costs time proportional to the depth: the parser's recovery
    // limit keeps this bounded.
    let mut text = String::from("begin body ");
    for i in 1..=DEEP {
        text.push_str(&format!("begin j{i} "));
    }
    text.push_str(&"begin ; ( ( x: ".repeat(5000));
    let (checked, elapsed) = deep("errors at depth", text);
    assert!(checked.has_errors());
    assert!(elapsed < Duration::from_secs(60), "{elapsed:?}");
}

// ---- Names of any length ----

#[test]
fn megabyte_names() {
    const MB: usize = 1 << 20;
    let long = "a".repeat(MB);
    let long2 = format!("{}b", "a".repeat(MB - 1));
    let wide = "é".repeat(MB / 2);
    // Declared, placed, looked up; a near-miss suggestion between two megabyte names.
    let text =
        format!("{long}: x 0 90;\n{wide}: y -5 5;\nbegin body ({long} {wide}) ({long2}) end\n");
    let (checked, _) = deep("megabyte names", text);
    assert!(
        checked.diagnostics.is_empty(),
        "{:?}",
        codes(&checked.diagnostics)
    );
    let j = checked.figure.joint(&long).expect("the long name");
    assert_eq!(checked.figure.name(j).len(), MB);
    assert!(!checked.figure.is_rigid(j));
    assert!(checked.figure.joint(&wide).is_some());

    // Placed twice, declared twice, unknown in the coordinates, a megabyte number and word.
    let text = format!("{long}: x 0 90;\n{long}: x 0 90;\nbegin body ({long} {long}) end\n");
    let coords = format!("{long2}: 0 0 0;\n{long}: {} 0 0;\n", "9".repeat(MB));
    let checked = run_all(text.into_bytes(), Some(coords.into_bytes())).unwrap();
    let c = codes(&checked.diagnostics);
    for code in ["E0108", "E0204", "E0301"] {
        assert!(c.contains(&code), "{code} missing: {c:?}");
    }
    let text = format!("begin body ({}) end", "1.".repeat(MB / 2));
    let checked = run_all(text.into_bytes(), None).unwrap();
    assert!(codes(&checked.diagnostics).contains(&"E0003"));

    // Many long names, each misspelt: "did you mean" has a bounded amount of work.
    let names: Vec<String> = (0..3000)
        .map(|i| format!("{}{i}", "n".repeat(300)))
        .collect();
    let text = format!("begin body {} end", names.join(" "));
    let coords: String = names.iter().map(|n| format!("{n}x: 0 0 0;\n")).collect();
    let started = Instant::now();
    let checked = run_all(text.into_bytes(), Some(coords.into_bytes())).unwrap();
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "{:?}",
        started.elapsed()
    );
    assert_eq!(
        codes(&checked.diagnostics)
            .iter()
            .filter(|&&c| c == "E0301")
            .count(),
        // The first of the 3000, then one summary of the rest (skel_diagnostics::PER_CODE).
        skel_diagnostics::PER_CODE + 1
    );
    assert!(checked.diagnostics.iter().any(|d| d
        .message
        .starts_with(&format!("{} more E0301", 3000 - skel_diagnostics::PER_CODE))));
}

// ---- A 100 MB file ----

/// The size of the large file. 100 MB by default; `SKEL_BIG_MB` changes it.
fn big_size() -> usize {
    std::env::var("SKEL_BIG_MB")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100)
        << 20
}

#[test]
fn a_100_mb_file_checks_cleanly() {
    let size = big_size();
    let started = Instant::now();
    // Declarations for the first joints, then limbs of long, distinct names, repeated.
    let prefix = "segment_of_a_very_long_generated_tail_with_a_long_name_";
    let mut text = String::with_capacity(size + 4096);
    text.push_str("/* generated */\n");
    for i in 0..1000 {
        text.push_str(&format!("{prefix}{i}_0: x -45 45 y -10 10;\n"));
    }
    text.push_str("begin body\n");
    let mut i = 0;
    while text.len() < size {
        text.push_str("  (");
        for k in 0..10 {
            text.push_str(&format!(" {prefix}{i}_{k}"));
        }
        text.push_str(") /* a limb */\n");
        i += 1;
    }
    text.push_str("end\n");
    let len = text.len();
    let built = started.elapsed();
    let (checked, elapsed) = deep("big file", text);
    eprintln!(
        "big file: {} MB built in {built:?}, checked in {elapsed:?}",
        len >> 20
    );
    assert!(
        checked.diagnostics.is_empty(),
        "{:?}",
        &codes(&checked.diagnostics)[..10.min(checked.diagnostics.len())]
    );
    assert_eq!(checked.figure.len(), i * 10 + 1);
    assert!(!checked.figure.is_rigid(1));
}

// ---- Encodings, NUL, CRLF, tabs, comments ----

#[test]
fn invalid_utf8_is_reported_once_and_the_rest_is_checked() {
    let mut bytes = b"a: x 0 90;\n/* caf".to_vec();
    let bad_at = bytes.len();
    bytes.extend_from_slice(b"\xe9 */\nb: x 0 1 \xff\xfe;\nbegin body (a b) (c a) end\n");
    let checked = run_all(bytes, None).unwrap();
    let utf8: Vec<&Diagnostic> = checked
        .diagnostics
        .iter()
        .filter(|d| d.code == Code::InvalidUtf8)
        .collect();
    assert_eq!(utf8.len(), 1, "{:?}", codes(&checked.diagnostics));
    assert_eq!(utf8[0].primary.span.start as usize, bad_at);
    assert!(utf8[0].message.contains("0xe9"), "{}", utf8[0].message);
    assert!(
        utf8[0].notes[0].starts_with("3 invalid sequences"),
        "{:?}",
        utf8[0].notes
    );
    // The later duplicate placement is still found.
    assert!(
        codes(&checked.diagnostics).contains(&"E0204"),
        "{:?}",
        codes(&checked.diagnostics)
    );
    // And the joints after the bad bytes are in the figure.
    assert!(checked.figure.joint("c").is_some());
}

#[test]
fn nul_bytes_are_invalid_characters() {
    let text = "a: x 0 90;\nbegin body (a\0b) \0 end\n";
    let checked = run_all(text.as_bytes().to_vec(), None).unwrap();
    let nuls: Vec<u32> = checked
        .diagnostics
        .iter()
        .filter(|d| d.code == Code::InvalidCharacter)
        .map(|d| d.primary.span.start)
        .collect();
    let expected: Vec<u32> = text.match_indices('\0').map(|(i, _)| i as u32).collect();
    assert_eq!(nuls, expected, "{:?}", codes(&checked.diagnostics));
    assert!(checked.figure.joint("b").is_some());
    // A file of NUL bytes.
    let checked = run_all(vec![0; 10_000], None).unwrap();
    assert!(codes(&checked.diagnostics).contains(&"E0002"));
}

/// (code, line, column, message) of every diagnostic, lines and columns counted in
/// characters from 1, so that LF and CRLF files compare.
fn positions(text: &str, diagnostics: &[Diagnostic]) -> Vec<(&'static str, usize, usize, String)> {
    diagnostics
        .iter()
        .map(|d| {
            let at = d.primary.span.start as usize;
            let before = &text[..at];
            let line = before.matches('\n').count() + 1;
            let line_start = before.rfind('\n').map_or(0, |i| i + 1);
            let column = text[line_start..at].chars().count() + 1;
            // Messages quote the source: line breaks inside a quote differ, spaces do not.
            let message = d.message.replace("\r\n", "\n");
            (d.code.as_str(), line, column, message)
        })
        .collect()
}

#[test]
fn crlf_files_give_the_same_diagnostics_on_the_same_lines() {
    let broken = "a: x 0;\r\nb: y 1 2 3\nc: q 0 1;\n/* x */ begin body (a b\n  begin wrist\n  (c d 4)\n  )\nend extra\n/* open";
    let mut inputs: Vec<(&str, String)> =
        SKELETONS.iter().map(|(n, t)| (*n, t.to_string())).collect();
    inputs.push(("broken", broken.replace("\r\n", "\n")));
    for (name, lf) in inputs {
        let crlf = lf.replace('\n', "\r\n");
        let a = run_all(lf.clone().into_bytes(), None).unwrap();
        let b = run_all(crlf.clone().into_bytes(), None).unwrap();
        assert_eq!(
            positions(&lf, &a.diagnostics),
            positions(&crlf, &b.diagnostics),
            "{name}"
        );
        assert_eq!(joint_tree(&a.figure), joint_tree(&b.figure), "{name}");
        // Old Mac line ends (CR alone) are white space too.
        let cr = lf.replace('\n', "\r");
        let c = run_all(cr.into_bytes(), None).unwrap();
        assert_eq!(codes(&a.diagnostics), codes(&c.diagnostics), "{name}");
    }
    // Coordinate files as well.
    for (i, (name, coords)) in COORD_FILES.iter().enumerate() {
        let broken = format!("{coords}\nnobody: 1 2;\n{}", coords.lines().next().unwrap());
        for lf in [coords.to_string(), broken] {
            let crlf = lf.replace('\n', "\r\n");
            let skel = SKELETONS[i].1.as_bytes().to_vec();
            let a = run_all(skel.clone(), Some(lf.clone().into_bytes())).unwrap();
            let b = run_all(skel, Some(crlf.clone().into_bytes())).unwrap();
            let only = |t: &str, c: &Checked| {
                let d: Vec<Diagnostic> = c
                    .diagnostics
                    .iter()
                    .filter(|d| d.primary.span.file == COORDS)
                    .cloned()
                    .collect();
                positions(t, &d)
            };
            assert_eq!(only(&lf, &a), only(&crlf, &b), "{name}");
        }
    }
}

#[test]
fn tabs_are_white_space() {
    for (i, (name, skel)) in SKELETONS.iter().enumerate().take(COORD_FILES.len()) {
        let tabbed = skel.replace(' ', "\t");
        let coords = COORD_FILES[i].1.replace(' ', "\t\t");
        let checked = run_all(tabbed.into_bytes(), Some(coords.into_bytes())).unwrap();
        assert!(
            checked.diagnostics.is_empty(),
            "{name}: {:?}",
            codes(&checked.diagnostics)
        );
    }
    let checked = run_all(
        b"\t\ta:\tx\t0\t1;\tbegin\tbody\t(a\tb)\tend\t".to_vec(),
        None,
    )
    .unwrap();
    assert!(checked.diagnostics.is_empty());
}

#[test]
fn files_of_comment_openers() {
    // One comment that never ends, with a warning for its first inner `/*`.
    let text = "/* ".repeat(100_000);
    let checked = run_all(text.into_bytes(), None).unwrap();
    assert_eq!(codes(&checked.diagnostics), ["E0004", "W0005", "E0201"]);
    assert_eq!(checked.diagnostics[0].primary.span, Span::new(SKEL, 0..2));
    // `/*/*/*...`: `/*/` opens a comment that the next `*/` closes, and so on.
    for text in [
        "/*".repeat(100_000),
        "/*".repeat(100_001),
        "/*".to_string(),
        "/".to_string(),
        "*/".repeat(1000),
    ] {
        let checked = run_all(text.clone().into_bytes(), None).unwrap();
        assert!(checked.has_errors(), "{:?}", &text[..text.len().min(10)]);
    }
    // An unterminated comment after a valid skeleton: the skeleton is still checked.
    let checked = run_all(b"begin body (a a) end /* to be continued".to_vec(), None).unwrap();
    assert_eq!(codes(&checked.diagnostics), ["E0204", "E0004"]);
}
