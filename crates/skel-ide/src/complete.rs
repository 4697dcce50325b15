//! Completion: joint names (declared joints not yet placed first), axis letters, keywords.

use crate::{Analysis, Side};
use skel_model::Axis;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompletionKind {
    Joint,
    Axis,
    Keyword,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Completion {
    pub label: String,
    pub kind: CompletionKind,
    pub detail: String,
    /// Sorts the list: better candidates first.
    pub sort: String,
    pub insert: String,
}

pub(crate) fn item(label: &str, kind: CompletionKind, detail: &str, rank: u8) -> Completion {
    Completion {
        label: label.to_string(),
        kind,
        detail: detail.to_string(),
        sort: format!("{rank}{label}"),
        insert: label.to_string(),
    }
}

/// Candidates at an offset, by context.
pub fn completions(analysis: &Analysis, side: Side, offset: usize) -> Vec<Completion> {
    let figure = &analysis.checked.figure;
    let mut out = Vec::new();
    if side == Side::Coords {
        // Inside a line: after the position, the `axis` clause; after its angles, an order.
        if let Some(tree) = &analysis.coords_tree {
            let entry = tree
                .entries
                .iter()
                .find(|e| e.name.end as usize <= offset && offset <= e.span.end as usize);
            if let Some(e) = entry {
                if e.semi.is_some_and(|semi| offset > semi.start as usize) {
                    return out;
                }
                let before = |w: &&skel_syntax::tree::Word| (w.span.end as usize) < offset;
                match tree.orientation_words(e) {
                    None if tree.position_words(e).iter().filter(before).count() == 3 => {
                        let mut c = item(
                            skel_syntax::builder::AXIS_KEYWORD,
                            CompletionKind::Keyword,
                            "initial orientation of the local axes: axis AX AY AZ ORDER (degrees about global x, y, z)",
                            0,
                        );
                        c.insert = format!("{} ", skel_syntax::builder::AXIS_KEYWORD);
                        out.push(c);
                    }
                    Some((keyword, words))
                        if (keyword.span.end as usize) < offset
                            && words.iter().filter(before).count() == 3 =>
                    {
                        for (rank, order) in ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]
                            .into_iter()
                            .enumerate()
                        {
                            let first = order[..1].to_ascii_lowercase();
                            out.push(item(
                                order,
                                CompletionKind::Axis,
                                &format!("rotation order: about global {first} first"),
                                rank as u8,
                            ));
                        }
                    }
                    _ => {}
                }
                return out;
            }
        }
        // Joints that have no coordinates yet, as whole lines to fill in.
        for j in 0..figure.len() as u32 {
            if figure.coords_at[j as usize].is_none() {
                let name = figure.name(j);
                let mut c = item(name, CompletionKind::Joint, "no coordinates yet", 0);
                c.insert = format!("{name}: ");
                out.push(c);
            }
        }
        return out;
    }
    let tree = &analysis.skel_tree;
    let text = analysis.text(Side::Skeleton);
    // Inside a declaration, after its name: axis letters not used yet, where an axis may go.
    if let Some(d) = tree.decls.iter().find(|d| {
        d.name.end as usize <= offset && d.semi.is_none_or(|s| offset <= s.start as usize)
    }) {
        let words: Vec<_> = tree
            .decl_words(d)
            .iter()
            .filter(|w| (w.span.end as usize) < offset)
            .collect();
        if words.len().is_multiple_of(3) {
            let used: Vec<&str> = words
                .iter()
                .step_by(3)
                .map(|w| &text[w.span.range()])
                .collect();
            for axis in [Axis::X, Axis::Y, Axis::Z] {
                let letter = axis.letter().to_string();
                if !used.contains(&letter.as_str()) {
                    let mut c = item(
                        &letter,
                        CompletionKind::Axis,
                        "rotation axis, then LOW HIGH in degrees",
                        0,
                    );
                    c.insert = format!("{letter} ");
                    out.push(c);
                }
            }
        }
        return out;
    }
    let description_start = tree
        .top
        .iter()
        .find_map(|t| match t {
            skel_syntax::tree::TopItem::Node(n) => {
                Some(tree.nodes[*n as usize].span.start as usize)
            }
            _ => None,
        })
        .unwrap_or(text.len());
    if offset < description_start {
        out.push(item(
            "begin",
            CompletionKind::Keyword,
            "start the description: begin body ... end",
            1,
        ));
        return out;
    }
    for u in &figure.unplaced {
        out.push(item(
            &u.name,
            CompletionKind::Joint,
            "declared, not placed yet",
            0,
        ));
    }
    out.push(item(
        "begin",
        CompletionKind::Keyword,
        "a compound: begin NAME dependents... end",
        2,
    ));
    out.push(item(
        "end",
        CompletionKind::Keyword,
        "close the compound",
        2,
    ));
    out
}
