//! How every command writes its outputs (docs/files.md): through links to the real file,
//! straight into devices and FIFOs, keeping an existing file's permissions and owner,
//! refusing read-only files, never over an input or another output, and never leaving a
//! temporary file behind, even when interrupted.

mod common;
use common::{kneebend, skelsim, stderr_of, ROOT};
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};

fn kneebend_moves() -> PathBuf {
    Path::new(ROOT).join("skeletons/human-kneebend.moves")
}

/// The hidden temporary files (`.skel-*.tmp`) left in `dir`.
fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.starts_with(".skel-"))
        .collect()
}

/// A command of every kind that writes a file, writing to `out`, with an extension its
/// output may have.
fn writer(kind: &str, frames: &Path, out: &Path) -> assert_cmd::Command {
    let mut cmd = skelsim();
    match kind {
        "run" => cmd.args(["run", "human"]).arg(kneebend_moves()).arg("-o"),
        "walk" => cmd.args(["walk", "human", "--steps", "2", "-o"]),
        "export" => cmd.args(["export", "human", "--to", "bvh", "-o"]),
        "play" => cmd
            .arg("play")
            .arg(frames)
            .args(["--open-browser", "no", "-o"]),
        "render" => cmd.arg("render").arg(frames).arg("-o"),
        "repl" => cmd
            .args(["repl", "human"])
            .write_stdin("bend l_elbow x -45 over 3\n")
            .arg("-o"),
        _ => unreachable!(),
    };
    cmd.arg(out);
    cmd
}

const WRITERS: [(&str, &str); 6] = [
    ("run", "json"),
    ("walk", "json"),
    ("export", "bvh"),
    ("play", "html"),
    ("render", "svg"),
    ("repl", "json"),
];

#[test]
fn a_link_is_followed_and_kept_and_its_target_gets_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    for (kind, ext) in WRITERS {
        // A chain of two links, the second relative to its own folder.
        let sub = dir.path().join(format!("{kind}-real"));
        std::fs::create_dir(&sub).unwrap();
        let real = sub.join(format!("out.{ext}"));
        std::fs::write(&real, "old").unwrap();
        let middle = sub.join(format!("middle.{ext}"));
        std::os::unix::fs::symlink(format!("out.{ext}"), &middle).unwrap();
        let link = dir.path().join(format!("{kind}-link.{ext}"));
        std::os::unix::fs::symlink(&middle, &link).unwrap();
        let output = writer(kind, &frames, &link).output().unwrap();
        assert!(output.status.success(), "{kind}: {}", stderr_of(&output));
        for l in [&link, &middle] {
            let m = std::fs::symlink_metadata(l).unwrap();
            assert!(
                m.file_type().is_symlink(),
                "{kind}: {} is still a link",
                l.display()
            );
        }
        let written = std::fs::read(&real).unwrap();
        assert!(
            written.len() > 100,
            "{kind}: the link's target got the output"
        );
        assert!(temporaries(&sub).is_empty() && temporaries(dir.path()).is_empty());
    }
}

#[test]
fn a_link_to_nothing_makes_its_target() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("frames.json");
    std::os::unix::fs::symlink("made.json", &link).unwrap();
    writer("run", Path::new("-"), &link).assert().success();
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read_to_string(dir.path().join("made.json"))
        .unwrap()
        .contains("skel-frames"));
}

fn mkfifo(path: &Path) {
    let status = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .unwrap();
    assert!(status.success());
}

/// Reads a FIFO on another thread; its contents come back within a minute, or `None`.
fn read_fifo(path: &Path) -> std::sync::mpsc::Receiver<Vec<u8>> {
    let (tx, rx) = std::sync::mpsc::channel();
    let path = path.to_path_buf();
    std::thread::spawn(move || {
        if let Ok(bytes) = std::fs::read(path) {
            let _ = tx.send(bytes);
        }
    });
    rx
}

#[test]
fn a_fifo_is_written_straight_into_and_stays_a_fifo() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    for (kind, ext) in [("run", "json"), ("export", "bvh"), ("render", "svg")] {
        let fifo = dir.path().join(format!("{kind}.{ext}"));
        mkfifo(&fifo);
        // Through a link too: the link is followed to the FIFO.
        let link = dir.path().join(format!("{kind}-link.{ext}"));
        std::os::unix::fs::symlink(&fifo, &link).unwrap();
        let received = read_fifo(&fifo);
        let output = writer(kind, &frames, &link).output().unwrap();
        assert!(output.status.success(), "{kind}: {}", stderr_of(&output));
        let bytes = received
            .recv_timeout(std::time::Duration::from_secs(60))
            .unwrap_or_else(|_| panic!("{kind}: the FIFO's reader got nothing"));
        assert!(bytes.len() > 100, "{kind}: {} bytes", bytes.len());
        let m = std::fs::symlink_metadata(&fifo).unwrap();
        assert!(m.file_type().is_fifo(), "{kind}: still a FIFO");
        assert!(temporaries(dir.path()).is_empty());
    }
}

#[test]
fn dev_null_stays_a_device() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    for (kind, _) in WRITERS {
        let output = writer(kind, &frames, Path::new("/dev/null"))
            .output()
            .unwrap();
        // render refuses a name without a picture's extension; everything else writes.
        if kind != "render" {
            assert!(output.status.success(), "{kind}: {}", stderr_of(&output));
        }
        let m = std::fs::symlink_metadata("/dev/null").unwrap();
        assert!(
            m.file_type().is_char_device(),
            "{kind}: /dev/null is a device"
        );
    }
}

#[test]
fn an_existing_file_keeps_its_permissions_and_owner() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    for (kind, ext) in WRITERS {
        let out = dir.path().join(format!("{kind}.{ext}"));
        std::fs::write(&out, "old").unwrap();
        std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o640)).unwrap();
        // As root (CI), another owner too; as a user, the user's own.
        let owner = match std::os::unix::fs::chown(&out, Some(1234), Some(2345)) {
            Ok(()) => (1234, 2345),
            Err(_) => {
                let m = std::fs::metadata(&out).unwrap();
                (m.uid(), m.gid())
            }
        };
        let output = writer(kind, &frames, &out).output().unwrap();
        assert!(output.status.success(), "{kind}: {}", stderr_of(&output));
        let m = std::fs::metadata(&out).unwrap();
        assert!(m.len() > 100, "{kind}: rewritten");
        assert_eq!(m.permissions().mode() & 0o7777, 0o640, "{kind}: mode kept");
        assert_eq!((m.uid(), m.gid()), owner, "{kind}: owner kept");
    }
}

#[test]
fn a_read_only_output_is_refused_and_left_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    for (kind, ext) in WRITERS {
        let out = dir.path().join(format!("{kind}.{ext}"));
        std::fs::write(&out, "old").unwrap();
        std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o444)).unwrap();
        let output = writer(kind, &frames, &out).output().unwrap();
        let stderr = stderr_of(&output);
        assert!(!output.status.success(), "{kind}: refused");
        if kind != "repl" {
            assert_eq!(output.status.code(), Some(2), "{kind}: {stderr}");
        }
        let text = stderr + &String::from_utf8_lossy(&output.stdout);
        assert!(text.contains("read-only"), "{kind}: {text}");
        assert!(
            text.contains(&format!("{kind}.{ext}")),
            "{kind} names it: {text}"
        );
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
        let mode = std::fs::metadata(&out).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o444);
    }
}

#[test]
fn errors_name_the_output_never_a_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let frames = kneebend(dir.path());
    let folder = dir.path().join("a-folder.json");
    std::fs::create_dir(&folder).unwrap();
    for (kind, ext) in WRITERS {
        let missing = dir.path().join("no-such-folder").join(format!("x.{ext}"));
        for out in [missing, folder.clone()] {
            let output = writer(kind, &frames, &out).output().unwrap();
            let text = stderr_of(&output) + &String::from_utf8_lossy(&output.stdout);
            assert!(!output.status.success(), "{kind}: {text}");
            assert!(
                text.contains(&out.display().to_string()),
                "{kind} names the output: {text}"
            );
            assert!(
                !text.contains(".skel-") && !text.contains("at path"),
                "{kind} shows no temporary path: {text}"
            );
        }
    }
    assert!(temporaries(dir.path()).is_empty());
}

/// A script of the leg fixture (two joints that move) making about `frames` frames.
fn long_script(dir: &Path, frames: usize) -> PathBuf {
    let script = dir.join("long.moves");
    let text = format!(
        "repeat {}\n  bend l_knee x 90 over 50\n  bend l_knee x -90 over 50\nend\n",
        frames / 100
    );
    std::fs::write(&script, text).unwrap();
    script
}

/// SIGTERM or SIGINT (Ctrl-C) in the middle of a long run: the temporary file beside the
/// output is removed, the output is not made, and the program ends by the signal.
#[test]
fn an_interrupted_run_leaves_no_temporary_file() {
    use std::os::unix::process::ExitStatusExt;
    let skel = Path::new(ROOT).join("tests/fixtures/diagnostics/clean-leg.skel");
    for signal in ["TERM", "INT"] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("frames.json");
        // Longer each time the run ends before the signal could be sent.
        let mut frames = 20_000;
        let status = loop {
            let script = long_script(dir.path(), frames);
            let mut child = std::process::Command::new(common::skelsim_path())
                .arg("run")
                .arg(&skel)
                .arg(&script)
                .args(["--max-frames", "1000000", "-o"])
                .arg(&out)
                .stderr(std::process::Stdio::null())
                .spawn()
                .unwrap();
            let seen = loop {
                if !temporaries(dir.path()).is_empty() {
                    break true;
                }
                if child.try_wait().unwrap().is_some() {
                    break false;
                }
                std::thread::sleep(std::time::Duration::from_millis(2));
            };
            if seen {
                let sent = std::process::Command::new("kill")
                    .args([&format!("-{signal}"), &child.id().to_string()])
                    .status()
                    .unwrap();
                assert!(sent.success());
            }
            let status = child.wait().unwrap();
            if status.signal().is_some() {
                break status;
            }
            // The run ended before the signal came: try a longer one.
            let _ = std::fs::remove_file(&out);
            frames *= 4;
            assert!(
                frames <= 1_000_000,
                "the run always ended before the signal"
            );
        };
        let number = if signal == "TERM" { 15 } else { 2 };
        assert_eq!(status.signal(), Some(number), "{signal}: {status:?}");
        assert!(
            temporaries(dir.path()).is_empty(),
            "{signal}: {:?}",
            temporaries(dir.path())
        );
        assert!(!out.exists(), "{signal}: the output is not made");
    }
}

/// Runs a command expecting it to refuse with exit 2 and a message containing `says`.
fn refused(mut cmd: assert_cmd::Command, says: &str) -> String {
    let output = cmd.output().unwrap();
    let stderr = stderr_of(&output);
    assert_eq!(output.status.code(), Some(2), "{cmd:?}: {stderr}");
    assert!(stderr.contains(says), "{cmd:?} says {says:?}: {stderr}");
    stderr
}

#[test]
fn no_command_writes_over_its_input() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let frames = kneebend(d);
    let frames_text = std::fs::read(&frames).unwrap();
    let leg = Path::new(ROOT).join("tests/fixtures/diagnostics/clean-leg");
    let (dog, dog_coords) = (d.join("dog.skel"), d.join("dog.coords"));
    std::fs::copy(leg.with_extension("skel"), &dog).unwrap();
    std::fs::copy(leg.with_extension("coords"), &dog_coords).unwrap();
    let moves = d.join("w.moves");
    std::fs::write(&moves, "bend l_knee x 10 over 2\n").unwrap();
    let (link, hard) = (d.join("link.json"), d.join("hard.json"));
    std::os::unix::fs::symlink(&moves, &link).unwrap();
    std::fs::hard_link(&moves, &hard).unwrap();
    let cmd = |args: &[&Path]| {
        let mut c = skelsim();
        c.args(args);
        c
    };
    let p = Path::new;
    refused(
        cmd(&[p("export"), &dog, p("-o"), &dog, p("--to"), p("bvh")]),
        "is the same file as the figure",
    );
    refused(
        cmd(&[p("export"), &dog, p("-o"), &dog_coords, p("--to"), p("bvh")]),
        "the figure's coordinates",
    );
    refused(cmd(&[p("play"), &frames, p("-o"), &frames]), "the frames");
    for output in [&moves, &link, &hard] {
        refused(
            cmd(&[p("run"), &dog, &moves, p("-o"), output]),
            "is the same file as the script",
        );
    }
    refused(
        cmd(&[p("run"), &dog, &moves, p("-o"), &dog_coords]),
        "coordinates",
    );
    let svg_link = d.join("frames.svg");
    std::os::unix::fs::symlink(&frames, &svg_link).unwrap();
    refused(
        cmd(&[p("render"), &frames, p("-o"), &svg_link]),
        "the input",
    );
    let coords_link = d.join("coords.svg");
    std::os::unix::fs::symlink(&dog_coords, &coords_link).unwrap();
    refused(
        cmd(&[p("render"), &dog, p("-o"), &coords_link]),
        "coordinates",
    );
    let mut repl = cmd(&[p("repl"), &dog, p("-o"), &dog]);
    repl.write_stdin("bend l_knee x 10\n");
    refused(repl, "the figure");
    // At the prompt, `save` and `write` refuse the figure's files too.
    let output = cmd(&[p("repl"), &dog])
        .write_stdin(format!(
            "bend l_knee x 10\nsave {}\nwrite {}\n",
            dog.display(),
            dog_coords.display()
        ))
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&output.stdout);
    assert_eq!(said.matches("is the same file as").count(), 2, "{said}");
    // import: an output in the folder that is a link to the input.
    let bvh = d.join("leg.bvh");
    std::fs::copy(
        Path::new(ROOT).join("tests/fixtures/diagnostics/clean-bvh-leg.bvh"),
        &bvh,
    )
    .unwrap();
    let out = d.join("imported");
    std::fs::create_dir(&out).unwrap();
    std::os::unix::fs::symlink(&bvh, out.join("leg.skel")).unwrap();
    refused(cmd(&[p("import"), &bvh, p("-o"), &out]), "the input");
    // Nothing was touched.
    assert_eq!(std::fs::read(&frames).unwrap(), frames_text);
    assert_eq!(
        std::fs::read_to_string(&moves).unwrap(),
        "bend l_knee x 10 over 2\n"
    );
    assert_eq!(
        std::fs::read(&dog).unwrap(),
        std::fs::read(leg.with_extension("skel")).unwrap()
    );
    assert_eq!(
        std::fs::read(&dog_coords).unwrap(),
        std::fs::read(leg.with_extension("coords")).unwrap()
    );
    assert!(std::fs::symlink_metadata(out.join("leg.skel"))
        .unwrap()
        .file_type()
        .is_symlink());
}

#[test]
fn no_two_outputs_are_one_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let w = d.join("w.json");
    let mut walk = skelsim();
    walk.args(["walk", "human", "--steps", "2", "-o"])
        .arg(&w)
        .arg("--player")
        .arg(d.join(".").join("w.json"));
    refused(walk, "are the same file");
    assert!(!w.exists(), "validated before anything was written");
    let trace = d.join("t.svg");
    let mut walk = skelsim();
    walk.args(["walk", "human", "--steps", "2", "-o"])
        .arg(&trace)
        .arg("--trace")
        .arg(&trace);
    refused(walk, "(--trace)");
    let mut export = skelsim();
    export
        .args(["export", "human", "--to", "gltf", "-o"])
        .arg(d.join("x.bin"));
    refused(export, "the glTF's buffer");
}
