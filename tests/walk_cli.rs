//! `skelsim walk` end to end: what the walk refuses before it plans, and its flags.

mod common;

use common::*;
use std::time::Duration;

/// A walk that would make more frames than `--max-frames` allows is refused at once (E0409,
/// exit 1), before it is planned: planning 10 000 steps, or a target 100 km away, used to
/// take minutes and then fail, or never end. The timeout only keeps a regression from
/// hanging the suite; the refusal takes milliseconds.
#[test]
fn a_walk_too_long_for_the_frame_limit_is_refused_before_it_is_planned() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk.json");
    for args in [
        &["--steps", "10000"][..],
        &["--to", "0", "100000"][..],
        &["--steps", "8", "--max-frames", "100"][..],
    ] {
        let output = skelsim()
            .args(["walk", "human", "-o"])
            .arg(&out)
            .args(args)
            .timeout(Duration::from_secs(60))
            .output()
            .unwrap();
        let stderr = stderr_of(&output);
        assert_eq!(output.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains("E0409"), "{args:?}: {stderr}");
        assert!(stderr.contains("would make at least"), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} wrote frames");
    }
}

/// `--max-frames` counts the initial pose: the default 8-step walk makes 174 frames.
#[test]
fn max_frames_is_the_limit_the_walk_is_checked_against() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk.json");
    skelsim()
        .args(["walk", "human", "--max-frames", "174", "-o"])
        .arg(&out)
        .assert()
        .success();
    let frames = std::fs::read_to_string(&out).unwrap();
    assert_eq!(frames.matches("\"positions\"").count(), 174);
    let output = skelsim()
        .args(["walk", "human", "--max-frames", "173", "-o"])
        .arg(dir.path().join("short.json"))
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1), "{}", stderr_of(&output));
    assert!(stderr_of(&output).contains("E0409"));
}
