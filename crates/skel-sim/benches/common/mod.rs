//! Shared by the movement processor's benchmarks (`bend`, `fk`): the bundled human, a checked
//! figure from text, and `k`'s unit vectors.

#![allow(dead_code)] // each benchmark uses its own subset

use skel_diagnostics::FileId;
use skel_model::{Axis, Figure};

pub const HUMAN_SKEL: &str = include_str!("../../../../skeletons/human.skel");
pub const HUMAN_COORDS: &str = include_str!("../../../../skeletons/human.coords");

/// A checked figure with its coordinates; panics on an error (the benchmarks' figures are
/// known to be clean).
pub fn figure(skel: &str, coords: &str) -> Figure {
    let mut checked = skel_model::check_skeleton(skel, FileId(0));
    skel_model::apply_coords_text(&mut checked, coords, FileId(1));
    assert!(
        !checked.has_errors(),
        "{:?}",
        &checked.diagnostics[..checked.diagnostics.len().min(5)]
    );
    checked.figure
}

/// The unit vector of an axis, as `k` wants it.
pub fn unit(axis: Axis) -> k::Vector3<f64> {
    match axis {
        Axis::X => k::Vector3::x(),
        Axis::Y => k::Vector3::y(),
        Axis::Z => k::Vector3::z(),
    }
}
