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
