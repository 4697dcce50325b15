//! The tree-sitter grammars of skel's three languages (`editors/tree-sitter/`), compiled
//! into this crate from their committed `parser.c` and `scanner.c`, for the tests that hold
//! them to skel's own parser, the LALRPOP grammars in `grammar/`.
//!
//! Editors use the grammars; skel's toolchain never does (it has one parser, `skel-syntax`).
//! So this crate is a dev-dependency only: its tests check that both parsers give every file
//! the same verdict (`tests/agreement.rs`), that the scanner's Unicode tables are Rust's
//! (`tests/unicode.rs`), and that every editor's queries compile (`tests/queries.rs`).
//!
//! ```
//! use skel_tree_sitter::{first_syntax_error, Grammar};
//! let tree = Grammar::Skel.parse("l_elbow: x -150 0;\nbegin body (l_shoulder l_elbow) end\n");
//! assert_eq!(first_syntax_error(&tree), None);
//! let tree = Grammar::Skel.parse("begin body (l_shoulder l_elbow end\n");
//! assert!(first_syntax_error(&tree).is_some());
//! ```

use tree_sitter::{Language, Node, Parser, Tree};
use tree_sitter_language::LanguageFn;

extern "C" {
    fn tree_sitter_skel() -> *const ();
    fn tree_sitter_skel_coords() -> *const ();
    fn tree_sitter_skel_moves() -> *const ();
}

/// One of the three grammars.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Grammar {
    /// Skeletons, `.skel`: the language named `skel`.
    Skel,
    /// Coordinate files, `.coords`: `skel_coords`.
    Coords,
    /// Movement scripts, `.moves`: `skel_moves`.
    Moves,
}

impl Grammar {
    pub const ALL: [Grammar; 3] = [Grammar::Skel, Grammar::Coords, Grammar::Moves];

    /// The grammar of a file with this extension (`skel`, `coords`, `moves`).
    pub fn for_extension(extension: &str) -> Option<Grammar> {
        match extension {
            "skel" => Some(Grammar::Skel),
            "coords" => Some(Grammar::Coords),
            "moves" => Some(Grammar::Moves),
            _ => None,
        }
    }

    /// The language's name, as editors register it.
    pub fn name(self) -> &'static str {
        match self {
            Grammar::Skel => "skel",
            Grammar::Coords => "skel_coords",
            Grammar::Moves => "skel_moves",
        }
    }

    /// Its folder under `editors/tree-sitter/`.
    pub fn folder(self) -> &'static str {
        match self {
            Grammar::Skel => "skel",
            Grammar::Coords => "coords",
            Grammar::Moves => "moves",
        }
    }

    pub fn language(self) -> Language {
        // SAFETY: each function is the generated parser's, which returns a pointer to a
        // static TSLanguage, as `LanguageFn` requires.
        let function = match self {
            Grammar::Skel => unsafe { LanguageFn::from_raw(tree_sitter_skel) },
            Grammar::Coords => unsafe { LanguageFn::from_raw(tree_sitter_skel_coords) },
            Grammar::Moves => unsafe { LanguageFn::from_raw(tree_sitter_skel_moves) },
        };
        Language::new(function)
    }

    /// Parses `text` (which tree-sitter never refuses: a tree always comes back).
    pub fn parse(self, text: &str) -> Tree {
        let mut parser = Parser::new();
        parser
            .set_language(&self.language())
            .expect("the grammar's ABI is one this tree-sitter reads");
        parser
            .parse(text, None)
            .expect("no time-out or cancellation was set")
    }
}

/// Where a tree first has an ERROR or MISSING node, in pre-order: its byte range and kind.
/// `None` for a tree without any, which is tree-sitter's word for "no syntax error".
pub fn first_syntax_error(tree: &Tree) -> Option<(std::ops::Range<usize>, String)> {
    let root = tree.root_node();
    if !root.has_error() {
        return None;
    }
    // Down the first child that holds an error, iteratively (no recursion on the depth).
    let mut node: Node = root;
    loop {
        if node.is_error() || node.is_missing() {
            let kind = if node.is_missing() {
                format!("MISSING {}", node.kind())
            } else {
                "ERROR".to_string()
            };
            return Some((node.byte_range(), kind));
        }
        let mut cursor = node.walk();
        let next = node
            .children(&mut cursor)
            .find(|child| child.has_error() || child.is_missing());
        match next {
            Some(child) => node = child,
            // `has_error` without an erroneous child: the node itself (a leaf the parser
            // marked), which no grammar here makes; report it rather than say "no error".
            None => return Some((node.byte_range(), node.kind().to_string())),
        }
    }
}
