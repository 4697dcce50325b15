//! The formatter over its corpus: the fixtures in `tests/fixtures/` (written to exercise every
//! comment position and line-breaking rule), the bundled figures in `skeletons/` and the
//! paper's figures in `tests/fixtures/paper/` of the workspace.
//!
//! For every file (and for a few files, every interesting set of options):
//! - an insta snapshot of the formatted text (`tests/snapshots/corpus__*.snap`; carriage
//!   returns are shown as `<CR>`, since insta compares line endings loosely);
//! - stability: formatting the output again changes nothing;
//! - the meaning is kept: the checked model of the output equals the input's (joint names in
//!   order, parents, axes and their written bounds, unplaced declarations, diagnostics), and
//!   for a coordinate file the positions it gives the joints of its skeleton;
//! - every comment is kept, text unchanged, in order.
//!
//! Regenerate the snapshots with `INSTA_UPDATE=always cargo test -p skel-fmt --test corpus`
//! and read them: each layout must follow the rules of `docs/formatting.md`.

mod common;
use common::{
    all_line_breaks_are, comments, comments_in_style, coords_meaning, line_break_of,
    skeleton_meaning,
};
use skel_fmt::{FileKind, FormatError, FormatOptions};
use std::path::{Path, PathBuf};

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures");
const WORKSPACE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

struct Case {
    /// The snapshot's name.
    name: String,
    path: PathBuf,
    kind: FileKind,
    text: String,
}

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| {
            matches!(
                p.extension().and_then(|e| e.to_str()),
                Some("skel" | "coords")
            )
        })
        .collect();
    files.sort();
    files
}

fn case(prefix: &str, path: PathBuf) -> Case {
    let bytes = std::fs::read(&path).unwrap();
    let text = String::from_utf8(bytes).expect("the corpus is UTF-8");
    Case {
        name: format!("{prefix}{}", path.file_name().unwrap().to_str().unwrap()),
        kind: FileKind::from_path(&path),
        path,
        text,
    }
}

/// Every file of the corpus that parses. The paper's figures with syntax errors are checked
/// to be refused (and so left alone) by [`paper_figures_with_syntax_errors_are_refused`].
fn corpus() -> Vec<Case> {
    let mut cases: Vec<Case> = files(Path::new(FIXTURES))
        .into_iter()
        .map(|p| case("", p))
        .collect();
    cases.extend(
        files(&Path::new(WORKSPACE).join("skeletons"))
            .into_iter()
            .map(|p| case("bundled_", p)),
    );
    cases.extend(
        files(&Path::new(WORKSPACE).join("tests/fixtures/paper"))
            .into_iter()
            .map(|p| case("paper_", p))
            .filter(|c| skel_fmt::syntax_errors(&c.text, c.kind).is_empty()),
    );
    cases
}

/// Option sets formatted and snapshotted besides the defaults, for the files they matter to.
fn variants() -> Vec<(&'static str, &'static str, FormatOptions)> {
    let o = |width: usize, indent: usize, align: bool| FormatOptions {
        width,
        indent,
        align,
    };
    vec![
        ("long_limbs.skel", "width20", o(20, 2, true)),
        ("long_limbs.skel", "width40", o(40, 2, true)),
        ("long_limbs.skel", "width120", o(120, 2, true)),
        ("long_limbs.skel", "indent4", o(80, 4, true)),
        ("comments_description.skel", "indent0", o(80, 0, true)),
        (
            "comments_description.skel",
            "width40_indent3",
            o(40, 3, true),
        ),
        ("deep.skel", "indent1", o(80, 1, true)),
        ("alignment.skel", "no_align", o(80, 2, false)),
        ("coords_layout.coords", "no_align", o(80, 2, false)),
        ("bundled_human.skel", "width40_indent4", o(40, 4, true)),
        ("bundled_dragon.skel", "width50_no_align", o(50, 2, false)),
    ]
}

/// Carriage returns made visible (insta's comparison does not see them).
fn visible(text: &str) -> String {
    text.replace('\r', "<CR>")
}

fn format(case: &Case, options: &FormatOptions) -> String {
    skel_fmt::format(&case.text, case.kind, options)
        .unwrap_or_else(|e| panic!("{}: {e:?}", case.name))
}

#[test]
fn snapshots() {
    let mut failed = Vec::new();
    let mut check = |name: String, out: String| {
        let result = std::panic::catch_unwind(|| {
            insta::assert_snapshot!(name.clone(), visible(&out));
        });
        if result.is_err() {
            failed.push(name);
        }
    };
    let cases = corpus();
    for case in &cases {
        check(case.name.clone(), format(case, &FormatOptions::default()));
    }
    for (file, label, options) in variants() {
        let case = cases
            .iter()
            .find(|c| c.name == file)
            .unwrap_or_else(|| panic!("no corpus file {file}"));
        check(format!("{file}-{label}"), format(case, &options));
    }
    assert!(failed.is_empty(), "snapshots differ: {failed:?}");
}

/// The corpus holds what the tests claim it holds.
#[test]
fn corpus_is_complete() {
    let cases = corpus();
    let names: Vec<&str> = cases.iter().map(|c| c.name.as_str()).collect();
    for expected in [
        "bundled_human.skel",
        "bundled_human.coords",
        "bundled_dragon.skel",
        "bundled_hand.coords",
        "paper_figure1_dragon_declarations.skel",
        "paper_figure2_human.skel",
        "paper_wrist_compound.skel",
        "crlf.skel",
        "coords_crlf.coords",
    ] {
        assert!(
            names.contains(&expected),
            "{expected} missing from {names:?}"
        );
    }
    assert!(cases.len() >= 30, "{names:?}");
    // The CRLF fixtures really are CRLF (no tool normalised them).
    for case in cases.iter().filter(|c| c.name.contains("crlf")) {
        assert!(case.text.contains("\r\n"), "{}", case.name);
    }
}

#[test]
fn formatting_twice_changes_nothing() {
    let cases = corpus();
    let mut options = vec![FormatOptions::default()];
    options.extend(variants().into_iter().map(|v| v.2));
    for case in &cases {
        for o in &options {
            let once = format(case, o);
            let twice = skel_fmt::format(&once, case.kind, o)
                .unwrap_or_else(|e| panic!("{} {o:?}: output refused: {e:?}", case.name));
            assert_eq!(
                visible(&twice),
                visible(&once),
                "{} is not stable with {o:?}",
                case.name
            );
        }
    }
}

/// The skeleton a coordinate file goes with: the `.skel` file of the same name.
fn skeleton_of(case: &Case) -> String {
    let path = case.path.with_extension("skel");
    std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: its skeleton {}: {e}", case.name, path.display()))
}

#[test]
fn formatting_keeps_the_meaning() {
    let mut options = vec![FormatOptions::default()];
    options.extend(variants().into_iter().map(|v| v.2));
    for case in &corpus() {
        for o in &options {
            let out = format(case, o);
            match case.kind {
                FileKind::Skeleton => {
                    let before = skeleton_meaning(&case.text);
                    let said = before.joints.len() + before.unplaced.len() + before.codes.len();
                    assert!(said > 0, "{}: an empty meaning", case.name);
                    assert_eq!(skeleton_meaning(&out), before, "{}", case.name);
                }
                FileKind::Coords => {
                    let skeleton = skeleton_of(case);
                    let before = coords_meaning(&skeleton, &case.text);
                    assert!(
                        before.positions.iter().flatten().any(Option::is_some),
                        "{}: its coordinates place nothing",
                        case.name
                    );
                    assert_eq!(coords_meaning(&skeleton, &out), before, "{}", case.name);
                }
            }
        }
    }
}

/// Every comment is kept, in order, its text unchanged but for its line breaks, which take
/// the file's style (only in the files with mixed endings does that change anything).
#[test]
fn every_comment_is_kept_in_order() {
    for case in &corpus() {
        let out = format(case, &FormatOptions::default());
        assert_eq!(
            comments(&out, case.kind),
            comments_in_style(&case.text, case.kind),
            "{}",
            case.name
        );
        if !case.name.starts_with("mixed_endings") {
            assert_eq!(comments(&out, case.kind), comments(&case.text, case.kind));
        }
    }
}

/// Every line break of the output is in the file's own style, that of its first line break
/// (issue 14 item 5): CRLF stays CRLF everywhere, comments and regions left alone included,
/// and a file with mixed endings gets its first line's.
#[test]
fn line_endings_are_the_files_own_throughout() {
    let mut mixed = 0;
    for case in &corpus() {
        let out = format(case, &FormatOptions::default());
        let eol = line_break_of(&case.text);
        assert!(all_line_breaks_are(&out, eol), "{}: {out:?}", case.name);
        assert_eq!(skel_fmt::LineEnding::of(&case.text).as_str(), eol);
        mixed += usize::from(case.name.starts_with("mixed_endings"));
    }
    assert_eq!(mixed, 3, "the mixed-endings fixtures");
}

#[test]
fn paper_figures_with_syntax_errors_are_refused() {
    let dir = Path::new(WORKSPACE).join("tests/fixtures/paper");
    let mut refused = 0;
    for path in files(&dir) {
        let case = case("paper_", path);
        if skel_fmt::syntax_errors(&case.text, case.kind).is_empty() {
            continue;
        }
        match skel_fmt::format(&case.text, case.kind, &FormatOptions::default()) {
            Err(FormatError::Syntax(d)) => assert!(!d.is_empty()),
            other => panic!("{}: {other:?}", case.name),
        }
        refused += 1;
    }
    // The hand example's `(middle1 middle2 m` is never closed.
    assert_eq!(refused, 1);
}

/// CRLF input formats exactly as its LF twin does, with CRLF for every line break
/// (comments and regions left alone included), and LF input that was CRLF comes back LF.
#[test]
fn crlf_input_formats_like_lf() {
    for case in corpus() {
        if case.name.contains("crlf") || case.name.starts_with("mixed_endings") {
            continue;
        }
        let crlf = case.text.replace('\n', "\r\n");
        let a = skel_fmt::format(&case.text, case.kind, &FormatOptions::default()).unwrap();
        let b = skel_fmt::format(&crlf, case.kind, &FormatOptions::default())
            .unwrap_or_else(|e| panic!("{} as CRLF: {e:?}", case.name));
        assert_eq!(
            visible(&b),
            visible(&a.replace('\n', "\r\n")),
            "{} as CRLF",
            case.name
        );
        let back = skel_fmt::format(
            &b.replace("\r\n", "\n"),
            case.kind,
            &FormatOptions::default(),
        );
        assert_eq!(back.as_ref(), Ok(&a), "{} back to LF", case.name);
        assert_eq!(
            skel_fmt::format(&b, case.kind, &FormatOptions::default()).unwrap(),
            b,
            "{} as CRLF is not stable",
            case.name
        );
    }
}

/// The layout rules the snapshots show, stated once more as plain assertions, so a reader
/// need not open the snapshots to see them hold.
#[test]
fn layout_rules() {
    let fmt = |text: &str| skel_fmt::format_skeleton(text, &FormatOptions::default()).unwrap();
    // Numbers.
    assert_eq!(
        fmt("a: x +5 05 y -0 5.0 z 5. .5;\nbegin body a end"),
        "a: x 5 5 y 0 5.0 z 5 0.5;\nbegin body\n  a\nend\n"
    );
    // A one-line compound that fits stays on one line; `end /* c */` stays.
    assert_eq!(
        fmt("begin body begin spine skull jaw end /* spine */ end"),
        "begin body\n  begin spine skull jaw end /* spine */\nend\n"
    );
    // Runs of blank lines collapse to one; none after `begin NAME` or before `end`.
    assert_eq!(
        fmt("a: x 0 1;\n\n\n\nb: x 0 1;\nbegin body\n\n\n a\n\n\n\n b\n\n\nend\n\n\n"),
        "a: x 0 1;\n\nb: x 0 1;\nbegin body\n  a\n\n  b\nend\n"
    );
    // Alignment of a run.
    assert_eq!(
        fmt("l_hip: x -90 180;\nl_knee: x 0 150;\nbegin body (l_hip l_knee) end"),
        "l_hip:  x -90 180;\nl_knee: x   0 150;\nbegin body\n  (l_hip l_knee)\nend\n"
    );
    // Regions left alone.
    let off =
        "begin body\n  /* skelfmt: off */\n  (a    b)\n  /* skelfmt: on */\n  (c    d)\nend\n";
    assert_eq!(
        fmt(off),
        "begin body\n  /* skelfmt: off */\n  (a    b)\n  /* skelfmt: on */\n  (c d)\nend\n"
    );
}
