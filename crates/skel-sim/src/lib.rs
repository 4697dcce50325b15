//! The movement processor (section 3 of Zeltzer 1982): a figure's current state, the single
//! write primitive `bend` (bends about a proximal joint, pivots about distal ones, global
//! bends and pivots of `body`), movement scripts checked against a figure, motor programs
//! and the frames they produce (as `skel-frames`' [`Pose`]s, to a [`FrameSink`]).
//!
//! Invariants:
//! - Built on `skel-model`'s checked [`skel_model::Figure`]; knows nothing of files,
//!   terminals or LSP. Script diagnostics use the shared `skel-diagnostics` model.
//! - Only [`Processor::bend`] moves a figure (and [`Processor::reset`] /
//!   [`Processor::restore`] put back a pose it had, and [`Processor::set_angles`], forward
//!   kinematics, sets one from joint angles with the bends' semantics); motor programs issue
//!   requests like any script and so cannot break a constraint or detach a segment.
//! - Nothing recurses on the depth of the figure; a request walks contiguous id ranges.
//!
//! ```
//! use skel_diagnostics::FileId;
//! use skel_sim::{Processor, Request};
//! let mut checked = skel_model::check_skeleton("knee: x 0 135;\nbegin body (hip knee ankle) end", FileId(0));
//! skel_model::apply_coords_text(&mut checked, "body: 0 1 0; hip: 0 1 0; knee: 0 0.5 0; ankle: 0 0 0;", FileId(1));
//! let mut sim = Processor::new(checked.figure).unwrap();
//! let knee = sim.figure().joint("knee").unwrap();
//! let outcome = sim.bend(&Request::bend(knee, skel_model::Axis::X, 200.0)).unwrap();
//! assert_eq!(outcome.applied, 135.0); // shortened to the knee's limit
//! let ankle = sim.position(sim.figure().joint("ankle").unwrap());
//! assert!((ankle.y - (0.5 - 0.5 * 135f64.to_radians().cos())).abs() < 1e-12);
//! ```

pub mod processor;
/// What a joint's angles mean: the frames format's convention, in `skel-frames`.
pub use skel_frames::rotation;

pub use processor::{
    AngleIssue, AngleIssueKind, FkReport, Limit, LimitKind, Outcome, Pose, Processor, Refusal,
    Request,
};
pub mod motor;
pub mod run;
pub mod script;

pub use run::{run_program, run_program_partially, FrameSink, RunOptions};
pub use script::{check_script, Op, Program, ScriptOptions};

use skel_diagnostics::{Diagnostic, FileId};

/// Parses a movement script and checks it against a figure: the program and every
/// diagnostic, syntax and meaning, in source order.
pub fn check_moves(
    text: &str,
    file: FileId,
    figure: &skel_model::Figure,
    options: ScriptOptions,
) -> (Program, Vec<Diagnostic>) {
    let parsed = skel_syntax::parse_moves(text, file);
    let (program, mut diagnostics) = check_script(&parsed.tree, text, figure, options);
    diagnostics.extend(parsed.diagnostics);
    skel_diagnostics::sort_diagnostics(&mut diagnostics);
    (program, diagnostics)
}
