//! Column alignment of consecutive one-line entries (declarations, coordinate lines), as
//! gofmt aligns: a run is a sequence of entries with no blank line and no comment on a line
//! of its own between them, and no comment inside any of them (a comment after the `;` is
//! fine). The formatter puts each entry on its own line and keeps blank lines and own-line
//! comments, so runs are the same when a formatted file is formatted again. Names are padded
//! so the first cell starts in one column, left-aligned cells (axis letters) are padded after,
//! and numbers are right-aligned.

use crate::printer::CommentIndex;
use std::ops::Range;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Align {
    Left,
    Right,
}

/// One alignable entry: `name: cells ;`.
pub(crate) struct Row {
    /// Where the entry starts (its name) and ends (after `;`) in the source.
    pub start: usize,
    pub end: usize,
    /// The name and its `:`, in characters.
    pub name_width: usize,
    /// Its cells in [`Rows::cells`].
    pub cells: Range<usize>,
    /// Whether every cell is written as the source spells it (no number is respelt).
    pub as_written: bool,
}

/// The entries of a file (`None` for items that are not alignable entries), with their cells
/// in one buffer: each cell's width (as it will be written) and alignment.
#[derive(Default)]
pub(crate) struct Rows {
    pub rows: Vec<Option<Row>>,
    pub cells: Vec<(usize, Align)>,
}

/// For each entry, the extra spaces to write before each of its cells, if it is aligned.
#[derive(Default)]
pub(crate) struct Pads {
    at: Vec<Option<Range<usize>>>,
    pads: Vec<usize>,
}

impl Pads {
    pub fn get(&self, entry: usize) -> Option<&[usize]> {
        let at = self.at.get(entry)?.clone()?;
        Some(&self.pads[at])
    }
}

/// The pads of every entry.
pub(crate) fn pads(text: &str, rows: &Rows, index: &CommentIndex) -> Pads {
    let mut out = Pads {
        at: vec![None; rows.rows.len()],
        pads: Vec::with_capacity(rows.cells.len()),
    };
    let mut widths = Vec::new();
    let mut run: Vec<usize> = Vec::new();
    let mut prev_end: Option<usize> = None;
    for (i, row) in rows.rows.iter().enumerate() {
        let Some(row) = row else {
            flush(rows, &run, &mut out, &mut widths);
            run.clear();
            prev_end = None;
            continue;
        };
        let joined = prev_end.is_some_and(|e| {
            e <= row.start
                && !index.own_line_inside(e, row.start)
                && !blank_line_in_gap(&text[e..row.start])
        });
        if !joined {
            flush(rows, &run, &mut out, &mut widths);
            run.clear();
        }
        run.push(i);
        prev_end = Some(row.end);
    }
    flush(rows, &run, &mut out, &mut widths);
    out
}

/// Whether the gap between two entries (white space and comments that are not on lines of
/// their own) holds a blank line. Line breaks inside a comment do not count: a comment
/// spanning lines after an entry (`a: x 0 1; /*` ⏎ `...*/ b: x 0 1;`) is followed by a line
/// break of its own once formatted, and counting the comment's too would split the run on
/// the second pass that the first pass aligned (issue 13 item 15). With no comment on a
/// line of its own in the gap, two line breaks outside comments are a blank line.
fn blank_line_in_gap(gap: &str) -> bool {
    // Byte by byte: most gaps are a line break, or a comment and one.
    let bytes = gap.as_bytes();
    let (mut breaks, mut at) = (0, 0);
    while at < bytes.len() {
        match bytes[at] {
            b'\n' => breaks += 1,
            // Comments do not nest: the first `*/` ends one (an unclosed one is not formatted).
            b'/' if bytes.get(at + 1) == Some(&b'*') => {
                at = gap[at + 2..]
                    .find("*/")
                    .map_or(bytes.len(), |i| at + 2 + i + 2);
                continue;
            }
            _ => {}
        }
        at += 1;
    }
    breaks >= 2
}

fn flush(rows: &Rows, run: &[usize], out: &mut Pads, widths: &mut Vec<usize>) {
    if run.len() < 2 {
        return;
    }
    let rows_in = || {
        run.iter()
            .filter_map(|&i| Some((i, rows.rows[i].as_ref()?)))
    };
    let cells = |r: &Row| &rows.cells[r.cells.clone()];
    let mut name = 0;
    widths.clear();
    for (_, r) in rows_in() {
        name = name.max(r.name_width);
        let row_cells = cells(r);
        if widths.len() < row_cells.len() {
            widths.resize(row_cells.len(), 0);
        }
        for (max, &(w, _)) in widths.iter_mut().zip(row_cells) {
            *max = (*max).max(w);
        }
    }
    for (i, row) in rows_in() {
        let from = out.pads.len();
        // What the cell before leaves to pad: the name's padding, or a left-aligned cell's.
        let mut left_over = name - row.name_width;
        let pads = cells(row)
            .iter()
            .zip(widths.iter())
            .map(|(&(w, align), &widest)| {
                let (before, after) = match align {
                    Align::Right => (widest - w, 0),
                    Align::Left => (0, widest - w),
                };
                let pad = left_over + before;
                left_over = after;
                pad
            });
        // One extend (the zip knows its length): a push per cell checked the room each time.
        out.pads.extend(pads);
        out.at[i] = Some(from..out.pads.len());
    }
}
