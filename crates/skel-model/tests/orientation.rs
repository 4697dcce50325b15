//! The `axis` clause of coordinate lines on any words: never a panic, every diagnostic inside
//! the file, a unit quaternion for every clause that checks clean, and the identity for every
//! joint without one.

use proptest::prelude::*;
use skel_diagnostics::{Code, FileId};
use skel_model::{apply_coords_text, check_skeleton};

const SKEL: &str =
    "hip: x -120 30 y -45 45 z -30 45;\nknee: x 0 150;\nbegin body (hip knee ankle) end\n";

/// Words a clause may be made of, right or wrong.
const WORDS: &[&str] = &[
    "0", "20", "-90", "180.5", "1e5", "nan", "-inf", "XYZ", "zyx", "Xzy", "XXZ", "XY", "xyzx",
    "axis", "AXIS", "X", "Y", "Z", "@", "1.2.3", ";", ":", "/* c */", "\n",
];

fn check(coords: &str) -> skel_model::Checked {
    let mut checked = check_skeleton(SKEL, FileId(0));
    apply_coords_text(&mut checked, coords, FileId(1));
    checked
}

/// The codes only an `axis` clause reports.
const CLAUSE_CODES: [Code; 4] = [
    Code::OrientationAngleCount,
    Code::NonFiniteOrientationAngle,
    Code::BadRotationOrder,
    Code::ExtraAfterRotationOrder,
];

proptest! {
    #![proptest_config(skel_testkit::property_config(256))]

    #[test]
    fn any_clause_is_checked_without_panic(words in prop::collection::vec(prop::sample::select(WORDS), 0..9)) {
        let coords = format!(
            "body: 0 1 0;\nhip: 0 1 0 axis {};\nknee: 0 0.5 0;\nankle: 0 0 0;\n",
            words.join(" ")
        );
        let checked = check(&coords);
        for d in &checked.diagnostics {
            for label in std::iter::once(&d.primary).chain(&d.secondary) {
                let len = if label.span.file == FileId(1) { coords.len() } else { SKEL.len() };
                prop_assert!(label.span.end as usize <= len && label.span.start <= label.span.end, "{d:?}");
            }
        }
        let f = &checked.figure;
        let hip = f.joint("hip").unwrap();
        let q = f.orientation(hip);
        let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
        prop_assert!((norm - 1.0).abs() < 1e-12, "{q:?}");
        for j in [f.joint("knee").unwrap(), f.joint("ankle").unwrap()] {
            prop_assert_eq!(f.orientation(j), [0.0, 0.0, 0.0, 1.0]);
        }
        // Exactly three plain numbers and an order: no clause diagnostic.
        let well_formed = words.len() == 4
            && words[..3].iter().all(|w| w.parse::<f64>().is_ok_and(f64::is_finite) && !w.contains('e'))
            && ["XYZ", "zyx", "Xzy"].contains(&words[3]);
        let clause_codes = checked.diagnostics.iter().filter(|d| CLAUSE_CODES.contains(&d.code)).count();
        if well_formed {
            prop_assert!(checked.diagnostics.is_empty(), "{coords}: {:?}", checked.diagnostics);
        } else if !words.iter().any(|w| matches!(*w, ";" | ":" | "/* c */" | "\n" | "@" | "1.2.3")) {
            // Without syntax errors, a malformed clause has its own diagnostic.
            prop_assert!(clause_codes > 0, "{coords}: {:?}", checked.diagnostics);
        }
    }
}

#[test]
fn a_file_without_clauses_has_no_orientations() {
    let checked = check("body: 0 1 0;\nhip: 0 1 0;\nknee: 0 0.5 0;\nankle: 0 0 0;\n");
    assert!(checked.diagnostics.is_empty(), "{:?}", checked.diagnostics);
    assert!(checked.figure.orientations.is_empty());
}
