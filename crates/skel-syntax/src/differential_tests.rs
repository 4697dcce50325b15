//! The merged-token fast path ([`crate::lexer::Lexer::merging`]) against the token-by-token
//! parse: for every input, the same tree and the same diagnostics. The lexer's documentation
//! argues why they agree; this holds it to that on real files, files generated at every
//! size, mutations of both, soups of constructs well-formed and broken, and files that reach
//! the recovery limit just before, inside and after a construct that merges (the one
//! subtlety, `Lexer::may_merge`).
//!
//! The random cases run from the workspace's fixed seed (`skel_testkit::property_config`),
//! so the suite cannot flake; a failure prints its input.

use crate::lexer::MAX_RECOVERIES;
use crate::{parse_skeleton_lexed, Lexing, ParsedSkeleton};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;
use skel_diagnostics::FileId;

const FILE: FileId = FileId(1);

fn parse(text: &str, lexing: Lexing) -> ParsedSkeleton {
    parse_skeleton_lexed(text, FILE, Default::default(), lexing)
}

/// Fails unless both ways give the same tree and the same diagnostics for `text`.
fn agree(text: &str) -> Result<(), TestCaseError> {
    let merged = parse(text, Lexing::Merged);
    let plain = parse(text, Lexing::TokenByToken);
    prop_assert_eq!(
        &merged.diagnostics,
        &plain.diagnostics,
        "diagnostics differ for {:?}",
        text
    );
    prop_assert!(
        merged.tree == plain.tree,
        "trees differ for {:?}:\nmerged {:#?}\nplain {:#?}",
        text,
        merged.tree,
        plain.tree
    );
    Ok(())
}

/// The workspace's property-test configuration (a fixed seed: the same cases every run) for
/// `cases` cases, run over `strategy`.
fn run<S: Strategy>(cases: u32, strategy: S, check: impl Fn(S::Value) -> Result<(), TestCaseError>)
where
    S::Value: std::fmt::Debug,
{
    let mut runner = TestRunner::new(skel_testkit::property_config(cases));
    if let Err(failure) = runner.run(&strategy, check) {
        panic!("{failure}");
    }
}

const FILES: &[&str] = &[
    include_str!("../../../skeletons/human.skel"),
    include_str!("../../../skeletons/dragon.skel"),
    include_str!("../../../skeletons/hand.skel"),
    include_str!("../../../tests/fixtures/paper/figure1_dragon_declarations.skel"),
    include_str!("../../../tests/fixtures/paper/figure2_human.skel"),
    include_str!("../../../tests/fixtures/paper/hand_example.skel"),
    include_str!("../../../tests/fixtures/paper/index_limb.skel"),
    include_str!("../../../tests/fixtures/paper/wrist_compound.skel"),
];

/// What the mutations insert: the pieces of constructs that merge, and what breaks them.
const FRAGMENTS: &[&str] = &[
    "begin",
    "end",
    "body",
    "(",
    ")",
    ":",
    ";",
    " ",
    "\n",
    "x",
    "0",
    "-150",
    "1.2.3",
    "4x",
    "/*",
    "*/",
    "/* c */",
    "@",
    "é",
    "\u{3000}",
    "a: x 0 1;",
    "(a b)",
    "begin a b end",
    "begin a (b c) end",
];

#[test]
fn real_files_agree() {
    for text in FILES {
        agree(text).unwrap();
    }
}

#[test]
fn generated_files_agree() {
    for (joints, seed) in [(1, 1), (10, 2), (100, 3), (1_000, 4), (5_000, 5)] {
        agree(&skel_gen::skeleton(joints, seed).skel).unwrap();
    }
}

#[test]
fn mutated_files_agree() {
    let generated: Vec<String> = (1..4).map(|s| skel_gen::skeleton(60, s).skel).collect();
    let mut texts: Vec<String> = FILES.iter().map(|t| t.to_string()).collect();
    texts.extend(generated);
    let strategy = (
        prop::sample::select(texts),
        prop::collection::vec(skel_testkit::mutation(FRAGMENTS), 1..6),
    );
    run(1_500, strategy, |(text, mutations)| {
        let bytes = skel_testkit::mutate(&text, &mutations);
        agree(&String::from_utf8_lossy(&bytes))
    });
}

/// Constructs that merge, the same broken, and what lies between them.
fn piece() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "a: x 0 1;",
        "b : y -5 5 z 0 .5 ;",
        "c: /* c */ x 0 1;",
        "d:;",
        "e: x 0",
        "f: x 0 1 g: y 0 1;",
        "h: x 0 (",
        "(a b c)",
        "( a /* c */ b )",
        "(a",
        "(a (b c)",
        "()",
        "(a: x)",
        "begin a b end",
        "begin a (b c) begin d e end end",
        "begin a",
        "begin (a) end",
        "begin end",
        "begin a b: x 0 1; end",
        "end",
        ")",
        "body",
        "4x",
        "@",
        "é",
        "/* x */",
        "/* /* */",
        " ",
        "\n",
    ])
}

#[test]
fn construct_soups_agree() {
    let strategy = prop::collection::vec(piece(), 0..60).prop_map(|p| p.join(" "));
    run(3_000, strategy, |text| agree(&text));
}

/// A construct that merges, placed where the parser has made `errors` recoveries: the lexer
/// must stop at the same token both ways.
#[test]
fn the_recovery_limit_falls_alike_around_merged_constructs() {
    // Each costs one recovery: a limb directly inside a limb; a `begin` without a name.
    let errors = ["(a (b) ", "begin ( "];
    let tails = [
        "(a b c) (d e)",
        "begin a b end",
        "begin a (b c) end begin d end",
        "a: x 0 1; b: y 0 1;",
        "((a b) c)",
    ];
    let limit = MAX_RECOVERIES as usize;
    for error in errors {
        for tail in tails {
            for count in limit - 4..=limit + 1 {
                let text = format!("begin body {} {tail} end", error.repeat(count));
                agree(&text).unwrap();
                // The counts cross the limit: the parse goes on at the first, stops at the last.
                if count == limit - 4 || count == limit + 1 {
                    let stopped = parse(&text, Lexing::Merged)
                        .diagnostics
                        .iter()
                        .any(|d| d.message.starts_with("too many syntax errors"));
                    assert_eq!(stopped, count > limit, "{count} × {error:?}, then {tail:?}");
                }
            }
        }
    }
}
