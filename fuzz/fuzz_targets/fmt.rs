//! The formatter, `skel_fmt::format`, with the checks of skel-fmt's own corpus and property
//! tests (their `tests/common` module, compiled in here, not copied). Input: one byte of
//! choices (bit 0: a coordinate file, else a skeleton; bits 1-3 the options), then the text;
//! for a coordinate file, the skeleton it belongs to, [`skel_fuzz::MARKER`], the coordinates.
//!
//! Asserts, whenever the text is formatted (a file with syntax errors is refused, which is
//! fine): formatting again changes nothing (idempotent); the checked meaning (joints, tree,
//! axes, ranges, positions, orientations, diagnostic codes) is the input's; every comment is
//! kept, in order, in the file's line-ending style; one line-ending style throughout.

#![no_main]

#[path = "../../crates/skel-fmt/tests/common/mod.rs"]
mod common;

use common::{
    all_line_breaks_are, comments, comments_in_style, coords_meaning, line_break_of,
    skeleton_meaning,
};
use libfuzzer_sys::fuzz_target;
use skel_fmt::{FileKind, FormatOptions};

fuzz_target!(|data: &[u8]| {
    let (choice, rest) = skel_fuzz::choice(data);
    let kind = if choice & 1 == 1 {
        FileKind::Coords
    } else {
        FileKind::Skeleton
    };
    let options = FormatOptions {
        width: [80, 20, 40, 1000][usize::from(choice >> 1 & 3)],
        indent: if choice & 8 == 8 { 0 } else { 2 },
        align: choice & 16 == 0,
    };
    let (skeleton, text) = match kind {
        FileKind::Skeleton => (String::new(), String::from_utf8_lossy(rest).into_owned()),
        FileKind::Coords => {
            let parts = skel_fuzz::parts(rest, 2);
            let lossy = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
            (lossy(parts[0]), lossy(parts[1]))
        }
    };
    let Ok(once) = skel_fmt::format(&text, kind, &options) else {
        return;
    };
    let twice = skel_fmt::format(&once, kind, &options);
    assert_eq!(twice.as_ref(), Ok(&once), "not idempotent");
    match kind {
        FileKind::Skeleton => assert_eq!(skeleton_meaning(&once), skeleton_meaning(&text)),
        FileKind::Coords => {
            assert_eq!(
                coords_meaning(&skeleton, &once),
                coords_meaning(&skeleton, &text)
            )
        }
    }
    assert_eq!(
        comments(&once, kind),
        comments_in_style(&text, kind),
        "comments"
    );
    assert!(
        all_line_breaks_are(&once, line_break_of(&text)),
        "mixed line endings"
    );
});
