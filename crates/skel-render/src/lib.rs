//! The graphics processor: pictures of a figure's frames. Cameras (orthographic front, side
//! and top views, perspective), automatic framing of a whole sequence, the four-view layout
//! of the paper's Figure 7, the trace mode of its Figure 5, and back ends that draw pictures
//! as SVG (still and animated).
//!
//! Invariants:
//! - Reads frames (`skel_frames::Frames`), never the movement processor's state: what
//!   is drawn is what a frames file says.
//! - A [`scene::Picture`] is plain data (2-D primitives in pixels); every back end draws the
//!   same picture, so they agree.
//! - No I/O: the programs write the files.

pub mod camera;
pub mod player;
pub mod raster;
pub mod scene;
pub mod svg;

pub use camera::{Bounds, Camera, View};
pub use scene::{
    render_frame, render_parts, render_trace, Cell, Layout, Picture, Prim, Rgba, Style,
};
