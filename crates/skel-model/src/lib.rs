//! The checked model of a figure: the paper's symbol table (one entry per joint: axes,
//! constraint ranges, initial coordinates) and its transformation tree, n-ary and binary.
//!
//! Invariants:
//! - Built from `skel-syntax` trees only; knows nothing of files on disk, terminals or LSP.
//! - Checking never fails and never stops at the first problem: it returns a figure built
//!   from whatever the file says *and* every diagnostic.
//! - Joints are numbered in pre-order, so subtrees are contiguous id ranges
//!   (see [`Figure::subtree`]); nothing recurses on the depth of the tree.
//!
//! ```
//! use skel_diagnostics::FileId;
//! let checked = skel_model::check_skeleton("knee: x 0 150;\nbegin body (hip knee ankle) end", FileId(0));
//! assert!(checked.diagnostics.is_empty());
//! let knee = checked.figure.joint("knee").unwrap();
//! assert_eq!(checked.figure.name(checked.figure.parent(knee).unwrap()), "hip");
//! assert!(checked.figure.is_rigid(checked.figure.joint("hip").unwrap()));
//! ```

pub mod bundled;
pub mod check;
pub mod coords;
pub mod display;
pub mod figure;
pub mod names;
pub mod suggest;

pub use figure::{
    AngleRange, Axis, AxisDecl, AxisSet, BinaryNode, BinaryTree, Figure, JointId, NO_PARENT,
};
use skel_diagnostics::{Diagnostic, FileId};

/// Starts moving the cache line of `value` into the cache, without waiting for it: for a
/// value read a little later at a place in a big array the hardware cannot predict.
#[inline(always)]
pub(crate) fn prefetch<T>(value: &T) {
    // SAFETY: SSE, which `_mm_prefetch` needs, is part of every x86_64 processor; a prefetch
    // only hints the cache, never faults, and the address is a reference's anyway.
    #[cfg(target_arch = "x86_64")]
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
            (value as *const T).cast(),
        )
    };
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}

/// A figure and everything found wrong with the files it came from, in reading order.
#[derive(Clone, Debug)]
pub struct Checked {
    pub figure: Figure,
    pub diagnostics: Vec<Diagnostic>,
}

impl Checked {
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// Parses and checks a skeleton.
pub fn check_skeleton(text: &str, file: FileId) -> Checked {
    check_skeleton_with(&mut CheckBuffers::default(), text, file)
}

/// The working memory of [`check_skeleton_with`]: the syntax tree's arrays and the checker's,
/// kept from one check to the next. A program that checks again and again (an editor on
/// every change, a batch of files) saves the cost of fresh memory, which for a big figure is
/// a good part of the whole (every page first touched is a page fault). The figure itself is
/// always new: it is the result.
#[derive(Clone, Debug, Default)]
pub struct CheckBuffers {
    tree: skel_syntax::SkelTree,
    scratch: check::Scratch,
}

/// [`check_skeleton`] with working memory from `buffers`, left there for the next check: the
/// same figure and diagnostics.
pub fn check_skeleton_with(buffers: &mut CheckBuffers, text: &str, file: FileId) -> Checked {
    let parsed = skel_syntax::parse_skeleton_in(text, file, std::mem::take(&mut buffers.tree));
    let mut diagnostics = parsed.diagnostics;
    let figure =
        check::build_figure_with(text, &parsed.tree, &mut diagnostics, &mut buffers.scratch);
    buffers.tree = parsed.tree;
    skel_diagnostics::sort_diagnostics(&mut diagnostics);
    Checked {
        figure,
        diagnostics,
    }
}

/// Parses a coordinate file and applies it to a checked skeleton.
pub fn apply_coords_text(checked: &mut Checked, text: &str, file: FileId) {
    let parsed = skel_syntax::parse_coords(text, file);
    checked.diagnostics.extend(parsed.diagnostics);
    coords::apply_coords(
        &mut checked.figure,
        text,
        &parsed.tree,
        &mut checked.diagnostics,
    );
    skel_diagnostics::sort_diagnostics(&mut checked.diagnostics);
}
