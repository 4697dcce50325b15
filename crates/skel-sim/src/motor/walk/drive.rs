//! Driving a planned walk on a processor, frame by frame: the primary stance leg by global
//! pivots of `body`, the pelvis by pivots about the primary hip, every other leg and the
//! arms by local bends. Only [`Processor::bend`] moves the figure.

use super::geometry::{ankle_range, heading_of, pitch, sagittal, smooth, wrap, yz, Geometry};
use super::plan::*;
use super::{Gait, Leg};
use crate::motor::rigid::{farthest_leaf, Issuer};
use crate::motor::MotorRun;
use crate::processor::{Limit, Processor, Refusal, Request};
use crate::rotation;
use glam::{DQuat, DVec3};
use skel_model::{AngleRange, Axis, JointId};

/// A joint's angle about its x, whatever its place among the joint's declared axes (an
/// imported joint declares `z y x`).
pub(crate) fn about_x(sim: &Processor, joint: JointId) -> f64 {
    let slot = sim.figure().axes[joint as usize]
        .iter()
        .position(|d| d.axis == Axis::X);
    slot.map_or(0.0, |s| sim.angles(joint)[s])
}

/// A leg's angles in its plane: the foot's heading, the abduction of the plane about it,
/// the thigh's pitch, the knee's angle, and the foot's and the toes' pitch (degrees).
#[derive(Clone, Copy, Debug)]
pub(crate) struct LegPose {
    facing: DQuat,
    beta: f64,
    thigh: f64,
    knee: f64,
    foot: f64,
    toes: f64,
}

/// Bends a leg of a placed program to `pose` in its own frame (`hinge`: the global x to its
/// knee's hinge): the thigh by its hip's axes, the knee about its x, the foot and the toes
/// tilting with the leg's plane (an imported ankle declares no roll), each joint's angles
/// decomposed in its own axes.
pub(crate) fn set_placed_leg(
    issued: &mut Issuer,
    sim: &mut Processor,
    leg: &Leg,
    hinge: DQuat,
    pose: &LegPose,
) -> Result<(), (Request, Refusal)> {
    let plane = pose.facing * DQuat::from_rotation_z(pose.beta.to_radians());
    let about_hinge =
        |deg: f64| plane * hinge * DQuat::from_rotation_x(deg.to_radians()) * hinge.inverse();
    issued.turn_to(sim, leg.hip, &[], about_hinge(pose.thigh))?;
    let d = pose.knee - about_x(sim, leg.knee);
    issued.issue(sim, Request::bend(leg.knee, Axis::X, d))?;
    issued.turn_to(sim, leg.ankle, &[], about_hinge(pose.foot))?;
    if let Some(ball) = leg.ball {
        issued.turn_to(sim, ball, &[], about_hinge(pose.toes))?;
    }
    Ok(())
}

/// The pose that keeps a leg's foot flat (as it stood at rest, turned to the heading its
/// ankle has now) with the ankle at `ankle`, the knee on the branch nearest its angle now.
pub(crate) fn flat_pose(sim: &Processor, leg: &Leg, g: &Geometry, ankle: DVec3) -> LegPose {
    let a = leg.ankle as usize;
    let turned = sim.pose().frames[a] * sim.initial_pose().frames[a].inverse();
    let facing = DQuat::from_rotation_y(heading_of(turned).to_radians());
    let v = facing.inverse() * (ankle - sim.position(leg.hip));
    let beta = g.abduction(v);
    let in_plane = yz(g.hinge.inverse() * (DQuat::from_rotation_z(-beta.to_radians()) * v));
    let (thigh, knee) = g.solve(in_plane, about_x(sim, leg.knee), true);
    LegPose {
        facing,
        beta,
        thigh,
        knee,
        foot: 0.0,
        toes: 0.0,
    }
}

/// A walk running on a processor.
pub struct Walk {
    plan: Plan,
    body: JointId,
    frames: u32,
    /// Requests the processor shortened (a bug in the walk if not 0), and the first limit.
    issued: Issuer,
    /// The leaf a placed walk turns the whole figure about ([`Issuer::move_top_to`]).
    leaf: JointId,
    now: f64,
    /// The primary leg of the last frame.
    last_primary: Option<usize>,
    /// Which legs supported in the last frame (all, before the first).
    supported: Vec<bool>,
    /// Each leg's abduction (degrees) in its last supporting frame.
    beta: Vec<f64>,
}

impl Walk {
    pub fn new(sim: &Processor, mut gait: Gait, frames: Option<u32>) -> Result<Walk, String> {
        gait.frames = frames.or(gait.frames);
        let plan = Plan::new(sim.figure(), gait)?;
        let frames = frames.unwrap_or_else(|| plan.frames());
        let legs = plan.gait.legs.len();
        Ok(Walk {
            body: sim.figure().root().ok_or("the figure is empty")?,
            leaf: farthest_leaf(sim).ok_or("the figure has one joint")?,
            plan,
            frames,
            issued: Issuer::default(),
            now: 0.0,
            last_primary: None,
            supported: Vec::new(),
            beta: vec![0.0; legs],
        })
    }

    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    pub fn frames(&self) -> u32 {
        self.frames
    }

    fn issue(&mut self, sim: &mut Processor, request: Request) -> Result<(), (Request, Refusal)> {
        self.issued.issue(sim, request)
    }

    /// Moves leg `i` by local bends of hip, knee, ankle (and ball of the foot) so that its
    /// foot is where `plan` puts it: still, if it supports; on its path, if it swings.
    ///
    /// With `abduct` (where the ankle is), the hip also turns the leg's plane about the
    /// foot's forward axis, so that the ankle keeps its place sideways too: a supporting leg
    /// that is not the primary, whose hip the trunk carries off its foot's line in a turn.
    /// The ankle turns the foot back to its planned pitch, without a roll. A placed walk
    /// (`Plan::placed`) always abducts, to the planned ankle, and its feet tilt with the leg.
    fn place(
        &mut self,
        sim: &mut Processor,
        i: usize,
        plan: FootPlan,
        t: f64,
        abduct: Option<DVec3>,
    ) -> Result<(), (Request, Refusal)> {
        let pose = self.leg_pose(sim, i, plan, t, abduct);
        self.set_leg(sim, i, &pose)
    }

    /// The abduction that puts leg `i`'s ankle at `ankle` in a placed walk (see `place`).
    fn abduction(&self, sim: &Processor, i: usize, facing: DQuat, ankle: DVec3) -> f64 {
        let hip = sim.position(self.plan.gait.legs[i].hip);
        self.plan.geometry[i].abduction(facing.inverse() * (ankle - hip))
    }

    /// The angles of leg `i` (in its plane) that put its foot where `plan` says.
    fn leg_pose(
        &mut self,
        sim: &Processor,
        i: usize,
        plan: FootPlan,
        t: f64,
        abduct: Option<DVec3>,
    ) -> LegPose {
        let leg = &self.plan.gait.legs[i];
        let mut plan = plan;
        let g = &self.plan.geometry[i];
        let hip = sim.position(leg.hip);
        let knee_now = about_x(sim, leg.knee);
        let facing = DQuat::from_rotation_y(plan.heading.to_radians());
        // The abduction: the leg, bent in its plane, keeps its ankle `ox` sideways of the
        // hip; tilting that plane by `beta` about the foot's forward axis reaches `v`.
        let mut beta = 0.0;
        if self.plan.placed {
            beta = self.abduction(sim, i, facing, plan.ankle);
        } else if let Some(ankle) = abduct {
            let mut v = facing.inverse() * (plan.ankle - hip);
            v.x = (facing.inverse() * (ankle - hip)).x;
            let ox = g.ankle0.x - g.hip0.x;
            let down = -(v.x * v.x + v.y * v.y - ox * ox).max(0.0).sqrt();
            beta = wrap((v.y.atan2(v.x) - down.atan2(ox)).to_degrees());
        } else if let Err(swing) = self.plan.stance(i, t) {
            // A foot lifted from an abducted stance comes back into the leg's plane by
            // the landing.
            let u = (t - swing.lift) / (swing.land - swing.lift);
            beta = self.beta[i] * (1.0 - smooth(u));
        }
        // The ankle's place in the leg's (tilted) plane: (down, ahead).
        let in_plane = |ankle: DVec3, beta: f64| {
            let v = DQuat::from_rotation_z(-beta.to_radians()) * (facing.inverse() * (ankle - hip));
            yz(g.hinge.inverse() * v)
        };
        let (mut thigh, mut knee) =
            g.solve(in_plane(plan.ankle, beta), knee_now, plan.support.is_some());
        if plan.support.is_none() {
            // In the air the ankle's angle, not the foot's pitch, goes from its value at
            // the lift to its value at the heel strike; the ankle rises if a toe would
            // touch the ground.
            // A foot that cannot roll (no ball and toe) keeps the pitch its plan
            // gives it instead, as far as the ankle's range allows.
            let rolls = leg.ball.is_some() && leg.toe.is_some();
            let pitch = plan.foot;
            let (lo, hi) = ankle_range(sim.figure(), leg);
            let swing_alpha = self.plan.swing_ankle(i, t, sim.figure());
            let alpha_for = |thigh: f64, knee: f64| {
                if rolls {
                    swing_alpha
                } else {
                    (pitch - thigh - knee).clamp(lo, hi)
                }
            };
            let mut alpha = alpha_for(thigh, knee);
            let floor = self.plan.ground + self.plan.clearance(i, t);
            for _ in 0..4 {
                alpha = alpha_for(thigh, knee);
                plan.foot = thigh + knee + alpha;
                plan.toes = plan.foot + self.plan.swing_toes(i, t);
                let lowest = self
                    .plan
                    .foot_points(i, plan.ankle, plan.foot, plan.toes)
                    .fold(f64::INFINITY, f64::min);
                if lowest >= floor - 1e-12 {
                    break;
                }
                plan.ankle.y += floor - lowest + 1e-9;
                if self.plan.placed {
                    beta = self.abduction(sim, i, facing, plan.ankle);
                }
                (thigh, knee) = g.solve(in_plane(plan.ankle, beta), knee_now, false);
            }
            plan.foot = thigh + knee + alpha;
        }
        if plan.support.is_some() {
            self.beta[i] = beta;
        }
        LegPose {
            facing,
            beta,
            thigh,
            knee,
            foot: plan.foot,
            toes: plan.toes,
        }
    }

    /// Bends leg `i`'s hip, knee, ankle and ball of the foot to `pose`.
    fn set_leg(
        &mut self,
        sim: &mut Processor,
        i: usize,
        pose: &LegPose,
    ) -> Result<(), (Request, Refusal)> {
        let leg = self.plan.gait.legs[i].clone();
        let hinge = self.plan.geometry[i].hinge;
        if self.plan.placed {
            return set_placed_leg(&mut self.issued, sim, &leg, hinge, pose);
        }
        let LegPose {
            facing,
            beta,
            thigh,
            knee,
            ..
        } = *pose;
        // The thigh in the leg's sagittal plane, which faces the foot's heading.
        let thigh_frame = facing
            * DQuat::from_rotation_z(beta.to_radians())
            * DQuat::from_rotation_x(thigh.to_radians());
        self.issued.turn_to(sim, leg.hip, &[], thigh_frame)?;
        let d = knee - about_x(sim, leg.knee);
        self.issue(sim, Request::bend(leg.knee, Axis::X, d))?;
        let ankle_axes = sim.figure().axes[leg.ankle as usize];
        // In the leg's plane only x turns (and a roll left from an abduction goes);
        // otherwise the foot's pitch in its own plane, decomposed in the ankle's axes.
        let ankle = if beta == 0.0 {
            let mut a = [0.0; 3];
            if let Some(slot) = ankle_axes.iter().position(|d| d.axis == Axis::X) {
                a[slot] = pose.foot - (thigh + knee);
            }
            a
        } else {
            let shank = thigh_frame * DQuat::from_rotation_x(knee.to_radians());
            let foot = facing * DQuat::from_rotation_x(pose.foot.to_radians());
            let mut previous = [0.0; 3];
            previous[..ankle_axes.len()].copy_from_slice(sim.angles(leg.ankle));
            rotation::decompose(shank.inverse() * foot, &ankle_axes, previous).angles
        };
        for (slot, decl) in ankle_axes.iter().enumerate() {
            let d = ankle[slot] - sim.angles(leg.ankle)[slot];
            self.issue(sim, Request::bend(leg.ankle, decl.axis, d))?;
        }
        if let Some(ball) = leg.ball {
            let d = (pose.toes - pose.foot) - about_x(sim, ball);
            self.issue(sim, Request::bend(ball, Axis::X, d))?;
        }
        Ok(())
    }

    /// Frame `frame` (0-based) of the walk's frames.
    pub fn step(&mut self, sim: &mut Processor, frame: u32) -> Result<(), (Request, Refusal)> {
        if self.plan.placed {
            return self.step_placed(sim, frame);
        }
        let t = f64::from(frame + 1) * self.plan.duration / f64::from(self.frames.max(1));
        self.now = t;
        let height = self.plan.height(t);
        let legs = self.plan.gait.legs.clone();
        let feet: Vec<FootPlan> = (0..legs.len()).map(|l| self.plan.foot(l, t)).collect();
        // The leg the plan says carries; but a foot that lands in this frame is set down
        // from its hip after the body has moved (by local bends), and carries from the next
        // frame on, while the last primary still supports.
        let landed: Vec<bool> = (0..legs.len())
            .map(|i| feet[i].support.is_some() && !self.supported.get(i).copied().unwrap_or(true))
            .collect();
        let mut primary = self.plan.primary(t);
        if let (Some(p), Some(q)) = (primary, self.last_primary) {
            if p != q && landed[p] && feet[q].support.is_some() {
                primary = Some(q);
            }
        }
        self.supported = feet.iter().map(|f| f.support.is_some()).collect();
        let body = self.body;
        // Where each ankle was at the end of the last frame: a supporting foot stays there.
        let ankles: Vec<DVec3> = legs.iter().map(|l| sim.position(l.ankle)).collect();
        // 1. The primary leg, from the ground up, by global pivots. A leg that has just
        // become the primary (it has just landed) is first set on its planned place: the
        // pivots keep its foot wherever the last frame of its swing left it.
        if let Some(p) = primary.filter(|&p| Some(p) != self.last_primary && landed[p]) {
            self.place(sim, p, feet[p], t, None)?;
        }
        self.last_primary = primary;
        if let Some(p) = primary {
            let leg = &legs[p];
            let plan = feet[p];
            let g = &self.plan.geometry[p];
            let hip = self.plan.hip_target(p, t, height);
            let knee_now = about_x(sim, leg.knee);
            let (thigh, knee) = g.solve(sagittal(plan.heading, plan.ankle - hip), knee_now, true);
            // The pivots below are about `body`'s x, the global x: they work in the stance
            // foot's plane only while the foot points along +z. So the whole figure first
            // turns rigidly about the vertical through a leaf of that foot (a leaf has no
            // orientation to keep, and is on the axis) until it does, by the foot's heading
            // as measured, and turns back at the end; the foot itself ends where it was.
            // Pitches are of the segment *from* the hip down: the ankle-to-hip chain is the
            // same rotations.
            let shank = thigh + knee;
            let pitch_of = |sim: &Processor, j: JointId| pitch(sim.pose().frames[j as usize]);
            let foot_now = pitch_of(sim, leg.ankle);
            let support = match plan.support {
                Some(Support::Heel) => leg.heel,
                Some(Support::Ball) => leg.ball,
                Some(Support::Toe) => leg.toe,
                // Flat: whatever is left of the last roll, about the end still down.
                _ if foot_now < 0.0 => leg.heel,
                _ => leg.ball,
            };
            // The turn's centre stays still through the pivots that follow: the last joint
            // (a leaf) below the first of them.
            let still = support.unwrap_or(leg.ankle);
            let leaf = sim.figure().subtree_end[still as usize] - 1;
            let yaw = sim.figure().axes[body as usize].get(Axis::Y).is_some();
            let facing = heading_of(sim.pose().frames[leg.ankle as usize]);
            if yaw {
                self.issue(sim, Request::pivot(body, &[leaf], Axis::Y, -facing))?;
            }
            if let Some(s) = support {
                self.issue(
                    sim,
                    Request::pivot(body, &[s], Axis::X, plan.foot - foot_now),
                )?;
            }
            let d = shank - pitch_of(sim, leg.knee);
            self.issue(sim, Request::pivot(body, &[leg.ankle], Axis::X, d))?;
            let d = thigh - pitch_of(sim, leg.hip);
            self.issue(sim, Request::pivot(body, &[leg.knee], Axis::X, d))?;
            let b = sim.angles(body)[0];
            self.issue(sim, Request::pivot(body, &[leg.hip], Axis::X, -b))?;
            // The trunk turns to the path's heading about the supporting hip's vertical
            // (the hip's own rotation): the supporting leg and foot stay as they are.
            if yaw {
                let slot = sim.figure().axes[body as usize]
                    .iter()
                    .position(|d| d.axis == Axis::Y)
                    .expect("declared");
                let d = wrap(self.plan.heading(t) - facing - sim.angles(body)[slot]);
                self.issue(sim, Request::pivot(body, &[leg.hip], Axis::Y, d))?;
            }
            // 2. Pelvis rotation and list about the primary hip.
            if let Some(pelvis) = self.plan.gait.pelvis {
                let (r, l) = self.plan.pelvis_angles(t);
                let now = sim.angles(pelvis).to_vec();
                let axes = sim.figure().axes[pelvis as usize];
                for (axis, target) in [(Axis::Y, r), (Axis::Z, l)] {
                    if let Some(slot) = axes.iter().position(|d| d.axis == axis) {
                        self.issue(
                            sim,
                            Request::pivot(pelvis, &[leg.hip], axis, target - now[slot]),
                        )?;
                    }
                }
            }
            if yaw {
                self.issue(sim, Request::pivot(body, &[leaf], Axis::Y, facing))?;
            }
        }
        // 3. The other legs by local bends.
        for (i, &foot) in feet.iter().enumerate() {
            if Some(i) != primary {
                // Only a turn carries a hip off its foot's line; a leg that carries next
                // must be in its plane (the primary's pivots are about x).
                let turning = self.plan.turn != 0.0;
                let keep = foot
                    .support
                    .filter(|_| turning && !landed[i])
                    .map(|_| ankles[i]);
                self.place(sim, i, foot, t, keep)?;
            }
        }
        // 4. Arms, opposite to the legs.
        self.swing_arms(sim, t)
    }

    /// A placed walk's frame (`Plan::placed`): the whole figure moved rigidly to put the
    /// trunk where the plan says, the pelvis turned (when it is a joint below the top
    /// node), every leg placed from its hip, the arms swung.
    fn step_placed(&mut self, sim: &mut Processor, frame: u32) -> Result<(), (Request, Refusal)> {
        let t = f64::from(frame + 1) * self.plan.duration / f64::from(self.frames.max(1));
        self.now = t;
        let height = self.plan.height(t);
        let (position, turn) = self.plan.top_pose(t, height);
        let body = self.body;
        let frame0 = sim.initial_pose().frames[body as usize];
        self.issued
            .move_top_to(sim, self.leaf, position, turn * frame0)?;
        if let Some(pelvis) = self.plan.gait.pelvis.filter(|&p| p != body) {
            let yaw = DQuat::from_rotation_y(self.plan.trunk(t).yaw.to_radians());
            let delta = yaw * self.plan.pelvis_rotation(t);
            self.issued.turn_to(sim, pelvis, &[], delta)?;
        }
        for i in 0..self.plan.gait.legs.len() {
            let foot = self.plan.foot(i, t);
            self.place(sim, i, foot, t, Some(foot.ankle))?;
        }
        self.swing_arms(sim, t)
    }

    /// The arms swing opposite to the legs: the shoulders about x, the elbows flexed the
    /// way their ranges reach further (the human's −, an imported CMU figure's +).
    fn swing_arms(&mut self, sim: &mut Processor, t: f64) -> Result<(), (Request, Refusal)> {
        let Some(arms) = self.plan.gait.arms else {
            return Ok(());
        };
        let w = self.plan.weight(t);
        let psi = (t - self.plan.strikes[0]) / self.plan.cycle;
        let c = (2.0 * std::f64::consts::PI * psi).cos();
        // At the right heel strike (psi 0) the left arm is forward (flexion, x −).
        for (side, &(shoulder, elbow)) in arms.iter().enumerate() {
            let s = if side == 0 { -c } else { c };
            let target = w * ARM_SWING * s;
            let d = target - about_x(sim, shoulder);
            self.issue(sim, Request::bend(shoulder, Axis::X, d))?;
            let flexion = match sim.figure().axes[elbow as usize]
                .get(Axis::X)
                .map(|d| d.range)
            {
                Some(AngleRange::Limited { min, max }) if max > -min => 1.0,
                _ => -1.0,
            };
            let flex = flexion * w * (ELBOW_FLEXION + 0.5 * ELBOW_FLEXION * (1.0 - s));
            let d = flex - about_x(sim, elbow);
            self.issue(sim, Request::bend(elbow, Axis::X, d))?;
        }
        Ok(())
    }
}

impl MotorRun for Walk {
    fn step(&mut self, sim: &mut Processor, frame: u32) -> Result<(), (Request, Refusal)> {
        Walk::step(self, sim, frame)
    }

    fn shortfall(&self) -> Option<(String, Limit)> {
        let limit = self.issued.limit?;
        Some((
            format!(
                "the walk asked for more than the figure's ranges allow {}",
                skel_diagnostics::count(self.issued.shortened, "time")
            ),
            limit,
        ))
    }
}
