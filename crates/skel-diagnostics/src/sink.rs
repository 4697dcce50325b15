//! The shared diagnostic sink: where every lexer, parser and checker puts what it finds, so
//! that garbage stays cheap. A file with the same mistake on every token (50 MB of `a a a`,
//! `;;;;`, `%%%%`) gets the first [`PER_CODE`] diagnostics of each code and then one summary
//! diagnostic saying how many more there were, instead of one diagnostic per token: the
//! memory and the output stay proportional to the number of *kinds* of mistakes, not to
//! the size of the input.

use crate::{Code, Diagnostic, FileId, Label, Span};
use std::collections::HashMap;

/// How many diagnostics of one code in one file are kept; the rest are counted, and
/// summarised in one diagnostic at the first of them.
pub const PER_CODE: usize = 100;

/// What the sink knows of one code in one file.
#[derive(Clone, Copy, Debug)]
struct Tally {
    /// Every diagnostic of the code offered so far, kept or not.
    seen: u64,
    /// Where the first one that was not kept is.
    first_omitted: Span,
}

/// Collects diagnostics, keeping at most [`PER_CODE`] of each code in each file.
///
/// ```
/// use skel_diagnostics::{Code, Diagnostic, Diagnostics, FileId, Label, Span, PER_CODE};
/// let mut sink = Diagnostics::new();
/// for at in 0..1000u32 {
///     let span = Span { file: FileId(0), start: at, end: at + 1 };
///     sink.push_with(Code::InvalidCharacter, span, || {
///         Diagnostic::new(Code::InvalidCharacter, "invalid character", Label::new(span, "here"))
///     });
/// }
/// let kept = sink.finish();
/// assert_eq!(kept.len(), PER_CODE + 1);
/// assert!(kept.last().unwrap().message.starts_with("900 more"));
/// ```
#[derive(Clone, Debug, Default)]
pub struct Diagnostics {
    kept: Vec<Diagnostic>,
    tallies: HashMap<(FileId, Code), Tally>,
}

impl Diagnostics {
    pub fn new() -> Diagnostics {
        Diagnostics::default()
    }

    /// Counts a diagnostic of `code` at `span`, which the caller keeps itself if this says
    /// `true` (for a producer that merges repeats of one diagnostic); [`Diagnostics::finish`]
    /// then gives only the summaries of what was not admitted.
    pub fn admit(&mut self, code: Code, span: Span) -> bool {
        let tally = self.tallies.entry((span.file, code)).or_insert(Tally {
            seen: 0,
            first_omitted: span,
        });
        tally.seen += 1;
        if tally.seen == PER_CODE as u64 + 1 {
            tally.first_omitted = span;
        }
        tally.seen <= PER_CODE as u64
    }

    /// Adds a diagnostic, unless [`PER_CODE`] of its code in its file are already kept.
    pub fn push(&mut self, diagnostic: Diagnostic) {
        if self.admit(diagnostic.code, diagnostic.primary.span) {
            self.kept.push(diagnostic);
        }
    }

    /// Adds the diagnostic `make` builds, calling it only if the diagnostic is kept: for a
    /// mistake that may stand on every token, whose message costs more than counting it.
    pub fn push_with(&mut self, code: Code, span: Span, make: impl FnOnce() -> Diagnostic) {
        if self.admit(code, span) {
            let diagnostic = make();
            debug_assert_eq!(diagnostic.code, code);
            self.kept.push(diagnostic);
        }
    }

    /// Whether a diagnostic of `code` in `file` would still be kept: for a producer that can
    /// skip work (a "did you mean" search) whose only use is the diagnostic.
    pub fn has_room(&self, code: Code, file: FileId) -> bool {
        self.tallies
            .get(&(file, code))
            .is_none_or(|t| t.seen < PER_CODE as u64)
    }

    /// The diagnostics kept so far (no summaries yet).
    pub fn kept(&self) -> &[Diagnostic] {
        &self.kept
    }

    /// Whether nothing was offered.
    pub fn is_empty(&self) -> bool {
        self.tallies.is_empty()
    }

    /// The diagnostics kept, then one summary for each code and file that had more than
    /// [`PER_CODE`], at the first one left out. Not sorted.
    pub fn finish(mut self) -> Vec<Diagnostic> {
        let mut cut: Vec<(&(FileId, Code), &Tally)> = self
            .tallies
            .iter()
            .filter(|(_, t)| t.seen > PER_CODE as u64)
            .collect();
        cut.sort_by_key(|(key, _)| **key);
        for (&(_, code), tally) in cut {
            self.kept.push(summary(code, tally));
        }
        self.kept
    }
}

impl Extend<Diagnostic> for Diagnostics {
    fn extend<I: IntoIterator<Item = Diagnostic>>(&mut self, iter: I) {
        for diagnostic in iter {
            self.push(diagnostic);
        }
    }
}

/// The one diagnostic that stands for the diagnostics of `code` that were not kept.
fn summary(code: Code, tally: &Tally) -> Diagnostic {
    let omitted = tally.seen - PER_CODE as u64;
    Diagnostic::new(
        code,
        format!(
            "{omitted} more {} diagnostic{} in this file are not shown ({})",
            code.as_str(),
            if omitted == 1 { "" } else { "s" },
            code.summary().trim_end_matches('.').to_lowercase(),
        ),
        Label::new(tally.first_omitted, "the first of them is here"),
    )
    .with_help(format!(
        "fix the first {PER_CODE} and check again; only {PER_CODE} diagnostics of each code are shown per file"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(code: Code, start: u32) -> Diagnostic {
        let span = Span {
            file: FileId(0),
            start,
            end: start + 1,
        };
        Diagnostic::new(code, "x", Label::new(span, "here"))
    }

    #[test]
    fn each_code_is_capped_on_its_own_and_summarised_once() {
        let mut sink = Diagnostics::new();
        for i in 0..250 {
            sink.push(at(Code::InvalidCharacter, i));
            if i < 30 {
                sink.push(at(Code::MalformedWord, i));
            }
        }
        assert!(!sink.has_room(Code::InvalidCharacter, FileId(0)));
        assert!(sink.has_room(Code::MalformedWord, FileId(0)));
        let out = sink.finish();
        let count = |c| out.iter().filter(|d| d.code == c).count();
        assert_eq!(count(Code::InvalidCharacter), PER_CODE + 1);
        assert_eq!(count(Code::MalformedWord), 30);
        let summary = out.last().unwrap();
        assert!(
            summary.message.starts_with("150 more E0002 diagnostics"),
            "{}",
            summary.message
        );
        assert_eq!(summary.primary.span.start, PER_CODE as u32);
    }

    #[test]
    fn files_are_capped_separately() {
        let mut sink = Diagnostics::new();
        for file in 0..3 {
            for i in 0..PER_CODE as u32 {
                let mut d = at(Code::InvalidCharacter, i);
                d.primary.span.file = FileId(file);
                sink.push(d);
            }
        }
        assert_eq!(sink.finish().len(), 3 * PER_CODE);
    }

    #[test]
    fn a_diagnostic_left_out_is_never_built() {
        let mut sink = Diagnostics::new();
        let mut built = 0;
        for i in 0..1000 {
            let d = at(Code::InvalidCharacter, i);
            sink.push_with(d.code, d.primary.span, || {
                built += 1;
                d
            });
        }
        assert_eq!(built, PER_CODE);
    }
}
