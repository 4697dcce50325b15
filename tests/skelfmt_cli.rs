//! End-to-end tests of the `skelfmt` binary: formatting in place (only files that change are
//! rewritten), `--check` and `--diff`, standard input, `skelfmt.toml` and the flags that
//! override it, and the files it must leave alone (read-only, syntax errors) while still
//! formatting the others.

use assert_cmd::Command;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

/// Not formatted: spacing, `+180`, unaligned columns, a limb spread over lines.
const MESSY: &str = "\
l_hip:x -90 +180;
l_knee : x 0 150; /* a hinge */
begin body
      (l_hip
   l_knee l_ankle)
end
";

/// `MESSY` formatted with the default options.
const MESSY_FORMATTED: &str = "\
l_hip:  x -90 180;
l_knee: x   0 150; /* a hinge */
begin body
  (l_hip l_knee l_ankle)
end
";

const CLEAN: &str = "\
knee: x 0 150;
begin body
  begin pelvis (hip knee) end
  spine
end
";

const COORDS: &str = "body: 0 1 0;\nl_hip:0.1 .9   0;\nl_knee: 0.1 0.5 -0.01;\n";
const COORDS_FORMATTED: &str =
    "body:     0   1     0;\nl_hip:  0.1 0.9     0;\nl_knee: 0.1 0.5 -0.01;\n";

/// `(b c` is never closed.
const BROKEN: &str = "begin   body\n  (a\n  (b c\nend\n";

/// A wide compound, to see the width option at work.
const WIDE: &str = "begin body\n  begin pelvis l_hip l_knee r_hip r_knee end\nend\n";

fn skelfmt() -> Command {
    Command::cargo_bin("skelfmt").unwrap()
}

fn write(path: &Path, text: &str) {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).unwrap();
    }
    std::fs::write(path, text).unwrap();
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

fn stdout(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A folder with a messy skeleton, a clean one and a messy coordinate file.
fn project() -> (tempfile::TempDir, PathBuf, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let messy = dir.path().join("messy.skel");
    let clean = dir.path().join("clean.skel");
    let coords = dir.path().join("messy.coords");
    write(&messy, MESSY);
    write(&clean, CLEAN);
    write(&coords, COORDS);
    (dir, messy, clean, coords)
}

/// A file's identity and modification time, to see whether it was rewritten.
fn stamp(path: &Path) -> (SystemTime, u64) {
    let meta = std::fs::metadata(path).unwrap();
    #[cfg(unix)]
    let ino = std::os::unix::fs::MetadataExt::ino(&meta);
    #[cfg(not(unix))]
    let ino = 0;
    (meta.modified().unwrap(), ino)
}

/// Sets a file's modification time an hour back, so a rewrite cannot go unnoticed.
fn age(path: &Path) {
    let file = std::fs::File::options().write(true).open(path).unwrap();
    file.set_modified(SystemTime::now() - Duration::from_secs(3600))
        .unwrap();
}

#[test]
fn formats_in_place_and_rewrites_only_files_that_change() {
    let (dir, messy, clean, coords) = project();
    age(&clean);
    let before = stamp(&clean);
    let output = skelfmt().args([&messy, &clean, &coords]).output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(read(&messy), MESSY_FORMATTED);
    assert_eq!(read(&coords), COORDS_FORMATTED);
    assert_eq!(read(&clean), CLEAN);
    assert_eq!(
        stamp(&clean),
        before,
        "an already formatted file was rewritten"
    );
    assert!(stdout(&output).is_empty());
    assert!(
        stderr(&output).contains("formatted 2 files, 1 unchanged"),
        "{}",
        stderr(&output)
    );
    // No temporary file is left behind.
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 3, "{names:?}");
    // A second run changes nothing at all.
    age(&messy);
    let before = stamp(&messy);
    let output = skelfmt().arg(dir.path()).output().unwrap();
    assert_eq!(output.status.code(), Some(0));
    assert_eq!(stamp(&messy), before);
    assert!(stderr(&output).contains("formatted 0 files, 3 unchanged"));
}

#[cfg(unix)]
#[test]
fn a_rewritten_file_keeps_its_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let (_dir, messy, _, _) = project();
    std::fs::set_permissions(&messy, std::fs::Permissions::from_mode(0o640)).unwrap();
    skelfmt().arg(&messy).assert().code(0);
    assert_eq!(read(&messy), MESSY_FORMATTED);
    let mode = std::fs::metadata(&messy).unwrap().permissions().mode();
    assert_eq!(mode & 0o777, 0o640);
}

#[test]
fn check_exits_0_when_clean_and_1_listing_the_files_that_would_change() {
    let (dir, messy, clean, coords) = project();
    let output = skelfmt().arg("--check").arg(&clean).output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert!(stdout(&output).is_empty());

    let output = skelfmt().arg("--check").arg(dir.path()).output().unwrap();
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let listed: Vec<String> = stdout(&output).lines().map(str::to_string).collect();
    assert_eq!(
        listed,
        [coords.display().to_string(), messy.display().to_string()]
    );
    assert!(stderr(&output).contains("would format 2 files, 1 unchanged"));
    // Nothing written.
    assert_eq!(read(&messy), MESSY);
    assert_eq!(read(&coords), COORDS);
}

#[test]
fn diff_prints_a_unified_diff_exits_1_and_writes_nothing() {
    let (_dir, messy, clean, _) = project();
    let output = skelfmt().arg("--diff").arg(&messy).output().unwrap();
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let diff = stdout(&output);
    let name = messy.display().to_string();
    assert!(
        diff.starts_with(&format!("--- {name}\n+++ {name}\n")),
        "{diff}"
    );
    assert!(diff.contains("\n@@ -1,"), "{diff}");
    assert!(diff.contains("\n-l_hip:x -90 +180;\n"), "{diff}");
    assert!(diff.contains("\n+l_hip:  x -90 180;\n"), "{diff}");
    assert!(diff.contains("\n+  (l_hip l_knee l_ankle)\n"), "{diff}");
    // The unchanged line is context.
    assert!(diff.contains("\n begin body\n"), "{diff}");
    assert_eq!(read(&messy), MESSY);

    let output = skelfmt().arg("--diff").arg(&clean).output().unwrap();
    assert_eq!(output.status.code(), Some(0));
    assert!(stdout(&output).is_empty());
}

#[test]
fn standard_input_is_a_skeleton_unless_the_stdin_filepath_says_otherwise() {
    let output = skelfmt().arg("-").write_stdin(MESSY).output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(stdout(&output), MESSY_FORMATTED);

    let output = skelfmt()
        .args(["--stdin-filepath", "x.coords", "-"])
        .write_stdin(COORDS)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(stdout(&output), COORDS_FORMATTED);

    // Read as a skeleton, the same text is three odd declarations, not aligned coordinates.
    let output = skelfmt().arg("-").write_stdin(COORDS).output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_ne!(stdout(&output), COORDS_FORMATTED);
}

#[test]
fn standard_input_with_check_and_diff() {
    let output = skelfmt()
        .args(["--check", "-"])
        .write_stdin(MESSY)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    let output = skelfmt()
        .args(["--check", "-"])
        .write_stdin(CLEAN)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0));
    assert!(stdout(&output).is_empty());
    let output = skelfmt()
        .args(["--diff", "--stdin-filepath", "a/leg.skel", "-"])
        .write_stdin(MESSY)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    assert!(stdout(&output).starts_with("--- a/leg.skel\n+++ a/leg.skel\n"));
}

#[test]
fn standard_input_with_syntax_errors_is_echoed_unchanged() {
    let output = skelfmt().arg("-").write_stdin(BROKEN).output().unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(stdout(&output), BROKEN);
    assert!(
        stderr(&output).contains("unclosed limb"),
        "{}",
        stderr(&output)
    );
}

#[test]
fn skelfmt_toml_is_found_by_walking_up_from_the_file() {
    let dir = tempfile::tempdir().unwrap();
    write(
        &dir.path().join("skelfmt.toml"),
        "width = 30\nindent = 4\nalign = false\n",
    );
    let deep = dir.path().join("figures/legs/leg.skel");
    write(&deep, WIDE);
    let decls = dir.path().join("figures/decls.skel");
    write(&decls, MESSY);
    let output = skelfmt().arg(dir.path()).output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(
        read(&deep),
        "begin body\n    begin pelvis\n        l_hip\n        l_knee\n        r_hip\n        r_knee\n    end\nend\n"
    );
    assert!(read(&decls).starts_with("l_hip: x -90 180;\nl_knee: x 0 150;"));

    // The nearest configuration wins.
    write(
        &dir.path().join("figures/legs/skelfmt.toml"),
        "indent = 1\n",
    );
    write(&deep, WIDE);
    skelfmt().arg(&deep).assert().code(0);
    assert_eq!(
        read(&deep),
        "begin body\n begin pelvis l_hip l_knee r_hip r_knee end\nend\n"
    );

    // Standard input uses the configuration of its --stdin-filepath.
    let output = skelfmt()
        .arg("--stdin-filepath")
        .arg(dir.path().join("figures/x.skel"))
        .arg("-")
        .write_stdin(WIDE)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert!(stdout(&output).starts_with("begin body\n    begin pelvis\n        l_hip\n"));
}

#[test]
fn flags_override_the_configuration_file() {
    let dir = tempfile::tempdir().unwrap();
    write(
        &dir.path().join("skelfmt.toml"),
        "width = 30\nindent = 4\nalign = false\n",
    );
    let file = dir.path().join("leg.skel");
    write(&file, WIDE);
    skelfmt()
        .args(["--indent", "3", "--width", "100"])
        .arg(&file)
        .assert()
        .code(0);
    assert_eq!(
        read(&file),
        "begin body\n   begin pelvis l_hip l_knee r_hip r_knee end\nend\n"
    );
    // --no-align, and --config naming another file.
    let other = dir.path().join("other.toml");
    write(&other, "indent = 2\n");
    let decls = dir.path().join("decls.skel");
    write(&decls, MESSY);
    skelfmt()
        .arg("--config")
        .arg(&other)
        .arg(&decls)
        .assert()
        .code(0);
    assert_eq!(read(&decls), MESSY_FORMATTED);
    write(&decls, MESSY);
    skelfmt()
        .arg("--config")
        .arg(&other)
        .arg("--no-align")
        .arg(&decls)
        .assert()
        .code(0);
    assert!(read(&decls).starts_with("l_hip: x -90 180;\nl_knee: x 0 150;"));
}

#[test]
fn an_invalid_configuration_is_an_error_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    write(&dir.path().join("skelfmt.toml"), "widht = 100\n");
    let file = dir.path().join("messy.skel");
    write(&file, MESSY);
    let output = skelfmt().arg(&file).output().unwrap();
    assert_eq!(output.status.code(), Some(2));
    let err = stderr(&output);
    assert!(err.contains("skelfmt.toml"), "{err}");
    assert!(err.contains("widht"), "{err}");
    assert_eq!(read(&file), MESSY);

    // A value out of range is refused too.
    write(&dir.path().join("skelfmt.toml"), "width = 5\n");
    let output = skelfmt().arg(&file).output().unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("width"), "{}", stderr(&output));
    assert_eq!(read(&file), MESSY);
}

#[test]
fn a_read_only_file_is_left_unchanged_and_the_others_are_formatted() {
    let (dir, messy, _clean, coords) = project();
    let mut permissions = std::fs::metadata(&messy).unwrap().permissions();
    permissions.set_readonly(true);
    std::fs::set_permissions(&messy, permissions).unwrap();
    let output = skelfmt().arg(dir.path()).output().unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(read(&messy), MESSY);
    assert_eq!(read(&coords), COORDS_FORMATTED);
    let err = stderr(&output);
    assert!(err.contains(&messy.display().to_string()), "{err}");
    assert!(err.contains("read-only"), "{err}");
    assert!(std::fs::metadata(&messy).unwrap().permissions().readonly());
}

#[test]
fn a_file_with_syntax_errors_is_left_byte_for_byte_and_the_others_are_formatted() {
    let (dir, messy, clean, coords) = project();
    let broken = dir.path().join("broken.skel");
    // CRLF and odd spacing: any rewrite would show.
    let bytes = BROKEN.replace('\n', "\r\n");
    write(&broken, &bytes);
    age(&broken);
    let before = stamp(&broken);
    let output = skelfmt().arg(dir.path()).output().unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(std::fs::read(&broken).unwrap(), bytes.as_bytes());
    assert_eq!(stamp(&broken), before);
    let err = stderr(&output);
    assert!(err.contains("unclosed limb"), "{err}");
    assert!(err.contains("broken.skel:2:3"), "{err}");
    assert!(err.contains("has syntax errors: not formatted"), "{err}");
    assert!(
        err.contains("formatted 2 files, 1 unchanged, 1 with errors"),
        "{err}"
    );
    assert_eq!(read(&messy), MESSY_FORMATTED);
    assert_eq!(read(&coords), COORDS_FORMATTED);
    assert_eq!(read(&clean), CLEAN);
}

#[test]
fn diagnostics_of_a_file_with_syntax_errors_in_the_short_format() {
    let dir = tempfile::tempdir().unwrap();
    let broken = dir.path().join("broken.skel");
    write(&broken, BROKEN);
    let output = skelfmt()
        .args(["--message-format", "short", "--check"])
        .arg(&broken)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    let err = stderr(&output);
    // `path:line:col: error[Exxxx]: ...`, pointing into the file.
    let first = err.lines().next().unwrap_or_default();
    assert!(
        first.starts_with(&format!("{}:", broken.display())),
        "{err}"
    );
    assert!(first.contains("error[E00"), "{err}");
}

#[test]
fn a_folder_is_searched_recursively_for_skeleton_and_coordinate_files() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.skel");
    let b = dir.path().join("sub/deeper/b.skel");
    let c = dir.path().join("sub/c.coords");
    let notes = dir.path().join("sub/notes.txt");
    write(&a, MESSY);
    write(&b, MESSY);
    write(&c, COORDS);
    write(&notes, MESSY);
    let output = skelfmt().arg(dir.path()).output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(read(&a), MESSY_FORMATTED);
    assert_eq!(read(&b), MESSY_FORMATTED);
    assert_eq!(read(&c), COORDS_FORMATTED);
    assert_eq!(
        read(&notes),
        MESSY,
        "only .skel and .coords files are formatted"
    );
    assert!(stderr(&output).contains("formatted 3 files, 0 unchanged"));
}

#[test]
fn a_missing_path_is_an_error_and_the_others_are_still_formatted() {
    let (dir, messy, _, _) = project();
    let output = skelfmt()
        .arg(dir.path().join("nowhere.skel"))
        .arg(&messy)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("does not exist"));
    assert_eq!(read(&messy), MESSY_FORMATTED);
}

#[test]
fn the_bundled_figures_format_stably() {
    // Formatting a copy of the bundled figures, then checking them, finds nothing to change.
    let dir = tempfile::tempdir().unwrap();
    let skeletons = Path::new(env!("CARGO_MANIFEST_DIR")).join("skeletons");
    for entry in std::fs::read_dir(&skeletons).unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(&path, dir.path().join(path.file_name().unwrap())).unwrap();
    }
    skelfmt().arg(dir.path()).assert().code(0);
    let output = skelfmt().arg("--check").arg(dir.path()).output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stdout(&output));
}

/// A file keeps its own line endings (issue 14 item 5): a CRLF file comes out CRLF on every
/// line, its comments' inner lines included, and is canonical as it stands afterwards; a
/// file with mixed endings gets its first line's everywhere. Standard input too.
#[test]
fn files_keep_their_own_line_endings() {
    let dir = tempfile::tempdir().unwrap();
    let crlf = dir.path().join("crlf.skel");
    let with_comment = MESSY.replace("/* a hinge */", "/* a hinge,\n   one axis */");
    write(&crlf, &with_comment.replace('\n', "\r\n"));
    let mixed = dir.path().join("mixed.skel");
    write(&mixed, &format!("/* CRLF first */\r\n{with_comment}"));
    let formatted = MESSY_FORMATTED.replace("/* a hinge */", "/* a hinge,\n   one axis */");
    let status = skelfmt().arg(dir.path()).output().unwrap().status;
    assert_eq!(status.code(), Some(0));
    assert_eq!(read(&crlf), formatted.replace('\n', "\r\n"));
    let expected = format!("/* CRLF first */\n{formatted}").replace('\n', "\r\n");
    assert_eq!(read(&mixed), expected);
    let check = skelfmt().arg("--check").arg(dir.path()).output().unwrap();
    assert_eq!(check.status.code(), Some(0), "{}", stderr(&check));
    let piped = skelfmt()
        .arg("-")
        .write_stdin(MESSY.replace('\n', "\r\n"))
        .output()
        .unwrap();
    assert_eq!(stdout(&piped), MESSY_FORMATTED.replace('\n', "\r\n"));
}
