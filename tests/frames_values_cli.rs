//! Frames files whose numbers are not a motion (a frame rate of 0, −30 or 1e308, a position
//! of 1e308) are refused when read, by every program that reads frames: render (GIF, SVG,
//! APNG), play, export (BVH, glTF) and analyze. Each says where the bad value is and exits 1,
//! and writes nothing. (Issue 13, item 10.)

mod common;
use common::{kneebend, skelsim, stderr_of};
use std::path::Path;

/// The kneebend cut to its first three frames, with `edit` applied to its JSON.
fn frames_with(
    dir: &Path,
    name: &str,
    edit: impl Fn(&mut serde_json::Value),
) -> std::path::PathBuf {
    let text = std::fs::read_to_string(kneebend(dir)).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["frames"].as_array_mut().unwrap().truncate(3);
    edit(&mut json);
    let path = dir.join(name);
    std::fs::write(&path, json.to_string()).unwrap();
    path
}

/// Every consumer's command line, reading `frames` and writing into `dir`; the second item
/// is the file it would write.
fn consumers(
    frames: &Path,
    dir: &Path,
) -> Vec<(Vec<std::ffi::OsString>, Option<std::path::PathBuf>)> {
    let out = |name: &str| dir.join(name);
    let os = |args: &[&std::ffi::OsStr]| args.iter().map(|a| a.to_os_string()).collect();
    let f = frames.as_os_str();
    let mut all = Vec::new();
    for name in ["k.gif", "k.svg", "k.apng"] {
        let o = out(name);
        all.push((
            os(&[
                "render".as_ref(),
                f,
                "--animate".as_ref(),
                "-o".as_ref(),
                o.as_os_str(),
            ]),
            Some(o),
        ));
    }
    let page = out("k.html");
    all.push((
        os(&[
            "play".as_ref(),
            f,
            "--open-browser".as_ref(),
            "no".as_ref(),
            "-o".as_ref(),
            page.as_os_str(),
        ]),
        Some(page),
    ));
    for name in ["k.bvh", "k.gltf"] {
        let o = out(name);
        all.push((
            os(&[
                "export".as_ref(),
                "human".as_ref(),
                "--frames".as_ref(),
                f,
                "-o".as_ref(),
                o.as_os_str(),
            ]),
            Some(o),
        ));
    }
    all.push((os(&["analyze".as_ref(), f]), None));
    all
}

fn every_consumer_refuses(frames: &Path, dir: &Path, expected: &str) {
    for (args, output) in consumers(frames, dir) {
        let run = skelsim().args(&args).output().unwrap();
        let stderr = stderr_of(&run);
        assert_eq!(run.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.contains("is not a valid frames file") && stderr.contains(expected),
            "{args:?}: {stderr}"
        );
        if let Some(output) = output {
            assert!(!output.exists(), "{args:?} wrote {}", output.display());
        }
    }
}

#[test]
fn frame_rates_of_0_minus_30_and_1e308_are_refused_by_every_consumer() {
    let dir = tempfile::tempdir().unwrap();
    for (fps, shown) in [(0.0, "0.0"), (-30.0, "-30.0"), (1e308, "1e308")] {
        let frames = frames_with(dir.path(), "bad.json", |json| json["fps"] = fps.into());
        every_consumer_refuses(
            &frames,
            dir.path(),
            &format!("`fps`: {shown} is not a frame rate: frames per second are above 0 and at most 1000"),
        );
    }
}

#[test]
fn a_position_of_1e308_is_refused_by_every_consumer_with_its_frame_and_joint() {
    let dir = tempfile::tempdir().unwrap();
    let frames = frames_with(dir.path(), "far.json", |json| {
        json["frames"][2]["positions"][5][1] = 1e308.into();
    });
    let text = std::fs::read_to_string(&frames).unwrap();
    let joints: serde_json::Value = serde_json::from_str(&text).unwrap();
    let name = joints["joints"][5]["name"].as_str().unwrap().to_string();
    every_consumer_refuses(
        &frames,
        dir.path(),
        &format!("frame 2, joint 5 (`{name}`): position y is 1e308"),
    );
}

#[test]
fn a_sound_copy_of_the_same_frames_is_accepted_by_every_consumer() {
    // The refusals above are the values', not the edited file's.
    let dir = tempfile::tempdir().unwrap();
    let frames = frames_with(dir.path(), "good.json", |_| {});
    for (args, output) in consumers(&frames, dir.path()) {
        let run = skelsim().args(&args).output().unwrap();
        assert_eq!(run.status.code(), Some(0), "{args:?}: {}", stderr_of(&run));
        if let Some(output) = output {
            assert!(output.exists(), "{args:?}");
        }
    }
}

#[test]
fn a_figure_beyond_32_bit_floats_is_refused_by_the_gltf_export() {
    // A .coords file only demands finite numbers; glTF stores 32-bit floats.
    let dir = tempfile::tempdir().unwrap();
    let skel = dir.path().join("far.skel");
    std::fs::write(&skel, "a : x -90 90 ;\nbegin body ( a ) end\n").unwrap();
    std::fs::write(
        dir.path().join("far.coords"),
        format!("body: 0 0 0;\na: 0 1{} 0;\n", "0".repeat(39)),
    )
    .unwrap();
    let out = dir.path().join("far.gltf");
    let run = skelsim()
        .arg("export")
        .arg(&skel)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = stderr_of(&run);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("the initial pose of `a` holds 1e39, beyond glTF's 32-bit floats"),
        "{stderr}"
    );
    assert!(!out.exists());
}
