//! The output side shared by both file kinds: tokens with separators, and every comment at the
//! place it belongs.
//!
//! Comments are emitted in source order as the tokens around them are. Each is classified
//! once, from the source:
//! - **own-line** (only white space before it on its line): printed on a line of its own, at
//!   the indentation of what follows;
//! - otherwise it follows the previous token on the same line, and if a line break followed it
//!   in the source (a **trailing** comment), a line break follows it in the output too.
//!
//! All comments are `/* */` blocks, so any comment can stand inline without changing the
//! meaning; the classification only decides the layout, and it is stable under formatting,
//! which is what makes the formatter idempotent.

use crate::align::Align;
use crate::line_endings::LineEnding;
use crate::numbers;
use crate::options::FormatOptions;
use skel_syntax::token::{Comment, WordKind};
use skel_syntax::tree::Word;
use std::cell::Cell;

/// What goes before a token.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Sep {
    /// Nothing (after `(`, before `)`, `:` and `;`), unless a comment stands between.
    Glue,
    /// One space, plus `pad` more for alignment.
    Space { pad: usize },
    /// A new line at a nesting level; `blank` keeps a blank line that the source had there.
    Line { level: usize, blank: bool },
}

pub(crate) const SPACE: Sep = Sep::Space { pad: 0 };

/// Spaces to copy from: for pads and indentation.
const SPACES: &[u8; 32] = b"                                ";

/// The cells of a row, for [`Printer::row_after_name`]: its words, each with its width in
/// characters as written and the spaces of alignment before it (none without `pads`), and
/// whether every word is written as the source spells it (no number to respell).
pub(crate) struct RowCells<'t> {
    pub words: &'t [Word],
    pub widths: &'t [(usize, Align)],
    pub pads: Option<&'t [usize]>,
    pub as_written: bool,
}

/// Widths in characters of the short texts of a file (names, numbers). In an ASCII file (most
/// files) a width is a length, which the file's one test says, rather than each name's
/// bytes; otherwise it is the bytes but UTF-8's continuation bytes (`chars().count()` would
/// pay, for every name, the set-up of a path made for long texts).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Widths {
    ascii: bool,
}

impl Widths {
    /// For the texts of `text` and the ASCII texts the formatter writes (`begin`, numbers).
    pub fn of_file(text: &str) -> Widths {
        Widths {
            ascii: text.is_ascii(),
        }
    }

    #[inline]
    pub fn of(self, s: &str) -> usize {
        if self.ascii {
            s.len()
        } else {
            s.bytes().filter(|&b| (b as i8) >= -0x40).count()
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct CommentInfo {
    pub start: usize,
    pub end: usize,
    pub own_line: bool,
    pub newline_after: bool,
    pub multiline: bool,
    /// `skelfmt: off` or `skelfmt: on`.
    pub directive: Option<bool>,
}

impl CommentInfo {
    /// Whether the comment makes the construct around it break across lines.
    pub fn forces_break(&self) -> bool {
        self.own_line || self.newline_after || self.multiline
    }
}

pub(crate) fn classify(text: &str, comments: &[Comment]) -> Vec<CommentInfo> {
    let bytes = text.as_bytes();
    comments
        .iter()
        .map(|c| {
            let (start, end) = (c.span.start as usize, c.span.end as usize);
            // Only white space between the line's start (or the file's) and the comment: the
            // nearest byte before it that is not white space other than `\n` is a `\n`.
            let own_line = bytes[..start]
                .iter()
                .rev()
                .find(|&&b| !matches!(b, b' ' | b'\t' | b'\r' | 0x0c))
                .is_none_or(|&b| b == b'\n');
            let after = &bytes[end..];
            let next = after
                .iter()
                .position(|b| !b.is_ascii_whitespace())
                .unwrap_or(after.len());
            let newline_after = next == after.len() || after[..next].contains(&b'\n');
            let directive = directive(&text[start..end]);
            CommentInfo {
                start,
                end,
                own_line,
                newline_after,
                multiline: text[start..end].contains('\n'),
                directive,
            }
        })
        .collect()
}

/// `Some(false)` for a `/* skelfmt: off */` comment, `Some(true)` for `/* skelfmt: on */`
/// (white space around the words allowed), `None` for any other.
///
/// Every leading `/*` and trailing `*/` is taken off, as `trim_start_matches` and
/// `trim_end_matches` would, without their substring searchers (set up for each comment,
/// they were a tenth of the layout's time).
fn directive(comment: &str) -> Option<bool> {
    let mut body = comment;
    while let Some(rest) = body.strip_prefix("/*") {
        body = rest;
    }
    while let Some(rest) = body.strip_suffix("*/") {
        body = rest;
    }
    match body.trim() {
        "skelfmt: off" => Some(false),
        "skelfmt: on" => Some(true),
        _ => None,
    }
}

/// Prefix sums over the comments, to ask "how wide are / do any force a break among the
/// comments inside this span". Each pass over a file asks about spans in the order of their
/// ends (declarations and the gaps between them in source order, nodes children first), and
/// most spans hold no comment, so a cursor answers in amortized constant time where a
/// binary search per span cost a tenth of the layout.
pub(crate) struct CommentIndex {
    starts: Vec<usize>,
    width: Vec<usize>,
    forcing: Vec<u32>,
    own_line: Vec<u32>,
    /// The last query's end, and how many comments start before it.
    cursor: Cell<(usize, usize)>,
}

impl CommentIndex {
    pub fn new(text: &str, widths: Widths, comments: &[CommentInfo]) -> CommentIndex {
        let mut width = vec![0];
        let mut forcing = vec![0];
        let mut own_line = vec![0];
        for c in comments {
            own_line.push(own_line.last().unwrap() + u32::from(c.own_line));
            width.push(width.last().unwrap() + widths.of(&text[c.start..c.end]) + 1);
            forcing.push(
                forcing.last().unwrap() + u32::from(c.forces_break() || c.directive.is_some()),
            );
        }
        CommentIndex {
            starts: comments.iter().map(|c| c.start).collect(),
            width,
            forcing,
            own_line,
            cursor: Cell::new((0, 0)),
        }
    }

    /// Whether a comment on a line of its own lies inside `start..end`.
    pub fn own_line_inside(&self, start: usize, end: usize) -> bool {
        let (a, b) = self.range(start, end);
        self.own_line[b] > self.own_line[a]
    }

    /// The comments that start inside `start..end`, as a range of their indices.
    fn range(&self, start: usize, end: usize) -> (usize, usize) {
        let before_end = self.starts_before(end);
        if before_end == 0 || self.starts[before_end - 1] < start {
            return (before_end, before_end);
        }
        let from = self.starts[..before_end].partition_point(|&s| s < start);
        (from, before_end)
    }

    /// How many comments start before `end`: walked on from the last query's answer when
    /// `end` is not before its end (a few steps at most, usually none), searched otherwise.
    fn starts_before(&self, end: usize) -> usize {
        const WALK: usize = 8;
        let (last_end, mut before) = self.cursor.get();
        let starts = &self.starts;
        if end < last_end || starts.get(before + WALK).is_some_and(|&s| s < end) {
            before = starts.partition_point(|&s| s < end);
        } else {
            while starts.get(before).is_some_and(|&s| s < end) {
                before += 1;
            }
        }
        self.cursor.set((end, before));
        before
    }

    /// Width the comments strictly inside `start..end` add on one line (each with a space).
    pub fn width_inside(&self, start: usize, end: usize) -> usize {
        let (a, b) = self.range(start, end);
        self.width[b] - self.width[a]
    }

    /// [`Self::width_inside`] and whether any of those comments force a break, at once.
    pub fn inside(&self, start: usize, end: usize) -> (usize, bool) {
        let (a, b) = self.range(start, end);
        (
            self.width[b] - self.width[a],
            self.forcing[b] > self.forcing[a],
        )
    }
}

pub(crate) struct Printer<'a> {
    text: &'a str,
    options: &'a FormatOptions,
    /// The file's own line ending, for every line break written (`line_endings`).
    eol: LineEnding,
    widths: Widths,
    /// The output so far: bytes, so that a row can be written through a buffer of its own
    /// ([`Self::row_after_name`]); UTF-8 by construction (whole source tokens and comments,
    /// ASCII separators), which [`Self::finish`] checks once.
    pub out: Vec<u8>,
    /// Characters on the current output line.
    pub col: usize,
    /// The nesting level of the current output line.
    pub line_level: usize,
    comments: Vec<CommentInfo>,
    next_comment: usize,
    /// A comment ended a source line: the next token starts a new line.
    pending_newline: bool,
    /// A comment was just written inline: the next token needs a space even after `(`.
    after_comment: bool,
    /// End of the last source element (token or comment) written.
    last_src_end: usize,
    /// Source up to here has been copied verbatim (`skelfmt: off`).
    pub verbatim_until: usize,
}

impl<'a> Printer<'a> {
    pub fn new(
        text: &'a str,
        options: &'a FormatOptions,
        comments: Vec<CommentInfo>,
    ) -> Printer<'a> {
        Printer {
            text,
            options,
            eol: LineEnding::of(text),
            widths: Widths::of_file(text),
            out: Vec::with_capacity(text.len() + text.len() / 8),
            col: 0,
            line_level: 0,
            comments,
            next_comment: 0,
            pending_newline: false,
            after_comment: false,
            last_src_end: 0,
            verbatim_until: 0,
        }
    }

    fn blank_between(&self, a: usize, b: usize) -> bool {
        a < b
            && self.text.as_bytes()[a..b]
                .iter()
                .filter(|&&c| c == b'\n')
                .count()
                >= 2
    }

    /// Writes copied source text (a comment, a region left alone), its line breaks in the
    /// file's style.
    fn write(&mut self, s: &str) {
        self.eol.push(&mut self.out, s);
        match s.rfind('\n') {
            Some(i) => self.col = s[i + 1..].chars().count(),
            None => self.col += s.chars().count(),
        }
    }

    /// [`Self::write`] for a token's text, which holds no line break.
    #[inline]
    fn write_token(&mut self, s: &str) {
        self.out.extend_from_slice(s.as_bytes());
        self.col += self.widths.of(s);
    }

    fn space(&mut self) {
        self.out.push(b' ');
        self.col += 1;
    }

    /// Writes `n` spaces, as copies of a fixed size with the surplus cut off: no call into
    /// the C library for a few bytes.
    #[inline]
    fn spaces(&mut self, n: usize) {
        let to = self.out.len() + n;
        while self.out.len() < to {
            self.out.extend_from_slice(SPACES);
        }
        self.out.truncate(to);
    }

    /// Writes the file's line break.
    #[inline]
    fn line_break(&mut self) {
        if self.eol == LineEnding::CrLf {
            self.out.push(b'\r');
        }
        self.out.push(b'\n');
    }

    fn newline(&mut self, level: usize, blank: bool) {
        if self.out.is_empty() {
            return;
        }
        while self.out.last() == Some(&b' ') {
            self.out.pop();
        }
        self.line_break();
        if blank {
            self.line_break();
        }
        let cols = self.options.indent_cols(level);
        self.spaces(cols);
        self.col = cols;
        self.line_level = level;
    }

    /// Writes the comments that come before source offset `before`. Own-line comments go at
    /// `level`. A `skelfmt: off` comment at the start of a line copies the source verbatim up
    /// to the matching `skelfmt: on` (or `region_end`): the caller skips what it covered.
    /// Where there is no region (`None`: between the tokens of a declaration, a limb's links,
    /// before `end` or `)`), the directives are ordinary comments. Returns whether it wrote
    /// any.
    #[inline]
    pub fn comments_before(
        &mut self,
        before: usize,
        level: usize,
        blank_ok: bool,
        region_end: Option<usize>,
    ) -> bool {
        // Most tokens have no comment before them.
        let any = self
            .comments
            .get(self.next_comment)
            .is_some_and(|c| c.start < before);
        any && self.write_comments_before(before, level, blank_ok, region_end)
    }

    fn write_comments_before(
        &mut self,
        before: usize,
        level: usize,
        blank_ok: bool,
        region_end: Option<usize>,
    ) -> bool {
        // Blank lines are kept between comments, and between a comment and what follows.
        let mut blank_ok = blank_ok;
        let mut wrote = false;
        while let Some(&c) = self.comments.get(self.next_comment) {
            if c.start >= before {
                break;
            }
            self.next_comment += 1;
            if c.own_line {
                let blank = blank_ok && self.blank_between(self.last_src_end, c.start);
                self.newline(level, blank);
                if let (Some(false), Some(region_end)) = (c.directive, region_end) {
                    self.verbatim(c.start, region_end);
                    return true;
                }
            } else if !self.out.is_empty() {
                self.space();
            }
            self.write(&self.text[c.start..c.end]);
            self.last_src_end = c.end;
            if c.newline_after {
                self.pending_newline = true;
            } else {
                self.after_comment = true;
            }
            blank_ok = true;
            wrote = true;
        }
        wrote
    }

    fn verbatim(&mut self, start: usize, region_end: usize) {
        let on = self.comments[self.next_comment..]
            .iter()
            .position(|c| c.directive == Some(true) && c.start < region_end)
            .map(|i| self.next_comment + i);
        let end = on.map_or(region_end, |i| self.comments[i].end);
        self.copy_verbatim(start, end);
    }

    /// Copies source `start..end` as it is, and skips the comments inside it.
    pub fn copy_verbatim(&mut self, start: usize, end: usize) {
        let start = start.max(self.last_src_end);
        if end <= start {
            return;
        }
        let text = self.text;
        self.write(&text[start..end]);
        self.last_src_end = end;
        self.verbatim_until = end;
        while self
            .comments
            .get(self.next_comment)
            .is_some_and(|c| c.start < end)
        {
            self.next_comment += 1;
        }
        let after = &self.text.as_bytes()[end..];
        let next = after
            .iter()
            .position(|b| !b.is_ascii_whitespace())
            .unwrap_or(after.len());
        self.pending_newline = next == after.len() || after[..next].contains(&b'\n');
        self.after_comment = !self.pending_newline;
    }

    /// Writes a token (its source span, and the text to write, which may differ for numbers)
    /// after its separator. `comment_level` is where own-line comments before it go, and where
    /// it goes itself if a comment ends the line before it. Returns the output offset of the
    /// token's text, which holds no line break ([`Self::token_as_written`] may).
    #[inline]
    pub fn token(
        &mut self,
        start: usize,
        end: usize,
        text: &str,
        sep: Sep,
        comment_level: usize,
    ) -> usize {
        debug_assert!(!text.contains('\n'), "{text:?} spans lines");
        let token = (start, end, text);
        self.token_written_by(token, sep, comment_level, Self::write_token)
    }

    /// [`Self::token`] for a token written as the source spells it at `start..end` (a name),
    /// copied from there as a block of a fixed size when it is short, with the surplus cut off.
    #[inline]
    pub fn source_token(
        &mut self,
        start: usize,
        end: usize,
        sep: Sep,
        comment_level: usize,
    ) -> usize {
        let token = (start, end, &self.text[start..end]);
        self.token_written_by(token, sep, comment_level, |p, text| {
            let at = p.out.len();
            match p.text.as_bytes().get(start..start + 16) {
                Some(block) if text.len() <= 16 => {
                    p.out.extend_from_slice(block);
                    p.out.truncate(at + text.len());
                }
                _ => p.out.extend_from_slice(text.as_bytes()),
            }
            p.col += p.widths.of(text);
        })
    }

    /// [`Self::token`] for a text that may span lines: what stands where it does not belong
    /// (a declaration inside a second description), printed as written.
    pub fn token_as_written(
        &mut self,
        span: (usize, usize),
        text: &str,
        sep: Sep,
        level: usize,
    ) -> usize {
        self.token_written_by((span.0, span.1, text), sep, level, Self::write)
    }

    /// The separator, then the token's `(start, end, text)` by `write`; the output offset of
    /// its text. Always inlined, as one body per `write`: the two functions above are the
    /// layout's innermost calls.
    #[inline(always)]
    fn token_written_by(
        &mut self,
        (start, end, text): (usize, usize, &str),
        sep: Sep,
        comment_level: usize,
        write: impl FnOnce(&mut Self, &str),
    ) -> usize {
        self.separate(start, text, sep, comment_level);
        let at = self.out.len();
        write(self, text);
        self.token_written(end);
        at
    }

    /// Writes the comments before a token at `start` and the separator before its `text`.
    #[inline]
    fn separate(&mut self, start: usize, text: &str, sep: Sep, comment_level: usize) {
        let blank_ok = matches!(sep, Sep::Line { blank: true, .. });
        self.comments_before(start, comment_level, blank_ok, None);
        match sep {
            Sep::Line { level, blank } => {
                let blank = blank && self.blank_between(self.last_src_end, start);
                self.newline(level, blank);
            }
            Sep::Space { .. } | Sep::Glue if self.pending_newline => {
                self.newline(comment_level, false)
            }
            Sep::Space { pad } => {
                self.space();
                if !self.after_comment {
                    self.spaces(pad);
                    self.col += pad;
                }
            }
            // `( /* c */ a`, but `a /* c */)`.
            Sep::Glue if self.after_comment && !text.starts_with([')', ';', ':']) => self.space(),
            Sep::Glue => {}
        }
    }

    fn token_written(&mut self, end: usize) {
        self.last_src_end = end;
        self.pending_newline = false;
        self.after_comment = false;
    }

    /// Writes the rest of an entry after its name — `:`, each cell after a space and its pad,
    /// `;` — where the caller knows that no comment lies (a row: see [`crate::align`]), so none
    /// is looked for; `end` is where the entry ends in the source. The same bytes as
    /// [`Self::token`] with `Sep::Glue` for `:` and `;` and `Sep::Space { pad }` for the cells.
    ///
    /// The row goes through a buffer on the stack and into the output with one copy: a cell
    /// and the spaces before it are copied as fixed-size blocks (the bytes past their end are
    /// overwritten by what follows, or left out), not as a call into the C library for a few
    /// bytes each.
    pub fn row_after_name(&mut self, cells: &RowCells<'_>, end: usize) {
        const ROOM: usize = 128;
        let source = self.text.as_bytes();
        let mut buf = [0u8; ROOM + SPACES.len()];
        buf[0] = b':';
        let mut n = 1;
        let mut col = self.col + 1;
        for (k, (word, &(width, _))) in cells.words.iter().zip(cells.widths).enumerate() {
            let spaces = 1 + cells.pads.map_or(0, |p| p[k]);
            let (at, to) = (word.span.start as usize, word.span.end as usize);
            let respelt = match word.kind {
                WordKind::Number if !cells.as_written => {
                    Some(numbers::canonical_cow(&self.text[at..to]))
                }
                _ => None,
            };
            let text = respelt.as_deref().map_or(&source[at..to], str::as_bytes);
            let len = text.len();
            col += spaces + width;
            if n + spaces + len > ROOM || spaces > SPACES.len() {
                // A long row or a wide pad: what the buffer holds, then the cell directly.
                self.out.extend_from_slice(&buf[..n]);
                n = 0;
                if spaces + len > ROOM || spaces > SPACES.len() {
                    self.spaces(spaces);
                    self.out.extend_from_slice(text);
                    continue;
                }
            }
            buf[n..n + SPACES.len()].copy_from_slice(SPACES);
            n += spaces;
            if respelt.is_none() && len <= 16 && at + 16 <= source.len() {
                // At most 16 bytes, as written at `at`, with 16 bytes after it there.
                buf[n..n + 16].copy_from_slice(&source[at..at + 16]);
            } else {
                buf[n..n + len].copy_from_slice(text);
            }
            n += len;
        }
        buf[n] = b';';
        self.out.extend_from_slice(&buf[..n + 1]);
        self.col = col + 1;
        self.token_written(end);
    }

    /// The whole source text.
    pub fn source(&self) -> &'a str {
        self.text
    }

    /// The source text of a span.
    pub fn src(&self, start: usize, end: usize) -> &'a str {
        &self.text[start..end]
    }

    pub fn width(&self) -> usize {
        self.options.width
    }

    pub fn indent_cols(&self, level: usize) -> usize {
        self.options.indent_cols(level)
    }

    /// Writes the comments after the last token and ends the file with one newline.
    pub fn finish(mut self) -> String {
        let len = self.text.len();
        self.comments_before(len + 1, 0, true, Some(len));
        while self
            .out
            .last()
            .is_some_and(|b| matches!(b, b' ' | b'\n' | b'\r'))
        {
            self.out.pop();
        }
        if !self.out.is_empty() {
            self.out.extend_from_slice(self.eol.as_str().as_bytes());
        }
        // Never fails: every byte written is a whole token or comment of the source, or ASCII.
        // Were it to, the replacement characters would fail the verification that follows.
        match String::from_utf8(self.out) {
            Ok(out) => out,
            Err(e) => String::from_utf8_lossy(e.as_bytes()).into_owned(),
        }
    }
}
