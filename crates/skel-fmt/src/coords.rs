//! The canonical layout of coordinate files: one `name: X Y Z;` a line, with the columns of
//! consecutive lines aligned (names padded, numbers right-aligned). A well-formed `axis`
//! clause (`axis AX AY AZ ORDER`) is aligned too: its angles in columns of their own after
//! the position's, the keyword and the order left-aligned; the order is kept as written.

use crate::align::{self, Align, Row, Rows};
use crate::numbers;
use crate::options::FormatOptions;
use crate::printer::{classify, CommentIndex, Printer, Sep, Widths};
use crate::skeleton::colon_after;
use skel_syntax::token::WordKind;
use skel_syntax::tree::CoordsTree;

pub(crate) fn format(
    text: &str,
    tree: &CoordsTree,
    options: &FormatOptions,
) -> (String, Vec<(usize, usize)>) {
    let comments = classify(text, &tree.comments);
    let index = CommentIndex::new(text, Widths::of_file(text), &comments);
    let mut rows = Rows::default();
    for e in &tree.entries {
        let row = (|| {
            let semi = e.semi?;
            let words = tree.entry_words(e);
            let alignable = match tree.orientation_words(e) {
                None => words.iter().all(|w| w.kind == WordKind::Number),
                // Only the shape a correct file has: three numbers, `axis`, three, a name.
                Some(_) => {
                    words.len() == 8
                        && words.iter().enumerate().all(|(k, w)| match k {
                            3 | 7 => w.kind == WordKind::Name,
                            _ => w.kind == WordKind::Number,
                        })
                        && e.axis == Some(e.words.0 + 3)
                }
            };
            if !options.align
                || !alignable
                || index.width_inside(e.name.start as usize, semi.end as usize) > 0
            {
                return None;
            }
            let from = rows.cells.len();
            let mut as_written = true;
            rows.cells.extend(words.iter().map(|w| {
                let t = &text[w.span.range()];
                match w.kind {
                    WordKind::Number => {
                        let written = numbers::canonical_cow(t);
                        as_written &= matches!(written, std::borrow::Cow::Borrowed(_));
                        (written.len(), Align::Right)
                    }
                    _ => (t.chars().count(), Align::Left),
                }
            }));
            Some(Row {
                start: e.name.start as usize,
                end: semi.end as usize,
                name_width: text[e.name.range()].chars().count() + 1,
                cells: from..rows.cells.len(),
                as_written,
            })
        })();
        rows.rows.push(row);
    }
    let pads = align::pads(text, &rows, &index);
    let mut p = Printer::new(text, options, comments);
    let mut spans = vec![(0, 0); tree.entries.len()];
    let eof = text.len();
    for (i, entry) in tree.entries.iter().enumerate() {
        let start = entry.name.start as usize;
        p.comments_before(start, 0, true, Some(eof));
        if start < p.verbatim_until {
            let from = p.verbatim_until;
            p.copy_verbatim(from, entry.span.end as usize);
            continue;
        }
        let name = entry.name.range();
        let at = p.token(
            name.start,
            name.end,
            &text[name.clone()],
            Sep::Line {
                level: 0,
                blank: true,
            },
            0,
        );
        let colon = colon_after(text, name.end);
        p.token(colon, colon + 1, ":", Sep::Glue, 1);
        for (k, w) in tree.entry_words(entry).iter().enumerate() {
            let raw = &text[w.span.range()];
            let value = match w.kind {
                WordKind::Number => numbers::canonical_cow(raw),
                _ => raw.into(),
            };
            let pad = pads.get(i).and_then(|p| p.get(k)).copied().unwrap_or(0);
            p.token(
                w.span.start as usize,
                w.span.end as usize,
                &value,
                Sep::Space { pad },
                1,
            );
        }
        let end = match entry.semi {
            Some(semi) => p.token(semi.start as usize, semi.end as usize, ";", Sep::Glue, 1) + 1,
            None => p.out.len(),
        };
        spans[i] = (at, end);
    }
    (p.finish(), spans)
}
