//! Quick fixes for the diagnostics that have an obvious fix, and a refactoring to declare a
//! rigid joint.

use crate::{Analysis, Place, Side};
use skel_diagnostics::Code;
use skel_syntax::tree::NodeKind;

/// A fix: a title and the edits it makes, with the diagnostic it fixes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CodeAction {
    pub title: String,
    pub edits: Vec<(Place, String)>,
    /// Index into `analysis.checked.diagnostics`.
    pub fixes: Option<usize>,
    pub preferred: bool,
}

fn whole_line(text: &str, start: usize, end: usize) -> (usize, usize) {
    let s = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let e = text[end..].find('\n').map_or(text.len(), |i| end + i + 1);
    (s, e)
}

/// Actions for the diagnostics whose primary span touches `start..end` on `side`, plus
/// "declare" for a rigid joint under the range.
pub fn code_actions(analysis: &Analysis, side: Side, start: usize, end: usize) -> Vec<CodeAction> {
    let mut out = Vec::new();
    let text = analysis.text(side);
    let figure = &analysis.checked.figure;
    for (i, d) in analysis.checked.diagnostics.iter().enumerate() {
        let span = d.primary.span;
        if Side::of(span.file) != side || (span.end as usize) < start || (span.start as usize) > end
        {
            continue;
        }
        let at = Place {
            side,
            start: span.start as usize,
            end: span.end as usize,
        };
        match d.code {
            // "did you mean": the suggestion is in the help text as `name`.
            Code::DeclaredNotPlaced | Code::UnknownCoordinateJoint => {
                // W0205's help names the declared joint first ("did you mean `DECLARED`
                // where `PLACED` is placed?"); the placed one is its secondary label.
                let near = match d.code {
                    Code::DeclaredNotPlaced => d
                        .secondary
                        .first()
                        .filter(|l| Side::of(l.span.file) == Side::Skeleton)
                        .and_then(|l| {
                            analysis
                                .text(Side::Skeleton)
                                .get(l.span.start as usize..l.span.end as usize)
                        }),
                    _ => d.help.as_deref().and_then(suggested_name),
                };
                let Some(near) = near else {
                    continue;
                };
                let (title, target) = if d.code == Code::DeclaredNotPlaced {
                    // Rename the placed joint to the declared name.
                    let Some(j) = figure.joint(near) else {
                        continue;
                    };
                    let placed = figure.placed_at[j as usize];
                    let declared = &text[at.start..at.end];
                    (
                        format!("Rename the placed joint `{near}` to `{declared}`"),
                        vec![(
                            Place {
                                side: Side::Skeleton,
                                start: placed.start as usize,
                                end: placed.end as usize,
                            },
                            declared.to_string(),
                        )],
                    )
                } else {
                    (format!("Change to `{near}`"), vec![(at, near.to_string())])
                };
                out.push(CodeAction {
                    title,
                    edits: target,
                    fixes: Some(i),
                    preferred: true,
                });
            }
            // E0015's label covers the last token of the line: `;` goes right after it.
            Code::MissingSemicolon => {
                out.push(CodeAction {
                    title: "Insert `;`".to_string(),
                    edits: vec![(
                        Place {
                            side,
                            start: at.end,
                            end: at.end,
                        },
                        ";".to_string(),
                    )],
                    fixes: Some(i),
                    preferred: true,
                });
            }
            Code::MissingCoordinates if side == Side::Coords => {
                let Some(name) = d.message.split('`').nth(1) else {
                    continue;
                };
                let Some(j) = figure.joint(name) else {
                    continue;
                };
                // Start the new joint at its parent's position, or at the origin.
                let p = figure
                    .parent(j)
                    .map(|p| figure.positions[p as usize])
                    .filter(|p| p.iter().all(|v| v.is_finite()));
                let [x, y, z] = p.unwrap_or([0.0; 3]);
                let sep = if text.is_empty() || text.ends_with('\n') {
                    ""
                } else {
                    "\n"
                };
                out.push(CodeAction {
                    title: format!("Add a coordinate line for `{name}`"),
                    edits: vec![(
                        Place {
                            side,
                            start: text.len(),
                            end: text.len(),
                        },
                        format!("{sep}{name}: {x} {y} {z};\n"),
                    )],
                    fixes: Some(i),
                    preferred: true,
                });
            }
            Code::DuplicateDeclaration | Code::DuplicateCoordinates => {
                let (s, e) = match d.code {
                    Code::DuplicateDeclaration => analysis
                        .skel_tree
                        .decls
                        .iter()
                        .find(|x| x.name.start == span.start)
                        .map(|x| (x.span.start as usize, x.span.end as usize)),
                    _ => analysis
                        .coords_tree
                        .as_ref()
                        .and_then(|t| t.entries.iter().find(|x| x.name.start == span.start))
                        .map(|x| (x.span.start as usize, x.span.end as usize)),
                }
                .unwrap_or((at.start, at.end));
                let (ls, le) = whole_line(text, s, e);
                let only = text[ls..s].trim().is_empty() && text[e..le].trim().is_empty();
                let (s, e) = if only { (ls, le) } else { (s, e) };
                out.push(CodeAction {
                    title: "Remove the duplicate".to_string(),
                    edits: vec![(
                        Place {
                            side,
                            start: s,
                            end: e,
                        },
                        String::new(),
                    )],
                    fixes: Some(i),
                    preferred: false,
                });
            }
            _ => {}
        }
    }
    // Declare a rigid joint under the cursor.
    if side == Side::Skeleton {
        if let Some(o) = analysis.occurrence_at(side, start) {
            let name = analysis.name(o.place);
            if let Some(j) = figure.joint(name) {
                let placed = analysis.skel_tree.nodes.iter().any(|n| {
                    matches!(n.kind, NodeKind::Joint) && n.span.start as usize == o.place.start
                }) || o.role == crate::Role::Placement;
                if placed && figure.declared_at[j as usize].is_none() {
                    let at = analysis.skel_tree.decls.last().map_or(0, |d| {
                        whole_line(text, d.span.start as usize, d.span.end as usize).1
                    });
                    let sep = if at > 0 && !text[..at].ends_with('\n') {
                        "\n"
                    } else {
                        ""
                    };
                    out.push(CodeAction {
                        title: format!("Declare `{name}` with an axis (it is rigid now)"),
                        edits: vec![(
                            Place {
                                side,
                                start: at,
                                end: at,
                            },
                            format!("{sep}{name}: x -90 90;\n"),
                        )],
                        fixes: None,
                        preferred: false,
                    });
                }
            }
        }
    }
    out
}

/// The name in "did you mean `name`…".
fn suggested_name(help: &str) -> Option<&str> {
    let rest = help.split("did you mean `").nth(1)?;
    rest.split('`').next()
}
