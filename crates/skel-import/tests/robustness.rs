//! The importer never panics, never hangs, and every diagnostic's span lies inside its file
//! (on character boundaries), whatever the input: byte-wise mutations (skel-testkit's) of
//! the real files, `11.asf`, the first frames of `11_01.amc` and `sinusoidal.bvh`, with
//! fragments of each format's own words. An import whose sources have no errors writes
//! files that check without errors.

use proptest::prelude::*;
use skel_diagnostics::{Diagnostic, FileId, Span};
use skel_import::{import_asf, import_bvh, ImportOptions, Imported, Input};
use skel_testkit::{fragment, mutate, mutation};
use std::time::Duration;

const ASF: FileId = FileId(0);
const AMC: FileId = FileId(1);
const SKEL: FileId = FileId(2);
const COORDS: FileId = FileId(3);

use skel_testkit::mocap_text as data;

/// The header and first ten frames of 11_01.amc: every kind of line, quick to import.
fn short_amc() -> String {
    let amc = data("11_01.amc");
    let end = amc.find("\r\n11\r\n").expect("an 11th frame");
    amc[..end + 2].to_string()
}

const FRAGMENTS: &[&str] = &[
    ":version",
    ":bonedata",
    ":hierarchy",
    ":root",
    ":units",
    "begin",
    "end",
    "root",
    "dof",
    "limits",
    "(",
    ")",
    "(-inf inf)",
    "nan",
    "inf",
    "1e999",
    "axis 0 0 20 XYZ",
    "lfemur",
    "ltibia",
    "rx",
    "tx",
    "\r\n",
    "\n",
    "\t",
    "#",
    "1",
    "597",
    ":DEGREES",
    "HIERARCHY",
    "ROOT",
    "JOINT",
    "End Site",
    "{",
    "}",
    "OFFSET",
    "CHANNELS 3",
    "Xrotation",
    "Zposition",
    "MOTION",
    "Frames: 3",
    "Frame Time:",
    "-",
    "é",
];

fn options() -> ImportOptions {
    ImportOptions {
        skel_file: SKEL,
        coords_file: COORDS,
        ..ImportOptions::default()
    }
}

fn span_ok(span: Span, texts: &[(FileId, &str)]) -> Result<(), String> {
    let text = texts
        .iter()
        .find(|(f, _)| *f == span.file)
        .map(|(_, t)| *t)
        .ok_or_else(|| format!("a span in an unknown file {:?}", span.file))?;
    let (s, e) = (span.start as usize, span.end as usize);
    if s > e || e > text.len() || !text.is_char_boundary(s) || !text.is_char_boundary(e) {
        return Err(format!("span {s}..{e} out of a {}-byte file", text.len()));
    }
    Ok(())
}

fn check(
    imported: &Imported,
    extra: &[Diagnostic],
    texts: &[(FileId, &str)],
) -> Result<(), String> {
    let mut texts = texts.to_vec();
    texts.push((SKEL, &imported.skel_text));
    texts.push((COORDS, &imported.coords_text));
    for d in imported.diagnostics.iter().chain(extra) {
        span_ok(d.primary.span, &texts).map_err(|e| format!("{e}: {d:?}"))?;
        for l in &d.secondary {
            span_ok(l.span, &texts).map_err(|e| format!("{e}: {d:?}"))?;
        }
        if d.is_error() && (d.primary.span.file == SKEL || d.primary.span.file == COORDS) {
            return Err(format!(
                "a clean source gave files that do not check: {d:?}"
            ));
        }
    }
    Ok(())
}

fn run_asf(asf: Vec<u8>, amc: Vec<u8>) -> Result<(), String> {
    skel_testkit::bounded(
        "import asf",
        256 * 1024,
        Duration::from_secs(30),
        move || {
            let (asf_text, mut found) = skel_syntax::decode(&asf, ASF);
            let (amc_text, amc_found) = skel_syntax::decode(&amc, AMC);
            found.extend(amc_found);
            let imported = import_asf(
                Input::new(&asf_text, ASF),
                Some(Input::new(&amc_text, AMC)),
                "mutated",
                &options(),
            );
            check(&imported, &found, &[(ASF, &asf_text), (AMC, &amc_text)])
        },
    )
}

fn run_bvh(bvh: Vec<u8>) -> Result<(), String> {
    skel_testkit::bounded(
        "import bvh",
        256 * 1024,
        Duration::from_secs(30),
        move || {
            let (text, found) = skel_syntax::decode(&bvh, ASF);
            let imported = import_bvh(Input::new(&text, ASF), "mutated", &options());
            check(&imported, &found, &[(ASF, &text)])
        },
    )
}

#[test]
fn the_real_files_import_on_a_small_stack() {
    run_asf(data("11.asf").into_bytes(), data("11_01.amc").into_bytes()).unwrap();
    run_bvh(data("sinusoidal.bvh").into_bytes()).unwrap();
}

proptest! {
    #![proptest_config(skel_testkit::property_config(256))]

    #[test]
    fn mutated_asf(mutations in prop::collection::vec(mutation(FRAGMENTS), 1..8)) {
        let asf = mutate(&data("11.asf"), &mutations);
        run_asf(asf, short_amc().into_bytes()).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn mutated_amc(mutations in prop::collection::vec(mutation(FRAGMENTS), 1..8)) {
        let amc = mutate(&short_amc(), &mutations);
        run_asf(data("11.asf").into_bytes(), amc).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn mutated_bvh(mutations in prop::collection::vec(mutation(FRAGMENTS), 1..8)) {
        run_bvh(mutate(&data("sinusoidal.bvh"), &mutations)).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn random_bytes_as_every_format(bytes in prop::collection::vec(fragment(FRAGMENTS), 0..200).prop_map(|p| p.concat())) {
        run_asf(bytes.clone(), bytes.clone()).map_err(TestCaseError::fail)?;
        run_bvh(bytes).map_err(TestCaseError::fail)?;
    }
}
