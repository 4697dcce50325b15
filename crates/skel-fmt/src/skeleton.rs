//! The canonical layout of skeleton files (documented with examples in docs/formatting.md).
//!
//! - Declarations: one a line, `name: x LOW HIGH ...;`, never broken. In a run of
//!   consecutive declarations (no blank line or comment between them, none inside them) the
//!   columns are aligned: names padded, numbers right-aligned, slot by slot.
//! - The top compound always breaks: `begin body`, its items one a line one level deeper,
//!   `end` under `begin`.
//! - A nested compound or limb stays on one line when it fits in the width and holds no
//!   comment that ends a line; otherwise a compound breaks like the top one, and a limb fills
//!   its links onto lines, continuing one level deeper. A compound that breaks inside a limb
//!   keeps `begin NAME` on the limb's line, its items one level deeper, and `end` back on the
//!   limb's level, followed by the limb's remaining links: the paper's own style.
//!
//! Everything is iterative: frames on a heap stack, never recursion on the file's depth.

use crate::align::{self, Align, Pads, Row, Rows};
use crate::numbers;
use crate::options::FormatOptions;
use crate::printer::{classify, CommentIndex, Printer, RowCells, Sep, Widths, SPACE};
use skel_syntax::token::WordKind;
use skel_syntax::tree::{
    CompoundParts, Decl, LimbParts, NodeId, NodeKind, SkelTree, TopItem, Word,
};

/// Where each construct landed in the output, for range formatting; empty (and the setters
/// do nothing) when no range is asked for.
#[derive(Clone, Debug, Default)]
pub(crate) struct OutSpans {
    pub nodes: Vec<(usize, usize)>,
    pub decls: Vec<(usize, usize)>,
}

impl OutSpans {
    fn node(&mut self, i: usize, span: (usize, usize)) {
        if let Some(s) = self.nodes.get_mut(i) {
            *s = span;
        }
    }

    fn node_end(&mut self, i: usize, end: usize) {
        if let Some(s) = self.nodes.get_mut(i) {
            s.1 = end;
        }
    }

    fn decl(&mut self, i: usize, span: (usize, usize)) {
        if let Some(s) = self.decls.get_mut(i) {
            *s = span;
        }
    }
}

struct Measure {
    flat_width: Vec<usize>,
    must_break: Vec<bool>,
}

fn measure(text: &str, tree: &SkelTree, index: &CommentIndex, widths: Widths) -> Measure {
    let n = tree.nodes.len();
    let mut tok = vec![0usize; n];
    let mut flat_width = vec![0usize; n];
    let mut must_break = vec![false; n];
    // Nodes are stored children first, so one forward pass sees children before parents.
    #[allow(clippy::needless_range_loop)] // `id` indexes several parallel arrays
    for id in 0..n {
        let node = tree.nodes[id];
        let kids = tree.children(id as NodeId);
        let kids_tok: usize = kids.iter().map(|&k| tok[k as usize]).sum::<usize>() + kids.len();
        let kid_breaks = kids.iter().any(|&k| must_break[k as usize]);
        tok[id] = match node.kind {
            NodeKind::Compound { .. } => {
                let head = tree.compound(id as NodeId).and_then(|c| c.head);
                let head = head.map_or(0, |h| widths.of(&text[h.range()]) + 1);
                5 + head + kids_tok + 4
            }
            NodeKind::Limb { .. } => 2 + kids_tok.saturating_sub(1),
            _ => widths.of(&text[node.span.range()]),
        };
        let (s, e) = (node.span.start as usize, node.span.end as usize);
        let (width, forces) = match node.kind {
            // One token: no comment lies inside.
            NodeKind::Joint | NodeKind::Stray(_) => (0, false),
            _ => index.inside(s, e),
        };
        flat_width[id] = tok[id] + width;
        must_break[id] = kid_breaks || forces;
    }
    Measure {
        flat_width,
        must_break,
    }
}

/// The cells of a declaration `name: (AXIS NUM NUM)*;` with no comment inside, for alignment,
/// added to `cells`.
fn decl_row(
    text: &str,
    tree: &SkelTree,
    decl: &Decl,
    index: &CommentIndex,
    widths: Widths,
    cells: &mut Vec<(usize, Align)>,
) -> Option<Row> {
    let words = tree.decl_words(decl);
    let semi = decl.semi?;
    if !words.len().is_multiple_of(3)
        || index.width_inside(decl.name.start as usize, semi.end as usize) > 0
    {
        return None;
    }
    let from = cells.len();
    let mut as_written = true;
    let mut number = |w: &Word| {
        let raw = &text[w.span.range()];
        if numbers::is_canonical(raw) {
            return (raw.len(), Align::Right);
        }
        as_written = false;
        (numbers::canonical(raw).len(), Align::Right)
    };
    for w in words.chunks(3) {
        let (WordKind::Name, WordKind::Number, WordKind::Number) =
            (w[0].kind, w[1].kind, w[2].kind)
        else {
            cells.truncate(from);
            return None;
        };
        cells.push((widths.of(&text[w[0].span.range()]), Align::Left));
        cells.push(number(&w[1]));
        cells.push(number(&w[2]));
    }
    Some(Row {
        start: decl.name.start as usize,
        end: semi.end as usize,
        name_width: widths.of(&text[decl.name.range()]) + 1,
        cells: from..cells.len(),
        as_written,
    })
}

/// Finds the `:` after a declaration's name (only white space and comments come between).
pub(crate) fn colon_after(text: &str, mut at: usize) -> usize {
    let bytes = text.as_bytes();
    while at < bytes.len() {
        match bytes[at] {
            b':' => return at,
            b'/' if bytes.get(at + 1) == Some(&b'*') => {
                at = text[at + 2..]
                    .find("*/")
                    .map_or(bytes.len(), |i| at + 2 + i + 2);
            }
            _ => at += 1,
        }
    }
    at.min(bytes.len().saturating_sub(1))
}

/// Lays a skeleton out; with `ranges`, also says where each construct went.
pub(crate) fn format(
    text: &str,
    tree: &SkelTree,
    options: &FormatOptions,
    ranges: bool,
) -> (String, OutSpans) {
    let comments = classify(text, &tree.comments);
    let widths = Widths::of_file(text);
    let index = CommentIndex::new(text, widths, &comments);
    let m = measure(text, tree, &index, widths);
    let mut p = Printer::new(text, options, comments);
    let mut spans = OutSpans::default();
    if ranges {
        spans.nodes = vec![(0, 0); tree.nodes.len()];
        spans.decls = vec![(0, 0); tree.decls.len()];
    }

    // The declarations that are rows (no comment inside: written at once), and the alignment
    // of their runs.
    let rows = decl_rows(text, tree, &index, widths);
    let pads = if options.align {
        align::pads(text, &rows, &index)
    } else {
        Pads::default()
    };

    let eof = text.len();
    for (i, item) in tree.top.iter().enumerate() {
        let start = match *item {
            TopItem::Decl(d) => tree.decls[d as usize].name.start,
            TopItem::Node(n) => tree.nodes[n as usize].span.start,
        } as usize;
        p.comments_before(start, 0, true, Some(eof));
        if start < p.verbatim_until {
            let end = match *item {
                TopItem::Decl(d) => tree.decls[d as usize].span.end,
                TopItem::Node(n) => tree.nodes[n as usize].span.end,
            } as usize;
            let from = p.verbatim_until;
            p.copy_verbatim(from, end);
            continue;
        }
        let sep = Sep::Line {
            level: 0,
            blank: true,
        };
        match *item {
            TopItem::Decl(d) => {
                let span = match &rows.rows[i] {
                    Some(r) => row(&mut p, tree, d, sep, r, &rows, pads.get(i)),
                    None => decl(&mut p, tree, d, sep, pads.get(i)),
                };
                spans.decl(d as usize, span);
            }
            TopItem::Node(n) => node(&mut p, tree, &m, n, sep, 0, true, &mut spans),
        }
    }
    (p.finish(), spans)
}

/// The rows of the top-level items: `Some` for a declaration that [`decl_row`] takes.
fn decl_rows(text: &str, tree: &SkelTree, index: &CommentIndex, widths: Widths) -> Rows {
    let mut rows = Rows {
        rows: Vec::with_capacity(tree.top.len()),
        cells: Vec::with_capacity(tree.words.len()),
    };
    for item in &tree.top {
        let row = match *item {
            TopItem::Decl(d) => {
                let decl = &tree.decls[d as usize];
                decl_row(text, tree, decl, index, widths, &mut rows.cells)
            }
            TopItem::Node(_) => None,
        };
        rows.rows.push(row);
    }
    rows
}

/// [`decl`] for a declaration that is a row ([`decl_row`]: no comment inside, a `;`), whose
/// tokens after the name are written at once, with no comment to look for between them.
fn row(
    p: &mut Printer<'_>,
    tree: &SkelTree,
    d: u32,
    sep: Sep,
    row: &Row,
    rows: &Rows,
    pads: Option<&[usize]>,
) -> (usize, usize) {
    let decl = tree.decls[d as usize];
    let name = decl.name.range();
    let start = p.source_token(name.start, name.end, sep, 0);
    let cells = RowCells {
        words: tree.decl_words(&decl),
        widths: &rows.cells[row.cells.clone()],
        pads,
        as_written: row.as_written,
    };
    let end = decl.semi.map_or(decl.span.end, |semi| semi.end);
    p.row_after_name(&cells, end as usize);
    (start, p.out.len())
}

fn decl(
    p: &mut Printer<'_>,
    tree: &SkelTree,
    d: u32,
    sep: Sep,
    pads: Option<&[usize]>,
) -> (usize, usize) {
    let decl = tree.decls[d as usize];
    let name = decl.name.range();
    let start = p.source_token(name.start, name.end, sep, 0);
    let colon = colon_after(p.source(), name.end);
    p.token(colon, colon + 1, ":", Sep::Glue, 1);
    for (k, word) in tree.decl_words(&decl).iter().enumerate() {
        let raw = p.src(word.span.start as usize, word.span.end as usize);
        let text = match word.kind {
            WordKind::Number => numbers::canonical_cow(raw),
            _ => raw.into(),
        };
        let pad = pads.and_then(|p| p.get(k)).copied().unwrap_or(0);
        p.token(
            word.span.start as usize,
            word.span.end as usize,
            &text,
            Sep::Space { pad },
            1,
        );
    }
    let end = match decl.semi {
        Some(semi) => p.token(semi.start as usize, semi.end as usize, ";", Sep::Glue, 1) + 1,
        None => p.out.len(),
    };
    (start, end)
}

enum Frame {
    Compound {
        node: NodeId,
        level: usize,
        broken: bool,
        next: usize,
    },
    Limb {
        node: NodeId,
        base: usize,
        broken: bool,
        next: usize,
    },
}

/// Emits a description node and everything inside it.
#[allow(clippy::too_many_arguments)]
fn node(
    p: &mut Printer<'_>,
    tree: &SkelTree,
    m: &Measure,
    root: NodeId,
    sep: Sep,
    level: usize,
    top: bool,
    spans: &mut OutSpans,
) {
    let mut stack: Vec<Frame> = Vec::new();
    open(p, tree, m, root, sep, level, top, false, &mut stack, spans);
    while let Some(frame) = stack.last_mut() {
        match frame {
            Frame::Compound {
                node,
                level,
                broken,
                next,
            } => {
                let (node, level, broken) = (*node, *level, *broken);
                let kids = tree.children(node);
                if *next < kids.len() {
                    let child = kids[*next];
                    *next += 1;
                    let first = *next == 1;
                    let region_end = tree.nodes[kids[kids.len() - 1] as usize].span.end as usize;
                    let child_span = tree.nodes[child as usize].span;
                    if broken {
                        p.comments_before(
                            child_span.start as usize,
                            level + 1,
                            !first,
                            Some(region_end),
                        );
                        if (child_span.start as usize) < p.verbatim_until {
                            let from = p.verbatim_until;
                            p.copy_verbatim(from, child_span.end as usize);
                            continue;
                        }
                    }
                    let sep = if broken {
                        Sep::Line {
                            level: level + 1,
                            blank: !first,
                        }
                    } else {
                        SPACE
                    };
                    open(
                        p,
                        tree,
                        m,
                        child,
                        sep,
                        level + 1,
                        false,
                        false,
                        &mut stack,
                        spans,
                    );
                } else {
                    let Some(CompoundParts { end, .. }) = tree.compound(node) else {
                        unreachable!()
                    };
                    let sep = if broken {
                        Sep::Line {
                            level,
                            blank: false,
                        }
                    } else {
                        SPACE
                    };
                    if let Some(end) = end {
                        let at =
                            p.token(end.start as usize, end.end as usize, "end", sep, level + 1);
                        spans.node_end(node as usize, at + 3);
                    }
                    stack.pop();
                }
            }
            Frame::Limb {
                node,
                base,
                broken,
                next,
            } => {
                let (node, base, broken) = (*node, *base, *broken);
                let kids = tree.children(node);
                if *next < kids.len() {
                    let child = kids[*next];
                    *next += 1;
                    let first = *next == 1;
                    let sep = if first { Sep::Glue } else { SPACE };
                    if !broken {
                        open(
                            p,
                            tree,
                            m,
                            child,
                            sep,
                            base + 1,
                            false,
                            false,
                            &mut stack,
                            spans,
                        );
                        continue;
                    }
                    // Fill: the next link on this line if it fits, else on a continuation line.
                    let fits_flat = !m.must_break[child as usize];
                    let flat = m.flat_width[child as usize];
                    let first_line = match tree.compound(child) {
                        Some(CompoundParts { head, .. })
                            if !(fits_flat && p.indent_cols(base + 1) + flat <= p.width()) =>
                        {
                            6 + head.map_or(0, |h| h.range().len())
                        }
                        _ => flat,
                    };
                    let gap = usize::from(!first);
                    let sep = if first || p.col + gap + first_line <= p.width() {
                        sep
                    } else {
                        Sep::Line {
                            level: base + 1,
                            blank: false,
                        }
                    };
                    open(
                        p,
                        tree,
                        m,
                        child,
                        sep,
                        base + 1,
                        false,
                        true,
                        &mut stack,
                        spans,
                    );
                } else {
                    let Some(LimbParts { close, .. }) = tree.limb(node) else {
                        unreachable!()
                    };
                    if let Some(close) = close {
                        let at = p.token(
                            close.start as usize,
                            close.end as usize,
                            ")",
                            Sep::Glue,
                            base + 1,
                        );
                        spans.node_end(node as usize, at + 1);
                    }
                    stack.pop();
                }
            }
        }
    }
}

/// Writes a node's opening tokens (all of a joint) and pushes a frame for its contents.
#[allow(clippy::too_many_arguments)]
fn open(
    p: &mut Printer<'_>,
    tree: &SkelTree,
    m: &Measure,
    id: NodeId,
    sep: Sep,
    level: usize,
    top: bool,
    in_limb: bool,
    stack: &mut Vec<Frame>,
    spans: &mut OutSpans,
) {
    let node = tree.nodes[id as usize];
    let i = id as usize;
    // Where this node would start: decides whether it fits flat.
    let start_col = match sep {
        Sep::Line { level, .. } => p.indent_cols(level),
        Sep::Space { .. } => p.col + 1,
        Sep::Glue => p.col,
    };
    let parent_broken = stack.last().is_none_or(|f| match f {
        Frame::Compound { broken, .. } | Frame::Limb { broken, .. } => *broken,
    });
    let broken =
        top || (parent_broken && (m.must_break[i] || start_col + m.flat_width[i] > p.width()));
    // A limb's links, and the lines comments break it into, are all one level deeper than
    // the limb (not one deeper than the line they follow, which would make a staircase).
    let comment_level = match sep {
        Sep::Line { level, .. } => level,
        _ if in_limb => level,
        _ => p.line_level + 1,
    };
    match node.kind {
        NodeKind::Compound { .. } => {
            let Some(CompoundParts { begin, head, .. }) = tree.compound(id) else {
                unreachable!()
            };
            let at = p.token(
                begin.start as usize,
                begin.end as usize,
                "begin",
                sep,
                comment_level,
            );
            spans.node(i, (at, at + 5));
            if let Some(head) = head {
                p.source_token(head.start as usize, head.end as usize, SPACE, level + 1);
            }
            // Inside a limb a broken compound's items hang from the line it starts on.
            let level = if in_limb { p.line_level } else { level };
            stack.push(Frame::Compound {
                node: id,
                level,
                broken,
                next: 0,
            });
        }
        NodeKind::Limb { .. } => {
            let Some(LimbParts { open, .. }) = tree.limb(id) else {
                unreachable!()
            };
            let at = p.token(
                open.start as usize,
                open.end as usize,
                "(",
                sep,
                comment_level,
            );
            spans.node(i, (at, at + 1));
            let base = p.line_level;
            stack.push(Frame::Limb {
                node: id,
                base,
                broken,
                next: 0,
            });
        }
        kind => {
            let (start, end) = (node.span.start as usize, node.span.end as usize);
            let at = match kind {
                NodeKind::Joint => p.source_token(start, end, sep, comment_level),
                _ => p.token_as_written((start, end), p.src(start, end), sep, comment_level),
            };
            spans.node(i, (at, p.out.len()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use skel_diagnostics::FileId;

    /// A row written at once ([`row`]) is the same bytes, and leaves the same column, as the
    /// same declaration written token by token ([`decl`]): with short and long cells (more
    /// than the 16 bytes copied at once), pads wider than the spaces copied at once, rows
    /// longer than the row's buffer, respelt numbers, and a last row that ends the file.
    #[test]
    fn a_row_is_written_as_token_by_token() {
        let long_axis = "an_axis_with_a_name_longer_than_sixteen_bytes";
        let long_number = "-1234567890123456789012345678901234567890.5";
        let many = "x 1 2 y 3 4 z 5 6 ".repeat(12);
        let text = format!(
            "a: x 1 2;\nlong_joint_name_here: {long_axis} 0 {long_number} y +5 .5;\n\
             b: {many};\nc: x 05 -0; d: y 1 2 z 3 4;\n\nshort: x 1 2;\ne: z 7 8;"
        );
        let parsed = skel_syntax::parse_skeleton(&text, FileId(0));
        assert!(parsed.diagnostics.is_empty(), "{:?}", parsed.diagnostics);
        let tree = &parsed.tree;
        let options = FormatOptions::default();
        let comments = classify(&text, &tree.comments);
        let widths = Widths::of_file(&text);
        let index = CommentIndex::new(&text, widths, &comments);
        let rows = decl_rows(&text, tree, &index, widths);
        let pads = align::pads(&text, &rows, &index);
        let sep = Sep::Line {
            level: 0,
            blank: true,
        };
        let mut tested = 0;
        for (i, item) in tree.top.iter().enumerate() {
            let (TopItem::Decl(d), Some(r)) = (*item, &rows.rows[i]) else {
                continue;
            };
            // After some output, so that the row's line break and column are exercised too.
            let printer = || {
                let mut p = Printer::new(&text, &options, comments.clone());
                p.out.extend_from_slice(b"x");
                p.col = 1;
                p
            };
            let (mut fast, mut slow) = (printer(), printer());
            let fast_span = row(&mut fast, tree, d, sep, r, &rows, pads.get(i));
            let slow_span = decl(&mut slow, tree, d, sep, pads.get(i));
            assert_eq!(
                String::from_utf8_lossy(&fast.out),
                String::from_utf8_lossy(&slow.out)
            );
            assert_eq!((fast.col, fast_span), (slow.col, slow_span));
            tested += 1;
        }
        assert_eq!(tested, 7);
        // The pads wider than one copy of spaces, and the row longer than the buffer.
        assert!(pads.get(0).is_some_and(|p| p.iter().any(|&w| w > 32)));
        assert!(tree.decls[2].span.range().len() > 200);
    }
}
