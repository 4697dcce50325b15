//! `kneebend`, the paper's worked example of support by global pivots, and its extension to
//! any figure: every leg the figure has, bent the way its geometry bends.
//!
//! Two legs of a figure without initial orientations, whose ankles lie on one line across
//! the figure, bend by the paper's global pivots of `body` about the ankles, the knees and
//! the hips. Which way is found by trying both on a copy of the processor: the one that
//! lowers the hips without a constraint shortening it (a straight leg lowers the body
//! either way, and its knee's range forbids one), checked against the ground. Any other
//! figure (four legs, six, or `axis` clauses) is bent *placed*: the whole figure drops
//! rigidly (`motor::rigid`) until the first leg's knee has bent by `depth`, and every leg is
//! placed from its hip with its foot where it stood, its knee on the branch that continues
//! its bend at rest (the geometry; only a straight leg's range decides).

use super::rigid::{farthest_leaf, Issuer};
use super::walk::{about_x, flat_pose, set_placed_leg, Geometry, Leg};
use super::{Call, MotorRun, Param, ParamDefault, ParamKind, Spec};
use crate::processor::{Limit, LimitKind, Processor, Refusal, Request};
use glam::{DQuat, DVec3};
use skel_diagnostics::{number, Diagnostic};
use skel_model::{Axis, Figure, JointId};

/// The paper's worked example: "the body is pivoted forward about the ankles, backward at
/// the knees, and forward at the hips. The result is that the feet remain stationary and the
/// body appears to drop into a squat."
pub static KNEEBEND: Spec = Spec {
    name: "kneebend",
    summary: "Bend the knees by `depth` degrees with the feet still: for two legs, global pivots of the whole body about the ankles, the knees and the hips; for any other figure, the body dropped and every leg placed from its hip.",
    params: &[
        Param {
            name: "depth",
            kind: ParamKind::Number { min: -180.0, max: 180.0 },
            default: ParamDefault::Required,
            help: "how far the knees bend, in degrees (negative: straighten up again); the way they bend comes from the legs' geometry",
        },
        Param {
            name: "lean",
            kind: ParamKind::Number { min: -90.0, max: 90.0 },
            default: ParamDefault::Number(0.0),
            help: "how far the trunk leans forward at the hips, in degrees",
        },
        Param {
            name: "ankles",
            kind: ParamKind::Joints(2),
            default: ParamDefault::Roles(ankles),
            help: "two ankles, left then right (default: every leg's, found from the figure's structure)",
        },
        Param {
            name: "knees",
            kind: ParamKind::Joints(2),
            default: ParamDefault::Roles(knees),
            help: "two knees, left then right (default: every leg's, found from the figure's structure)",
        },
        Param {
            name: "hips",
            kind: ParamKind::Joints(2),
            default: ParamDefault::Roles(hips),
            help: "two hips, left then right (default: every leg's, found from the figure's structure)",
        },
    ],
    validate: validate_kneebend,
    start: start_kneebend,
    frames: None,
    fewest_frames: None,
};

/// One joint of every leg the figure has, found from the structure (left before right, front
/// to back on each side).
fn leg_joints(
    figure: &Figure,
    joint: fn(&Leg) -> JointId,
) -> Result<Vec<JointId>, Box<Diagnostic>> {
    let roles = super::roles::find(figure);
    // A knee bend lowers a figure that stands: on two legs or more.
    if roles.legs.len() < 2 {
        return Err(roles.refusal(
            figure,
            "kneebend",
            format!(
                "`kneebend` bends the legs of a figure that stands on two or more: {}",
                roles.found(figure)
            ),
        ));
    }
    Ok(roles.legs.iter().map(|l| joint(&l.leg)).collect())
}

fn ankles(figure: &Figure) -> Result<Vec<JointId>, Box<Diagnostic>> {
    leg_joints(figure, |l| l.ankle)
}

fn knees(figure: &Figure) -> Result<Vec<JointId>, Box<Diagnostic>> {
    leg_joints(figure, |l| l.knee)
}

fn hips(figure: &Figure) -> Result<Vec<JointId>, Box<Diagnostic>> {
    leg_joints(figure, |l| l.hip)
}

/// The axis of a knee bend: the sagittal one, about which the knees flex.
const KNEEBEND_AXIS: Axis = Axis::X;

/// The legs of a call: (hip, knee, ankle) each.
fn legs_of(call: &Call) -> Vec<(JointId, JointId, JointId)> {
    let [ankles, knees, hips] = ["ankles", "knees", "hips"].map(|p| call.arg(p).joints());
    hips.iter()
        .zip(knees)
        .zip(ankles)
        .map(|((&h, &k), &a)| (h, k, a))
        .collect()
}

fn validate_kneebend(call: &Call, figure: &Figure) -> Result<(), String> {
    let body = figure.root().ok_or("the figure is empty")?;
    if figure.axes[body as usize].get(KNEEBEND_AXIS).is_none() {
        return Err(format!(
            "`kneebend` pivots `{}` about axis x, which `{}` does not declare",
            figure.name(body),
            figure.name(body)
        ));
    }
    let [ankles, knees, hips] = ["ankles", "knees", "hips"].map(|p| call.arg(p).joints().len());
    if ankles != knees || knees != hips {
        return Err(format!(
            "`kneebend` bends as many legs as it has ankles, knees and hips: {ankles} ankles, {knees} knees, {hips} hips (name all three, or none: then every leg's)"
        ));
    }
    for &knee in call.arg("knees").joints() {
        if figure.axes[knee as usize].get(KNEEBEND_AXIS).is_none() {
            return Err(format!(
                "`kneebend` bends the knees about x, which `{}` does not declare",
                figure.name(knee)
            ));
        }
    }
    // Ankles below knees below hips, each triple a leg.
    for (h, k, a) in legs_of(call) {
        let below =
            |low: JointId, high: JointId| figure.subtree(high).contains(&low) && low != high;
        if !below(a, k) || !below(k, h) {
            return Err(format!(
                "`kneebend` needs each ankle below its knee and each knee below its hip: `{}`, `{}`, `{}` are not a leg",
                figure.name(h),
                figure.name(k),
                figure.name(a)
            ));
        }
    }
    if !by_pivots(figure, &legs_of(call)) {
        if figure.axes[body as usize].len() < 3 {
            return Err(format!(
                "`kneebend` of these legs moves `{}` as a rigid whole by turns about its axes, and it declares {} of the three",
                figure.name(body),
                figure.axes[body as usize].len()
            ));
        }
        for leg in legs_of(call) {
            Geometry::of(figure, &as_leg(leg))?;
        }
    }
    Ok(())
}

fn as_leg((hip, knee, ankle): (JointId, JointId, JointId)) -> Leg {
    Leg {
        hip,
        knee,
        ankle,
        ball: None,
        toe: None,
        heel: None,
        group: 0,
    }
}

/// Whether the paper's pivots can bend these legs: two of them, no initial orientation on
/// `body` or on their joints, `body`'s first axis x, and the two ankles on one line along
/// x (the pivots about both at once turn about it).
fn by_pivots(figure: &Figure, legs: &[(JointId, JointId, JointId)]) -> bool {
    let [(h1, _, a1), (h2, _, a2)] = legs[..] else {
        return false;
    };
    let turned = |j: JointId| {
        DQuat::from_array(figure.orientation(j))
            .normalize()
            .angle_between(DQuat::IDENTITY)
            > 1e-9
    };
    let oriented = [0, h1, h2].iter().any(|&top| {
        let end = if top == 0 {
            1
        } else {
            figure.subtree_end[top as usize]
        };
        (top..end).any(turned)
    });
    let first_x = figure.axes[0].iter().next().map(|d| d.axis) == Some(Axis::X);
    let (p, q) = (figure.positions[a1 as usize], figure.positions[a2 as usize]);
    let scale = (p[1] - figure.positions[h1 as usize][1]).abs().max(1e-9);
    let on_x = (p[1] - q[1]).abs() < 1e-6 * scale && (p[2] - q[2]).abs() < 1e-6 * scale;
    !oriented && first_x && on_x
}

fn start_kneebend(call: &Call, sim: &Processor) -> Box<dyn MotorRun> {
    let legs = legs_of(call);
    let depth = call.arg("depth").number();
    let lean = call.arg("lean").number();
    let frames = call.frames.max(1);
    if by_pivots(sim.figure(), &legs) {
        Box::new(PivotBend::new(sim, &legs, depth, lean, frames))
    } else {
        Box::new(PlacedBend::new(sim, &legs, depth, lean, frames).expect("validated"))
    }
}

/// The paper's kneebend: global pivots of `body`.
#[derive(Clone)]
struct PivotBend {
    body: JointId,
    ankles: Vec<JointId>,
    knees: Vec<JointId>,
    hips: Vec<JointId>,
    /// Knee flexion per frame, signed the way that lowers the body.
    per_frame: f64,
    lean_per_frame: f64,
    requested: f64,
    achieved: f64,
    limit: Option<Limit>,
}

impl PivotBend {
    fn new(
        sim: &Processor,
        legs: &[(JointId, JointId, JointId)],
        depth: f64,
        lean: f64,
        frames: u32,
    ) -> PivotBend {
        let mut bend = PivotBend {
            body: 0,
            ankles: legs.iter().map(|l| l.2).collect(),
            knees: legs.iter().map(|l| l.1).collect(),
            hips: legs.iter().map(|l| l.0).collect(),
            per_frame: depth / f64::from(frames),
            lean_per_frame: lean / f64::from(frames),
            requested: depth,
            achieved: 0.0,
            limit: None,
        };
        let sign = bend.lowering_sign(sim);
        bend.per_frame *= sign;
        bend.lean_per_frame *= sign;
        bend
    }

    /// Which way the pivots flex the knees: one frame's worth of flexion tried each way on
    /// a copy of the processor. The way that lowers the hips and that no constraint
    /// shortens wins; then the one that sinks nothing below the ground; then the one that
    /// lowers the hips further.
    fn lowering_sign(&self, sim: &Processor) -> f64 {
        let ground = lowest(sim);
        let hips = |s: &Processor| self.hips.iter().map(|&h| s.position(h).y).sum::<f64>();
        let trial = |sign: f64| {
            let mut copy = sim.clone();
            let mut run = self.clone();
            run.per_frame = sign * self.per_frame.abs().max(1e-3);
            run.lean_per_frame = 0.0;
            let refused = run.step(&mut copy, 0).is_err();
            let drop = hips(sim) - hips(&copy);
            let sinks = lowest(&copy) < ground - 1e-9 * (1.0 + ground.abs());
            (!refused && run.limit.is_none() && drop > 0.0, !sinks, drop)
        };
        let (plus, minus) = (trial(1.0), trial(-1.0));
        let key = |t: (bool, bool, f64)| (t.0, t.1);
        if key(plus) > key(minus) || (key(plus) == key(minus) && plus.2 >= minus.2) {
            1.0
        } else {
            -1.0
        }
    }
}

/// The lowest joint's height (the top node aside).
fn lowest(sim: &Processor) -> f64 {
    sim.pose().positions[1..]
        .iter()
        .map(|p| p.y)
        .fold(f64::INFINITY, f64::min)
}

impl MotorRun for PivotBend {
    fn step(&mut self, sim: &mut Processor, _frame: u32) -> Result<(), (Request, Refusal)> {
        let issue =
            |sim: &mut Processor, about: &[JointId], degrees: f64, limit: &mut Option<Limit>| {
                let request = Request::pivot(self.body, about, KNEEBEND_AXIS, degrees);
                let outcome = sim.bend(&request).map_err(|r| (request, r))?;
                if limit.is_none() {
                    *limit = outcome.limit;
                }
                Ok(outcome.applied)
            };
        // The shanks tilt forward about the ankles by half the knee bend, the thighs back
        // about the knees by the whole (so the knees bend by it), and the trunk forward
        // about the hips by half again (plus the lean): the feet never move. If a
        // constraint shortens one pivot, the next ones are scaled to match, so the figure
        // stays balanced over its feet.
        let shank = issue(sim, &self.ankles, self.per_frame / 2.0, &mut self.limit)?;
        let thigh = issue(sim, &self.knees, -2.0 * shank, &mut self.limit)?;
        let lean = if thigh != 0.0 {
            self.lean_per_frame
        } else {
            0.0
        };
        issue(sim, &self.hips, -thigh / 2.0 + lean, &mut self.limit)?;
        self.achieved += (-thigh).abs();
        Ok(())
    }

    fn shortfall(&self) -> Option<(String, Limit)> {
        let limit = self.limit?;
        shortfall(self.requested, self.achieved, limit)
    }
}

fn shortfall(requested: f64, achieved: f64, limit: Limit) -> Option<(String, Limit)> {
    (achieved < requested.abs() - 1e-9).then(|| {
        (
            format!(
                "`kneebend depth {}` bent the knees {}° of the {}° asked",
                number(requested),
                number(achieved),
                number(requested.abs())
            ),
            limit,
        )
    })
}

/// A kneebend of any legs: the whole figure dropped rigidly, every leg placed from its hip.
struct PlacedBend {
    legs: Vec<(Leg, Geometry)>,
    /// Each ankle where it stood when the kneebend started: it stays there.
    ankles: Vec<DVec3>,
    /// The top node's place and frame, the hips' middle, and the first leg's hip less its
    /// ankle, at the start.
    top: DVec3,
    frame: DQuat,
    hips: DVec3,
    first: DVec3,
    /// The first leg's bend from straight at the start (degrees).
    bent: f64,
    leaf: JointId,
    issued: Issuer,
    depth: f64,
    lean: f64,
    frames: u32,
    achieved: f64,
    /// The bend reached by the last frame that kept every foot, and whether a leg has
    /// stopped the bend.
    reached: f64,
    stopped: bool,
}

impl PlacedBend {
    fn new(
        sim: &Processor,
        legs: &[(JointId, JointId, JointId)],
        depth: f64,
        lean: f64,
        frames: u32,
    ) -> Result<PlacedBend, String> {
        let figure = sim.figure();
        let mut placed = Vec::new();
        for &l in legs {
            let leg = as_leg(l);
            let g = Geometry::of(figure, &leg)?;
            placed.push((leg, g));
        }
        let ankles: Vec<DVec3> = placed.iter().map(|(l, _)| sim.position(l.ankle)).collect();
        let hips = placed
            .iter()
            .map(|(l, _)| sim.position(l.hip))
            .sum::<DVec3>()
            / placed.len().max(1) as f64;
        let first = sim.position(placed[0].0.hip) - ankles[0];
        Ok(PlacedBend {
            bent: placed[0].1.bend_at(first),
            ankles,
            top: sim.position(0),
            frame: sim.pose().frames[0],
            hips,
            first,
            leaf: farthest_leaf(sim).ok_or("the figure has one joint")?,
            legs: placed,
            issued: Issuer::default(),
            depth,
            lean,
            frames,
            achieved: 0.0,
            reached: 0.0,
            stopped: false,
        })
    }
}

impl MotorRun for PlacedBend {
    fn step(&mut self, sim: &mut Processor, frame: u32) -> Result<(), (Request, Refusal)> {
        let u = f64::from(frame + 1) / f64::from(self.frames);
        // The hips drop straight down until the first leg is bent `depth` × u more.
        let (drop, bend) = self.legs[0]
            .1
            .drop_for(self.first, self.bent + self.depth * u);
        if !self.stopped {
            self.achieved = (bend - self.bent).abs();
        }
        // The trunk leans forward about the line through the hips (a positive turn about
        // x tips the top of a figure facing +z forward).
        let lean = DQuat::from_rotation_x((self.lean * u).to_radians());
        let down = DVec3::new(0.0, drop, 0.0);
        let middle = self.hips - down;
        let position = middle + lean * (self.top - down - middle);
        if self.stopped {
            return Ok(());
        }
        let before = sim.pose().clone();
        self.issued
            .move_top_to(sim, self.leaf, position, lean * self.frame)?;
        for (i, (leg, g)) in self.legs.iter().enumerate() {
            let pose = flat_pose(sim, leg, g, self.ankles[i]);
            set_placed_leg(&mut self.issued, sim, leg, g.hinge, &pose)?;
        }
        // Checked against the ground: a leg that cannot keep its foot where it stood (its
        // knee's range, or its length, is not enough) stops the bend where it was.
        let size = (self.top.y - self.ankles[0].y).abs().max(1e-9);
        let missed = self.legs.iter().enumerate().find(|(i, (leg, _))| {
            (sim.position(leg.ankle) - self.ankles[*i]).length() > 1e-6 * size
        });
        if let Some((_, (leg, g))) = missed {
            sim.restore(&before);
            self.stopped = true;
            self.achieved = self.reached;
            let bound = if about_x(sim, leg.knee) >= 0.0 {
                g.kmax
            } else {
                g.kmin
            };
            self.issued.limit.get_or_insert(Limit {
                joint: leg.knee,
                kind: LimitKind::Range {
                    axis: Axis::X,
                    bound,
                },
            });
        } else {
            self.reached = self.achieved;
        }
        Ok(())
    }

    fn shortfall(&self) -> Option<(String, Limit)> {
        let limit = self.issued.limit?;
        shortfall(self.depth, self.achieved, limit)
    }
}
