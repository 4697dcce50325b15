//! The tokens and the pieces of them a tree keeps: what the lexer makes and the trees, the
//! grammars and every consumer read. They live here, below both [`crate::lexer`] and
//! [`crate::tree`], so that neither module needs the other.

use skel_diagnostics::Span;

/// A token kind. Token text is recovered from spans; no token owns a string.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tok {
    Begin,
    End,
    LParen,
    RParen,
    Colon,
    Semi,
    /// `NAME :`. The payload is the byte offset where the name ends.
    Label(u32),
    Name,
    Number,
    Bad(BadKind),
    /// Whole declarations `NAME : WORD* ;`, one or more, from the first name to the last
    /// `;`: only from a merging lexer, for the skeleton parser (see [`crate::lexer`]).
    Decls,
    /// A whole compound `begin NAME ITEM* end` whose items are names, limbs and compounds,
    /// from `begin` to `end`: only from a merging lexer.
    Compound,
    /// A whole limb of names only, `( NAME+ )`, from `(` to `)`: only from a merging lexer.
    Limb,
}

/// Why a [`Tok::Bad`] token is bad.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BadKind {
    /// One character that can start no token (`@`, a NUL byte, `U+FFFD`).
    Char,
    /// A word that is neither a name nor a number.
    Word,
}

/// What a word of a declaration, a coordinate line or a script is, as the lexer classified
/// it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WordKind {
    Name,
    Number,
    Bad(BadKind),
}

/// A comment, `/*` to `*/` inclusive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Comment {
    pub span: Span,
}

/// A number that is not finite, as a word spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NonFinite {
    NaN,
    Infinite,
}

/// Whether a word spells a number that is not finite: `nan`, `inf` or `infinity`, in any
/// case, with or without a sign. The lexer reads them as names (a joint may be called so);
/// a check that expects a number says what they are.
pub fn non_finite(word: &str) -> Option<NonFinite> {
    let unsigned = word.trim_start_matches(['+', '-']);
    if unsigned.eq_ignore_ascii_case("nan") {
        Some(NonFinite::NaN)
    } else if unsigned.eq_ignore_ascii_case("inf") || unsigned.eq_ignore_ascii_case("infinity") {
        Some(NonFinite::Infinite)
    } else {
        None
    }
}
