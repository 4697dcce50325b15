//! The importers, as `skelsim import` runs them: bytes decoded (`skel_syntax::decode`), then
//! `skel_import::import_bvh` or `import_asf` (reading, writing the `.skel` and `.coords`,
//! formatting and checking them, posing every frame). Input: one byte choosing the format
//! (even: BVH; odd: ASF and AMC), then the BVH file, or the ASF, [`skel_fuzz::MARKER`] and
//! the AMC.
//!
//! Asserts: no panic; every diagnostic's labels lie inside the source files or the written
//! ones; a source without errors gives written files that check without errors; every pose
//! of the motion has a position for each joint.

#![no_main]

use libfuzzer_sys::fuzz_target;
use skel_diagnostics::FileId;
use skel_import::{import_asf, import_bvh, ImportOptions, Input};

const SOURCE: FileId = FileId(0);
const AMC: FileId = FileId(1);
const SKEL: FileId = FileId(2);
const COORDS: FileId = FileId(3);

fuzz_target!(|data: &[u8]| {
    let (choice, rest) = skel_fuzz::choice(data);
    // The default cap (20 million joint-frames) is for real captures; a smaller one keeps
    // each input quick, and the cap itself is fuzzed.
    let options = ImportOptions {
        skel_file: SKEL,
        coords_file: COORDS,
        max_joint_frames: 200_000,
        ..ImportOptions::default()
    };
    let parts = skel_fuzz::parts(rest, 2);
    let (source, mut found) =
        skel_syntax::decode(if choice & 1 == 0 { rest } else { parts[0] }, SOURCE);
    let (amc, amc_found) = skel_syntax::decode(parts[1], AMC);
    let imported = if choice & 1 == 0 {
        import_bvh(Input::new(&source, SOURCE), "fuzzed", &options)
    } else {
        found.extend(amc_found);
        import_asf(
            Input::new(&source, SOURCE),
            Some(Input::new(&amc, AMC)),
            "fuzzed",
            &options,
        )
    };
    let texts = [
        (SOURCE, &*source),
        (AMC, &*amc),
        (SKEL, imported.skel_text.as_str()),
        (COORDS, imported.coords_text.as_str()),
    ];
    skel_fuzz::assert_spans_inside(&imported.diagnostics, &texts);
    skel_fuzz::assert_spans_inside(&found, &texts);
    let source_errors = imported
        .diagnostics
        .iter()
        .any(|d| d.is_error() && d.primary.span.file != SKEL && d.primary.span.file != COORDS);
    if !source_errors {
        let written = imported.diagnostics.iter().find(|d| {
            d.is_error() && (d.primary.span.file == SKEL || d.primary.span.file == COORDS)
        });
        assert!(
            written.is_none(),
            "a clean source gave files that do not check: {written:?}"
        );
    }
    if let Some(frames) = &imported.frames {
        let n = imported.figure.len();
        assert!(
            frames.frames.iter().all(|f| f.positions.len() == n),
            "a pose per joint"
        );
    }
});
