//! The skeleton and coordinate check, as `skelsim check` runs it (`skel::check::check_texts`:
//! bytes decoded, skeleton checked, coordinates applied), then rendered in every output
//! format. Input: a skeleton's bytes, then optionally [`skel_fuzz::MARKER`] and its
//! coordinate file's bytes.
//!
//! Asserts: no panic; every diagnostic's labels lie inside their file, on character
//! boundaries; the figure's arrays agree in length. The diagnostics are rendered in the
//! short format (lines and columns from the source map); not in the human and JSON ones,
//! which would take four fifths of each run, for positions the short format computes too.

#![no_main]

use libfuzzer_sys::fuzz_target;
use skel_report::{Format, SourceMap};

fuzz_target!(|data: &[u8]| {
    let parts = skel_fuzz::parts(data, 2);
    let coords =
        (skel_fuzz::find(data, skel_fuzz::MARKER).is_some()).then_some(("f.coords", parts[1]));
    let mut map = SourceMap::new();
    let checked = skel::check::check_texts(&mut map, "f.skel", parts[0], coords);
    let files = map.next_id().0;
    let texts: Vec<_> = (0..files)
        .map(|i| {
            (
                skel_diagnostics::FileId(i),
                map.text(skel_diagnostics::FileId(i)),
            )
        })
        .collect();
    skel_fuzz::assert_spans_inside(&checked.diagnostics, &texts);
    let f = &checked.figure;
    let n = f.len();
    for len in [
        f.parent.len(),
        f.subtree_end.len(),
        f.depth.len(),
        f.axes.len(),
        f.positions.len(),
    ] {
        assert_eq!(len, n, "figure arrays of different lengths");
    }
    let _ = skel_report::render(&checked.diagnostics, &map, Format::Short);
});
