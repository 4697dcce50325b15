//! The tree-sitter grammars and skel's LALRPOP grammars agree.
//!
//! **The verdict.** A file is syntax-clean for skel when its parse (`skel_syntax::parse_*`,
//! the lexer and the LALRPOP parser) reports no error: unclosed limbs, compounds and blocks,
//! a missing `;`, a `begin` without a name, an unexpected token, an unterminated comment.
//! What the checkers report after the parse is not syntax: unknown or twice-placed joints,
//! malformed words and bad characters (the grammars accept them as words, so each gets one
//! precise diagnostic), stray tokens, misplaced declarations, a bad axis, a `together` block
//! holding a `reset`. Warnings are not errors (`/*` inside a comment, W0005). Encoding is not
//! syntax either: both parsers read the text `skel_syntax::decode` makes of the bytes. A tree
//! is syntax-clean for tree-sitter when it has no ERROR or MISSING node.
//!
//! **The tests.** Every `.skel`, `.coords` and `.moves` file in the repository, then
//! thousands of mutations of them (fixed seeds), then corner cases written down here, get the
//! same verdict from both; and for every clean file both trees have the same constructs at the
//! same places (declarations, compounds, limbs, joints, words, strays, statements).

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use skel_diagnostics::{Diagnostic, FileId, Severity};
use skel_syntax::token::WordKind;
use skel_syntax::tree::NodeKind;
use skel_syntax::{decode, parse_coords, parse_moves, parse_skeleton};
use skel_testkit::{mutate, mutation};
use skel_tree_sitter::{first_syntax_error, Grammar};
use std::path::{Path, PathBuf};

const FILE: FileId = FileId(0);

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every file of the three languages in the repository, in a fixed order (build output,
/// npm packages and git's folder left out).
fn repository_files() -> Vec<(PathBuf, Grammar)> {
    let mut files = Vec::new();
    let mut folders = vec![repo_root()];
    while let Some(folder) = folders.pop() {
        let mut entries: Vec<_> = std::fs::read_dir(&folder)
            .unwrap_or_else(|e| panic!("read {}: {e}", folder.display()))
            .map(|entry| entry.expect("a folder entry").path())
            .collect();
        entries.sort();
        for path in entries {
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if path.is_dir() {
                if !matches!(name, "target" | "node_modules" | ".git") {
                    folders.push(path);
                }
            } else if let Some(grammar) = path
                .extension()
                .and_then(|e| e.to_str())
                .and_then(Grammar::for_extension)
            {
                files.push((path, grammar));
            }
        }
    }
    files.sort();
    files
}

/// skel's verdict: the parse's first error, if any.
fn skel_syntax_error(grammar: Grammar, text: &str) -> Option<Diagnostic> {
    let diagnostics = match grammar {
        Grammar::Skel => parse_skeleton(text, FILE).diagnostics,
        Grammar::Coords => parse_coords(text, FILE).diagnostics,
        Grammar::Moves => parse_moves(text, FILE).diagnostics,
    };
    diagnostics
        .into_iter()
        .find(|d| d.severity == Severity::Error)
}

/// Both verdicts on `text`, or a description of how they differ.
fn compare_verdicts(grammar: Grammar, text: &str) -> Result<bool, String> {
    let skel = skel_syntax_error(grammar, text);
    let tree = grammar.parse(text);
    let tree_sitter = first_syntax_error(&tree);
    match (&skel, &tree_sitter) {
        (None, None) => Ok(true),
        (Some(_), Some(_)) => Ok(false),
        (Some(d), None) => Err(format!(
            "skel reports {} `{}` at {:?}, tree-sitter finds no error:\n{}",
            d.code.as_str(),
            d.message,
            d.primary.span.range(),
            tree.root_node().to_sexp()
        )),
        (None, Some((range, kind))) => Err(format!(
            "tree-sitter finds {kind} at {range:?}, skel reports no error:\n{}",
            tree.root_node().to_sexp()
        )),
    }
}

// ---- The constructs of both trees ----

/// A construct at a place: `(start, end, what)`.
type Outline = Vec<(usize, usize, &'static str)>;

fn word_class(kind: WordKind) -> &'static str {
    match kind {
        WordKind::Name => "name",
        WordKind::Number => "number",
        WordKind::Bad(_) => "invalid",
    }
}

/// The constructs of skel's tree of a clean file.
fn skel_outline(grammar: Grammar, text: &str) -> Outline {
    let mut out = Outline::new();
    let mut push = |span: skel_diagnostics::Span, what| {
        out.push((span.start as usize, span.end as usize, what))
    };
    match grammar {
        Grammar::Skel => {
            let tree = parse_skeleton(text, FILE).tree;
            for decl in &tree.decls {
                push(decl.span, "declaration");
                push(decl.name, "joint");
                for word in tree.decl_words(decl) {
                    push(word.span, word_class(word.kind));
                }
            }
            for (id, node) in tree.nodes.iter().enumerate() {
                match node.kind {
                    NodeKind::Joint => push(node.span, "joint"),
                    NodeKind::Limb { .. } => push(node.span, "limb"),
                    NodeKind::Stray(_) => push(node.span, "stray"),
                    NodeKind::Decl(_) => {} // in `decls` already
                    NodeKind::Compound { .. } => {
                        push(node.span, "compound");
                        let parts = tree.compound(id as u32).expect("a compound");
                        push(
                            parts.head.expect("a clean file's compound has a head"),
                            "head",
                        );
                    }
                }
            }
        }
        Grammar::Coords => {
            let tree = parse_coords(text, FILE).tree;
            for entry in &tree.entries {
                push(entry.span, "entry");
                push(entry.name, "joint");
                for (i, word) in tree.entry_words(entry).iter().enumerate() {
                    let at = entry.words.0 + i as u32;
                    let what = if entry.axis == Some(at) {
                        "axis"
                    } else {
                        word_class(word.kind)
                    };
                    push(word.span, what);
                }
            }
            for &stray in &tree.strays {
                push(stray, "stray");
            }
        }
        Grammar::Moves => {
            use skel_syntax::moves::StmtKind;
            let tree = parse_moves(text, FILE).tree;
            for stmt in &tree.stmts {
                let what = match stmt.kind {
                    StmtKind::Bend | StmtKind::Pivot => "request",
                    StmtKind::Frame => "frame",
                    StmtKind::Reset => "reset",
                    StmtKind::Repeat => "repeat",
                    StmtKind::Together => "together",
                    StmtKind::Call => "call",
                };
                push(stmt.span, what);
            }
            for word in &tree.words {
                push(word.span, word_class(word.kind));
            }
        }
    }
    out.sort();
    out
}

/// The same constructs of a tree-sitter tree: each node kind says what it is (a request's
/// joint, axis and other names are all names to skel).
fn tree_sitter_outline(grammar: Grammar, text: &str) -> Outline {
    let tree = grammar.parse(text);
    let mut out = Outline::new();
    let mut cursor = tree.walk();
    // A pre-order walk with the cursor: no recursion on the depth.
    'walk: loop {
        let node = cursor.node();
        let what = match (grammar, node.kind()) {
            (_, "stray") => Some("stray"),
            (Grammar::Coords, "axis") if !node.is_named() => Some("axis"),
            (Grammar::Moves, "joint" | "axis") => Some("name"),
            (Grammar::Skel, "axis") => Some("name"),
            (_, kind) if node.is_named() => match kind {
                "declaration" | "compound" | "limb" | "joint" | "head" | "entry" | "name"
                | "number" | "invalid" | "request" | "frame" | "reset" | "repeat" | "together"
                | "call" => Some(kind_name(kind)),
                _ => None,
            },
            _ => None,
        };
        if let Some(what) = what {
            out.push((node.start_byte(), node.end_byte(), what));
        }
        // Strays are leaves to skel: their tokens are not words.
        if what != Some("stray") && cursor.goto_first_child() {
            continue;
        }
        while !cursor.goto_next_sibling() {
            if !cursor.goto_parent() {
                break 'walk;
            }
        }
    }
    out.sort();
    out
}

fn kind_name(kind: &str) -> &'static str {
    const KINDS: &[&str] = &[
        "declaration",
        "compound",
        "limb",
        "joint",
        "head",
        "entry",
        "name",
        "number",
        "invalid",
        "request",
        "frame",
        "reset",
        "repeat",
        "together",
        "call",
    ];
    KINDS.iter().find(|k| **k == kind).expect("a listed kind")
}

/// The first construct where the outlines differ, or `None`.
fn compare_outlines(grammar: Grammar, text: &str) -> Option<String> {
    let skel = skel_outline(grammar, text);
    let tree_sitter = tree_sitter_outline(grammar, text);
    if skel == tree_sitter {
        return None;
    }
    let at = skel.iter().zip(&tree_sitter).position(|(a, b)| a != b);
    let at = at.unwrap_or(skel.len().min(tree_sitter.len()));
    Some(format!(
        "skel has {:?}, tree-sitter has {:?} (construct {at} of {} and {})",
        skel.get(at),
        tree_sitter.get(at),
        skel.len(),
        tree_sitter.len()
    ))
}

// ---- The repository's files ----

#[test]
fn every_file_in_the_repository_gets_the_same_verdict_and_the_same_tree() {
    let files = repository_files();
    let mut problems = Vec::new();
    let mut counts = std::collections::BTreeMap::new();
    for (path, grammar) in &files {
        let bytes = std::fs::read(path).expect("read a file");
        let (text, _) = decode(&bytes, FILE);
        let shown = path.strip_prefix(repo_root()).unwrap_or(path).display();
        match compare_verdicts(*grammar, &text) {
            Ok(clean) => {
                *counts.entry((grammar.name(), clean)).or_insert(0) += 1;
                if clean {
                    if let Some(difference) = compare_outlines(*grammar, &text) {
                        problems.push(format!("{shown}: {difference}"));
                    }
                }
            }
            Err(why) => problems.push(format!("{shown}: {why}")),
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n\n"));
    // The test means something only if each language has files of both verdicts.
    for grammar in Grammar::ALL {
        for clean in [true, false] {
            let n = counts.get(&(grammar.name(), clean)).copied().unwrap_or(0);
            assert!(
                n > 0,
                "no {} file with clean = {clean}: {counts:?}",
                grammar.name()
            );
        }
    }
    eprintln!(
        "{} files, (language, clean) counts: {counts:?}",
        files.len()
    );
}

// ---- Mutations of them ----

/// Pieces the mutations insert: every token kind of the three languages, well-formed and
/// not, and the characters on which the lexers' rules turn.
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
    "-150",
    "0",
    "12.5",
    ".5",
    "5.",
    "+5",
    "1.2.3",
    "4x",
    "a-b",
    "_",
    "/*",
    "*/",
    "/* c */",
    "/",
    "*",
    "@",
    "\0",
    "é",
    "٣",
    "²",
    "\u{3000}",
    "\u{85}",
    "\u{FFFD}",
    "→",
    "\r\n",
    "\n",
    "\t",
    "axis",
    "axis 0 0 20 XYZ",
    "l_knee:",
    "bend",
    "pivot",
    "about",
    "over",
    "over 10",
    "repeat 2\n",
    "together\n",
    "frame",
    "reset",
    "end\n",
    "kneebend depth 30",
];

/// Mutated repository files of `grammar`, from the workspace's fixed seed
/// (`skel_testkit::property_config`): the verdicts agree on each, and so do the trees of the
/// clean ones.
fn mutations_agree(grammar: Grammar, cases: u32) {
    let texts: Vec<String> = repository_files()
        .into_iter()
        .filter(|(_, g)| *g == grammar)
        .map(|(path, _)| String::from_utf8_lossy(&std::fs::read(path).unwrap()).into_owned())
        .collect();
    let config = Config {
        failure_persistence: None,
        ..skel_testkit::property_config(cases)
    };
    let mut runner = TestRunner::new(config);
    let strategy = (
        prop::sample::select(texts),
        prop::collection::vec(mutation(FRAGMENTS), 1..6),
    );
    let result = runner.run(&strategy, |(text, mutations)| {
        let bytes = mutate(&text, &mutations);
        let (text, _) = decode(&bytes, FILE);
        let verdict = compare_verdicts(grammar, &text).map_err(TestCaseError::fail)?;
        if verdict {
            if let Some(difference) = compare_outlines(grammar, &text) {
                return Err(TestCaseError::fail(difference));
            }
        }
        Ok(())
    });
    if let Err(error) = result {
        panic!("{}: {error}", grammar.name());
    }
}

#[test]
fn mutated_skeletons_get_the_same_verdict() {
    mutations_agree(Grammar::Skel, 1500);
}

#[test]
fn mutated_coordinate_files_get_the_same_verdict() {
    mutations_agree(Grammar::Coords, 1500);
}

#[test]
fn mutated_scripts_get_the_same_verdict() {
    mutations_agree(Grammar::Moves, 1500);
}

// ---- Corner cases ----

/// `(grammar, text, clean)`: what both parsers must say.
const CORNERS: &[(Grammar, &str, bool)] = &[
    // Labels: a name then `:`, even across comments and lines; not a keyword or a bad word.
    (Grammar::Skel, "a /* c */ : x 0 1;", true),
    (Grammar::Skel, "a\n\n: x 0 1;", true),
    (Grammar::Skel, "4x: 1;", true), // a bad word, a stray `:`, a number, a stray `;`
    (Grammar::Skel, "begin: x;", false),
    (Grammar::Skel, "a: x 0 1", false),
    (Grammar::Skel, "a: x 0 b: y 1 2;", false),
    // Words are classified whole, wherever they stand.
    (Grammar::Skel, "begin a-b (c) end", false),
    (Grammar::Skel, "begin body a-b 1.2.3 4x @ é ² end", true),
    (Grammar::Skel, "begin b\u{0301}ody x end", true),
    (Grammar::Skel, "begin é end", true),
    (Grammar::Skel, "begin ٣ end", false), // a digit cannot start a name
    (Grammar::Skel, "begin _ end", true),
    // The description: strays, misplaced items, what a limb may hold.
    (Grammar::Skel, "end ) ; : 5", true),
    (Grammar::Skel, "begin body ) ; : 5 end", true),
    (Grammar::Skel, "begin body a: x 0 1; end", true),
    (Grammar::Skel, "(a b) c", true),
    (Grammar::Skel, "begin body ( a ) ( ) end", true),
    (Grammar::Skel, "begin body (a (b)) end", false),
    (Grammar::Skel, "begin body (a end) end", false),
    (Grammar::Skel, "begin body (a b: x;) end", false),
    (Grammar::Skel, "begin body (a 5 ; : b) end", true),
    (Grammar::Skel, "begin (a) end", false),
    (Grammar::Skel, "begin body", false),
    (Grammar::Skel, "begin body (a", false),
    (Grammar::Skel, "", true),
    // Comments: they do not nest, and one that never ends is an error.
    (Grammar::Skel, "/* a /* b */ begin body end", true),
    (Grammar::Skel, "/* a /* b */ c */", true), // `c`, `*`, `/`: a joint and two bad characters
    (Grammar::Skel, "begin body end /* never closed", false),
    (Grammar::Skel, "begin body end /", true),
    (Grammar::Skel, "begin body\u{3000}x\u{85}y end", true),
    (Grammar::Skel, "begin body x\0 end", true),
    // Coordinate files.
    (Grammar::Coords, "a: 1 2 3;", true),
    (Grammar::Coords, "a: 1 2 3 axis 0 0 20 XYZ;", true),
    (Grammar::Coords, "axis: 1 2 3 axis axis;", true),
    (Grammar::Coords, "a: axis;", true),
    (Grammar::Coords, "begin: 1 2 3;", true), // `begin` is a keyword: all strays
    (Grammar::Coords, "( ) : ; end 5 x", true),
    (Grammar::Coords, "a: 1 2 3", false),
    (Grammar::Coords, "a: 1 (2) 3;", false),
    (Grammar::Coords, "a: 1 b: 2;", false),
    (Grammar::Coords, "a: 1 end;", false),
    (Grammar::Coords, "/* open", false),
    // Scripts: line ends, blocks, requests, calls.
    (Grammar::Moves, "bend a x 1", true),
    (Grammar::Moves, "\n;\n bend a x 1 ;; bend b y 2\n\n", true),
    (Grammar::Moves, "bend a x 1 /* c\n */ over 2", true),
    (Grammar::Moves, "bend a x\n1", false),
    (Grammar::Moves, "bend a 1", true),
    (Grammar::Moves, "bend a b c d 1", true),
    (Grammar::Moves, "bend a x @", true),
    (Grammar::Moves, "bend a x 3x over 2.5.1", true),
    (
        Grammar::Moves,
        "pivot body about l_ankle r_ankle x 10 over 5",
        true,
    ),
    (Grammar::Moves, "pivot body about 10", false),
    (Grammar::Moves, "bend about x 1", false),
    (Grammar::Moves, "bend a x 1 over", false),
    (Grammar::Moves, "bend a x 1 2", false),
    (Grammar::Moves, "frame\nframe 3\nreset", true),
    (Grammar::Moves, "frame x", false),
    (Grammar::Moves, "reset 1", false),
    (Grammar::Moves, "repeat 2\nbend a x 1\nend", true),
    (Grammar::Moves, "repeat 2\nend\n", true),
    (Grammar::Moves, "repeat 2 bend a x 1\nend", false),
    (Grammar::Moves, "repeat\nend", false),
    (Grammar::Moves, "repeat 2\nbend a x 1 end", false),
    (Grammar::Moves, "repeat 2\nbend a x 1\n", false),
    (
        Grammar::Moves,
        "together over 4\n together\n reset\n end\nend",
        true,
    ),
    (Grammar::Moves, "together 4\nend", false),
    (
        Grammar::Moves,
        "kneebend depth 30 lean 5 ankles a b over 20",
        true,
    ),
    (Grammar::Moves, "kneebend over 20 depth 3", false),
    (Grammar::Moves, "walk", true),
    (Grammar::Moves, "end", false),
    (Grammar::Moves, "begin", false),
    (Grammar::Moves, "bend a: x 1", false),
    (Grammar::Moves, "bend (a) x 1", false),
    (Grammar::Moves, "bend a x 1 /* never closed", false),
    (Grammar::Moves, "", true),
];

#[test]
fn corner_cases_get_the_verdict_written_down() {
    let mut problems = Vec::new();
    for &(grammar, text, clean) in CORNERS {
        match compare_verdicts(grammar, text) {
            Ok(verdict) if verdict == clean => {
                if let Some(difference) = clean.then(|| compare_outlines(grammar, text)).flatten() {
                    problems.push(format!("{} {text:?}: {difference}", grammar.name()));
                }
            }
            Ok(verdict) => problems.push(format!(
                "{} {text:?}: both say clean = {verdict}, not {clean}",
                grammar.name()
            )),
            Err(why) => problems.push(format!("{} {text:?}: {why}", grammar.name())),
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
