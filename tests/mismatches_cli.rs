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
    let stderr = stderr_of(&run);
    assert_eq!(run.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("warning[W0903]: `"), "{stderr}");
    assert!(
        stderr.contains("checked 0 skeletons: 0 errors, 1 warning"),
        "{stderr}"
    );
    let strict = skelsim()
        .arg("check")
        .arg(dir.path())
        .arg("--deny-warnings")
        .output()
        .unwrap();
    assert_eq!(strict.status.code(), Some(1));
}

/// The frames of a skel-frames file, as text per frame (positions exactly as written).
fn positions(path: &Path) -> Vec<String> {
    skel_frames::read_frames(&std::fs::read_to_string(path).unwrap())
        .unwrap()
        .frames
        .iter()
        .map(|f| format!("{:?}", f.positions))
        .collect()
}

#[test]
fn a_refused_request_is_taken_back_and_the_saved_session_replays_to_its_frames() {
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("session.moves");
    let written = dir.path().join("session.json");
    let output = dir.path().join("o.json");
    let input = format!(
        "bend l_elbow x -30 over 3\nbend l_knee x 999\nbend l_elbow x 10 over 2\nsave {}\nwrite {}\n",
        saved.display(),
        written.display()
    );
    let run = skelsim()
        .args(["repl", "human", "--strict", "--color", "never", "-o"])
        .arg(&output)
        .write_stdin(input)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert_eq!(run.status.code(), Some(1), "{stdout}{}", stderr_of(&run));
    assert!(
        stdout.contains("refused, nothing done: bend l_knee x 999"),
        "{stdout}"
    );
    assert!(
        stdout.contains("frames 4–5: bend l_elbow x 10 over 2"),
        "{stdout}"
    );
    assert!(stdout.contains("saved 2 statements"), "{stdout}");
    assert_eq!(
        std::fs::read_to_string(&saved).unwrap(),
        "/* saved by skelsim repl */\nbend l_elbow x -30 over 3\nbend l_elbow x 10 over 2\n"
    );
    // Redirected input with a refusal: `-o` is not written, and the last line says so.
    assert!(!output.exists());
    assert!(
        stderr_of(&run).contains(&format!(
            "a request was refused, so `{}` was not written",
            output.display()
        )),
        "{}",
        stderr_of(&run)
    );
    let replay = dir.path().join("replay.json");
    let rerun = skelsim()
        .args(["run", "human", "--strict"])
        .arg(&saved)
        .arg("-o")
        .arg(&replay)
        .output()
        .unwrap();
    assert_eq!(rerun.status.code(), Some(0), "{}", stderr_of(&rerun));
    assert_eq!(positions(&replay), positions(&written));
    assert_eq!(positions(&written).len(), 6);
}

#[test]
fn nan_and_infinity_as_angles_are_called_so() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("n.moves");
    std::fs::write(
        &script,
        "bend l_knee x nan\nbend l_knee x -Infinity over 2\n",
    )
    .unwrap();
    let run = skelsim()
        .args(["run", "human", "--color", "never", "-o"])
        .arg(dir.path().join("n.json"))
        .arg(&script)
        .output()
        .unwrap();
    let stderr = stderr_of(&run);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("`nan` is not an angle"), "{stderr}");
    assert!(
        stderr.contains("NaN is not a number of degrees"),
        "{stderr}"
    );
    assert!(stderr.contains("`-Infinity` is not an angle"), "{stderr}");
    assert!(!stderr.contains("unexpected end of the line"), "{stderr}");
}

#[test]
fn counts_agree_with_their_nouns() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("still.moves");
    std::fs::write(&script, "/* nothing moves */\n").unwrap();
    let frames = dir.path().join("still.json");
    let run = skelsim()
        .args(["run", "human"])
        .arg(&script)
        .arg("-o")
        .arg(&frames)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(0), "{}", stderr_of(&run));
    assert!(
        stderr_of(&run).contains("wrote 1 frame of"),
        "{}",
        stderr_of(&run)
    );
    let render = skelsim()
        .arg("render")
        .arg(&frames)
        .arg("--each")
        .arg("-o")
        .arg(dir.path().join("each"))
        .output()
        .unwrap();
    assert!(
        stderr_of(&render).contains("wrote 1 png frame to"),
        "{}",
        stderr_of(&render)
    );
    let check = skelsim()
        .args(["check", "skeletons/human.skel"])
        .current_dir(common::ROOT)
        .output()
        .unwrap();
    assert!(
        stderr_of(&check).contains("checked 1 skeleton: 0 errors, 0 warnings"),
        "{}",
        stderr_of(&check)
    );
}

#[test]
fn each_leaves_the_folder_with_this_runs_frames_only() {
    let dir = tempfile::tempdir().unwrap();
    let long = kneebend(dir.path());
    let folder = dir.path().join("frames");
    let each = |input: &Path| {
        skelsim()
            .arg("render")
            .arg(input)
            .args(["--each", "--size", "32x32", "-o"])
            .arg(&folder)
            .output()
            .unwrap()
    };
    let first = each(&long);
    assert_eq!(first.status.code(), Some(0), "{}", stderr_of(&first));
    let before = std::fs::read_dir(&folder).unwrap().count();
    assert!(before > 2, "{before}");
    // Files that are not this naming's are the user's.
    std::fs::write(folder.join("notes.txt"), "mine").unwrap();
    std::fs::write(folder.join("frame-0001.svg"), "<svg/>").unwrap();
    std::fs::write(folder.join("frame-00003.png"), "other width").unwrap();
    let second = each(Path::new("human"));
    assert_eq!(second.status.code(), Some(0), "{}", stderr_of(&second));
    assert!(
        stderr_of(&second).contains(&format!("removed {} png frames left", before)),
        "{}",
        stderr_of(&second)
    );
    let mut left: Vec<String> = std::fs::read_dir(&folder)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    left.sort();
    assert_eq!(left, ["frame-0000.png", "frame-0001.svg", "notes.txt"]);
}

#[test]
fn an_eye_at_the_default_target_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    // Two joints whose box (with the ground at the lowest joint, y 0) is centred on 0,1,0.
    let frames = dir.path().join("box.json");
    std::fs::write(
        &frames,
        r#"{"format":"skel-frames","version":1,"fps":30.0,
 "joints":[{"name":"body","parent":null,"axes":[]},{"name":"tip","parent":0,"axes":[]}],
 "frames":[{"positions":[[-1.0,0.0,-1.0],[1.0,2.0,1.0]],
            "orientations":[[0.0,0.0,0.0,1.0],[0.0,0.0,0.0,1.0]],
            "angles":[[],[]]}]}"#,
    )
    .unwrap();
    let png = dir.path().join("p.png");
    let render = |eye: &str| {
        skelsim()
            .arg("render")
            .arg(&frames)
            .args(["--view", "perspective", "--eye", eye, "-o"])
            .arg(&png)
            .output()
            .unwrap()
    };
    let refused = render("0,1,0");
    assert_eq!(refused.status.code(), Some(2), "{}", stderr_of(&refused));
    assert!(
        stderr_of(&refused).contains("is the point the camera looks at (the sequence's centre"),
        "{}",
        stderr_of(&refused)
    );
    assert!(!png.exists());
    let drawn = render("0,1,5");
    assert_eq!(drawn.status.code(), Some(0), "{}", stderr_of(&drawn));
    assert!(png.exists());
}
