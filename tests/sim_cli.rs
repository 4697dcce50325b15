//! End-to-end tests of `skelsim run` and `skelsim repl`: exit codes, frames written (and
//! not written), formats, standard input, the prompt's commands.

mod common;
use common::skelsim;
use skel_frames::read_frames;
use std::path::Path;

const SKELETONS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/skeletons");

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn run_writes_the_frames_of_a_clean_script() {
    let dir = tempfile::tempdir().unwrap();
    let script = write(
        dir.path(),
        "wave.moves",
        "bend r_shoulder z -90 over 10\nrepeat 2\n  bend r_elbow x -60 over 5\n  bend r_elbow x 60 over 5\nend\n",
    );
    let out = dir.path().join("wave.json");
    let assert = skelsim()
        .args(["run", "human"])
        .arg(&script)
        .arg("-o")
        .arg(&out)
        .args(["--fps", "24"])
        .assert()
        .success();
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert!(stderr.contains("wrote 31 frames"), "{stderr}");
    let frames = read_frames(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(frames.fps, 24.0);
    assert_eq!(frames.frames.len(), 31);
    let elbow = frames
        .joints
        .iter()
        .position(|j| j.name == "r_elbow")
        .unwrap();
    assert_eq!(frames.joints[elbow].axes, ["x", "y"]);
    // Half way through the first wave the elbow is at -60, at the end back at 0.
    assert!((frames.frames[15].angles[elbow][0] + 60.0).abs() < 1e-9);
    assert!(frames.frames[30].angles[elbow][0].abs() < 1e-9);
    // The shoulder abducted: the right wrist is out to the side at shoulder height.
    let wrist = frames
        .joints
        .iter()
        .position(|j| j.name == "r_wrist")
        .unwrap();
    let [x, y, _] = frames.frames[10].positions[wrist];
    assert!(x < -0.6 && (y - 1.44).abs() < 0.05, "{x} {y}");
}

#[test]
fn run_on_a_skeleton_file_pairs_its_coordinates_and_writes_csv() {
    let dir = tempfile::tempdir().unwrap();
    let script = write(dir.path(), "k.moves", "kneebend depth 20 over 2\n");
    let out = dir.path().join("k.csv");
    skelsim()
        .arg("run")
        .arg(Path::new(SKELETONS).join("human.skel"))
        .arg(&script)
        .arg("-o")
        .arg(&out)
        .args(["--format", "csv"])
        .assert()
        .success();
    let csv = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "frame,joint,x,y,z,qx,qy,qz,qw,angle1,angle2,angle3"
    );
    // 3 frames of 60 joints, and the header.
    let joints = lines.iter().filter(|l| l.starts_with("0,")).count();
    assert_eq!(lines.len(), 1 + 3 * joints);
    let knee = lines
        .iter()
        .rev()
        .find(|l| l.starts_with("2,l_knee,"))
        .unwrap();
    let angle: f64 = knee.split(',').nth(9).unwrap().parse().unwrap();
    assert!((angle - 20.0).abs() < 1e-9, "{knee}");
    assert!(knee.ends_with(",,"), "a hinge has one angle: {knee}");
}

#[test]
fn a_script_with_errors_runs_nothing_and_leaves_the_output_alone() {
    let dir = tempfile::tempdir().unwrap();
    let script = write(
        dir.path(),
        "bad.moves",
        "bend l_elbwo x -30\nbend l_knee y 10\npivot l_knee about l_elbow x 3\n",
    );
    let out = write(dir.path(), "frames.json", "precious");
    let assert = skelsim()
        .args(["run", "human"])
        .arg(&script)
        .arg("-o")
        .arg(&out)
        .args(["--message-format", "short"])
        .assert()
        .code(1);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    for code in ["E0402", "E0403", "E0404"] {
        assert!(stderr.contains(code), "{code} missing from:\n{stderr}");
    }
    assert!(stderr.contains("bad.moves:1:6: error[E0402]"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious");
}

#[test]
fn a_refused_request_is_an_error_and_strict_makes_shortening_one() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f.json");
    let refused = write(dir.path(), "r.moves", "pivot l_knee about l_ankle x 5\n");
    skelsim()
        .args(["run", "human"])
        .arg(&refused)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(1)
        .stderr(predicates::str::contains("E0503"));
    assert!(!out.exists());
    let shortened = write(dir.path(), "s.moves", "bend l_knee x 170\n");
    skelsim()
        .args(["run", "human"])
        .arg(&shortened)
        .arg("-o")
        .arg(&out)
        .assert()
        .success()
        .stderr(predicates::str::contains("W0501"));
    assert!(out.exists());
    std::fs::remove_file(&out).unwrap();
    skelsim()
        .args(["run", "human"])
        .arg(&shortened)
        .arg("-o")
        .arg(&out)
        .arg("--strict")
        .assert()
        .code(1);
    assert!(!out.exists(), "a run with errors writes nothing");
}

#[test]
fn scripts_from_stdin_and_frames_to_stdout() {
    let assert = skelsim()
        .args(["run", "human", "-", "-o", "-"])
        .write_stdin("bend l_elbow x -10\n")
        .assert()
        .success();
    let frames =
        read_frames(&String::from_utf8(assert.get_output().stdout.clone()).unwrap()).unwrap();
    assert_eq!(frames.frames.len(), 2);
}

#[test]
fn usage_problems_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let script = write(dir.path(), "a.moves", "frame\n");
    skelsim()
        .args(["run", "nonesuch"])
        .arg(&script)
        .args(["-o", "x.json"])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("human, dragon, hand"));
    // A skeleton without coordinates cannot move.
    let skel = write(
        dir.path(),
        "leg.skel",
        "knee: x 0 90;\nbegin body (hip knee ankle) end\n",
    );
    skelsim()
        .arg("run")
        .arg(&skel)
        .arg(&script)
        .args(["-o", "x.json"])
        .assert()
        .code(2)
        .stderr(predicates::str::contains("has no coordinates"));
    skelsim()
        .args(["run", "human"])
        .arg(dir.path().join("missing.moves"))
        .args(["-o", "x.json"])
        .assert()
        .code(2);
    for fps in ["--fps=0", "--fps=-3", "--fps=nan", "--fps=inf"] {
        skelsim()
            .args(["run", "human"])
            .arg(&script)
            .args(["-o", "x.json", fps])
            .assert()
            .code(2)
            .stderr(predicates::str::contains("frames per second"));
    }
}

#[test]
fn the_prompt_from_a_file_runs_like_a_script() {
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("saved.moves");
    let frames = dir.path().join("frames.json");
    let input = format!(
        "bend l_elbow x -90 over 3\nshow l_elbow\nrepeat 2\n  bend l_knee x 10\n  bend l_knee x -10\nend\nframes\nundo\nsave {}\nwrite {}\n",
        saved.display(),
        frames.display()
    );
    let assert = skelsim()
        .args(["repl", "human"])
        .write_stdin(input)
        .assert()
        .success();
    let stdout = String::from_utf8(assert.get_output().stdout.clone()).unwrap();
    assert!(
        stdout.contains("frames 1–3: bend l_elbow x -90 over 3"),
        "{stdout}"
    );
    assert!(
        stdout.contains("angle x: -90.0000°  (limits -150 to 0)"),
        "{stdout}"
    );
    assert!(stdout.contains("frames 4–7: repeat 2"), "{stdout}");
    assert!(stdout.contains("undid: repeat 2"), "{stdout}");
    assert_eq!(
        std::fs::read_to_string(&saved).unwrap(),
        "/* saved by skelsim repl */\nbend l_elbow x -90 over 3\n"
    );
    let written = read_frames(&std::fs::read_to_string(&frames).unwrap()).unwrap();
    assert_eq!(written.frames.len(), 4, "the undone frames are gone");
    // The saved script replays to the same frames.
    let replay = dir.path().join("replay.json");
    skelsim()
        .args(["run", "human"])
        .arg(&saved)
        .arg("-o")
        .arg(&replay)
        .assert()
        .success();
    let replayed = read_frames(&std::fs::read_to_string(&replay).unwrap()).unwrap();
    assert_eq!(replayed.frames, written.frames);
}

#[test]
fn the_prompt_checks_its_whole_input_first() {
    let assert = skelsim()
        .args(["repl", "human", "--color", "never"])
        .write_stdin("bend l_elbow x -90\nshow l_elbwo\nbend l_knee y 3\n")
        .assert()
        .code(1);
    let out = assert.get_output();
    let stderr = String::from_utf8(out.stderr.clone()).unwrap();
    assert!(stderr.contains("did you mean `l_elbow`?"), "{stderr}");
    assert!(stderr.contains("E0403"), "{stderr}");
    assert!(stderr.contains("nothing was run"), "{stderr}");
    assert!(
        out.stdout.is_empty(),
        "nothing ran: {:?}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn check_only_runs_without_writing() {
    let dir = tempfile::tempdir().unwrap();
    let good = write(dir.path(), "g.moves", "kneebend depth 20 over 5\n");
    skelsim()
        .args(["run", "human", "--check"])
        .arg(&good)
        .assert()
        .success()
        .stderr(predicates::str::contains("checks and runs clean"));
    // What only running finds is found too.
    let refused = write(
        dir.path(),
        "r.moves",
        "pivot body about l_ankle r_toe x 5\n",
    );
    skelsim()
        .args(["run", "human", "--check"])
        .arg(&refused)
        .assert()
        .code(1)
        .stderr(predicates::str::contains("E0502"));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
}

/// The example scripts in skeletons/ (`FIGURE-what.moves`) check and run clean.
#[test]
fn the_bundled_scripts_run_clean() {
    let mut scripts = 0;
    for entry in std::fs::read_dir(SKELETONS).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "moves") {
            let name = path.file_stem().unwrap().to_str().unwrap();
            let figure = name.split('-').next().unwrap();
            skelsim()
                .args(["run", figure, "--check", "--deny-warnings"])
                .arg(&path)
                .assert()
                .success();
            scripts += 1;
        }
    }
    assert!(scripts >= 2, "only {scripts} scripts in skeletons/");
}

#[test]
fn walk_turns_and_walks_to_a_target_strictly() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &["--turn", "-5"][..],
        &["--to", "-1.2", "3.5"][..],
        &["--turn", "5", "--frames", "88"][..],
    ] {
        let out = dir.path().join("walk.json");
        skelsim()
            .args(["walk", "human", "--strict", "-o"])
            .arg(&out)
            .args(args)
            .assert()
            .success();
        let frames = read_frames(&std::fs::read_to_string(&out).unwrap()).unwrap();
        let last = frames.frames.last().unwrap();
        let pelvis = frames
            .joints
            .iter()
            .position(|j| j.name == "pelvis")
            .unwrap();
        let x = last.positions[pelvis][0];
        // Right (-x) for a negative turn or target, left for a positive one.
        let right = args[1].starts_with('-');
        assert!(
            if right { x < -1.0 } else { x > 1.0 },
            "{args:?}: pelvis ends at x {x}"
        );
    }
}

#[test]
fn walk_the_dragon_strictly_and_refuse_a_sharp_turn() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("dragon.json");
    skelsim()
        .args(["walk", "dragon", "--strict", "--steps", "4", "-o"])
        .arg(&out)
        .assert()
        .success();
    assert!(out.exists());
    let assert = skelsim()
        .args(["walk", "human", "--turn", "25", "-o"])
        .arg(dir.path().join("sharp.json"))
        .assert()
        .code(1);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert!(
        stderr.contains("`turn` of `walk` is a number from -10 to 10"),
        "{stderr}"
    );
}

#[test]
fn a_repeat_of_blocks_that_make_no_frames_does_not_hang() {
    // A million times round a million times round nothing: no frame is made, so no frame
    // budget ever saw the loop; the run and the editor's run as you type spun for ever.
    let dir = tempfile::tempdir().unwrap();
    let script = write(
        dir.path(),
        "empty.moves",
        "repeat 1000000\n  repeat 1000000\n  end\nend\nbend r_elbow x -30 over 2\n",
    );
    let out = dir.path().join("empty.json");
    skelsim()
        .args(["run", "human"])
        .arg(&script)
        .arg("-o")
        .arg(&out)
        .timeout(std::time::Duration::from_secs(60))
        .assert()
        .success();
    let frames = read_frames(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(frames.frames.len(), 3);
}
