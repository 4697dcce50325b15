//! Export of a figure and its motion to the formats other programs read: BVH (Biovision
//! hierarchy, the motion-capture interchange format) and glTF 2.0 (a skinned mesh with an
//! animation, for Blender, three.js and game engines). `docs/interchange.md` says how each
//! skel notion maps to them and why.
//!
//! Invariants:
//! - Above `skel-model` (the figure) and `skel-frames` (the frames, the rotation helpers), below
//!   the command line. The library takes a figure and frames and returns bytes; it does no
//!   I/O.
//! - One path for every figure: motion is taken from the frames' orientation quaternions, as
//!   the rotation `G_j = F_j · O_j⁻¹` of each joint away from its initial pose (`F_j` the
//!   frame's orientation, `O_j` the initial one), so a figure whose joints have initial
//!   orientations and one whose joints have none are exported by the same code.
//! - Nothing recurses on the depth of the figure.
//!
//! ```
//! use skel_diagnostics::FileId;
//! let mut checked = skel_model::check_skeleton("knee: x 0 135;\nbegin body (hip knee ankle) end", FileId(0));
//! skel_model::apply_coords_text(&mut checked, "body: 0 1 0; hip: 0 1 0; knee: 0 0.5 0; ankle: 0 0 0;", FileId(1));
//! let motion = skel_export::Motion::new(&checked.figure, None).unwrap();
//! let bvh = skel_export::bvh::write(&motion);
//! assert!(bvh.contains("JOINT knee"));
//! assert!(bvh.contains("CHANNELS 1 Xrotation"));
//! ```

pub mod bvh;
pub mod gltf;
mod motion;

pub use motion::{initial_orientations, ExportError, Motion};
