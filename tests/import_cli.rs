//! End-to-end tests of `skelsim import`: the files written (and not written), exit codes,
//! and diagnostics with the source's file, line and column.

mod common;
use common::skelsim;
use skel_frames::read_frames;
use std::path::Path;

const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/diagnostics");

use skel_testkit::mocap_path as mocap;

/// The text with every run of white space one space (the formatter aligns columns).
fn words(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn stderr(assert: &assert_cmd::assert::Assert) -> String {
    String::from_utf8(assert.get_output().stderr.clone()).unwrap()
}

#[test]
fn asf_with_amc_writes_skeleton_coordinates_and_frames_that_check_clean() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let assert = skelsim()
        .arg("import")
        .arg(mocap("11.asf"))
        .arg("--motion")
        .arg(mocap("11_01.amc"))
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    let err = stderr(&assert);
    // CMU's motion leaves CMU's limits: warnings, with the AMC's line and column.
    assert!(err.contains("W0615"), "{err}");
    assert!(err.contains("wrote"), "{err}");
    assert!(err.contains("597 frames"), "{err}");
    let skel = out.join("11.skel");
    for name in ["11.skel", "11.coords", "11.frames.json"] {
        assert!(out.join(name).is_file(), "{name}");
    }
    let text = std::fs::read_to_string(&skel).unwrap();
    assert!(text.contains("lfemur:"), "{text}");
    assert!(text.contains("begin body"), "{text}");
    let coords = std::fs::read_to_string(out.join("11.coords")).unwrap();
    assert!(words(&coords).contains("axis 0 0 20 XYZ"), "{coords}");
    let frames =
        read_frames(&std::fs::read_to_string(out.join("11.frames.json")).unwrap()).unwrap();
    assert_eq!(frames.frames.len(), 597);
    assert_eq!(frames.fps, 120.0);
    // The files check clean with skelsim itself, warnings denied.
    skelsim()
        .arg("check")
        .arg(&skel)
        .arg("--deny-warnings")
        .assert()
        .success();
}

#[test]
fn the_short_format_gives_the_amc_line_and_column_of_crlf_files() {
    let dir = tempfile::tempdir().unwrap();
    let assert = skelsim()
        .arg("import")
        .arg(mocap("11.asf"))
        .arg("--motion")
        .arg(mocap("11_01.amc"))
        .arg("-o")
        .arg(dir.path())
        .args(["--message-format", "short"])
        .assert()
        .success();
    let err = stderr(&assert);
    // Line 26 of 11_01.amc is `lthumb 19.7422 61.6293` (CRLF): its z angle, 61.6293, is
    // past lthumb's z limit of 45 and starts at column 16.
    let amc = std::fs::read_to_string(mocap("11_01.amc")).unwrap();
    assert_eq!(amc.split("\r\n").nth(25), Some("lthumb 19.7422 61.6293"));
    assert!(
        err.contains("11_01.amc:26:16: warning[W0615]: `lthumb` turns about z"),
        "{err}"
    );
}

#[test]
fn bvh_writes_its_motion() {
    let dir = tempfile::tempdir().unwrap();
    skelsim()
        .arg("import")
        .arg(mocap("sinusoidal.bvh"))
        .arg("-o")
        .arg(dir.path())
        .args(["--name", "wave"])
        .assert()
        .success();
    let frames =
        read_frames(&std::fs::read_to_string(dir.path().join("wave.frames.json")).unwrap())
            .unwrap();
    assert_eq!(frames.frames.len(), 120);
    assert!((frames.fps - 60.0).abs() < 1e-9);
    assert!(dir.path().join("wave.skel").is_file());
    assert!(dir.path().join("wave.coords").is_file());
}

#[test]
fn an_asf_without_motion_writes_no_frames() {
    let dir = tempfile::tempdir().unwrap();
    skelsim()
        .arg("import")
        .arg(mocap("11.asf"))
        .arg("-o")
        .arg(dir.path())
        .assert()
        .success();
    assert!(dir.path().join("11.skel").is_file());
    assert!(!dir.path().join("11.frames.json").exists());
}

#[test]
fn errors_write_nothing_and_exit_1_with_every_problem_located() {
    let dir = tempfile::tempdir().unwrap();
    let assert = skelsim()
        .arg("import")
        .arg(Path::new(FIXTURES).join("value-not-a-number.asf"))
        .arg("-o")
        .arg(dir.path())
        .args(["--message-format", "short"])
        .assert()
        .code(1);
    let err = stderr(&assert);
    assert!(
        err.contains(
            "value-not-a-number.asf:24:19: error[E0603]: `seventy` is not a finite number"
        ),
        "{err}"
    );
    assert!(
        err.contains("value-not-a-number.asf:30:16: error[E0603]"),
        "{err}"
    );
    assert!(err.contains("nothing was written"), "{err}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn an_existing_output_is_left_as_it_was_when_the_import_fails() {
    let dir = tempfile::tempdir().unwrap();
    let skel = dir.path().join("truncated-bvh-motion.skel");
    std::fs::write(&skel, "old").unwrap();
    skelsim()
        .arg("import")
        .arg(Path::new(FIXTURES).join("truncated-bvh-motion.bvh"))
        .arg("-o")
        .arg(dir.path())
        .assert()
        .code(1);
    assert_eq!(std::fs::read_to_string(&skel).unwrap(), "old");
}

#[test]
fn json_diagnostics_carry_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let assert = skelsim()
        .arg("import")
        .arg(Path::new(FIXTURES).join("channel-count-mismatch.bvh"))
        .arg("-o")
        .arg(dir.path())
        .args(["--message-format", "json"])
        .assert()
        .code(1);
    let out = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    let json_start = out.find('{').or_else(|| out.find('[')).expect("JSON");
    let json_end = out.rfind(['}', ']']).expect("JSON") + 1;
    let value: serde_json::Value = serde_json::from_str(&out[json_start..json_end]).unwrap();
    let text = value.to_string();
    assert!(text.contains("E0611"), "{text}");
    assert!(text.contains("\"line\":9"), "{text}");
}

#[test]
fn usage_problems_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    // Not an .asf or .bvh.
    skelsim()
        .arg("import")
        .arg(mocap("11_01.amc"))
        .arg("-o")
        .arg(dir.path())
        .assert()
        .code(2);
    // --motion with a .bvh.
    skelsim()
        .arg("import")
        .arg(mocap("sinusoidal.bvh"))
        .arg("--motion")
        .arg(mocap("11_01.amc"))
        .arg("-o")
        .arg(dir.path())
        .assert()
        .code(2);
    // A file that is not there.
    let assert = skelsim()
        .arg("import")
        .arg(dir.path().join("missing.asf"))
        .arg("-o")
        .arg(dir.path())
        .assert()
        .code(2);
    assert!(stderr(&assert).contains("E0901"));
    // A scale that is not positive.
    skelsim()
        .arg("import")
        .arg(mocap("11.asf"))
        .arg("-o")
        .arg(dir.path())
        .args(["--scale", "0"])
        .assert()
        .code(2);
}

#[test]
fn scale_multiplies_every_length() {
    let dir = tempfile::tempdir().unwrap();
    skelsim()
        .arg("import")
        .arg(mocap("sinusoidal.bvh"))
        .arg("-o")
        .arg(dir.path())
        .args(["--scale", "0.01"])
        .assert()
        .success();
    let coords = std::fs::read_to_string(dir.path().join("sinusoidal.coords")).unwrap();
    assert!(words(&coords).contains("child1: 0 0.05 0;"), "{coords}");
}

/// `--name` names files inside `-o`: a path in it would write elsewhere.
#[test]
fn a_name_that_is_not_a_plain_file_name_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let bvh = Path::new(FIXTURES).join("clean-bvh-leg.bvh");
    for name in ["../x", "a/b", "..", ".", "", ".hidden", "a\\b", "x\u{7}"] {
        let output = skelsim()
            .arg("import")
            .arg(&bvh)
            .arg("-o")
            .arg(&out)
            .args(["--name", name])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "--name {name:?}: {stderr}");
        assert!(
            stderr.contains("--name") && stderr.contains("help:"),
            "{stderr}"
        );
    }
    let written: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert!(written.is_empty(), "nothing written anywhere: {written:?}");
    skelsim()
        .arg("import")
        .arg(&bvh)
        .arg("-o")
        .arg(&out)
        .args(["--name", "leg_2-b"])
        .assert()
        .success();
    assert!(out.join("leg_2-b.skel").exists());
}
