//! Tree builders called from the grammar actions.
//!
//! The grammars build into flat arrays through these builders instead of returning nested
//! values, so nothing in parsing recurses or allocates per compound. Children are collected
//! on one `pending` stack: an opener records a mark, and the closing reduction moves
//! everything above the mark into the node's child run. When error recovery discards an
//! opener, its children stay on the stack and the enclosing construct adopts them, which keeps
//! as much of the figure as possible for the checker.

use crate::lexer::{self, CompoundPart};
use crate::token::{BadKind, Tok, WordKind};
use crate::tree::*;
use lalrpop_util::{ErrorRecovery, ParseError};
use skel_diagnostics::{Code, Diagnostic, FileId, Label, Span};

pub(crate) type Recovery = ErrorRecovery<usize, Tok, std::convert::Infallible>;

/// `(start, end, mark)` of an opener: `begin`, `(` or a label.
pub type Open = (usize, usize, u32);

/// What the shared error conversion needs to know.
pub(crate) struct ErrorSink<'a> {
    pub text: &'a str,
    /// Shared with the lexer, which stops early past [`crate::lexer::MAX_RECOVERIES`].
    pub recoveries: &'a std::cell::Cell<u32>,
    pub file: FileId,
    pub diagnostics: Vec<Diagnostic>,
    /// Errors at the end of the file, kept only if no `begin` or `(` is left open there
    /// (which the lexer's list of unclosed openers reports more precisely).
    pub at_eof: Vec<Diagnostic>,
}

impl ErrorSink<'_> {
    /// Counts one error recovery; every `!` action calls it.
    pub fn recovered(&self) {
        self.recoveries.set(self.recoveries.get() + 1);
    }

    /// Records a diagnostic for an error at `recovery`.
    pub fn report(&mut self, diagnostic: Diagnostic, recovery: &Recovery) {
        let diagnostic = self.with_dropped(diagnostic, recovery);
        if self.error_token(recovery).is_some() {
            self.diagnostics.push(diagnostic);
        } else {
            self.at_eof.push(diagnostic);
        }
    }

    pub fn span(&self, start: usize, end: usize) -> Span {
        Span::new(self.file, start..end)
    }

    /// Where the parser gave up: the offending token, or `None` at the end of the file.
    pub fn error_token(&self, recovery: &Recovery) -> Option<(Span, Tok)> {
        match &recovery.error {
            ParseError::UnrecognizedToken {
                token: (l, tok, r), ..
            }
            | ParseError::ExtraToken { token: (l, tok, r) } => Some(match *tok {
                // A merged token is an error exactly where its first token would be (see
                // crate::lexer): report that token, as token by token.
                Tok::Decls => {
                    let (name_end, colon_end) = lexer::label_at(self.text, *l);
                    (self.span(*l, colon_end), Tok::Label(name_end as u32))
                }
                Tok::Compound => (self.span(*l, *l + 5), Tok::Begin),
                Tok::Limb => (self.span(*l, *l + 1), Tok::LParen),
                tok => (self.span(*l, *r), tok),
            }),
            _ => None,
        }
    }

    pub fn describe(&self, span: Span, tok: Tok) -> String {
        let text = &self.text[span.range()];
        match tok {
            Tok::Label(end) => format!("`{}:`", &self.text[span.start as usize..end as usize]),
            Tok::Bad(BadKind::Char) => format!("`{}`", text.escape_debug()),
            _ => format!("`{text}`"),
        }
    }

    /// Adds a label over the tokens error recovery skipped, if any.
    pub fn with_dropped(&self, mut diagnostic: Diagnostic, recovery: &Recovery) -> Diagnostic {
        if let (Some(first), Some(last)) = (
            recovery.dropped_tokens.first(),
            recovery.dropped_tokens.last(),
        ) {
            let n = recovery.dropped_tokens.len();
            diagnostic = diagnostic.with_secondary(
                self.span(first.0, last.2),
                format!("{n} token{} skipped here", if n == 1 { "" } else { "s" }),
            );
        }
        diagnostic
    }

    pub fn unexpected(&mut self, recovery: &Recovery, what: &str) {
        let diagnostic = match self.error_token(recovery) {
            Some((span, tok)) => Diagnostic::new(
                Code::UnexpectedToken,
                format!("unexpected {}", self.describe(span, tok)),
                Label::new(span, format!("expected {what}")),
            ),
            None => Diagnostic::new(
                Code::UnexpectedToken,
                "unexpected end of file",
                Label::new(
                    self.span(self.text.len(), self.text.len()),
                    format!("expected {what}"),
                ),
            ),
        };
        self.report(diagnostic, recovery);
    }
}

/// Builds a [`SkelTree`].
pub struct SkelBuilder<'a> {
    pub(crate) sink: ErrorSink<'a>,
    pub(crate) tree: SkelTree,
    pending: Vec<NodeId>,
    /// End of the most recent description item, for "the limb ends here" labels.
    last_item_end: usize,
    /// End of the `:` of the most recent label: where a declaration without words ends.
    label_end: usize,
    /// The tokens of merged compounds, from the lexer.
    merged: &'a std::cell::RefCell<lexer::MergedCompounds>,
}

impl<'a> SkelBuilder<'a> {
    /// A builder for the skeleton grammar, whose lexer merges constructs into single tokens
    /// ([`lexer::Lexer::merging`], with the same `recoveries` and `merged`).
    ///
    /// The tree is built in `recycled`'s arrays, emptied first: a caller that parses again
    /// and again (an editor, a benchmark) keeps their memory instead of faulting in fresh
    /// pages for every parse.
    pub(crate) fn new(
        text: &'a str,
        file: FileId,
        recoveries: &'a std::cell::Cell<u32>,
        recycled: SkelTree,
        merged: &'a std::cell::RefCell<lexer::MergedCompounds>,
    ) -> SkelBuilder<'a> {
        let mut tree = recycled;
        tree.file = file;
        tree.decls.clear();
        tree.words.clear();
        tree.nodes.clear();
        tree.children.clear();
        tree.top.clear();
        tree.comments.clear();
        tree.heads.clear();
        // Generous guesses from the text's length (a typical skeleton has a node per 40
        // bytes, a word per 15): growing a big array by doubling copies it and touches twice
        // the memory, while capacity never used is never touched.
        tree.nodes.reserve(text.len() / 16);
        tree.children.reserve(text.len() / 16);
        tree.words.reserve(text.len() / 8);
        tree.decls.reserve(text.len() / 32);
        SkelBuilder {
            sink: ErrorSink {
                text,
                recoveries,
                file,
                diagnostics: Vec::new(),
                at_eof: Vec::new(),
            },
            tree,
            pending: Vec::new(),
            last_item_end: 0,
            label_end: 0,
            merged,
        }
    }

    fn span(&self, start: usize, end: usize) -> Span {
        self.sink.span(start, end)
    }

    fn add(&mut self, kind: NodeKind, span: Span, children: (u32, u32)) -> NodeId {
        let id = self.tree.nodes.len() as NodeId;
        self.tree.nodes.push(Node {
            kind,
            span,
            children,
        });
        self.last_item_end = span.end as usize;
        id
    }

    pub fn mark(&self) -> u32 {
        self.pending.len() as u32
    }

    pub fn push(&mut self, node: NodeId) {
        self.pending.push(node);
    }

    /// Moves the children above `mark` into the pool.
    fn take_children(&mut self, mark: u32) -> (u32, u32) {
        let mark = (mark as usize).min(self.pending.len());
        let start = self.tree.children.len() as u32;
        self.tree.children.extend(self.pending.drain(mark..));
        (start, self.tree.children.len() as u32 - start)
    }

    pub fn joint(&mut self, l: usize, r: usize) -> NodeId {
        self.add(NodeKind::Joint, self.span(l, r), (0, 0))
    }

    pub fn stray(&mut self, kind: StrayKind, l: usize, r: usize) -> NodeId {
        self.add(NodeKind::Stray(kind), self.span(l, r), (0, 0))
    }

    pub fn top_node(&mut self, node: NodeId) {
        // Anything a discarded opener left behind belongs to no compound: drop it.
        self.pending.clear();
        self.tree.top.push(TopItem::Node(node));
    }

    pub fn top_decl(&mut self, decl: u32) {
        self.tree.top.push(TopItem::Decl(decl));
    }

    pub fn top_error(&mut self, recovery: Recovery) {
        self.sink.recovered();
        self.pending.clear();
        self.sink
            .unexpected(&recovery, "a declaration or `begin body`");
    }

    pub fn decl_head(&mut self, l: usize, name_end: u32, r: usize) -> Open {
        self.label_end = r;
        (l, name_end as usize, self.tree.words.len() as u32)
    }

    pub fn word(&mut self, kind: WordKind, l: usize, r: usize) {
        let span = self.span(l, r);
        self.tree.words.push(Word { span, kind });
    }

    pub fn decl(&mut self, head: Open, semi: Option<(usize, usize)>) -> u32 {
        let (l, name_end, words_start) = head;
        let words_end = self.tree.words.len() as u32;
        let end = match semi {
            Some((_, r)) => r,
            None => self
                .tree
                .words
                .last()
                .filter(|_| words_end > words_start)
                .map_or(self.label_end, |w| w.span.end as usize),
        };
        let id = self.tree.decls.len() as u32;
        self.tree.decls.push(Decl {
            name: self.span(l, name_end),
            span: self.span(l, end.min(self.sink.text.len())),
            words: (words_start, words_end),
            semi: semi.map(|(l, r)| self.span(l, r)),
        });
        id
    }

    pub fn decl_unterminated(&mut self, head: Open, recovery: Recovery) -> u32 {
        self.sink.recovered();
        let id = self.decl(head, None);
        let decl = self.tree.decls[id as usize];
        let name = &self.sink.text[decl.name.range()];
        let at = self.sink.error_token(&recovery);
        let (first, last) = decl.words;
        let last_token = if last > first {
            self.tree.words[last as usize - 1].span
        } else {
            decl.span // only the name and its `:`
        };
        {
            let mut diagnostic = Diagnostic::new(
                Code::MissingSemicolon,
                format!("the declaration of `{name}` is not ended by `;`"),
                Label::new(last_token, "expected `;` after this"),
            )
            .with_help(format!(
                "end the declaration with `;`: `{};`",
                &self.sink.text[decl.span.range()]
            ));
            if let Some((span, tok)) = at {
                let what = self.sink.describe(span, tok);
                diagnostic = diagnostic
                    .with_secondary(span, format!("{what} cannot be part of a declaration"));
            }
            self.sink.report(diagnostic, &recovery);
        }
        id
    }

    /// Merged declarations ([`Tok::Decls`]) from `l` to `r`, at the top level (`top`) or as
    /// items of a compound: the same calls, in the same order, as the grammar makes for their
    /// tokens one by one.
    pub fn merged_decls(&mut self, l: usize, r: usize, top: bool) {
        let text = self.sink.text;
        let mut at = l;
        while at < r {
            let (name_end, colon_end) = lexer::label_at(text, at);
            let head = self.decl_head(at, name_end as u32, colon_end);
            let semi =
                lexer::merged_decl_words(text, colon_end, |kind, wl, wr| self.word(kind, wl, wr));
            let decl = self.decl(head, Some((semi, semi + 1)));
            if top {
                self.top_decl(decl);
            } else {
                let node = self.decl_node(decl);
                self.push(node);
            }
            at = lexer::skip_trivia_silently(text, semi + 1);
        }
    }

    pub fn decl_node(&mut self, decl: u32) -> NodeId {
        let span = self.tree.decls[decl as usize].span;
        self.add(NodeKind::Decl(decl), span, (0, 0))
    }

    pub fn missing_head(&mut self, recovery: Recovery) -> Option<(usize, usize)> {
        self.sink.recovered();
        let diagnostic = match self.sink.error_token(&recovery) {
            // A zero-width token is the lexer's closer at the end of the file: the `begin` is
            // reported as never closed.
            Some((span, _)) if span.start == span.end => return None,
            Some((span, tok)) => Diagnostic::new(
                Code::MissingCompoundHead,
                format!(
                    "expected the name of the compound joint after `begin`, found {}",
                    self.sink.describe(span, tok)
                ),
                Label::new(span, "expected a joint name before this"),
            ),
            None => return None, // end of file: reported as an unclosed `begin`
        };
        let diagnostic = diagnostic.with_help(
            "the first name after `begin` is the joint its dependents attach to: `begin wrist thumb index end`",
        );
        self.sink.report(diagnostic, &recovery);
        None
    }

    pub fn compound(
        &mut self,
        open: Open,
        head: Option<(usize, usize)>,
        end: Option<(usize, usize)>,
    ) -> NodeId {
        // A zero-width `end` is the lexer's, closing the compound at the end of the file.
        let end = end.filter(|(l, r)| l != r);
        let (l, r, mark) = open;
        let children = self.take_children(mark);
        let last = end.map(|e| e.1).unwrap_or_else(|| {
            let child_end = self.last_child_end(children);
            child_end.max(head.map_or(r, |h| h.1))
        });
        let head = match head {
            Some((hl, hr)) => {
                let span = self.span(hl, hr);
                self.tree.heads.push(span);
                self.tree.heads.len() as u32 - 1
            }
            None => NO_HEAD,
        };
        let kind = NodeKind::Compound {
            head,
            closed: end.is_some(),
        };
        self.add(kind, self.span(l, last), children)
    }

    pub fn compound_unclosed(
        &mut self,
        open: Open,
        head: Option<(usize, usize)>,
        recovery: Recovery,
    ) -> NodeId {
        self.sink.recovered();
        let node = self.compound(open, head, None);
        if let Some((span, tok)) = self.sink.error_token(&recovery) {
            let n = self.tree.nodes[node as usize];
            let head_text = head.map_or(String::new(), |(hl, hr)| {
                format!(" {}", &self.sink.text[hl..hr])
            });
            let what = self.sink.describe(span, tok);
            let diagnostic = Diagnostic::new(
                Code::UnclosedCompound,
                format!("`begin{head_text}` is not closed before {what}"),
                Label::new(self.span(open.0, open.1), "this compound is never closed"),
            )
            .with_secondary(span, "expected `end` before this")
            .with_help("close the compound with `end`")
            .with_note(format!(
                "the compound spans {} bytes",
                n.span.end - n.span.start
            ));
            self.sink.report(diagnostic, &recovery);
        }
        node
    }

    fn last_child_end(&self, children: (u32, u32)) -> usize {
        if children.1 == 0 {
            return 0;
        }
        let last = self.tree.children[(children.0 + children.1 - 1) as usize];
        self.tree.nodes[last as usize].span.end as usize
    }

    pub fn limb(&mut self, open: Open, close: Option<(usize, usize)>) -> NodeId {
        let close = close.filter(|(l, r)| l != r);
        let (l, r, mark) = open;
        let children = self.take_children(mark);
        let last = close.map_or_else(|| self.last_child_end(children).max(r), |c| c.1);
        let kind = NodeKind::Limb {
            closed: close.is_some(),
        };
        self.add(kind, self.span(l, last), children)
    }

    /// A merged compound ([`Tok::Compound`]) from its `begin` at `l` to its `end`: the same
    /// calls, in the same order, as the grammar makes for its tokens one by one. The nesting
    /// goes on a heap stack, as in the parser.
    pub fn merged_compound(&mut self, l: usize) -> NodeId {
        enum Frame {
            Compound(Open, (usize, usize)),
            Limb(Open),
        }
        let text = self.sink.text;
        let mut merged = self.merged.borrow_mut();
        let mut tokens = merged.tokens_of(l);
        let mut frames: Vec<Frame> = Vec::new();
        loop {
            let (part, rest) = lexer::compound_part(text, tokens);
            tokens = rest;
            match part {
                CompoundPart::Begin(bl, br, hl, hr) => {
                    frames.push(Frame::Compound((bl, br, self.mark()), (hl, hr)))
                }
                CompoundPart::LParen(p) => frames.push(Frame::Limb((p, p + 1, self.mark()))),
                CompoundPart::Name(nl, nr) => {
                    let joint = self.joint(nl, nr);
                    self.push(joint);
                }
                CompoundPart::RParen(p) => {
                    let Some(Frame::Limb(open)) = frames.pop() else {
                        unreachable!("the lexer checked the limbs")
                    };
                    let limb = self.limb(open, Some((p, p + 1)));
                    self.push(limb);
                }
                CompoundPart::End(el, er) => {
                    let Some(Frame::Compound(open, head)) = frames.pop() else {
                        unreachable!("the lexer checked the compounds")
                    };
                    let compound = self.compound(open, Some(head), Some((el, er)));
                    if frames.is_empty() {
                        return compound;
                    }
                    self.push(compound);
                }
            }
        }
    }

    /// A merged limb of names ([`Tok::Limb`]) from its `(` at `l` to its `)` at `r - 1`: the
    /// same calls, in the same order, as the grammar makes for its tokens one by one.
    pub fn merged_limb(&mut self, l: usize, r: usize) -> NodeId {
        let open = (l, l + 1, self.mark());
        let text = self.sink.text;
        lexer::merged_limb_names(text, l + 1, r - 1, |nl, nr| {
            let joint = self.joint(nl, nr);
            self.push(joint);
        });
        self.limb(open, Some((r - 1, r)))
    }

    pub fn limb_unclosed(&mut self, open: Open, recovery: Recovery) -> NodeId {
        self.sink.recovered();
        let node = self.limb(open, None);
        if let Some((span, tok)) = self.sink.error_token(&recovery) {
            let limb_span = self.tree.nodes[node as usize].span;
            let limb_text = &self.sink.text[limb_span.range()];
            let what = self.sink.describe(span, tok);
            let help = match tok {
                Tok::LParen => format!(
                    "close the limb with `)` after `{}`; a limb cannot contain a limb directly, so to branch, make the joint a compound: `begin NAME ( ... ) end`",
                    last_word(limb_text)
                ),
                _ => format!("close the limb with `)` after `{}`", last_word(limb_text)),
            };
            let diagnostic = Diagnostic::new(
                Code::UnclosedLimb,
                format!("unclosed limb: expected `)` before {what}"),
                Label::new(limb_span, "this limb is never closed"),
            )
            .with_secondary(span, format!("expected `)` before {what}"))
            .with_help(help);
            self.sink.report(diagnostic, &recovery);
        }
        node
    }
}

fn last_word(text: &str) -> &str {
    text.split(|c: char| c.is_whitespace() || c == '(')
        .rfind(|w| !w.is_empty())
        .unwrap_or("(")
}

/// Builds a [`CoordsTree`].
pub struct CoordsBuilder<'a> {
    pub(crate) sink: ErrorSink<'a>,
    pub(crate) tree: CoordsTree,
    /// End of the `:` of the most recent label: where an entry without values ends.
    label_end: usize,
    /// The index of the current entry's keyword `axis` in the words, once seen.
    axis: Option<u32>,
}

/// The keyword that starts a joint's initial orientation in a coordinate file. Lower case
/// only, like `begin` and `end`. It is not a token of its own: the lexer is shared with
/// skeleton files, where `axis` is an ordinary name, so the builder recognises it among a
/// coordinate line's words.
pub const AXIS_KEYWORD: &str = "axis";

impl<'a> CoordsBuilder<'a> {
    pub(crate) fn new(
        text: &'a str,
        file: FileId,
        recoveries: &'a std::cell::Cell<u32>,
    ) -> CoordsBuilder<'a> {
        CoordsBuilder {
            sink: ErrorSink {
                text,
                recoveries,
                file,
                diagnostics: Vec::new(),
                at_eof: Vec::new(),
            },
            tree: CoordsTree {
                file,
                ..CoordsTree::default()
            },
            label_end: 0,
            axis: None,
        }
    }

    pub fn head(&mut self, l: usize, name_end: u32, r: usize) -> Open {
        self.label_end = r;
        self.axis = None;
        (l, name_end as usize, self.tree.words.len() as u32)
    }

    pub fn word(&mut self, kind: WordKind, l: usize, r: usize) {
        let span = self.sink.span(l, r);
        // Only the first `axis` starts the clause; a second is a word after the order.
        if kind == WordKind::Name && self.axis.is_none() && &self.sink.text[l..r] == AXIS_KEYWORD {
            self.axis = Some(self.tree.words.len() as u32);
        }
        self.tree.words.push(Word { span, kind });
    }

    pub fn entry(&mut self, head: Open, semi: Option<(usize, usize)>) -> usize {
        let (l, name_end, words_start) = head;
        let words_end = self.tree.words.len() as u32;
        let end = match semi {
            Some((_, r)) => r,
            None if words_end > words_start => {
                self.tree.words[words_end as usize - 1].span.end as usize
            }
            None => self.label_end,
        };
        self.tree.entries.push(CoordEntry {
            name: self.sink.span(l, name_end),
            span: self.sink.span(l, end),
            words: (words_start, words_end),
            axis: self.axis.take(),
            semi: semi.map(|(l, r)| self.sink.span(l, r)),
        });
        self.tree.entries.len() - 1
    }

    pub fn entry_unterminated(&mut self, head: Open, recovery: Recovery) {
        self.sink.recovered();
        let id = self.entry(head, None);
        let entry = self.tree.entries[id];
        let name = &self.sink.text[entry.name.range()];
        let (first, last) = entry.words;
        let last_token = if last > first {
            self.tree.words[last as usize - 1].span
        } else {
            entry.span
        };
        let mut diagnostic = Diagnostic::new(
            Code::MissingSemicolon,
            format!("the coordinates of `{name}` are not ended by `;`"),
            Label::new(last_token, "expected `;` after this"),
        )
        .with_help("end each coordinate line with `;`: `NAME: X Y Z;`");
        if let Some((span, tok)) = self.sink.error_token(&recovery) {
            let what = self.sink.describe(span, tok);
            diagnostic = diagnostic.with_secondary(span, format!("{what} cannot be a coordinate"));
        }
        self.sink.report(diagnostic, &recovery);
    }

    pub fn stray(&mut self, l: usize, r: usize) {
        self.tree.strays.push(self.sink.span(l, r));
    }

    pub fn top_error(&mut self, recovery: Recovery) {
        self.sink.recovered();
        self.sink
            .unexpected(&recovery, "a coordinate line `NAME: X Y Z;`");
    }
}
