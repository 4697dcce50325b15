//! Motor programs: procedures that move a figure through the movement processor's one
//! primitive, called from scripts by name with parameters (`kneebend depth 40 over 20`).
//!
//! A motor program only issues [`Request`]s, so the processor enforces every constraint and
//! the integrity of the skeleton for it. Each program has a [`Spec`]: its parameters, their
//! kinds and defaults, which the script checker uses to check a call before anything runs.

use crate::processor::{Limit, Processor, Refusal, Request};
use skel_model::{AngleRange, Axis, Figure, JointId};

/// What a parameter takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamKind {
    /// A number in `min..=max`.
    Number { min: f64, max: f64 },
    /// This many joint names.
    Joints(usize),
}

/// A parameter's value when a call leaves it out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Default {
    Required,
    Number(f64),
    /// Joints of these names, if the figure has them.
    Joints(&'static [&'static str]),
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Param {
    pub name: &'static str,
    pub kind: ParamKind,
    pub default: Default,
    pub help: &'static str,
}

impl Param {
    pub fn default_value(&self, figure: &Figure) -> Option<Arg> {
        match self.default {
            Default::Required => None,
            Default::Number(v) => Some(Arg::Number(v)),
            Default::Joints(names) => names
                .iter()
                .map(|n| figure.joint(n))
                .collect::<Option<Vec<_>>>()
                .map(Arg::Joints),
        }
    }

    pub fn default_names(&self) -> &'static [&'static str] {
        match self.default {
            Default::Joints(names) => names,
            _ => &[],
        }
    }
}

/// A checked parameter value.
#[derive(Clone, Debug, PartialEq)]
pub enum Arg {
    Number(f64),
    Joints(Vec<JointId>),
}

impl Arg {
    pub fn number(&self) -> f64 {
        match self {
            Arg::Number(v) => *v,
            Arg::Joints(_) => unreachable!("checked against the spec"),
        }
    }

    pub fn joints(&self) -> &[JointId] {
        match self {
            Arg::Joints(j) => j,
            Arg::Number(_) => unreachable!("checked against the spec"),
        }
    }
}

/// A checked call: every parameter has a value, in the spec's order.
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    pub spec: &'static Spec,
    pub args: Vec<Arg>,
    pub frames: u32,
}

/// One frame's work of a running motor program.
pub trait MotorRun {
    /// Issues the requests of frame `frame` (0-based) of the call's frames.
    fn step(&mut self, sim: &mut Processor, frame: u32) -> Result<(), (Request, Refusal)>;
    /// After the last frame: how the program fell short of what was asked, if it did, and
    /// the constraint that stopped it.
    fn shortfall(&self) -> Option<(String, Limit)>;
}

/// A motor program.
#[derive(Debug)]
pub struct Spec {
    pub name: &'static str,
    pub summary: &'static str,
    pub params: &'static [Param],
    /// Figure-dependent checks the parameters' kinds cannot express.
    pub validate: fn(&Call, &Figure) -> Result<(), String>,
    pub start: fn(&Call, &Processor) -> Box<dyn MotorRun>,
    /// How many frames a call makes without `over` (None: one).
    pub frames: Option<fn(&Call, &Figure) -> u32>,
}

/// Programs are equal when their names are: there is one spec per name.
impl PartialEq for Spec {
    fn eq(&self, other: &Spec) -> bool {
        self.name == other.name
    }
}

impl Spec {
    /// `depth DEGREES [lean DEGREES] ...`, for help texts.
    pub fn usage(&self) -> String {
        let mut parts = Vec::new();
        for p in self.params {
            let value = match p.kind {
                ParamKind::Number { .. } => "N".to_string(),
                ParamKind::Joints(n) => vec!["JOINT"; n].join(" "),
            };
            parts.push(match p.default {
                Default::Required => format!("{} {value}", p.name),
                _ => format!("[{} {value}]", p.name),
            });
        }
        parts.push("[over FRAMES]".to_string());
        parts.join(" ")
    }
}

impl std::fmt::Debug for dyn MotorRun {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("MotorRun")
    }
}

/// Every motor program, by name.
pub static PROGRAMS: &[&Spec] = &[&KNEEBEND, &crate::walk::WALK, &crate::walk::TRIPOD];

pub fn find(name: &str) -> Option<&'static Spec> {
    PROGRAMS.iter().copied().find(|p| p.name == name)
}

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
            default: Default::Required,
            help: "how far the knees bend, in degrees (negative: straighten up again)",
        },
        Param {
            name: "lean",
            kind: ParamKind::Number { min: -90.0, max: 90.0 },
            default: Default::Number(0.0),
            help: "how far the trunk leans forward at the hips, in degrees",
        },
        Param {
            name: "ankles",
            kind: ParamKind::Joints(2),
            default: Default::Joints(&["l_ankle", "r_ankle"]),
            help: "the two ankles",
        },
        Param {
            name: "knees",
            kind: ParamKind::Joints(2),
            default: Default::Joints(&["l_knee", "r_knee"]),
            help: "the two knees",
        },
        Param {
            name: "hips",
            kind: ParamKind::Joints(2),
            default: Default::Joints(&["l_hip", "r_hip"]),
            help: "the two hips",
        },
    ],
    validate: validate_kneebend,
    start: start_kneebend,
    frames: None,
};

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
    for &knee in call.args[3].joints() {
        if figure.axes[knee as usize].get(KNEEBEND_AXIS).is_none() {
            return Err(format!(
                "`kneebend` bends the knees about x, which `{}` does not declare",
                figure.name(knee)
            ));
        }
    }
    // Ankles below knees below hips, each pair on two different legs.
    let [ankles, knees, hips] = [
        call.args[2].joints(),
        call.args[3].joints(),
        call.args[4].joints(),
    ];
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
    let knees = call.args[3].joints().to_vec();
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
    let depth = call.args[0].number();
    let frames = f64::from(call.frames.max(1));
    Box::new(KneeBend {
        body: figure.root().expect("validated"),
        ankles: call.args[2].joints().to_vec(),
        knees,
        hips: call.args[4].joints().to_vec(),
        per_frame: sign * depth / frames,
        lean_per_frame: sign * call.args[1].number() / frames,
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
                    crate::run::round(self.requested),
                    crate::run::round(self.achieved),
                    crate::run::round(self.requested.abs())
                ),
                limit,
            )
        })
    }
}
