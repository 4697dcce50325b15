//! Any script, any bytes: checking and running never panic, never hang, and every
//! diagnostic points inside the script or the figure's files.

mod common;

use common::*;
use proptest::prelude::*;
use skel_diagnostics::FileId;
use skel_sim::{check_moves, run_program, Pose, Processor, RunOptions, ScriptOptions};

const WORDS: &[&str] = &[
    "bend", "pivot", "about", "over", "repeat", "together", "frame", "reset", "end", "kneebend",
    "depth", "lean", "ankles", "knees", "l_knee", "r_knee", "l_ankle", "r_ankle", "l_heel", "body",
    "pelvis", "l_hip", "l_elbow", "spine", "x", "y", "z", "w", "0", "10", "-30", "200", "3x",
    "1e400", "2.5", "-1", "1000000", ";", "\n", "\n", "\n", ":", "(", ")", "/*", "*/", "@",
    "begin",
];

/// Checks and, if clean, runs a script on the human with a small frame limit.
fn check_and_run(script: &str) {
    let figure = figure(HUMAN_SKEL, HUMAN_COORDS);
    let options = ScriptOptions { max_frames: 5_000 };
    let (program, diagnostics) = check_moves(script, FileId(2), &figure, options);
    for d in &diagnostics {
        for label in std::iter::once(&d.primary).chain(&d.secondary) {
            let len = match label.span.file {
                FileId(0) => HUMAN_SKEL.len(),
                FileId(2) => script.len(),
                other => panic!("a label in file {other:?}"),
            };
            assert!(label.span.end as usize <= len, "{d:?}");
            assert!(label.span.start <= label.span.end);
        }
    }
    if diagnostics.iter().any(|d| d.is_error()) {
        return;
    }
    assert!(program.frames <= 5_000);
    let mut sim = Processor::new(figure).unwrap();
    let mut frames: Vec<Pose> = Vec::new();
    let options = RunOptions {
        strict: false,
        initial_frame: true,
    };
    run_program(&program, &mut sim, options, &mut frames, &mut |_, _| {}).unwrap();
    assert_eq!(frames.len() as u64, program.frames);
    for pose in &frames {
        assert!(pose.positions.iter().all(|p| p.is_finite()));
    }
}

proptest! {
    #![proptest_config(skel_testkit::property_config(400))]

    #[test]
    fn token_soup_never_panics(words in prop::collection::vec(prop::sample::select(WORDS), 0..60)) {
        check_and_run(&words.join(" "));
    }

    #[test]
    fn mutated_scripts_never_panic(
        cut in 0usize..400,
        insert in prop::sample::select(WORDS),
        at in 0usize..400,
    ) {
        let script = include_str!("../../../tests/fixtures/diagnostics/clean-script.moves");
        let mut bytes = script.as_bytes().to_vec();
        let cut = cut.min(bytes.len());
        bytes.drain(cut..(cut + 7).min(bytes.len()));
        let at = at.min(bytes.len());
        bytes.splice(at..at, insert.bytes().chain(*b" "));
        let text = String::from_utf8_lossy(&bytes);
        check_and_run(&text);
    }
}

#[test]
fn a_huge_script_is_checked_in_linear_time_without_recursion() {
    // 200 000 statements and 100 000 nested blocks: parsed flat, checked to the depth limit.
    let flat = "bend l_elbow x -1\nbend l_elbow x 1\n".repeat(100_000);
    let figure = figure(HUMAN_SKEL, HUMAN_COORDS);
    let options = ScriptOptions {
        max_frames: 1_000_000,
    };
    let (program, diagnostics) = check_moves(&flat, FileId(2), &figure, options);
    assert!(diagnostics.is_empty(), "{:?}", &diagnostics[..1]);
    assert_eq!(program.ops.len(), 200_000);
    let deep = "repeat 2\n".repeat(100_000) + "frame\n" + &"end\n".repeat(100_000);
    let handle = std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(move || {
            let figure = figure;
            let (_, diagnostics) = check_moves(&deep, FileId(2), &figure, ScriptOptions::default());
            diagnostics.iter().map(|d| d.code).collect::<Vec<_>>()
        })
        .unwrap();
    let codes = handle.join().expect("no stack overflow");
    assert_eq!(codes, [skel_diagnostics::Code::NestedTooDeeply]);
}
