//! Inlay hints: what helps reading a file that it does not say itself.

use crate::{Analysis, Side};
use skel_diagnostics::decimal;

/// A label the editor shows inline, after byte `at` of `side`'s file.
#[derive(Clone, Debug, PartialEq)]
pub struct InlayHint {
    pub side: Side,
    pub at: usize,
    pub label: String,
}

/// After each line of a coordinate file that places a joint with a parent: the length of the
/// segment to the parent, which the three numbers do not show (`0.42 to l_hip`). Links to the
/// top node are left out: `body` is a reference point, not a bone (the renderer draws no
/// segment there either). Joints without finite coordinates get none.
pub fn inlay_hints(analysis: &Analysis) -> Vec<InlayHint> {
    let (Some(text), Some(tree)) = (&analysis.coords, &analysis.coords_tree) else {
        return Vec::new();
    };
    let figure = &analysis.checked.figure;
    let root = figure.root();
    let mut out = Vec::new();
    for entry in &tree.entries {
        let name = &text[entry.name.start as usize..entry.name.end as usize];
        let Some(joint) = figure.joint(name) else {
            continue;
        };
        let Some(parent) = figure.parent(joint).filter(|&p| Some(p) != root) else {
            continue;
        };
        let (a, b) = (
            figure.positions[joint as usize],
            figure.positions[parent as usize],
        );
        let length = (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
        if !length.is_finite() {
            continue;
        }
        out.push(InlayHint {
            side: Side::Coords,
            at: entry.semi.unwrap_or(entry.span).end as usize,
            label: format!("{} to {}", decimal(length, 3), figure.name(parent)),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_placed_joint_gets_its_segment_length_after_its_line() {
        let skel = "begin body (l_hip l_knee l_ankle) end\n";
        let coords =
            "body: 0 1 0;\nl_hip: 0.09 0.92 0;\nl_knee: 0.09 0.5 0;\nl_ankle: 0.09 0.08 0.03;\n";
        let analysis = Analysis::new(Some(skel), Some(coords));
        let hints = inlay_hints(&analysis);
        let shown: Vec<(&str, &str)> = hints
            .iter()
            .map(|h| (&coords[..h.at], h.label.as_str()))
            .map(|(before, label)| (before.rsplit('\n').next().unwrap(), label))
            .collect();
        // `l_hip` hangs from `body`, the top node: no bone, no hint.
        assert_eq!(
            shown,
            [
                ("l_knee: 0.09 0.5 0;", "0.42 to l_hip"),
                ("l_ankle: 0.09 0.08 0.03;", "0.421 to l_knee"),
            ]
        );
        assert!(Analysis::new(Some(skel), None).coords_tree.is_none());
        assert!(inlay_hints(&Analysis::new(Some(skel), None)).is_empty());
    }
}
