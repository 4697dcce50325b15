//! The tree-sitter queries: every copy of every query, for every editor, compiles against its
//! grammar (so no query names a node or field the grammar lacks), and the fold, indent and
//! locals queries capture what their test files assert.
//!
//! The assertion files are `editors/tree-sitter/<grammar>/test/queries/<query>/*`, written
//! as tree-sitter's highlight tests are: a comment `/* ^ NAME */` (or `/* <- NAME */`, for the
//! column where the comment starts) says that a capture NAME holds the token above the arrow
//! (`!NAME`: that none does). The highlight tests themselves run in `tree-sitter test`; the
//! CLI's own runner for the other queries is broken in the pinned version 0.27.1 (it reads
//! each test file as the query), so these assertions are checked here.

use skel_tree_sitter::Grammar;
use std::path::{Path, PathBuf};
use tree_sitter::{Point, Query, QueryCursor, StreamingIterator, Tree};

fn editors() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../editors")
}

/// Every query file and the grammar it is for: the grammars' own and each editor's copies
/// (whose folders are named by the editor's name for the language).
fn query_files() -> Vec<(PathBuf, Grammar)> {
    let mut files = Vec::new();
    for grammar in Grammar::ALL {
        let helix_and_zed = match grammar {
            Grammar::Skel => "skel",
            Grammar::Coords => "skel-coords",
            Grammar::Moves => "skel-moves",
        };
        for folder in [
            editors()
                .join("tree-sitter")
                .join(grammar.folder())
                .join("queries"),
            editors().join("neovim/queries").join(grammar.name()),
            editors().join("helix/runtime/queries").join(helix_and_zed),
            editors().join("zed/languages").join(helix_and_zed),
        ] {
            let mut found: Vec<_> = std::fs::read_dir(&folder)
                .unwrap_or_else(|e| panic!("{}: {e}", folder.display()))
                .map(|entry| entry.unwrap().path())
                .filter(|path| path.extension().is_some_and(|e| e == "scm"))
                .collect();
            found.sort();
            assert!(!found.is_empty(), "no queries in {}", folder.display());
            files.extend(found.into_iter().map(|path| (path, grammar)));
        }
    }
    files
}

#[test]
fn every_query_of_every_editor_compiles_against_its_grammar() {
    let mut problems = Vec::new();
    let files = query_files();
    for (path, grammar) in &files {
        let source = std::fs::read_to_string(path).unwrap();
        if let Err(error) = Query::new(&grammar.language(), &source) {
            problems.push(format!("{}: {error}", path.display()));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // The grammars' 4 each, Neovim's 4, Helix's 3, Zed's 3 or 4.
    assert!(files.len() >= 44, "{} query files", files.len());
}

/// One assertion: at `position`, a capture `name` holds the token (or, `negative`, none does).
#[derive(Debug)]
struct Assertion {
    position: Point,
    name: String,
    negative: bool,
}

/// The assertion a comment holds, if any, at the comment's own row (the arrow's column).
fn parse_assertion(text: &str, start: Point) -> Option<Assertion> {
    let body = text.strip_prefix("/*")?.strip_suffix("*/")?.trim_start();
    let (column, rest) = if let Some(rest) = body.strip_prefix("<-") {
        (start.column, rest)
    } else {
        let caret = text.find('^')?;
        (start.column + caret, &text[caret + 1..text.len() - 2])
    };
    let rest = rest.trim();
    let (negative, name) = match rest.strip_prefix('!') {
        Some(name) => (true, name.trim()),
        None => (false, rest),
    };
    let valid = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.'));
    valid.then(|| Assertion {
        position: Point::new(start.row, column),
        name: name.to_string(),
        negative,
    })
}

/// The assertions of a test file, each moved up to the line it is about: the nearest line
/// above that is neither an assertion nor too short to have that column (as tree-sitter's
/// highlight tests do).
fn assertions(tree: &Tree, source: &str) -> Vec<Assertion> {
    let lines: Vec<&str> = source.lines().collect();
    let mut found = Vec::new();
    let mut cursor = tree.walk();
    'walk: loop {
        let node = cursor.node();
        if node.kind() == "comment" && node.start_position().row > 0 {
            if let Some(a) = parse_assertion(&source[node.byte_range()], node.start_position()) {
                found.push(a);
            }
        }
        if cursor.goto_first_child() {
            continue;
        }
        while !cursor.goto_next_sibling() {
            if !cursor.goto_parent() {
                break 'walk;
            }
        }
    }
    let assertion_rows: Vec<usize> = found.iter().map(|a| a.position.row).collect();
    for assertion in &mut found {
        let column = assertion.position.column;
        while assertion_rows.contains(&assertion.position.row)
            || lines[assertion.position.row].len() <= column
        {
            assertion.position.row -= 1;
        }
    }
    found
}

/// Checks one assertion file against `query`; the failures, one a line.
fn check_file(grammar: Grammar, query: &Query, path: &Path) -> Vec<String> {
    let source = std::fs::read_to_string(path).unwrap();
    let tree = grammar.parse(&source);
    let asserted = assertions(&tree, &source);
    let mut failures = Vec::new();
    if asserted.is_empty() {
        failures.push(format!("{}: no assertions", path.display()));
    }
    let mut cursor = QueryCursor::new();
    let mut captures: Vec<(String, Point, Point)> = Vec::new();
    let mut matches = cursor.matches(query, tree.root_node(), source.as_bytes());
    while let Some(m) = matches.next() {
        for capture in m.captures() {
            let name = query.capture_names()[capture.index as usize].to_string();
            let node = capture.node;
            captures.push((name, node.start_position(), node.end_position()));
        }
    }
    for a in &asserted {
        let holds = captures
            .iter()
            .any(|(name, start, end)| *name == a.name && *start <= a.position && a.position < *end);
        if holds == a.negative {
            failures.push(format!(
                "{}:{}:{}: {}a capture {}",
                path.display(),
                a.position.row + 1,
                a.position.column + 1,
                if a.negative { "unexpected " } else { "no " },
                a.name
            ));
        }
    }
    failures
}

#[test]
fn the_fold_indent_and_locals_queries_capture_what_their_tests_assert() {
    let mut failures = Vec::new();
    let mut files = 0;
    for grammar in Grammar::ALL {
        let folder = editors().join("tree-sitter").join(grammar.folder());
        for query_name in ["folds", "indents", "locals"] {
            let source = std::fs::read_to_string(folder.join(format!("queries/{query_name}.scm")))
                .expect("the query");
            let query = Query::new(&grammar.language(), &source).expect("it compiles");
            let tests = folder.join("test/queries").join(query_name);
            let mut paths: Vec<_> = std::fs::read_dir(&tests)
                .unwrap_or_else(|e| panic!("{}: {e}", tests.display()))
                .map(|entry| entry.unwrap().path())
                .collect();
            paths.sort();
            for path in paths {
                files += 1;
                failures.extend(check_file(grammar, &query, &path));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(files >= 9, "{files} assertion files");
}

/// The assertion reader itself, on a failing case: an assertion that names the wrong
/// capture is a failure, so the test above can fail.
#[test]
fn a_wrong_assertion_fails() {
    let grammar = Grammar::Skel;
    let dir = std::env::temp_dir().join(format!("skel-tree-sitter-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("wrong.skel");
    std::fs::write(
        &path,
        "begin body\n/*    ^ indent.branch */\nend\n/* <- !indent.branch */\n",
    )
    .unwrap();
    let query = Query::new(
        &grammar.language(),
        "(compound \"end\" @indent.branch) @indent.begin",
    )
    .unwrap();
    let failures = check_file(grammar, &query, &path);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(failures.len(), 2, "{failures:?}");
}
