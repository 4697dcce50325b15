//! End-to-end tests of `skelsim export`: the files it writes (BVH re-read by `bvh_anim`, glTF
//! and GLB by `gltf-json`), atomically, and the exit codes and messages for frames of another
//! figure, figures with errors, and usage mistakes. The files' content is tested in
//! crates/skel-export/tests; their validity by the Khronos validator in tests/gltf
//! (scripts/test-gltf.sh).

mod common;
use common::{kneebend, skelsim, stderr_of};

#[test]
fn the_initial_pose_as_bvh() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("human.bvh");
    let assert = skelsim()
        .args(["export", "human", "--to", "bvh", "-o"])
        .arg(&out)
        .assert()
        .success();
    let stderr = stderr_of(assert.get_output());
    assert!(
        stderr.contains("wrote the initial pose of `<bundled>/human.skel` (53 joints)"),
        "{stderr}"
    );
    let bvh = bvh_anim::from_bytes(std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(bvh.joints().count(), 53);
    assert_eq!(bvh.num_frames(), 1);
    assert_eq!(bvh.root_joint().unwrap().data().name(), "body");
}

#[test]
fn frames_as_bvh_gltf_and_glb() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    let count = skel_frames::read_frames(&std::fs::read_to_string(&frames).unwrap())
        .unwrap()
        .frames
        .len();
    for name in ["knee.bvh", "knee.gltf", "knee.glb"] {
        let out = dir.path().join(name);
        // The format from the extension.
        let assert = skelsim()
            .args(["export", "human", "--frames"])
            .arg(&frames)
            .arg("-o")
            .arg(&out)
            .assert()
            .success();
        let stderr = stderr_of(assert.get_output());
        assert!(
            stderr.contains(&format!("wrote {count} frames")),
            "{stderr}"
        );
    }
    let bvh = bvh_anim::from_bytes(std::fs::read(dir.path().join("knee.bvh")).unwrap()).unwrap();
    assert_eq!(bvh.num_frames(), count);
    // The .gltf names its buffer, written beside it.
    let json = std::fs::read(dir.path().join("knee.gltf")).unwrap();
    let root = gltf_json::Root::from_slice(&json).unwrap();
    assert_eq!(root.buffers[0].uri.as_deref(), Some("knee.bin"));
    let bin = std::fs::read(dir.path().join("knee.bin")).unwrap();
    assert_eq!(root.buffers[0].byte_length.0 as usize, bin.len());
    assert_eq!(root.animations.len(), 1);
    assert_eq!(root.nodes.len(), 54);
    let glb = std::fs::read(dir.path().join("knee.glb")).unwrap();
    assert_eq!(&glb[..4], b"glTF");
    // Nothing else is left in the folder: no temporary files.
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "knee.bin",
            "knee.bvh",
            "knee.glb",
            "knee.gltf",
            "kneebend.json"
        ]
    );
}

#[test]
fn frames_of_another_figure_are_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    let out = dir.path().join("hand.glb");
    let assert = skelsim()
        .args(["export", "hand", "--frames"])
        .arg(&frames)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(1);
    let stderr = stderr_of(assert.get_output());
    assert!(
        stderr.contains("cannot export")
            && stderr
                .contains("of `<bundled>/hand.skel`: the frames have 53 joints and the figure"),
        "{stderr}"
    );
    assert!(stderr.contains("help: these frames were made from another figure"));
    assert!(!out.exists());
}

#[test]
fn a_renamed_joint_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    let text = std::fs::read_to_string(&frames)
        .unwrap()
        .replace("\"l_knee\"", "\"l_knie\"");
    std::fs::write(&frames, text).unwrap();
    let assert = skelsim()
        .args(["export", "human", "--frames"])
        .arg(&frames)
        .arg("-o")
        .arg(dir.path().join("x.bvh"))
        .assert()
        .code(1);
    let stderr = stderr_of(assert.get_output());
    assert!(
        stderr.contains("is `l_knie` in the frames and `l_knee` in the figure"),
        "{stderr}"
    );
}

#[test]
fn a_file_that_is_not_frames_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("not.json");
    std::fs::write(&frames, "{\"format\":\"something else\"}").unwrap();
    let assert = skelsim()
        .args(["export", "human", "--frames"])
        .arg(&frames)
        .arg("-o")
        .arg(dir.path().join("x.glb"))
        .assert()
        .code(1);
    assert!(stderr_of(assert.get_output()).contains("is not a valid frames file"));
    let assert = skelsim()
        .args(["export", "human", "--frames"])
        .arg(dir.path().join("missing.json"))
        .arg("-o")
        .arg(dir.path().join("x.glb"))
        .assert()
        .code(2);
    assert!(stderr_of(assert.get_output()).contains("cannot read"));
}

#[test]
fn a_figure_with_errors_is_reported_and_not_exported() {
    let dir = tempfile::tempdir().unwrap();
    let skel = dir.path().join("bad.skel");
    std::fs::write(&skel, "knee: x 0 135;\nbegin body (hip knee ankle end\n").unwrap();
    std::fs::write(
        dir.path().join("bad.coords"),
        "body: 0 1 0; hip: 0 1 0; knee: 0 0.5 0; ankle: 0 0 0;",
    )
    .unwrap();
    let out = dir.path().join("bad.bvh");
    let assert = skelsim()
        .arg("export")
        .arg(&skel)
        .arg("-o")
        .arg(&out)
        .args(["--message-format", "short"])
        .assert()
        .code(1);
    let stderr = stderr_of(assert.get_output());
    assert!(stderr.contains("bad.skel:2:"), "{stderr}");
    assert!(
        stderr.contains("has errors: nothing was exported"),
        "{stderr}"
    );
    assert!(!out.exists());
}

#[test]
fn usage_mistakes_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let assert = skelsim()
        .args(["export", "human", "-o"])
        .arg(dir.path().join("human.obj"))
        .assert()
        .code(2);
    assert!(stderr_of(assert.get_output()).contains("--to bvh|gltf|glb"));
    skelsim()
        .args(["export", "human", "--to", "fbx", "-o"])
        .arg(dir.path().join("x.fbx"))
        .assert()
        .code(2);
    let assert = skelsim()
        .args(["export", "robot", "-o"])
        .arg(dir.path().join("x.bvh"))
        .assert()
        .code(2);
    assert!(stderr_of(assert.get_output()).contains("a bundled one: human, dragon, hand"));
    let assert = skelsim()
        .args(["export", "human", "--frames", "walk.csv", "-o"])
        .arg(dir.path().join("x.bvh"))
        .assert()
        .code(2);
    assert!(stderr_of(assert.get_output()).contains("--frames takes a skel-frames JSON file"));
}
