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
//! A figure with initial orientations (an imported one: a knee's hinge need not be the
//! global x), a top node whose first axis is not x, feet over made heels, or a pelvis that
//! is the top node, is walked *placed* (`Plan::placed`, docs/walking.md): the same plan,
//! but the trunk is moved by rigid motions of the whole figure (turns of `body` about
//! itself and about a leaf, `motor::rigid`) and every leg is placed from its hip in its own
//! frame, each joint's angles decomposed in its own axes.
//!
//! The figure's own coordinates give every length: leg segments, foot geometry and the
//! ground height are measured from the initial pose. Gait timing and amplitudes follow
//! published data (Boulic, Magnenat-Thalmann and Thalmann 1990 for the stride, cycle and
//! support durations and the vertical oscillation; see `docs/walking.md` for the sources
//! and what is ours).

mod drive;
mod feet;
mod geometry;
mod plan;

pub use drive::Walk;
pub(crate) use drive::{about_x, flat_pose, set_placed_leg};
pub(crate) use geometry::Geometry;
pub use plan::Plan;

use crate::motor::{roles, Call, MotorRun, Param, ParamDefault, ParamKind, Spec};
use crate::processor::Processor;
use plan::{MAX_STEPS, MAX_TURN};
use skel_diagnostics::Diagnostic;
use skel_model::{Axis, Figure, JointId};

/// One leg's joints. `ball`, `toe` and `heel` are optional: a foot without them (the
/// dragon's) stays flat on the ground while it supports; a foot with a ball and a toe but
/// no heel joint (motion capture's `foot toes toes_end`) rolls over a heel point made from
/// the foot ([`roles::made_heel`]).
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
    /// Figure units per second (0: from the stride): sets the stride and the cadence by
    /// Boulic et al.'s relations (`plan::stride_for_speed`).
    pub speed: f64,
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

/// The left (0) or right (1) leg of a biped, found from the structure: hip knee ankle
/// ball toe heel, the ankle standing for the heel when the foot has no heel joint (the
/// walk then makes a heel point from the foot).
fn biped_leg(figure: &Figure, side: usize) -> Result<Vec<JointId>, Box<Diagnostic>> {
    let roles = roles::find(figure);
    let found = roles.walk_legs(figure, "walk")?[side];
    let leg = &found.leg;
    match (leg.ball, leg.toe, leg.heel) {
        (Some(ball), Some(toe), heel) => Ok(vec![
            leg.hip,
            leg.knee,
            leg.ankle,
            ball,
            toe,
            heel.unwrap_or(leg.ankle),
        ]),
        _ => Err(roles.refusal(
            figure,
            "walk",
            format!(
                "`walk` rolls each foot over its heel, ball and toe: the {} foot below `{}` has {}",
                found.side.word(),
                figure.name(leg.ankle),
                roles::missing_foot_points(leg)
            ),
        )),
    }
}

fn left_leg(figure: &Figure) -> Result<Vec<JointId>, Box<Diagnostic>> {
    biped_leg(figure, 0)
}

fn right_leg(figure: &Figure) -> Result<Vec<JointId>, Box<Diagnostic>> {
    biped_leg(figure, 1)
}

/// The pelvis found from the structure: the legs' nearest common ancestor, the top node
/// itself when the legs hang from it.
fn pelvis(figure: &Figure) -> Result<Vec<JointId>, Box<Diagnostic>> {
    Ok(roles::find(figure).pelvis.into_iter().collect())
}

/// Shoulder and elbow, left then right; none (no arm swing) without an arm on each side.
fn arms(figure: &Figure) -> Result<Vec<JointId>, Box<Diagnostic>> {
    let roles = roles::find(figure);
    Ok(roles
        .arm_pair()
        .map(|[l, r]| vec![l.shoulder, l.elbow, r.shoulder, r.elbow])
        .unwrap_or_default())
}

/// `walk`: a biped, the paper's straight-ahead gait.
pub static WALK: Spec = Spec {
    name: "walk",
    summary: "Walk straight ahead on level ground: support by global pivots about the heel, ball and toe in turn, swing by bends of hip, knee and ankle, pelvis rotation and list, arms swinging opposite to the legs.",
    params: &[
        Param { name: "steps", kind: ParamKind::Number { min: 1.0, max: MAX_STEPS as f64 }, default: ParamDefault::Number(8.0), help: "how many steps" },
        Param { name: "distance", kind: ParamKind::Number { min: 0.0, max: 1.0e6 }, default: ParamDefault::Number(0.0), help: "how far to walk instead (figure units; 0: use steps)" },
        Param { name: "stride", kind: ParamKind::Number { min: 0.0, max: 1.0e4 }, default: ParamDefault::Number(0.0), help: "step length (0: 0.76 × the leg length, or the longest below it that the ankles' ranges allow)" },
        Param { name: "cadence", kind: ParamKind::Number { min: 0.0, max: 400.0 }, default: ParamDefault::Number(0.0), help: "steps per minute (0: from the stride, Boulic et al. 1990)" },
        Param { name: "speed", kind: ParamKind::Number { min: 0.0, max: 1.0e4 }, default: ParamDefault::Number(0.0), help: "figure units per second (0: from the stride); sets the stride and the cadence by Boulic et al. 1990, for speeds up to 3 leg lengths a second" },
        Param { name: "fps", kind: ParamKind::Number { min: 1.0, max: 1000.0 }, default: ParamDefault::Number(30.0), help: "frames per second" },
        Param { name: "turn", kind: ParamKind::Number { min: -MAX_TURN, max: MAX_TURN }, default: ParamDefault::Number(0.0), help: "degrees to turn each step, + to the left (0: straight ahead)" },
        Param { name: "to_x", kind: ParamKind::Number { min: -1.0e6, max: 1.0e6 }, default: ParamDefault::Number(0.0), help: "a target to walk to along an arc: how far to the left of the start (figure units; with to_z, sets steps, stride and turn)" },
        Param { name: "to_z", kind: ParamKind::Number { min: -1.0e6, max: 1.0e6 }, default: ParamDefault::Number(0.0), help: "a target to walk to along an arc: how far ahead of the start (figure units; to_x 0 to_z 0: no target)" },
        Param { name: "left", kind: ParamKind::Joints(6), default: ParamDefault::Roles(left_leg), help: "the left leg: hip knee ankle ball toe heel, the ankle again as the heel for a foot without one (a heel point is then made from the foot; default: found from the figure's tree and coordinates, as `skelsim walk --roles` shows)" },
        Param { name: "right", kind: ParamKind::Joints(6), default: ParamDefault::Roles(right_leg), help: "the right leg: hip knee ankle ball toe heel (default: found, as `left`)" },
        Param { name: "pelvis", kind: ParamKind::Joints(1), default: ParamDefault::Roles(pelvis), help: "the pelvis (rotation and list; default: the legs' nearest common ancestor, the top node when the legs hang from it)" },
        Param { name: "arms", kind: ParamKind::Joints(4), default: ParamDefault::Roles(arms), help: "shoulder and elbow, left then right (default: found from the structure; none, no arm swing, without one on each side)" },
    ],
    validate,
    start,
    frames: Some(frames_of),
    fewest_frames: Some(fewest_frames),
};

/// Six legs found from the structure, hip knee ankle each: left front, right middle, left
/// hind (the first tripod), then right front, left middle, right hind.
fn tripod_legs(figure: &Figure) -> Result<Vec<JointId>, Box<Diagnostic>> {
    let roles = roles::find(figure);
    let tripods = roles.tripods(figure)?;
    Ok(tripods
        .iter()
        .flatten()
        .flat_map(|l| [l.leg.hip, l.leg.knee, l.leg.ankle])
        .collect())
}

/// `tripod`: six legs in two tripods (the first three legs, then the other three).
pub static TRIPOD: Spec = Spec {
    name: "tripod",
    summary: "Walk a six-legged figure with a tripod gait: the walk's framework with the legs grouped in two tripods that alternate.",
    params: &[
        Param { name: "steps", kind: ParamKind::Number { min: 1.0, max: MAX_STEPS as f64 }, default: ParamDefault::Number(8.0), help: "how many steps" },
        Param { name: "distance", kind: ParamKind::Number { min: 0.0, max: 1.0e6 }, default: ParamDefault::Number(0.0), help: "how far to walk instead (figure units; 0: use steps)" },
        Param { name: "stride", kind: ParamKind::Number { min: 0.0, max: 1.0e4 }, default: ParamDefault::Number(0.0), help: "step length (0: 0.76 × the leg length, or the longest below it that the ankles' ranges allow)" },
        Param { name: "cadence", kind: ParamKind::Number { min: 0.0, max: 400.0 }, default: ParamDefault::Number(0.0), help: "steps per minute (0: from the stride)" },
        Param { name: "fps", kind: ParamKind::Number { min: 1.0, max: 1000.0 }, default: ParamDefault::Number(30.0), help: "frames per second" },
        Param { name: "legs", kind: ParamKind::Joints(18), default: ParamDefault::Roles(tripod_legs), help: "six legs, hip knee ankle each: the first tripod, then the second (default: found from the figure's tree and coordinates: left front, right middle, left hind, then the others)" },
    ],
    validate,
    start,
    frames: Some(frames_of),
    fewest_frames: Some(fewest_frames),
};

/// The gait a checked call asks for.
pub fn gait_of(call: &Call) -> Gait {
    let n = |name: &str| call.arg(name).number();
    // `tripod` does not turn (yet): with two supporting legs besides the primary, the
    // abduction of a turn is not enough to keep them still (docs/walking.md).
    let turning = |name: &str| call.arg_of(name).map_or(0.0, |a| a.number());
    let (x, z) = (turning("to_x"), turning("to_z"));
    let mut gait = Gait {
        legs: Vec::new(),
        pelvis: None,
        arms: None,
        steps: n("steps") as u32,
        distance: n("distance"),
        stride: n("stride"),
        speed: turning("speed"),
        cadence: n("cadence"),
        fps: n("fps"),
        frames: (call.frames > 1).then_some(call.frames),
        turn: turning("turn"),
        target: (x != 0.0 || z != 0.0).then_some((x, z)),
    };
    if call.spec.name == "walk" {
        for (group, side) in [(0, "left"), (1, "right")] {
            let j = call.arg(side).joints();
            gait.legs.push(Leg {
                hip: j[0],
                knee: j[1],
                ankle: j[2],
                ball: Some(j[3]),
                toe: Some(j[4]),
                // The ankle named as its own heel: the foot has none, one is made.
                heel: (j[5] != j[2]).then_some(j[5]),
                group,
            });
        }
        // Found from the structure, the pelvis and the arms may be absent (empty).
        gait.pelvis = call.arg("pelvis").joints().first().copied();
        if let [ls, le, rs, re] = call.arg("arms").joints()[..] {
            gait.arms = Some([(ls, le), (rs, re)]);
        }
    } else {
        let j = call.arg("legs").joints();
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
    let gait = gait_of(call);
    if gait.speed > 0.0 && (gait.stride > 0.0 || gait.cadence > 0.0) {
        return Err(format!(
            "`{}` takes `speed`, which sets the stride and the cadence, or `stride` and `cadence`, not both",
            call.spec.name
        ));
    }
    if plan::placed(figure, &gait) {
        // The whole figure is moved by turns of `body` about itself and about a leaf.
        if figure.axes[body as usize].len() < 3 {
            return Err(format!(
                "`{}` moves `{}` as a rigid whole by turns about its axes, and it declares {} of the three",
                call.spec.name,
                figure.name(body),
                figure.axes[body as usize].len()
            ));
        }
    } else if figure.axes[body as usize].iter().next().map(|d| d.axis) != Some(Axis::X) {
        return Err(format!(
            "`{}` pivots `{}` about x, which must be its first declared axis",
            call.spec.name,
            figure.name(body)
        ));
    }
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

/// At least how many frames a call makes without `over`, without planning it.
fn fewest_frames(call: &Call, figure: &Figure) -> u64 {
    plan::fewest_frames(figure, &gait_of(call))
}
