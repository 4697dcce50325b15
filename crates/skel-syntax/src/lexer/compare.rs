//! Two texts compared lexeme by lexeme, in one pass over both and without building tokens:
//! the formatter's verification that its output is its input laid out again.
//!
//! The texts are walked in lockstep with the lexer's own rules (its white space, comments,
//! words and punctuation; [`Lexer`](super::Lexer) agrees, see the tests below): two tokens
//! whose bytes are equal are the same token, so a word is classified only where the two
//! spellings differ, and then the caller decides (the formatter accepts a number respelt
//! canonically). Comments are compared in order, as their own sequence, wherever they fall
//! between the tokens. Nothing is allocated but a queue of the comments one text has reached
//! and the other not yet (usually none, or one).
//!
//! The same tokens make the same parse — every parser reads only the tokens' kinds and texts
//! — so the same tree, the same diagnostics and, after the checker, the same figure.

use super::{
    scan_word, skip_ascii_space, skip_trivia_noting, starts_word, word_or_bad_char, CLASS, SPACE,
    WORD,
};
use crate::token::Tok;
use std::collections::VecDeque;
use std::ops::Range;

/// What differs first between two texts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DifferenceKind {
    /// A token differs, or one text has a token where the other ends.
    Token,
    /// A comment differs, or one text has more comments than the other.
    Comment,
}

/// The first difference [`compare_lexemes`] found: its kind, and where it is in each text
/// (an empty range at the end of a text that has nothing there).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Difference {
    pub kind: DifferenceKind,
    pub a: Range<usize>,
    pub b: Range<usize>,
}

/// Compares the lexemes of `a` and `b`: the same tokens in the same order, and the same
/// comments in the same order. Tokens with equal bytes are equal; two words spelt
/// differently are equal when `same_word` says so (it gets each word's token kind and text);
/// two comments are equal when `same_comment` says so. White space never matters.
pub fn compare_lexemes(
    a: &str,
    b: &str,
    mut same_word: impl FnMut((Tok, &str), (Tok, &str)) -> bool,
    mut same_comment: impl FnMut(&str, &str) -> bool,
) -> Result<(), Difference> {
    let mut pending = Pending::default();
    let (mut i, mut j) = (0, 0);
    loop {
        i = skip_trivia_noting(a, i, |s, e| pending.a.push_back(s..e));
        j = skip_trivia_noting(b, j, |s, e| pending.b.push_back(s..e));
        pending.match_pairs(a, b, &mut same_comment)?;
        let token_difference = |ie, je| Difference {
            kind: DifferenceKind::Token,
            a: i..ie,
            b: j..je,
        };
        match (i < a.len(), j < b.len()) {
            (false, false) => break,
            (true, false) => return Err(token_difference(token_end(a, i), j)),
            (false, true) => return Err(token_difference(i, token_end(b, j))),
            (true, true) => {}
        }
        let (ai, aj) = agreeing_lexemes(&a.as_bytes()[i..], &b.as_bytes()[j..]);
        if ai > 0 {
            (i, j) = (i + ai, j + aj);
            continue;
        }
        if let Some(len) = same_ascii_token(a.as_bytes(), i, b.as_bytes(), j) {
            (i, j) = (i + len, j + len);
            continue;
        }
        let (ie, je) = (token_end(a, i), token_end(b, j));
        if a.as_bytes()[i..ie] != b.as_bytes()[j..je] && !same_words(a, i, b, j, &mut same_word) {
            return Err(token_difference(ie, je));
        }
        (i, j) = (ie, je);
    }
    pending.finish(a.len(), b.len())
}

/// How far `a` and `b`, both at the start of a token, hold the same tokens and no comment,
/// found without lexing: stretches of the same bytes without a `/` (so without a comment),
/// separated by white space in both (which may differ: one space or many, a line break).
/// The end is just after white space in both texts, so no byte after it decides where a
/// token before it ends; `(0, 0)` when there is no such stretch. A formatted text and its
/// input mostly differ only in their white space (the indentation, the columns of aligned
/// declarations), so most of both texts is compared here, eight bytes at a time where they
/// agree, and the lexeme-by-lexeme comparison only sees the rest.
#[inline]
fn agreeing_lexemes(a: &[u8], b: &[u8]) -> (usize, usize) {
    let is_space = |c: Option<&u8>| c.is_some_and(|&c| CLASS[c as usize] == SPACE);
    let (mut i, mut j) = (0, 0);
    loop {
        let same = agreeing_without_slash(&a[i..], &b[j..]);
        if is_space(a.get(i + same)) && is_space(b.get(j + same)) {
            (i, j) = (skip_ascii_space(a, i + same), skip_ascii_space(b, j + same));
            continue;
        }
        // The last stretch counts up to its last white space byte, if it has one.
        return match a[i..i + same]
            .iter()
            .rposition(|&c| CLASS[c as usize] == SPACE)
        {
            Some(last_space) => (i + last_space + 1, j + last_space + 1),
            None => (i, j),
        };
    }
}

/// How many bytes `a` and `b` agree on from their start, up to (not including) the first `/`.
fn agreeing_without_slash(a: &[u8], b: &[u8]) -> usize {
    const SLASHES: u64 = u64::from_le_bytes([b'/'; 8]);
    const LOW: u64 = u64::from_le_bytes([0x01; 8]);
    const HIGH: u64 = u64::from_le_bytes([0x80; 8]);
    let n = a.len().min(b.len());
    let mut at = 0;
    while at + 8 <= n {
        let x = u64::from_le_bytes(a[at..at + 8].try_into().expect("8 bytes"));
        let y = u64::from_le_bytes(b[at..at + 8].try_into().expect("8 bytes"));
        // A byte of `slash` is 0 exactly where `x` has a `/`; the classic test marks the
        // lowest such byte exactly (marks above it may be false, and are never used).
        let slash = x ^ SLASHES;
        let stop = (x ^ y) | ((slash.wrapping_sub(LOW) & !slash & HIGH) >> 7);
        if stop != 0 {
            // Little-endian: the lowest marked byte is the first that differs or is a `/`.
            return at + stop.trailing_zeros() as usize / 8;
        }
        at += 8;
    }
    while at < n && a[at] == b[at] && a[at] != b'/' {
        at += 1;
    }
    at
}

/// The fast path, for the common case: the tokens at `a[i..]` and `b[j..]` are the same
/// ASCII token, byte for byte, found in one scan of both. Its length, or `None` when they
/// differ or either may hold more than ASCII (then [`token_end`] decides).
#[inline]
fn same_ascii_token(a: &[u8], i: usize, b: &[u8], j: usize) -> Option<usize> {
    let first = a[i];
    if first != b[j] || first >= 0x80 {
        return None;
    }
    if CLASS[first as usize] & WORD == 0 {
        // Punctuation, or one character that starts no token.
        return Some(1);
    }
    let mut len = 1;
    loop {
        match (a.get(i + len), b.get(j + len)) {
            (Some(&x), Some(&y)) if x == y && CLASS[x as usize] & WORD != 0 => len += 1,
            (x, y) => {
                let ends =
                    |c: Option<&u8>| c.is_none_or(|&c| c < 0x80 && CLASS[c as usize] & WORD == 0);
                return (ends(x) && ends(y)).then_some(len);
            }
        }
    }
}

/// Whether the differently spelt tokens at `a[i..]` and `b[j..]` are words that `same_word`
/// takes for the same.
fn same_words(
    a: &str,
    i: usize,
    b: &str,
    j: usize,
    same_word: &mut impl FnMut((Tok, &str), (Tok, &str)) -> bool,
) -> bool {
    fn word(text: &str, at: usize) -> Option<(Tok, &str)> {
        starts_word(text, at).then(|| {
            let (end, tok) = scan_word(text, at);
            (tok, &text[at..end])
        })
    }
    match (word(a, i), word(b, j)) {
        (Some(v), Some(w)) => same_word(v, w),
        _ => false,
    }
}

/// The end of the token starting at `at` (where there is no white space or comment), by the
/// lexer's rules: a punctuation mark, a word, or one character that starts no token.
#[inline]
fn token_end(text: &str, at: usize) -> usize {
    let bytes = text.as_bytes();
    match bytes[at] {
        b'(' | b')' | b':' | b';' => at + 1,
        b if CLASS[b as usize] & WORD != 0 => {
            let mut end = at + 1;
            while bytes
                .get(end)
                .is_some_and(|&b| CLASS[b as usize] & WORD != 0)
            {
                end += 1;
            }
            if bytes.get(end).is_some_and(|&b| b >= 0x80) {
                scan_word(text, at).0
            } else {
                end
            }
        }
        b if b >= 0x80 => word_or_bad_char(text, at).0,
        _ => at + 1,
    }
}

/// The comments one text has reached and the other not yet.
#[derive(Default)]
struct Pending {
    a: VecDeque<Range<usize>>,
    b: VecDeque<Range<usize>>,
}

impl Pending {
    /// Compares the comments both texts have reached, in order.
    fn match_pairs(
        &mut self,
        a: &str,
        b: &str,
        same_comment: &mut impl FnMut(&str, &str) -> bool,
    ) -> Result<(), Difference> {
        while !self.a.is_empty() && !self.b.is_empty() {
            let (x, y) = (self.a.pop_front(), self.b.pop_front());
            let (x, y) = (x.unwrap_or_default(), y.unwrap_or_default());
            if !same_comment(&a[x.clone()], &b[y.clone()]) {
                return Err(Difference {
                    kind: DifferenceKind::Comment,
                    a: x,
                    b: y,
                });
            }
        }
        Ok(())
    }

    /// At the end of both texts: a comment left over is one the other text lacks.
    fn finish(mut self, a_len: usize, b_len: usize) -> Result<(), Difference> {
        let (a, b) = (self.a.pop_front(), self.b.pop_front());
        if a.is_none() && b.is_none() {
            return Ok(());
        }
        Err(Difference {
            kind: DifferenceKind::Comment,
            a: a.unwrap_or(a_len..a_len),
            b: b.unwrap_or(b_len..b_len),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lexer::Lexer;
    use skel_diagnostics::FileId;

    /// The plain lexer's tokens (kind and text) and comments: what `compare_lexemes` must
    /// agree with.
    fn lexed(text: &str) -> (Vec<(Tok, &str)>, Vec<&str>) {
        let recoveries = std::cell::Cell::new(0);
        let mut lexer = Lexer::new(text, FileId(0), &recoveries);
        // Coordinate-file mode: no zero-width closers at the end of the file.
        lexer.structural = false;
        // A label (`NAME :`) is two tokens here: the name and the colon.
        let tokens = lexer
            .by_ref()
            .map(|t| t.expect("the lexer never fails"))
            .flat_map(|(s, t, e)| match t {
                Tok::Label(name_end) => {
                    vec![(Tok::Name, &text[s..name_end as usize]), (Tok::Colon, ":")]
                }
                _ => vec![(t, &text[s..e])],
            })
            .collect();
        let comments = lexer
            .comments
            .iter()
            .map(|c| &text[c.span.range()])
            .collect();
        (tokens, comments)
    }

    /// `compare_lexemes` with exact words and comments.
    fn same(a: &str, b: &str) -> bool {
        compare_lexemes(a, b, |v, w| v == w, |x, y| x == y).is_ok()
    }

    /// A tiny deterministic generator of lexeme soup, with every kind of trivia.
    fn soup(seed: u64, len: usize) -> Vec<&'static str> {
        const PIECES: [&str; 24] = [
            " ",
            "\n",
            "\r\n",
            "\t",
            "\u{a0}",
            "/* c */",
            "/* a\nb */",
            "/*",
            "(",
            ")",
            ":",
            ";",
            "begin",
            "end",
            "knee",
            "x",
            "-150",
            "+5",
            "0.5",
            "4x",
            "@",
            "é",
            "/",
            "ß1",
        ];
        let mut state = seed;
        (0..len)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                PIECES[(state >> 33) as usize % PIECES.len()]
            })
            .collect()
    }

    /// On pairs of generated texts — the same pieces joined with nothing, a space or a line
    /// break (which may join or split tokens, or open a comment), and unrelated texts — the
    /// comparison agrees with the lexer: equal exactly when the token streams and the comment
    /// sequences are.
    #[test]
    fn agrees_with_the_lexer() {
        let (mut equal, mut pairs) = (0, 0);
        for seed in 0..3000u64 {
            let pieces = soup(seed, 1 + seed as usize % 9);
            let other = soup(seed / 2, 1 + seed as usize % 7).concat();
            let texts = [
                pieces.concat(),
                pieces.join(" "),
                pieces.join("\n  "),
                other,
            ];
            for a in &texts {
                for b in &texts {
                    let ((ta, ca), (tb, cb)) = (lexed(a), lexed(b));
                    let texts_of = |t: &[(Tok, &'_ str)]| {
                        t.iter().map(|&(_, s)| s.to_string()).collect::<Vec<_>>()
                    };
                    let expected = texts_of(&ta) == texts_of(&tb) && ca == cb;
                    assert_eq!(same(a, b), expected, "{a:?} against {b:?}");
                    equal += usize::from(expected && a != b);
                    pairs += 1;
                }
            }
        }
        // Both answers are exercised, on texts that differ.
        assert!(
            equal > pairs / 10 && equal < pairs / 2,
            "{equal} of {pairs}"
        );
    }

    #[test]
    fn white_space_never_matters_but_tokens_and_comments_do() {
        assert!(same("a:x 0 1;/*c*/", "a : x  0\n1 ; \n/*c*/\n"));
        assert!(
            same("a /* c */ : x", "a: /* c */ x"),
            "comments are their own sequence"
        );
        assert!(!same("a: x 0 1;", "a: x 0 1"));
        assert!(!same("a: x 0 1;", "a: x 0 12;"));
        assert!(!same("ab", "a b"), "a word split in two");
        assert!(!same("/* c */ a", "a"));
        assert!(!same("a /* c */", "a /* d */"));
        assert!(!same("/* c */ /* d */", "/* d */ /* c */"));
        assert!(!same("a", "a /* c"), "an unclosed comment");
    }

    /// The stretches compared without lexing (`agreeing_lexemes`) end where a token may go on
    /// or a comment start, at every position in and around an eight-byte step.
    #[test]
    fn agreeing_stretches_end_where_a_token_may_go_on() {
        for n in 1..20 {
            let word = "w".repeat(n);
            let same_tokens = [
                (format!("{word} x"), format!("{word}\n    x")),
                (format!("{word}  {word};"), format!("{word} {word} ;")),
                (format!("a {word}/* c */b"), format!("a {word} /* c */ b")),
            ];
            for (a, b) in &same_tokens {
                assert!(same(a, b), "{a:?} against {b:?}");
            }
            let other_tokens = [
                (format!("{word} x"), format!("{word}x")),
                (format!("{word} x"), format!("{word} xy")),
                (format!("{word} x /* c */"), format!("{word} x /* d */")),
                (format!("{word} x"), format!("{word} x/* c */")),
                (format!("{word}é x"), format!("{word} é x")),
                (format!("{word} ab"), format!("{word} a b")),
            ];
            for (a, b) in &other_tokens {
                assert!(!same(a, b), "{a:?} against {b:?}");
                assert!(!same(b, a), "{b:?} against {a:?}");
            }
        }
    }

    #[test]
    fn words_spelt_differently_are_the_callers_to_judge() {
        let numbers = |v: (Tok, &str), w: (Tok, &str)| {
            v.0 == Tok::Number && w.0 == Tok::Number && v.1.trim_start_matches('+') == w.1
        };
        let any = |_: &str, _: &str| true;
        assert!(compare_lexemes("x +5", "x 5", numbers, any).is_ok());
        assert!(compare_lexemes("+x", "x", numbers, any).is_err());
        assert!(
            compare_lexemes("(", ")", |_, _| true, any).is_err(),
            "not words"
        );
        let d = compare_lexemes("a: x 0 1;", "a: y 0 1;", numbers, any).unwrap_err();
        assert_eq!((d.kind, d.a, d.b), (DifferenceKind::Token, 3..4, 3..4));
        let d = compare_lexemes("a", "a /* c */", numbers, any).unwrap_err();
        assert_eq!((d.kind, d.a, d.b), (DifferenceKind::Comment, 1..1, 2..9));
    }
}
