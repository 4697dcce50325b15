//! Rendering skel's diagnostics, with two reporting crates that have one job each:
//!
//! - **codespan-reporting** is the file database: [`SourceMap`] implements its [`Files`]
//!   trait (byte offsets to lines and columns for every format, with a column index of its
//!   own that stays O(1) on long lines), and its `Short` display style renders
//!   `--message-format short` (`file:line:col: severity[code]: message`).
//! - **ariadne** renders the rich, rustc-style report for people (`--message-format human`),
//!   with colour when the terminal has it.
//! - JSON (`--message-format json`) is serde's, with the same positions.
//!
//! This crate renders [`skel_diagnostics::Diagnostic`]s and nothing else: it knows no
//! grammar and no figure. The language server does its own position mapping (it needs UTF-16
//! columns) from the same diagnostics.

use codespan_reporting::files::Files;
use serde::Serialize;
use skel_diagnostics::{Diagnostic, FileId, Severity, Span};

/// The files diagnostics point into: names and texts, with line indexes. It is the
/// codespan-reporting file database ([`Files`]), with a column index that stays O(1) on
/// megabyte-long lines (codespan's default counts characters from the line start, which is
/// quadratic when a long line has many diagnostics).
#[derive(Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

struct SourceFile {
    name: String,
    text: String,
    line_starts: Vec<u32>,
    /// `char_blocks[k]`: characters in `text[..k * CHAR_BLOCK]`.
    char_blocks: Vec<u32>,
}

const CHAR_BLOCK: usize = 1024;

impl SourceFile {
    fn new(name: String, text: String) -> SourceFile {
        let line_starts = codespan_reporting::files::line_starts(&text)
            .map(|s| s as u32)
            .collect();
        let mut char_blocks = Vec::with_capacity(text.len() / CHAR_BLOCK + 1);
        let mut chars = 0u32;
        for chunk in text.as_bytes().chunks(CHAR_BLOCK) {
            char_blocks.push(chars);
            chars += chunk.iter().filter(|&&b| (b as i8) >= -0x40).count() as u32;
        }
        char_blocks.push(chars);
        SourceFile {
            name,
            text,
            line_starts,
            char_blocks,
        }
    }

    /// Characters in `text[..offset]`.
    fn chars_before(&self, offset: usize) -> usize {
        let block = offset / CHAR_BLOCK;
        let base = self.char_blocks.get(block).copied().unwrap_or(0) as usize;
        let from = block * CHAR_BLOCK;
        base + self.text.as_bytes()[from.min(offset)..offset]
            .iter()
            .filter(|&&b| (b as i8) >= -0x40)
            .count()
    }

    fn line_index(&self, offset: usize) -> usize {
        self.line_starts
            .partition_point(|&s| s as usize <= offset)
            .saturating_sub(1)
    }

    fn line_start(&self, line: usize) -> usize {
        self.line_starts
            .get(line)
            .map_or(self.text.len(), |&s| s as usize)
    }
}

/// A 1-based line and column; columns count Unicode scalar values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Position {
    pub line: usize,
    pub column: usize,
}

impl SourceMap {
    pub fn new() -> SourceMap {
        SourceMap::default()
    }

    /// Adds a file and returns its id, which spans into it must carry.
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> FileId {
        self.files.push(SourceFile::new(name.into(), text.into()));
        FileId(self.files.len() as u32 - 1)
    }

    /// A file the command cannot read or write, E0901, as a diagnostic like any other: the
    /// file is registered with no text, so every format shows it (human and short as
    /// `error[E0901]: message`, JSON inside the one document, at line 1, column 1).
    pub fn file_error(
        &mut self,
        name: impl Into<String>,
        message: impl Into<String>,
    ) -> Diagnostic {
        self.whole_file(name, skel_diagnostics::Code::UnreadableFile, message)
    }

    /// A diagnostic about a file or folder as a whole, with nothing to quote (as
    /// [`SourceMap::file_error`]).
    pub fn whole_file(
        &mut self,
        name: impl Into<String>,
        code: skel_diagnostics::Code,
        message: impl Into<String>,
    ) -> Diagnostic {
        let file = self.add(name, String::new());
        Diagnostic::new(
            code,
            message,
            skel_diagnostics::Label::new(Span::new(file, 0..0), "this file"),
        )
    }

    /// The id the next [`add`](SourceMap::add) will return, for spans made before adding.
    pub fn next_id(&self) -> FileId {
        FileId(self.files.len() as u32)
    }

    fn file(&self, file: FileId) -> Option<&SourceFile> {
        self.files.get(file.0 as usize)
    }

    pub fn name(&self, file: FileId) -> &str {
        self.file(file).map_or("<unknown>", |f| f.name.as_str())
    }

    pub fn text(&self, file: FileId) -> &str {
        self.file(file).map_or("", |f| f.text.as_str())
    }

    /// Line and column of a byte offset (clamped into the file).
    pub fn position(&self, file: FileId, offset: u32) -> Position {
        let Some(f) = self.file(file) else {
            return Position { line: 1, column: 1 };
        };
        let offset = (offset as usize).min(f.text.len());
        let line = f.line_index(offset);
        let column = f.chars_before(offset) - f.chars_before(f.line_start(line)) + 1;
        Position {
            line: line + 1,
            column,
        }
    }

    /// The length in bytes of the line holding `offset`.
    pub fn line_len(&self, file: FileId, offset: u32) -> usize {
        let Some(f) = self.file(file) else { return 0 };
        let line = f.line_index((offset as usize).min(f.text.len()));
        f.line_start(line + 1) - f.line_start(line)
    }
}

impl<'a> Files<'a> for SourceMap {
    type FileId = usize;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: usize) -> Result<&'a str, codespan_reporting::files::Error> {
        self.files
            .get(id)
            .map(|f| f.name.as_str())
            .ok_or(codespan_reporting::files::Error::FileMissing)
    }

    fn source(&'a self, id: usize) -> Result<&'a str, codespan_reporting::files::Error> {
        self.files
            .get(id)
            .map(|f| f.text.as_str())
            .ok_or(codespan_reporting::files::Error::FileMissing)
    }

    fn line_index(
        &'a self,
        id: usize,
        byte_index: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        let f = self
            .files
            .get(id)
            .ok_or(codespan_reporting::files::Error::FileMissing)?;
        Ok(f.line_index(byte_index))
    }

    fn line_range(
        &'a self,
        id: usize,
        line_index: usize,
    ) -> Result<std::ops::Range<usize>, codespan_reporting::files::Error> {
        let f = self
            .files
            .get(id)
            .ok_or(codespan_reporting::files::Error::FileMissing)?;
        if line_index >= f.line_starts.len() {
            return Err(codespan_reporting::files::Error::LineTooLarge {
                given: line_index,
                max: f.line_starts.len() - 1,
            });
        }
        Ok(f.line_start(line_index)..f.line_start(line_index + 1))
    }

    fn column_number(
        &'a self,
        id: usize,
        _line_index: usize,
        byte_index: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        Ok(self.position(FileId(id as u32), byte_index as u32).column)
    }
}

/// The output formats of `--message-format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Human { color: bool },
    Short,
    Json,
}

/// Renders diagnostics in one of the formats. JSON is one document for all of them.
pub fn render(diagnostics: &[Diagnostic], map: &SourceMap, format: Format) -> String {
    match format {
        Format::Human { color } => render_human(diagnostics, map, color),
        Format::Short => diagnostics.iter().map(|d| render_short(d, map)).collect(),
        Format::Json => render_json(diagnostics, map),
    }
}

/// One line: `file:line:col: severity[code]: message`.
pub fn render_short(diagnostic: &Diagnostic, map: &SourceMap) -> String {
    use codespan_reporting::diagnostic as cs;
    use codespan_reporting::term;
    let severity = match diagnostic.severity {
        Severity::Error => cs::Severity::Error,
        Severity::Warning => cs::Severity::Warning,
    };
    let span = clamp(diagnostic.primary.span, map);
    let cs_diag = cs::Diagnostic::new(severity)
        .with_code(diagnostic.code.as_str())
        .with_message(&diagnostic.message)
        .with_labels(vec![cs::Label::primary(span.file.0 as usize, span.range())]);
    let config = term::Config {
        display_style: term::DisplayStyle::Short,
        ..term::Config::default()
    };
    term::emit_into_string(&config, map, &cs_diag).unwrap_or_else(|_| {
        let p = map.position(span.file, span.start);
        format!(
            "{}:{}:{}: {}[{}]: {}\n",
            map.name(span.file),
            p.line,
            p.column,
            diagnostic.severity,
            diagnostic.code.as_str(),
            diagnostic.message
        )
    })
}

/// Keeps a span inside its file and on character boundaries, whatever produced it.
fn clamp(span: Span, map: &SourceMap) -> Span {
    let text = map.text(span.file);
    let mut start = (span.start as usize).min(text.len());
    let mut end = (span.end as usize).clamp(start, text.len());
    while !text.is_char_boundary(start) {
        start -= 1;
    }
    while !text.is_char_boundary(end) {
        end += 1;
    }
    // "At the end of the file" after a final newline would be a line of its own that no
    // editor shows and that ariadne numbers differently: put it at the end of the last line.
    if start == text.len() && end == start && text.ends_with('\n') {
        start = text.len() - 1;
        if text[..start].ends_with('\r') {
            start -= 1;
        }
        end = start;
    }
    Span::new(span.file, start..end)
}

/// A span (already clamped) as a range of characters.
fn char_range(span: Span, map: &SourceMap) -> std::ops::Range<usize> {
    match map.file(span.file) {
        Some(f) => f.chars_before(span.start as usize)..f.chars_before(span.end as usize),
        None => 0..0,
    }
}

/// The text as ariadne is given it, with line breaks only where codespan (and so the short
/// and JSON formats) sees them: ariadne also breaks lines at a lone CR, VT, FF, NEL, LS and
/// PS, which become spaces here. One character for one keeps every character offset.
fn ariadne_text(text: &str) -> String {
    // Bytes that may belong to one of them (0x85, 0xa8, 0xa9 end NEL, LS and PS).
    if !text
        .bytes()
        .any(|b| matches!(b, b'\r' | 0x0b | 0x0c | 0x85 | 0xa8 | 0xa9))
    {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\r' if chars.peek() == Some(&'\n') => out.push(c),
            '\r' | '\x0b' | '\x0c' | '\u{85}' | '\u{2028}' | '\u{2029}' => out.push(' '),
            _ => out.push(c),
        }
    }
    out
}

/// A diagnostic about a file as a whole (one that cannot be read, say), in a file with no
/// text: `error[E0901]: message`, then its notes and help, with nothing to quote.
fn render_whole_file(d: &Diagnostic) -> String {
    format!("{}[{}]: {}\n", d.severity, d.code.as_str(), d.message) + &notes_and_help(d)
}

/// A diagnostic's notes and help as indented lines, for the forms that quote no source.
fn notes_and_help(d: &Diagnostic) -> String {
    let mut out = String::new();
    for note in &d.notes {
        out.push_str(&format!("  = note: {note}\n"));
    }
    if let Some(help) = &d.help {
        out.push_str(&format!("  = help: {help}\n"));
    }
    out
}

/// Lines longer than this (in bytes) are not quoted in human output.
pub const LONG_LINE: usize = 1000;

/// The rustc-style report, by ariadne.
pub fn render_human(diagnostics: &[Diagnostic], map: &SourceMap, color: bool) -> String {
    use ariadne::{Color, Config, IndexType, Label, Report, ReportKind};
    let mut files: Vec<FileId> = diagnostics
        .iter()
        .flat_map(|d| {
            std::iter::once(d.primary.span.file).chain(d.secondary.iter().map(|l| l.span.file))
        })
        .collect();
    files.sort();
    files.dedup();
    let mut cache = ariadne::sources(
        files
            .iter()
            .map(|&f| (map.name(f).to_string(), ariadne_text(map.text(f)))),
    );
    let mut out = Vec::new();
    for d in diagnostics {
        // ariadne prints every labelled line whole: a megabyte-long line (a generated or
        // minified file) would be printed once per diagnostic. Such diagnostics get the short
        // form and their help instead.
        let spans = std::iter::once(&d.primary)
            .chain(&d.secondary)
            .map(|l| l.span);
        let nothing_to_quote = map.text(d.primary.span.file).is_empty();
        if nothing_to_quote {
            out.extend_from_slice(render_whole_file(d).as_bytes());
            continue;
        }
        if spans
            .into_iter()
            .any(|s| map.line_len(s.file, s.start) > LONG_LINE)
        {
            out.extend_from_slice(render_short(d, map).as_bytes());
            out.extend_from_slice(notes_and_help(d).as_bytes());
            continue;
        }
        let (kind, primary_color) = match d.severity {
            Severity::Error => (ReportKind::Error, Color::Red),
            Severity::Warning => (ReportKind::Warning, Color::Yellow),
        };
        let span = clamp(d.primary.span, map);
        let id = map.name(span.file).to_string();
        // Character offsets, not bytes: ariadne 0.6 mixes the two up in byte mode when a
        // diagnostic has labels in two files (wrong columns, or a panic on non-ASCII text).
        let mut report = Report::build(kind, (id.clone(), char_range(span, map)))
            .with_config(
                Config::default()
                    .with_index_type(IndexType::Char)
                    .with_color(color),
            )
            .with_code(d.code.as_str())
            .with_message(&d.message)
            .with_label(
                Label::new((id, char_range(span, map)))
                    .with_message(&d.primary.message)
                    .with_color(primary_color)
                    .with_order(0),
            );
        for (i, label) in d.secondary.iter().enumerate() {
            let s = clamp(label.span, map);
            report = report.with_label(
                Label::new((map.name(s.file).to_string(), char_range(s, map)))
                    .with_message(&label.message)
                    .with_color(Color::Blue)
                    .with_order(i as i32 + 1),
            );
        }
        for note in &d.notes {
            report = report.with_note(note);
        }
        if let Some(help) = &d.help {
            report = report.with_help(help);
        }
        let _ = report.finish().write(&mut cache, &mut out);
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[derive(Serialize)]
struct JsonReport<'a> {
    /// Bumped when a field changes meaning or disappears; new fields may appear any time.
    version: u32,
    diagnostics: Vec<JsonDiagnostic<'a>>,
    messages: &'a [Message],
}

/// A message of a command about itself rather than about a place in a file ("nothing was
/// written", "wrote 89 frames to walk.json"), for the JSON document's `messages`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Message {
    /// `error`, `warning` or `info`.
    pub level: &'static str,
    pub message: String,
}

#[derive(Serialize)]
struct JsonDiagnostic<'a> {
    code: &'static str,
    name: &'static str,
    severity: &'static str,
    message: &'a str,
    primary: JsonLabel<'a>,
    secondary: Vec<JsonLabel<'a>>,
    help: Option<&'a str>,
    notes: &'a [String],
}

#[derive(Serialize)]
struct JsonLabel<'a> {
    file: &'a str,
    message: &'a str,
    byte_start: u32,
    byte_end: u32,
    start: Position,
    end: Position,
}

fn json_label<'a>(label: &'a skel_diagnostics::Label, map: &'a SourceMap) -> JsonLabel<'a> {
    let span = clamp(label.span, map);
    JsonLabel {
        file: map.name(span.file),
        message: &label.message,
        byte_start: span.start,
        byte_end: span.end,
        start: map.position(span.file, span.start),
        end: map.position(span.file, span.end),
    }
}

/// `{"version": 1, "diagnostics": [...], "messages": []}`, documented in
/// `docs/diagnostics.md`.
pub fn render_json(diagnostics: &[Diagnostic], map: &SourceMap) -> String {
    render_json_document(diagnostics, map, &[])
}

/// The JSON document of a command: its diagnostics and its own messages.
pub fn render_json_document(
    diagnostics: &[Diagnostic],
    map: &SourceMap,
    messages: &[Message],
) -> String {
    let report = JsonReport {
        version: 1,
        diagnostics: diagnostics
            .iter()
            .map(|d| JsonDiagnostic {
                code: d.code.as_str(),
                name: d.code.slug(),
                severity: d.severity.as_str(),
                message: &d.message,
                primary: json_label(&d.primary, map),
                secondary: d.secondary.iter().map(|l| json_label(l, map)).collect(),
                help: d.help.as_deref(),
                notes: &d.notes,
            })
            .collect(),
        messages,
    };
    let mut text =
        serde_json::to_string_pretty(&report).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    text.push('\n');
    text
}
