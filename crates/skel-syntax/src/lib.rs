//! Syntax of skel's files: the lexer, the LALRPOP parsers generated from the formal grammars
//! in the workspace's `grammar/` folder, and flat syntax trees.
//!
//! Invariants:
//! - **Parsing never fails.** [`parse_skeleton`] and [`parse_coords`] return a tree *and*
//!   its diagnostics for any input; consumers work on partial trees.
//! - **No recursion on input depth.** Trees are flat arrays (see [`tree`]); the parsers are
//!   table-driven with heap stacks. 100 000 levels of nesting are fine.
//! - This crate knows nothing of joints' meaning (that is `skel-model`), files on disk,
//!   terminals or LSP. It does no I/O.
//!
//! One parser serves the checker, the formatter, the language server and the simulator.
//!
//! ```
//! use skel_diagnostics::FileId;
//! let parsed = skel_syntax::parse_skeleton("elbow: x 0 -150;\nbegin body (shoulder elbow wrist) end", FileId(0));
//! assert!(parsed.diagnostics.is_empty());
//! assert_eq!(parsed.tree.decls.len(), 1);
//! ```

pub mod builder;
#[cfg(test)]
mod differential_tests;
pub mod lexer;
pub mod moves;
pub mod token;
pub mod tree;

use builder::{CoordsBuilder, SkelBuilder};
use lexer::{Lexer, Opener};
use skel_diagnostics::{Code, Diagnostic, Diagnostics, FileId, Label, Span};
use std::borrow::Cow;

pub use moves::{parse_moves, MovesTree, ParsedMoves};
pub use tree::{CoordsTree, SkelTree};

#[allow(
    clippy::all,
    clippy::pedantic,
    unused_parens,
    unused_imports,
    dead_code
)]
mod generated {
    lalrpop_util::lalrpop_mod!(pub skeleton, "/skeleton.rs");
    lalrpop_util::lalrpop_mod!(pub coords, "/coords.rs");
    lalrpop_util::lalrpop_mod!(pub moves, "/moves.rs");
}

/// A parsed `.skel` file.
#[derive(Clone, Debug)]
pub struct ParsedSkeleton {
    pub tree: SkelTree,
    /// Lexical and syntax diagnostics, in source order.
    pub diagnostics: Vec<Diagnostic>,
}

/// A parsed `.coords` file.
#[derive(Clone, Debug)]
pub struct ParsedCoords {
    pub tree: CoordsTree,
    pub diagnostics: Vec<Diagnostic>,
}

/// Parses a skeleton file. Never fails and never panics.
pub fn parse_skeleton(text: &str, file: FileId) -> ParsedSkeleton {
    parse_skeleton_in(text, file, SkelTree::default())
}

/// [`parse_skeleton`], building the tree in the arrays of `recycled` (a tree from an earlier
/// parse, say), which it empties first: the same tree and diagnostics, without fresh memory
/// for a caller that parses again and again.
pub fn parse_skeleton_in(text: &str, file: FileId, recycled: SkelTree) -> ParsedSkeleton {
    parse_skeleton_lexed(text, file, recycled, Lexing::Merged)
}

/// How the skeleton parser's lexer hands over its tokens.
#[derive(Clone, Copy, Debug)]
enum Lexing {
    /// Well-formed constructs merged into one token each ([`Lexer::merging`]): the fast path.
    Merged,
    /// Every token on its own ([`Lexer::new`]): the reference the fast path must agree with
    /// (the crate's differential test).
    #[cfg(test)]
    TokenByToken,
}

fn parse_skeleton_lexed(
    text: &str,
    file: FileId,
    mut recycled: SkelTree,
    lexing: Lexing,
) -> ParsedSkeleton {
    let recoveries = std::cell::Cell::new(0);
    let merged = std::cell::RefCell::new(lexer::MergedCompounds::for_text(text.len()));
    let comments = std::mem::take(&mut recycled.comments);
    let mut builder = SkelBuilder::new(text, file, &recoveries, recycled, &merged);
    let mut lexer = match lexing {
        Lexing::Merged => Lexer::merging(text, file, &recoveries, &merged),
        #[cfg(test)]
        Lexing::TokenByToken => Lexer::new(text, file, &recoveries),
    };
    lexer.comments = comments;
    lexer.comments.clear();
    let result = generated::skeleton::FileParser::new().parse(&mut builder, lexer.by_ref());
    let mut diagnostics = Diagnostics::new();
    if let Err(error) = result {
        diagnostics.push(internal_error(text, file, &format!("{error:?}")));
    }
    let diagnostics = finish(diagnostics, &mut builder.sink, &lexer, text, file);
    ParsedSkeleton {
        tree: SkelTree {
            comments: lexer.comments,
            ..builder.tree
        },
        diagnostics,
    }
}

/// Parses a coordinate file. Never fails and never panics.
pub fn parse_coords(text: &str, file: FileId) -> ParsedCoords {
    let recoveries = std::cell::Cell::new(0);
    let mut builder = CoordsBuilder::new(text, file, &recoveries);
    let mut lexer = Lexer::new(text, file, &recoveries);
    // Brackets mean nothing in a coordinate file: strays, not unclosed constructs.
    lexer.structural = false;
    let result = generated::coords::FileParser::new().parse(&mut builder, lexer.by_ref());
    let mut diagnostics = Diagnostics::new();
    if let Err(error) = result {
        diagnostics.push(internal_error(text, file, &format!("{error:?}")));
    }
    let diagnostics = finish(diagnostics, &mut builder.sink, &lexer, text, file);
    ParsedCoords {
        tree: CoordsTree {
            comments: lexer.comments,
            ..builder.tree
        },
        diagnostics,
    }
}

/// Every diagnostic of a parse, in reading order: the lexer's (comments), the parser's, and
/// what is left open at the end of the file. Through one sink, capped per code.
fn finish(
    mut diagnostics: Diagnostics,
    sink: &mut builder::ErrorSink<'_>,
    lexer: &Lexer<'_>,
    text: &str,
    file: FileId,
) -> Vec<Diagnostic> {
    lexer::comment_diagnostics(text, &lexer.comments, &mut diagnostics);
    diagnostics.extend(sink.diagnostics.drain(..));
    if lexer.unclosed.is_empty() {
        diagnostics.extend(sink.at_eof.drain(..));
    } else {
        unclosed_at_eof(&mut diagnostics, &lexer.unclosed, text, file);
    }
    if let Some(at) = lexer.stopped_at {
        diagnostics.push(stopped_early(file, at));
    }
    let mut diagnostics = diagnostics.finish();
    skel_diagnostics::sort_diagnostics(&mut diagnostics);
    diagnostics
}

/// The diagnostic for a parse the lexer ended early, past [`lexer::MAX_RECOVERIES`] errors.
pub(crate) fn stopped_early(file: FileId, at: usize) -> Diagnostic {
    Diagnostic::new(
        Code::UnexpectedToken,
        format!(
            "too many syntax errors ({}): the rest of the file was not parsed",
            lexer::MAX_RECOVERIES
        ),
        Label::new(Span::new(file, at..at), "parsing stopped here"),
    )
    .with_help("fix the errors above and check again")
}

/// How many unclosed openers get a diagnostic each before the rest are summarised (in one
/// more diagnostic).
pub const UNCLOSED_REPORTED: usize = 10;

/// One diagnostic per `begin` or `(` still open at the end of the file, innermost first.
fn unclosed_at_eof(diagnostics: &mut Diagnostics, open: &[Opener], text: &str, file: FileId) {
    let eof = Span::new(file, text.len()..text.len());
    for opener in open.iter().rev().take(UNCLOSED_REPORTED) {
        diagnostics.push(match *opener {
            Opener::Begin(at) => {
                let at = at as usize;
                let head = head_after_begin(text, at);
                let span = Span::new(file, at..at + 5 + head.map_or(0, |h| h.len() + 1));
                Diagnostic::new(
                    Code::UnclosedCompound,
                    match head {
                        Some(h) => format!("`begin {h}` is never closed"),
                        None => "`begin` is never closed".to_string(),
                    },
                    Label::new(span, "this compound has no `end`"),
                )
                .with_secondary(eof, "the file ends here")
                .with_help("add `end` where the compound's dependents end")
            }
            Opener::Paren(at) => {
                let at = at as usize;
                Diagnostic::new(
                    Code::UnclosedLimb,
                    "unclosed limb at the end of the file",
                    Label::new(Span::new(file, at..at + 1), "this limb has no `)`"),
                )
                .with_secondary(eof, "the file ends here")
                .with_help("close the limb with `)` after its last joint")
            }
        });
    }
    if open.len() > UNCLOSED_REPORTED {
        let outermost = match open[0] {
            Opener::Begin(at) | Opener::Paren(at) => at as usize,
        };
        diagnostics.push(
            Diagnostic::new(
                Code::UnclosedCompound,
                format!(
                    "{} more compounds or limbs are never closed",
                    open.len() - UNCLOSED_REPORTED
                ),
                Label::new(
                    Span::new(file, outermost..outermost + 1),
                    "the outermost starts here",
                ),
            )
            .with_help("balance every `begin` with `end` and every `(` with `)`"),
        );
    }
}

fn head_after_begin(text: &str, begin_at: usize) -> Option<&str> {
    let rest = text.get(begin_at + 5..)?;
    let trimmed = rest.strip_prefix(' ')?;
    let end = trimmed
        .find(|c: char| !(c == '_' || c.is_alphanumeric()))
        .unwrap_or(trimmed.len());
    (end > 0).then(|| &trimmed[..end])
}

fn internal_error(text: &str, file: FileId, detail: &str) -> Diagnostic {
    Diagnostic::new(
        Code::UnexpectedToken,
        "the parser could not recover from a syntax error",
        Label::new(
            Span::new(file, text.len()..text.len()),
            "parsing stopped here",
        ),
    )
    .with_note(format!("parser state: {detail}"))
    .with_help("this is a bug in skel: please report it with the file")
}

/// The largest file skel reads: offsets are `u32`.
pub const MAX_FILE_LEN: usize = u32::MAX as usize;

/// Turns a file's bytes into text. Invalid UTF-8 is replaced (U+FFFD) and reported once, at
/// the first bad byte, so the rest of the file is still checked.
pub fn decode(bytes: &[u8], file: FileId) -> (Cow<'_, str>, Vec<Diagnostic>) {
    if bytes.len() > MAX_FILE_LEN {
        let diagnostic = Diagnostic::new(
            Code::FileTooLarge,
            format!(
                "the file is {} bytes long; skel reads files up to 4 GiB",
                bytes.len()
            ),
            Label::new(Span::new(file, 0..0), "not read"),
        );
        return (Cow::Borrowed(""), vec![diagnostic]);
    }
    match std::str::from_utf8(bytes) {
        Ok(text) => (Cow::Borrowed(text), Vec::new()),
        Err(error) => {
            let text = String::from_utf8_lossy(bytes).into_owned();
            let valid = error.valid_up_to();
            let count = count_invalid_sequences(bytes);
            let width = error.error_len().unwrap_or(1).max(1);
            // Offsets are in the decoded text: up to the first bad byte they agree.
            let diagnostic = Diagnostic::new(
                Code::InvalidUtf8,
                format!(
                    "the file is not valid UTF-8 (byte 0x{:02x} at offset {valid})",
                    bytes[valid]
                ),
                Label::new(
                    Span::new(file, valid..valid + '\u{FFFD}'.len_utf8()),
                    "invalid UTF-8 here",
                ),
            )
            .with_note(format!(
                "{count} invalid sequence{} replaced by U+FFFD ({width} byte{} at the first)",
                if count == 1 { "" } else { "s" },
                if width == 1 { "" } else { "s" }
            ))
            .with_help("save the file as UTF-8");
            (Cow::Owned(text), vec![diagnostic])
        }
    }
}

fn count_invalid_sequences(mut bytes: &[u8]) -> usize {
    let mut count = 0;
    loop {
        match std::str::from_utf8(bytes) {
            Ok(_) => return count,
            Err(e) => {
                count += 1;
                let skip = e.valid_up_to() + e.error_len().unwrap_or(bytes.len() - e.valid_up_to());
                bytes = &bytes[skip.max(1)..];
            }
        }
    }
}
