//! Semantic tokens: keywords, comments, numbers, axis letters, and joint names — with the
//! declared ones told apart from rigid ones.

use crate::{Analysis, Side};
use skel_diagnostics::FileId;
use skel_syntax::builder::AXIS_KEYWORD;
use skel_syntax::lexer::Lexer;
use skel_syntax::token::Tok;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TokenKind {
    Keyword,
    Comment,
    Number,
    Axis,
    Joint,
}

/// The kinds in legend order (the language server's legend follows it).
pub const TOKEN_KINDS: &[TokenKind] = &[
    TokenKind::Keyword,
    TokenKind::Comment,
    TokenKind::Number,
    TokenKind::Axis,
    TokenKind::Joint,
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TokenModifier {
    /// Where the joint is declared (or given coordinates).
    Declaration,
    /// A joint with no degrees of freedom.
    Rigid,
}

pub const TOKEN_MODIFIERS: &[TokenModifier] = &[TokenModifier::Declaration, TokenModifier::Rigid];

/// `(start, end, kind, modifier bits in TOKEN_MODIFIERS order)`, sorted by start.
pub fn semantic_tokens(analysis: &Analysis, side: Side) -> Vec<(usize, usize, TokenKind, u32)> {
    let text = analysis.text(side);
    let figure = &analysis.checked.figure;
    let rigid = |name: &str| figure.joint(name).is_some_and(|j| figure.is_rigid(j));
    let counter = std::cell::Cell::new(0);
    let mut lexer = Lexer::new(text, FileId(0), &counter);
    lexer.structural = false;
    let mut out = Vec::new();
    // In a skeleton, words between a label and `;` are a declaration's: axes and bounds.
    let mut in_decl = false;
    let mut word_index = 0usize;
    // In a coordinate file, whether the current line's `axis` clause has begun: its keyword
    // is a keyword and its order an axis word, not joints.
    let mut in_entry = false;
    let mut in_clause = false;
    for (s, tok, e) in lexer.by_ref().flatten() {
        match tok {
            Tok::Begin | Tok::End => out.push((s, e, TokenKind::Keyword, 0)),
            Tok::Number => {
                out.push((s, e, TokenKind::Number, 0));
                word_index += 1;
            }
            Tok::Label(name_end) => {
                let name = &text[s..name_end as usize];
                let bits = 1 | if rigid(name) { 2 } else { 0 };
                out.push((s, name_end as usize, TokenKind::Joint, bits));
                in_decl = side == Side::Skeleton;
                in_entry = side == Side::Coords;
                in_clause = false;
                word_index = 0;
            }
            Tok::Name if in_entry && !in_clause && &text[s..e] == AXIS_KEYWORD => {
                out.push((s, e, TokenKind::Keyword, 0));
                in_clause = true;
            }
            Tok::Name if in_clause => out.push((s, e, TokenKind::Axis, 0)),
            Tok::Name if in_decl => {
                out.push((
                    s,
                    e,
                    if word_index.is_multiple_of(3) {
                        TokenKind::Axis
                    } else {
                        TokenKind::Number
                    },
                    0,
                ));
                word_index += 1;
            }
            Tok::Name => {
                let bits = if rigid(&text[s..e]) { 2 } else { 0 };
                out.push((s, e, TokenKind::Joint, bits));
            }
            Tok::Semi => {
                in_decl = false;
                in_entry = false;
                in_clause = false;
            }
            _ => {}
        }
    }
    for c in &lexer.comments {
        out.push((
            c.span.start as usize,
            c.span.end as usize,
            TokenKind::Comment,
            0,
        ));
    }
    out.sort_by_key(|t| t.0);
    out
}
