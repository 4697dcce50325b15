//! `skelsim analyze` end to end: the real binary on the bundled walks, a script's frames and
//! imported motion capture; the table, the JSON report, the plots, and bad input.

mod common;

use common::{kneebend, skelsim, stderr_of, ROOT};
use std::path::{Path, PathBuf};

fn walk(dir: &Path, figure: &str, extra: &[&str]) -> PathBuf {
    let out = dir.join(format!("{figure}.json"));
    skelsim()
        .args(["walk", figure])
        .args(extra)
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    out
}

fn analyze(args: &[&std::ffi::OsStr]) -> std::process::Output {
    skelsim().arg("analyze").args(args).output().unwrap()
}

#[test]
fn the_human_walk_gets_a_table_with_every_section() {
    let dir = tempfile::tempdir().unwrap();
    let frames = walk(dir.path(), "human", &[]);
    let output = analyze(&[frames.as_os_str(), "--figure".as_ref(), "human".as_ref()]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    let table = String::from_utf8(output.stdout).unwrap();
    for line in [
        "feet (2)",
        "l_ankle        left         heel `l_heel`, toe `l_toe`",
        "strides (",
        "cadence ",
        "double support ",
        "foot slip ",
        "skating ratio   0.",
        "joint limits    0 angles past their ranges",
        "segment length ",
        "speed group ",
        "GPS (sagittal)  needs --norms",
    ] {
        assert!(table.contains(line), "missing {line:?} in\n{table}");
    }
}

#[test]
fn the_json_report_is_versioned_and_has_the_gps_with_norms() {
    let dir = tempfile::tempdir().unwrap();
    let frames = walk(dir.path(), "human", &[]);
    let Some(text) =
        skel_testkit::gait_norms("the_json_report_is_versioned_and_has_the_gps_with_norms")
    else {
        return;
    };
    let norms = dir.path().join("Schwartz2008.json");
    std::fs::write(&norms, text).unwrap();
    let report = dir.path().join("report.json");
    let output = analyze(&[
        frames.as_os_str(),
        "--json".as_ref(),
        "--norms".as_ref(),
        norms.as_os_str(),
        "-o".as_ref(),
        report.as_os_str(),
    ]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert!(output.stdout.is_empty());
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(json["format"], "skel-gait-analysis");
    assert_eq!(json["version"], 1);
    assert_eq!(json["feet"].as_array().unwrap().len(), 2);
    let gps = json["score"]["gps"]["gps"].as_f64().unwrap();
    assert!(gps > 0.0 && gps < 30.0, "{gps}");
    assert_eq!(
        json["sagittal"]["legs"][0]["knee"]["mean"]
            .as_array()
            .unwrap()
            .len(),
        51
    );
}

#[test]
fn plots_are_svg_with_a_bar_per_contact_and_a_curve_per_leg() {
    let dir = tempfile::tempdir().unwrap();
    let frames = walk(dir.path(), "human", &[]);
    // The norms' band is drawn when the norms are there (else this part skips, saying so).
    let norms = skel_testkit::gait_norms(
        "plots_are_svg_with_a_bar_per_contact_and_a_curve_per_leg",
    )
    .map(|text| {
        let path = dir.path().join("Schwartz2008.json");
        std::fs::write(&path, text).unwrap();
        path
    });
    let plots = dir.path().join("plots");
    let mut args = vec![
        frames.as_os_str(),
        "--json".as_ref(),
        "--plot".as_ref(),
        plots.as_os_str(),
    ];
    if let Some(path) = &norms {
        args.extend(["--norms".as_ref(), path.as_os_str()]);
    }
    let output = analyze(&args);
    assert!(output.status.success(), "{}", stderr_of(&output));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let contacts: usize = json["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["contacts"].as_array().unwrap().len())
        .sum();
    let footfalls = std::fs::read_to_string(plots.join("footfalls.svg")).unwrap();
    let doc = roxmltree::Document::parse(&footfalls).unwrap();
    let bars = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("contact"))
        .count();
    assert_eq!(bars, contacts);
    for joint in ["hip", "knee", "ankle"] {
        let svg = std::fs::read_to_string(plots.join(format!("{joint}.svg"))).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let legs: Vec<_> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("leg"))
            .collect();
        assert_eq!(legs.len(), 2, "{joint}");
        assert_eq!(legs[0].attribute("points").unwrap().split(' ').count(), 51);
        let band = doc
            .descendants()
            .any(|n| n.attribute("class") == Some("norm-band"));
        assert_eq!(band, norms.is_some(), "{joint}");
    }
}

#[test]
fn the_dragon_a_kneebend_and_imported_motion_capture_are_analysed() {
    let dir = tempfile::tempdir().unwrap();
    let dragon = walk(dir.path(), "dragon", &["--steps", "4"]);
    let output = analyze(&[dragon.as_os_str(), "--json".as_ref()]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(json["feet"].as_array().unwrap().len(), 6);
    let squat = kneebend(dir.path());
    let output = analyze(&[squat.as_os_str()]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert!(String::from_utf8_lossy(&output.stdout).contains("no gait cycle: a foot's initial"));
    assert!(
        stderr_of(&output).contains("kneebend.json`: frames 0-")
            && stderr_of(&output).contains("no gait cycle"),
        "{}",
        stderr_of(&output)
    );
    let output = analyze(&[squat.as_os_str(), "--require-cycle".as_ref()]);
    assert_eq!(output.status.code(), Some(1));
    assert!(output.stdout.is_empty());
    assert!(
        stderr_of(&output).starts_with("error: "),
        "{}",
        stderr_of(&output)
    );
    let mocap = Path::new(ROOT).join("tests/data/mocap");
    let cmu = dir.path().join("cmu");
    skelsim()
        .arg("import")
        .arg(mocap.join("11.asf"))
        .arg("--motion")
        .arg(mocap.join("11_01.amc"))
        .args(["--scale", "0.056444", "-o"])
        .arg(&cmu)
        .assert()
        .success();
    let output = analyze(&[
        cmu.join("11.frames.json").as_os_str(),
        "--figure".as_ref(),
        cmu.join("11.skel").as_os_str(),
    ]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    let table = String::from_utf8_lossy(&output.stdout);
    assert!(
        table.contains("lfoot          left         heel made below the ankle"),
        "{table}"
    );
}

#[test]
fn bad_input_gets_a_message_with_the_place_and_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.json");
    std::fs::write(
        &bad,
        "{\"format\":\"skel-frames\",\"version\":1,\n\"fps\":30,\"joints\":[}",
    )
    .unwrap();
    let output = analyze(&[bad.as_os_str()]);
    assert_eq!(output.status.code(), Some(1));
    let message = stderr_of(&output);
    assert!(
        message.contains("bad.json` is not a valid frames file")
            && message.contains("line 2 column"),
        "{message}"
    );
    // NaN is not JSON: the reader says where it is.
    let frames = walk(dir.path(), "human", &["--steps", "2"]);
    let text = std::fs::read_to_string(&frames).unwrap();
    let nan = dir.path().join("nan.json");
    std::fs::write(
        &nan,
        text.replacen("\"positions\":[[", "\"positions\":[[NaN,", 1),
    )
    .unwrap();
    let output = analyze(&[nan.as_os_str()]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr_of(&output).contains("line "),
        "{}",
        stderr_of(&output)
    );
    let empty = dir.path().join("empty.json");
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut none = json.clone();
    none["frames"] = serde_json::json!([]);
    std::fs::write(&empty, none.to_string()).unwrap();
    let output = analyze(&[empty.as_os_str()]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr_of(&output).contains("empty.json` has no frames"),
        "{}",
        stderr_of(&output)
    );
    // The hand has no feet (a figure standing on its wrist would have one).
    let hand = dir.path().join("hand.json");
    skelsim()
        .args(["run", "hand", "-", "-o"])
        .arg(&hand)
        .write_stdin("frame 3\n")
        .assert()
        .success();
    // Its lowest joint stands in for a foot; with no gait cycle the report says so (exit 0,
    // slip and penetration still measured) and leaves the cycle's figures out.
    let output = analyze(&[hand.as_os_str()]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert!(
        stderr_of(&output).contains("no gait cycle"),
        "{}",
        stderr_of(&output)
    );
    assert!(!String::from_utf8_lossy(&output.stdout).contains("cadence "));
    // Frames of another figure than --figure.
    let output = analyze(&[frames.as_os_str(), "--figure".as_ref(), "dragon".as_ref()]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr_of(&output).contains("not the frames' figure"),
        "{}",
        stderr_of(&output)
    );
    let output = analyze(&["missing.json".as_ref()]);
    assert_eq!(output.status.code(), Some(2));
}

/// Issue 13 item 4: the report never overwrites the frames it reads.
#[test]
fn the_report_cannot_be_written_over_its_own_frames() {
    let dir = tempfile::tempdir().unwrap();
    let frames = walk(dir.path(), "human", &[]);
    let before = std::fs::read(&frames).unwrap();
    let output = analyze(&[frames.as_os_str(), "-o".as_ref(), frames.as_os_str()]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr_of(&output));
    assert!(
        stderr_of(&output).contains("the frames"),
        "{}",
        stderr_of(&output)
    );
    assert_eq!(std::fs::read(&frames).unwrap(), before);
}
