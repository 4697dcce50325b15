//! What every importer produces before anything is written: a figure in the source's terms
//! (joints in pre-order, rest positions, declared axes with bounds, initial orientations)
//! and its motion as angles in declaration order. [`crate::write`] turns it into skel files.

use glam::DVec3;
use skel_model::Axis;

/// A declared axis with its bounds in degrees, in skel's declaration order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SrcAxis {
    pub axis: Axis,
    pub low: f64,
    pub high: f64,
}

/// A joint of the imported figure.
#[derive(Clone, Debug)]
pub(crate) struct SrcJoint {
    /// The name in the source (`body` for the root, whatever the source calls it).
    pub source_name: String,
    /// The name in the `.skel`: a valid, unique skel name.
    pub name: String,
    pub parent: Option<usize>,
    /// The rest position, already scaled.
    pub position: DVec3,
    pub axes: Vec<SrcAxis>,
    /// The ASF `axis` line: angles in degrees about the global axes and their order.
    pub orientation: Option<([f64; 3], String)>,
}

/// A figure as read from a source file, joints in pre-order (a parent before its subtree,
/// siblings in source order), `joints[0]` the root (`body`).
#[derive(Clone, Debug, Default)]
pub(crate) struct SrcFigure {
    pub joints: Vec<SrcJoint>,
    /// Comment lines for the top of the `.skel`: the source's name, notes and units.
    pub notes: Vec<String>,
    /// A line for the top of the `.coords`: what the positions' units are.
    pub units: String,
}

/// Motion: per frame the body's position and, per joint, its angles in declaration order
/// (degrees; unused slots 0).
#[derive(Clone, Debug, Default)]
pub struct SrcMotion {
    pub fps: f64,
    pub body: Vec<DVec3>,
    /// `frames × joints` entries.
    pub angles: Vec<[f64; 3]>,
    /// The dependents of the root that the motion moves relative to it (BVH position
    /// channels on them: the top node's links are not bones), in joint order.
    pub link_joints: Vec<usize>,
    /// `frames × link_joints` entries: each one's offset from the root in the root's
    /// turned axes (what `Processor::pose_from_angles_and_links_into` takes).
    pub links: Vec<DVec3>,
}

/// What one value of a motion line is for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Chan {
    /// An angle of `joint`, in its declaration-order slot, with the range it must keep.
    Angle {
        joint: usize,
        slot: usize,
        range: skel_model::AngleRange,
    },
    /// The body's position along x, y or z.
    Translation(usize),
    /// A position of a dependent of the root, along x, y or z: the `link`-th of
    /// [`SrcMotion::link_joints`].
    Link { link: usize, axis: usize },
    /// Read and checked, then dropped (a translation of a joint deeper in the tree).
    Ignored,
}

impl SrcMotion {
    pub fn frames(&self) -> usize {
        self.body.len()
    }
}

/// skel's keywords, which cannot be joint names.
const KEYWORDS: [&str; 2] = ["begin", "end"];

/// Gives every joint a valid, unique skel name: characters other than letters, digits and
/// `_` become `_`, a name starting with a digit gets a `_` in front, keywords and a second
/// `body` get a `_` after, and a name already taken gets `_2`, `_3`, ... Returns the
/// renamings, for the `.skel`'s header comment.
pub(crate) fn assign_names(joints: &mut [SrcJoint]) -> Vec<(String, String)> {
    let mut taken = std::collections::HashSet::new();
    let mut renamed = Vec::new();
    for (i, joint) in joints.iter_mut().enumerate() {
        let mut name: String = joint
            .source_name
            .chars()
            .map(|c| {
                if c.is_alphanumeric() || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        if name.is_empty() || !name.starts_with(|c: char| c.is_alphabetic() || c == '_') {
            name.insert(0, '_');
        }
        if KEYWORDS.contains(&name.as_str()) || (i > 0 && name == "body") {
            name.push('_');
        }
        if i == 0 {
            name = "body".to_string();
        }
        let base = name.clone();
        let mut n = 2;
        while !taken.insert(name.clone()) {
            name = format!("{base}_{n}");
            n += 1;
        }
        if i > 0 && name != joint.source_name {
            renamed.push((joint.source_name.clone(), name.clone()));
        }
        joint.name = name;
    }
    renamed
}

/// A number as skel's languages write it: decimal, no exponent, at most `decimals`
/// fraction digits, trailing zeros dropped, never `-0`.
pub(crate) fn decimal(v: f64, decimals: usize) -> String {
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" {
        s = "0".to_string();
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn joint(name: &str) -> SrcJoint {
        SrcJoint {
            source_name: name.to_string(),
            name: name.to_string(),
            parent: None,
            position: DVec3::ZERO,
            axes: Vec::new(),
            orientation: None,
        }
    }

    #[test]
    fn names_are_made_valid_and_unique() {
        let mut joints: Vec<SrcJoint> = [
            "Hips",
            "mixamorig:Spine",
            "mixamorig_Spine",
            "1st",
            "end",
            "body",
        ]
        .iter()
        .map(|n| joint(n))
        .collect();
        let renamed = assign_names(&mut joints);
        let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "body",
                "mixamorig_Spine",
                "mixamorig_Spine_2",
                "_1st",
                "end_",
                "body_"
            ]
        );
        assert_eq!(renamed.len(), 5);
    }

    #[test]
    fn decimals_without_exponents() {
        assert_eq!(decimal(7.62852e-16, 9), "0");
        assert_eq!(decimal(-1e-12, 9), "0");
        assert_eq!(decimal(2.5, 9), "2.5");
        assert_eq!(decimal(-160.0, 9), "-160");
    }
}
