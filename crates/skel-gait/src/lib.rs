//! Gait analysis of any frames (a walk, a script, imported motion capture), from the frames
//! alone: the feet and legs found from the joint tree and the positions, gait events per
//! foot, stride, cadence, speed, stance and double support, foot slip and the skating ratio,
//! ground penetration, joint-limit excursions, segment-length drift, sagittal hip, knee and
//! ankle angles over a normalised gait cycle, and the Gait Profile Score against normative
//! data. `docs/gait-analysis.md` defines every quantity and cites its source.
//!
//! Invariants:
//! - Data in, data out: takes [`skel_frames::Frames`] (and optionally the figure's ranges
//!   and normative data as text the caller read), returns an [`Analysis`] that serialises to
//!   the versioned JSON report; the SVG plots are strings. No I/O, no printing.
//! - Names play no part: feet, legs and sides come from the tree and the coordinates.
//! - Every threshold is relative to the figure's size, so the units do not matter, except
//!   the dimensionless speed, which needs the length of a unit in metres for gravity.
//!
//! ```
//! use skel_diagnostics::FileId;
//! use skel_sim::{check_moves, run_program, Pose, Processor, RunOptions, ScriptOptions};
//! let (skel, coords) = skel_model::bundled::find("human").unwrap();
//! let mut checked = skel_model::check_skeleton(skel, FileId(0));
//! skel_model::apply_coords_text(&mut checked, coords, FileId(1));
//! let figure = checked.figure;
//! let mut sim = Processor::new(figure.clone()).unwrap();
//! let (program, _) = check_moves("walk steps 6", FileId(0), &figure, ScriptOptions::default());
//! let mut poses: Vec<Pose> = Vec::new();
//! let options = RunOptions { initial_frame: true, ..RunOptions::default() };
//! run_program(&program, &mut sim, options, &mut poses, &mut |_, _| {}).unwrap();
//! let frames = skel_frames::Frames::from_poses(&figure, &poses, 30.0);
//! let analysis = skel_gait::analyze(&frames, &skel_gait::Options::default()).unwrap();
//! assert_eq!(analysis.feet.len(), 2);
//! assert!(analysis.spatiotemporal.as_ref().unwrap().cadence > 80.0);
//! ```

mod analysis;
pub mod angles;
mod events;
mod feet;
pub mod norms;
pub mod plot;
mod quality;

pub use analysis::FootEvents;
pub use analysis::{analyze, Analysis, GaitError, Options, REPORT_FORMAT, REPORT_VERSION};
pub use angles::{Cycle, LegAngles, Sagittal, CYCLE_POINTS};
pub use events::{Contact, Spatiotemporal, Stride};
pub use feet::{Foot, Heel, Scale};
pub use norms::{Gps, LegScore, Norms, Score, SpeedGroup};
pub use quality::{Excursions, Limits, Penetration, Quality, SegmentDrift, Skating, Slip};
