//! The lexer's fast path: well-formed constructs merged into one token each, for the
//! skeleton parser only ([`Lexer::merging`]).
//!
//! The table-driven parser spends most of its time on its shift/reduce steps, several per
//! token; the builder builds a merged construct in a plain loop, with the same calls in the
//! same order as the grammar's actions token by token. Three constructs merge: a run of whole
//! declarations `NAME : WORD* ;` ([`Tok::Decls`]), a whole compound `begin NAME ... end` of
//! names, limbs and compounds ([`Tok::Compound`]: in a correct skeleton, the whole
//! description), and a limb of names only `( NAME+ )` ([`Tok::Limb`]). The grammar accepts a
//! merged token exactly where its first token (the label, `begin`, `(`) starts the same
//! construct, and nothing inside a well-formed construct can cause an error, so trees and
//! diagnostics are the same as token by token (see [`Lexer::may_merge`] for the one
//! subtlety). The crate's differential test holds the two ways to the same trees and
//! diagnostics.
//!
//! This module holds both halves: the lexer's look-ahead that decides whether a construct
//! is well formed, and the helpers with which the builder takes a merged token apart again.

use super::{
    char_at, classify_ascii, is_word_byte, scan_word, skip_trivia_silently, starts_word, word_end,
    word_or_bad_char, Lexer, CLASS, MAX_RECOVERIES, SPACE, WORD,
};
use crate::token::{Tok, WordKind};

/// The tokens of the merged compounds ([`Tok::Compound`]) of one parse, as the lexer found
/// them, for the builder: the lexer checks a compound token by token before merging it, and
/// so knows where each token is.
#[derive(Debug, Default)]
pub(crate) struct MergedCompounds {
    /// `start..end` of every token of every merged compound, in order: `begin`, its head,
    /// names, `(`, `)`, `end`.
    tokens: Vec<(u32, u32)>,
    /// For each merged compound, in order: where its `begin` is and where its tokens start
    /// in `tokens`.
    compounds: Vec<(u32, u32)>,
    /// The first compound the builder has not read (the parser may drop a merged token in
    /// error recovery, and the builder then never asks for it).
    next: usize,
}

impl MergedCompounds {
    /// Room for the tokens of a text of `len` bytes (a generous guess: a token per four
    /// bytes, as a deeply indented description has), so that the list is not copied as it
    /// grows; room never used is never touched.
    pub(crate) fn for_text(len: usize) -> MergedCompounds {
        MergedCompounds {
            tokens: Vec::with_capacity(len / 4),
            ..MergedCompounds::default()
        }
    }

    /// The tokens of the merged compound whose `begin` is at `at`.
    pub(crate) fn tokens_of(&mut self, at: usize) -> &[(u32, u32)] {
        while self.compounds[self.next].0 as usize != at {
            self.next += 1;
        }
        let start = self.compounds[self.next].1 as usize;
        self.next += 1;
        let end = self
            .compounds
            .get(self.next)
            .map_or(self.tokens.len(), |c| c.1 as usize);
        &self.tokens[start..end]
    }
}

impl Lexer<'_> {
    /// Whether the next token may be a merged one. Besides a merging lexer
    /// ([`Lexer::merging`]), this needs the recovery count two below [`MAX_RECOVERIES`]:
    /// token by token, the lexer would check the count before each token of the construct, and the construct's first
    /// token may cost one recovery (say, a `(` directly inside a limb) after which the lexer
    /// would stop inside the construct; merged, it would stop after it.
    pub(super) fn may_merge(&self) -> bool {
        self.merged.is_some() && self.recoveries() + 2 <= MAX_RECOVERIES
    }

    /// Called just after a label: if a whole declaration follows, up to its `;`, moves past
    /// it and returns its end. Otherwise returns `None` with the lexer as it was (the
    /// comments the look-ahead read are forgotten, to be read again).
    ///
    /// Words need not be told apart here (the builder classifies them), so this skips every
    /// byte that can neither end a declaration nor start a comment or a keyword, and looks
    /// closer only at those ([`DECL_STOP`]).
    fn merge_decl(&mut self) -> Option<usize> {
        let (pos, comments) = (self.pos, self.comments.len());
        let bytes = self.bytes;
        let mut at = self.pos;
        loop {
            while bytes.get(at).is_some_and(|&b| !DECL_STOP[b as usize]) {
                at += 1;
            }
            let Some(&b) = bytes.get(at) else { break };
            match b {
                b';' => {
                    self.pos = at + 1;
                    return Some(self.pos);
                }
                // Not a word: the declaration ends without `;`, or a `:` makes a label.
                b'(' | b')' | b':' => break,
                b'/' if bytes.get(at + 1) == Some(&b'*') => {
                    self.pos = at;
                    self.comment();
                    at = self.pos;
                }
                b'/' => at += 1,
                // Inside a word (`at` > 0: the label comes first), or a word that may be a keyword.
                b'b' | b'e' if is_word_byte(bytes[at - 1]) => at += 1,
                b'b' | b'e' if bytes[at - 1] < 0x80 => match word_end(self.text, at) {
                    (_, true) => break,
                    (end, false) => at = end,
                },
                // Non-ASCII: Unicode white space and letters, the careful way.
                _ => {
                    self.pos = pos;
                    self.comments.truncate(comments);
                    return self.merge_decl_word_by_word();
                }
            }
        }
        self.pos = pos;
        self.comments.truncate(comments);
        None
    }

    /// [`Lexer::merge_decl`] a token at a time, for declarations with non-ASCII text.
    #[cold]
    fn merge_decl_word_by_word(&mut self) -> Option<usize> {
        let (pos, comments) = (self.pos, self.comments.len());
        loop {
            self.skip_trivia();
            let Some(&b) = self.bytes.get(self.pos) else {
                break;
            };
            match b {
                b';' => {
                    self.pos += 1;
                    return Some(self.pos);
                }
                // Not a word: the declaration ends without `;`, or a `:` makes a label.
                b'(' | b')' | b':' => break,
                // Where the words end is all that matters here; the builder classifies them.
                _ if starts_word(self.text, self.pos) => match word_end(self.text, self.pos) {
                    (_, true) => break,
                    (end, false) => self.pos = end,
                },
                _ => self.pos += char_at(self.text, self.pos).len_utf8(),
            }
        }
        self.pos = pos;
        self.comments.truncate(comments);
        None
    }

    /// Called just after a label: like [`Lexer::merge_decl`], and then takes the whole
    /// declarations that follow too, if any.
    pub(super) fn merge_decls(&mut self) -> Option<usize> {
        let mut end = self.merge_decl()?;
        loop {
            let comments = self.comments.len();
            self.skip_trivia();
            if !self.label_follows() || self.merge_decl().is_none() {
                // The run ends with the last whole declaration.
                self.pos = end;
                self.comments.truncate(comments);
                return Some(end);
            }
            end = self.pos;
        }
    }

    /// If a label `NAME :` is at `self.pos`, moves past it.
    fn label_follows(&mut self) -> bool {
        if !starts_word(self.text, self.pos) {
            return false;
        }
        let (name_end, Tok::Name) = scan_word(self.text, self.pos) else {
            return false;
        };
        self.pos = name_end;
        self.skip_trivia();
        if self.bytes.get(self.pos) != Some(&b':') {
            return false;
        }
        self.pos += 1;
        true
    }

    /// Called just after a `begin`: if a whole compound follows, a name and then names, limbs
    /// of names and compounds, and compounds, up to the matching `end`, moves past it and
    /// returns its end. Otherwise `None`, with the lexer as it was.
    pub(super) fn merge_compound(&mut self, begin: usize) -> Option<usize> {
        if begin < self.merge_compounds_from {
            return None;
        }
        let merged = self.merged?;
        let mut merged = merged.borrow_mut();
        let mark = merged.tokens.len();
        merged.tokens.push((begin as u32, begin as u32 + 5));
        let (pos, comments) = (self.pos, self.comments.len());
        let mut frames = std::mem::take(&mut self.frames);
        frames.clear();
        frames.push(false);
        let end = self.well_formed_compound(&mut frames, &mut merged.tokens);
        self.frames = frames;
        match end {
            Some(_) => merged.compounds.push((begin as u32, mark as u32)),
            None => merged.tokens.truncate(mark),
        }
        if end.is_none() {
            // The compounds inside this one that start before where it failed are not tried:
            // those still open there fail there too, and not trying the others keeps the
            // look-ahead linear in the input (each byte is looked at once).
            self.merge_compounds_from = self.pos.max(pos);
            self.pos = pos;
            self.comments.truncate(comments);
        }
        end
    }

    /// The look-ahead of [`Lexer::merge_compound`], after its `begin`: stops where the
    /// compound ends or at the first token that would not be its head, an item of a compound
    /// (a name, `(`, `begin`, `end`) or a link of a limb (a name, `begin`, `)`).
    /// A `:` stops it too, so no name here is a label.
    /// Each token's `start..end` goes to `tokens`.
    fn well_formed_compound(
        &mut self,
        frames: &mut Vec<bool>,
        tokens: &mut Vec<(u32, u32)>,
    ) -> Option<usize> {
        let mut head = true; // a name must follow `begin`
        loop {
            self.skip_trivia();
            let &b = self.bytes.get(self.pos)?;
            let in_limb = *frames.last()?;
            let at = self.pos as u32;
            match b {
                b'(' if !in_limb && !head => {
                    frames.push(true);
                    tokens.push((at, at + 1));
                }
                b')' if in_limb => {
                    frames.pop();
                    tokens.push((at, at + 1));
                }
                _ if starts_word(self.text, self.pos) => {
                    let (end, tok) = scan_word(self.text, self.pos);
                    tokens.push((at, end as u32));
                    match tok {
                        Tok::Name => {}
                        Tok::Begin if !head => {
                            frames.push(false);
                            head = true;
                            self.pos = end;
                            continue;
                        }
                        Tok::End if !in_limb && !head => {
                            frames.pop();
                            if frames.is_empty() {
                                self.pos = end;
                                return Some(end);
                            }
                        }
                        _ => return None,
                    }
                    head = false;
                    self.pos = end;
                    continue;
                }
                _ => return None,
            }
            self.pos += 1;
        }
    }

    /// Called just after a `(`: if names (not labels) and a `)` follow, moves past the `)`
    /// and returns its end; otherwise `None`, with the lexer as it was.
    pub(super) fn merge_limb(&mut self) -> Option<usize> {
        let (pos, comments) = (self.pos, self.comments.len());
        let mut names = 0;
        loop {
            self.skip_trivia();
            let Some(&b) = self.bytes.get(self.pos) else {
                break;
            };
            if b == b')' && names > 0 {
                self.pos += 1;
                return Some(self.pos);
            }
            if !starts_word(self.text, self.pos) {
                break;
            }
            match scan_word(self.text, self.pos) {
                (end, Tok::Name) => self.pos = end,
                _ => break,
            }
            names += 1;
        }
        self.pos = pos;
        self.comments.truncate(comments);
        None
    }
}

/// The bytes [`Lexer::merge_decl`] stops at: `;`, the bytes no declaration holds (`(`, `)`,
/// `:`), those that may start a comment (`/`) or a keyword (`b`, `e`), and non-ASCII ones.
static DECL_STOP: [bool; 256] = {
    let mut table = [false; 256];
    let mut b = 0;
    while b < 256 {
        table[b] = b >= 0x80 || matches!(b as u8, b';' | b'(' | b')' | b':' | b'/' | b'b' | b'e');
        b += 1;
    }
    table
};

/// Where the label at `at` of a merged declaration ([`Tok::Decls`]) ends: the end of its
/// name and of its `:`.
pub(crate) fn label_at(text: &str, at: usize) -> (usize, usize) {
    let (name_end, _) = word_end(text, at);
    let colon = skip_trivia_silently(text, name_end);
    debug_assert_eq!(text.as_bytes()[colon], b':');
    (name_end, colon + 1)
}

/// The words of a merged declaration ([`Tok::Decls`]) from `from` (the end of its `:`), each
/// with its kind as the token-by-token lexer would give it. Returns where its `;` is.
pub(crate) fn merged_decl_words(
    text: &str,
    from: usize,
    mut word: impl FnMut(WordKind, usize, usize),
) -> usize {
    let bytes = text.as_bytes();
    let mut at = from;
    loop {
        let class = CLASS[bytes[at] as usize];
        if class == SPACE {
            at += 1;
            continue;
        }
        if class & WORD != 0 {
            // The common case, an ASCII word: scanned and classified in one pass.
            let start = at;
            let mut seen = 0;
            while CLASS[bytes[at] as usize] & WORD != 0 {
                seen |= CLASS[bytes[at] as usize];
                at += 1;
            }
            if bytes[at] < 0x80 {
                word(
                    word_kind(classify_ascii(&bytes[start..at], seen)),
                    start,
                    at,
                );
                continue;
            }
            at = start;
        }
        // Comments, characters that start no token, non-ASCII text: as the lexer reads them.
        at = skip_trivia_silently(text, at);
        if bytes[at] == b';' {
            return at;
        }
        let (end, tok) = word_or_bad_char(text, at);
        word(word_kind(tok), at, end);
        at = end;
    }
}

/// The kind of a declaration's word.
fn word_kind(tok: Tok) -> WordKind {
    match tok {
        Tok::Name => WordKind::Name,
        Tok::Number => WordKind::Number,
        Tok::Bad(kind) => WordKind::Bad(kind),
        // The lexer merges no declaration with other tokens.
        _ => unreachable!("a merged declaration holds words only"),
    }
}

/// The names of a merged limb ([`Tok::Limb`]) between `from` (the end of its `(`) and `to`
/// (its `)`).
pub(crate) fn merged_limb_names(
    text: &str,
    from: usize,
    to: usize,
    mut name: impl FnMut(usize, usize),
) {
    let mut at = skip_trivia_silently(text, from);
    while at < to {
        let (end, _) = word_end(text, at);
        name(at, end);
        at = skip_trivia_silently(text, end);
    }
}

/// A token of a merged compound ([`Tok::Compound`]), as the builder reads it.
pub(crate) enum CompoundPart {
    /// `begin` at `.0..(.1)`, its head at `.2..(.3)`.
    Begin(usize, usize, usize, usize),
    End(usize, usize),
    LParen(usize),
    RParen(usize),
    Name(usize, usize),
}

/// The next token of a merged compound, from `tokens` (as [`MergedCompounds`] keeps them:
/// names, `(`, `)`, `begin NAME` and `end` only), and the tokens after it.
pub(crate) fn compound_part<'t>(
    text: &str,
    tokens: &'t [(u32, u32)],
) -> (CompoundPart, &'t [(u32, u32)]) {
    let (start, end) = (tokens[0].0 as usize, tokens[0].1 as usize);
    let word = &text.as_bytes()[start..end];
    let part = match word {
        b"(" => CompoundPart::LParen(start),
        b")" => CompoundPart::RParen(start),
        b"begin" => {
            let (hl, hr) = tokens[1];
            return (
                CompoundPart::Begin(start, end, hl as usize, hr as usize),
                &tokens[2..],
            );
        }
        b"end" => CompoundPart::End(start, end),
        _ => CompoundPart::Name(start, end),
    };
    (part, &tokens[1..])
}
