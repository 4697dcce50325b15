//! Hover, go to definition, references, highlights and rename.

use crate::{is_valid_name, Analysis, Occurrence, Place, Role, Side};
use skel_model::AngleRange;
use std::fmt::Write;

/// Markdown about a joint, and the name it is about.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Hover {
    pub place: Place,
    pub markdown: String,
}

/// What is known about the joint whose name is under the offset: axes and constraint
/// ranges, rigid or articulated, parent and dependents, initial coordinates and segment
/// length.
pub fn hover(analysis: &Analysis, side: Side, offset: usize) -> Option<Hover> {
    let occ = analysis.occurrence_at(side, offset)?;
    let name = analysis.name(occ.place);
    Some(Hover {
        place: occ.place,
        markdown: joint_markdown(&analysis.checked.figure, name),
    })
}

/// The hover text of a joint of a figure (or of a name the figure does not place).
pub(crate) fn joint_markdown(figure: &skel_model::Figure, name: &str) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "**{name}**");
    match figure.joint(name) {
        Some(j) => {
            let axes = &figure.axes[j as usize];
            if axes.is_empty() {
                let why = if figure.declared_at[j as usize].is_some() {
                    "declared with no axes"
                } else {
                    "placed but not declared"
                };
                let _ = writeln!(md, "\nrigid joint ({why}): no degrees of freedom");
            } else {
                let _ = writeln!(
                    md,
                    "\narticulated joint, {} degree{} of freedom:\n",
                    axes.len(),
                    if axes.len() == 1 { "" } else { "s" }
                );
                for a in axes.iter() {
                    let range = match a.range {
                        AngleRange::Limited { min, max } => format!("{min}° to {max}°"),
                        AngleRange::Free => "unconstrained".to_string(),
                    };
                    let _ = writeln!(
                        md,
                        "- `{}`: {range} (written `{} {} {}`)",
                        a.axis, a.axis, a.written.0, a.written.1
                    );
                }
            }
            match figure.parent(j) {
                Some(p) => {
                    let _ = writeln!(md, "\nattached to `{}`", figure.name(p));
                }
                None => {
                    let _ = writeln!(md, "\nthe top node");
                }
            }
            let children: Vec<&str> = figure
                .children(j)
                .take(12)
                .map(|c| figure.name(c))
                .collect();
            let count = figure.children(j).count();
            if count > 0 {
                let more = if count > children.len() {
                    format!(" and {} more", count - children.len())
                } else {
                    String::new()
                };
                let list: Vec<String> = children.iter().map(|c| format!("`{c}`")).collect();
                let _ = writeln!(md, "\ndependents: {}{more}", list.join(", "));
            }
            if figure.coords_at[j as usize].is_some() {
                let [x, y, z] = figure.positions[j as usize];
                if [x, y, z].iter().all(|v| v.is_finite()) {
                    let _ = writeln!(md, "\ninitial position: ({x}, {y}, {z})");
                }
                let [qx, qy, qz, qw] = figure.orientation(j);
                if qw != 1.0 {
                    let _ = writeln!(
                        md,
                        "\ninitial orientation of the local axes (quaternion x, y, z, w): ({qx:.6}, {qy:.6}, {qz:.6}, {qw:.6})"
                    );
                }
                if let Some(len) = figure.segment_length(j) {
                    let _ = writeln!(
                        md,
                        "\nsegment length from `{}`: {len:.4}",
                        figure.name(figure.parent(j).unwrap_or(j))
                    );
                }
            }
        }
        None => match figure.unplaced.iter().find(|u| u.name == name) {
            Some(u) => {
                let axes = match u.axes.len() {
                    0 => "no axes".to_string(),
                    1 => "1 axis".to_string(),
                    n => format!("{n} axes"),
                };
                let _ = writeln!(
                    md,
                    "\ndeclared with {axes} but never placed in the description"
                );
            }
            None => {
                let _ = writeln!(md, "\nnot a joint of this figure");
            }
        },
    }
    md
}

/// Where the joint under the offset is defined: from a placement or a coordinate line, its
/// declaration (or, if it is rigid, its placement); from a declaration, its placement.
pub fn definition(analysis: &Analysis, side: Side, offset: usize) -> Vec<Place> {
    let Some(occ) = analysis.occurrence_at(side, offset) else {
        return Vec::new();
    };
    let name = analysis.name(occ.place);
    let all: Vec<Occurrence> = analysis.occurrences_of(name).collect();
    let pick = |role: Role| {
        all.iter()
            .filter(move |o| o.role == role)
            .map(|o| o.place)
            .next()
    };
    let target = match occ.role {
        Role::Declaration => pick(Role::Placement),
        Role::Placement | Role::Coordinates => {
            pick(Role::Declaration).or_else(|| pick(Role::Placement))
        }
    };
    target.into_iter().collect()
}

/// Every occurrence of the joint under the offset, in the skeleton and its coordinate file.
pub fn references(
    analysis: &Analysis,
    side: Side,
    offset: usize,
    include_declaration: bool,
) -> Vec<Place> {
    let Some(occ) = analysis.occurrence_at(side, offset) else {
        return Vec::new();
    };
    analysis
        .occurrences_of(analysis.name(occ.place))
        .filter(|o| include_declaration || o.role != Role::Declaration)
        .map(|o| o.place)
        .collect()
}

/// The occurrences in the same file, with whether each is a definition (declaration or
/// coordinate line) or a use.
pub fn highlights(analysis: &Analysis, side: Side, offset: usize) -> Vec<(Place, bool)> {
    let Some(occ) = analysis.occurrence_at(side, offset) else {
        return Vec::new();
    };
    analysis
        .occurrences_of(analysis.name(occ.place))
        .filter(|o| o.place.side == side)
        .map(|o| (o.place, o.role != Role::Placement))
        .collect()
}

/// The name that a rename at the offset would change, or why there is none.
pub fn prepare_rename(analysis: &Analysis, side: Side, offset: usize) -> Result<Place, String> {
    analysis
        .occurrence_at(side, offset)
        .map(|o| o.place)
        .ok_or_else(|| "there is no joint name here to rename".to_string())
}

/// The edits that rename the joint under the offset everywhere: `(place, new text)`.
/// Refused with a message when the new name is not a valid name or is already a joint.
pub fn rename(
    analysis: &Analysis,
    side: Side,
    offset: usize,
    new_name: &str,
) -> Result<Vec<(Place, String)>, String> {
    let place = prepare_rename(analysis, side, offset)?;
    let old = analysis.name(place).to_string();
    if new_name == old {
        return Ok(Vec::new());
    }
    if !is_valid_name(new_name) {
        return Err(format!(
            "`{new_name}` is not a valid joint name: a name is a letter or `_` followed by letters, digits and `_`, and not `begin` or `end`"
        ));
    }
    if analysis.occurrences_of(new_name).next().is_some() {
        return Err(format!("there is already a joint named `{new_name}`"));
    }
    Ok(analysis
        .occurrences_of(&old)
        .map(|o| (o.place, new_name.to_string()))
        .collect())
}
