//! Motor programs: procedures that move a figure through the movement processor's one
//! primitive, called from scripts by name with parameters (`kneebend depth 40 over 20`).
//!
//! A motor program only issues [`Request`]s, so the processor enforces every constraint and
//! the integrity of the skeleton for it. Each program has a [`Spec`]: its parameters, their
//! kinds and defaults, which the script checker uses to check a call before anything runs.
//!
//! The programs: [`kneebend`] (the paper's worked example) and [`walk`] (`walk`, a biped,
//! and `tripod`, six legs). A new program is a [`Spec`] in its own file, added to
//! [`PROGRAMS`]; scripts can call it at once.

pub mod kneebend;
pub mod rigid;
pub mod roles;
pub mod walk;

use crate::processor::{Limit, Processor, Refusal, Request};
use skel_diagnostics::Diagnostic;
use skel_model::{Figure, JointId};

/// What a parameter takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamKind {
    /// A number in `min..=max`.
    Number { min: f64, max: f64 },
    /// This many joint names.
    Joints(usize),
}

/// Joints a program finds in a figure by their roles ([`roles`]), or the diagnostic that
/// says what was found instead, pointing into the figure's files. An empty list is a role
/// the figure may lack (the arms: the walk then swings none).
pub type RoleDefault = fn(&Figure) -> Result<Vec<JointId>, Box<Diagnostic>>;

/// A parameter's value when a call leaves it out.
#[derive(Clone, Copy, Debug)]
pub enum ParamDefault {
    Required,
    Number(f64),
    /// Joints found from the figure's structure and coordinates, never from their names.
    Roles(RoleDefault),
}

#[derive(Clone, Copy, Debug)]
pub struct Param {
    pub name: &'static str,
    pub kind: ParamKind,
    pub default: ParamDefault,
    pub help: &'static str,
}

impl Param {
    /// The value a call that leaves the parameter out gets: `Ok(None)` when it is required,
    /// `Err` when the figure has no joints for its role.
    pub fn default_value(&self, figure: &Figure) -> Result<Option<Arg>, Box<Diagnostic>> {
        match self.default {
            ParamDefault::Required => Ok(None),
            ParamDefault::Number(v) => Ok(Some(Arg::Number(v))),
            ParamDefault::Roles(find) => find(figure).map(|j| Some(Arg::Joints(j))),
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

impl Call {
    /// The value of the parameter `name`, if the call's program has one.
    pub fn arg_of(&self, name: &str) -> Option<&Arg> {
        let i = self.spec.params.iter().position(|p| p.name == name)?;
        Some(&self.args[i])
    }

    /// The value of the parameter `name`, which the call's program has.
    pub fn arg(&self, name: &str) -> &Arg {
        self.arg_of(name).expect("a parameter of the spec")
    }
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
    /// At least how many frames a call makes without `over`, found cheaply, without the
    /// planning that `validate` and `frames` may do: the checker refuses a call over the
    /// frame limit by this before it plans anything (a long walk would plan for minutes).
    pub fewest_frames: Option<fn(&Call, &Figure) -> u64>,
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
                ParamDefault::Required => format!("{} {value}", p.name),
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
pub static PROGRAMS: &[&Spec] = &[&kneebend::KNEEBEND, &walk::WALK, &walk::TRIPOD];

pub fn find(name: &str) -> Option<&'static Spec> {
    PROGRAMS.iter().copied().find(|p| p.name == name)
}
