//! How `skelsim check` and `skelfmt` search folders (the one walker, docs/files.md): as
//! ripgrep does, with `.gitignore` honoured, hidden files and `target/` and `node_modules/`
//! skipped, links followed, loops reported and not walked, each file once; and how `skelfmt`
//! treats a link: it formats the file the link names and keeps the link.

mod common;
use common::{skelsim, stderr_of};
use std::path::Path;

const CLEAN: &str = "knee: x 0 150;\nbegin body\n  (hip knee)\nend\n";
const MESSY: &str = "knee:x 0 150;begin body (hip knee) end\n";

fn skelfmt() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("skelfmt").unwrap()
}

fn write(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

fn stdout_of(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// `check`'s summary line, "checked N skeletons: …" (with the diagnostics, on stderr).
fn checked(output: &std::process::Output) -> String {
    stderr_of(output)
        .lines()
        .find(|l| l.starts_with("checked "))
        .unwrap_or_default()
        .to_string()
}

#[test]
fn a_link_back_up_the_tree_is_reported_and_not_walked() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path().join("figures");
    write(&root.join("a.skel"), MESSY);
    write(&root.join("sub/b.skel"), MESSY);
    std::os::unix::fs::symlink("..", root.join("sub/loop")).unwrap();
    let output = skelsim().arg("check").arg(&root).output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr_of(&output));
    assert!(
        checked(&output).starts_with("checked 2 skeletons"),
        "{}",
        checked(&output)
    );
    let stderr = stderr_of(&output);
    assert!(
        stderr.contains("warning:") && stderr.contains("loop") && stderr.contains("links back"),
        "{stderr}"
    );
    let output = skelfmt().arg("--check").arg(&root).output().unwrap();
    let listed: Vec<String> = stdout_of(&output).lines().map(String::from).collect();
    assert_eq!(listed.len(), 2, "each file once: {listed:?}");
    assert!(stderr_of(&output).contains("would format 2 files"));
}

#[test]
fn gitignore_hidden_target_and_node_modules_are_skipped_unless_named() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path();
    std::fs::create_dir(root.join(".git")).unwrap();
    write(&root.join(".gitignore"), "ignored/\n*.gen.skel\n");
    write(&root.join("figures/.ignore"), "scratch.skel\n");
    for name in [
        "keep.skel",
        "figures/also.skel",
        "figures/scratch.skel",
        "ignored/x.skel",
        "y.gen.skel",
        "target/t.skel",
        "figures/node_modules/n.skel",
        ".hidden/h.skel",
        ".h.skel",
    ] {
        write(&root.join(name), MESSY);
    }
    let output = skelsim().arg("check").arg(root).output().unwrap();
    assert!(
        checked(&output).starts_with("checked 2 skeletons"),
        "{}",
        checked(&output)
    );
    let output = skelfmt().arg("--check").arg(root).output().unwrap();
    let mut listed: Vec<String> = stdout_of(&output)
        .lines()
        .map(|l| {
            Path::new(l)
                .strip_prefix(root)
                .unwrap()
                .display()
                .to_string()
        })
        .collect();
    listed.sort();
    assert_eq!(listed, ["figures/also.skel", "keep.skel"]);
    // Named, they are searched: an ignored file, and a folder called target.
    let output = skelsim()
        .arg("check")
        .arg(root.join("ignored/x.skel"))
        .arg(root.join("target"))
        .output()
        .unwrap();
    assert!(
        checked(&output).starts_with("checked 2 skeletons"),
        "{}",
        checked(&output)
    );
}

#[test]
fn a_linked_folder_is_searched_and_each_file_found_once() {
    let dir = tempfile::tempdir().unwrap();
    let elsewhere = dir.path().join("elsewhere");
    write(&elsewhere.join("far.skel"), CLEAN);
    let root = dir.path().join("project");
    write(&root.join("near.skel"), CLEAN);
    std::os::unix::fs::symlink(&elsewhere, root.join("linked")).unwrap();
    std::os::unix::fs::symlink(&elsewhere, root.join("again")).unwrap();
    let output = skelsim()
        .arg("check")
        .arg(&root)
        .arg(root.join("near.skel"))
        .output()
        .unwrap();
    assert!(
        checked(&output).starts_with("checked 2 skeletons"),
        "{}",
        checked(&output)
    );
}

#[test]
fn skelfmt_formats_the_file_a_link_names_and_keeps_the_link() {
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("real/fig.skel");
    write(&real, MESSY);
    let link = dir.path().join("link.skel");
    std::os::unix::fs::symlink("real/fig.skel", &link).unwrap();
    let output = skelfmt().arg(&link).arg(&real).output().unwrap();
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert!(
        stderr_of(&output).contains("formatted 1 file,"),
        "once, by either name: {}",
        stderr_of(&output)
    );
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(std::fs::read_to_string(&real).unwrap(), CLEAN);
    let names: Vec<_> = std::fs::read_dir(dir.path().join("real"))
        .unwrap()
        .collect();
    assert_eq!(names.len(), 1, "no temporary file left");
}
