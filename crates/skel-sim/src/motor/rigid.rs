//! Moving through the processor without assuming anything of the figure's initial
//! orientations: a joint turned to a global rotation, and the whole figure moved rigidly.
//!
//! - [`Issuer::turn_to`] turns a joint so that its frame is `delta` applied to its initial
//!   frame: the rotation relative to its parent that this means, decomposed in the joint's
//!   declared axes, is issued as one bend per axis. So a motor program can ask for "the
//!   thigh pitched 20° about the leg's hinge" whatever the `axis` clauses say.
//! - [`Issuer::move_top_to`] moves the whole figure rigidly, the top node to a position and
//!   a frame. The processor has no translation: a bend of the top node turns the figure
//!   about the top node, and a pivot of it about a *leaf* (a joint with no dependents, so no
//!   orientation to keep and no angle to check) turns the whole figure about that leaf. A
//!   bend first brings the leaf to a point as far from the target as from the top node, a
//!   pivot about the leaf then carries the top node to the target, and a last bend turns
//!   the figure to the target frame about it.

use crate::processor::{Limit, Processor, Refusal, Request};
use crate::rotation;
use glam::{DQuat, DVec3};
use skel_model::{JointId, NO_PARENT};

/// Requests issued for a motor program: how many the processor shortened, and the first
/// constraint that did.
#[derive(Clone, Debug, Default)]
pub struct Issuer {
    pub shortened: u32,
    pub limit: Option<Limit>,
}

impl Issuer {
    /// Issues a request (nothing for a turn of zero), counting it if it was shortened.
    pub fn issue(
        &mut self,
        sim: &mut Processor,
        request: Request,
    ) -> Result<(), (Request, Refusal)> {
        if request.degrees.abs() < 1e-12 {
            return Ok(());
        }
        let outcome = sim.bend(&request).map_err(|r| (request.clone(), r))?;
        if let Some(limit) = outcome.limit {
            self.shortened += 1;
            self.limit.get_or_insert(limit);
        }
        Ok(())
    }

    /// Turns `joint` (by bends, or pivots about `about`) so that its global frame becomes
    /// `delta` times its initial frame; the part of the turn about axes it does not declare
    /// is left out.
    pub fn turn_to(
        &mut self,
        sim: &mut Processor,
        joint: JointId,
        about: &[JointId],
        delta: DQuat,
    ) -> Result<(), (Request, Refusal)> {
        let j = joint as usize;
        let initial = sim.initial_pose().frames[j];
        let p = sim.figure().parent[j];
        let (parent_now, parent_initial) = if p == NO_PARENT {
            (DQuat::IDENTITY, DQuat::IDENTITY)
        } else {
            (
                sim.pose().frames[p as usize],
                sim.initial_pose().frames[p as usize],
            )
        };
        // Relative to the initial frame carried by the parent (Processor::relative_rotation).
        let relative = initial.inverse() * parent_initial * parent_now.inverse() * delta * initial;
        let axes = sim.figure().axes[j];
        let mut previous = [0.0; 3];
        previous[..axes.len()].copy_from_slice(sim.angles(joint));
        let target = rotation::decompose(relative, &axes, previous);
        for (slot, decl) in axes.iter().enumerate() {
            let d = target.angles[slot] - sim.angles(joint)[slot];
            self.issue(sim, Request::pivot(joint, about, decl.axis, d))?;
        }
        Ok(())
    }

    /// Turns the whole figure by `turn` (a global rotation) about the top node (`leaf`
    /// None) or about a leaf.
    fn turn_whole(
        &mut self,
        sim: &mut Processor,
        leaf: Option<JointId>,
        turn: DQuat,
    ) -> Result<(), (Request, Refusal)> {
        let top = 0;
        let delta = turn * sim.pose().frames[top] * sim.initial_pose().frames[top].inverse();
        let about: Vec<JointId> = leaf.into_iter().collect();
        self.turn_to(sim, top as JointId, &about, delta)
    }

    /// Moves the whole figure rigidly so that the top node is at `position` with the frame
    /// `frame`, turning it about itself and about `leaf` (a leaf far from the top node: the
    /// top node's move must be less than twice their distance). The top node must declare
    /// three axes.
    pub fn move_top_to(
        &mut self,
        sim: &mut Processor,
        leaf: JointId,
        position: DVec3,
        frame: DQuat,
    ) -> Result<(), (Request, Refusal)> {
        let top = sim.position(0);
        let shift = position - top;
        if shift.length() > 1e-12 {
            // 1. About the top node: the leaf to a point as far from the target as from
            // the top node (on the plane half-way between them), the nearest such point.
            let leaf_at = sim.position(leaf);
            let radius = (leaf_at - top).length();
            let normal = shift.normalize();
            let middle = top + shift / 2.0;
            let across = leaf_at - middle - normal * (leaf_at - middle).dot(normal);
            let across = if across.length() > 1e-12 {
                across.normalize()
            } else {
                normal.any_orthonormal_vector()
            };
            let circle = (radius * radius - shift.length_squared() / 4.0)
                .max(0.0)
                .sqrt();
            let to = middle + across * circle;
            let turn =
                DQuat::from_rotation_arc((leaf_at - top).normalize(), (to - top).normalize());
            self.turn_whole(sim, None, turn)?;
            // 2. About the leaf: the top node to the target.
            let leaf_at = sim.position(leaf);
            let turn = DQuat::from_rotation_arc(
                (sim.position(0) - leaf_at).normalize(),
                (position - leaf_at).normalize(),
            );
            self.turn_whole(sim, Some(leaf), turn)?;
        }
        // 3. About the top node, to the frame.
        let turn = frame * sim.pose().frames[0].inverse();
        self.turn_whole(sim, None, turn)
    }
}

/// The leaf farthest from the top node at rest (the pivot of [`Issuer::move_top_to`]), if
/// the figure has any joint below the top node.
pub fn farthest_leaf(sim: &Processor) -> Option<JointId> {
    let top = sim.initial_pose().positions[0];
    (1..sim.figure().len() as JointId)
        .filter(|&j| sim.is_leaf(j))
        .max_by(|&a, &b| {
            let d = |j: JointId| (sim.initial_pose().positions[j as usize] - top).length();
            d(a).total_cmp(&d(b))
        })
}
