//! BVH (Biovision hierarchy): one `JOINT` per skel joint, in skel's pre-order (which is
//! BVH's), `body` the `ROOT`; the motion as Euler angles in the order of each joint's declared
//! axes. `docs/interchange.md` has the mapping and its decisions:
//!
//! - **Channels.** A joint's rotation channels are its declared axes in declaration order:
//!   skel composes a joint's angles as `R = R_a1(θ1) · R_a2(θ2) · R_a3(θ3)` (intrinsic), and a
//!   BVH reader composes its channels in the order written, the same product. A rigid joint
//!   gets `CHANNELS 0`: legal BVH, and a round trip keeps it rigid. When the motion turns a
//!   joint (one with dependents) about axes it does not declare, which happens for joints with
//!   an initial orientation (BVH has none, so their rotations are expressed in the global
//!   axes), the missing axes follow in x, y, z order so that the motion stays exact.
//! - **Positions.** `body` has `Xposition Yposition Zposition`, as has a dependent of `body`
//!   that the motion moves relative to `body` (a pelvis pivoting about a hip: `body` is a
//!   reference frame, not a bone). Position channels give the joint's position relative to
//!   its parent, in the parent's axes: they stand for its `OFFSET`, which holds the initial
//!   one. The `ROOT`'s `OFFSET` is 0 0 0 and its channels hold `body`'s position, as in the
//!   CMU files: readers that add root channels to the offset and readers that replace it
//!   then agree. Every other `OFFSET` is the initial offset from the parent.
//! - **Leaves.** A joint with no dependents is a `JOINT` (it keeps its name and its declared
//!   axes) closed by an `End Site` at its own position (offset 0 0 0).

use crate::Motion;
use glam::{DQuat, DVec3};
use skel_frames::rotation;
use skel_frames::rotation::UNDECLARED_TOLERANCE;
use skel_model::{AngleRange, Axis, AxisDecl, AxisSet, JointId};
use std::fmt::Write;

/// One BVH channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    Position(Axis),
    Rotation(Axis),
}

impl Channel {
    /// The channel's name in a BVH file: `Xposition`, `Zrotation`.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Position(Axis::X) => "Xposition",
            Channel::Position(Axis::Y) => "Yposition",
            Channel::Position(Axis::Z) => "Zposition",
            Channel::Rotation(Axis::X) => "Xrotation",
            Channel::Rotation(Axis::Y) => "Yrotation",
            Channel::Rotation(Axis::Z) => "Zrotation",
        }
    }
}

/// Every joint's channels, in the order the file writes them.
pub fn channels(motion: &Motion) -> Vec<Vec<Channel>> {
    let figure = motion.figure();
    (0..figure.len() as JointId)
        .map(|j| {
            let mut channels = Vec::new();
            if moves_from_parent(motion, j) {
                channels.extend([Axis::X, Axis::Y, Axis::Z].map(Channel::Position));
            }
            channels.extend(
                rotation_axes(motion, j)
                    .iter()
                    .map(|d| Channel::Rotation(d.axis)),
            );
            channels
        })
        .collect()
}

/// Whether a joint needs position channels: the top node, and a dependent of it that the
/// motion moves relative to it.
fn moves_from_parent(motion: &Motion, joint: JointId) -> bool {
    let Some(parent) = motion.figure().parent(joint) else {
        return true;
    };
    if motion.figure().parent(parent).is_some() {
        return false;
    }
    (0..motion.len()).any(|f| {
        (local_offset(motion, f, joint) - rest_offset(motion, joint)).length() > motion.tolerance()
    })
}

/// The joint's offset from its parent in the initial pose, in global axes (BVH's `OFFSET`);
/// 0 for the top node, whose position is in its channels.
fn rest_offset(motion: &Motion, joint: JointId) -> DVec3 {
    match motion.figure().parent(joint) {
        Some(p) => motion.rest_position(joint) - motion.rest_position(p),
        None => DVec3::ZERO,
    }
}

/// The joint's offset from its parent in a frame, in the parent's turned axes: what a BVH
/// reader rotates by the parent's rotation to place the joint.
fn local_offset(motion: &Motion, frame: usize, joint: JointId) -> DVec3 {
    match motion.figure().parent(joint) {
        Some(p) => motion
            .turned(frame, p)
            .inverse()
            .mul_vec3(motion.position(frame, joint) - motion.position(frame, p)),
        None => motion.position(frame, joint),
    }
}

/// The joint's rotation relative to its parent in BVH's terms: `G_parent⁻¹ · G_joint`.
fn local_rotation(motion: &Motion, frame: usize, joint: JointId) -> DQuat {
    let turned = motion.turned(frame, joint);
    match motion.figure().parent(joint) {
        Some(p) => (motion.turned(frame, p).inverse() * turned).normalize(),
        None => turned,
    }
}

/// The axes a joint's rotation is written about: its declared axes, followed by the others
/// (x, y, z order) when the motion turns a joint with dependents about them.
fn rotation_axes(motion: &Motion, joint: JointId) -> AxisSet {
    let declared = motion.figure().axes[joint as usize];
    if declared.len() == 3 || motion.is_leaf(joint) {
        return declared;
    }
    let needs_more = (0..motion.len()).any(|f| {
        rotation::decompose(local_rotation(motion, f, joint), &declared, [0.0; 3]).undeclared
            > UNDECLARED_TOLERANCE
    });
    if !needs_more {
        return declared;
    }
    let mut all = AxisSet::default();
    for axis in rotation::full_order(&declared) {
        all.push(AxisDecl {
            axis,
            written: (-180.0, 180.0),
            range: AngleRange::Free,
        });
    }
    all
}

/// A number as BVH text: the shortest that reads back the same, and rounding noise below
/// 10⁻¹² written as 0.
fn number(out: &mut String, v: f64) {
    if v.abs() < 1e-12 {
        out.push('0');
    } else {
        let _ = write!(out, "{v}");
    }
}

fn vector(out: &mut String, v: DVec3) {
    for (i, c) in [v.x, v.y, v.z].into_iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        number(out, c);
    }
}

fn indent(out: &mut String, depth: usize) {
    for _ in 0..depth {
        out.push('\t');
    }
}

/// The BVH file: hierarchy and motion (the initial pose alone is one frame).
pub fn write(motion: &Motion) -> String {
    let figure = motion.figure();
    let n = figure.len();
    let channels = channels(motion);
    let axes: Vec<AxisSet> = (0..n as JointId)
        .map(|j| rotation_axes(motion, j))
        .collect();
    let mut out = String::with_capacity(n * 96 + motion.len() * n * 40);
    out.push_str("HIERARCHY\n");
    // Open joints, innermost last: closed when the pre-order walk leaves their subtree.
    let mut open: Vec<JointId> = Vec::new();
    let close = |out: &mut String, open: &mut Vec<JointId>| {
        open.pop();
        indent(out, open.len());
        out.push_str("}\n");
    };
    for j in 0..n as JointId {
        while open
            .last()
            .is_some_and(|&top| j >= figure.subtree_end[top as usize])
        {
            close(&mut out, &mut open);
        }
        let depth = open.len();
        indent(&mut out, depth);
        out.push_str(if depth == 0 { "ROOT " } else { "JOINT " });
        out.push_str(figure.name(j));
        out.push('\n');
        indent(&mut out, depth);
        out.push_str("{\n");
        indent(&mut out, depth + 1);
        out.push_str("OFFSET ");
        vector(&mut out, rest_offset(motion, j));
        out.push('\n');
        indent(&mut out, depth + 1);
        let _ = write!(out, "CHANNELS {}", channels[j as usize].len());
        for c in &channels[j as usize] {
            out.push(' ');
            out.push_str(c.name());
        }
        out.push('\n');
        if motion.is_leaf(j) {
            indent(&mut out, depth + 1);
            out.push_str("End Site\n");
            indent(&mut out, depth + 1);
            out.push_str("{\n");
            indent(&mut out, depth + 2);
            out.push_str("OFFSET 0 0 0\n");
            indent(&mut out, depth + 1);
            out.push_str("}\n");
        }
        open.push(j);
    }
    while !open.is_empty() {
        close(&mut out, &mut open);
    }
    out.push_str("MOTION\n");
    let _ = writeln!(out, "Frames: {}", motion.len());
    out.push_str("Frame Time: ");
    number(&mut out, 1.0 / motion.fps());
    out.push('\n');
    // Each joint's angles in the previous frame: of the decompositions of a rotation, the one
    // nearest them, so that angles change continuously (past ±180° too).
    let mut previous = vec![[0.0; 3]; n];
    for f in 0..motion.len() {
        let mut first = true;
        let mut value = |out: &mut String, v: f64| {
            if !first {
                out.push(' ');
            }
            first = false;
            number(out, v);
        };
        for j in 0..n as JointId {
            let c = &channels[j as usize];
            if matches!(c.first(), Some(Channel::Position(_))) {
                let t = local_offset(motion, f, j);
                for v in [t.x, t.y, t.z] {
                    value(&mut out, v);
                }
            }
            let set = &axes[j as usize];
            if !set.is_empty() {
                let d =
                    rotation::decompose(local_rotation(motion, f, j), set, previous[j as usize]);
                previous[j as usize] = d.angles;
                for &a in &d.angles[..set.len()] {
                    value(&mut out, a);
                }
            }
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_leg_in_its_initial_pose() {
        let figure = crate::motion::tests::leg();
        let motion = Motion::new(&figure, None).unwrap();
        let bvh = write(&motion);
        let expected = "HIERARCHY
ROOT body
{
\tOFFSET 0 0 0
\tCHANNELS 3 Xposition Yposition Zposition
\tJOINT hip
\t{
\t\tOFFSET 0 0 0
\t\tCHANNELS 3 Xrotation Yrotation Zrotation
\t\tJOINT knee
\t\t{
\t\t\tOFFSET 0 -0.5 0
\t\t\tCHANNELS 1 Xrotation
\t\t\tJOINT ankle
\t\t\t{
\t\t\t\tOFFSET 0 -0.5 0
\t\t\t\tCHANNELS 0
\t\t\t\tEnd Site
\t\t\t\t{
\t\t\t\t\tOFFSET 0 0 0
\t\t\t\t}
\t\t\t}
\t\t}
\t}
}
MOTION
Frames: 1
Frame Time: 0.03333333333333333
0 1 0 0 0 0 0
";
        assert_eq!(bvh, expected);
    }
}
