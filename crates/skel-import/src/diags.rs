//! Collecting diagnostics with a bound: a file with the same mistake on every line (an
//! unknown bone in each of 10 000 frames) gets the first [`PER_CODE`] of each code and a
//! note on the last one saying how many more there were.

use skel_diagnostics::{Code, Diagnostic, FileId, Label, Span};
use std::collections::HashMap;

/// How many diagnostics of one code are kept.
pub(crate) const PER_CODE: usize = 50;

pub(crate) struct Diags {
    pub file: FileId,
    list: Vec<Diagnostic>,
    counts: HashMap<Code, usize>,
}

impl Diags {
    pub fn new(file: FileId) -> Diags {
        Diags {
            file,
            list: Vec::new(),
            counts: HashMap::new(),
        }
    }

    pub fn span(&self, range: std::ops::Range<usize>) -> Span {
        Span::new(self.file, range)
    }

    pub fn push(&mut self, d: Diagnostic) {
        let n = self.counts.entry(d.code).or_default();
        *n += 1;
        if *n <= PER_CODE {
            self.list.push(d);
        }
    }

    /// A diagnostic at a byte range of this file.
    pub fn at(
        &mut self,
        code: Code,
        range: std::ops::Range<usize>,
        message: impl Into<String>,
        label: impl Into<String>,
        help: impl Into<String>,
    ) {
        let span = self.span(range);
        self.push(Diagnostic::new(code, message, Label::new(span, label)).with_help(help));
    }

    /// The diagnostics kept, with a note on the last of each code that was cut short.
    pub fn finish(mut self) -> Vec<Diagnostic> {
        for (&code, &n) in &self.counts {
            if n > PER_CODE {
                if let Some(last) = self.list.iter_mut().rev().find(|d| d.code == code) {
                    last.notes.push(format!(
                        "{} more {} diagnostics in this file are not shown",
                        n - PER_CODE,
                        code.as_str()
                    ));
                }
            }
        }
        self.list
    }
}
