//! What the formatter must keep, shared by the corpus and property tests: a file's meaning
//! (its checked model), its comments and its line endings.

#![allow(dead_code)] // each test binary uses its own subset

use skel_diagnostics::FileId;
use skel_fmt::FileKind;

/// What a skeleton means, compared before and after formatting.
#[derive(Debug, PartialEq)]
pub struct Meaning {
    /// In pre-order: name, parent, declared, axes as (letter, written bounds).
    pub joints: Vec<(String, Option<String>, bool, Axes)>,
    pub unplaced: Vec<(String, Axes)>,
    /// Initial positions; `None` for a coordinate not given (NaN). Negative zero is zero,
    /// as the formatter writes it.
    pub positions: Vec<[Option<f64>; 3]>,
    /// Initial orientations (`axis` clauses), empty when there are none.
    pub orientations: Vec<[f64; 4]>,
    pub codes: Vec<&'static str>,
}

/// Axes as (letter, the bounds as written).
pub type Axes = Vec<(char, f64, f64)>;

pub fn axes(set: &skel_model::AxisSet) -> Axes {
    set.iter()
        .map(|a| (a.axis.letter(), a.written.0, a.written.1))
        .collect()
}

pub fn meaning(checked: &skel_model::Checked) -> Meaning {
    let f = &checked.figure;
    Meaning {
        joints: (0..f.len() as u32)
            .map(|j| {
                (
                    f.name(j).to_string(),
                    f.parent(j).map(|p| f.name(p).to_string()),
                    f.declared_at[j as usize].is_some(),
                    axes(&f.axes[j as usize]),
                )
            })
            .collect(),
        unplaced: f
            .unplaced
            .iter()
            .map(|u| (u.name.clone(), axes(&u.axes)))
            .collect(),
        positions: f
            .positions
            .iter()
            .map(|p| p.map(|v| (!v.is_nan()).then_some(v + 0.0)))
            .collect(),
        orientations: f.orientations.clone(),
        codes: checked
            .diagnostics
            .iter()
            .map(|d| d.code.as_str())
            .collect(),
    }
}

pub fn skeleton_meaning(text: &str) -> Meaning {
    meaning(&skel_model::check_skeleton(text, FileId(0)))
}

/// A coordinate file's meaning: the positions it gives its skeleton's joints.
pub fn coords_meaning(skeleton: &str, coords: &str) -> Meaning {
    let mut checked = skel_model::check_skeleton(skeleton, FileId(0));
    skel_model::apply_coords_text(&mut checked, coords, FileId(1));
    meaning(&checked)
}

/// Every comment's text, in order.
pub fn comments(text: &str, kind: FileKind) -> Vec<String> {
    let spans = match kind {
        FileKind::Skeleton => skel_syntax::parse_skeleton(text, FileId(0)).tree.comments,
        FileKind::Coords => skel_syntax::parse_coords(text, FileId(0)).tree.comments,
    };
    spans
        .iter()
        .map(|c| text[c.span.range()].to_string())
        .collect()
}

/// The line break `text` is written with: that of its first line break, `"\n"` if it has
/// none (written here again, apart from the formatter's `LineEnding`).
pub fn line_break_of(text: &str) -> &'static str {
    let first = text.bytes().position(|b| b == b'\n');
    match first {
        Some(at) if text[..at].ends_with('\r') => "\r\n",
        _ => "\n",
    }
}

/// Every comment's text, in order, with each of its line breaks (a `\n` and the carriage
/// returns right before it) in the file's style: what the output's comments must be. For a
/// file written in one style this is [`comments`] itself.
pub fn comments_in_style(text: &str, kind: FileKind) -> Vec<String> {
    let eol = line_break_of(text);
    comments(text, kind)
        .into_iter()
        .map(|c| {
            let mut lines: Vec<&str> = c.split('\n').collect();
            let last = lines.len() - 1;
            for line in &mut lines[..last] {
                *line = line.trim_end_matches('\r');
            }
            lines.join(eol)
        })
        .collect()
}

/// Whether every line break of `out` is `eol` (a carriage return elsewhere is text).
pub fn all_line_breaks_are(out: &str, eol: &str) -> bool {
    let lf_only = out.matches('\n').count();
    let crlf = out.matches("\r\n").count();
    match eol {
        "\r\n" => lf_only == crlf,
        _ => crlf == 0,
    }
}
