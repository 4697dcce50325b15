//! The checked figure: the paper's symbol table and transformation tree, stored flat.
//!
//! Joints are numbered in pre-order of the description (which is also source order), so a
//! joint's subtree is the contiguous range `j..subtree_end[j]`: the movement processor
//! rotates a subtree as one slice, and a pivot skips a sub-range.

use crate::names::NameTable;
use skel_diagnostics::Span;
use std::fmt;

/// Index of a joint in a [`Figure`], in pre-order.
pub type JointId = u32;

/// The parent of the root.
pub const NO_PARENT: JointId = u32::MAX;

/// A local rotation axis. Initially parallel to the global axis of the same name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    pub fn from_letter(letter: &str) -> Option<Axis> {
        match letter {
            "x" => Some(Axis::X),
            "y" => Some(Axis::Y),
            "z" => Some(Axis::Z),
            _ => None,
        }
    }

    pub fn letter(self) -> char {
        match self {
            Axis::X => 'x',
            Axis::Y => 'y',
            Axis::Z => 'z',
        }
    }

    /// 0, 1, 2 for x, y, z.
    pub fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.letter())
    }
}

/// The set of angles an axis may take, in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AngleRange {
    /// `min <= angle <= max`, with `min <= max` whichever order the bounds were written in.
    Limited { min: f64, max: f64 },
    /// A range 360° wide or wider: any angle.
    Free,
}

impl AngleRange {
    /// The range two written bounds describe: `z 45 -180` is the same set as `z -180 45`.
    pub fn from_bounds(a: f64, b: f64) -> AngleRange {
        let (min, max) = if a <= b { (a, b) } else { (b, a) };
        if max - min >= 360.0 {
            AngleRange::Free
        } else {
            AngleRange::Limited { min, max }
        }
    }

    pub fn contains(self, angle: f64) -> bool {
        match self {
            AngleRange::Limited { min, max } => min <= angle && angle <= max,
            AngleRange::Free => true,
        }
    }
}

/// One declared degree of freedom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisDecl {
    pub axis: Axis,
    /// The bounds as written, in the order written.
    pub written: (f64, f64),
    pub range: AngleRange,
}

/// Up to three declared axes, in declaration order (the order in which a joint's angles are
/// decomposed).
///
/// Stored compactly (56 bytes: a big figure has one set per joint, and memory first touched
/// costs a page fault): the letters, the bounds as written, and how each range follows from
/// its bounds. An [`AxisDecl`] is rebuilt on access, so [`AxisSet::iter`] and
/// [`AxisSet::get`] give values, not references. A set holds any declaration whose range is
/// [`AngleRange::Free`] or `Limited` by its two written bounds (in either order), which is
/// every declaration [`AngleRange::from_bounds`] makes.
#[derive(Clone, Copy)]
pub struct AxisSet {
    len: u8,
    axes: [Axis; 3],
    forms: [RangeForm; 3],
    written: [(f64, f64); 3],
}

/// How an axis's range follows from its written bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum RangeForm {
    /// `Limited { min: written.0, max: written.1 }`.
    InOrder,
    /// `Limited { min: written.1, max: written.0 }`.
    Swapped,
    Free,
}

impl RangeForm {
    /// The form of `range` for bounds `written`, if it has one.
    fn of(written: (f64, f64), range: AngleRange) -> Option<RangeForm> {
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        match range {
            AngleRange::Free => Some(RangeForm::Free),
            AngleRange::Limited { min, max } if same(min, written.0) && same(max, written.1) => {
                Some(RangeForm::InOrder)
            }
            AngleRange::Limited { min, max } if same(min, written.1) && same(max, written.0) => {
                Some(RangeForm::Swapped)
            }
            AngleRange::Limited { .. } => None,
        }
    }

    fn range(self, (a, b): (f64, f64)) -> AngleRange {
        match self {
            RangeForm::InOrder => AngleRange::Limited { min: a, max: b },
            RangeForm::Swapped => AngleRange::Limited { min: b, max: a },
            RangeForm::Free => AngleRange::Free,
        }
    }
}

impl Default for AxisSet {
    fn default() -> AxisSet {
        AxisSet {
            len: 0,
            axes: [Axis::X; 3],
            forms: [RangeForm::Free; 3],
            written: [(0.0, 0.0); 3],
        }
    }
}

impl PartialEq for AxisSet {
    fn eq(&self, other: &AxisSet) -> bool {
        self.iter().eq(other.iter())
    }
}

impl fmt::Debug for AxisSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut axes: [Option<AxisDecl>; 3] = [None; 3];
        for (slot, decl) in axes.iter_mut().zip(self.iter()) {
            *slot = Some(decl);
        }
        f.debug_struct("AxisSet")
            .field("len", &self.len)
            .field("axes", &axes)
            .finish()
    }
}

impl AxisSet {
    /// Adds an axis; returns `false` (and adds nothing) if it is already there, if the set is
    /// full, or if the range is neither `Free` nor limited by the written bounds.
    pub fn push(&mut self, decl: AxisDecl) -> bool {
        if self.get(decl.axis).is_some() || self.len == 3 {
            return false;
        }
        let Some(form) = RangeForm::of(decl.written, decl.range) else {
            return false;
        };
        let i = self.len as usize;
        self.axes[i] = decl.axis;
        self.forms[i] = form;
        self.written[i] = decl.written;
        self.len += 1;
        true
    }

    /// Adds an axis whose range is [`AngleRange::from_bounds`] of the bounds as written, for a
    /// caller that has checked that the axis is new and the set not full.
    pub(crate) fn push_bounds(&mut self, axis: Axis, (a, b): (f64, f64)) {
        debug_assert!(self.len < 3 && self.get(axis).is_none());
        let form = match AngleRange::from_bounds(a, b) {
            AngleRange::Free => RangeForm::Free,
            // `from_bounds` puts the smaller first: unless `a <= b`, the bounds swapped.
            AngleRange::Limited { .. } if a <= b => RangeForm::InOrder,
            AngleRange::Limited { .. } => RangeForm::Swapped,
        };
        let i = self.len as usize;
        self.axes[i] = axis;
        self.forms[i] = form;
        self.written[i] = (a, b);
        self.len += 1;
    }

    pub fn get(&self, axis: Axis) -> Option<AxisDecl> {
        self.iter().find(|d| d.axis == axis)
    }

    /// The axes, in declaration order.
    pub fn iter(&self) -> impl Iterator<Item = AxisDecl> + '_ {
        (0..self.len as usize).map(move |i| AxisDecl {
            axis: self.axes[i],
            written: self.written[i],
            range: self.forms[i].range(self.written[i]),
        })
    }

    pub fn len(&self) -> usize {
        self.len as usize
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// A figure: every placed joint, its place in the tree, its declaration and its initial
/// coordinates. Arrays are indexed by [`JointId`].
#[derive(Clone, Debug, Default)]
pub struct Figure {
    pub names: NameTable,
    pub parent: Vec<JointId>,
    /// The subtree of `j` is `j..subtree_end[j]`.
    pub subtree_end: Vec<JointId>,
    pub depth: Vec<u32>,
    /// Declared axes; empty for a rigid joint.
    pub axes: Vec<AxisSet>,
    /// Where the joint was declared, if it was (a declaration may list no axes: `spine: ;`).
    pub declared_at: Vec<Option<Span>>,
    /// Where the joint is placed in the description.
    pub placed_at: Vec<Span>,
    /// Initial coordinates; NaN until a coordinate file gives them.
    pub positions: Vec<[f64; 3]>,
    /// The coordinate line of each joint, once applied.
    pub coords_at: Vec<Option<Span>>,
    /// Initial orientations of the joints' local axes, as unit quaternions `[x, y, z, w]`
    /// taking local to global coordinates (a coordinate line's `axis` clause). **Empty when
    /// every joint's axes are parallel to the global ones** (no clause, or only identities),
    /// which is most figures, so they cost nothing; otherwise one per joint, the identity for
    /// joints without a clause. Read it through [`Figure::orientation`].
    pub orientations: Vec<[f64; 4]>,
    /// Declared joints the description never places, with their axes.
    pub unplaced: Vec<UnplacedJoint>,
}

/// A declaration whose joint is not in the tree.
#[derive(Clone, Debug, PartialEq)]
pub struct UnplacedJoint {
    pub name: String,
    pub axes: AxisSet,
    pub declared_at: Span,
}

impl Figure {
    pub fn len(&self) -> usize {
        self.parent.len()
    }

    pub fn is_empty(&self) -> bool {
        self.parent.is_empty()
    }

    /// The top joint (`body` in a correct skeleton).
    pub fn root(&self) -> Option<JointId> {
        (!self.is_empty()).then_some(0)
    }

    pub fn name(&self, joint: JointId) -> &str {
        self.names.get(joint)
    }

    /// The joint of that name (the first placement, if it was placed twice).
    pub fn joint(&self, name: &str) -> Option<JointId> {
        self.names.lookup(name)
    }

    pub fn parent(&self, joint: JointId) -> Option<JointId> {
        let p = self.parent[joint as usize];
        (p != NO_PARENT).then_some(p)
    }

    /// A rigid joint declares no axes (or is not declared at all).
    pub fn is_rigid(&self, joint: JointId) -> bool {
        self.axes[joint as usize].is_empty()
    }

    /// The joint and all its descendants, as an id range.
    pub fn subtree(&self, joint: JointId) -> std::ops::Range<JointId> {
        joint..self.subtree_end[joint as usize]
    }

    /// The direct dependents of a joint, in source order.
    pub fn children(&self, joint: JointId) -> Children<'_> {
        Children {
            figure: self,
            next: joint + 1,
            end: self.subtree_end[joint as usize],
        }
    }

    /// `true` when a coordinate file gave every joint a position.
    pub fn has_positions(&self) -> bool {
        !self.is_empty() && self.coords_at.iter().all(Option::is_some)
    }

    /// The initial orientation of a joint's local axes, `[x, y, z, w]`: the unit quaternion
    /// taking its local axes to global ones (its columns as a matrix are the local x, y and z
    /// axes), the identity unless its coordinate line has an `axis` clause.
    pub fn orientation(&self, joint: JointId) -> [f64; 4] {
        self.orientations
            .get(joint as usize)
            .copied()
            .unwrap_or([0.0, 0.0, 0.0, 1.0])
    }

    /// Whether some joint's local axes are not parallel to the global ones initially.
    pub fn has_orientations(&self) -> bool {
        !self.orientations.is_empty()
    }

    /// The length of the segment from the joint's parent to it, when both have positions.
    pub fn segment_length(&self, joint: JointId) -> Option<f64> {
        let parent = self.parent(joint)?;
        let [a, b] = [
            self.positions[parent as usize],
            self.positions[joint as usize],
        ];
        let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        d.is_finite().then_some(d)
    }

    /// The paper's binary transformation tree (its Figure 3).
    pub fn binary_tree(&self) -> BinaryTree {
        BinaryTree::of(self)
    }

    /// An empty figure with room for `joints` joints whose names total `name_bytes` bytes, so
    /// that building a big figure does not reallocate (and copy) its arrays as they grow. Its
    /// names have no lookup index until the checker gives it one.
    pub(crate) fn with_capacity(joints: usize, name_bytes: usize) -> Figure {
        Figure {
            names: NameTable::unindexed_with_capacity(joints, name_bytes),
            parent: Vec::with_capacity(joints),
            subtree_end: Vec::with_capacity(joints),
            depth: Vec::with_capacity(joints),
            axes: Vec::with_capacity(joints),
            declared_at: Vec::with_capacity(joints),
            placed_at: Vec::with_capacity(joints),
            positions: Vec::with_capacity(joints),
            coords_at: Vec::with_capacity(joints),
            orientations: Vec::new(),
            unplaced: Vec::new(),
        }
    }

    /// Appends a joint, with its axes and the place of its declaration if it has one. The
    /// name is not indexed: the checker indexes all names at the end. Returns the new joint.
    #[inline]
    pub(crate) fn push_joint(
        &mut self,
        name: &str,
        parent: JointId,
        placed_at: Span,
        declared_at: Option<Span>,
        axes: AxisSet,
    ) -> JointId {
        let id = self.parent.len() as JointId;
        self.names.push_unindexed(name);
        let depth = if parent == NO_PARENT {
            0
        } else {
            self.depth[parent as usize] + 1
        };
        self.parent.push(parent);
        self.subtree_end.push(id + 1);
        self.depth.push(depth);
        self.axes.push(axes);
        self.declared_at.push(declared_at);
        self.placed_at.push(placed_at);
        self.positions.push([f64::NAN; 3]);
        self.coords_at.push(None);
        id
    }

    /// Computes `subtree_end` from `parent`, children before parents (pre-order reversed).
    pub(crate) fn finish_subtrees(&mut self) {
        for j in (0..self.len()).rev() {
            let p = self.parent[j];
            if p != NO_PARENT {
                let end = self.subtree_end[j];
                let pe = &mut self.subtree_end[p as usize];
                *pe = (*pe).max(end);
            }
        }
    }
}

/// Iterator over a joint's direct dependents.
pub struct Children<'a> {
    figure: &'a Figure,
    next: JointId,
    end: JointId,
}

impl Iterator for Children<'_> {
    type Item = JointId;
    fn next(&mut self) -> Option<JointId> {
        if self.next >= self.end {
            return None;
        }
        let child = self.next;
        self.next = self.figure.subtree_end[child as usize];
        Some(child)
    }
}

/// A node of the binary transformation tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinaryNode {
    Joint(JointId),
    /// An extra node the parser inserts at a compound joint with more than two dependents,
    /// so that every node has at most two children. It sits at the joint's position and
    /// carries no rotation of its own.
    Extra {
        at: JointId,
    },
}

/// The paper's binary transformation tree: a node per joint, plus extra nodes where a joint
/// has more than two dependents. A joint with dependents `d1 … dn` (n > 2) gets `d1` as its
/// left child and an extra node as its right; that extra node has `d2` on the left and the
/// next extra node on the right, and so on, the last holding `dn-1` and `dn` (n − 2 extra
/// nodes in all).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BinaryTree {
    pub nodes: Vec<BinaryNode>,
    pub left: Vec<Option<u32>>,
    pub right: Vec<Option<u32>>,
}

impl BinaryTree {
    fn of(figure: &Figure) -> BinaryTree {
        let mut tree = BinaryTree::default();
        if figure.is_empty() {
            return tree;
        }
        // Joint j is binary node j; extra nodes follow the joints.
        for j in 0..figure.len() as u32 {
            tree.nodes.push(BinaryNode::Joint(j));
        }
        tree.left = vec![None; figure.len()];
        tree.right = vec![None; figure.len()];
        let mut children = Vec::new();
        for j in 0..figure.len() as u32 {
            children.clear();
            children.extend(figure.children(j));
            let mut node = j;
            let mut rest = &children[..];
            loop {
                match rest {
                    [] => break,
                    [only] => {
                        tree.left[node as usize] = Some(*only);
                        break;
                    }
                    [a, b] => {
                        tree.left[node as usize] = Some(*a);
                        tree.right[node as usize] = Some(*b);
                        break;
                    }
                    [a, tail @ ..] => {
                        let extra = tree.nodes.len() as u32;
                        tree.nodes.push(BinaryNode::Extra { at: j });
                        tree.left.push(None);
                        tree.right.push(None);
                        tree.left[node as usize] = Some(*a);
                        tree.right[node as usize] = Some(extra);
                        node = extra;
                        rest = tail;
                    }
                }
            }
        }
        tree
    }

    /// How many extra nodes were inserted.
    pub fn extra_count(&self) -> usize {
        self.nodes
            .iter()
            .filter(|n| matches!(n, BinaryNode::Extra { .. }))
            .count()
    }
}
