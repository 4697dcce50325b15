//! `skelfmt`'s library: the canonical formatter of skeleton (`.skel`) and coordinate
//! (`.coords`) files.
//!
//! Guarantees, each tested:
//! - **Every comment survives**, in order, at the place it belongs (see [`printer`]).
//! - **Idempotent**: `format(format(x)) == format(x)`.
//! - **The meaning is kept**: the checked model of the output equals the input's.
//! - **Never damages a file**: a file with syntax errors is refused (its diagnostics are
//!   returned), and every output is verified — the same tokens, the same comments — before
//!   it is returned ([`verify`]); a failed verification is an error, never a changed file.
//! - **The file's own line endings**, throughout: those of its first line break (see
//!   [`LineEnding`]), comments and `skelfmt: off` regions included.
//! - Never panics, never recurses on the file's depth.
//!
//! ```
//! let options = skel_fmt::FormatOptions::default();
//! let out = skel_fmt::format_skeleton("knee:x 0 +150;begin body (hip knee) end", &options).unwrap();
//! assert_eq!(out, "knee: x 0 150;\nbegin body\n  (hip knee)\nend\n");
//! ```

mod align;
pub mod config;
mod coords;
mod line_endings;
mod numbers;
mod options;
pub mod printer;
mod skeleton;

pub use line_endings::LineEnding;
pub use numbers::canonical as canonical_number;
pub use options::{FormatOptions, MAX_INDENT_LEVELS};

use skel_diagnostics::{Code, Diagnostic, FileId, Label, Span};
use skel_syntax::lexer::DifferenceKind;
use skel_syntax::token::{Tok, WordKind};
use skel_syntax::tree::{NodeKind, TopItem};

/// Which language a text is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    Skeleton,
    Coords,
}

impl FileKind {
    /// From a file name's extension: `.coords` is a coordinate file, anything else a skeleton.
    pub fn from_path(path: &std::path::Path) -> FileKind {
        match path.extension().and_then(|e| e.to_str()) {
            Some("coords") => FileKind::Coords,
            _ => FileKind::Skeleton,
        }
    }
}

/// Why a text was not formatted.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FormatError {
    /// The text has syntax errors (with `FileId(0)` spans); it is left as it is.
    Syntax(Vec<Diagnostic>),
    /// The formatter's own output failed verification: a bug, reported rather than written.
    Internal(String),
}

impl std::fmt::Display for FormatError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FormatError::Syntax(d) => write!(
                f,
                "{} syntax error(s)",
                d.iter().filter(|d| d.is_error()).count()
            ),
            FormatError::Internal(why) => write!(f, "internal formatter error: {why}"),
        }
    }
}

/// One replacement, for the language server.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TextEdit {
    pub range: std::ops::Range<usize>,
    pub new_text: String,
}

/// The problems that stop formatting: lexical and syntax errors (codes E00xx), including
/// the stray tokens the checker reports, which the formatter cannot place.
pub fn syntax_errors(text: &str, kind: FileKind) -> Vec<Diagnostic> {
    match kind {
        FileKind::Skeleton => skeleton_errors(text, &skel_syntax::parse_skeleton(text, FileId(0))),
        FileKind::Coords => coords_errors(text, &skel_syntax::parse_coords(text, FileId(0))),
    }
}

fn stops_formatting(d: &Diagnostic) -> bool {
    d.is_error() && d.code.as_str().starts_with("E00")
}

/// [`syntax_errors`] of a parsed skeleton: the parser's, then the checker's. The checker
/// runs (and its diagnostics are those of [`skel_model::check_skeleton`]) only when the tree
/// holds something it reports with an E00 code — a stray token (a number, `:`, `;`, `)`,
/// `end` or bad character where it cannot belong), a declaration inside or after the
/// description — or when the parser found errors; otherwise there is nothing to report, and
/// a clean file is not checked twice per format (the checker costs more than the parse and
/// the layout together). `tests/properties.rs` holds this to the full check.
fn skeleton_errors(text: &str, parsed: &skel_syntax::ParsedSkeleton) -> Vec<Diagnostic> {
    let tree = &parsed.tree;
    let mut after_description = false;
    let misplaced_declaration = tree.top.iter().any(|item| match item {
        TopItem::Node(_) => {
            after_description = true;
            false
        }
        TopItem::Decl(_) => after_description,
    });
    let checker_may_object = parsed.diagnostics.iter().any(Diagnostic::is_error)
        || misplaced_declaration
        || tree
            .nodes
            .iter()
            .any(|n| matches!(n.kind, NodeKind::Stray(_) | NodeKind::Decl(_)))
        || tree
            .words
            .iter()
            .any(|w| matches!(w.kind, WordKind::Bad(_)));
    if !checker_may_object {
        return Vec::new();
    }
    let mut diagnostics = parsed.diagnostics.clone();
    skel_model::check::build_figure(text, tree, &mut diagnostics);
    skel_diagnostics::sort_diagnostics(&mut diagnostics);
    diagnostics.retain(stops_formatting);
    diagnostics
}

/// [`syntax_errors`] of a parsed coordinate file.
fn coords_errors(text: &str, parsed: &skel_syntax::ParsedCoords) -> Vec<Diagnostic> {
    let mut d = parsed.diagnostics.clone();
    d.extend(parsed.tree.strays.iter().map(|&s| {
        Diagnostic::new(
            Code::StrayToken,
            format!("unexpected `{}` in a coordinate file", &text[s.range()]),
            Label::new(s, "expected a line `NAME: X Y Z;`"),
        )
    }));
    d.retain(stops_formatting);
    d
}

/// Formats a skeleton file.
pub fn format_skeleton(text: &str, options: &FormatOptions) -> Result<String, FormatError> {
    format(text, FileKind::Skeleton, options)
}

/// Formats a coordinate file.
pub fn format_coords(text: &str, options: &FormatOptions) -> Result<String, FormatError> {
    format(text, FileKind::Coords, options)
}

/// Formats a whole text.
pub fn format(text: &str, kind: FileKind, options: &FormatOptions) -> Result<String, FormatError> {
    layout(text, kind, options, false).map(|(out, _)| out)
}

/// Output spans of the constructs, for ranges: `(input span, output span)` pairs.
type Constructs = Vec<((usize, usize), (usize, usize))>;

/// Formats and verifies a text; with `ranges`, also says where each construct went.
fn layout(
    text: &str,
    kind: FileKind,
    options: &FormatOptions,
    ranges: bool,
) -> Result<(String, Constructs), FormatError> {
    options.validate().map_err(FormatError::Internal)?;
    let (out, constructs) = match kind {
        FileKind::Skeleton => {
            let parsed = skel_syntax::parse_skeleton(text, FileId(0));
            let errors = skeleton_errors(text, &parsed);
            if !errors.is_empty() {
                return Err(FormatError::Syntax(errors));
            }
            let (out, spans) = skeleton::format(text, &parsed.tree, options, ranges);
            let tree = &parsed.tree;
            verify(text, &out)?;
            let mut c = Constructs::new();
            if ranges {
                c.extend(
                    tree.decls
                        .iter()
                        .zip(&spans.decls)
                        .map(|(d, &o)| ((d.span.start as usize, d.span.end as usize), o)),
                );
                c.extend(
                    tree.nodes
                        .iter()
                        .zip(&spans.nodes)
                        .map(|(n, &o)| ((n.span.start as usize, n.span.end as usize), o)),
                );
            }
            (out, c)
        }
        FileKind::Coords => {
            let parsed = skel_syntax::parse_coords(text, FileId(0));
            let errors = coords_errors(text, &parsed);
            if !errors.is_empty() {
                return Err(FormatError::Syntax(errors));
            }
            let (out, spans) = coords::format(text, &parsed.tree, options);
            verify(text, &out)?;
            let c = parsed
                .tree
                .entries
                .iter()
                .zip(spans)
                .map(|(e, o)| ((e.span.start as usize, e.span.end as usize), o))
                .collect();
            (out, c)
        }
    };
    Ok((out, constructs))
}

/// Verifies that `output` is `input` laid out again, as [`format()`] does before it returns
/// anything: the same tokens in the same order (a number may be respelt, to the same
/// canonical spelling: [`canonical_number`]) and the same comments in the same order (each
/// with the same text, but for the style of its line breaks). White space is all that may
/// differ.
///
/// Every parser reads only the tokens' kinds and texts, so the same tokens are the same
/// parse: the same tree, the same diagnostics (none, for a file that formats) and, checked,
/// the same figure — its joints, axes, ranges, tree and, in a coordinate file, its
/// positions. The two texts are compared in one pass over both, without parsing either or
/// building their tokens (`skel_syntax::lexer::compare_lexemes`); the re-parse and tree
/// comparison that this replaces cost as much as formatting (docs/performance.md).
///
/// The error, [`FormatError::Internal`], says where the texts first differ.
pub fn verify(input: &str, output: &str) -> Result<(), FormatError> {
    if output.len() > skel_syntax::MAX_FILE_LEN {
        return Err(FormatError::Internal(format!(
            "the output is {} bytes long, more than skel reads",
            output.len()
        )));
    }
    let same_number = |(s_kind, s): (Tok, &str), (t_kind, t): (Tok, &str)| {
        s_kind == Tok::Number
            && t_kind == Tok::Number
            && numbers::canonical_cow(s) == numbers::canonical_cow(t)
    };
    let difference = match skel_syntax::lexer::compare_lexemes(
        input,
        output,
        same_number,
        line_endings::same_but_line_endings,
    ) {
        Ok(()) => return Ok(()),
        Err(d) => d,
    };
    let line = |text: &str, at: usize| text[..at].bytes().filter(|&b| b == b'\n').count() + 1;
    let what = match difference.kind {
        DifferenceKind::Token => "a token differs",
        DifferenceKind::Comment => "a comment changed, moved out of order or went missing",
    };
    Err(FormatError::Internal(format!(
        "{what} after formatting: {:?} (line {}) became {:?} (line {})",
        &input[difference.a.clone()],
        line(input, difference.a.start),
        &output[difference.b.clone()],
        line(output, difference.b.start),
    )))
}

/// Formats the smallest whole construct containing `range` (a declaration, a coordinate
/// line, a joint, a limb, a compound; or, when the range spans several top-level items, all
/// of them), as an edit to the original text. Whole lines are replaced, so the construct's
/// indentation is fixed too.
pub fn format_range(
    text: &str,
    range: std::ops::Range<usize>,
    kind: FileKind,
    options: &FormatOptions,
) -> Result<TextEdit, FormatError> {
    let (out, mut constructs) = layout(text, kind, options, true)?;
    // Constructs inside a `skelfmt: off` region were copied, not laid out, and have no output
    // span (it is empty): a range there is served by what encloses the region.
    constructs.retain(|&(_, (os, oe))| os < oe);
    let (lo, hi) = (
        range.start.min(text.len()),
        range.end.min(text.len()).max(range.start.min(text.len())),
    );
    let smallest = constructs
        .iter()
        .filter(|((s, e), _)| *s <= lo && hi <= *e)
        .min_by_key(|((s, e), _)| e - s)
        .copied();
    let ((s, e), (os, oe)) = match smallest {
        Some(c) => c,
        None => {
            // Spanning several constructs: cover all that overlap the range.
            let overlapping: Vec<_> = constructs
                .iter()
                .filter(|((s, e), _)| *s < hi.max(lo + 1) && lo < *e)
                .collect();
            match (
                overlapping.iter().min_by_key(|c| c.0 .0),
                overlapping.iter().max_by_key(|c| c.0 .1),
            ) {
                (Some(first), Some(last)) => ((first.0 .0, last.0 .1), (first.1 .0, last.1 .1)),
                _ => {
                    return Ok(TextEdit {
                        range: 0..text.len(),
                        new_text: out,
                    })
                }
            }
        }
    };
    let line_start = |t: &str, at: usize| t[..at].rfind('\n').map_or(0, |i| i + 1);
    let (s, os) = if text[line_start(text, s)..s].trim().is_empty()
        && out[line_start(&out, os)..os].trim().is_empty()
    {
        (line_start(text, s), line_start(&out, os))
    } else {
        (s, os)
    };
    Ok(TextEdit {
        range: s..e,
        new_text: out[os..oe].to_string(),
    })
}

/// A diagnostic for a text's first line, for front ends that need one for an internal error.
pub fn internal_error_diagnostic(why: &str) -> Diagnostic {
    Diagnostic::new(
        Code::UnexpectedToken,
        format!("skelfmt could not format this file: {why}"),
        Label::new(Span::new(FileId(0), 0..0), "not formatted"),
    )
    .with_help(
        "this is a bug in skelfmt: please report it with the file; the file was left unchanged",
    )
}
