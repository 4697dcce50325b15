//! Movement scripts (`.moves`): the token adapter over the shared lexer, the flat tree and
//! its builder, driven by the LALRPOP grammar `grammar/moves.lalrpop`.
//!
//! The script language is line-based, so the adapter turns line breaks (outside comments)
//! and `;` into `Newline` tokens, one per run, never first, always last. Keywords are names
//! to the shared lexer; the adapter recognises them, so a joint cannot be called `bend`,
//! `pivot`, `about`, `over`, `repeat`, `together`, `frame`, `reset` or `end` in a script.
//! Every block (`repeat`, `together`) still open at the end of the file is closed there by a
//! zero-width `end`, with one diagnostic, as the skeleton lexer does for `begin`.

use crate::lexer::Lexer;
use crate::token::{non_finite, BadKind, Comment, NonFinite, Tok, WordKind};
use crate::tree::Word;
use lalrpop_util::{ErrorRecovery, ParseError};
use skel_diagnostics::{Code, Diagnostic, Diagnostics, FileId, Label, Span};

/// A token of a movement script.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MTok {
    Bend,
    Pivot,
    About,
    Over,
    Repeat,
    Together,
    Frame,
    Reset,
    End,
    Newline,
    Name,
    Number,
    Bad(BadKind),
    /// `(`, `)`, `:`, `begin`: tokens of skeletons that mean nothing in a script.
    Stray,
}

/// The words a script reserves.
pub const KEYWORDS: &[&str] = &[
    "bend", "pivot", "about", "over", "repeat", "together", "frame", "reset", "end",
];

/// What a statement is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StmtKind {
    /// `bend JOINT AXIS ANGLE [over N]`.
    Bend,
    /// `pivot JOINT about PIVOT... AXIS ANGLE [over N]`.
    Pivot,
    /// `frame [N]`: emit the current pose (N times).
    Frame,
    /// `reset`: back to the initial pose.
    Reset,
    /// `repeat N ... end`.
    Repeat,
    /// `together [over N] ... end`.
    Together,
    /// `PROGRAM [PARAM VALUE...]... [over N]`: a motor program.
    Call,
}

/// A keyword's span and the index of the first word after it.
pub type Head = ((usize, usize), u32);

/// An open block: its keyword, first word and the mark of its children on the stack.
#[derive(Clone, Copy, Debug)]
pub struct BlockHead {
    pub head: Head,
    pub mark: u32,
    /// Where the block's first line's words end.
    pub words_end: u32,
}

/// One statement.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stmt {
    pub kind: StmtKind,
    /// The whole statement, from its keyword to its last word (to `end` for a block).
    pub span: Span,
    /// The keyword, or the motor program's name.
    pub head: Span,
    /// `start..end` in [`MovesTree::words`]: every name and number of the statement, in
    /// order (for a block, those of its first line).
    pub words: (u32, u32),
    /// The `about` keyword and the index of its first word.
    pub about: Option<(Span, u32)>,
    /// The `over` keyword and the index of its count's word.
    pub over: Option<(Span, u32)>,
    /// `start..end` in [`MovesTree::children`], for blocks.
    pub children: (u32, u32),
    /// The block's `end`; `None` when the file ended first.
    pub end: Option<Span>,
}

/// A parsed script, stored flat: statements in post-order (a block after its contents).
#[derive(Clone, Debug, Default)]
pub struct MovesTree {
    pub file: FileId,
    pub stmts: Vec<Stmt>,
    pub children: Vec<u32>,
    /// The top-level statements, in order.
    pub top: Vec<u32>,
    pub words: Vec<Word>,
    pub comments: Vec<Comment>,
}

impl MovesTree {
    pub fn stmt(&self, id: u32) -> &Stmt {
        &self.stmts[id as usize]
    }

    pub fn words(&self, stmt: &Stmt) -> &[Word] {
        &self.words[stmt.words.0 as usize..stmt.words.1 as usize]
    }

    pub fn children(&self, stmt: &Stmt) -> &[u32] {
        &self.children[stmt.children.0 as usize..stmt.children.1 as usize]
    }
}

/// A parsed `.moves` file.
#[derive(Clone, Debug)]
pub struct ParsedMoves {
    pub tree: MovesTree,
    pub diagnostics: Vec<Diagnostic>,
}

/// The shared lexer's tokens as script tokens.
pub(crate) struct MovesLexer<'a> {
    inner: Lexer<'a>,
    text: &'a str,
    /// Where the last token ended, to look for line breaks before the next.
    last_end: usize,
    /// Comments already known, so that line breaks inside them are not line ends.
    comments_seen: usize,
    /// No token yet on this line.
    at_line_start: bool,
    /// The `:` of a label the shared lexer merged with its name.
    split: Option<(usize, MTok, usize)>,
    /// A token held back while the line end before it is returned.
    queued: Option<(usize, MTok, usize)>,
    /// Blocks open at this point: the offsets of their keywords.
    pub open_blocks: Vec<usize>,
    /// Blocks still open at the end of the file, outermost first.
    pub unclosed: Vec<usize>,
    at_eof: bool,
    done: bool,
}

impl<'a> MovesLexer<'a> {
    pub(crate) fn new(text: &'a str, file: FileId, recoveries: &'a std::cell::Cell<u32>) -> Self {
        let mut inner = Lexer::new(text, file, recoveries);
        inner.structural = false;
        MovesLexer {
            inner,
            text,
            last_end: 0,
            comments_seen: 0,
            at_line_start: true,
            split: None,
            queued: None,
            open_blocks: Vec::new(),
            unclosed: Vec::new(),
            at_eof: false,
            done: false,
        }
    }

    /// Whether a line ends between the last token and `start`, outside comments.
    fn line_break_before(&mut self, start: usize) -> bool {
        let comments = &self.inner.comments[self.comments_seen..];
        self.comments_seen = self.inner.comments.len();
        let from = self.last_end;
        self.text.as_bytes()[from..start]
            .iter()
            .enumerate()
            .any(|(i, &byte)| {
                let at = (from + i) as u32;
                byte == b'\n'
                    && !comments
                        .iter()
                        .any(|c| c.span.start <= at && at < c.span.end)
            })
    }

    fn classify(&self, start: usize, tok: Tok, end: usize) -> MTok {
        match tok {
            Tok::Name => match &self.text[start..end] {
                "bend" => MTok::Bend,
                "pivot" => MTok::Pivot,
                "about" => MTok::About,
                "over" => MTok::Over,
                "repeat" => MTok::Repeat,
                "together" => MTok::Together,
                "frame" => MTok::Frame,
                "reset" => MTok::Reset,
                _ => MTok::Name,
            },
            Tok::End => MTok::End,
            Tok::Number => MTok::Number,
            Tok::Bad(kind) => MTok::Bad(kind),
            Tok::Semi => MTok::Newline,
            _ => MTok::Stray,
        }
    }

    /// The next token of the shared lexer, split where it merged a name and its `:`.
    fn raw(&mut self) -> Option<(usize, MTok, usize)> {
        if let Some(t) = self.split.take() {
            return Some(t);
        }
        let Ok((start, tok, end)) = self.inner.next()?;
        if let Tok::Label(name_end) = tok {
            let name_end = name_end as usize;
            self.split = Some((end - 1, MTok::Stray, end));
            return Some((start, self.classify(start, Tok::Name, name_end), name_end));
        }
        Some((start, self.classify(start, tok, end), end))
    }

    fn emit(&mut self, token: (usize, MTok, usize)) -> (usize, MTok, usize) {
        let (start, tok, end) = token;
        if self.at_line_start {
            match tok {
                MTok::Repeat | MTok::Together => self.open_blocks.push(start),
                MTok::End => {
                    self.open_blocks.pop();
                }
                _ => {}
            }
        }
        self.at_line_start = tok == MTok::Newline;
        self.last_end = end;
        token
    }

    /// The lexer's comments, and where it stopped early, once the parse is over.
    pub(crate) fn into_parts(self) -> (Vec<Comment>, Option<usize>) {
        (self.inner.comments, self.inner.stopped_at)
    }
}

impl Iterator for MovesLexer<'_> {
    type Item = Result<(usize, MTok, usize), std::convert::Infallible>;

    fn next(&mut self) -> Option<Self::Item> {
        if let Some(token) = self.queued.take() {
            return Some(Ok(self.emit(token)));
        }
        loop {
            if self.done {
                return None;
            }
            let eof = self.text.len();
            let Some(token) = self.raw() else {
                // Close the last line, then every open block, each on a line of its own.
                if !self.at_line_start {
                    self.at_line_start = true;
                    return Some(Ok((eof, MTok::Newline, eof)));
                }
                if !self.at_eof {
                    self.at_eof = true;
                    self.unclosed.clone_from(&self.open_blocks);
                }
                if self.open_blocks.pop().is_some() {
                    self.queued = Some((eof, MTok::Newline, eof));
                    self.at_line_start = false;
                    self.last_end = eof;
                    return Some(Ok((eof, MTok::End, eof)));
                }
                self.done = true;
                return None;
            };
            let (start, tok, _) = token;
            if tok == MTok::Newline {
                // `;`: a line end; several in a row are one.
                self.line_break_before(start);
                if self.at_line_start {
                    self.last_end = token.2;
                    continue;
                }
                return Some(Ok(self.emit(token)));
            }
            if !self.at_line_start && self.line_break_before(start) {
                self.queued = Some(token);
                self.at_line_start = true;
                let at = self.last_end;
                self.last_end = start;
                return Some(Ok((at, MTok::Newline, at)));
            }
            self.line_break_before(start);
            return Some(Ok(self.emit(token)));
        }
    }
}

pub(crate) type Recovery = ErrorRecovery<usize, MTok, std::convert::Infallible>;

/// Builds a [`MovesTree`]; called from the grammar's actions.
pub struct MovesBuilder<'a> {
    text: &'a str,
    file: FileId,
    /// Shared with the lexer, which stops early past [`crate::lexer::MAX_RECOVERIES`].
    recoveries: &'a std::cell::Cell<u32>,
    tree: MovesTree,
    /// Finished statements not yet adopted by a block.
    pending: Vec<u32>,
    diagnostics: Vec<Diagnostic>,
}

impl<'a> MovesBuilder<'a> {
    fn new(text: &'a str, file: FileId, recoveries: &'a std::cell::Cell<u32>) -> Self {
        MovesBuilder {
            text,
            file,
            recoveries,
            tree: MovesTree {
                file,
                ..MovesTree::default()
            },
            pending: Vec::new(),
            diagnostics: Vec::new(),
        }
    }

    fn span(&self, (l, r): (usize, usize)) -> Span {
        Span::new(self.file, l..r)
    }

    pub fn next_word(&self) -> u32 {
        self.tree.words.len() as u32
    }

    pub fn word(&mut self, kind: WordKind, l: usize, r: usize) {
        let span = self.span((l, r));
        self.tree.words.push(Word { span, kind });
    }

    /// A finished line's statement.
    pub fn push(&mut self, stmt: u32) {
        self.pending.push(stmt);
    }

    fn add(&mut self, stmt: Stmt) -> u32 {
        self.tree.stmts.push(stmt);
        (self.tree.stmts.len() - 1) as u32
    }

    fn stmt(&self, kind: StmtKind, head: Head, span: (usize, usize), words_end: u32) -> Stmt {
        Stmt {
            kind,
            span: self.span(span),
            head: self.span(head.0),
            words: (head.1, words_end),
            about: None,
            over: None,
            children: (0, 0),
            end: None,
        }
    }

    pub fn request(
        &mut self,
        kind: StmtKind,
        head: Head,
        span: (usize, usize),
        about: Option<Head>,
        over: Option<Head>,
    ) -> u32 {
        let mut stmt = self.stmt(kind, head, span, self.next_word());
        stmt.about = about.map(|(at, word)| (self.span(at), word));
        stmt.over = over.map(|(at, word)| (self.span(at), word));
        self.add(stmt)
    }

    pub fn simple(&mut self, kind: StmtKind, head: Head, span: (usize, usize)) -> u32 {
        let stmt = self.stmt(kind, head, span, self.next_word());
        self.add(stmt)
    }

    pub fn call(&mut self, head: Head, span: (usize, usize), over: Option<Head>) -> u32 {
        let mut stmt = self.stmt(StmtKind::Call, head, span, self.next_word());
        stmt.over = over.map(|(at, word)| (self.span(at), word));
        self.add(stmt)
    }

    /// A block's first line is read: its statements come next.
    pub fn open_block(&mut self, head: Head) -> BlockHead {
        BlockHead {
            head,
            mark: self.pending.len() as u32,
            words_end: self.next_word(),
        }
    }

    pub fn block(
        &mut self,
        kind: StmtKind,
        open: BlockHead,
        over: Option<Head>,
        span: (usize, usize),
        end: (usize, usize),
    ) -> u32 {
        let start = self.tree.children.len() as u32;
        let mark = (open.mark as usize).min(self.pending.len());
        self.tree.children.extend(self.pending.drain(mark..));
        let mut stmt = self.stmt(kind, open.head, span, open.words_end);
        stmt.children = (start, self.tree.children.len() as u32);
        stmt.over = over.map(|(at, word)| (self.span(at), word));
        // A zero-width `end` is the one the lexer added at the end of the file.
        stmt.end = (end.0 < end.1).then(|| self.span(end));
        if stmt.end.is_none() {
            stmt.span = self.span((span.0, open.head.0 .1));
        }
        self.add(stmt)
    }

    /// A line that does not parse: one diagnostic, at the first token that does not fit.
    pub fn error(&mut self, recovery: Recovery) {
        self.recoveries.set(self.recoveries.get() + 1);
        let (token, expected) = match &recovery.error {
            ParseError::UnrecognizedToken { token, expected } => (Some(*token), expected.clone()),
            ParseError::ExtraToken { token } => (Some(*token), Vec::new()),
            _ => (None, Vec::new()),
        };
        let Some((l, tok, r)) = token else { return };
        if l == r && l == self.text.len() && tok != MTok::Newline {
            // At a block end the lexer added: the unclosed block's diagnostic says it.
            return;
        }
        let found = match tok {
            MTok::Newline if l == r => "end of the line".to_string(),
            MTok::Newline => "`;`".to_string(),
            MTok::Bad(BadKind::Char) => format!("`{}`", self.text[l..r].escape_debug()),
            _ => format!("`{}`", &self.text[l..r]),
        };
        if tok == MTok::Newline && expected.iter().any(|e| e == "Number") {
            if let Some(diagnostic) = self.not_a_finite_angle(l) {
                self.diagnostics.push(diagnostic);
                return;
            }
        }
        let what = describe_expected(&expected);
        let span = self.span((l, r));
        let mut diagnostic = Diagnostic::new(
            Code::UnexpectedToken,
            format!("unexpected {found}"),
            Label::new(span, format!("expected {what}")),
        );
        if let (Some(first), Some(last)) = (
            recovery.dropped_tokens.first(),
            recovery.dropped_tokens.last(),
        ) {
            if first.0 < last.2 {
                let n = recovery.dropped_tokens.len();
                diagnostic = diagnostic.with_secondary(
                    self.span((first.0, last.2)),
                    format!("{n} token{} skipped here", if n == 1 { "" } else { "s" }),
                );
            }
        }
        diagnostic = diagnostic.with_help(help_for(tok, &expected));
        self.diagnostics.push(diagnostic);
    }
}

impl MovesBuilder<'_> {
    /// `bend l_knee x nan`: `nan` and `inf` are names to the lexer (a joint may be called so),
    /// so the request seems to end before its angle. When the line's last word before `at` is
    /// one of them, say what it is rather than "unexpected end of the line".
    fn not_a_finite_angle(&self, at: usize) -> Option<Diagnostic> {
        let before = self.text[..at].trim_end_matches([' ', '\t']);
        let start = before.rfind([' ', '\t', '\n']).map_or(0, |i| i + 1);
        let word = &before[start..];
        let why = match non_finite(word)? {
            NonFinite::NaN => "NaN is not a number of degrees",
            NonFinite::Infinite => "infinity is not a number of degrees",
        };
        Some(
            Diagnostic::new(
                Code::InvalidNumber,
                format!("`{word}` is not an angle"),
                Label::new(self.span((start, before.len())), why),
            )
            .with_help("angles are decimal degrees, e.g. `-30` or `12.5`"),
        )
    }
}

/// What the parser expected, in words.
fn describe_expected(expected: &[String]) -> String {
    let mut parts: Vec<&str> = Vec::new();
    let mut add = |part: &'static str| {
        if !parts.contains(&part) {
            parts.push(part);
        }
    };
    for e in expected {
        match e.as_str() {
            "\"bend\"" | "\"pivot\"" | "\"frame\"" | "\"reset\"" | "\"repeat\""
            | "\"together\"" => add("a statement"),
            "Name" => add("a name"),
            "Number" | "Bad" => add("a number"),
            "Newline" => add("the end of the line"),
            "\"about\"" => add("`about`"),
            "\"over\"" => add("`over`"),
            "\"end\"" => add("`end`"),
            _ => {}
        }
    }
    match parts.len() {
        0 => "something else".to_string(),
        1 => parts[0].to_string(),
        n => format!("{} or {}", parts[..n - 1].join(", "), parts[n - 1]),
    }
}

fn help_for(found: MTok, expected: &[String]) -> String {
    let expects = |what: &str| expected.iter().any(|e| e == what);
    if found == MTok::Stray {
        "scripts have no `:`, `(`, `)` or `begin`: write `bend JOINT AXIS ANGLE`".to_string()
    } else if expects("Number") && !expects("Name") {
        "a request ends with its angle in degrees, e.g. `bend l_elbow x -30`".to_string()
    } else if expects("\"bend\"") {
        "a statement starts with bend, pivot, frame, reset, repeat, together or a motor program's name"
            .to_string()
    } else {
        "requests are `bend JOINT AXIS ANGLE [over N]` and `pivot JOINT about PIVOT... AXIS ANGLE [over N]`, one per line"
            .to_string()
    }
}

/// Parses a movement script. Never fails and never panics.
pub fn parse_moves(text: &str, file: FileId) -> ParsedMoves {
    let recoveries = std::cell::Cell::new(0);
    let mut builder = MovesBuilder::new(text, file, &recoveries);
    let mut lexer = MovesLexer::new(text, file, &recoveries);
    let result = crate::generated::moves::ScriptParser::new().parse(&mut builder, lexer.by_ref());
    let unclosed = std::mem::take(&mut lexer.unclosed);
    let (comments, stopped_at) = lexer.into_parts();
    // Capped per code, like every parse's.
    let mut diagnostics = Diagnostics::new();
    crate::lexer::comment_diagnostics(text, &comments, &mut diagnostics);
    if let Err(error) = result {
        diagnostics.push(Diagnostic::new(
            Code::UnexpectedToken,
            "the parser could not recover from a syntax error",
            Label::new(
                Span::new(file, text.len()..text.len()),
                format!("{error:?}"),
            ),
        ));
    }
    diagnostics.extend(builder.diagnostics.drain(..));
    let eof = Span::new(file, text.len()..text.len());
    for &at in unclosed.iter().rev().take(10) {
        let keyword = if text[at..].starts_with("repeat") {
            "repeat"
        } else {
            "together"
        };
        diagnostics.push(
            Diagnostic::new(
                Code::UnclosedBlock,
                format!("`{keyword}` block is never closed"),
                Label::new(
                    Span::new(file, at..at + keyword.len()),
                    "this block has no `end`",
                ),
            )
            .with_secondary(eof, "the file ends here")
            .with_help("add `end` on a line of its own after the block's last statement"),
        );
    }
    if let Some(at) = stopped_at {
        diagnostics.push(crate::stopped_early(file, at));
    }
    let mut diagnostics = diagnostics.finish();
    skel_diagnostics::sort_diagnostics(&mut diagnostics);
    let mut tree = builder.tree;
    tree.top = builder.pending;
    tree.comments = comments;
    ParsedMoves { tree, diagnostics }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The statements as `kind[words]{children}`, and the diagnostics' messages.
    fn outline(text: &str) -> (String, Vec<String>) {
        let parsed = parse_moves(text, FileId(0));
        let tree = &parsed.tree;
        fn show(tree: &MovesTree, text: &str, id: u32, out: &mut String) {
            let stmt = tree.stmt(id);
            out.push_str(&format!("{:?}[", stmt.kind));
            let words: Vec<&str> = tree
                .words(stmt)
                .iter()
                .map(|w| &text[w.span.range()])
                .collect();
            out.push_str(&words.join(" "));
            out.push(']');
            if matches!(stmt.kind, StmtKind::Repeat | StmtKind::Together) {
                out.push('{');
                for &c in tree.children(stmt) {
                    show(tree, text, c, out);
                    out.push(';');
                }
                out.push('}');
            }
        }
        let mut out = String::new();
        for &id in &tree.top {
            show(tree, text, id, &mut out);
            out.push(' ');
        }
        let messages = parsed
            .diagnostics
            .iter()
            .map(|d| d.message.clone())
            .collect();
        (out.trim_end().to_string(), messages)
    }

    #[test]
    fn statements_one_per_line_or_semicolon() {
        let (tree, diags) = outline(
            "bend l_elbow x -30 over 10 /* a comment\n spanning lines */\n\n pivot body about l_ankle r_ankle x 10; frame 3;;\nreset",
        );
        assert_eq!(
            tree,
            "Bend[l_elbow x -30 10] Pivot[body l_ankle r_ankle x 10] Frame[3] Reset[]"
        );
        assert!(diags.is_empty(), "{diags:?}");
    }

    #[test]
    fn blocks_nest_and_calls_take_parameters() {
        let (tree, diags) = outline(
            "repeat 2\n together over 4\n  bend a x 1\n  bend b y 2\n end\n kneebend depth 40 over 20\nend\n",
        );
        assert_eq!(
            tree,
            "Repeat[2]{Together[4]{Bend[a x 1];Bend[b y 2];};Call[depth 40 20];}"
        );
        assert!(diags.is_empty(), "{diags:?}");
    }

    #[test]
    fn a_broken_line_costs_one_diagnostic_and_the_rest_is_read() {
        let (tree, diags) =
            outline("bend l_elbow x\nbend l_knee x 3x\npivot a about : x 1\nbend b x 2\n");
        assert_eq!(tree, "Bend[l_knee x 3x] Bend[b x 2]");
        assert_eq!(diags, ["unexpected end of the line", "unexpected `:`"]);
    }

    #[test]
    fn unclosed_blocks_are_closed_at_the_end_of_the_file() {
        let (tree, diags) = outline("repeat 3\n bend a x 1\n together\n bend b x 2");
        assert_eq!(tree, "Repeat[3]{Bend[a x 1];Together[]{Bend[b x 2];};}");
        assert_eq!(
            diags,
            [
                "`repeat` block is never closed",
                "`together` block is never closed"
            ]
        );
    }

    #[test]
    fn deep_nesting_and_garbage_never_fail() {
        let deep = "repeat 2\n".repeat(100_000);
        let parsed = parse_moves(&deep, FileId(0));
        assert_eq!(parsed.tree.stmts.len(), 100_000);
        let soup = "end ) ( : ; @ bend over about 1.2.3 repeat\n".repeat(2_000);
        let parsed = parse_moves(&soup, FileId(0));
        assert!(!parsed.diagnostics.is_empty());
    }
}
