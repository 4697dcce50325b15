//! Properties of the formatter over generated files.
//!
//! Skeletons and coordinate files come from `skel-gen` (realistic figures of a few dozen
//! joints), then are re-spaced at random: every gap between two tokens or comments becomes
//! one of many separators — nothing, a space, tabs, line breaks, blank lines, CRLF, inline,
//! trailing, own-line and multi-line comments (those after a token on its line too, and
//! CRLF ones), `skelfmt: off`/`on` directives — and numbers are respelt (`+5`, `05`, `5.`)
//! without changing their values. For each such file:
//! - the formatter never panics and accepts it;
//! - it is idempotent: `fmt(fmt(x)) == fmt(x)`;
//! - it keeps the meaning: the checked model of `fmt(x)` equals that of `x`;
//! - it keeps every comment's text, in order (its line breaks in the file's style);
//! - every line break of the output is in the file's style (that of its first line break).
//!
//! `syntax_errors`, which skips the checker when nothing in the tree can draw an E00 error
//! from it, agrees with the full check on all of these.
//!
//! And for random byte soup (tokens of the language, comment delimiters, white space and any
//! characters, in any order; any string; generated files with fragments inserted and ranges
//! cut out), formatting returns an error or a result that is idempotent (and, for the
//! damaged files, keeps the comments and the meaning, diagnostics included).
//!
//! Case counts are modest (256) so the whole file runs in seconds, from a fixed seed
//! (`skel_testkit::property_config`): the suite runs the same cases every time, and
//! `scripts/soak.sh` explores further. Beside the random cases, [`every_gap_before_every_piece`]
//! puts every kind of gap before every kind of piece, so that no class of separator is left
//! to chance.

use proptest::prelude::*;
use skel_diagnostics::FileId;

mod common;
use common::{
    all_line_breaks_are, comments, comments_in_style, coords_meaning, line_break_of,
    skeleton_meaning,
};
use skel_fmt::{FileKind, FormatOptions};
use skel_syntax::lexer::Lexer;
use skel_syntax::token::Tok;

/// A token or comment of a generated file, with what it is.
#[derive(Clone, Debug)]
struct Piece {
    text: String,
    kind: PieceKind,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PieceKind {
    /// A name, keyword or number: two words may not touch.
    Word,
    Number,
    /// `(`, `)`, `:`, `;`.
    Punct,
    Comment,
}

/// The file's tokens and comments in order (labels split back into the name and its `:`).
fn pieces(text: &str) -> Vec<Piece> {
    let counter = std::cell::Cell::new(0);
    let mut lexer = Lexer::new(text, FileId(0), &counter);
    lexer.structural = false;
    let mut toks: Vec<(usize, Piece)> = Vec::new();
    for t in lexer.by_ref() {
        let (s, tok, e) = t.unwrap();
        let piece = |a: usize, b: usize, kind| Piece {
            text: text[a..b].to_string(),
            kind,
        };
        match tok {
            Tok::Label(name_end) => {
                toks.push((s, piece(s, name_end as usize, PieceKind::Word)));
                toks.push((e - 1, piece(e - 1, e, PieceKind::Punct)));
            }
            Tok::LParen | Tok::RParen | Tok::Colon | Tok::Semi => {
                toks.push((s, piece(s, e, PieceKind::Punct)))
            }
            Tok::Number => toks.push((s, piece(s, e, PieceKind::Number))),
            _ => toks.push((s, piece(s, e, PieceKind::Word))),
        }
    }
    for c in &lexer.comments {
        let r = c.span.range();
        toks.push((
            r.start,
            Piece {
                text: text[r].to_string(),
                kind: PieceKind::Comment,
            },
        ));
    }
    toks.sort_by_key(|t| t.0);
    toks.into_iter().map(|t| t.1).collect()
}

/// What goes between two pieces.
#[derive(Clone, Debug)]
enum Gap {
    Space,
    /// Nothing, where that cannot join two words into one.
    Glue,
    Spaces(u8),
    Tab,
    Newline(u8),
    Blank(u8),
    Crlf,
    Inline,
    Trailing,
    OwnLine,
    Multiline,
    /// A comment spanning lines after a token on the same line, the next piece on its last
    /// line (issue 13 item 15: `a: x 0 1; /*` ⏎ `... */ b: x 0 1;`).
    TrailingMultiline,
    /// The same, ending its line.
    TrailingMultilineEnd,
    /// A multi-line comment with CRLF inside, and a CRLF after it.
    CrlfMultiline,
    Unicode,
    Tight,
    Off,
    On,
}

fn gap() -> impl Strategy<Value = Gap> {
    prop_oneof![
        12 => Just(Gap::Space),
        3 => Just(Gap::Glue),
        2 => (2u8..6).prop_map(Gap::Spaces),
        1 => Just(Gap::Tab),
        4 => (0u8..8).prop_map(Gap::Newline),
        2 => (2u8..5).prop_map(Gap::Blank),
        1 => Just(Gap::Crlf),
        2 => Just(Gap::Inline),
        2 => Just(Gap::Trailing),
        2 => Just(Gap::OwnLine),
        1 => Just(Gap::Multiline),
        1 => Just(Gap::TrailingMultiline),
        1 => Just(Gap::TrailingMultilineEnd),
        1 => Just(Gap::CrlfMultiline),
        1 => Just(Gap::Unicode),
        1 => Just(Gap::Tight),
        1 => Just(Gap::Off),
        1 => Just(Gap::On),
    ]
}

/// How a number is respelt (its value unchanged).
#[derive(Clone, Copy, Debug)]
enum Respell {
    Keep,
    Plus,
    LeadingZero,
    TrailingPoint,
}

fn respell() -> impl Strategy<Value = Respell> {
    prop_oneof![
        6 => Just(Respell::Keep),
        1 => Just(Respell::Plus),
        1 => Just(Respell::LeadingZero),
        1 => Just(Respell::TrailingPoint),
    ]
}

fn respelt(number: &str, how: Respell) -> String {
    let (sign, digits) = match number.strip_prefix(['-', '+']) {
        Some(d) => (&number[..1], d),
        None => ("", number),
    };
    match how {
        Respell::Keep => number.to_string(),
        Respell::Plus if sign.is_empty() => format!("+{digits}"),
        Respell::Plus => number.to_string(),
        Respell::LeadingZero => format!("{sign}0{digits}"),
        Respell::TrailingPoint if !digits.contains('.') => format!("{sign}{digits}."),
        Respell::TrailingPoint => number.to_string(),
    }
}

/// Re-spaces `text`: the gap before piece `i` is `gaps[i % len]`.
fn decorate(text: &str, gaps: &[Gap], spellings: &[Respell]) -> String {
    let pieces = pieces(text);
    let mut out = String::with_capacity(text.len() * 2);
    let mut prev: Option<PieceKind> = None;
    for (i, piece) in pieces.iter().enumerate() {
        if let Some(prev) = prev {
            let words = matches!(prev, PieceKind::Word | PieceKind::Number)
                && matches!(piece.kind, PieceKind::Word | PieceKind::Number);
            let n = i; // Numbers the comments so that order is visible.
            let g = if gaps.is_empty() {
                &Gap::Space
            } else {
                &gaps[i % gaps.len()]
            };
            match g {
                Gap::Space => out.push(' '),
                Gap::Glue if words => out.push(' '),
                Gap::Glue => {}
                Gap::Spaces(k) => out.extend(std::iter::repeat_n(' ', *k as usize)),
                Gap::Tab => out.push_str("\t \t"),
                Gap::Newline(k) => {
                    out.push('\n');
                    out.extend(std::iter::repeat_n(' ', *k as usize));
                }
                Gap::Blank(k) => out.extend(std::iter::repeat_n('\n', *k as usize)),
                Gap::Crlf => out.push_str("\r\n  "),
                Gap::Inline => out.push_str(&format!(" /* c{n} */ ")),
                Gap::Trailing => out.push_str(&format!(" /* t{n} */\n")),
                Gap::OwnLine => out.push_str(&format!("\n  /* own {n} */\n")),
                Gap::Multiline => out.push_str(&format!("\n/* multi {n}\n     line */ ")),
                Gap::TrailingMultiline => out.push_str(&format!(" /* tm {n}\n line */ ")),
                Gap::TrailingMultilineEnd => out.push_str(&format!(" /* te {n}\n  line */\n")),
                Gap::CrlfMultiline => out.push_str(&format!(" /* crlf {n}\r\n  line */\r\n")),
                Gap::Unicode => out.push_str(&format!(" /* ü→ひ {n} */ ")),
                Gap::Tight => out.push_str(&format!("/*x{n}*/")),
                Gap::Off => out.push_str("\n/* skelfmt: off */\n"),
                Gap::On => out.push_str("\n  /* skelfmt: on */\n"),
            }
        }
        match piece.kind {
            PieceKind::Number if !spellings.is_empty() => {
                out.push_str(&respelt(&piece.text, spellings[i % spellings.len()]))
            }
            _ => out.push_str(&piece.text),
        }
        prev = Some(piece.kind);
    }
    out.push('\n');
    out
}

fn options() -> impl Strategy<Value = FormatOptions> {
    prop_oneof![
        4 => Just(FormatOptions::default()),
        1 => (20usize..120, 0usize..6, any::<bool>()).prop_map(|(width, indent, align)| {
            FormatOptions {
                width,
                indent,
                align,
            }
        }),
    ]
}

/// A generated file, re-spaced, and the options to format it with.
fn generated(kind: FileKind) -> impl Strategy<Value = (String, String, FormatOptions)> {
    (
        1usize..40,
        any::<u64>(),
        prop::collection::vec(gap(), 1..64),
        prop::collection::vec(respell(), 1..16),
        options(),
    )
        .prop_map(move |(joints, seed, gaps, spellings, options)| {
            let g = skel_gen::skeleton(joints, seed);
            match kind {
                FileKind::Skeleton => {
                    let text = decorate(&g.skel, &gaps, &spellings);
                    (String::new(), text, options)
                }
                FileKind::Coords => {
                    let text = decorate(&g.coords, &gaps, &spellings);
                    (g.skel, text, options)
                }
            }
        })
}

/// The checks every generated file must pass; `skeleton` is the coordinate file's skeleton.
fn check(kind: FileKind, skeleton: &str, text: &str, options: &FormatOptions) {
    assert!(
        skel_fmt::syntax_errors(text, kind).is_empty(),
        "the generated file is not valid:\n{text}"
    );
    let once = skel_fmt::format(text, kind, options)
        .unwrap_or_else(|e| panic!("refused: {e:?}\n--- input ---\n{text}"));
    let twice = skel_fmt::format(&once, kind, options)
        .unwrap_or_else(|e| panic!("output refused: {e:?}\n--- output ---\n{once}"));
    assert_eq!(
        twice, once,
        "not idempotent\n--- input ---\n{text}\n--- once ---\n{once}"
    );
    match kind {
        FileKind::Skeleton => assert_eq!(
            skeleton_meaning(&once),
            skeleton_meaning(text),
            "the meaning changed\n--- input ---\n{text}\n--- output ---\n{once}"
        ),
        FileKind::Coords => assert_eq!(
            coords_meaning(skeleton, &once),
            coords_meaning(skeleton, text),
            "the positions changed\n--- input ---\n{text}\n--- output ---\n{once}"
        ),
    }
    assert_eq!(
        comments(&once, kind),
        comments_in_style(text, kind),
        "a comment was lost, changed or moved\n--- input ---\n{text}\n--- output ---\n{once}"
    );
    assert!(
        all_line_breaks_are(&once, line_break_of(text)),
        "mixed line endings\n--- input ---\n{text:?}\n--- output ---\n{once:?}"
    );
}

proptest! {
    #![proptest_config(skel_testkit::property_config(256))]

    #[test]
    fn skeletons_format_idempotently_keeping_meaning_and_comments(
        (_, text, options) in generated(FileKind::Skeleton)
    ) {
        check(FileKind::Skeleton, "", &text, &options);
    }

    #[test]
    fn coordinate_files_format_idempotently_keeping_positions_and_comments(
        (skeleton, text, options) in generated(FileKind::Coords)
    ) {
        check(FileKind::Coords, &skeleton, &text, &options);
    }

    #[test]
    fn byte_soup_is_refused_or_formatted_idempotently(
        text in soup(),
        coords in any::<bool>(),
        options in options(),
    ) {
        let kind = if coords { FileKind::Coords } else { FileKind::Skeleton };
        if let Ok(once) = skel_fmt::format(&text, kind, &options) {
            let twice = skel_fmt::format(&once, kind, &options);
            prop_assert_eq!(twice.as_ref(), Ok(&once), "input: {:?}", text);
            prop_assert_eq!(comments(&once, kind), comments_in_style(&text, kind));
        }
    }

    #[test]
    fn damaged_skeletons_are_refused_or_formatted_idempotently(
        text in mutated(),
        options in options(),
    ) {
        if let Ok(once) = skel_fmt::format(&text, FileKind::Skeleton, &options) {
            let twice = skel_fmt::format(&once, FileKind::Skeleton, &options);
            prop_assert_eq!(twice.as_ref(), Ok(&once), "input: {:?}", text);
            prop_assert_eq!(
                comments(&once, FileKind::Skeleton),
                comments_in_style(&text, FileKind::Skeleton)
            );
            prop_assert_eq!(skeleton_meaning(&once), skeleton_meaning(&text));
        }
    }

    /// `syntax_errors` skips the checker when the tree holds nothing it reports with an E00
    /// code: it must say exactly what the full check says.
    #[test]
    fn syntax_errors_agree_with_the_full_check(
        damaged in mutated(),
        soup in soup(),
        (_, generated, _) in generated(FileKind::Skeleton),
    ) {
        for text in [&damaged, &soup, &generated] {
            prop_assert_eq!(
                skel_fmt::syntax_errors(text, FileKind::Skeleton),
                full_syntax_errors(text),
                "input: {:?}",
                text
            );
        }
    }

    #[test]
    fn any_string_is_refused_or_formatted_idempotently(text in any::<String>()) {
        for kind in [FileKind::Skeleton, FileKind::Coords] {
            if let Ok(once) = skel_fmt::format(&text, kind, &FormatOptions::default()) {
                let twice = skel_fmt::format(&once, kind, &FormatOptions::default());
                prop_assert_eq!(twice.as_ref(), Ok(&once), "input: {:?}", text);
            }
        }
    }
}

/// The E00 errors of the full check, as `syntax_errors` promises them.
fn full_syntax_errors(text: &str) -> Vec<skel_diagnostics::Diagnostic> {
    skel_model::check_skeleton(text, FileId(0))
        .diagnostics
        .into_iter()
        .filter(|d| d.is_error() && d.code.as_str().starts_with("E00"))
        .collect()
}

/// Fragments of the language in any order.
fn soup() -> impl Strategy<Value = String> {
    prop::collection::vec(fragment(), 0..80).prop_map(|f| f.concat())
}

/// A generated skeleton, re-spaced, then damaged a little: fragments inserted (glued to what
/// is there, or set apart by spaces) and ranges cut out, anywhere. A fair share of these
/// still parse, with the formatter's hardest cases: stray tokens, comments anywhere.
fn mutated() -> impl Strategy<Value = String> {
    (
        generated(FileKind::Skeleton),
        prop::collection::vec((any::<prop::sample::Index>(), 0u8..3, fragment()), 1..4),
    )
        .prop_map(|((_, mut text, _), mutations)| {
            for (at, op, fragment) in mutations {
                let mut i = at.index(text.len() + 1);
                while !text.is_char_boundary(i) {
                    i -= 1;
                }
                match op {
                    0 => text.insert_str(i, &fragment),
                    1 => text.insert_str(i, &format!(" {fragment} ")),
                    _ => {
                        let mut j = (i + fragment.len()).min(text.len());
                        while !text.is_char_boundary(j) {
                            j += 1;
                        }
                        text.replace_range(i..j, "");
                    }
                }
            }
            text
        })
}

/// Mostly valid-looking tokens, so that a fair share of what is made of them parses.
fn fragment() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => Just("begin".to_string()),
        4 => Just("end".to_string()),
        4 => Just("(".to_string()),
        4 => Just(")".to_string()),
        3 => Just(":".to_string()),
        3 => Just(";".to_string()),
        6 => "[a-z_][a-z0-9_]{0,12}",
        3 => "[-+]?[0-9]{0,3}(\\.[0-9]{0,3})?",
        2 => Just("body".to_string()),
        2 => Just("x".to_string()),
        2 => Just("/*".to_string()),
        2 => Just("*/".to_string()),
        2 => "/\\*[^*]{0,10}\\*/",
        1 => Just("/* skelfmt: off */".to_string()),
        1 => Just("/* skelfmt: on */".to_string()),
        6 => Just(" ".to_string()),
        3 => Just("\n".to_string()),
        1 => Just("\n\n".to_string()),
        1 => Just("\r\n".to_string()),
        1 => Just("\t".to_string()),
        1 => any::<char>().prop_map(|c| c.to_string()),
    ]
}

/// The decoration itself keeps the files valid and their meaning: otherwise the properties
/// above would test less than they claim.
#[test]
fn decorating_keeps_files_valid() {
    let gaps = [
        Gap::Glue,
        Gap::Trailing,
        Gap::OwnLine,
        Gap::Off,
        Gap::Multiline,
        Gap::Tight,
        Gap::On,
        Gap::Crlf,
        Gap::Inline,
    ];
    let spellings = [Respell::Plus, Respell::LeadingZero, Respell::TrailingPoint];
    for seed in 0..20 {
        let g = skel_gen::skeleton(30, seed);
        let skel = decorate(&g.skel, &gaps, &spellings);
        assert!(
            skel_fmt::syntax_errors(&skel, FileKind::Skeleton).is_empty(),
            "{skel}"
        );
        assert_eq!(skeleton_meaning(&skel), skeleton_meaning(&g.skel));
        let coords = decorate(&g.coords, &gaps, &spellings);
        assert!(
            skel_fmt::syntax_errors(&coords, FileKind::Coords).is_empty(),
            "{coords}"
        );
        assert_eq!(
            coords_meaning(&g.skel, &coords),
            coords_meaning(&g.skel, &g.coords)
        );
        assert!(comments(&skel, FileKind::Skeleton).len() > 10);
    }
}

/// One gap of each kind.
fn every_gap() -> Vec<Gap> {
    vec![
        Gap::Space,
        Gap::Glue,
        Gap::Spaces(3),
        Gap::Tab,
        Gap::Newline(0),
        Gap::Newline(3),
        Gap::Blank(2),
        Gap::Crlf,
        Gap::Inline,
        Gap::Trailing,
        Gap::OwnLine,
        Gap::Multiline,
        Gap::TrailingMultiline,
        Gap::TrailingMultilineEnd,
        Gap::CrlfMultiline,
        Gap::Unicode,
        Gap::Tight,
        Gap::Off,
        Gap::On,
    ]
}

/// Every kind of gap, alone among plain ones (spaces, or line breaks), at every offset of a
/// 7-gap cycle: 7 is prime to the lengths of declarations (3 + 3k pieces) and coordinate
/// lines, so over a file each kind stands before every kind of piece, and between two
/// entries of an aligned run as well as inside one. Run on a few generated figures, as
/// skeletons and as coordinate files: the classes the random cases could miss, every run.
/// (With the fault of issue 13 item 15 back, this fails, as do the random properties.)
#[test]
fn every_gap_before_every_piece() {
    const CYCLE: usize = 7;
    let options = FormatOptions::default();
    for seed in 0..3 {
        let g = skel_gen::skeleton(12, seed);
        for gap in every_gap() {
            for plain in [Gap::Space, Gap::Newline(0)] {
                for at in 0..CYCLE {
                    let mut gaps = vec![plain.clone(); CYCLE];
                    gaps[at] = gap.clone();
                    let skel = decorate(&g.skel, &gaps, &[Respell::Keep]);
                    check(FileKind::Skeleton, "", &skel, &options);
                    let coords = decorate(&g.coords, &gaps, &[Respell::Keep]);
                    check(FileKind::Coords, &g.skel, &coords, &options);
                }
            }
        }
    }
}

/// Issue 13 item 15, as found by `damaged_skeletons_are_refused_or_formatted_idempotently`:
/// a comment spanning lines after a declaration, the next declaration on its last line.
/// The first pass aligned the run; the second split it at the comment.
#[test]
fn a_multi_line_comment_after_a_declaration_keeps_the_run() {
    let text = "body: x -180 180 y -180 180 z -180 180 ; jaw1 : y -27 126.8 z -99.5 10 x -82 25 ; \
                thumb13 : x -157 156 ; /*\n ring14 and what hangs from it. */ ring14 : y -27 53.2 ; \
                l_knee17 : x -172 86 y -9 142 ;\nbegin body (jaw1 thumb13 ring14 l_knee17) end\n";
    check(FileKind::Skeleton, "", text, &FormatOptions::default());
    let once = skel_fmt::format_skeleton(text, &FormatOptions::default()).unwrap();
    assert_eq!(
        once,
        "body:     x -180   180 y  -180 180 z -180 180;\n\
         jaw1:     y  -27 126.8 z -99.5  10 x  -82  25;\n\
         thumb13:  x -157   156; /*\n ring14 and what hangs from it. */\n\
         ring14:   y  -27  53.2;\n\
         l_knee17: x -172    86 y    -9 142;\n\
         begin body\n  (jaw1 thumb13 ring14 l_knee17)\nend\n"
    );
}

/// Found by the `fmt` fuzz target (fuzz/, docs/testing.md), minimized: a declaration inside
/// a second top-level description (E0203, which the formatter does not refuse) is printed as
/// written, and it spans a CRLF line break in a file whose first line break is LF. Its line
/// break came out as CRLF: two line-ending styles in one output.
#[test]
fn a_declaration_printed_as_written_takes_the_files_line_endings() {
    let text = "begin b\nend\nbegin b\u{fffd}h:\r\n;end";
    check(FileKind::Skeleton, "", text, &FormatOptions::default());
    let once = skel_fmt::format_skeleton(text, &FormatOptions::default()).unwrap();
    assert_eq!(once, "begin b\nend\nbegin b\n  \u{fffd}\n  h:\n;\nend\n");
}
