//! What the fuzz targets share: how one input is split into several files, and the
//! invariants every diagnostic must hold. The targets are in `fuzz_targets/`; docs/testing.md
//! ("Fuzzing") says what each asserts.

use skel_diagnostics::{Diagnostic, FileId, Span};

/// Separates the files of one input (a skeleton and its coordinates; an ASF and its AMC; a
/// figure and a script). Text that is unlikely by chance and short for the fuzzer to insert
/// (it is in every dictionary).
pub const MARKER: &[u8] = b"\n@@@@\n";

/// The first `n` parts of `data`, split at [`MARKER`]; missing parts are empty, and the last
/// part keeps any further markers.
pub fn parts(data: &[u8], n: usize) -> Vec<&[u8]> {
    let mut parts = Vec::with_capacity(n);
    let mut rest = data;
    while parts.len() + 1 < n {
        match find(rest, MARKER) {
            Some(at) => {
                parts.push(&rest[..at]);
                rest = &rest[at + MARKER.len()..];
            }
            None => break,
        }
    }
    parts.push(rest);
    parts.resize(n, &[]);
    parts
}

/// Where `needle` first occurs in `haystack`.
pub fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

/// The first byte (the input's choices: which figure, which format, which options) and the
/// rest; an empty input chooses 0.
pub fn choice(data: &[u8]) -> (u8, &[u8]) {
    match data.split_first() {
        Some((&first, rest)) => (first, rest),
        None => (0, data),
    }
}

/// Panics unless every label of every diagnostic lies inside its file's text (`texts`, by
/// file id), on character boundaries, start before end.
pub fn assert_spans_inside(diagnostics: &[Diagnostic], texts: &[(FileId, &str)]) {
    for d in diagnostics {
        for label in std::iter::once(&d.primary).chain(&d.secondary) {
            if let Err(why) = span_inside(label.span, texts) {
                panic!("{why}: {d:?}");
            }
        }
    }
}

fn span_inside(span: Span, texts: &[(FileId, &str)]) -> Result<(), String> {
    let Some(&(_, text)) = texts.iter().find(|(file, _)| *file == span.file) else {
        return Err(format!("a span in an unknown file {:?}", span.file));
    };
    let (start, end) = (span.start as usize, span.end as usize);
    if start > end || end > text.len() {
        return Err(format!(
            "span {start}..{end} outside its {}-byte file",
            text.len()
        ));
    }
    if !text.is_char_boundary(start) || !text.is_char_boundary(end) {
        return Err(format!("span {start}..{end} not on character boundaries"));
    }
    Ok(())
}
