//! The figure's outline (document symbols), folding ranges and selection ranges.

use crate::{Analysis, Place, Side};
use skel_model::NO_PARENT;
use skel_syntax::tree::NodeKind;

/// One entry of the outline. `parent` indexes the same list; parents come before children.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Symbol {
    pub name: String,
    /// "x y z", "rigid", or "declarations".
    pub detail: String,
    /// The whole construct: for a joint, from its name to the end of everything attached to it.
    pub range: Place,
    /// The name.
    pub selection: Place,
    pub parent: Option<usize>,
    /// A joint of the description (as opposed to a declaration).
    pub is_joint: bool,
}

fn skel(start: usize, end: usize) -> Place {
    Place {
        side: Side::Skeleton,
        start,
        end,
    }
}

/// The outline of a skeleton: the declarations, then the figure's hierarchy
/// (body › pelvis › spine …). Of a coordinate file: its entries.
pub fn symbols(analysis: &Analysis, side: Side) -> Vec<Symbol> {
    let mut out = Vec::new();
    if side == Side::Coords {
        if let Some(tree) = &analysis.coords_tree {
            for e in &tree.entries {
                let name = analysis.text(Side::Coords)[e.name.range()].to_string();
                let place = |s: usize, t: usize| Place {
                    side: Side::Coords,
                    start: s,
                    end: t,
                };
                out.push(Symbol {
                    detail: analysis.text(Side::Coords)[e.name.end as usize..e.span.end as usize]
                        .trim_start_matches([':', ' '])
                        .trim_end_matches(';')
                        .trim()
                        .to_string(),
                    name,
                    range: place(e.span.start as usize, e.span.end as usize),
                    selection: place(e.name.start as usize, e.name.end as usize),
                    parent: None,
                    is_joint: false,
                });
            }
        }
        return out;
    }
    let tree = &analysis.skel_tree;
    let text = analysis.text(Side::Skeleton);
    if let (Some(first), Some(last)) = (tree.decls.first(), tree.decls.last()) {
        let group = out.len();
        out.push(Symbol {
            name: "declarations".to_string(),
            detail: skel_diagnostics::count(tree.decls.len(), "joint"),
            range: skel(first.span.start as usize, last.span.end as usize),
            selection: skel(first.name.start as usize, first.name.end as usize),
            parent: None,
            is_joint: false,
        });
        for d in &tree.decls {
            let words = tree.decl_words(d);
            let detail = words
                .iter()
                .map(|w| &text[w.span.range()])
                .collect::<Vec<_>>()
                .join(" ");
            out.push(Symbol {
                name: text[d.name.range()].to_string(),
                detail,
                range: skel(d.span.start as usize, d.span.end as usize),
                selection: skel(d.name.start as usize, d.name.end as usize),
                parent: Some(group),
                is_joint: false,
            });
        }
    }
    // The end of the construct each joint's name belongs to (a compound, for a head).
    let mut construct_end = hashbrown::HashMap::new();
    for n in &tree.nodes {
        if let NodeKind::Compound { head, .. } = n.kind {
            if let Some(h) = tree.heads.get(head as usize) {
                construct_end.insert(h.start, n.span.end as usize);
            }
        }
    }
    let figure = &analysis.checked.figure;
    let mut full_end: Vec<usize> = (0..figure.len())
        .map(|j| {
            let at = figure.placed_at[j];
            construct_end
                .get(&at.start)
                .copied()
                .unwrap_or(at.end as usize)
        })
        .collect();
    for j in (0..figure.len()).rev() {
        let p = figure.parent[j];
        if p != NO_PARENT {
            full_end[p as usize] = full_end[p as usize].max(full_end[j]);
        }
    }
    let base = out.len();
    #[allow(clippy::needless_range_loop)] // `j` indexes several parallel arrays
    for j in 0..figure.len() {
        let at = figure.placed_at[j];
        let axes = &figure.axes[j];
        let detail = if axes.is_empty() {
            "rigid".to_string()
        } else {
            axes.iter()
                .map(|a| a.axis.to_string())
                .collect::<Vec<_>>()
                .join(" ")
        };
        let p = figure.parent[j];
        out.push(Symbol {
            name: figure.name(j as u32).to_string(),
            detail,
            range: skel(at.start as usize, full_end[j]),
            selection: skel(at.start as usize, at.end as usize),
            parent: (p != NO_PARENT).then(|| base + p as usize),
            is_joint: true,
        });
    }
    out
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FoldKind {
    Region,
    Comment,
}

/// A foldable byte range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fold {
    pub start: usize,
    pub end: usize,
    pub kind: FoldKind,
}

/// Compounds, limbs, comments and the declarations part, where they span several lines.
pub fn folding_ranges(analysis: &Analysis, side: Side) -> Vec<Fold> {
    let text = analysis.text(side);
    let multiline = |s: usize, e: usize| text.get(s..e).is_some_and(|t| t.contains('\n'));
    let mut out = Vec::new();
    let comments = match side {
        Side::Skeleton => &analysis.skel_tree.comments,
        Side::Coords => match &analysis.coords_tree {
            Some(t) => &t.comments,
            None => return out,
        },
        Side::Script => return out, // a script's are `script_folding_ranges`
    };
    for c in comments {
        if multiline(c.span.start as usize, c.span.end as usize) {
            out.push(Fold {
                start: c.span.start as usize,
                end: c.span.end as usize,
                kind: FoldKind::Comment,
            });
        }
    }
    if side == Side::Skeleton {
        let tree = &analysis.skel_tree;
        for n in &tree.nodes {
            if matches!(n.kind, NodeKind::Compound { .. } | NodeKind::Limb { .. })
                && multiline(n.span.start as usize, n.span.end as usize)
            {
                out.push(Fold {
                    start: n.span.start as usize,
                    end: n.span.end as usize,
                    kind: FoldKind::Region,
                });
            }
        }
        if let (Some(first), Some(last)) = (tree.decls.first(), tree.decls.last()) {
            if multiline(first.span.start as usize, last.span.end as usize) {
                out.push(Fold {
                    start: first.span.start as usize,
                    end: last.span.end as usize,
                    kind: FoldKind::Region,
                });
            }
        }
    }
    out.sort_by_key(|f| (f.start, std::cmp::Reverse(f.end)));
    out
}

/// The ranges around an offset, innermost first: the name, the constructs around it out to
/// the top-level item, then the whole file.
pub fn selection_ranges(analysis: &Analysis, side: Side, offset: usize) -> Vec<Place> {
    let text = analysis.text(side);
    let place = |start: usize, end: usize| Place { side, start, end };
    let mut out: Vec<Place> = Vec::new();
    let mut push = |p: Place| {
        if out
            .last()
            .is_none_or(|l| (l.start, l.end) != (p.start, p.end))
            && p.start <= p.end
        {
            out.push(p);
        }
    };
    if let Some(o) = analysis.occurrence_at(side, offset) {
        push(o.place);
    }
    match side {
        Side::Script => {}
        Side::Coords => {
            if let Some(tree) = &analysis.coords_tree {
                if let Some(e) = tree
                    .entries
                    .iter()
                    .find(|e| e.span.start as usize <= offset && offset <= e.span.end as usize)
                {
                    push(place(e.span.start as usize, e.span.end as usize));
                }
            }
        }
        Side::Skeleton => {
            let tree = &analysis.skel_tree;
            if let Some(d) = tree
                .decls
                .iter()
                .find(|d| d.span.start as usize <= offset && offset <= d.span.end as usize)
            {
                for w in tree.decl_words(d) {
                    if w.span.start as usize <= offset && offset <= w.span.end as usize {
                        push(place(w.span.start as usize, w.span.end as usize));
                    }
                }
                push(place(d.span.start as usize, d.span.end as usize));
            } else {
                // The smallest node holding the offset, then its ancestors.
                let inner = tree
                    .nodes
                    .iter()
                    .enumerate()
                    .filter(|(_, n)| {
                        n.span.start as usize <= offset && offset <= n.span.end as usize
                    })
                    .min_by_key(|(_, n)| n.span.end - n.span.start)
                    .map(|(i, _)| i as u32);
                let mut at = inner;
                while let Some(n) = at {
                    let span = tree.nodes[n as usize].span;
                    push(place(span.start as usize, span.end as usize));
                    let p = analysis.node_parent[n as usize];
                    at = (p != u32::MAX).then_some(p);
                }
            }
        }
    }
    push(place(0, text.len()));
    out
}
/// A joint found by a workspace-wide search: its name, where it is placed in the
/// description, and its parent's name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct JointMatch {
    pub name: String,
    pub placed: Place,
    pub parent: Option<String>,
}

/// The figure's joints whose names contain `query` (any case; an empty query matches
/// every joint), in tree order, at most `limit` of them: the editor's workspace symbols.
pub fn joint_search(analysis: &Analysis, query: &str, limit: usize) -> Vec<JointMatch> {
    let query = query.to_lowercase();
    let figure = &analysis.checked.figure;
    (0..figure.len() as u32)
        .filter(|&j| query.is_empty() || figure.name(j).to_lowercase().contains(&query))
        .take(limit)
        .map(|j| {
            let at = figure.placed_at[j as usize];
            JointMatch {
                name: figure.name(j).to_string(),
                placed: Place {
                    side: Side::Skeleton,
                    start: at.start as usize,
                    end: at.end as usize,
                },
                parent: figure.parent(j).map(|p| figure.name(p).to_string()),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_search_matches_any_case_in_tree_order_up_to_the_limit() {
        let analysis = Analysis::new(
            Some("begin body (L_Hip l_knee l_ankle) (r_hip r_knee) end\n"),
            None,
        );
        let names = |q: &str, limit: usize| -> Vec<String> {
            joint_search(&analysis, q, limit)
                .into_iter()
                .map(|m| m.name)
                .collect()
        };
        assert_eq!(names("HIP", 10), ["L_Hip", "r_hip"]);
        assert_eq!(names("", 2), ["body", "L_Hip"]);
        let knee = &joint_search(&analysis, "l_knee", 10)[0];
        assert_eq!(knee.parent.as_deref(), Some("L_Hip"));
        assert_eq!(knee.placed.side, Side::Skeleton);
        assert_eq!((knee.placed.start, knee.placed.end), (18, 24));
    }
}
