//! Syntax trees, stored flat.
//!
//! Nodes live in one `Vec` and refer to their children by index into a shared pool, so a tree
//! of any depth is built, walked and dropped without recursion (a 100 000-level nesting must
//! not overflow the stack anywhere), and a million-joint file costs a handful of allocations.

use crate::token::{BadKind, Comment, WordKind};
use skel_diagnostics::{FileId, Span};

/// Index of a [`Node`] in [`SkelTree::nodes`].
pub type NodeId = u32;

/// The length of `begin`, where a compound's span starts.
const BEGIN_LEN: u32 = "begin".len() as u32;
/// The length of `end`, where a closed compound's span ends.
const END_LEN: u32 = "end".len() as u32;

/// A `.skel` file as parsed: declarations, the description's nodes, comments.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SkelTree {
    pub file: FileId,
    /// Every declaration, wherever it stood, in source order.
    pub decls: Vec<Decl>,
    /// The words of all declarations; a [`Decl`] owns a contiguous run.
    pub words: Vec<Word>,
    /// Every node of the description part, children before parents.
    pub nodes: Vec<Node>,
    /// Child lists, each a contiguous run owned by one node.
    pub children: Vec<NodeId>,
    /// The file's top-level items in source order.
    pub top: Vec<TopItem>,
    /// Every comment, in source order.
    pub comments: Vec<Comment>,
    /// The head names of compounds, each a [`NodeKind::Compound`]'s `head`, in the order
    /// the compounds close.
    pub heads: Vec<Span>,
}

impl SkelTree {
    /// The children of a compound or limb, in source order.
    pub fn children(&self, node: NodeId) -> &[NodeId] {
        let (start, len) = self.nodes[node as usize].children;
        &self.children[start as usize..(start + len) as usize]
    }

    pub fn node(&self, node: NodeId) -> &Node {
        &self.nodes[node as usize]
    }

    /// The parts of a compound node; `None` for any other node.
    ///
    /// `begin` and `end` are fixed words where the compound's span starts and (when it is
    /// closed) ends, so only the head is stored.
    pub fn compound(&self, node: NodeId) -> Option<CompoundParts> {
        let n = &self.nodes[node as usize];
        let NodeKind::Compound { head, closed } = n.kind else {
            return None;
        };
        Some(CompoundParts {
            begin: Span {
                end: n.span.start + BEGIN_LEN,
                ..n.span
            },
            head: self.heads.get(head as usize).copied(),
            end: closed.then_some(Span {
                start: n.span.end - END_LEN,
                ..n.span
            }),
        })
    }

    /// The parentheses of a limb node; `None` for any other node.
    ///
    /// A limb's span starts at its `(` and, when it is closed, ends at its `)`.
    pub fn limb(&self, node: NodeId) -> Option<LimbParts> {
        let n = &self.nodes[node as usize];
        let NodeKind::Limb { closed } = n.kind else {
            return None;
        };
        Some(LimbParts {
            open: Span {
                end: n.span.start + 1,
                ..n.span
            },
            close: closed.then_some(Span {
                start: n.span.end - 1,
                ..n.span
            }),
        })
    }

    /// The words of a declaration.
    pub fn decl_words(&self, decl: &Decl) -> &[Word] {
        &self.words[decl.words.0 as usize..decl.words.1 as usize]
    }
}

/// An item at the top level of a `.skel` file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TopItem {
    /// Index into [`SkelTree::decls`].
    Decl(u32),
    /// A compound (the description), or something that does not belong at the top level.
    Node(NodeId),
}

/// `NAME : WORD* ;` — the words are validated by the checker, not the grammar, so that a
/// missing bound or a misspelt axis gets its own precise diagnostic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Decl {
    pub name: Span,
    /// From the name to the `;` (or the last word when `;` is missing).
    pub span: Span,
    /// `start..end` in [`SkelTree::words`].
    pub words: (u32, u32),
    pub semi: Option<Span>,
}

/// One word of a declaration or coordinate line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Word {
    pub span: Span,
    pub kind: WordKind,
}

/// A node of the description part.
///
/// 28 bytes (a big figure has more than a node per joint, so their size is much of a parse's
/// memory): what a compound or a limb adds to its span is derived from it or kept beside the
/// nodes, and read through [`SkelTree::compound`] and [`SkelTree::limb`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Node {
    pub kind: NodeKind,
    /// The whole construct, e.g. `begin` to `end`.
    pub span: Span,
    /// `(start, len)` in [`SkelTree::children`]; empty for joints and strays.
    pub children: (u32, u32),
}

/// [`NodeKind::Compound`]'s `head` when the name after `begin` is missing.
pub const NO_HEAD: u32 = u32::MAX;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeKind {
    /// A joint name.
    Joint,
    /// `begin HEAD ... end`, whose parts [`SkelTree::compound`] gives. `head` is the index of
    /// the head's span in [`SkelTree::heads`], [`NO_HEAD`] when the name after `begin` is
    /// missing; `closed` is `false` when the compound is never closed.
    Compound { head: u32, closed: bool },
    /// `( ... )`, whose parentheses [`SkelTree::limb`] gives. `closed` is `false` when the
    /// limb is never closed.
    Limb { closed: bool },
    /// A declaration where only description items belong (index into [`SkelTree::decls`]).
    Decl(u32),
    /// A token that belongs nowhere here; the checker reports it.
    Stray(StrayKind),
}

/// The parts of a compound, `begin HEAD ... end` (see [`SkelTree::compound`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CompoundParts {
    pub begin: Span,
    /// `None` when the name after `begin` is missing.
    pub head: Option<Span>,
    /// `None` when the compound is never closed.
    pub end: Option<Span>,
}

/// The parentheses of a limb, `( ... )` (see [`SkelTree::limb`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LimbParts {
    pub open: Span,
    /// `None` when the limb is never closed.
    pub close: Option<Span>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StrayKind {
    Number,
    Colon,
    Semi,
    RParen,
    End,
    Bad(BadKind),
}

/// A `.coords` file as parsed.
#[derive(Clone, Debug, Default)]
pub struct CoordsTree {
    pub file: FileId,
    pub entries: Vec<CoordEntry>,
    /// The values of all entries; an entry owns a contiguous run.
    pub words: Vec<Word>,
    /// Tokens outside any entry.
    pub strays: Vec<Span>,
    pub comments: Vec<Comment>,
}

impl CoordsTree {
    /// Every word of an entry after its `:`: the position's, and the `axis` clause's
    /// (keyword included) when there is one.
    pub fn entry_words(&self, entry: &CoordEntry) -> &[Word] {
        &self.words[entry.words.0 as usize..entry.words.1 as usize]
    }

    /// The words of an entry's position: those before `axis`, or all of them.
    pub fn position_words(&self, entry: &CoordEntry) -> &[Word] {
        let end = entry.axis.unwrap_or(entry.words.1);
        &self.words[entry.words.0 as usize..end as usize]
    }

    /// An entry's `axis` clause: the keyword and the words after it (`AX AY AZ ORDER` when
    /// well-formed), or `None` for an entry without one.
    pub fn orientation_words(&self, entry: &CoordEntry) -> Option<(&Word, &[Word])> {
        let at = entry.axis? as usize;
        Some((&self.words[at], &self.words[at + 1..entry.words.1 as usize]))
    }
}

/// `NAME : X Y Z [axis AX AY AZ ORDER] ;`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CoordEntry {
    pub name: Span,
    pub span: Span,
    /// `start..end` in [`CoordsTree::words`]: every word after the `:`.
    pub words: (u32, u32),
    /// The index in [`CoordsTree::words`] of the first word `axis` of the entry, which starts
    /// the optional initial orientation of the joint's local axes; `None` without one.
    pub axis: Option<u32>,
    pub semi: Option<Span>,
}
