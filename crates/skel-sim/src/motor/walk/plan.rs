//! Planning a walk: the schedule of steps (when each foot lifts and lands, and where), the
//! body's path and height, the turn, and the checks of a plan against the legs' ranges.

use super::geometry::{rot, smooth, x_range, Geometry, Rigid};
use super::Gait;
use crate::rotation;
use glam::{DQuat, DVec3};
use skel_diagnostics::number;
use skel_model::{Axis, Figure, JointId};

/// Foot pitch (degrees, + turns the toes down) at the events of stance, and the phases of
/// the gait cycle (fractions of it, heel strike at 0) at which they happen.
pub(super) const FOOT_AT_HEEL_STRIKE: f64 = -15.0;
pub(super) const FOOT_FLAT: f64 = 0.08;
pub(super) const HEEL_OFF: f64 = 0.34;
pub(super) const FOOT_AT_TOE_ROLL: f64 = 30.0;
pub(super) const FOOT_AT_TOE_OFF: f64 = 45.0;
pub(super) const PELVIS_ROTATION: f64 = 4.0;
pub(super) const PELVIS_LIST: f64 = 4.0;
pub(super) const ARM_SWING: f64 = 15.0;
pub(super) const ELBOW_FLEXION: f64 = 12.0;
/// How far inside its range (degrees) a planned ankle angle keeps: the processor's angles
/// differ from the plan's by the pelvis's motion and rounding.
pub(super) const RANGE_MARGIN: f64 = 0.5;
/// The sharpest turn a step (degrees): a gentle curve, with the trunk and the stance foot
/// at most this far apart about the hip's y.
pub(super) const MAX_TURN: f64 = 10.0;
/// How far off straight ahead a target may be (degrees): the arc to it turns twice this.
pub(super) const MAX_TARGET_ANGLE: f64 = 60.0;
/// The most steps a walk takes.
pub(super) const MAX_STEPS: u32 = 10_000;
/// The default step length, in leg lengths (shrunk if the legs' ranges need it).
pub(super) const DEFAULT_STRIDE: f64 = 0.76;
/// Boulic et al. 1990: the relative length of a cycle (two steps) is 1.346 √RV, RV the
/// speed in leg lengths a second, for RV up to 3.
pub(super) const BOULIC_LENGTH: f64 = 1.346;
pub(super) const BOULIC_MAX_RV: f64 = 3.0;

/// The step length for a speed (figure units a second) by Boulic et al.'s relations: a
/// cycle of 1.346 √RV leg lengths, two steps.
pub(super) fn stride_for_speed(speed: f64, leg_length: f64) -> f64 {
    BOULIC_LENGTH * (speed / leg_length).sqrt() * leg_length / 2.0
}

/// The speed (figure units a second) of a step length, the inverse of
/// [`stride_for_speed`].
fn speed_for_stride(stride: f64, leg_length: f64) -> f64 {
    (2.0 * stride / leg_length / BOULIC_LENGTH).powi(2) * leg_length
}

/// The highest hip's height above the ground at rest (the lowest joint), if it is above.
fn leg_length(figure: &Figure, gait: &Gait) -> Option<f64> {
    let ground = figure
        .positions
        .iter()
        .map(|p| p[1])
        .fold(f64::INFINITY, f64::min);
    let highest = gait
        .legs
        .iter()
        .map(|l| figure.positions[l.hip as usize][1] - ground)
        .fold(f64::NEG_INFINITY, f64::max);
    (highest > 0.0).then_some(highest)
}

/// A walk's timing from its stride (Boulic, Magnenat-Thalmann and Thalmann 1990).
#[derive(Clone, Copy, Debug)]
pub(super) struct Timing {
    /// The relative velocity: speed over leg length, per second.
    pub(super) rv: f64,
    /// The gait cycle (two steps), seconds.
    pub(super) cycle: f64,
    /// The fraction of the cycle a foot supports.
    pub(super) duty: f64,
}

impl Timing {
    pub(super) fn of(gait: &Gait, stride: f64, leg_length: f64) -> Timing {
        // The relative length of the cycle (two steps) RL = 1.346 √RV.
        let rl = 2.0 * stride / leg_length;
        let rv = (rl / 1.346).powi(2);
        let cycle = if gait.cadence > 0.0 {
            120.0 / gait.cadence
        } else {
            rl / rv
        };
        // Support duration Ds = 0.752 Dc − 0.143 s, at least half a cycle plus a little,
        // so that a support always overlaps the next.
        let duty = ((0.752 * cycle - 0.143) / cycle).clamp(0.55, 0.8);
        Timing { rv, cycle, duty }
    }

    /// How long a walk of `steps` steps lasts: the last step lands after a swing and
    /// `steps − 1` half cycles, and the walk comes to rest 0.95 cycles after it.
    pub(super) fn duration(&self, steps: u32) -> f64 {
        let swing = (1.0 - self.duty) * self.cycle;
        swing + f64::from(steps.max(1) - 1) * self.cycle / 2.0 + 0.95 * self.cycle
    }
}

/// At least how many frames a walk makes, without planning it: its timing at the stride it
/// asks for, or at the default stride, which planning only ever shortens (a shorter stride
/// has more steps to a distance or a target, and longer cycles). A target's fitting
/// corrects the stride a little: it counts 10% fewer. 0 if the legs are no legs.
pub fn fewest_frames(figure: &Figure, gait: &Gait) -> u64 {
    let Some(leg_length) = leg_length(figure, gait) else {
        return 0;
    };
    let stride = if gait.speed > 0.0 {
        stride_for_speed(gait.speed, leg_length)
    } else if gait.stride > 0.0 {
        gait.stride
    } else {
        DEFAULT_STRIDE * leg_length
    };
    let (steps, margin) = match gait.target {
        Some((x, z)) => {
            let (chord, half) = (x.hypot(z), x.atan2(z));
            let arc = if half.abs() < 1e-9 {
                chord
            } else {
                chord * half / half.sin()
            };
            (arc / stride, 0.9)
        }
        None if gait.distance > 0.0 => (gait.distance / stride, 1.0),
        None => (f64::from(gait.steps), 1.0),
    };
    let steps = steps.round().clamp(1.0, f64::from(u32::MAX)) as u32;
    let duration = Timing::of(gait, stride, leg_length).duration(steps);
    (margin * duration * gait.fps).ceil() as u64
}

/// One swing of one leg: it lifts at `lift`, lands at `land`, `to` further forward than
/// where the leg stood at the start.
#[derive(Clone, Copy, Debug)]
pub(super) struct Swing {
    /// The closing step, which sets the foot down flat beside the other.
    pub(super) closing: bool,
    pub(super) lift: f64,
    pub(super) land: f64,
    pub(super) from: f64,
    pub(super) to: f64,
    /// The steps (indices into the plan's step transforms) the foot lifts from and lands as.
    pub(super) from_step: usize,
    pub(super) step: usize,
}

/// A leg's stance: its heel strike's time, how far ahead it stands, whether it ends in a
/// lift, whether it landed flat (the initial stance, or the closing step), and the step it
/// landed as (0: the initial stance).
#[derive(Clone, Copy, Debug)]
pub(super) struct Stance {
    pub(super) strike: f64,
    pub(super) at: f64,
    pub(super) lifts: bool,
    pub(super) flat: bool,
    pub(super) step: usize,
}

/// Where a foot is meant to be: the ankle, the foot's pitch, the toes' pitch, and the joint
/// it turns about (None: in the air).
#[derive(Clone, Copy, Debug)]
pub(super) struct FootPlan {
    pub(super) ankle: DVec3,
    pub(super) foot: f64,
    pub(super) toes: f64,
    pub(super) support: Option<Support>,
    /// The direction the foot points, degrees about y from +z (+ to the left): the leg's
    /// sagittal plane.
    pub(super) heading: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Support {
    Heel,
    Flat,
    Ball,
    Toe,
}

/// The planned walk: everything but the figure's state.
#[derive(Clone, Debug)]
pub struct Plan {
    pub(super) gait: Gait,
    pub(super) geometry: Vec<Geometry>,
    pub(super) swings: Vec<Vec<Swing>>,
    /// Initial stance's virtual heel strike, per leg.
    pub(super) first_strike: Vec<f64>,
    pub cycle: f64,
    pub duty: f64,
    pub stride: f64,
    pub steps: u32,
    pub duration: f64,
    /// The reference point (pelvis, or the top node) and its height at rest.
    pub(super) reference: DVec3,
    /// The top node's initial place.
    pub(super) top0: DVec3,
    pub(super) stand: f64,
    pub(super) base: f64,
    pub(super) amplitude: f64,
    /// Heel strikes of the steps, in time order: (time, displacement of the body then).
    pub(super) keys: Vec<(f64, f64, f64)>,
    pub(super) ground: f64,
    pub(super) strikes: Vec<f64>,
    /// Relative velocity (speed over leg length, per second).
    pub relative_velocity: f64,
    /// The highest hip's height above the ground at rest.
    pub leg_length: f64,
    /// Degrees turned each step.
    pub turn: f64,
    /// The path's curvature, radians per unit of length (0: straight ahead).
    pub(super) curvature: f64,
    /// Where each step's foot is set: the straight walk's place carried by this motion
    /// (index 0: the initial stance). See [`Plan::turn_steps`].
    pub(super) transforms: Vec<Rigid>,
    /// How the walk is driven (see `plan::placed`): every leg placed from its hip and the trunk
    /// moved as a rigid whole, or the paper's support by global pivots.
    pub placed: bool,
}

/// Whether a walk must place every leg from its hip and move the trunk as a rigid whole
/// (docs/walking.md, "Oriented and imported figures"): when a joint it drives has an
/// initial orientation (an `axis` clause: its hinge need not be the global x, about which
/// the support pivots of `body` turn), when `body`'s first axis is not x, when a foot
/// rolls over a made heel (there is no heel joint to pivot about), or when the pelvis is the
/// top node itself (the legs hang from it: its rotation and its heading are one joint's).
pub(super) fn placed(figure: &Figure, gait: &Gait) -> bool {
    let turned = |j: JointId| {
        let q = DQuat::from_array(figure.orientation(j)).normalize();
        q.angle_between(DQuat::IDENTITY) > 1e-9
    };
    let body = figure.root().unwrap_or(0);
    let first_x = figure.axes[body as usize].iter().next().map(|d| d.axis) == Some(Axis::X);
    let made_heel = gait
        .legs
        .iter()
        .any(|l| l.heel.is_none() && l.ball.is_some() && l.toe.is_some());
    let driven = gait
        .legs
        .iter()
        .flat_map(|l| l.hip..figure.subtree_end[l.hip as usize])
        .chain(gait.pelvis)
        .chain([body]);
    !first_x || made_heel || gait.pelvis == Some(body) || driven.into_iter().any(turned)
}

impl Plan {
    /// The walk a gait asks for. An explicit stride must fit the legs' ranges (see
    /// `Plan::range_fault`); the default is the longest of 0.76 × the leg length, shrunk
    /// by 5% at a time, whose planned stances fit them.
    pub fn new(figure: &Figure, gait: Gait) -> Result<Plan, String> {
        if gait.speed > 0.0 {
            return Plan::at_speed(figure, gait);
        }
        if gait.stride > 0.0 {
            let plan = Plan::build(figure, gait)?;
            return match plan.range_fault(figure) {
                None => Ok(plan),
                Some(fault) => Err(format!(
                    "a stride of {} is more than the legs allow: {fault}{}",
                    number(plan.stride),
                    plan.longest_stride(figure)
                        .map(|s| format!("; the longest that fits is about {}", number(s)))
                        .unwrap_or_default()
                )),
            };
        }
        let mut plan = Plan::build(figure, gait.clone())?;
        let first = plan.range_fault(figure);
        let Some(first) = first else {
            return Ok(plan);
        };
        match plan.longest_stride(figure) {
            Some(stride) => {
                plan = Plan::build(figure, Gait { stride, ..gait })?;
                Ok(plan)
            }
            None => Err(format!(
                "no stride fits the legs' ranges: at {}, {first}",
                number(plan.stride)
            )),
        }
    }

    /// A walk at the gait's speed: the stride (and so the cadence) Boulic et al.'s
    /// relations give it, which must fit the legs' ranges; refused outside the relations'
    /// range, RV ≤ 3 leg lengths a second.
    fn at_speed(figure: &Figure, gait: Gait) -> Result<Plan, String> {
        let leg = leg_length(figure, &gait).ok_or("the hips are not above the ground")?;
        let rv = gait.speed / leg;
        if rv > BOULIC_MAX_RV {
            return Err(format!(
                "a speed of {} is {} leg lengths a second (the highest hip is {} above the ground); Boulic et al.'s walking model holds from 0 to {BOULIC_MAX_RV}: speeds above 0 and up to {}",
                number(gait.speed),
                skel_diagnostics::decimal(rv, 2),
                number(leg),
                number(BOULIC_MAX_RV * leg)
            ));
        }
        let stride = stride_for_speed(gait.speed, leg);
        let plan = Plan::build(figure, Gait { stride, ..gait })?;
        match plan.range_fault(figure) {
            None => Ok(plan),
            Some(fault) => Err(format!(
                "a speed of {} (a stride of {}) is more than the legs allow: {fault}{}",
                number(plan.gait.speed),
                number(stride),
                plan.longest_stride(figure)
                    .map(|s| format!(
                        "; the fastest that fits is about {}",
                        skel_diagnostics::decimal(speed_for_stride(s, leg), 2)
                    ))
                    .unwrap_or_default()
            )),
        }
    }

    /// The longest stride, from this plan's down by 5% at a time to a tenth of the leg
    /// length, whose planned stances fit the legs' ranges.
    pub(super) fn longest_stride(&self, figure: &Figure) -> Option<f64> {
        let mut stride = self.stride.min(0.76 * self.leg_length);
        while stride >= 0.1 * self.leg_length {
            let gait = Gait {
                stride,
                ..self.gait.clone()
            };
            if let Ok(plan) = Plan::build(figure, gait) {
                if plan.range_fault(figure).is_none() {
                    return Some(stride);
                }
            }
            stride *= 0.95;
        }
        None
    }

    /// The first joint angle of a supporting leg, over the planned walk, that its range
    /// does not allow: the ankle's pitch (foot pitch less the shank's), or a foot out of
    /// the knee's reach. Swinging legs keep their ankles in range by construction.
    pub(super) fn range_fault(&self, figure: &Figure) -> Option<String> {
        let samples = (100.0 * self.duration / self.cycle).ceil().max(50.0) as u32;
        let mut knees: Vec<f64> = vec![0.0; self.gait.legs.len()];
        // Every step of a long walk between its start and its end is planned alike (a
        // straight one, or turned by the same rigid motion): sample the first four cycles
        // and the last three, so that checking stays as cheap at 10 000 steps as at 10.
        let steady = (4.0 * self.cycle, self.duration - 3.0 * self.cycle);
        for i in 0..=samples {
            let t = self.duration * f64::from(i) / f64::from(samples);
            if t > steady.0 && t < steady.1 {
                continue;
            }
            let height = self.height(t);
            for (l, leg) in self.gait.legs.iter().enumerate() {
                let plan = self.foot(l, t);
                if plan.support.is_none() {
                    continue;
                }
                let g = &self.geometry[l];
                let d = g.sagittal(plan.heading, plan.ankle - self.hip_target(l, t, height));
                let (thigh, knee) = g.solve(d, knees[l], true);
                knees[l] = knee;
                let reached = rot(thigh, g.thigh) + rot(thigh + knee, g.shank);
                let miss = (reached - d).length();
                if miss > 1e-6 * self.leg_length {
                    return Some(format!(
                        "`{}` cannot reach its foot at {:.2} s (by {:.2e})",
                        figure.name(leg.knee),
                        t,
                        miss
                    ));
                }
                // The hip's pitch and the ankle's angle (the foot's pitch less the shank's).
                // The hip's angle is the pitch in the pelvis's frame, which rotates and
                // lists: at the edge of its range it can pass it by a degree or two.
                let a = plan.foot - thigh - knee;
                for (joint, angle) in [(leg.hip, thigh), (leg.ankle, a)] {
                    let (lo, hi) = x_range(figure, joint);
                    if angle < lo || angle > hi {
                        return Some(format!(
                            "`{}` would turn to {}° about x at {:.2} s, outside {}…{}",
                            figure.name(joint),
                            number(angle),
                            t,
                            number(lo - RANGE_MARGIN),
                            number(hi + RANGE_MARGIN)
                        ));
                    }
                }
            }
        }
        None
    }

    pub(super) fn build(figure: &Figure, gait: Gait) -> Result<Plan, String> {
        match gait.target {
            Some((x, z)) => Plan::build_to(figure, gait, x, z),
            None => Plan::build_turning(figure, gait),
        }
    }

    /// A walk to the point (`x` to the left, `z` ahead of the start), in whole steps of
    /// about the gait's stride: first along the circular arc through it (its chord at
    /// `half` from straight ahead turns 2 × `half`), then with the turn and the stride
    /// corrected until the planned walk ends there.
    pub(super) fn build_to(figure: &Figure, gait: Gait, x: f64, z: f64) -> Result<Plan, String> {
        let straight = Plan::build_turning(
            figure,
            Gait {
                target: None,
                turn: 0.0,
                ..gait.clone()
            },
        )?;
        let chord = x.hypot(z);
        if chord < 1e-3 * straight.leg_length {
            return Err("the target is where the walk starts".into());
        }
        let half = x.atan2(z);
        if half.abs() > MAX_TARGET_ANGLE.to_radians() {
            return Err(format!(
                "the target is {}° off straight ahead; a walk reaches points within {MAX_TARGET_ANGLE}° of it",
                number(half.to_degrees())
            ));
        }
        let arc = if half.abs() < 1e-9 {
            chord
        } else {
            chord * half / half.sin()
        };
        let steps = (arc / straight.stride).round().max(1.0);
        if steps > f64::from(MAX_STEPS) {
            return Err(format!(
                "the target is about {steps} steps away; a walk takes at most {MAX_STEPS}"
            ));
        }
        let (mut stride, mut turn) = (arc / steps, (2.0 * half).to_degrees() / steps);
        let mut plan = straight;
        for _ in 0..8 {
            let g = Gait {
                target: None,
                distance: 0.0,
                steps: steps as u32,
                stride,
                turn,
                ..gait.clone()
            };
            plan = Plan::build_turning(figure, g)?;
            let end = plan.end() - plan.reference;
            let (reached, length) = (end.x.atan2(end.z), end.x.hypot(end.z));
            if length < 1e-9 {
                break;
            }
            let miss = (end.x - x).hypot(end.z - z);
            if miss < 1e-6 * chord {
                break;
            }
            turn += 2.0 * (half - reached).to_degrees() / steps;
            stride *= chord / length;
        }
        plan.gait.target = gait.target;
        Ok(plan)
    }

    /// Where the reference point is, on the ground, when the walk ends.
    pub fn end(&self) -> DVec3 {
        let r = self.reference;
        let t = self.duration;
        let p = self
            .trunk(t)
            .apply(DVec3::new(r.x, 0.0, r.z + self.forward(t)));
        DVec3::new(p.x, r.y, p.z)
    }

    pub(super) fn build_turning(figure: &Figure, gait: Gait) -> Result<Plan, String> {
        let pos = |j: JointId| DVec3::from(figure.positions[j as usize]);
        if gait.legs.is_empty() {
            return Err("a walk needs legs".into());
        }
        let ground = figure
            .positions
            .iter()
            .map(|p| p[1])
            .fold(f64::INFINITY, f64::min);
        let geometry = gait
            .legs
            .iter()
            .map(|leg| Geometry::of(figure, leg))
            .collect::<Result<Vec<_>, _>>()?;
        let placed = placed(figure, &gait);
        let leg_length = leg_length(figure, &gait).ok_or("the hips are not above the ground")?;
        let stride = if gait.stride > 0.0 {
            gait.stride
        } else {
            DEFAULT_STRIDE * leg_length
        };
        let turn = gait.turn;
        if turn.abs() > MAX_TURN {
            return Err(format!(
                "the walk would turn {}° a step; at most {MAX_TURN}°",
                number(turn)
            ));
        }
        let Timing { rv, cycle, duty } = Timing::of(&gait, stride, leg_length);
        let steps = if gait.distance > 0.0 {
            (gait.distance / stride).round().max(1.0) as u32
        } else {
            gait.steps.max(1)
        };
        let swing = (1.0 - duty) * cycle;
        // Step j (1-based) by group j % 2 lands j strides ahead; a closing step brings the
        // other foot beside it.
        let mut swings = vec![Vec::new(); gait.legs.len()];
        let mut strikes = Vec::new();
        let mut last = [0.0f64; 2];
        let mut last_step = [0usize; 2];
        for j in 1..=steps + 1 {
            let group = (j % 2) as usize;
            let land = swing + f64::from(j - 1) * cycle / 2.0;
            let to = f64::from(j.min(steps)) * stride;
            for (i, leg) in gait.legs.iter().enumerate() {
                if leg.group == group {
                    swings[i].push(Swing {
                        closing: j == steps + 1,
                        lift: land - swing,
                        land,
                        from: last[group],
                        to,
                        from_step: last_step[group],
                        step: j as usize,
                    });
                }
            }
            last[group] = to;
            last_step[group] = j as usize;
            strikes.push(land);
        }
        let first_strike = gait
            .legs
            .iter()
            .enumerate()
            .map(|(i, _)| swings[i].first().map_or(0.0, |s| s.lift) - duty * cycle)
            .collect();
        let reference = gait
            .pelvis
            .map(pos)
            .unwrap_or_else(|| pos(figure.root().expect("a figure")));
        // Body keys: at rest, at each heel strike of the steps half a stride behind the
        // landing foot, at rest again over both feet.
        let v = 2.0 * stride / cycle;
        let mut keys = vec![(0.0, 0.0, 0.0)];
        for (j, &t) in strikes.iter().enumerate().take(steps as usize) {
            keys.push((t, (j as f64 + 0.5) * stride, v));
        }
        let last_step = strikes[steps as usize - 1];
        let rest = last_step + 0.75 * cycle;
        keys.push((rest, f64::from(steps) * stride, 0.0));
        let mut plan = Plan {
            gait,
            geometry,
            swings,
            first_strike,
            cycle,
            duty,
            stride,
            steps,
            duration: Timing { rv, cycle, duty }.duration(steps),
            stand: reference.y,
            reference,
            top0: pos(figure.root().expect("a figure")),
            base: reference.y,
            // Boulic et al.: vertical oscillation of amplitude 0.015 RV (leg lengths).
            amplitude: 0.015 * rv * leg_length,
            keys,
            ground,
            strikes,
            relative_velocity: rv,
            leg_length,
            turn,
            curvature: turn.to_radians() / stride,
            transforms: vec![Rigid::IDENTITY; steps as usize + 2],
            placed,
        };
        plan.turn_steps();
        // The height the walk oscillates about: as high as every foot can reach through a
        // whole cycle of steady walking.
        let (from, to) = if plan.strikes.len() > 4 {
            (plan.strikes[1], plan.strikes[3])
        } else {
            (plan.strikes[0], *plan.strikes.last().expect("steps"))
        };
        let mut base = plan.stand - plan.amplitude;
        let n = 400;
        for i in 0..=n {
            let t = from + (to - from) * f64::from(i) / f64::from(n);
            base = base.min(plan.cap(t) - plan.amplitude * plan.wave(t));
        }
        plan.base = base;
        Ok(plan)
    }

    pub fn frames(&self) -> u32 {
        self.gait
            .frames
            .unwrap_or_else(|| (self.duration * self.gait.fps).ceil().max(1.0) as u32)
    }

    /// When step `j` (1-based) starts carrying the body: at the frame after the one its
    /// foot lands in (that frame sets the foot down by local bends, the last carrying leg
    /// still carries).
    pub(super) fn switch(&self, j: usize) -> f64 {
        let dt = self.duration / f64::from(self.frames());
        let landing = (self.strikes[j - 1] / dt - 1e-9).ceil().max(1.0);
        (landing + 1.0) * dt
    }

    /// The vertical oscillation's shape: 1 at mid single support, −1 at heel strike.
    pub(super) fn wave(&self, t: f64) -> f64 {
        let first = self.strikes[0];
        (4.0 * std::f64::consts::PI * (t - first - self.cycle / 4.0) / self.cycle).cos()
    }

    /// The body's forward displacement at `t`: a C¹ curve through the keys.
    pub(super) fn forward(&self, t: f64) -> f64 {
        let k = &self.keys;
        if t <= k[0].0 {
            return k[0].1;
        }
        for w in k.windows(2) {
            let ((t0, z0, v0), (t1, z1, v1)) = (w[0], w[1]);
            if t <= t1 {
                let h = t1 - t0;
                let s = (t - t0) / h;
                let (s2, s3) = (s * s, s * s * s);
                return (2.0 * s3 - 3.0 * s2 + 1.0) * z0
                    + (s3 - 2.0 * s2 + s) * h * v0
                    + (-2.0 * s3 + 3.0 * s2) * z1
                    + (s3 - s2) * h * v1;
            }
        }
        k.last().expect("keys").1
    }

    /// How much of the walking motion is on at `t` (0 at rest, 1 walking).
    pub(super) fn weight(&self, t: f64) -> f64 {
        let start = smooth(t / self.strikes[0]);
        let last = *self.strikes.last().expect("steps");
        let stop = 1.0 - smooth((t - last) / (0.4 * self.cycle));
        start.min(stop)
    }

    /// Pelvis rotation (about y) and list (about z), degrees.
    pub(super) fn pelvis_angles(&self, t: f64) -> (f64, f64) {
        if self.gait.pelvis.is_none() {
            return (0.0, 0.0);
        }
        let w = self.weight(t);
        // The left leg (group 0) strikes half a cycle after the first step's.
        let psi = (t - self.strikes[0]) / self.cycle - 0.5;
        let angle = 2.0 * std::f64::consts::PI * psi;
        // At left heel strike the left hip is forward: turned to the right (−); the left
        // hip is highest (list +) in the left single support.
        (
            -w * PELVIS_ROTATION * angle.cos(),
            w * PELVIS_LIST * angle.sin(),
        )
    }

    pub(super) fn pelvis_rotation(&self, t: f64) -> DQuat {
        let (r, l) = self.pelvis_angles(t);
        rotation::about(Axis::Y, r) * rotation::about(Axis::Z, l)
    }

    /// Where the reference point is meant to be, before the height is known.
    pub(super) fn hip_target(&self, leg: usize, t: f64, height: f64) -> DVec3 {
        self.trunk(t).apply(self.straight_hip(leg, t, height))
    }

    /// A hip's place at `t` in the straight walk.
    pub(super) fn straight_hip(&self, leg: usize, t: f64, height: f64) -> DVec3 {
        let r = self.reference;
        let centre = DVec3::new(r.x, height, r.z + self.forward(t));
        centre + self.pelvis_rotation(t) * (self.geometry[leg].hip0 - r)
    }

    /// Where a placed walk puts the top node at `t` (the reference point at `height`), and
    /// the global turn of its frame from its initial one: the trunk's heading, and the
    /// pelvis's rotation and list when the pelvis is the top node itself.
    pub(super) fn top_pose(&self, t: f64, height: f64) -> (DVec3, DQuat) {
        let r = self.reference;
        let trunk = self.trunk(t);
        let centre = DVec3::new(r.x, height, r.z + self.forward(t));
        let turn = if self.gait.pelvis == Some(0) {
            self.pelvis_rotation(t)
        } else {
            DQuat::IDENTITY
        };
        let top0 = self.top0;
        let position = trunk.apply(centre + turn * (top0 - r));
        (
            position,
            DQuat::from_rotation_y(trunk.yaw.to_radians()) * turn,
        )
    }

    /// The trunk's heading at `t`, degrees: the turn of every step, spread over the body's
    /// forward motion.
    pub(super) fn heading(&self, t: f64) -> f64 {
        self.turn * self.forward(t) / self.stride
    }

    /// The step whose foot carries the body at `t`: the last one landed (the closing step
    /// sets its foot down beside the last, which still carries).
    pub(super) fn carrying_step(&self, t: f64) -> usize {
        // `switch` grows with the step: the steps switched to by `t` are a prefix.
        let (mut lo, mut hi) = (0, self.steps as usize);
        while lo < hi {
            let mid = (lo + hi).div_ceil(2);
            if self.switch(mid) <= t + 1e-12 {
                lo = mid;
            } else {
                hi = mid - 1;
            }
        }
        lo
    }

    /// The leg that carries the body for step `j`: the first of its group.
    pub(super) fn carrying_leg(&self, j: usize) -> usize {
        let group = j % 2;
        self.gait
            .legs
            .iter()
            .position(|l| l.group == group)
            .unwrap_or(0)
    }

    /// The motion that carries the straight walk's trunk to the turning walk's at `t`: the
    /// carrying step's, turned about the carrying hip to the trunk's heading.
    pub(super) fn trunk(&self, t: f64) -> Rigid {
        let j = self.carrying_step(t);
        let place = self.transforms[j];
        if self.turn == 0.0 {
            return place;
        }
        let hip = place.apply(self.straight_hip(self.carrying_leg(j), t, 0.0));
        Rigid::turn_about(self.heading(t) - place.yaw, hip).after(&place)
    }

    /// Each step's placing motion, in turn. While a foot carries, its hip moves along the
    /// foot's line (the primary leg's pivots are in its plane) and the trunk turns about
    /// that hip; the next foot is set where the straight walk would set it relative to its
    /// own hip at the moment it lands, turned about that hip to the step's heading. So the
    /// trunk's motion is continuous from step to step, and every foot is as far from its
    /// hip as in the straight walk (within reach); the path is close to a circular arc.
    pub(super) fn turn_steps(&mut self) {
        for j in 1..self.transforms.len() {
            let heading = self.turn * (j.min(self.steps as usize)) as f64;
            let t = self.switch(j.min(self.steps as usize)) - 1e-6;
            let t = if j > self.steps as usize {
                self.strikes[j - 1]
            } else {
                t
            };
            let trunk = self.trunk(t);
            let hip = trunk.apply(self.straight_hip(self.carrying_leg(j), t, 0.0));
            self.transforms[j] = Rigid::turn_about(heading - trunk.yaw, hip).after(&trunk);
        }
    }

    /// The highest the reference point may be at `t`: every foot within reach.
    pub(super) fn cap(&self, t: f64) -> f64 {
        let mut cap = f64::INFINITY;
        for leg in 0..self.gait.legs.len() {
            let g = &self.geometry[leg];
            let foot = self.foot(leg, t);
            let hip = self.hip_target(leg, t, 0.0);
            let reach = g.reach() * (1.0 - 2e-4);
            let up = if self.placed {
                // The leg abducts to keep its plane through the ankle: its reach across
                // the hinge is the plane's offset, whatever the direction.
                let d = hip - foot.ankle;
                (reach * reach + g.plane_x * g.plane_x - d.x * d.x - d.z * d.z)
                    .max(0.0)
                    .sqrt()
            } else {
                let dz = g.sagittal(foot.heading, hip - foot.ankle).y;
                (reach * reach - dz * dz).max(0.0).sqrt()
            };
            cap = cap.min(foot.ankle.y + up - hip.y);
        }
        cap
    }

    pub(super) fn height(&self, t: f64) -> f64 {
        let w = self.weight(t);
        let walking = self.base + self.amplitude * self.wave(t);
        let h = self.stand + w * (walking - self.stand);
        h.min(self.cap(t))
    }
}
