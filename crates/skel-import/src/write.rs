//! Writing an imported figure as skel files, the way a person would: a header comment with
//! the source's notes, the declarations (one per joint that moves), the hierarchy as
//! compounds and limbs (a chain is one limb, a branch point a compound), and a coordinate
//! file with a comment on its units. Both texts then go through skelfmt's library, so they
//! are canonical.

use crate::source::{decimal, SrcFigure};

/// Fraction digits of positions and orientation angles: a billionth of a unit, far below
/// any capture's precision, and no exponents (skel's numbers have none).
const DECIMALS: usize = 9;

/// A comment's text made safe: no `*/` (which would end it) and no `/*` (which warns).
fn comment_text(text: &str) -> String {
    text.replace("*/", "* /").replace("/*", "/ *")
}

fn comment_block(out: &mut String, lines: &[String]) {
    out.push_str("/*\n");
    for line in lines {
        out.push_str("   ");
        out.push_str(&comment_text(line));
        out.push('\n');
    }
    out.push_str("*/\n\n");
}

/// The `.skel` text, before formatting.
pub(crate) fn skeleton(
    figure: &SrcFigure,
    source_name: &str,
    renamed: &[(String, String)],
) -> String {
    let mut out = String::new();
    let mut header = vec![format!("Imported from {source_name} by skelsim import.")];
    header.extend(figure.notes.iter().cloned());
    if let Some(root) = figure.joints.first() {
        header.push(format!(
            "`body` is the source's root `{}`: its rotations are body's axes, its translation the frames' body position.",
            root.source_name
        ));
    }
    if !renamed.is_empty() {
        header.push("Renamed to be skel names:".to_string());
        header.extend(renamed.iter().map(|(from, to)| format!("  {from} -> {to}")));
    }
    comment_block(&mut out, &header);
    for joint in &figure.joints {
        if joint.axes.is_empty() {
            continue;
        }
        out.push_str(&joint.name);
        out.push(':');
        for a in &joint.axes {
            out.push(' ');
            out.push(a.axis.letter());
            out.push(' ');
            out.push_str(&decimal(a.low, DECIMALS));
            out.push(' ');
            out.push_str(&decimal(a.high, DECIMALS));
        }
        out.push_str(";\n");
    }
    out.push('\n');
    description(&mut out, figure);
    out
}

/// `begin body ... end`, iteratively: a chain (each joint with one dependent) is one limb;
/// a joint with several dependents is a compound holding one limb per dependent.
fn description(out: &mut String, figure: &SrcFigure) {
    let n = figure.joints.len();
    if n == 0 {
        // Nothing could be read (its diagnostics say why): the empty figure.
        out.push_str("begin body\nend\n");
        return;
    }
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (j, joint) in figure.joints.iter().enumerate() {
        if let Some(p) = joint.parent {
            children[p].push(j);
        }
    }
    enum Work {
        Text(&'static str),
        Chain(usize),
    }
    out.push_str("begin body\n");
    let mut stack: Vec<Work> = vec![Work::Text("end\n")];
    stack.extend(children[0].iter().rev().map(|&c| Work::Chain(c)));
    while let Some(work) = stack.pop() {
        match work {
            Work::Text(t) => out.push_str(t),
            Work::Chain(first) => {
                out.push('(');
                let mut j = first;
                loop {
                    let kids = &children[j];
                    match kids.len() {
                        0 => {
                            out.push_str(&figure.joints[j].name);
                            out.push_str(")\n");
                            break;
                        }
                        1 => {
                            out.push_str(&figure.joints[j].name);
                            out.push(' ');
                            j = kids[0];
                        }
                        _ => {
                            out.push_str("begin ");
                            out.push_str(&figure.joints[j].name);
                            out.push('\n');
                            stack.push(Work::Text("end)\n"));
                            stack.extend(kids.iter().rev().map(|&c| Work::Chain(c)));
                            break;
                        }
                    }
                }
            }
        }
    }
}

/// The `.coords` text, before formatting.
pub(crate) fn coords(figure: &SrcFigure, source_name: &str) -> String {
    let mut out = String::new();
    let mut header = vec![
        format!("Initial coordinates of the figure imported from {source_name}."),
        figure.units.clone(),
    ];
    if figure.joints.iter().any(|j| j.orientation.is_some()) {
        header.push(
            "`axis AX AY AZ ORDER`: the joint's local axes, turned from the global ones by AX, AY, AZ degrees about the fixed global axes in ORDER (the ASF's `axis`)."
                .to_string(),
        );
    }
    comment_block(&mut out, &header);
    for joint in &figure.joints {
        out.push_str(&joint.name);
        out.push(':');
        for v in joint.position.to_array() {
            out.push(' ');
            out.push_str(&decimal(v, DECIMALS));
        }
        if let Some((angles, order)) = &joint.orientation {
            if angles.iter().any(|a| decimal(*a, DECIMALS) != "0") {
                out.push_str(" axis");
                for a in angles {
                    out.push(' ');
                    out.push_str(&decimal(*a, DECIMALS));
                }
                out.push(' ');
                out.push_str(order);
            }
        }
        out.push_str(";\n");
    }
    out
}
