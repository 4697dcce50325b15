//! What the end-to-end tests of `skelsim` share: the binary, its stderr, and a frames file to
//! feed the commands that read one. Each test file uses a part of it.
#![allow(dead_code)]

use assert_cmd::Command;
use std::path::{Path, PathBuf};

pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The `skelsim` binary this package builds.
pub fn skelsim() -> Command {
    Command::cargo_bin("skelsim").expect("the skelsim binary")
}

pub fn stderr_of(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The bundled human's kneebend, run into a frames file in `dir`.
pub fn kneebend(dir: &Path) -> PathBuf {
    let out = dir.join("kneebend.json");
    skelsim()
        .args(["run", "human"])
        .arg(Path::new(ROOT).join("skeletons/human-kneebend.moves"))
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    out
}

/// The `skelsim` binary's path.
pub fn skelsim_path() -> PathBuf {
    assert_cmd::cargo::cargo_bin("skelsim")
}

/// What a command printed on a terminal, and how it ended.
pub struct TerminalRun {
    /// Exit status, `None` if it was killed for taking longer than the deadline.
    pub code: Option<i32>,
    /// Everything the program wrote to the terminal (its stdout and stderr).
    pub transcript: String,
}

/// Runs `program args` with stdout and stderr on a pseudo-terminal, as a user at a terminal
/// runs it (util-linux's `script`, part of every Debian), killing it after `deadline`.
pub fn on_a_terminal(
    program: &Path,
    args: &[&std::ffi::OsStr],
    deadline: std::time::Duration,
) -> TerminalRun {
    use std::os::unix::process::CommandExt;
    let quote = |s: &std::ffi::OsStr| format!("'{}'", s.to_string_lossy().replace('\'', r"'\''"));
    let mut line = quote(program.as_os_str());
    for arg in args {
        line.push(' ');
        line.push_str(&quote(arg));
    }
    let transcript = tempfile::NamedTempFile::new().unwrap();
    let mut child = std::process::Command::new("script")
        .args(["-qec", &line, "/dev/null"])
        .stdin(std::process::Stdio::null())
        .stdout(transcript.reopen().unwrap())
        .stderr(std::process::Stdio::null())
        .process_group(0)
        .spawn()
        .expect("util-linux's `script` (Debian's bsdutils)");
    let start = std::time::Instant::now();
    let code = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break Some(status.code().unwrap_or(-1));
        }
        if start.elapsed() > deadline {
            // The whole group: `script` and the program under it.
            let _ = std::process::Command::new("kill")
                .args(["-KILL", "--", &format!("-{}", child.id())])
                .status();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    let transcript =
        String::from_utf8_lossy(&std::fs::read(transcript.path()).unwrap()).into_owned();
    TerminalRun { code, transcript }
}
