//! The hand-written lexer shared by both grammars.
//!
//! It never fails: a character that starts no token becomes a [`Tok::Bad`] token, which
//! the grammars accept wherever a word may stand, so one bad character costs one diagnostic
//! and not a cascade. Comments are not tokens; they go to a side table, with their spans, for
//! the formatter and the language server.
//!
//! Two decisions worth knowing:
//! - A *word* is a maximal run of letters, digits, `_`, `.`, `+` and `-`, then classified as a
//!   keyword, a name, a number or a malformed word (`1.2.3`, `4x`, `a-b`). Splitting `4x` into
//!   `4` and `x` would turn one typo into two plausible tokens and a confusing message.
//! - A name followed by `:` (whitespace and comments may come between) is one [`Tok::Label`]
//!   token, as yacc's own grammar lexes `C_IDENTIFIER`. That keeps both grammars LR(1) and
//!   lets a declaration whose `;` is missing end where the next declaration begins.
//!
//! For speed, a lexer made with `Lexer::merging` (the skeleton parser's, and only it) also
//! merges well-formed constructs into one token each (`lexer/merge.rs`). A lexer made with
//! [`Lexer::new`] gives every other user the plain token stream.

mod compare;
mod merge;

pub use compare::{compare_lexemes, Difference, DifferenceKind};

pub(crate) use merge::{
    compound_part, label_at, merged_decl_words, merged_limb_names, CompoundPart, MergedCompounds,
};

use crate::token::{BadKind, Comment, Tok};
use skel_diagnostics::{Code, Diagnostic, Diagnostics, FileId, Label, Span};
use std::cell::{Cell, RefCell};

/// An opener the lexer saw: used to report unbalanced `begin`/`end` and parentheses
/// precisely, whatever the parser's error recovery threw away.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Opener {
    Begin(u32),
    Paren(u32),
}

/// The lexer: an iterator of `(start, token, end)` triples as LALRPOP wants them.
pub struct Lexer<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    file: FileId,
    pending: Option<(usize, Tok, usize)>,
    /// Comments seen so far, in order.
    pub comments: Vec<Comment>,
    /// `begin`s and `(`s not yet closed, innermost last.
    pub open: Vec<Opener>,
    /// The openers still open at the end of the file, innermost last. The lexer closes each
    /// with a zero-width `end` or `)` at the end of the file, so the parser never has to
    /// recover at the end of the file: LALRPOP's recovery there costs time proportional to
    /// the nesting depth per open construct, which is quadratic on 100 000 open `begin`s.
    pub unclosed: Vec<Opener>,
    at_eof: bool,
    /// Error recoveries so far, counted by the parser's actions; past
    /// [`MAX_RECOVERIES`] the lexer ends the input early (see [`Lexer::stopped_at`]).
    recoveries: &'a Cell<u32>,
    /// Where the lexer stopped because of too many syntax errors.
    pub stopped_at: Option<usize>,
    /// Whether `begin`/`end` and parentheses are structure (in skeletons) or mere stray
    /// tokens (in coordinate files), which need no closing at the end of the file.
    pub structural: bool,
    /// Where [`Lexer::merge_compound`] leaves the tokens of each merged compound for the
    /// builder, which then need not read them again. `Some` exactly in a lexer made with
    /// [`Lexer::merging`], which merges constructs; `None` in one that never does.
    merged: Option<&'a RefCell<MergedCompounds>>,
    /// No compound starting before this offset is tried for merging: an enclosing one was
    /// found not well-formed here (see [`Lexer::merge_compound`]).
    merge_compounds_from: usize,
    /// The open compounds (`false`) and limbs (`true`) while [`Lexer::merge_compound`] looks
    /// ahead, kept to reuse its memory.
    frames: Vec<bool>,
}

/// How many syntax errors the parser recovers from before the rest of a file is skipped.
/// Each recovery costs time proportional to the nesting depth, so this bounds the parse of a
/// deeply nested garbage file; a real file with this many syntax errors has nothing more to
/// learn from the rest.
pub const MAX_RECOVERIES: u32 = 1000;

impl<'a> Lexer<'a> {
    /// A lexer of the plain token stream, for any consumer: the coordinate and script
    /// parsers, the formatter's checks, the editor's highlighting, tests. `recoveries` is the
    /// count of error recoveries the parser's actions make (zero and never touched, for a
    /// consumer that is not a parser); past [`MAX_RECOVERIES`] the lexer ends the input.
    pub fn new(text: &'a str, file: FileId, recoveries: &'a Cell<u32>) -> Lexer<'a> {
        Lexer {
            merged: None,
            merge_compounds_from: 0,
            frames: Vec::new(),
            unclosed: Vec::new(),
            at_eof: false,
            recoveries,
            stopped_at: None,
            structural: true,
            text,
            bytes: text.as_bytes(),
            pos: 0,
            file,
            pending: None,
            comments: Vec::new(),
            open: Vec::new(),
        }
    }

    /// The skeleton parser's lexer: [`Lexer::new`], and it merges well-formed constructs into
    /// one token each ([`merge`]), which only the skeleton grammar accepts. Each merged
    /// compound's tokens go to `merged`, where the parse's builder reads them.
    pub(crate) fn merging(
        text: &'a str,
        file: FileId,
        recoveries: &'a Cell<u32>,
        merged: &'a RefCell<MergedCompounds>,
    ) -> Lexer<'a> {
        Lexer {
            merged: Some(merged),
            ..Lexer::new(text, file, recoveries)
        }
    }

    fn span(&self, start: usize, end: usize) -> Span {
        Span::new(self.file, start..end)
    }

    /// Skips whitespace and comments.
    #[inline]
    fn skip_trivia(&mut self) {
        loop {
            self.pos = skip_ascii_space(self.bytes, self.pos);
            match self.bytes.get(self.pos) {
                Some(b'/') if self.bytes.get(self.pos + 1) == Some(&b'*') => self.comment(),
                Some(&b) if b >= 0x80 && self.unicode_space() => {}
                _ => return,
            }
        }
    }

    /// Skips one non-ASCII white-space character, if there is one at `self.pos`.
    #[cold]
    fn unicode_space(&mut self) -> bool {
        let c = char_at(self.text, self.pos);
        if c.is_whitespace() {
            self.pos += c.len_utf8();
        }
        c.is_whitespace()
    }

    /// Lexes a comment starting at `self.pos`. Comments do not nest (as in C, which the
    /// paper's notation follows): the first `*/` ends the comment. What is wrong with a
    /// comment is found from the side table afterwards ([`comment_diagnostics`]), so that
    /// the look-ahead, which reads comments and forgets them, has nothing to undo.
    #[cold]
    #[inline(never)]
    fn comment(&mut self) {
        let start = self.pos;
        let body = start + 2;
        let rest = &self.bytes[body..];
        let close = find_pair(rest, b'*', b'/');
        let end = match close {
            Some(i) => body + i + 2,
            None => self.bytes.len(),
        };
        self.comments.push(Comment {
            span: self.span(start, end),
        });
        self.pos = end;
    }

    /// The next token, without label merging.
    fn raw_next(&mut self) -> Option<(usize, Tok, usize)> {
        self.skip_trivia();
        let start = self.pos;
        let &b = self.bytes.get(start)?;
        let single = |tok| Some((start, tok, start + 1));
        match b {
            b'(' => {
                self.pos += 1;
                self.open.push(Opener::Paren(start as u32));
                single(Tok::LParen)
            }
            b')' => {
                self.pos += 1;
                if let Some(Opener::Paren(_)) = self.open.last() {
                    self.open.pop();
                }
                single(Tok::RParen)
            }
            b':' => {
                self.pos += 1;
                single(Tok::Colon)
            }
            b';' => {
                self.pos += 1;
                single(Tok::Semi)
            }
            _ if CLASS[b as usize] & WORD != 0 => Some(self.word(start)),
            _ if b >= 0x80 => {
                let c = self.text[start..].chars().next().unwrap_or('\u{FFFD}');
                if c.is_alphanumeric() {
                    Some(self.word(start))
                } else {
                    self.pos += c.len_utf8();
                    Some((start, Tok::Bad(BadKind::Char), self.pos))
                }
            }
            _ => {
                self.pos += 1;
                single(Tok::Bad(BadKind::Char))
            }
        }
    }

    fn word(&mut self, start: usize) -> (usize, Tok, usize) {
        let (end, tok) = scan_word(self.text, start);
        self.pos = end;
        match tok {
            Tok::Begin => self.open.push(Opener::Begin(start as u32)),
            Tok::End => {
                // An `end` closes the innermost `begin`, and with it any limb left open
                // inside that compound (the parser reports those).
                if let Some(i) = self
                    .open
                    .iter()
                    .rposition(|o| matches!(o, Opener::Begin(_)))
                {
                    self.open.truncate(i);
                }
            }
            _ => {}
        }
        (start, tok, end)
    }

    /// Error recoveries so far.
    fn recoveries(&self) -> u32 {
        self.recoveries.get()
    }
}

impl Iterator for Lexer<'_> {
    type Item = Result<(usize, Tok, usize), std::convert::Infallible>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.recoveries() >= MAX_RECOVERIES && self.stopped_at.is_none() {
            self.stopped_at = Some(self.pending.map_or(self.pos, |p| p.0));
            self.pending = None;
            self.pos = self.bytes.len();
        }
        let token = match self.pending.take() {
            Some(t) => t,
            None => match self.raw_next() {
                Some(t) => t,
                None => return self.close_at_eof().map(Ok),
            },
        };
        if token.1 == Tok::Name {
            match self.raw_next() {
                Some((_, Tok::Colon, colon_end)) => {
                    if self.may_merge() {
                        if let Some(end) = self.merge_decls() {
                            return Some(Ok((token.0, Tok::Decls, end)));
                        }
                    }
                    return Some(Ok((token.0, Tok::Label(token.2 as u32), colon_end)));
                }
                other => self.pending = other,
            }
        }
        if token.1 == Tok::Begin && self.may_merge() {
            if let Some(end) = self.merge_compound(token.0) {
                // The `end` closes the compound this `begin` opened (the top opener).
                self.open.pop();
                return Some(Ok((token.0, Tok::Compound, end)));
            }
        }
        if token.1 == Tok::LParen {
            // `( (`: the outer limb is closed by the parser's recovery; mirror it.
            let n = self.open.len();
            if n >= 2 && matches!(self.open[n - 2], Opener::Paren(_)) {
                self.open.remove(n - 2);
            }
            if self.may_merge() {
                if let Some(end) = self.merge_limb() {
                    // The `)` closes the limb this `(` opened (the top opener).
                    self.open.pop();
                    return Some(Ok((token.0, Tok::Limb, end)));
                }
            }
        }
        Some(Ok(token))
    }
}

impl Lexer<'_> {
    /// At the end of the input: a zero-width closer for the innermost open construct.
    fn close_at_eof(&mut self) -> Option<(usize, Tok, usize)> {
        // In a coordinate file brackets are mere strays: nothing is open at the end.
        if !self.structural {
            return None;
        }
        if !self.at_eof {
            self.at_eof = true;
            self.unclosed = self.open.clone();
        }
        let end = self.bytes.len();
        match self.open.pop()? {
            Opener::Begin(_) => Some((end, Tok::End, end)),
            Opener::Paren(_) => Some((end, Tok::RParen, end)),
        }
    }
}

/// Byte classes, for the lexer's inner loops: one table load instead of a chain of tests.
const LETTER: u8 = 1; // ASCII letters and `_`: may start a name
const DIGIT: u8 = 2;
const SIGN: u8 = 4; // `.`, `+`, `-`: in numbers and malformed words, never in names
const WORD: u8 = LETTER | DIGIT | SIGN;
const SPACE: u8 = 8; // ASCII white space

static CLASS: [u8; 256] = {
    let mut table = [0u8; 256];
    let mut b = 0;
    while b < 256 {
        let c = b as u8;
        table[b] = if c.is_ascii_alphabetic() || c == b'_' {
            LETTER
        } else if c.is_ascii_digit() {
            DIGIT
        } else if c == b'.' || c == b'+' || c == b'-' {
            SIGN
        } else if matches!(c, b' ' | b'\t' | b'\n' | b'\r' | 0x0c | 0x0b) {
            SPACE
        } else {
            0
        };
        b += 1;
    }
    table
};

fn is_word_byte(b: u8) -> bool {
    CLASS[b as usize] & WORD != 0
}

/// Skips ASCII white space from `at`. Indentation is most of the bytes of a deeply nested
/// description, so runs of spaces go eight bytes at a time.
#[inline]
fn skip_ascii_space(bytes: &[u8], mut at: usize) -> usize {
    const SPACES: u64 = u64::from_le_bytes([b' '; 8]);
    loop {
        match bytes.get(at) {
            Some(b' ') => match bytes.get(at..at + 8) {
                Some(chunk) => {
                    let differ = u64::from_le_bytes(chunk.try_into().expect("8 bytes")) ^ SPACES;
                    // Little-endian: the lowest non-zero byte is the first that is not a
                    // space (and the first byte is one, so this moves on).
                    at += if differ == 0 {
                        8
                    } else {
                        differ.trailing_zeros() as usize / 8
                    };
                }
                None => at += 1,
            },
            Some(&b) if CLASS[b as usize] == SPACE => at += 1,
            _ => return at,
        }
    }
}

/// The end of the word starting at `at` (where [`starts_word`]), and whether it is a keyword,
/// without classifying it further.
fn word_end(text: &str, at: usize) -> (usize, bool) {
    let bytes = text.as_bytes();
    let mut end = at;
    while bytes
        .get(end)
        .is_some_and(|&b| CLASS[b as usize] & WORD != 0)
    {
        end += 1;
    }
    if bytes.get(end).is_some_and(|&b| b >= 0x80) {
        let (end, tok) = scan_word_unicode(text, at);
        return (end, matches!(tok, Tok::Begin | Tok::End));
    }
    let word = &bytes[at..end];
    (end, word == b"begin" || word == b"end")
}

/// The character at byte offset `at` (which must be a char boundary).
fn char_at(text: &str, at: usize) -> char {
    text[at..].chars().next().unwrap_or('\u{FFFD}')
}

/// Whether a word starts at `at`: a word byte, or a non-ASCII letter or digit.
#[inline]
fn starts_word(text: &str, at: usize) -> bool {
    match text.as_bytes().get(at) {
        Some(&b) if b < 0x80 => is_word_byte(b),
        Some(_) => char_at(text, at).is_alphanumeric(),
        None => false,
    }
}

/// The word starting at `start` (where [`starts_word`]): its end and its token, which is a
/// keyword, a name, a number or a malformed word. Pure: the lexer's [`Lexer::word`] adds the
/// openers' bookkeeping.
#[inline]
fn scan_word(text: &str, start: usize) -> (usize, Tok) {
    let rest = &text.as_bytes()[start..];
    // ASCII first: a word byte at a time, remembering which classes were seen.
    let mut len = 0;
    let mut seen = 0u8;
    for &b in rest {
        let class = CLASS[b as usize];
        if class & WORD == 0 {
            break;
        }
        seen |= class;
        len += 1;
    }
    if rest.get(len).is_some_and(|&b| b >= 0x80) || len == 0 {
        return scan_word_unicode(text, start);
    }
    (start + len, classify_ascii(&rest[..len], seen))
}

/// The token of a non-empty ASCII word, given the classes of its bytes. For ASCII words these
/// are exactly [`is_name`] and [`is_number`]: a name starts with a letter or `_` and has no
/// sign or `.`; a letter or `_` rules out a number.
#[inline]
fn classify_ascii(word: &[u8], seen: u8) -> Tok {
    if CLASS[word[0] as usize] == LETTER {
        match word {
            _ if seen & SIGN != 0 => Tok::Bad(BadKind::Word),
            b"begin" => Tok::Begin,
            b"end" => Tok::End,
            _ => Tok::Name,
        }
    } else if seen == DIGIT || (seen & LETTER == 0 && is_number(word)) {
        Tok::Number
    } else {
        Tok::Bad(BadKind::Word)
    }
}

/// [`scan_word`] for a word with non-ASCII letters or digits.
fn scan_word_unicode(text: &str, start: usize) -> (usize, Tok) {
    let bytes = text.as_bytes();
    let mut end = start;
    let mut ascii = true;
    while let Some(&b) = bytes.get(end) {
        if is_word_byte(b) {
            end += 1;
        } else if b >= 0x80 {
            let c = char_at(text, end);
            if !c.is_alphanumeric() {
                break;
            }
            ascii = false;
            end += c.len_utf8();
        } else {
            break;
        }
    }
    let word = &text[start..end];
    let tok = match word {
        "begin" => Tok::Begin,
        "end" => Tok::End,
        _ if ascii && is_number(word.as_bytes()) => Tok::Number,
        _ if is_name(word) => Tok::Name,
        _ => Tok::Bad(BadKind::Word),
    };
    (end, tok)
}

/// The token at `at`, which is not white space, a comment or punctuation: a word, or one
/// character that starts no token (`Tok::Bad(BadKind::Char)`).
fn word_or_bad_char(text: &str, at: usize) -> (usize, Tok) {
    if starts_word(text, at) {
        scan_word(text, at)
    } else {
        (at + char_at(text, at).len_utf8(), Tok::Bad(BadKind::Char))
    }
}

/// Skips white space and comments from `at`, as [`Lexer`] does but recording nothing.
#[inline]
pub(crate) fn skip_trivia_silently(text: &str, at: usize) -> usize {
    skip_trivia_noting(text, at, |_, _| {})
}

/// Skips white space and comments from `at`, as [`Lexer`] does, telling `comment` where each
/// comment starts and ends.
#[inline]
pub(crate) fn skip_trivia_noting(
    text: &str,
    mut at: usize,
    mut comment: impl FnMut(usize, usize),
) -> usize {
    let bytes = text.as_bytes();
    loop {
        at = skip_ascii_space(bytes, at);
        match bytes.get(at) {
            Some(b'/') if bytes.get(at + 1) == Some(&b'*') => {
                let start = at;
                at = match find_pair(&bytes[at + 2..], b'*', b'/') {
                    Some(i) => at + 2 + i + 2,
                    None => bytes.len(),
                };
                comment(start, at);
            }
            Some(&b) if b >= 0x80 && char_at(text, at).is_whitespace() => {
                at += char_at(text, at).len_utf8()
            }
            _ => return at,
        }
    }
}

/// `[+-]?(digits(.digits*)?|.digits)`: signed integers and decimals, no exponent.
pub fn is_number(text: &[u8]) -> bool {
    let digits = match text.first() {
        Some(b'+' | b'-') => &text[1..],
        _ => text,
    };
    // One pass: digits and at most one `.`, with at least one digit.
    let (mut dot, mut digit) = (false, false);
    for &b in digits {
        match b {
            b'0'..=b'9' => digit = true,
            b'.' if !dot => dot = true,
            _ => return false,
        }
    }
    digit
}

/// A letter or `_`, then letters, digits and `_`. Letters may be any Unicode letters.
pub fn is_name(text: &str) -> bool {
    let mut chars = text.chars();
    match chars.next() {
        Some(c) if c == '_' || c.is_alphabetic() => {}
        _ => return false,
    }
    chars.all(|c| c == '_' || c.is_alphanumeric())
}

fn find_pair(haystack: &[u8], a: u8, b: u8) -> Option<usize> {
    let mut from = 0;
    while let Some(i) = haystack[from..].iter().position(|&x| x == a) {
        let at = from + i;
        if haystack.get(at + 1) == Some(&b) {
            return Some(at);
        }
        from = at + 1;
    }
    None
}

/// The diagnostics of the comments in `comments` (a lexer's side table over `text`): a `/*`
/// inside a comment (comments do not nest, so it is almost always a mistake; the first one in
/// each comment is reported) and a comment never closed (only the last can be).
pub fn comment_diagnostics(text: &str, comments: &[Comment], sink: &mut Diagnostics) {
    let bytes = text.as_bytes();
    for comment in comments {
        let (start, end) = (comment.span.start as usize, comment.span.end as usize);
        let closed = end - start >= 4 && bytes[..end].ends_with(b"*/");
        let inner_end = if closed { end - 2 } else { end };
        if let Some(i) = find_pair(&bytes[start + 2..inner_end], b'/', b'*') {
            let at = start + 2 + i;
            let span = Span::new(comment.span.file, at..at + 2);
            sink.push_with(Code::NestedCommentOpener, span, || {
                Diagnostic::new(
                    Code::NestedCommentOpener,
                    "`/*` inside a comment",
                    Label::new(span, "this does not open a nested comment"),
                )
                .with_secondary(
                    Span::new(comment.span.file, start..start + 2),
                    "the comment starts here",
                )
                .with_note("comments do not nest: the first `*/` ends the comment")
                .with_help("remove the inner `/*`, or close the first comment before it")
            });
        }
        if !closed {
            sink.push(
                Diagnostic::new(
                    Code::UnterminatedComment,
                    "unterminated comment",
                    Label::new(
                        Span::new(comment.span.file, start..start + 2),
                        "this comment is never closed",
                    ),
                )
                .with_help("close the comment with `*/`"),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<(Tok, &str)> {
        let counter = std::cell::Cell::new(0);
        Lexer::new(text, FileId(0), &counter)
            .map(|t| t.unwrap())
            .map(|(s, t, e)| (t, &text[s..e]))
            .collect()
    }

    #[test]
    fn words_are_classified_whole() {
        assert_eq!(
            kinds("begin l_elbow -150 +5 .5 5. 1.2.3 4x end"),
            vec![
                (Tok::Begin, "begin"),
                (Tok::Name, "l_elbow"),
                (Tok::Number, "-150"),
                (Tok::Number, "+5"),
                (Tok::Number, ".5"),
                (Tok::Number, "5."),
                (Tok::Bad(BadKind::Word), "1.2.3"),
                (Tok::Bad(BadKind::Word), "4x"),
                (Tok::End, "end"),
            ]
        );
    }

    #[test]
    fn a_name_before_a_colon_is_a_label_even_across_comments() {
        let toks = kinds("l_elbow /* c */ : x 0 -150;");
        assert_eq!(toks[0].0, Tok::Label(7));
        assert_eq!(toks[1], (Tok::Name, "x"));
    }

    #[test]
    fn comments_go_to_the_side_table_and_do_not_nest() {
        let counter = std::cell::Cell::new(0);
        let mut lexer = Lexer::new("a /* one /* two */ b */", FileId(0), &counter);
        let toks: Vec<_> = lexer.by_ref().map(|t| t.unwrap().1).collect();
        assert_eq!(
            toks,
            vec![
                Tok::Name,
                Tok::Name,
                Tok::Bad(BadKind::Char),
                Tok::Bad(BadKind::Char)
            ]
        );
        assert_eq!(lexer.comments.len(), 1);
        let mut sink = Diagnostics::new();
        comment_diagnostics("a /* one /* two */ b */", &lexer.comments, &mut sink);
        assert_eq!(sink.kept()[0].code, Code::NestedCommentOpener);
    }

    #[test]
    fn is_number_is_the_grammar_of_numbers() {
        // The definition, spelled out: `[+-]?(digits(.digits*)?|.digits)`.
        fn by_definition(text: &[u8]) -> bool {
            let digits = match text.first() {
                Some(b'+' | b'-') => &text[1..],
                _ => text,
            };
            let all = |s: &[u8]| s.iter().all(u8::is_ascii_digit);
            match digits.iter().position(|&b| b == b'.') {
                None => !digits.is_empty() && all(digits),
                Some(i) => {
                    let (int, frac) = (&digits[..i], &digits[i + 1..]);
                    all(int) && all(frac) && (!int.is_empty() || !frac.is_empty())
                }
            }
        }
        let alphabet = [b'0', b'7', b'.', b'+', b'-', b'x'];
        let mut words: Vec<Vec<u8>> = vec![Vec::new()];
        for _ in 0..5 {
            let longer: Vec<Vec<u8>> = words
                .iter()
                .flat_map(|w| {
                    alphabet.iter().map(move |&b| {
                        let mut w = w.clone();
                        w.push(b);
                        w
                    })
                })
                .collect();
            words.extend(longer);
        }
        for w in &words {
            assert_eq!(
                is_number(w),
                by_definition(w),
                "{:?}",
                String::from_utf8_lossy(w)
            );
        }
    }

    #[test]
    fn bad_characters_are_tokens() {
        assert_eq!(
            kinds("a\0@é→"),
            vec![
                (Tok::Name, "a"),
                (Tok::Bad(BadKind::Char), "\0"),
                (Tok::Bad(BadKind::Char), "@"),
                (Tok::Name, "é"),
                (Tok::Bad(BadKind::Char), "→"),
            ]
        );
    }
}
