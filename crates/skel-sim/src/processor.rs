//! The movement processor: the figure's current state and the single primitive that writes
//! it, [`Processor::bend`].
//!
//! State, per joint, in flat arrays indexed by [`JointId`] (pre-order, so a subtree is a
//! contiguous range): the current position, the current local axes (a unit quaternion
//! taking local to global coordinates; initially the figure's initial orientation — the
//! coordinate file's `axis` clause — or the identity, parallel to the global axes) and the
//! current angles about the declared axes. Nothing but `bend`, [`Processor::set_angles`],
//! [`Processor::reset`] and [`Processor::restore`] writes them.
//!
//! The other direction, forward kinematics, sets a whole pose from joint angles:
//! [`Processor::pose_from_angles`] (into a caller's [`Pose`], reusing its memory) and
//! [`Processor::set_angles`]. It agrees with bends: a pose reached by bends is the pose its
//! angles give (`crates/skel-sim/tests/fk.rs` checks it on random bend sequences).
//!
//! A request turns the joint `J` by `θ` about one of its declared axes, about a centre:
//! - a **bend** (no pivots): `J`'s subtree turns about `J`'s position;
//! - a **pivot** (pivot joints, proper descendants of `J`): `J`'s subtree except the pivots'
//!   subtrees turns about the pivots, which stay still. Several pivots must lie on the axis.
//!
//! Every visited joint's position and axes go through the same rigid motion (translate to
//! the centre, rotate, translate back) in one loop over each contiguous range that is not
//! skipped: the paper's partial traversal. `docs/movement.md` has the semantics, with
//! diagrams.

use crate::rotation::{self, Decomposed};
use glam::{DMat3, DQuat, DVec3};
use skel_model::{AngleRange, Axis, AxisSet, Figure, JointId, NO_PARENT};

/// How many requests pass between two repairs of rounding drift (see [`Processor::repair`]).
const REPAIR_EVERY: u32 = 1024;

pub use skel_frames::rotation::UNDECLARED_TOLERANCE;
pub use skel_frames::Pose;

/// A request to the primitive: turn `joint` by `degrees` about its declared `axis`, about
/// itself (`about` empty: a bend) or about the pivot joints `about` (a pivot).
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    pub joint: JointId,
    pub about: Vec<JointId>,
    pub axis: Axis,
    pub degrees: f64,
}

impl Request {
    pub fn bend(joint: JointId, axis: Axis, degrees: f64) -> Request {
        Request {
            joint,
            about: Vec::new(),
            axis,
            degrees,
        }
    }

    pub fn pivot(joint: JointId, about: &[JointId], axis: Axis, degrees: f64) -> Request {
        Request {
            joint,
            about: about.to_vec(),
            axis,
            degrees,
        }
    }

    pub fn is_pivot(&self) -> bool {
        !self.about.is_empty()
    }
}

/// The constraint that shortened a request.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    pub joint: JointId,
    pub kind: LimitKind,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LimitKind {
    /// The joint's angle about a declared axis reached a bound of its range.
    Range { axis: Axis, bound: f64 },
    /// The joint would have turned about an axis it does not declare.
    Undeclared,
}

/// What a request did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// The angle turned, in degrees: the request's, or less when a constraint shortened it.
    pub applied: f64,
    /// The constraint that shortened it, if one did.
    pub limit: Option<Limit>,
}

impl Outcome {
    pub fn shortened(&self) -> bool {
        self.limit.is_some()
    }
}

/// Why a request was refused (and nothing moved).
#[derive(Clone, Debug, PartialEq)]
pub enum Refusal {
    /// The joint does not declare that axis (a rigid joint declares none).
    UndeclaredAxis { joint: JointId, axis: Axis },
    /// A pivot joint is not a proper descendant of the joint: not a distal endpoint.
    NotDistal { joint: JointId, pivot: JointId },
    /// A second pivot is not on the axis through the first: turning about both at once would
    /// tear the segment to one of them.
    OffAxis {
        pivot: JointId,
        first: JointId,
        distance: f64,
    },
    /// The joint would move away from its parent, which stays still (a local pivot of a
    /// joint below the top level): the segment would stretch. A global pivot of `body`
    /// about the same joints moves the whole figure instead.
    Detaches {
        joint: JointId,
        parent: JointId,
        distance: f64,
    },
    /// The angle is not a finite number.
    NotFinite,
    /// The figure has no coordinates for some joint: a finite position, and an orientation
    /// that is a finite, non-zero quaternion (a checked figure's always is).
    NoCoordinates,
}

/// What forward kinematics found wrong with the angles it was given. It never clamps or
/// refuses (imported motion may go beyond a declared range): it reports, so that a caller
/// can warn.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FkReport {
    /// Every angle outside its axis's range, not finite, or about an undeclared slot, in
    /// joint order.
    pub issues: Vec<AngleIssue>,
    /// How many joints had no angles given (the slice was shorter than the figure): they
    /// were given zero angles.
    pub missing_joints: usize,
    /// How many entries past the figure's last joint were ignored.
    pub extra_joints: usize,
    /// How many links ([`Processor::pose_from_angles_and_links_into`]) were ignored: not a
    /// dependent of the top node, not finite, or out of joint order.
    pub ignored_links: usize,
}

impl FkReport {
    /// No angle out of range, none ignored, one entry per joint.
    pub fn is_clean(&self) -> bool {
        self.issues.is_empty()
            && self.missing_joints == 0
            && self.extra_joints == 0
            && self.ignored_links == 0
    }

    fn clear(&mut self) {
        self.issues.clear();
        self.missing_joints = 0;
        self.extra_joints = 0;
        self.ignored_links = 0;
    }
}

/// One angle that forward kinematics reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngleIssue {
    pub joint: JointId,
    /// The slot in the joint's angles (declaration order).
    pub slot: usize,
    /// The angle given, in degrees.
    pub degrees: f64,
    pub kind: AngleIssueKind,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AngleIssueKind {
    /// Beyond the bound of the declared axis's range, by `degrees - bound`; applied anyway.
    OutOfRange { axis: Axis, bound: f64 },
    /// A non-zero angle in a slot past the joint's declared axes: ignored (taken as 0).
    Undeclared,
    /// NaN or infinite: taken as 0.
    NotFinite,
}

impl AngleIssue {
    /// How far beyond its bound an out-of-range angle is, in degrees (0 for other issues).
    pub fn excess(&self) -> f64 {
        match self.kind {
            AngleIssueKind::OutOfRange { bound, .. } => (self.degrees - bound).abs(),
            _ => 0.0,
        }
    }
}

/// The movement processor for one figure.
#[derive(Clone, Debug)]
pub struct Processor {
    figure: Figure,
    /// Whether a joint has no dependents (a heel, a toe tip): it carries no segment of its
    /// own, so it may roll freely when it is a pivot.
    leaf: Vec<bool>,
    /// Each joint's offset from its parent in the parent's initial local axes: constant,
    /// since a segment is rigid, except below the top node (which is not a bone) after a
    /// pivot.
    offsets: Vec<DVec3>,
    /// Each joint's initial frame relative to its parent's initial frame, `O_p⁻¹ · O_j`
    /// (the top node's: its initial frame), and its inverse: a joint's angles describe its
    /// rotation relative to this.
    rest: Vec<DQuat>,
    rest_inverse: Vec<DQuat>,
    /// Each joint's declared axes and ranges, flat for the forward-kinematics loop.
    fk_axes: Vec<FkAxes>,
    initial: Pose,
    pose: Pose,
    /// Distances below this count as zero (a billionth of the figure's size).
    tolerance: f64,
    since_repair: u32,
    /// Scratch for the sorted, de-nested pivots of a request.
    pivots: Vec<JointId>,
}

impl Processor {
    /// A processor for a checked figure with coordinates. Refuses a figure some joint of
    /// which has no (finite) position, or an orientation that is no rotation (not finite, or
    /// zero: only a figure built by hand can have one).
    pub fn new(figure: Figure) -> Result<Processor, Refusal> {
        let n = figure.len();
        let no_rotation = |q: &[f64; 4]| {
            !q.iter().all(|c| c.is_finite()) || q.iter().map(|c| c * c).sum::<f64>() < 1e-12
        };
        if n == 0
            || figure
                .positions
                .iter()
                .any(|p| !p.iter().all(|c| c.is_finite()))
            || figure.orientations.iter().any(no_rotation)
        {
            return Err(Refusal::NoCoordinates);
        }
        let positions: Vec<DVec3> = figure.positions.iter().map(|&p| DVec3::from(p)).collect();
        let frames: Vec<DQuat> = (0..n as JointId)
            .map(|j| DQuat::from_array(figure.orientation(j)).normalize())
            .collect();
        let mut leaf = vec![true; n];
        let mut offsets = vec![DVec3::ZERO; n];
        let mut rest = frames.clone();
        for j in 0..n {
            let p = figure.parent[j];
            if p != NO_PARENT {
                let pu = p as usize;
                leaf[pu] = false;
                let to_parent = frames[pu].inverse();
                offsets[j] = to_parent * (positions[j] - positions[pu]);
                rest[j] = (to_parent * frames[j]).normalize();
            }
        }
        let rest_inverse = rest.iter().map(|q| q.inverse()).collect();
        let fk_axes = figure
            .axes
            .iter()
            .zip(&rest)
            .map(|(set, &rest)| FkAxes::of(set, rest == DQuat::IDENTITY))
            .collect();
        let (lo, hi) = positions.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let size = (hi - lo).length().max(1e-3);
        let initial = Pose {
            positions,
            frames,
            angles: vec![[0.0; 3]; n],
        };
        Ok(Processor {
            figure,
            leaf,
            offsets,
            rest,
            rest_inverse,
            fk_axes,
            pose: initial.clone(),
            initial,
            tolerance: size * 1e-9,
            since_repair: 0,
            pivots: Vec::new(),
        })
    }

    pub fn figure(&self) -> &Figure {
        &self.figure
    }

    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    pub fn initial_pose(&self) -> &Pose {
        &self.initial
    }

    pub fn position(&self, joint: JointId) -> DVec3 {
        self.pose.positions[joint as usize]
    }

    /// The joint's current local axes (x, y, z) in global coordinates.
    pub fn axes(&self, joint: JointId) -> [DVec3; 3] {
        let q = self.pose.frames[joint as usize];
        [q * DVec3::X, q * DVec3::Y, q * DVec3::Z]
    }

    /// The joint's current angles about its declared axes, in declaration order.
    pub fn angles(&self, joint: JointId) -> &[f64] {
        let n = self.figure.axes[joint as usize].len();
        &self.pose.angles[joint as usize][..n]
    }

    pub fn is_leaf(&self, joint: JointId) -> bool {
        self.leaf[joint as usize]
    }

    /// Back to the initial pose.
    pub fn reset(&mut self) {
        self.pose.clone_from(&self.initial);
        self.since_repair = 0;
    }

    /// Sets a pose saved earlier from this processor (for undo).
    pub fn restore(&mut self, pose: &Pose) {
        debug_assert_eq!(pose.positions.len(), self.figure.len());
        self.pose.clone_from(pose);
    }

    /// A joint's rotation in `pose` relative to its initial frame carried by its parent:
    /// `R = R_a1(θ1) · R_a2(θ2) · R_a3(θ3)` for its angles, whatever its initial
    /// orientation (`(O_p⁻¹ O_j)⁻¹ · F_p⁻¹ · F_j` for frames `F` and initial frames `O`).
    /// [`rotation::decompose`] of it gives the joint's angles.
    pub fn relative_rotation(&self, pose: &Pose, joint: JointId) -> DQuat {
        let j = joint as usize;
        let p = self.figure.parent[j];
        let parent = if p == NO_PARENT {
            DQuat::IDENTITY
        } else {
            pose.frames[p as usize]
        };
        self.rest_inverse[j] * parent.inverse() * pose.frames[j]
    }

    /// Forward kinematics: the pose that `angles` (per joint in pre-order, about its declared
    /// axes in declaration order, in degrees, as [`Pose::angles`]) give, with the top node
    /// at `body_position`, written into `out` (whose buffers are reused: no allocation once
    /// they have the figure's size).
    ///
    /// The semantics are the bends': a joint's rotation relative to its initial frame
    /// (carried by its parent) is `R_a1(θ1) · R_a2(θ2) · R_a3(θ3)` in its initial local
    /// axes; it turns the joint's whole subtree about the joint's position; the top node's
    /// angles turn the whole figure about it, and `body_position` translates everything.
    /// Joints keep their initial offsets from their parents; a pose a pivot of `body`
    /// reached, which moves the top node's dependents apart, needs their links too:
    /// [`Processor::pose_from_angles_and_links_into`].
    ///
    /// Angles beyond a declared range are applied, not clamped, and reported; non-finite
    /// angles and non-zero angles past a joint's declared axes are taken as 0 and reported.
    /// One pass in pre-order, parent before child.
    pub fn pose_from_angles(
        &self,
        body_position: DVec3,
        angles: &[[f64; 3]],
        out: &mut Pose,
    ) -> FkReport {
        let mut report = FkReport::default();
        self.pose_from_angles_into(body_position, angles, out, &mut report);
        report
    }

    /// [`Processor::pose_from_angles`] with the report written into `report` (cleared
    /// first), so that a caller playing thousands of frames allocates nothing per frame even
    /// when angles go out of range.
    pub fn pose_from_angles_into(
        &self,
        body_position: DVec3,
        angles: &[[f64; 3]],
        out: &mut Pose,
        report: &mut FkReport,
    ) {
        self.pose_from_angles_and_links_into(body_position, &[], angles, out, report);
    }

    /// [`Processor::pose_from_angles_into`] for a pose in which some dependents of the top
    /// node stand apart from where they started. The top node's links are not bones (a
    /// pivot of the pelvis about a hip moves the pelvis relative to `body`), so a pose is
    /// the angles *and* those links: `links` gives, for such a dependent, its offset from the
    /// top node in the top node's turned axes as they were globally in the initial pose
    /// (`F_body · O_body⁻¹`; BVH's sense of a position channel), in joint order. A dependent
    /// without a link keeps its initial offset. Links that are not for a dependent of the top
    /// node, not finite, or out of joint order are ignored and counted in the report.
    pub fn pose_from_angles_and_links_into(
        &self,
        body_position: DVec3,
        links: &[(JointId, DVec3)],
        angles: &[[f64; 3]],
        out: &mut Pose,
        report: &mut FkReport,
    ) {
        report.clear();
        let mut next_link = 0;
        let top_rest_inverse = self
            .initial
            .frames
            .first()
            .map_or(DQuat::IDENTITY, |q| q.inverse());
        let n = self.figure.len();
        report.missing_joints = n.saturating_sub(angles.len());
        report.extra_joints = angles.len().saturating_sub(n);
        out.positions.resize(n, DVec3::ZERO);
        out.frames.resize(n, DQuat::IDENTITY);
        out.angles.resize(n, [0.0; 3]);
        let parent = &self.figure.parent[..n];
        let offsets = &self.offsets[..n];
        let rest = &self.rest[..n];
        let fk_axes = &self.fk_axes[..n];
        let initial = &self.initial;
        for j in 0..n {
            let given = angles.get(j).copied().unwrap_or([0.0; 3]);
            let axes = &fk_axes[j];
            let mut used = [0.0; 3];
            for (slot, &value) in given.iter().enumerate() {
                if slot >= axes.len as usize {
                    if value != 0.0 {
                        self.report_angle(report, j, slot, value);
                    }
                    continue;
                }
                if !value.is_finite() {
                    self.report_angle(report, j, slot, value);
                    continue;
                }
                if value < axes.min[slot] || value > axes.max[slot] {
                    self.report_angle(report, j, slot, value);
                }
                used[slot] = value;
            }
            out.angles[j] = used;
            let p = parent[j];
            let mut link = None;
            while let Some(&(joint, offset)) = links.get(next_link) {
                if joint as usize > j {
                    break;
                }
                next_link += 1;
                let valid = joint as usize == j
                    && p != NO_PARENT
                    && parent[p as usize] == NO_PARENT
                    && offset.is_finite();
                if valid {
                    link = Some(offset);
                } else {
                    report.ignored_links += 1;
                }
            }
            let (position, parent_frame) = if p == NO_PARENT {
                (body_position, DQuat::IDENTITY)
            } else if let Some(offset) = link {
                let parent_frame = out.frames[p as usize];
                let turned = parent_frame * top_rest_inverse;
                (out.positions[p as usize] + turned * offset, parent_frame)
            } else {
                let pu = p as usize;
                // A joint that does not turn, on a parent exactly where it starts, is exactly
                // where it starts: copied, so that zero angles give the initial pose to the
                // bit (`P_p + (P_j - P_p)` need not round to `P_j`).
                if used == [0.0; 3]
                    && out.positions[pu] == initial.positions[pu]
                    && out.frames[pu] == initial.frames[pu]
                {
                    out.positions[j] = initial.positions[j];
                    out.frames[j] = initial.frames[j];
                    continue;
                }
                let parent_frame = out.frames[pu];
                (out.positions[pu] + parent_frame * offsets[j], parent_frame)
            };
            // F_j = F_p · (O_p⁻¹ O_j) · R_a1(θ1) · R_a2(θ2) · R_a3(θ3).
            let mut frame = if axes.rest_is_identity {
                parent_frame
            } else {
                parent_frame * rest[j]
            };
            for (&axis, &degrees) in axes.axis.iter().zip(&used).take(axes.len as usize) {
                if degrees != 0.0 {
                    frame = turn(frame, axis, degrees);
                }
            }
            out.positions[j] = position;
            out.frames[j] = frame;
        }
        report.ignored_links += links.len() - next_link;
    }

    /// Sets the whole pose from joint angles: [`Processor::pose_from_angles`] into the
    /// processor's pose, from which bends then continue.
    pub fn set_angles(&mut self, body_position: DVec3, angles: &[[f64; 3]]) -> FkReport {
        let mut pose = std::mem::take(&mut self.pose);
        let report = self.pose_from_angles(body_position, angles, &mut pose);
        self.pose = pose;
        self.since_repair = 0;
        report
    }

    #[cold]
    fn report_angle(&self, report: &mut FkReport, j: usize, slot: usize, degrees: f64) {
        let decl = self.figure.axes[j].iter().nth(slot);
        let kind = match decl {
            None => AngleIssueKind::Undeclared,
            Some(_) if !degrees.is_finite() => AngleIssueKind::NotFinite,
            Some(decl) => match decl.range {
                AngleRange::Limited { min, max } => AngleIssueKind::OutOfRange {
                    axis: decl.axis,
                    bound: if degrees > max { max } else { min },
                },
                AngleRange::Free => return,
            },
        };
        report.issues.push(AngleIssue {
            joint: j as JointId,
            slot,
            degrees,
            kind,
        });
    }

    /// The global direction of `axis` of `joint`: its current local axis, carried like a
    /// gimbal — each declared axis by the rotations about the axes declared before it, so
    /// the last declared axis (and a hinge's only axis) is exactly the joint's current local
    /// axis, and turning about one axis changes that angle alone.
    fn turning_axis(&self, joint: JointId, slot: usize, axis: Axis) -> DVec3 {
        let j = joint as usize;
        let axes = &self.figure.axes[j];
        // frame_J · (R_a(k+1)(θ(k+1)) ⋯ R_an(θn))⁻¹ · e_a
        let mut later = DQuat::IDENTITY;
        for (i, decl) in axes.iter().enumerate().skip(slot + 1) {
            later *= rotation::about(decl.axis, self.pose.angles[j][i]);
        }
        (self.pose.frames[j] * later.inverse() * rotation::unit(axis)).normalize()
    }

    /// The single write primitive. Checks the request, shortens it to the largest angle that
    /// keeps every constraint of the joints it changes (the joint, and the pivots, whose
    /// parents move), and moves the figure.
    pub fn bend(&mut self, request: &Request) -> Result<Outcome, Refusal> {
        let j = request.joint;
        let ju = j as usize;
        let axes = self.figure.axes[ju];
        let Some(slot) = axes.iter().position(|d| d.axis == request.axis) else {
            return Err(Refusal::UndeclaredAxis {
                joint: j,
                axis: request.axis,
            });
        };
        if !request.degrees.is_finite() {
            return Err(Refusal::NotFinite);
        }
        self.collect_pivots(request)?;
        let u = self.turning_axis(j, slot, request.axis);
        let centre = match self.pivots.first() {
            None => self.pose.positions[ju],
            Some(&p) => self.pose.positions[p as usize],
        };
        // Every pivot on the axis through the first.
        for &p in self.pivots.iter().skip(1) {
            let distance = (self.pose.positions[p as usize] - centre).cross(u).length();
            if distance > self.tolerance {
                return Err(Refusal::OffAxis {
                    pivot: p,
                    first: self.pivots[0],
                    distance,
                });
            }
        }
        // A pivot moves the joint itself: its segment to a parent that stays still would
        // stretch, unless that parent is the top node (a reference point, not a bone) or
        // the joint lies on the axis.
        if !self.pivots.is_empty() {
            let parent = self.figure.parent[ju];
            if parent != NO_PARENT && self.figure.parent[parent as usize] != NO_PARENT {
                let distance = (self.pose.positions[ju] - centre).cross(u).length();
                if distance > self.tolerance {
                    return Err(Refusal::Detaches {
                        joint: j,
                        parent,
                        distance,
                    });
                }
            }
        }

        let (applied, limit) = self.allowed_angle(j, slot, &axes, u, request.degrees);
        if applied != 0.0 {
            self.apply(j, slot, u, centre, applied);
        }
        Ok(Outcome { applied, limit })
    }

    /// Sorts the request's pivots into `self.pivots`, dropping duplicates and pivots inside
    /// another pivot's subtree (which stays still anyway).
    fn collect_pivots(&mut self, request: &Request) -> Result<(), Refusal> {
        self.pivots.clear();
        let j = request.joint;
        let end = self.figure.subtree_end[j as usize];
        for &p in &request.about {
            if p <= j || p >= end {
                return Err(Refusal::NotDistal { joint: j, pivot: p });
            }
            self.pivots.push(p);
        }
        // The first pivot as written is the centre; keep it first.
        let first = self.pivots.first().copied();
        self.pivots.sort_unstable();
        self.pivots.dedup();
        let mut kept = 0;
        let mut covered_to = 0;
        for i in 0..self.pivots.len() {
            let p = self.pivots[i];
            if p >= covered_to {
                self.pivots[kept] = p;
                kept += 1;
                covered_to = self.figure.subtree_end[p as usize];
            }
        }
        self.pivots.truncate(kept);
        if let Some(first) = first {
            if let Some(i) = self.pivots.iter().position(|&p| p == first) {
                self.pivots.swap(0, i);
            }
        }
        Ok(())
    }

    /// The largest part of `degrees` (same sign) that keeps the constraints of the joint and
    /// of every pivot that is not a leaf, and the constraint that stopped it.
    fn allowed_angle(
        &self,
        j: JointId,
        slot: usize,
        axes: &AxisSet,
        u: DVec3,
        degrees: f64,
    ) -> (f64, Option<Limit>) {
        let decl = axes.iter().nth(slot).expect("slot of a declared axis");
        let current = self.pose.angles[j as usize][slot];
        let (mut allowed, mut limit) = (degrees, None);
        if let AngleRange::Limited { min, max } = decl.range {
            let clamped = clamp_move(current, degrees, min, max);
            if clamped != degrees {
                allowed = clamped;
                let bound = if degrees > 0.0 { max } else { min };
                limit = Some(Limit {
                    joint: j,
                    kind: LimitKind::Range {
                        axis: decl.axis,
                        bound,
                    },
                });
            }
        }
        // Pivots whose parent moves: their angles change with the parent's axes, in general
        // not linearly. Sample the motion finely enough not to step over a forbidden arc,
        // then bisect the first step that breaks a constraint.
        let checked: Vec<JointId> = self
            .pivots
            .iter()
            .copied()
            .filter(|&p| !self.leaf[p as usize])
            .collect();
        if checked.is_empty() || allowed == 0.0 {
            return (allowed, limit);
        }
        let start: Vec<Decomposed> = checked
            .iter()
            .map(|&p| self.pivot_angles(p, u, 0.0))
            .collect();
        let violation = |s: f64| -> Option<Limit> {
            for (i, &p) in checked.iter().enumerate() {
                let now = self.pivot_angles(p, u, s);
                if let Some(kind) = breaks(&self.figure.axes[p as usize], &start[i], &now) {
                    return Some(Limit { joint: p, kind });
                }
            }
            None
        };
        let step = checked
            .iter()
            .map(|&p| finest_step(&self.figure.axes[p as usize]))
            .fold(15.0, f64::min);
        let steps = (allowed.abs() / step).ceil().max(1.0) as u32;
        let mut good = 0.0;
        for i in 1..=steps {
            let s = allowed * f64::from(i) / f64::from(steps);
            if let Some(first_limit) = violation(s) {
                let (mut lo, mut hi, mut found) = (good, s, first_limit);
                for _ in 0..48 {
                    let mid = 0.5 * (lo + hi);
                    match violation(mid) {
                        Some(l) => {
                            hi = mid;
                            found = l;
                        }
                        None => lo = mid,
                    }
                }
                // A turn about an undeclared axis is forbidden outright: what the
                // bisection finds is the rounding tolerance, not a motion.
                if found.kind == LimitKind::Undeclared && lo.abs() < 10.0 * UNDECLARED_TOLERANCE {
                    lo = 0.0;
                }
                return (lo, Some(found));
            }
            good = s;
        }
        (allowed, limit)
    }

    /// A pivot's angles if its parent turned by `s` degrees more about `u`.
    fn pivot_angles(&self, p: JointId, u: DVec3, s: f64) -> Decomposed {
        let pu = p as usize;
        let parent = self.figure.parent[pu] as usize;
        let turned = DQuat::from_axis_angle(u, s.to_radians()) * self.pose.frames[parent];
        let relative = self.rest_inverse[pu] * turned.inverse() * self.pose.frames[pu];
        rotation::decompose(relative, &self.figure.axes[pu], self.pose.angles[pu])
    }

    /// Moves the figure: the partial traversal.
    fn apply(&mut self, j: JointId, slot: usize, u: DVec3, centre: DVec3, degrees: f64) {
        let radians = degrees.to_radians();
        let turn = DQuat::from_axis_angle(u, radians);
        let matrix = DMat3::from_quat(turn);
        let shift = centre - matrix * centre;
        let end = self.figure.subtree_end[j as usize];
        let mut from = j;
        // The ranges between the pivots' subtrees.
        for i in 0..=self.pivots.len() {
            let to = self.pivots.get(i).copied().unwrap_or(end);
            transform_range(
                &mut self.pose.positions[from as usize..to as usize],
                &mut self.pose.frames[from as usize..to as usize],
                matrix,
                shift,
                turn,
            );
            if let Some(&p) = self.pivots.get(i) {
                from = self.figure.subtree_end[p as usize];
            }
        }
        self.pose.angles[j as usize][slot] += degrees;
        for i in 0..self.pivots.len() {
            let p = self.pivots[i];
            let pu = p as usize;
            let relative = self.relative_rotation(&self.pose, p);
            let d = rotation::decompose(relative, &self.figure.axes[pu], self.pose.angles[pu]);
            self.pose.angles[pu] = d.angles;
        }
        self.since_repair += 1;
        if self.since_repair >= REPAIR_EVERY {
            self.repair();
        }
    }

    /// Removes rounding drift, so that segments keep their lengths and axes stay orthonormal
    /// however long the figure moves: renormalises every frame and rebuilds each position
    /// from its parent's along the segment's constant offset in the parent's axes (children
    /// of the top node keep theirs: that link is not a bone). Every `REPAIR_EVERY`
    /// requests; the correction is of the order of rounding, far below any tolerance.
    pub fn repair(&mut self) {
        self.since_repair = 0;
        for q in &mut self.pose.frames {
            *q = q.normalize();
        }
        let parent = &self.figure.parent;
        for j in 0..parent.len() {
            let p = parent[j];
            if p == NO_PARENT || parent[p as usize] == NO_PARENT {
                continue;
            }
            let pu = p as usize;
            self.pose.positions[j] =
                self.pose.positions[pu] + self.pose.frames[pu] * self.offsets[j];
        }
    }
}

/// A joint's declared axes for forward kinematics: indices 0, 1, 2 for x, y, z, and each
/// range's bounds (infinite for a free axis).
#[derive(Clone, Copy, Debug)]
struct FkAxes {
    axis: [u8; 3],
    len: u8,
    min: [f64; 3],
    max: [f64; 3],
    /// Whether the joint's initial frame relative to its parent's is exactly the identity
    /// (always, without `axis` clauses): a product saved.
    rest_is_identity: bool,
}

impl FkAxes {
    fn of(set: &AxisSet, rest_is_identity: bool) -> FkAxes {
        let mut axes = FkAxes {
            axis: [0; 3],
            len: set.len() as u8,
            rest_is_identity,
            min: [f64::NEG_INFINITY; 3],
            max: [f64::INFINITY; 3],
        };
        for (slot, decl) in set.iter().enumerate() {
            axes.axis[slot] = decl.axis.index() as u8;
            if let AngleRange::Limited { min, max } = decl.range {
                axes.min[slot] = min;
                axes.max[slot] = max;
            }
        }
        axes
    }
}

/// `q · R_a(degrees)` for the coordinate axis of index `axis` (0, 1, 2 for x, y, z): the
/// quaternion product with a rotation that has two non-zero components, in half the
/// multiplications of a general product.
#[inline(always)]
fn turn(q: DQuat, axis: u8, degrees: f64) -> DQuat {
    let (s, c) = rotation::sin_cos(degrees.to_radians() * 0.5);
    let DQuat { x, y, z, w } = q;
    match axis {
        0 => DQuat::from_xyzw(w * s + x * c, y * c + z * s, z * c - y * s, w * c - x * s),
        1 => DQuat::from_xyzw(x * c - z * s, w * s + y * c, x * s + z * c, w * c - y * s),
        _ => DQuat::from_xyzw(x * c + y * s, y * c - x * s, w * s + z * c, w * c - z * s),
    }
}

/// Rotates a contiguous run of joints: the hot loop.
#[inline]
fn transform_range(
    positions: &mut [DVec3],
    frames: &mut [DQuat],
    matrix: DMat3,
    shift: DVec3,
    turn: DQuat,
) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: this CPU has AVX2 (just checked), all that the function requires.
        unsafe { transform_range_avx2(positions, frames, matrix, shift, turn) };
        return;
    }
    transform_range_portable(positions, frames, matrix, shift, turn);
}

/// [`transform_range`] compiled for AVX2 (chosen at run time; the default x86-64 target has
/// only SSE2): four lanes instead of two, 1.5 to 2 times as fast. The same operations in the
/// same order and no fused multiply-add (AVX2 does not enable FMA, and Rust never contracts
/// `a * b + c`), so the same results to the last bit.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn transform_range_avx2(
    positions: &mut [DVec3],
    frames: &mut [DQuat],
    matrix: DMat3,
    shift: DVec3,
    turn: DQuat,
) {
    transform_range_portable(positions, frames, matrix, shift, turn);
}

/// The loop itself, inlined into both of [`transform_range`]'s versions.
#[inline(always)]
fn transform_range_portable(
    positions: &mut [DVec3],
    frames: &mut [DQuat],
    matrix: DMat3,
    shift: DVec3,
    turn: DQuat,
) {
    for (p, q) in positions.iter_mut().zip(frames.iter_mut()) {
        *p = matrix * *p + shift;
        *q = turn * *q;
    }
}

/// The part of a move by `degrees` from `current` that stays in `[min, max]`; from outside
/// the range, a move toward it is allowed up to the far bound and a move away not at all.
pub(crate) fn clamp_move(current: f64, degrees: f64, min: f64, max: f64) -> f64 {
    let target = current + degrees;
    if degrees > 0.0 {
        if current > max {
            0.0
        } else if target > max {
            max - current
        } else {
            degrees
        }
    } else if current < min {
        0.0
    } else if target < min {
        min - current
    } else {
        degrees
    }
}

/// Half the narrowest forbidden arc of a joint's ranges: a sampling step that cannot jump
/// over one.
fn finest_step(axes: &AxisSet) -> f64 {
    axes.iter()
        .filter_map(|d| match d.range {
            AngleRange::Limited { min, max } => Some(((360.0 - (max - min)) / 2.0).max(0.01)),
            AngleRange::Free => None,
        })
        .fold(f64::INFINITY, f64::min)
}

/// Whether a pivot's new angles break a constraint that its angles before the move kept (a
/// joint already outside a range may not go further out).
fn breaks(axes: &AxisSet, before: &Decomposed, now: &Decomposed) -> Option<LimitKind> {
    let excess = |d: &Decomposed, i: usize, range: AngleRange| match range {
        AngleRange::Limited { min, max } => (min - d.angles[i]).max(d.angles[i] - max).max(0.0),
        AngleRange::Free => 0.0,
    };
    for (i, decl) in axes.iter().enumerate() {
        if excess(now, i, decl.range) > excess(before, i, decl.range) + 1e-12 {
            let bound = match decl.range {
                AngleRange::Limited { min, max } => {
                    if now.angles[i] > max {
                        max
                    } else {
                        min
                    }
                }
                AngleRange::Free => unreachable!("a free axis has no excess"),
            };
            return Some(LimitKind::Range {
                axis: decl.axis,
                bound,
            });
        }
    }
    if now.undeclared > before.undeclared.max(UNDECLARED_TOLERANCE) {
        return Some(LimitKind::Undeclared);
    }
    None
}
