//! Collecting an imported file's diagnostics, through the shared sink
//! ([`skel_diagnostics::Diagnostics`]): a file with the same mistake on every line (an
//! unknown bone in each of 10 000 frames) gets the first [`skel_diagnostics::PER_CODE`] of
//! each code and one summary of the rest.

use skel_diagnostics::{Code, Diagnostic, Diagnostics, FileId, Label, Span};

pub(crate) struct Diags {
    pub file: FileId,
    sink: Diagnostics,
}

impl Diags {
    pub fn new(file: FileId) -> Diags {
        Diags {
            file,
            sink: Diagnostics::new(),
        }
    }

    pub fn span(&self, range: std::ops::Range<usize>) -> Span {
        Span::new(self.file, range)
    }

    pub fn push(&mut self, d: Diagnostic) {
        self.sink.push(d);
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
        self.sink.push_with(code, span, || {
            Diagnostic::new(code, message, Label::new(span, label)).with_help(help)
        });
    }

    /// The diagnostics kept, then a summary of each code that was cut short.
    pub fn finish(self) -> Vec<Diagnostic> {
        self.sink.finish()
    }
}
