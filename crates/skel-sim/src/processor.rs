//! The movement processor: the figure's current state and the single primitive that writes
//! it, [`Processor::bend`].
//!
//! State, per joint, in flat arrays indexed by [`JointId`] (pre-order, so a subtree is a
//! contiguous range): the current position, the current local axes (a unit quaternion
//! taking local to global coordinates; initially the identity, parallel to the global axes)
//! and the current angles about the declared axes. Nothing but `bend`, [`Processor::reset`]
//! and [`Processor::restore`] writes them.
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

/// The largest turn about an undeclared axis that counts as none, in degrees: rounding, not
/// motion.
pub const UNDECLARED_TOLERANCE: f64 = 1e-6;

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
    /// The figure has no coordinates for some joint.
    NoCoordinates,
}

/// A pose: every joint's position, axes and angles.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    pub positions: Vec<DVec3>,
    /// Local to global rotation of each joint's axes.
    pub frames: Vec<DQuat>,
    /// Angles about the declared axes, in declaration order, in degrees.
    pub angles: Vec<[f64; 3]>,
}

/// The movement processor for one figure.
#[derive(Clone, Debug)]
pub struct Processor {
    figure: Figure,
    /// Whether a joint has no dependents (a heel, a toe tip): it carries no segment of its
    /// own, so it may roll freely when it is a pivot.
    leaf: Vec<bool>,
    /// Each joint's offset from its parent in the parent's local axes: constant, since a
    /// segment is rigid, except below the top node (which is not a bone).
    offsets: Vec<DVec3>,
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
    /// which has no (finite) position.
    pub fn new(figure: Figure) -> Result<Processor, Refusal> {
        let n = figure.len();
        if n == 0
            || figure
                .positions
                .iter()
                .any(|p| !p.iter().all(|c| c.is_finite()))
        {
            return Err(Refusal::NoCoordinates);
        }
        let positions: Vec<DVec3> = figure.positions.iter().map(|&p| DVec3::from(p)).collect();
        let mut leaf = vec![true; n];
        let mut offsets = vec![DVec3::ZERO; n];
        for j in 0..n {
            let p = figure.parent[j];
            if p != NO_PARENT {
                leaf[p as usize] = false;
                offsets[j] = positions[j] - positions[p as usize];
            }
        }
        let (lo, hi) = positions.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let size = (hi - lo).length().max(1e-3);
        let initial = Pose {
            positions,
            frames: vec![DQuat::IDENTITY; n],
            angles: vec![[0.0; 3]; n],
        };
        Ok(Processor {
            figure,
            leaf,
            offsets,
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
        let relative = turned.inverse() * self.pose.frames[pu];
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
            let parent = self.figure.parent[pu] as usize;
            let relative = self.pose.frames[parent].inverse() * self.pose.frames[pu];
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
    /// of the top node keep theirs: that link is not a bone). Every [`REPAIR_EVERY`]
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
