//! The verification every output passes before `skelfmt` returns it (`skel_fmt::verify`),
//! against deliberately damaged output: each damage below changes the checked meaning (a
//! range, an axis, the tree, a name, a position) or a comment, and must be refused; what
//! only moves white space or respells a number canonically must pass, with the meaning
//! unchanged. A verification made cheaper by checking less fails here.

mod common;

use common::{comments, coords_meaning, skeleton_meaning};
use skel_fmt::{FileKind, FormatError, FormatOptions};

const HUMAN: &str = include_str!("../../../skeletons/human.skel");
const HUMAN_COORDS: &str = include_str!("../../../skeletons/human.coords");

/// `text` with the first `from` on the first line containing `line` replaced by `to`.
fn damage(text: &str, line: &str, from: &str, to: &str) -> String {
    let start = text
        .find(line)
        .unwrap_or_else(|| panic!("no line with {line:?}"));
    let at = start + text[start..].find(from).expect("the text to damage");
    format!("{}{to}{}", &text[..at], &text[at + from.len()..])
}

fn formatted(text: &str, kind: FileKind) -> String {
    skel_fmt::format(text, kind, &FormatOptions::default()).expect("the file formats")
}

fn refused(input: &str, output: &str) -> String {
    match skel_fmt::verify(input, output) {
        Err(FormatError::Internal(why)) => why,
        other => panic!("the damaged output was accepted: {other:?}"),
    }
}

#[test]
fn the_formatters_own_output_passes() {
    for (text, kind) in [
        (HUMAN, FileKind::Skeleton),
        (HUMAN_COORDS, FileKind::Coords),
    ] {
        let out = formatted(text, kind);
        assert_eq!(skel_fmt::verify(text, &out), Ok(()));
        assert_eq!(skel_fmt::verify(&out, &out), Ok(()));
    }
}

#[test]
fn a_changed_meaning_in_a_skeleton_is_refused() {
    let out = formatted(HUMAN, FileKind::Skeleton);
    let damages = [
        ("a changed range", damage(&out, "l_knee:", "135", "136")),
        ("a changed axis", damage(&out, "l_knee:", "x", "y")),
        ("a dropped axis", damage(&out, "l_knee:", "x 0 135", "")),
        (
            "a reordered limb",
            damage(
                &out,
                "(l_balloffoot",
                "l_balloffoot l_toe",
                "l_toe l_balloffoot",
            ),
        ),
        (
            "a joint moved to another limb",
            damage(&out, "(l_balloffoot", "l_toe) (l_heel)", ") (l_heel l_toe)"),
        ),
        (
            "a dropped joint",
            damage(&out, "(l_balloffoot", " l_toe", ""),
        ),
        (
            "a renamed joint",
            damage(&out, "(l_balloffoot", "l_toe", "l_toes"),
        ),
        (
            "a name split in two",
            damage(&out, "(l_balloffoot", "l_balloffoot", "l_ball offoot"),
        ),
    ];
    let meaning = skeleton_meaning(HUMAN);
    for (what, damaged) in damages {
        assert_ne!(
            skeleton_meaning(&damaged),
            meaning,
            "{what}: the damage must matter"
        );
        let why = refused(HUMAN, &damaged);
        assert!(why.contains("a token differs"), "{what}: {why}");
    }
}

#[test]
fn a_lost_or_changed_comment_is_refused() {
    let out = formatted(HUMAN, FileKind::Skeleton);
    let first = &out[out.find("/*").unwrap()..out.find("*/").unwrap() + 2];
    let damages = [
        ("a dropped comment", out.replacen(first, "", 1)),
        (
            "a changed comment",
            out.replacen("simplified", "simplifeid", 1),
        ),
        (
            "the first comment moved to the end",
            out.replacen(first, "", 1) + first,
        ),
    ];
    for (what, damaged) in damages {
        assert_ne!(
            comments(&damaged, FileKind::Skeleton),
            comments(HUMAN, FileKind::Skeleton),
            "{what}: the damage must matter"
        );
        let why = refused(HUMAN, &damaged);
        assert!(why.contains("comment"), "{what}: {why}");
    }
    // Two comments swapped: each still there, but out of order.
    let swapped = "a: x 0 1; /* one */ /* two */\nbegin body (a) end\n";
    let why = refused(
        swapped,
        &swapped.replace("/* one */ /* two */", "/* two */ /* one */"),
    );
    assert!(why.contains("comment"), "{why}");
}

#[test]
fn a_changed_coordinate_is_refused() {
    let out = formatted(HUMAN_COORDS, FileKind::Coords);
    let damages = [
        (
            "a changed position",
            damage(&out, "l_knee:", "0.500", "0.501"),
        ),
        (
            "a swapped coordinate",
            damage(&out, "l_knee:", "0.090 0.500", "0.500 0.090"),
        ),
        (
            "a dropped line",
            damage(&out, "l_knee:", "l_knee:", "l_knee_:"),
        ),
    ];
    let meaning = coords_meaning(HUMAN, HUMAN_COORDS);
    for (what, damaged) in damages {
        assert_ne!(
            coords_meaning(HUMAN, &damaged),
            meaning,
            "{what}: the damage must matter"
        );
        refused(HUMAN_COORDS, &damaged);
    }
}

#[test]
fn white_space_and_canonical_respellings_pass() {
    let out = formatted(HUMAN, FileKind::Skeleton);
    let harmless = [
        damage(&out, "l_knee:", "135", "+135."),
        damage(&out, "l_knee:", " 0 ", " 000 "),
        out.replace('\n', "\r\n"),
        out.replace("  (l_hip", "\t (l_hip"),
    ];
    for text in harmless {
        assert_eq!(skel_fmt::verify(HUMAN, &text), Ok(()));
        assert_eq!(skeleton_meaning(&text), skeleton_meaning(HUMAN));
    }
    // Respelt, but not to the same canonical number: the precision written is kept.
    refused(HUMAN, &damage(&out, "l_knee:", "135", "135.0"));
}
