//! `kneebend`, the paper's worked example of support by global pivots.

use super::roles::LegRoles;
use super::{Call, MotorRun, Param, ParamDefault, ParamKind, Spec};
use crate::processor::{Limit, Processor, Refusal, Request};
use skel_diagnostics::{number, Diagnostic};
use skel_model::{AngleRange, Axis, Figure, JointId};

/// The paper's worked example: "the body is pivoted forward about the ankles, backward at
/// the knees, and forward at the hips. The result is that the feet remain stationary and the
/// body appears to drop into a squat."
pub static KNEEBEND: Spec = Spec {
    name: "kneebend",
    summary: "Bend both knees by `depth` degrees with the feet still: global pivots of the whole body about the ankles, the knees and the hips.",
    params: &[
        Param {
            name: "depth",
            kind: ParamKind::Number { min: -180.0, max: 180.0 },
            default: ParamDefault::Required,
            help: "how far the knees bend, in degrees (negative: straighten up again)",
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
            help: "the two ankles, left then right (default: a biped's, found from the figure's structure)",
        },
        Param {
            name: "knees",
            kind: ParamKind::Joints(2),
            default: ParamDefault::Roles(knees),
            help: "the two knees, left then right (default: a biped's, found from the figure's structure)",
        },
        Param {
            name: "hips",
            kind: ParamKind::Joints(2),
            default: ParamDefault::Roles(hips),
            help: "the two hips, left then right (default: a biped's, found from the figure's structure)",
        },
    ],
    validate: validate_kneebend,
    start: start_kneebend,
    frames: None,
    fewest_frames: None,
};

/// One joint of each of a biped's legs, left then right, found from the structure.
fn biped_joints(
    figure: &Figure,
    joint: fn(&LegRoles) -> JointId,
) -> Result<Vec<JointId>, Box<Diagnostic>> {
    let roles = super::roles::find(figure);
    Ok(roles.walk_legs(figure, "kneebend")?.map(joint).to_vec())
}

fn ankles(figure: &Figure) -> Result<Vec<JointId>, Box<Diagnostic>> {
    biped_joints(figure, |l| l.leg.ankle)
}

fn knees(figure: &Figure) -> Result<Vec<JointId>, Box<Diagnostic>> {
    biped_joints(figure, |l| l.leg.knee)
}

fn hips(figure: &Figure) -> Result<Vec<JointId>, Box<Diagnostic>> {
    biped_joints(figure, |l| l.leg.hip)
}

/// The axis of a knee bend: the sagittal one, about which the knees flex.
const KNEEBEND_AXIS: Axis = Axis::X;

fn validate_kneebend(call: &Call, figure: &Figure) -> Result<(), String> {
    let body = figure.root().ok_or("the figure is empty")?;
    if figure.axes[body as usize].get(KNEEBEND_AXIS).is_none() {
        return Err(format!(
            "`kneebend` pivots `{}` about axis x, which `{}` does not declare",
            figure.name(body),
            figure.name(body)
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
    // Ankles below knees below hips, each pair on two different legs.
    let [ankles, knees, hips] = ["ankles", "knees", "hips"].map(|p| call.arg(p).joints());
    for side in 0..2 {
        let (a, k, h) = (ankles[side], knees[side], hips[side]);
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
    Ok(())
}

struct KneeBend {
    body: JointId,
    ankles: Vec<JointId>,
    knees: Vec<JointId>,
    hips: Vec<JointId>,
    /// Knee flexion per frame, signed in the direction the knees' ranges allow.
    per_frame: f64,
    lean_per_frame: f64,
    requested: f64,
    achieved: f64,
    limit: Option<Limit>,
}

fn start_kneebend(call: &Call, sim: &Processor) -> Box<dyn MotorRun> {
    let figure = sim.figure();
    let knees = call.arg("knees").joints().to_vec();
    // Flexion is the way the first knee's range reaches furthest from the straight leg
    // (angle 0): + for the human (x 0 135).
    let knee = knees[0];
    let sign = match figure.axes[knee as usize]
        .get(KNEEBEND_AXIS)
        .map(|d| d.range)
    {
        Some(AngleRange::Limited { min, max }) if -min > max => -1.0,
        _ => 1.0,
    };
    let depth = call.arg("depth").number();
    let frames = f64::from(call.frames.max(1));
    Box::new(KneeBend {
        body: figure.root().expect("validated"),
        ankles: call.arg("ankles").joints().to_vec(),
        knees,
        hips: call.arg("hips").joints().to_vec(),
        per_frame: sign * depth / frames,
        lean_per_frame: sign * call.arg("lean").number() / frames,
        requested: depth,
        achieved: 0.0,
        limit: None,
    })
}

impl MotorRun for KneeBend {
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
        (self.achieved < self.requested.abs() - 1e-9).then(|| {
            (
                format!(
                    "`kneebend depth {}` bent the knees {}° of the {}° asked",
                    number(self.requested),
                    number(self.achieved),
                    number(self.requested.abs())
                ),
                limit,
            )
        })
    }
}
