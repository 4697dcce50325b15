//! "Any bytes in, a diagnostic out": random bytes, token soup and mutated real files through
//! the decoder and both parsers. Each property asserts that nothing panics, that nothing hangs
//! or recurses on the input (every case runs in a thread with a small stack and a deadline),
//! that every span of the tree and of the diagnostics lies within the text and on character
//! boundaries, that diagnostics come sorted, and that parsing is deterministic.
//!
//! The deep-nesting and large-file cases are in `skel-model`'s and the root package's
//! `tests/robustness.rs`, which also run the checker, the tree printers and the renderers.

use proptest::prelude::*;
use proptest::sample::Index;
use skel_diagnostics::{Diagnostic, FileId, Span};
use skel_syntax::lexer::Lexer;
use skel_syntax::token::Tok;
use skel_syntax::tree::{CompoundParts, LimbParts, NodeKind, NO_HEAD};
use skel_syntax::{decode, parse_coords, parse_skeleton, ParsedCoords, ParsedSkeleton};
use skel_testkit::{fragment, mutate, mutation};
use std::time::Duration;

/// Not FileId(0), so that a span made with the wrong file id is caught.
const FILE: FileId = FileId(3);

/// Every case runs on a stack this small: an input-driven recursion would overflow it.
const SMALL_STACK: usize = 256 * 1024;

/// No case may take longer than this (the inputs are at most a few kilobytes).
const DEADLINE: Duration = Duration::from_secs(20);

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

const COORDS: &[(&str, &str)] = &[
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

fn all_files() -> impl Iterator<Item = &'static (&'static str, &'static str)> {
    SKELETONS.iter().chain(COORDS)
}

/// Runs `f` on a small stack, within the deadline (see [`skel_testkit::bounded`]).
fn bounded<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    skel_testkit::bounded(what, SMALL_STACK, DEADLINE, f)
}

// ---- Invariants ----

/// That a (checked) span covers exactly `word`.
fn check_text(text: &str, span: Span, word: &str) -> Result<(), String> {
    match &text[span.range()] {
        t if t == word => Ok(()),
        t => Err(format!("a `{word}` span {span:?} covers {t:?}")),
    }
}

fn check_span(text: &str, span: Span, what: &str) -> Result<(), String> {
    let (start, end) = (span.start as usize, span.end as usize);
    if span.file != FILE {
        return Err(format!("{what}: span {span:?} is in the wrong file"));
    }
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

fn check_diagnostics(text: &str, diagnostics: &[Diagnostic]) -> Result<(), String> {
    for d in diagnostics {
        check_span(
            text,
            d.primary.span,
            &format!("{} `{}` (primary)", d.code.as_str(), d.message),
        )?;
        for label in &d.secondary {
            check_span(
                text,
                label.span,
                &format!(
                    "{} `{}` (secondary `{}`)",
                    d.code.as_str(),
                    d.message,
                    label.message
                ),
            )?;
        }
        if d.message.is_empty() {
            return Err(format!("{} has an empty message", d.code.as_str()));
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

fn check_skeleton_tree(text: &str, parsed: &ParsedSkeleton) -> Result<(), String> {
    let tree = &parsed.tree;
    if tree.file != FILE {
        return Err("the tree has the wrong file id".into());
    }
    for decl in &tree.decls {
        check_span(text, decl.name, "declaration name")?;
        check_span(text, decl.span, "declaration")?;
        if let Some(semi) = decl.semi {
            check_span(text, semi, "declaration `;`")?;
        }
        if decl.words.0 > decl.words.1 || decl.words.1 as usize > tree.words.len() {
            return Err(format!(
                "declaration words {:?} outside the pool",
                decl.words
            ));
        }
    }
    for word in &tree.words {
        check_span(text, word.span, "word")?;
    }
    for (id, node) in tree.nodes.iter().enumerate() {
        check_span(text, node.span, "node")?;
        let (start, len) = node.children;
        if start as usize + len as usize > tree.children.len() {
            return Err(format!(
                "node {id}: children {start}+{len} outside the pool"
            ));
        }
        // Nodes are stored children before parents.
        for &child in tree.children(id as u32) {
            if child as usize >= id {
                return Err(format!("node {id} has child {child}, stored after it"));
            }
        }
        match node.kind {
            NodeKind::Compound { head, .. } => {
                if head != NO_HEAD && head as usize >= tree.heads.len() {
                    return Err(format!("node {id}: no compound head {head}"));
                }
                let Some(CompoundParts { begin, head, end }) = tree.compound(id as u32) else {
                    return Err(format!("node {id}: a compound without parts"));
                };
                check_span(text, begin, "`begin`")?;
                check_text(text, begin, "begin")?;
                if let Some(h) = head {
                    check_span(text, h, "compound head")?;
                }
                if let Some(e) = end {
                    check_span(text, e, "`end`")?;
                    check_text(text, e, "end")?;
                }
            }
            NodeKind::Limb { .. } => {
                let Some(LimbParts { open, close }) = tree.limb(id as u32) else {
                    return Err(format!("node {id}: a limb without parentheses"));
                };
                check_span(text, open, "`(`")?;
                check_text(text, open, "(")?;
                if let Some(c) = close {
                    check_span(text, c, "`)`")?;
                    check_text(text, c, ")")?;
                }
            }
            NodeKind::Decl(d) if d as usize >= tree.decls.len() => {
                return Err(format!("node {id}: no declaration {d}"))
            }
            _ => {}
        }
    }
    for item in &tree.top {
        match *item {
            skel_syntax::tree::TopItem::Decl(d) if d as usize >= tree.decls.len() => {
                return Err(format!("top: no declaration {d}"))
            }
            skel_syntax::tree::TopItem::Node(n) if n as usize >= tree.nodes.len() => {
                return Err(format!("top: no node {n}"))
            }
            _ => {}
        }
    }
    for c in &tree.comments {
        check_span(text, c.span, "comment")?;
    }
    check_diagnostics(text, &parsed.diagnostics)
}

fn check_coords_tree(text: &str, parsed: &ParsedCoords) -> Result<(), String> {
    let tree = &parsed.tree;
    for entry in &tree.entries {
        check_span(text, entry.name, "coordinate name")?;
        check_span(text, entry.span, "coordinate line")?;
        if let Some(semi) = entry.semi {
            check_span(text, semi, "coordinate `;`")?;
        }
        if entry.words.0 > entry.words.1 || entry.words.1 as usize > tree.words.len() {
            return Err(format!(
                "coordinate words {:?} outside the pool",
                entry.words
            ));
        }
    }
    for word in &tree.words {
        check_span(text, word.span, "coordinate word")?;
    }
    for &stray in &tree.strays {
        check_span(text, stray, "stray")?;
    }
    for c in &tree.comments {
        check_span(text, c.span, "comment")?;
    }
    check_diagnostics(text, &parsed.diagnostics)
}

/// Decodes `bytes` and parses the text both ways, checking every invariant.
fn parse_all(bytes: Vec<u8>) -> Result<(), String> {
    bounded("parse", move || {
        let (text, decode_diags) = decode(&bytes, FILE);
        check_diagnostics(&text, &decode_diags)?;
        match std::str::from_utf8(&bytes) {
            Ok(valid) => {
                if !decode_diags.is_empty() || *text != *valid {
                    return Err("valid UTF-8 was changed or reported".into());
                }
            }
            Err(e) => {
                if decode_diags.len() != 1
                    || decode_diags[0].primary.span.start as usize != e.valid_up_to()
                {
                    return Err(format!(
                        "invalid UTF-8 at {}: expected one E0001 there, got {decode_diags:?}",
                        e.valid_up_to()
                    ));
                }
            }
        }
        let skeleton = parse_skeleton(&text, FILE);
        check_skeleton_tree(&text, &skeleton)?;
        let coords = parse_coords(&text, FILE);
        check_coords_tree(&text, &coords)?;
        Ok(())
    })
}

fn codes(diagnostics: &[Diagnostic]) -> Vec<&'static str> {
    diagnostics.iter().map(|d| d.code.as_str()).collect()
}

// ---- Strategies ----

/// Pieces of the language and of what breaks it.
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
    "/",
    "*",
    "@",
    "\0",
    "é",
    "\u{3000}",
    "\u{FFFD}",
    "→",
    "\r\n",
    "\n",
    "\r",
    "\t",
    " ",
    "l_elbow",
    "épaule",
    "_",
    "+",
    ".",
    "1e5",
    "999999999999999999999999999999",
    "begin body",
    "begin body (a b c) end",
    "a: x 0 1;",
];

fn random_bytes() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        prop::collection::vec(any::<u8>(), 0..512),
        prop::collection::vec(fragment(FRAGMENTS), 0..160).prop_map(|parts| parts.concat()),
    ]
}

/// Tokens of the language, well-formed and not.
fn soup_token() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(vec!["begin", "end", "(", ")", ":", ";", "x", "y", "z", "/*", "*/", "@", "\0", "é", "\r\n", "\t", "body"])
            .prop_map(str::to_string),
        2 => "[a-z_][a-z0-9_]{0,8}",
        1 => "[A-Za-zé_][A-Za-z0-9_]{0,3}",
        1 => "[+-]?[0-9]{1,4}(\\.[0-9]{0,3})?",
        1 => "[0-9.+-]{1,5}",
    ]
}

fn separator() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        " ",
        " ",
        " ",
        "\n",
        "\r\n",
        "\t",
        "",
        "  \t ",
        "\u{3000}",
        "\u{00a0}",
        "\x0b",
        "\x0c",
        " /* c */ ",
    ])
}

fn token_soup() -> impl Strategy<Value = String> {
    prop::collection::vec((soup_token(), separator()), 0..200).prop_map(|parts| {
        let mut text = String::new();
        for (token, sep) in parts {
            text.push_str(&token);
            text.push_str(sep);
        }
        text
    })
}

fn mutated_file() -> impl Strategy<Value = Vec<u8>> {
    let files: Vec<&'static str> = all_files().map(|f| f.1).collect();
    (
        prop::sample::select(files),
        prop::collection::vec(mutation(FRAGMENTS), 1..8),
    )
        .prop_map(|(text, mutations)| mutate(text, &mutations))
}

// ---- Comments are trivia ----

/// The offsets between tokens: the start of the text, the end of every token and, inside a
/// label `NAME :`, the end of the name. Not the end of the text when an unterminated
/// comment runs to it (the zero-width closers the lexer adds there are inside the comment).
fn gaps(text: &str) -> Vec<usize> {
    let recoveries = std::cell::Cell::new(0);
    let mut lexer = Lexer::new(text, FILE, &recoveries);
    let mut gaps = vec![0];
    for token in lexer.by_ref() {
        let (_, tok, end) = token.expect("the lexer never fails");
        if let Tok::Label(name_end) = tok {
            gaps.push(name_end as usize);
        }
        gaps.push(end);
    }
    let inside_a_comment = |gap: usize| {
        lexer.comments.iter().any(|c| {
            let (start, end) = (c.span.start as usize, c.span.end as usize);
            let terminated = end - start >= 4 && text[start..end].ends_with("*/");
            start < gap && (gap < end || (gap == end && !terminated))
        })
    };
    gaps.retain(|&gap| !inside_a_comment(gap));
    gaps.sort_unstable();
    gaps.dedup();
    gaps
}

fn insert_comments(text: &str, at: &[usize], comment: &str) -> String {
    let mut out = String::with_capacity(text.len() + at.len() * comment.len());
    let mut from = 0;
    for &gap in at {
        out.push_str(&text[from..gap]);
        out.push_str(comment);
        from = gap;
    }
    out.push_str(&text[from..]);
    out
}

/// The codes of the diagnostics, sorted: a comment in a gap may reorder two diagnostics that
/// were at the same offset, one at the end of the token before the gap, one at the start of
/// the token after it.
fn code_set(diagnostics: &[Diagnostic]) -> Vec<&'static str> {
    let mut codes = codes(diagnostics);
    codes.sort_unstable();
    codes
}

/// Inserting comments between tokens adds, removes and changes no diagnostic.
fn comments_are_trivia(text: &str, at: &[usize], comment: &str) -> Result<(), String> {
    let before_skel = code_set(&parse_skeleton(text, FILE).diagnostics);
    let before_coords = code_set(&parse_coords(text, FILE).diagnostics);
    let commented = insert_comments(text, at, comment);
    let after = parse_skeleton(&commented, FILE);
    check_skeleton_tree(&commented, &after)?;
    if code_set(&after.diagnostics) != before_skel {
        return Err(format!(
            "skeleton: comments at {at:?} changed the diagnostics from {before_skel:?} to {:?}\nin {text:?}",
            code_set(&after.diagnostics)
        ));
    }
    let after = parse_coords(&commented, FILE);
    check_coords_tree(&commented, &after)?;
    if code_set(&after.diagnostics) != before_coords {
        return Err(format!(
            "coords: comments at {at:?} changed the diagnostics from {before_coords:?} to {:?}\nin {text:?}",
            code_set(&after.diagnostics)
        ));
    }
    Ok(())
}

proptest! {
    #![proptest_config(skel_testkit::property_config(384))]

    /// (a) Arbitrary bytes, and bytes built from the language's pieces.
    #[test]
    fn random_bytes_give_diagnostics_not_panics(bytes in random_bytes()) {
        parse_all(bytes).map_err(TestCaseError::fail)?;
    }

    /// (b) Random sequences of tokens, well-formed and not, with random white space.
    #[test]
    fn token_soup_parses_deterministically(text in token_soup()) {
        let result = bounded("token soup", move || {
            let first = parse_skeleton(&text, FILE);
            check_skeleton_tree(&text, &first)?;
            let second = parse_skeleton(&text, FILE);
            if first.diagnostics != second.diagnostics || format!("{:?}", first.tree) != format!("{:?}", second.tree) {
                return Err("two parses of one skeleton differ".to_string());
            }
            let first = parse_coords(&text, FILE);
            check_coords_tree(&text, &first)?;
            let second = parse_coords(&text, FILE);
            if first.diagnostics != second.diagnostics || format!("{:?}", first.tree) != format!("{:?}", second.tree) {
                return Err("two parses of one coordinate file differ".to_string());
            }
            Ok(())
        });
        result.map_err(TestCaseError::fail)?;
    }

    /// (c) The bundled files with byte ranges deleted, inserted, duplicated, swapped.
    #[test]
    fn mutated_files_give_diagnostics_not_panics(bytes in mutated_file()) {
        parse_all(bytes).map_err(TestCaseError::fail)?;
    }

    /// (d) Comments between the tokens of broken files change no diagnostic.
    #[test]
    fn comments_are_trivia_in_mutated_files(bytes in mutated_file(), picks in prop::collection::vec(any::<Index>(), 1..6)) {
        let result = bounded("comments", move || {
            let (text, _) = decode(&bytes, FILE);
            let gaps = gaps(&text);
            let mut at: Vec<usize> = picks.iter().map(|i| gaps[i.index(gaps.len())]).collect();
            at.sort_unstable();
            at.dedup();
            comments_are_trivia(&text, &at, "/* c */")
        });
        result.map_err(TestCaseError::fail)?;
    }

    /// (d) Comments between the tokens of token soup change no diagnostic.
    #[test]
    fn comments_are_trivia_in_token_soup(text in token_soup(), picks in prop::collection::vec(any::<Index>(), 1..6)) {
        let result = bounded("comments", move || {
            let gaps = gaps(&text);
            let mut at: Vec<usize> = picks.iter().map(|i| gaps[i.index(gaps.len())]).collect();
            at.sort_unstable();
            at.dedup();
            comments_are_trivia(&text, &at, "/* c */")
        });
        result.map_err(TestCaseError::fail)?;
    }
}

/// (d) Exhaustively: a comment in every gap between two tokens of every bundled file, one
/// gap at a time, and in all gaps at once.
#[test]
fn a_comment_between_any_two_tokens_of_a_valid_file_is_trivia() {
    bounded("comments everywhere", || {
        for (name, text) in all_files() {
            let gaps = gaps(text);
            assert!(gaps.len() > 5, "{name}: too few tokens");
            for comment in ["/* c */", " /* c */ ", "/**/", "/* multi\r\n line */"] {
                for &gap in &gaps {
                    if let Err(e) = comments_are_trivia(text, &[gap], comment) {
                        panic!("{name}: {e}");
                    }
                }
                if let Err(e) = comments_are_trivia(text, &gaps, comment) {
                    panic!("{name}, every gap: {e}");
                }
            }
        }
    });
}

/// The bundled skeletons and coordinate files parse without syntax errors, so the mutation
/// properties start from valid files.
#[test]
fn bundled_files_parse_cleanly() {
    for (name, text) in SKELETONS.iter().take(3) {
        let parsed = parse_skeleton(text, FILE);
        assert!(
            parsed.diagnostics.is_empty(),
            "{name}: {:?}",
            parsed.diagnostics
        );
    }
    for (name, text) in COORDS {
        let parsed = parse_coords(text, FILE);
        assert!(
            parsed.diagnostics.is_empty(),
            "{name}: {:?}",
            parsed.diagnostics
        );
    }
}

/// Regressions found by the properties above, kept as plain tests.
#[test]
fn known_hard_inputs() {
    let cases: &[&[u8]] = &[
        b"",
        b"/*",
        b"*/",
        b"a:",
        "a\u{3000}:".as_bytes(),
        "a /* c */ :".as_bytes(),
        "begin body (a b\u{3000}:".as_bytes(),
        "x:\u{3000}".as_bytes(),
        b"begin",
        b"begin begin begin",
        b"((((((((",
        b"))))))))",
        b"end end end",
        b"\xff\xfe\xfd",
        b"\xc3",
        b"a\0b",
        b"begin body ( a : ; ) end",
    ];
    for bytes in cases {
        if let Err(e) = parse_all(bytes.to_vec()) {
            panic!("{:?}: {e}", String::from_utf8_lossy(bytes));
        }
    }
}
