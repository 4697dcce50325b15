//! The smaller mismatches a new user hit (issue 13, item 12), each through the real binary.

mod common;
use common::{kneebend, skelsim, stderr_of, ROOT};
use std::path::Path;

fn frame_count(path: &Path) -> usize {
    skel_frames::read_frames(&std::fs::read_to_string(path).unwrap())
        .unwrap()
        .frames
        .len()
}

#[test]
fn render_takes_coords_for_a_figure_and_refuses_them_for_frames() {
    let dir = tempfile::tempdir().unwrap();
    // A skeleton with its coordinates elsewhere, under another name.
    let skel = dir.path().join("leg.skel");
    std::fs::copy(Path::new(ROOT).join("skeletons/human.skel"), &skel).unwrap();
    let coords = dir.path().join("elsewhere.coords");
    std::fs::copy(Path::new(ROOT).join("skeletons/human.coords"), &coords).unwrap();
    let out = dir.path().join("leg.svg");
    let without = skelsim()
        .arg("render")
        .arg(&skel)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert_ne!(without.status.code(), Some(0));
    assert!(
        stderr_of(&without).contains("--coords"),
        "{}",
        stderr_of(&without)
    );
    let with = skelsim()
        .arg("render")
        .arg(&skel)
        .arg("--coords")
        .arg(&coords)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(with.status.code(), Some(0), "{}", stderr_of(&with));
    assert!(std::fs::read_to_string(&out).unwrap().contains("<svg"));
    // A frames file holds its positions.
    let frames = kneebend(dir.path());
    let refused = skelsim()
        .arg("render")
        .arg(&frames)
        .arg("--coords")
        .arg(&coords)
        .arg("-o")
        .arg(dir.path().join("k.svg"))
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    assert!(
        stderr_of(&refused).contains("--coords is for a figure"),
        "{}",
        stderr_of(&refused)
    );
}

#[test]
fn meaningless_counts_and_cameras_are_refused_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    let f = frames.to_str().unwrap();
    let png = dir.path().join("x.png");
    let png = png.to_str().unwrap();
    for (args, expected) in [
        (
            vec!["render", f, "--trace", "--every", "0", "-o", png],
            "expected a whole number, 1 or more",
        ),
        (
            vec!["render", f, "--sheet", "--columns", "0", "-o", png],
            "expected a whole number, 1 or more",
        ),
        (
            vec![
                "render",
                "human",
                "--view",
                "perspective",
                "--eye",
                "0,1,0",
                "--target",
                "0,1,0",
                "-o",
                png,
            ],
            "--eye and --target are the same point",
        ),
        (
            vec!["walk", "human", "--stride", "0", "-o", png],
            "expected a number above 0",
        ),
        (
            vec!["walk", "human", "--turn", "5", "--to", "1", "3", "-o", png],
            "cannot be used with",
        ),
        (
            vec!["walk", "human", "--frames", "1", "-o", png],
            "--frames",
        ),
    ] {
        let run = skelsim().args(&args).output().unwrap();
        assert_eq!(run.status.code(), Some(2), "{args:?}: {}", stderr_of(&run));
        assert!(
            stderr_of(&run).contains(expected),
            "{args:?}: {}",
            stderr_of(&run)
        );
        assert!(!Path::new(png).exists(), "{args:?}");
    }
}

#[test]
fn walk_frames_88_makes_exactly_88_frames() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("walk88.json");
    let run = skelsim()
        .args(["walk", "human", "--steps", "8", "--frames", "88", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(0), "{}", stderr_of(&run));
    assert_eq!(frame_count(&out), 88);
}

#[test]
fn walk_checks_its_trace_before_it_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("w.json");
    let run = skelsim()
        .args(["walk", "human", "--steps", "2", "-o"])
        .arg(&out)
        .arg("--trace")
        .arg(dir.path().join("w.gif"))
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    assert!(
        stderr_of(&run).contains("must be an .svg or a .png"),
        "{}",
        stderr_of(&run)
    );
    assert!(
        !out.exists(),
        "the frames were written before the trace was refused"
    );
}

#[test]
fn checking_an_empty_folder_warns_and_fails_under_deny_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let run = skelsim().arg("check").arg(dir.path()).output().unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert_eq!(run.status.code(), Some(0), "{stdout}");
    assert!(stdout.contains("warning[W0903]: `"), "{stdout}");
    assert!(
        stdout.contains("checked 0 skeletons: 0 errors, 1 warning"),
        "{stdout}"
    );
    let strict = skelsim()
        .arg("check")
        .arg(dir.path())
        .arg("--deny-warnings")
        .output()
        .unwrap();
    assert_eq!(strict.status.code(), Some(1));
}
