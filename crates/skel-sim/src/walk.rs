//! Motor programs that walk: `walk` (a biped) and `tripod` (the six-legged dragon), one
//! framework with two leg groupings.
//!
//! The hierarchy is the paper's: a **walk cycle** (a schedule of steps: when each foot
//! lifts and lands, and where) → per-leg **stance** and **swing** phases (the support point
//! rolling heel → ball → toe; the swing foot's path) → **joint requests**. Only
//! [`Processor::bend`] moves the figure, so the processor enforces every constraint and the
//! skeleton's integrity; a request it shortens is counted and reported, never hidden.
//!
//! Each frame:
//! 1. the *primary* stance leg (the one that landed last, or the trailing leg while it rolls
//!    over its toe) is driven by **global pivots of `body`** from the ground up: about the
//!    support point (heel, ball of the foot or toe: the foot's pitch), about the ankle (the
//!    shank's), the knee (the thigh's) and the hip (the trunk's, kept upright). The support
//!    point never moves; the body's forward motion emerges from the rotations;
//! 2. the pelvis rotates and lists by pivots of `pelvis` about the primary hip;
//! 3. every other leg, and the arms, move by **local bends**: a stance leg's hip, knee and
//!    ankle bend so that its own support point stays where it is (a closed-form two-link
//!    solution in the leg's sagittal plane), a swing leg's so that its foot follows its path.
//!
//! A turning walk (`turn`, or a target `to_x`/`to_z`) does the same in each stance foot's
//! own plane: the whole figure turns rigidly about the vertical through a leaf of that foot
//! until the foot points along +z (the pivots are about `body`'s x, the global x), and back
//! after; the trunk turns to the path's heading about the supporting hip; each step's foot
//! is the straight walk's, carried by a rigid motion of the ground plane (see
//! `Plan::turn_steps`); a supporting leg that does not carry abducts to keep its foot's
//! place sideways.
//!
//! The figure's own coordinates give every length: leg segments, foot geometry and the
//! ground height are measured from the initial pose. Gait timing and amplitudes follow
//! published data (Boulic, Magnenat-Thalmann and Thalmann 1990 for the stride, cycle and
//! support durations and the vertical oscillation; see `docs/walking.md` for the sources
//! and what is ours).

use crate::motor::{Call, Default, MotorRun, Param, ParamKind, Spec};
use crate::processor::{Limit, Processor, Refusal, Request};
use crate::rotation;
use glam::{DQuat, DVec3};
use skel_model::{AngleRange, Axis, Figure, JointId, NO_PARENT};

/// One leg's joints. `ball`, `toe` and `heel` are optional: a foot without them (the
/// dragon's) stays flat on the ground while it supports.
#[derive(Clone, Debug, PartialEq)]
pub struct Leg {
    pub hip: JointId,
    pub knee: JointId,
    pub ankle: JointId,
    pub ball: Option<JointId>,
    pub toe: Option<JointId>,
    pub heel: Option<JointId>,
    /// Legs of one group swing together; the two groups alternate.
    pub group: usize,
}

/// What a walk is asked for.
#[derive(Clone, Debug, PartialEq)]
pub struct Gait {
    pub legs: Vec<Leg>,
    pub pelvis: Option<JointId>,
    /// (shoulder, elbow) of the arm on each side, left first: they swing opposite to the legs.
    pub arms: Option<[(JointId, JointId); 2]>,
    pub steps: u32,
    /// Metres to walk instead of `steps` (0: use `steps`).
    pub distance: f64,
    /// Step length, figure units (0: 0.76 × the leg length; see docs).
    pub stride: f64,
    /// Steps per minute (0: from the stride, by Boulic et al.'s law).
    pub cadence: f64,
    pub fps: f64,
    /// Frames to fit the walk into (`over`; None: as many as `fps` makes).
    pub frames: Option<u32>,
    /// Degrees the walk turns each step, + to the left (a counter-clockwise arc seen from
    /// above); 0: straight ahead.
    pub turn: f64,
    /// A point on the ground to walk to along a circular arc, (left, ahead) of the start in
    /// figure units; it sets the steps, the stride (to fit) and the turn.
    pub target: Option<(f64, f64)>,
}

/// Foot pitch (degrees, + turns the toes down) at the events of stance, and the phases of
/// the gait cycle (fractions of it, heel strike at 0) at which they happen.
const FOOT_AT_HEEL_STRIKE: f64 = -15.0;
const FOOT_FLAT: f64 = 0.08;
const HEEL_OFF: f64 = 0.34;
const FOOT_AT_TOE_ROLL: f64 = 30.0;
const FOOT_AT_TOE_OFF: f64 = 45.0;
const PELVIS_ROTATION: f64 = 4.0;
const PELVIS_LIST: f64 = 4.0;
const ARM_SWING: f64 = 15.0;
const ELBOW_FLEXION: f64 = 12.0;
/// How far inside its range (degrees) a planned ankle angle keeps: the processor's angles
/// differ from the plan's by the pelvis's motion and rounding.
const RANGE_MARGIN: f64 = 0.5;
/// The sharpest turn a step (degrees): a gentle curve, with the trunk and the stance foot
/// at most this far apart about the hip's y.
const MAX_TURN: f64 = 10.0;
/// How far off straight ahead a target may be (degrees): the arc to it turns twice this.
const MAX_TARGET_ANGLE: f64 = 60.0;

/// A leg's measured geometry.
#[derive(Clone, Debug)]
struct Geometry {
    /// Initial positions of hip, knee, ankle.
    hip0: DVec3,
    ankle0: DVec3,
    /// Thigh and shank in the sagittal plane: (y, z).
    thigh: (f64, f64),
    shank: (f64, f64),
    /// Knee range, and the sign of flexion (+1: the range reaches further above 0).
    kmin: f64,
    kmax: f64,
    sign: f64,
    /// Every joint of the foot (the ankle's subtree but the ankle) with its initial
    /// position, and whether it is carried by the ball of the foot.
    foot: Vec<(JointId, DVec3, bool)>,
    ball0: Option<DVec3>,
}

impl Geometry {
    fn lengths(&self) -> (f64, f64, f64, f64) {
        let (a, b) = (self.thigh, self.shank);
        let l1 = (a.0 * a.0 + a.1 * a.1).sqrt();
        let l2 = (b.0 * b.0 + b.1 * b.1).sqrt();
        let c = a.0 * b.0 + a.1 * b.1;
        let s = a.1 * b.0 - a.0 * b.1;
        (l1, l2, c.hypot(s), s.atan2(c).to_degrees())
    }

    /// The longest hip-to-ankle distance the knee's range allows.
    fn reach(&self) -> f64 {
        let (l1, l2, c, delta) = self.lengths();
        let k = delta.clamp(self.kmin, self.kmax);
        (l1 * l1 + l2 * l2 + 2.0 * c * (k - delta).to_radians().cos())
            .max(0.0)
            .sqrt()
    }

    /// Thigh pitch and knee angle putting the ankle at `d` (ankle − hip, (y, z)) from the
    /// hip. `current`: the knee now; `stance` keeps to the solution nearest it.
    fn solve(&self, d: (f64, f64), current: f64, stance: bool) -> (f64, f64) {
        let (l1, l2, c, delta) = self.lengths();
        let r2 = d.0 * d.0 + d.1 * d.1;
        let cos = ((r2 - l1 * l1 - l2 * l2) / (2.0 * c)).clamp(-1.0, 1.0);
        let a = cos.acos().to_degrees();
        let (plus, minus) = (delta + a, delta - a);
        // A knee that can bend one way only (the dragon's) has one branch in its range:
        // a stance keeps to the one nearest the knee now among those in range.
        let inside = |k: f64| k >= self.kmin - 1e-9 && k <= self.kmax + 1e-9;
        let k = if stance {
            let nearer = (plus - current).abs() <= (minus - current).abs();
            match (inside(plus), inside(minus)) {
                (true, false) => plus,
                (false, true) => minus,
                _ if nearer => plus,
                _ => minus,
            }
        } else if self.sign > 0.0 {
            plus
        } else {
            minus
        };
        let k = k.clamp(self.kmin, self.kmax);
        let v = add(self.thigh, rot(k, self.shank));
        let t = wrap(d.1.atan2(d.0).to_degrees() - v.1.atan2(v.0).to_degrees());
        (t, k)
    }
}

/// The ankle's x range, [`RANGE_MARGIN`] inside its bounds (unbounded if free).
fn ankle_range(figure: &Figure, leg: &Leg) -> (f64, f64) {
    match figure.axes[leg.ankle as usize]
        .get(Axis::X)
        .map(|d| d.range)
    {
        Some(AngleRange::Limited { min, max }) => {
            (min.min(max) + RANGE_MARGIN, min.max(max) - RANGE_MARGIN)
        }
        _ => (f64::NEG_INFINITY, f64::INFINITY),
    }
}

fn rot(deg: f64, v: (f64, f64)) -> (f64, f64) {
    let (s, c) = deg.to_radians().sin_cos();
    (v.0 * c - v.1 * s, v.0 * s + v.1 * c)
}

fn add(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 + b.0, a.1 + b.1)
}

fn wrap(a: f64) -> f64 {
    let mut a = a % 360.0;
    if a > 180.0 {
        a -= 360.0;
    }
    if a <= -180.0 {
        a += 360.0;
    }
    a
}

fn yz(v: DVec3) -> (f64, f64) {
    (v.y, v.z)
}

/// `v` in the sagittal plane of a leg heading `heading` degrees: (up, ahead).
fn sagittal(heading: f64, v: DVec3) -> (f64, f64) {
    yz(DQuat::from_rotation_y(-heading.to_radians()) * v)
}

/// The heading (degrees about y from +z) of a frame's z axis, seen from above.
fn heading_of(q: DQuat) -> f64 {
    let z = q * DVec3::Z;
    z.x.atan2(z.z).to_degrees()
}

fn rot3(deg: f64, v: DVec3) -> DVec3 {
    DQuat::from_rotation_x(deg.to_radians()) * v
}

fn smooth(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// The pitch (about x) of a frame whose x axis is the global x.
fn pitch(q: DQuat) -> f64 {
    let y = q * DVec3::Y;
    y.z.atan2(y.y).to_degrees()
}

/// One swing of one leg: it lifts at `lift`, lands at `land`, `to` further forward than
/// where the leg stood at the start.
#[derive(Clone, Copy, Debug)]
struct Swing {
    /// The closing step, which sets the foot down flat beside the other.
    closing: bool,
    lift: f64,
    land: f64,
    from: f64,
    to: f64,
    /// The steps (indices into the plan's step transforms) the foot lifts from and lands as.
    from_step: usize,
    step: usize,
}

/// A leg's stance: its heel strike's time, how far ahead it stands, whether it ends in a
/// lift, whether it landed flat (the initial stance, or the closing step), and the step it
/// landed as (0: the initial stance).
#[derive(Clone, Copy, Debug)]
struct Stance {
    strike: f64,
    at: f64,
    lifts: bool,
    flat: bool,
    step: usize,
}

/// A rigid motion of the ground plane: a turn about y by `yaw` degrees, then a shift.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Rigid {
    yaw: f64,
    shift: DVec3,
}

impl Rigid {
    const IDENTITY: Rigid = Rigid {
        yaw: 0.0,
        shift: DVec3::ZERO,
    };

    /// A turn by `yaw` degrees about the vertical through `centre`.
    fn turn_about(yaw: f64, centre: DVec3) -> Rigid {
        let c = DVec3::new(centre.x, 0.0, centre.z);
        Rigid {
            yaw,
            shift: c - DQuat::from_rotation_y(yaw.to_radians()) * c,
        }
    }

    fn apply(&self, p: DVec3) -> DVec3 {
        DQuat::from_rotation_y(self.yaw.to_radians()) * p + self.shift
    }

    /// `self` after `then`... that is, `self ∘ inner`: `inner` first.
    fn after(&self, inner: &Rigid) -> Rigid {
        Rigid {
            yaw: self.yaw + inner.yaw,
            shift: DQuat::from_rotation_y(self.yaw.to_radians()) * inner.shift + self.shift,
        }
    }
}

/// Where a foot is meant to be: the ankle, the foot's pitch, the toes' pitch, and the joint
/// it turns about (None: in the air).
#[derive(Clone, Copy, Debug)]
struct FootPlan {
    ankle: DVec3,
    foot: f64,
    toes: f64,
    support: Option<Support>,
    /// The direction the foot points, degrees about y from +z (+ to the left): the leg's
    /// sagittal plane.
    heading: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Support {
    Heel,
    Flat,
    Ball,
    Toe,
}

/// The planned walk: everything but the figure's state.
#[derive(Clone, Debug)]
pub struct Plan {
    gait: Gait,
    geometry: Vec<Geometry>,
    swings: Vec<Vec<Swing>>,
    /// Initial stance's virtual heel strike, per leg.
    first_strike: Vec<f64>,
    pub cycle: f64,
    pub duty: f64,
    pub stride: f64,
    pub steps: u32,
    pub duration: f64,
    /// The reference point (pelvis, or the top node) and its height at rest.
    reference: DVec3,
    stand: f64,
    base: f64,
    amplitude: f64,
    /// Heel strikes of the steps, in time order: (time, displacement of the body then).
    keys: Vec<(f64, f64, f64)>,
    ground: f64,
    strikes: Vec<f64>,
    /// Relative velocity (speed over leg length, per second).
    pub relative_velocity: f64,
    /// The highest hip's height above the ground at rest.
    pub leg_length: f64,
    /// Degrees turned each step.
    pub turn: f64,
    /// The path's curvature, radians per unit of length (0: straight ahead).
    curvature: f64,
    /// Where each step's foot is set: the straight walk's place carried by this motion
    /// (index 0: the initial stance). See [`Plan::turn_steps`].
    transforms: Vec<Rigid>,
}

impl Plan {
    /// The walk a gait asks for. An explicit stride must fit the legs' ranges (see
    /// [`Plan::range_fault`]); the default is the longest of 0.76 × the leg length, shrunk
    /// by 5% at a time, whose planned stances fit them.
    pub fn new(figure: &Figure, gait: Gait) -> Result<Plan, String> {
        if gait.stride > 0.0 {
            let plan = Plan::build(figure, gait)?;
            return match plan.range_fault(figure) {
                None => Ok(plan),
                Some(fault) => Err(format!(
                    "a stride of {} is more than the legs allow: {fault}{}",
                    crate::run::round(plan.stride),
                    plan.longest_stride(figure)
                        .map(|s| format!(
                            "; the longest that fits is about {}",
                            crate::run::round(s)
                        ))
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
                crate::run::round(plan.stride)
            )),
        }
    }

    /// The longest stride, from this plan's down by 5% at a time to a tenth of the leg
    /// length, whose planned stances fit the legs' ranges.
    fn longest_stride(&self, figure: &Figure) -> Option<f64> {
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
    fn range_fault(&self, figure: &Figure) -> Option<String> {
        let samples = (100.0 * self.duration / self.cycle).ceil().max(50.0) as u32;
        let mut knees: Vec<f64> = vec![0.0; self.gait.legs.len()];
        for i in 0..=samples {
            let t = self.duration * f64::from(i) / f64::from(samples);
            let height = self.height(t);
            for (l, leg) in self.gait.legs.iter().enumerate() {
                let plan = self.foot(l, t);
                if plan.support.is_none() {
                    continue;
                }
                let g = &self.geometry[l];
                let d = sagittal(plan.heading, plan.ankle - self.hip_target(l, t, height));
                let (thigh, knee) = g.solve(d, knees[l], true);
                knees[l] = knee;
                let reached = add(rot(thigh, g.thigh), rot(thigh + knee, g.shank));
                let miss = (reached.0 - d.0).hypot(reached.1 - d.1);
                if miss > 1e-6 * self.leg_length {
                    return Some(format!(
                        "`{}` cannot reach its foot at {:.2} s (by {:.2e})",
                        figure.name(leg.knee),
                        t,
                        miss
                    ));
                }
                let a = plan.foot - thigh - knee;
                let (lo, hi) = ankle_range(figure, leg);
                if a < lo || a > hi {
                    return Some(format!(
                        "`{}` would turn to {}° about x at {:.2} s, outside {}…{}",
                        figure.name(leg.ankle),
                        crate::run::round(a),
                        t,
                        crate::run::round(lo - RANGE_MARGIN),
                        crate::run::round(hi + RANGE_MARGIN)
                    ));
                }
            }
        }
        None
    }

    fn build(figure: &Figure, gait: Gait) -> Result<Plan, String> {
        match gait.target {
            Some((x, z)) => Plan::build_to(figure, gait, x, z),
            None => Plan::build_turning(figure, gait),
        }
    }

    /// A walk to the point (`x` to the left, `z` ahead of the start), in whole steps of
    /// about the gait's stride: first along the circular arc through it (its chord at
    /// `half` from straight ahead turns 2 × `half`), then with the turn and the stride
    /// corrected until the planned walk ends there.
    fn build_to(figure: &Figure, gait: Gait, x: f64, z: f64) -> Result<Plan, String> {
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
                crate::run::round(half.to_degrees())
            ));
        }
        let arc = if half.abs() < 1e-9 {
            chord
        } else {
            chord * half / half.sin()
        };
        let steps = (arc / straight.stride).round().max(1.0);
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

    fn build_turning(figure: &Figure, gait: Gait) -> Result<Plan, String> {
        let pos = |j: JointId| DVec3::from(figure.positions[j as usize]);
        if gait.legs.is_empty() {
            return Err("a walk needs legs".into());
        }
        let ground = figure
            .positions
            .iter()
            .map(|p| p[1])
            .fold(f64::INFINITY, f64::min);
        let mut geometry = Vec::new();
        for leg in &gait.legs {
            let (hip0, knee0, ankle0) = (pos(leg.hip), pos(leg.knee), pos(leg.ankle));
            let (kmin, kmax) = match figure.axes[leg.knee as usize].get(Axis::X).map(|d| d.range) {
                Some(AngleRange::Limited { min, max }) => (min.min(max), min.max(max)),
                Some(AngleRange::Free) => (-180.0, 180.0),
                None => {
                    return Err(format!(
                        "the knee `{}` does not declare x",
                        figure.name(leg.knee)
                    ))
                }
            };
            let sign = if -kmin > kmax { -1.0 } else { 1.0 };
            let ball_range = leg.ball.map(|b| figure.subtree(b));
            let foot = figure
                .subtree(leg.ankle)
                .skip(1)
                .map(|j| {
                    let carried = ball_range.as_ref().is_some_and(|r| r.contains(&j));
                    (j, pos(j), carried)
                })
                .collect();
            geometry.push(Geometry {
                hip0,
                ankle0,
                thigh: yz(knee0 - hip0),
                shank: yz(ankle0 - knee0),
                kmin,
                kmax,
                sign,
                foot,
                ball0: leg.ball.map(pos),
            });
        }
        let leg_length = geometry
            .iter()
            .map(|g| g.hip0.y - ground)
            .fold(0.0, f64::max);
        if leg_length <= 0.0 {
            return Err("the hips are not above the ground".into());
        }
        let stride = if gait.stride > 0.0 {
            gait.stride
        } else {
            0.76 * leg_length
        };
        let turn = gait.turn;
        if turn.abs() > MAX_TURN {
            return Err(format!(
                "the walk would turn {}° a step; at most {MAX_TURN}°",
                crate::run::round(turn)
            ));
        }
        // Boulic et al. 1990: relative length of the cycle (two steps) RL = 1.346 √RV.
        let rl = 2.0 * stride / leg_length;
        let rv = (rl / 1.346).powi(2);
        let cycle = if gait.cadence > 0.0 {
            120.0 / gait.cadence
        } else {
            rl / rv
        };
        // Support duration Ds = 0.752 Dc − 0.143 s (Boulic et al.), at least half a cycle
        // plus a little, so that a support always overlaps the next.
        let duty = ((0.752 * cycle - 0.143) / cycle).clamp(0.55, 0.8);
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
            duration: last_step + 0.95 * cycle,
            stand: reference.y,
            reference,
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
    fn switch(&self, j: usize) -> f64 {
        let dt = self.duration / f64::from(self.frames());
        let landing = (self.strikes[j - 1] / dt - 1e-9).ceil().max(1.0);
        (landing + 1.0) * dt
    }

    /// The vertical oscillation's shape: 1 at mid single support, −1 at heel strike.
    fn wave(&self, t: f64) -> f64 {
        let first = self.strikes[0];
        (4.0 * std::f64::consts::PI * (t - first - self.cycle / 4.0) / self.cycle).cos()
    }

    /// The body's forward displacement at `t`: a C¹ curve through the keys.
    fn forward(&self, t: f64) -> f64 {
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
    fn weight(&self, t: f64) -> f64 {
        let start = smooth(t / self.strikes[0]);
        let last = *self.strikes.last().expect("steps");
        let stop = 1.0 - smooth((t - last) / (0.4 * self.cycle));
        start.min(stop)
    }

    /// Pelvis rotation (about y) and list (about z), degrees.
    fn pelvis_angles(&self, t: f64) -> (f64, f64) {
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

    fn pelvis_rotation(&self, t: f64) -> DQuat {
        let (r, l) = self.pelvis_angles(t);
        rotation::about(Axis::Y, r) * rotation::about(Axis::Z, l)
    }

    /// Where the reference point is meant to be, before the height is known.
    fn hip_target(&self, leg: usize, t: f64, height: f64) -> DVec3 {
        self.trunk(t).apply(self.straight_hip(leg, t, height))
    }

    /// A hip's place at `t` in the straight walk.
    fn straight_hip(&self, leg: usize, t: f64, height: f64) -> DVec3 {
        let r = self.reference;
        let centre = DVec3::new(r.x, height, r.z + self.forward(t));
        centre + self.pelvis_rotation(t) * (self.geometry[leg].hip0 - r)
    }

    /// The trunk's heading at `t`, degrees: the turn of every step, spread over the body's
    /// forward motion.
    fn heading(&self, t: f64) -> f64 {
        self.turn * self.forward(t) / self.stride
    }

    /// The step whose foot carries the body at `t`: the last one landed (the closing step
    /// sets its foot down beside the last, which still carries).
    fn carrying_step(&self, t: f64) -> usize {
        (1..=self.steps as usize)
            .take_while(|&j| self.switch(j) <= t + 1e-12)
            .count()
    }

    /// The leg that carries the body for step `j`: the first of its group.
    fn carrying_leg(&self, j: usize) -> usize {
        let group = j % 2;
        self.gait
            .legs
            .iter()
            .position(|l| l.group == group)
            .unwrap_or(0)
    }

    /// The motion that carries the straight walk's trunk to the turning walk's at `t`: the
    /// carrying step's, turned about the carrying hip to the trunk's heading.
    fn trunk(&self, t: f64) -> Rigid {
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
    fn turn_steps(&mut self) {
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
    fn cap(&self, t: f64) -> f64 {
        let mut cap = f64::INFINITY;
        for leg in 0..self.gait.legs.len() {
            let g = &self.geometry[leg];
            let foot = self.foot(leg, t);
            let hip = self.hip_target(leg, t, 0.0);
            let reach = g.reach() * (1.0 - 2e-4);
            let dz = sagittal(foot.heading, hip - foot.ankle).1;
            let up = (reach * reach - dz * dz).max(0.0).sqrt();
            cap = cap.min(foot.ankle.y + up - hip.y);
        }
        cap
    }

    fn height(&self, t: f64) -> f64 {
        let w = self.weight(t);
        let walking = self.base + self.amplitude * self.wave(t);
        let h = self.stand + w * (walking - self.stand);
        h.min(self.cap(t))
    }

    /// The leg's stance at `t`, if it is in one: (time of heel strike, displacement, whether
    /// it ends in a lift, whether it is the first).
    fn stance(&self, leg: usize, t: f64) -> Result<Stance, Swing> {
        let swings = &self.swings[leg];
        let mut stance = Stance {
            strike: self.first_strike[leg],
            at: 0.0,
            lifts: true,
            flat: true,
            step: 0,
        };
        for s in swings {
            if t < s.lift {
                return Ok(stance);
            }
            if t < s.land {
                return Err(*s);
            }
            stance.strike = s.land;
            stance.at = s.to;
            stance.flat = s.closing;
            stance.step = s.step;
        }
        stance.lifts = false;
        Ok(stance)
    }

    /// A foot's pose in stance, `psi` cycles after its heel strike.
    #[allow(clippy::too_many_arguments)]
    fn stance_foot(
        &self,
        leg: usize,
        psi: f64,
        at: f64,
        step: usize,
        lifts: bool,
        first: bool,
    ) -> FootPlan {
        let mut plan = self.straight_stance_foot(leg, psi, at, lifts, first);
        let place = self.transforms[step];
        plan.ankle = place.apply(plan.ankle);
        plan.heading = place.yaw;
        plan
    }

    fn straight_stance_foot(
        &self,
        leg: usize,
        psi: f64,
        at: f64,
        lifts: bool,
        first: bool,
    ) -> FootPlan {
        let g = &self.geometry[leg];
        let l = &self.gait.legs[leg];
        let shift = DVec3::new(0.0, 0.0, at);
        let flat = FootPlan {
            ankle: g.ankle0 + shift,
            foot: 0.0,
            toes: 0.0,
            support: Some(Support::Flat),
            heading: 0.0,
        };
        let lift = self.duty;
        let roll = l.ball.is_some() && l.toe.is_some();
        if psi < FOOT_FLAT && !first {
            let Some(heel) = l.heel else { return flat };
            let f = FOOT_AT_HEEL_STRIKE * (1.0 - smooth(psi / FOOT_FLAT));
            let heel0 = self.pos0(heel);
            return FootPlan {
                ankle: heel0 + shift - rot3(f, heel0 - g.ankle0),
                foot: f,
                toes: f,
                support: Some(Support::Heel),
                heading: 0.0,
            };
        }
        if !roll || !lifts || psi < HEEL_OFF {
            return flat;
        }
        let ball0 = g.ball0.expect("a ball");
        let toe0 = self.pos0(l.toe.expect("a toe"));
        let toe_roll = lift - 0.06;
        if psi < toe_roll {
            let f = FOOT_AT_TOE_ROLL * smooth((psi - HEEL_OFF) / (toe_roll - HEEL_OFF));
            return FootPlan {
                ankle: ball0 + shift - rot3(f, ball0 - g.ankle0),
                foot: f,
                toes: 0.0,
                support: Some(Support::Ball),
                heading: 0.0,
            };
        }
        let s = ((psi - toe_roll) / (lift - toe_roll)).min(1.0);
        let f = FOOT_AT_TOE_ROLL + (FOOT_AT_TOE_OFF - FOOT_AT_TOE_ROLL) * s;
        let toes = f - FOOT_AT_TOE_ROLL;
        let ball = toe0 + shift - rot3(toes, toe0 - ball0);
        FootPlan {
            ankle: ball - rot3(f, ball0 - g.ankle0),
            foot: f,
            toes,
            support: Some(Support::Toe),
            heading: 0.0,
        }
    }

    fn pos0(&self, j: JointId) -> DVec3 {
        for g in &self.geometry {
            for &(p, at, _) in &g.foot {
                if p == j {
                    return at;
                }
            }
        }
        unreachable!("a foot joint")
    }

    fn foot(&self, leg: usize, t: f64) -> FootPlan {
        match self.stance(leg, t) {
            Ok(st) => self.stance_foot(
                leg,
                (t - st.strike) / self.cycle,
                st.at,
                st.step,
                st.lifts,
                st.flat,
            ),
            Err(s) => {
                let first = self.swings[leg].first().is_some_and(|f| f.lift == s.lift);
                let start_strike = if first {
                    self.first_strike[leg]
                } else {
                    s.lift - self.duty * self.cycle
                };
                // A leg that lifts at the very start lifts a flat foot.
                let a = if first && s.lift <= 1e-9 {
                    self.stance_foot(leg, 0.0, s.from, s.from_step, false, true)
                } else {
                    self.stance_foot(
                        leg,
                        (s.lift - start_strike) / self.cycle,
                        s.from,
                        s.from_step,
                        true,
                        first,
                    )
                };
                let b = self.stance_foot(leg, 0.0, s.to, s.step, true, s.closing);
                let u = (t - s.lift) / (s.land - s.lift);
                let e = smooth(u);
                let g = &self.geometry[leg];
                let mut ankle = a.ankle.lerp(b.ankle, e);
                let foot = a.foot + (b.foot - a.foot) * e;
                let toes = a.toes + (b.toes - a.toes) * e;
                let leg_length = g.hip0.y - self.ground;
                ankle.y += 0.08 * leg_length * (std::f64::consts::PI * u).sin();
                // No foot joint below the ground.
                let lowest = self
                    .foot_points(leg, ankle, foot, toes)
                    .fold(f64::INFINITY, f64::min);
                if lowest < self.ground {
                    ankle.y += self.ground - lowest;
                }
                FootPlan {
                    ankle,
                    foot,
                    toes,
                    support: None,
                    heading: a.heading + (b.heading - a.heading) * e,
                }
            }
        }
    }

    fn foot_points(
        &self,
        leg: usize,
        ankle: DVec3,
        foot: f64,
        toes: f64,
    ) -> impl Iterator<Item = f64> + '_ {
        let g = &self.geometry[leg];
        g.foot.iter().map(move |&(_, p0, carried)| {
            if carried {
                let b0 = g.ball0.expect("carried by a ball");
                let ball = ankle + rot3(foot, b0 - g.ankle0);
                (ball + rot3(toes, p0 - b0)).y
            } else {
                (ankle + rot3(foot, p0 - g.ankle0)).y
            }
        })
    }

    /// The ankle's angle during a swing: from its value at the lift to its value at the
    /// heel strike, each as the plan puts the leg then, kept inside the ankle's range.
    fn swing_ankle(&self, leg: usize, t: f64, figure: &Figure) -> f64 {
        let Err(s) = self.stance(leg, t) else {
            return 0.0;
        };
        let angle_at = |time: f64, plan: FootPlan| {
            let g = &self.geometry[leg];
            let hip = self.hip_target(leg, time, self.height(time));
            let (thigh, knee) = g.solve(sagittal(plan.heading, plan.ankle - hip), 0.0, false);
            plan.foot - thigh - knee
        };
        let before = self.foot(leg, s.lift - 1e-9);
        let after = self.stance_foot(leg, 0.0, s.to, s.step, true, s.closing);
        let a = angle_at(s.lift, before);
        let b = angle_at(s.land, after);
        let e = smooth((t - s.lift) / (s.land - s.lift));
        let alpha = a + (b - a) * e;
        let (lo, hi) = ankle_range(figure, &self.gait.legs[leg]);
        alpha.clamp(lo, hi)
    }

    /// How high above the ground a swinging foot's lowest joint keeps at `t`.
    fn clearance(&self, leg: usize, t: f64) -> f64 {
        let Err(s) = self.stance(leg, t) else {
            return 0.0;
        };
        let u = ((t - s.lift) / (s.land - s.lift)).clamp(0.0, 1.0);
        let g = &self.geometry[leg];
        0.03 * (g.hip0.y - self.ground) * (std::f64::consts::PI * u).sin()
    }

    /// The ball of the foot's angle during a swing.
    fn swing_toes(&self, leg: usize, t: f64) -> f64 {
        let Err(s) = self.stance(leg, t) else {
            return 0.0;
        };
        let before = self.foot(leg, s.lift - 1e-9);
        let e = smooth((t - s.lift) / (s.land - s.lift));
        (before.toes - before.foot) * (1.0 - e)
    }

    /// The stance leg that carries the body at `t`: the one that landed last, unless
    /// another is rolling over its toe.
    fn primary(&self, t: f64) -> Option<usize> {
        let mut best: Option<(usize, f64)> = None;
        for leg in 0..self.gait.legs.len() {
            if let Ok(Stance { strike, flat, .. }) = self.stance(leg, t) {
                if self.curvature == 0.0 && self.foot(leg, t).support == Some(Support::Toe) {
                    return Some(leg);
                }
                // The closing step's foot is set down beside the other, which still carries.
                let strike = if flat { strike - 1e6 } else { strike };
                // Within a group, the first leg listed.
                if best.is_none_or(|(_, s)| strike > s + 1e-9) {
                    best = Some((leg, strike));
                }
            }
        }
        best.map(|(l, _)| l)
    }
}

/// A walk running on a processor.
pub struct Walk {
    plan: Plan,
    body: JointId,
    frames: u32,
    /// Requests the processor shortened (a bug in the walk if not 0), and the first limit.
    pub shortened: u32,
    pub limit: Option<Limit>,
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
            plan,
            frames,
            shortened: 0,
            limit: None,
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

    /// Moves leg `i` by local bends of hip, knee, ankle (and ball of the foot) so that its
    /// foot is where `plan` puts it: still, if it supports; on its path, if it swings.
    ///
    /// With `abduct` (where the ankle is), the hip also turns the leg's plane about the
    /// foot's forward axis, so that the ankle keeps its place sideways too: a supporting leg
    /// that is not the primary, whose hip the trunk carries off its foot's line in a turn.
    /// The ankle turns the foot back to its planned pitch, without a roll.
    fn place(
        &mut self,
        sim: &mut Processor,
        i: usize,
        plan: FootPlan,
        t: f64,
        abduct: Option<DVec3>,
    ) -> Result<(), (Request, Refusal)> {
        let leg = self.plan.gait.legs[i].clone();
        let leg = &leg;
        let mut plan = plan;
        let g = self.plan.geometry[i].clone();
        let hip = sim.position(leg.hip);
        let knee_now = sim.angles(leg.knee)[0];
        let facing = DQuat::from_rotation_y(plan.heading.to_radians());
        // The abduction: the leg, bent in its plane, keeps its ankle `ox` sideways of the
        // hip; tilting that plane by `beta` about the foot's forward axis reaches `v`.
        let mut beta = 0.0;
        if let Some(ankle) = abduct {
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
        if plan.support.is_some() {
            self.beta[i] = beta;
        }
        // The ankle's place in the leg's (tilted) plane: (down, ahead).
        let in_plane = |ankle: DVec3| {
            let v = DQuat::from_rotation_z(-beta.to_radians()) * (facing.inverse() * (ankle - hip));
            (v.y, v.z)
        };
        let (mut thigh, mut knee) = g.solve(in_plane(plan.ankle), knee_now, plan.support.is_some());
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
                (thigh, knee) = g.solve(in_plane(plan.ankle), knee_now, false);
            }
            plan.foot = thigh + knee + alpha;
        }
        let parent = sim.figure().parent[leg.hip as usize];
        let pframe = if parent == NO_PARENT {
            DQuat::IDENTITY
        } else {
            sim.pose().frames[parent as usize]
        };
        // The thigh in the leg's sagittal plane, which faces the foot's heading.
        let thigh_frame = facing
            * DQuat::from_rotation_z(beta.to_radians())
            * DQuat::from_rotation_x(thigh.to_radians());
        let relative = pframe.inverse() * thigh_frame;
        let axes = sim.figure().axes[leg.hip as usize];
        let mut previous = [0.0; 3];
        previous[..axes.len()].copy_from_slice(sim.angles(leg.hip));
        let target = rotation::decompose(relative, &axes, previous);
        for (slot, decl) in axes.iter().enumerate() {
            let d = target.angles[slot] - sim.angles(leg.hip)[slot];
            self.issue(sim, Request::bend(leg.hip, decl.axis, d))?;
        }
        let d = knee - sim.angles(leg.knee)[0];
        self.issue(sim, Request::bend(leg.knee, Axis::X, d))?;
        let ankle_axes = sim.figure().axes[leg.ankle as usize];
        // In the leg's plane only x turns (and a roll left from an abduction goes);
        // otherwise the foot's pitch in its own plane, decomposed in the ankle's axes.
        let ankle = if beta == 0.0 {
            let mut a = [0.0; 3];
            if let Some(slot) = ankle_axes.iter().position(|d| d.axis == Axis::X) {
                a[slot] = plan.foot - (thigh + knee);
            }
            a
        } else {
            let shank = thigh_frame * DQuat::from_rotation_x(knee.to_radians());
            let foot = facing * DQuat::from_rotation_x(plan.foot.to_radians());
            let mut previous = [0.0; 3];
            previous[..ankle_axes.len()].copy_from_slice(sim.angles(leg.ankle));
            rotation::decompose(shank.inverse() * foot, &ankle_axes, previous).angles
        };
        for (slot, decl) in ankle_axes.iter().enumerate() {
            let d = ankle[slot] - sim.angles(leg.ankle)[slot];
            self.issue(sim, Request::bend(leg.ankle, decl.axis, d))?;
        }
        if let Some(ball) = leg.ball {
            let d = (plan.toes - plan.foot) - sim.angles(ball)[0];
            self.issue(sim, Request::bend(ball, Axis::X, d))?;
        }
        Ok(())
    }

    /// Frame `frame` (0-based) of the walk's frames.
    pub fn step(&mut self, sim: &mut Processor, frame: u32) -> Result<(), (Request, Refusal)> {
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
            let knee_now = sim.angles(leg.knee)[0];
            let (thigh, knee) = g.solve(sagittal(plan.heading, plan.ankle - hip), knee_now, true);
            // The pivots below are about `body`'s x, the global x: they work in the stance
            // foot's plane only while the foot points along +z. So the whole figure first
            // turns rigidly about the vertical through a leaf of that foot (a leaf has no
            // orientation to keep, and is on the axis) until it does, by the foot's heading
            // as measured, and turns back at the end; the foot itself ends where it was.
            // Pitches are of the segment *from* the hip down: the ankle-to-hip chain is the
            // same rotations.
            let shank = thigh + knee;
            let about_x = |sim: &Processor, j: JointId| pitch(sim.pose().frames[j as usize]);
            let foot_now = about_x(sim, leg.ankle);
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
            let d = shank - about_x(sim, leg.knee);
            self.issue(sim, Request::pivot(body, &[leg.ankle], Axis::X, d))?;
            let d = thigh - about_x(sim, leg.hip);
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
        if let Some(arms) = self.plan.gait.arms {
            let w = self.plan.weight(t);
            let psi = (t - self.plan.strikes[0]) / self.plan.cycle;
            let c = (2.0 * std::f64::consts::PI * psi).cos();
            // At the right heel strike (psi 0) the left arm is forward (flexion, x −).
            for (side, &(shoulder, elbow)) in arms.iter().enumerate() {
                let s = if side == 0 { -c } else { c };
                let target = w * ARM_SWING * s;
                let d = target - sim.angles(shoulder)[0];
                self.issue(sim, Request::bend(shoulder, Axis::X, d))?;
                let flex = -w * (ELBOW_FLEXION + 0.5 * ELBOW_FLEXION * (1.0 - s));
                let d = flex - sim.angles(elbow)[0];
                self.issue(sim, Request::bend(elbow, Axis::X, d))?;
            }
        }
        Ok(())
    }
}

impl MotorRun for Walk {
    fn step(&mut self, sim: &mut Processor, frame: u32) -> Result<(), (Request, Refusal)> {
        Walk::step(self, sim, frame)
    }

    fn shortfall(&self) -> Option<(String, Limit)> {
        let limit = self.limit?;
        Some((
            format!(
                "the walk asked for more than the figure's ranges allow {} times",
                self.shortened
            ),
            limit,
        ))
    }
}

const HUMAN_LEFT: &[&str] = &[
    "l_hip",
    "l_knee",
    "l_ankle",
    "l_balloffoot",
    "l_toe",
    "l_heel",
];
const HUMAN_RIGHT: &[&str] = &[
    "r_hip",
    "r_knee",
    "r_ankle",
    "r_balloffoot",
    "r_toe",
    "r_heel",
];

/// `walk`: a biped, the paper's straight-ahead gait.
pub static WALK: Spec = Spec {
    name: "walk",
    summary: "Walk straight ahead on level ground: support by global pivots about the heel, ball and toe in turn, swing by bends of hip, knee and ankle, pelvis rotation and list, arms swinging opposite to the legs.",
    params: &[
        Param { name: "steps", kind: ParamKind::Number { min: 1.0, max: 10000.0 }, default: Default::Number(8.0), help: "how many steps" },
        Param { name: "distance", kind: ParamKind::Number { min: 0.0, max: 1.0e6 }, default: Default::Number(0.0), help: "how far to walk instead (figure units; 0: use steps)" },
        Param { name: "stride", kind: ParamKind::Number { min: 0.0, max: 1.0e4 }, default: Default::Number(0.0), help: "step length (0: 0.76 × the leg length, or the longest below it that the ankles' ranges allow)" },
        Param { name: "cadence", kind: ParamKind::Number { min: 0.0, max: 400.0 }, default: Default::Number(0.0), help: "steps per minute (0: from the stride, Boulic et al. 1990)" },
        Param { name: "fps", kind: ParamKind::Number { min: 1.0, max: 1000.0 }, default: Default::Number(30.0), help: "frames per second" },
        Param { name: "turn", kind: ParamKind::Number { min: -MAX_TURN, max: MAX_TURN }, default: Default::Number(0.0), help: "degrees to turn each step, + to the left (0: straight ahead)" },
        Param { name: "to_x", kind: ParamKind::Number { min: -1.0e6, max: 1.0e6 }, default: Default::Number(0.0), help: "a target to walk to along an arc: how far to the left of the start (figure units; with to_z, sets steps, stride and turn)" },
        Param { name: "to_z", kind: ParamKind::Number { min: -1.0e6, max: 1.0e6 }, default: Default::Number(0.0), help: "a target to walk to along an arc: how far ahead of the start (figure units; to_x 0 to_z 0: no target)" },
        Param { name: "left", kind: ParamKind::Joints(6), default: Default::Joints(HUMAN_LEFT), help: "the left leg: hip knee ankle ball toe heel" },
        Param { name: "right", kind: ParamKind::Joints(6), default: Default::Joints(HUMAN_RIGHT), help: "the right leg: hip knee ankle ball toe heel" },
        Param { name: "pelvis", kind: ParamKind::Joints(1), default: Default::Joints(&["pelvis"]), help: "the pelvis (rotation and list)" },
        Param { name: "arms", kind: ParamKind::Joints(4), default: Default::Joints(&["l_shoulder", "l_elbow", "r_shoulder", "r_elbow"]), help: "shoulder and elbow, left then right" },
    ],
    validate,
    start,
    frames: Some(frames_of),
};

const DRAGON_LEGS: &[&str] = &[
    "l_fshoulder",
    "l_felbow",
    "l_fwrist",
    "r_mshoulder",
    "r_melbow",
    "r_mwrist",
    "l_hip",
    "l_hknee",
    "l_hankle",
    "r_fshoulder",
    "r_felbow",
    "r_fwrist",
    "l_mshoulder",
    "l_melbow",
    "l_mwrist",
    "r_hip",
    "r_hknee",
    "r_hankle",
];

/// `tripod`: six legs in two tripods (the first three legs, then the other three).
pub static TRIPOD: Spec = Spec {
    name: "tripod",
    summary: "Walk a six-legged figure with a tripod gait: the walk's framework with the legs grouped in two tripods that alternate.",
    params: &[
        Param { name: "steps", kind: ParamKind::Number { min: 1.0, max: 10000.0 }, default: Default::Number(8.0), help: "how many steps" },
        Param { name: "distance", kind: ParamKind::Number { min: 0.0, max: 1.0e6 }, default: Default::Number(0.0), help: "how far to walk instead (figure units; 0: use steps)" },
        Param { name: "stride", kind: ParamKind::Number { min: 0.0, max: 1.0e4 }, default: Default::Number(0.0), help: "step length (0: 0.76 × the leg length, or the longest below it that the ankles' ranges allow)" },
        Param { name: "cadence", kind: ParamKind::Number { min: 0.0, max: 400.0 }, default: Default::Number(0.0), help: "steps per minute (0: from the stride)" },
        Param { name: "fps", kind: ParamKind::Number { min: 1.0, max: 1000.0 }, default: Default::Number(30.0), help: "frames per second" },
        Param { name: "legs", kind: ParamKind::Joints(18), default: Default::Joints(DRAGON_LEGS), help: "six legs, hip knee ankle each: the first tripod, then the second" },
    ],
    validate,
    start,
    frames: Some(frames_of),
};

/// A checked call's value of the parameter `name`, if its program has one.
fn arg_of<'a>(call: &'a Call, name: &str) -> Option<&'a crate::motor::Arg> {
    let i = call.spec.params.iter().position(|p| p.name == name)?;
    Some(&call.args[i])
}

/// A checked call's value of the parameter `name`, which its program has.
fn arg<'a>(call: &'a Call, name: &str) -> &'a crate::motor::Arg {
    arg_of(call, name).expect("a parameter of the spec")
}

/// The gait a checked call asks for.
pub fn gait_of(call: &Call) -> Gait {
    let n = |name: &str| arg(call, name).number();
    // `tripod` does not turn (yet): with two supporting legs besides the primary, the
    // abduction of a turn is not enough to keep them still (docs/walking.md).
    let turning = |name: &str| arg_of(call, name).map_or(0.0, |a| a.number());
    let (x, z) = (turning("to_x"), turning("to_z"));
    let mut gait = Gait {
        legs: Vec::new(),
        pelvis: None,
        arms: None,
        steps: n("steps") as u32,
        distance: n("distance"),
        stride: n("stride"),
        cadence: n("cadence"),
        fps: n("fps"),
        frames: (call.frames > 1).then_some(call.frames),
        turn: turning("turn"),
        target: (x != 0.0 || z != 0.0).then_some((x, z)),
    };
    if call.spec.name == "walk" {
        for (group, side) in [(0, "left"), (1, "right")] {
            let j = arg(call, side).joints();
            gait.legs.push(Leg {
                hip: j[0],
                knee: j[1],
                ankle: j[2],
                ball: Some(j[3]),
                toe: Some(j[4]),
                heel: Some(j[5]),
                group,
            });
        }
        gait.pelvis = Some(arg(call, "pelvis").joints()[0]);
        let a = arg(call, "arms").joints();
        gait.arms = Some([(a[0], a[1]), (a[2], a[3])]);
    } else {
        let j = arg(call, "legs").joints();
        for (i, leg) in j.chunks(3).enumerate() {
            gait.legs.push(Leg {
                hip: leg[0],
                knee: leg[1],
                ankle: leg[2],
                ball: None,
                toe: None,
                heel: None,
                group: i / 3,
            });
        }
    }
    gait
}

fn validate(call: &Call, figure: &Figure) -> Result<(), String> {
    let body = figure.root().ok_or("the figure is empty")?;
    if figure.axes[body as usize].iter().next().map(|d| d.axis) != Some(Axis::X) {
        return Err(format!(
            "`{}` pivots `{}` about x, which must be its first declared axis",
            call.spec.name,
            figure.name(body)
        ));
    }
    let gait = gait_of(call);
    if (gait.turn != 0.0 || gait.target.is_some())
        && figure.axes[body as usize].get(Axis::Y).is_none()
    {
        return Err(format!(
            "`{}` turns `{}` about y to change its heading, which it does not declare",
            call.spec.name,
            figure.name(body)
        ));
    }
    let below = |low: JointId, high: JointId| figure.subtree(high).contains(&low) && low != high;
    for leg in &gait.legs {
        let (h, k, a) = (leg.hip, leg.knee, leg.ankle);
        if !below(a, k) || !below(k, h) {
            return Err(format!(
                "`{}` needs each ankle below its knee below its hip: `{}`, `{}`, `{}` are not a leg",
                call.spec.name,
                figure.name(h),
                figure.name(k),
                figure.name(a)
            ));
        }
        for (j, axis) in [(h, Axis::X), (k, Axis::X), (a, Axis::X)] {
            if figure.axes[j as usize].get(axis).is_none() {
                return Err(format!("`{}` does not declare x", figure.name(j)));
            }
        }
        for j in [leg.ball, leg.toe, leg.heel].into_iter().flatten() {
            if !below(j, a) {
                return Err(format!(
                    "`{}` is not part of the foot below `{}`",
                    figure.name(j),
                    figure.name(a)
                ));
            }
        }
        if let Some(b) = leg.ball {
            if figure.axes[b as usize].get(Axis::X).is_none() {
                return Err(format!("`{}` does not declare x", figure.name(b)));
            }
        }
    }
    if figure
        .positions
        .iter()
        .any(|p| !p.iter().all(|c| c.is_finite()))
    {
        return Err("the figure has no coordinates".into());
    }
    Plan::new(figure, gait).map(|_| ())
}

fn start(call: &Call, sim: &Processor) -> Box<dyn MotorRun> {
    let gait = gait_of(call);
    let over = (call.frames > 1).then_some(call.frames);
    Box::new(Walk::new(sim, gait, over).expect("validated"))
}

/// The frames a call makes without `over`.
pub fn frames_of(call: &Call, figure: &Figure) -> u32 {
    Plan::new(figure, gait_of(call)).map_or(1, |p| p.frames())
}
