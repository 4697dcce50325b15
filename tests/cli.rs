//! End-to-end tests of `skelsim check`: exit codes, output formats, file pairing, stdin and
//! positions.

use assert_cmd::Command;
use std::path::{Path, PathBuf};

const SKELETONS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/skeletons");

const LEG: &str = "\
l_hip: x -120 30 y -45 45 z -30 45;
l_knee: x 0 150;
l_ankle: x -20 45;

begin body
  (l_hip l_knee l_ankle l_toe)
end
";

const LEG_COORDS: &str = "\
body:    0.000 0.970  0.000;
l_hip:   0.090 0.920  0.000;
l_knee:  0.090 0.500  0.010;
l_ankle: 0.090 0.080 -0.010;
l_toe:   0.105 0.000  0.200;
";

/// Two errors: a missing bound (line 2) and a joint placed twice (line 5).
const WITH_ERRORS: &str = "\
l_hip: x -120 30;
l_knee: x 150;

begin body
  (l_hip l_knee l_knee)
end
";

/// One warning: `l_toe` is declared but never placed.
const WARNING_ONLY: &str = "\
l_knee: x 0 150;
l_toe: x -40 40;

begin body
  (l_hip l_knee l_ankle)
end
";

fn skelsim() -> Command {
    let mut cmd = Command::cargo_bin("skelsim").expect("the skelsim binary");
    cmd.env_remove("NO_COLOR");
    cmd
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("a temporary file");
    path
}

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

fn run(cmd: &mut Command) -> Run {
    let output = cmd.output().expect("skelsim runs");
    Run {
        code: output.status.code().expect("an exit code"),
        stdout: String::from_utf8(output.stdout).expect("UTF-8 output"),
        stderr: String::from_utf8(output.stderr).expect("UTF-8 output"),
    }
}

fn check(args: &[&str]) -> Run {
    run(skelsim().arg("check").args(args))
}

fn check_path(path: &Path, args: &[&str]) -> Run {
    run(skelsim().arg("check").arg(path).args(args))
}

/// One line of `--message-format short`: `file:line:col: severity[code]: message`.
#[derive(Debug, PartialEq, Eq)]
struct ShortLine {
    file: String,
    line: usize,
    column: usize,
    severity: String,
    code: String,
    message: String,
}

fn not_short(line: &str) -> ! {
    panic!("not a short diagnostic line: {line:?}")
}

/// Parses a short line. The file name is whatever comes before `:LINE:COL: severity[`, so
/// that a name containing `:` (a Windows drive) still parses.
fn parse_short(line: &str) -> ShortLine {
    let at = [": error[", ": warning["]
        .iter()
        .filter_map(|s| line.find(s))
        .min()
        .unwrap_or_else(|| not_short(line));
    let (head, rest) = (&line[..at], &line[at + 2..]);
    let mut parts = head.rsplitn(3, ':');
    let column = parts
        .next()
        .and_then(|c| c.parse().ok())
        .unwrap_or_else(|| not_short(line));
    let line_no = parts
        .next()
        .and_then(|l| l.parse().ok())
        .unwrap_or_else(|| not_short(line));
    let file = parts.next().unwrap_or_else(|| not_short(line)).to_string();
    let (severity, rest) = rest.split_once('[').unwrap_or_else(|| not_short(line));
    let (code, message) = rest.split_once("]: ").unwrap_or_else(|| not_short(line));
    assert!(
        matches!(severity, "error" | "warning"),
        "severity {severity:?} in {line:?}"
    );
    assert!(
        code.len() == 5
            && (code.starts_with('E') || code.starts_with('W'))
            && code[1..].bytes().all(|b| b.is_ascii_digit()),
        "code {code:?} in {line:?}"
    );
    assert!(!message.is_empty(), "empty message in {line:?}");
    ShortLine {
        file,
        line: line_no,
        column,
        severity: severity.to_string(),
        code: code.to_string(),
        message: message.to_string(),
    }
}

fn short_lines(text: &str) -> Vec<ShortLine> {
    text.lines().map(parse_short).collect()
}

#[test]
fn no_arguments_checks_the_bundled_figures() {
    let r = check(&[]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert_eq!(
        r.stderr.lines().last(),
        Some("checked 3 skeletons: 0 errors, 0 warnings"),
        "{}",
        r.stderr
    );
}

#[test]
fn the_skeletons_folder_is_clean() {
    let r = check(&[SKELETONS]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stderr
            .contains("checked 3 skeletons: 0 errors, 0 warnings"),
        "{}",
        r.stderr
    );
}

#[test]
fn a_file_with_errors_fails() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "broken.skel", WITH_ERRORS);
    let r = check_path(&path, &["--color", "never"]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    assert!(r.stderr.contains("[E0103] Error"), "{}", r.stderr);
    assert!(r.stderr.contains("[E0204] Error"), "{}", r.stderr);
    assert!(
        r.stderr
            .ends_with("checked 1 skeleton: 2 errors, 0 warnings\n"),
        "{}",
        r.stderr
    );
    // No colour when asked for none.
    assert!(!r.stderr.contains('\x1b'), "{}", r.stderr);
}

#[test]
fn warnings_fail_only_with_deny_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "warned.skel", WARNING_ONLY);
    let r = check_path(&path, &[]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(r.stderr.contains("[W0205] Warning"), "{}", r.stderr);
    assert!(
        r.stderr
            .ends_with("checked 1 skeleton: 0 errors, 1 warning\n"),
        "{}",
        r.stderr
    );

    let r = check_path(&path, &["--deny-warnings"]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    assert!(
        r.stderr
            .ends_with("checked 1 skeleton: 1 error, 0 warnings\n"),
        "{}",
        r.stderr
    );
}

#[test]
fn a_missing_path_is_an_io_error() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nowhere.skel");
    let r = check_path(&missing, &[]);
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
    // A file that cannot be read is a diagnostic like the others, counted in the summary.
    assert!(r.stderr.contains("error[E0901]: `"), "{}", r.stderr);
    assert!(r.stderr.contains("does not exist"), "{}", r.stderr);
    assert!(
        r.stderr.contains("checked 0 skeletons: 1 error,"),
        "{}",
        r.stderr
    );
}

#[test]
fn a_bad_flag_is_a_usage_error() {
    let r = check(&["--no-such-flag"]);
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
    assert!(r.stderr.contains("--no-such-flag"), "{}", r.stderr);

    let r = check(&["--message-format", "xml"]);
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);

    let r = run(&mut skelsim());
    assert_eq!(r.code, 2, "no subcommand: {}{}", r.stdout, r.stderr);
}

#[test]
fn help_and_version_succeed() {
    let r = check(&["--help"]);
    assert_eq!(r.code, 0);
    assert!(r.stdout.contains("--message-format"), "{}", r.stdout);
    let r = run(skelsim().arg("--version"));
    assert_eq!(r.code, 0);
    assert!(r.stdout.starts_with("skelsim "), "{}", r.stdout);
}

#[test]
fn short_format_is_one_parsable_line_per_diagnostic() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "broken.skel", WITH_ERRORS);
    let r = check_path(&path, &["--message-format", "short"]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let lines = short_lines(&r.stderr);
    let name = path.display().to_string();
    assert_eq!(
        lines,
        [
            ShortLine {
                file: name.clone(),
                line: 2,
                column: 9,
                severity: "error".into(),
                code: "E0103".into(),
                message: "axis `x` of `l_knee` has one bound; it needs two".into(),
            },
            ShortLine {
                file: name,
                line: 5,
                column: 17,
                severity: "error".into(),
                code: "E0204".into(),
                message: "joint `l_knee` is placed twice".into(),
            },
        ]
    );
    // No summary line and no colour in the short format.
    assert!(!r.stderr.contains("checked"), "{}", r.stderr);
    assert!(!r.stderr.contains('\x1b'), "{}", r.stderr);
}

#[test]
fn short_format_of_a_warning_and_of_a_clean_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "warned.skel", WARNING_ONLY);
    let r = check_path(&path, &["--message-format", "short"]);
    assert_eq!(r.code, 0);
    let lines = short_lines(&r.stderr);
    assert_eq!(lines.len(), 1);
    assert_eq!(
        (
            lines[0].line,
            lines[0].column,
            lines[0].severity.as_str(),
            lines[0].code.as_str()
        ),
        (2, 1, "warning", "W0205")
    );

    let r = check(&[SKELETONS, "--message-format", "short"]);
    assert_eq!(r.code, 0);
    assert_eq!(r.stderr, "");
}

#[test]
fn json_format() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "broken.skel", WITH_ERRORS);
    let r = check_path(&path, &["--message-format", "json"]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let doc: serde_json::Value = serde_json::from_str(&r.stderr).expect("one JSON document");
    assert_eq!(doc["version"], 1);
    let diagnostics = doc["diagnostics"].as_array().expect("a diagnostics array");
    assert_eq!(diagnostics.len(), 2);
    let first = &diagnostics[0];
    assert_eq!(first["code"], "E0103");
    assert_eq!(first["name"], "missing-bound");
    assert_eq!(first["severity"], "error");
    assert_eq!(first["primary"]["file"], path.display().to_string());
    assert_eq!(first["primary"]["start"]["line"], 2);
    assert_eq!(first["primary"]["start"]["column"], 9);
    assert_eq!(first["primary"]["end"]["line"], 2);
    assert_eq!(first["primary"]["end"]["column"], 14);
    assert!(first["message"].as_str().unwrap().contains("l_knee"));
    assert!(first["help"].is_string());
    let second = &diagnostics[1];
    assert_eq!(second["code"], "E0204");
    assert_eq!(second["name"], "joint-placed-twice");
    assert_eq!(second["primary"]["start"]["line"], 5);
    assert_eq!(second["primary"]["start"]["column"], 17);
    let secondary = second["secondary"].as_array().unwrap();
    assert_eq!(secondary.len(), 1);
    assert_eq!(secondary[0]["start"]["line"], 5);
    assert_eq!(secondary[0]["start"]["column"], 10);
    assert_eq!(secondary[0]["message"], "first placed here");

    // A clean run is still one document.
    let r = check(&["--message-format", "json"]);
    assert_eq!(r.code, 0);
    let doc: serde_json::Value = serde_json::from_str(&r.stderr).unwrap();
    assert_eq!(doc["version"], 1);
    assert_eq!(doc["diagnostics"].as_array().map(Vec::len), Some(0));
}

#[test]
fn json_warning_severity_follows_deny_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "warned.skel", WARNING_ONLY);
    let r = check_path(&path, &["--message-format", "json"]);
    let doc: serde_json::Value = serde_json::from_str(&r.stderr).unwrap();
    assert_eq!(doc["diagnostics"][0]["severity"], "warning");
    assert_eq!(doc["diagnostics"][0]["name"], "declared-not-placed");
    let r = check_path(&path, &["--message-format", "json", "--deny-warnings"]);
    assert_eq!(r.code, 1);
    let doc: serde_json::Value = serde_json::from_str(&r.stderr).unwrap();
    assert_eq!(doc["diagnostics"][0]["severity"], "error");
}

#[test]
fn tree_prints_the_joint_tree() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "leg.skel", LEG);
    let r = check_path(&path, &["--tree"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let expected = format!(
        "{}:\nbody  (rigid)\n  l_hip  x -120 30  y -45 45  z -30 45\n    l_knee  x 0 150\n      l_ankle  x -20 45\n        l_toe  (rigid)\n",
        path.display()
    );
    // The tree is the product, on standard output; the summary is with the diagnostics.
    assert_eq!(r.stdout, expected);
    assert_eq!(r.stderr, "checked 1 skeleton: 0 errors, 0 warnings\n");
    let r2 = check_path(&path, &["--tree=joint"]);
    assert_eq!(r.stdout, r2.stdout);
}

#[test]
fn tree_binary_prints_the_extra_nodes() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(
        dir.path(),
        "wrist.skel",
        "begin body begin wrist thumb index middle ring little end end\n",
    );
    let expected = format!(
        "{}:\n\
         body\n\
         \x20 L: wrist\n\
         \x20   L: thumb\n\
         \x20   R: + (extra node at wrist)\n\
         \x20     L: index\n\
         \x20     R: + (extra node at wrist)\n\
         \x20       L: middle\n\
         \x20       R: + (extra node at wrist)\n\
         \x20         L: ring\n\
         \x20         R: little\n",
        path.display()
    );
    for flag in [&["--tree=binary"][..], &["--tree", "binary"][..]] {
        let r = check_path(&path, flag);
        assert_eq!(r.code, 0, "{flag:?}: {}{}", r.stdout, r.stderr);
        assert!(r.stdout.starts_with(&expected), "{flag:?}:\n{}", r.stdout);
    }
}

#[test]
fn tree_then_a_path_is_the_joint_tree_of_that_path() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "leg.skel", LEG);
    let r = run(skelsim().args(["check", "--tree"]).arg(&path));
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(r.stdout.contains("l_knee  x 0 150"), "{}", r.stdout);
}

#[test]
fn tree_with_json_writes_the_tree_and_the_document_on_their_own_streams() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "leg.skel", LEG);
    let r = check_path(&path, &["--tree", "--message-format", "json"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(r.stdout.contains("l_knee  x 0 150"), "{}", r.stdout);
    let doc: serde_json::Value = serde_json::from_str(&r.stderr).expect("one JSON document");
    assert_eq!(doc["diagnostics"].as_array().map(Vec::len), Some(0));
}

#[test]
fn coords_beside_the_skeleton_are_used() {
    let dir = tempfile::tempdir().unwrap();
    let skel = write(dir.path(), "leg.skel", LEG);
    write(
        dir.path(),
        "leg.coords",
        &LEG_COORDS.replace("l_toe:   0.105 0.000  0.200;\n", ""),
    );
    let r = check_path(&skel, &["--message-format", "short"]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let lines = short_lines(&r.stderr);
    assert_eq!(lines.len(), 1, "{}", r.stderr);
    assert_eq!(lines[0].code, "E0302");
    assert_eq!(
        lines[0].file,
        dir.path().join("leg.coords").display().to_string()
    );
    assert!(lines[0].message.contains("l_toe"));
}

#[test]
fn coords_flag_overrides_the_pair() {
    let dir = tempfile::tempdir().unwrap();
    let skel = write(dir.path(), "leg.skel", LEG);
    // The file beside the skeleton is wrong; the one named by --coords is right.
    write(dir.path(), "leg.coords", "pelvis: 0 0 0;\n");
    let good = write(dir.path(), "standing.coords", LEG_COORDS);
    let r = check_path(&skel, &["--message-format", "short"]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let r = run(skelsim()
        .arg("check")
        .arg(&skel)
        .arg("--coords")
        .arg(&good)
        .args(["--message-format", "short"]));
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert_eq!(r.stderr, "");

    // And the other way round: a bad --coords is reported against its own name.
    let bad = write(dir.path(), "bad.coords", "body: 0 0;\n");
    let r = run(skelsim()
        .arg("check")
        .arg(&skel)
        .arg("--coords")
        .arg(&bad)
        .args(["--message-format", "short"]));
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let lines = short_lines(&r.stderr);
    assert!(
        lines.iter().all(|l| l.file == bad.display().to_string()),
        "{}",
        r.stderr
    );
    assert!(lines.iter().any(|l| l.code == "E0305"), "{}", r.stderr);
}

#[test]
fn coords_flag_needs_exactly_one_skeleton() {
    let dir = tempfile::tempdir().unwrap();
    let coords = write(dir.path(), "leg.coords", LEG_COORDS);
    let r = run(skelsim().args(["check", "--coords"]).arg(&coords));
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
    let r = run(skelsim()
        .arg("check")
        .arg(SKELETONS)
        .arg("--coords")
        .arg(&coords));
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
}

#[test]
fn a_coords_path_alone_finds_its_skeleton() {
    let dir = tempfile::tempdir().unwrap();
    let skel = write(dir.path(), "leg.skel", LEG);
    let coords = write(
        dir.path(),
        "leg.coords",
        &LEG_COORDS.replace("0.500  0.010", "nan    0.010"),
    );
    let r = check_path(&coords, &["--message-format", "short"]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let lines = short_lines(&r.stderr);
    assert_eq!(lines.len(), 1, "{}", r.stderr);
    assert_eq!(
        (
            lines[0].file.as_str(),
            lines[0].line,
            lines[0].column,
            lines[0].code.as_str()
        ),
        (coords.display().to_string().as_str(), 3, 16, "E0304")
    );
    // The skeleton is checked once, even when both files are named.
    let r = run(skelsim()
        .arg("check")
        .arg(&skel)
        .arg(&coords)
        .args(["--message-format", "short"]));
    assert_eq!(short_lines(&r.stderr).len(), 1, "{}", r.stderr);

    // A `.coords` with no skeleton beside it is an I/O problem.
    let lone = write(dir.path(), "lone.coords", LEG_COORDS);
    let r = check_path(&lone, &[]);
    assert_eq!(r.code, 2, "{}{}", r.stdout, r.stderr);
    assert!(r.stderr.contains("lone.skel"), "{}", r.stderr);
}

#[test]
fn stdin_is_read_for_dash() {
    let r = run(skelsim()
        .args(["check", "-", "--message-format", "short"])
        .write_stdin(WITH_ERRORS));
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let lines = short_lines(&r.stderr);
    assert_eq!(lines.len(), 2, "{}", r.stderr);
    assert_eq!(lines[0].file, "-");
    assert_eq!((lines[0].line, lines[0].column), (2, 9));

    let r = run(skelsim().args(["check", "-"]).write_stdin(LEG));
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    assert!(r
        .stderr
        .contains("checked 1 skeleton: 0 errors, 0 warnings"));
}

/// Positions of every diagnostic of a text, without file names.
fn positions(text: &str) -> Vec<(usize, usize, String)> {
    let r = run(skelsim()
        .args(["check", "-", "--message-format", "short"])
        .write_stdin(text));
    short_lines(&r.stderr)
        .into_iter()
        .map(|l| (l.line, l.column, l.code))
        .collect()
}

#[test]
fn crlf_input_reports_the_same_positions_as_lf() {
    let lf = format!("{WITH_ERRORS}l_toe\n(r_hip r_knee\n");
    let crlf = lf.replace('\n', "\r\n");
    assert_ne!(lf, crlf);
    let expected = positions(&lf);
    assert!(expected.len() >= 4, "{expected:?}");
    assert_eq!(positions(&crlf), expected);

    // In JSON too, ends included.
    let json = |text: &str| {
        let r = run(skelsim()
            .args(["check", "-", "--message-format", "json"])
            .write_stdin(text.to_string()));
        let doc: serde_json::Value = serde_json::from_str(&r.stderr).unwrap();
        doc["diagnostics"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| (d["primary"]["start"].clone(), d["primary"]["end"].clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(json(&crlf), json(&lf));
}

#[test]
fn columns_count_characters_not_bytes() {
    // `é`, `→` and `🦴` are 2, 3 and 4 bytes but one character each; the error is the `,`
    // after them.
    let text = "/* é → 🦴 */ begin body (l_hip, l_knee) end\n";
    let comma_chars = text[..text.find(',').unwrap()].chars().count();
    let comma_bytes = text.find(',').unwrap();
    assert_ne!(comma_chars, comma_bytes);
    assert_eq!(positions(text), [(1, comma_chars + 1, "E0002".to_string())]);

    // On a later line, and in JSON.
    let text = "/* Größe: 1,75 m */\nl_knee: x 0 15O; /* ünd */\nbegin body (l_hip l_knee) end\n";
    let line2 = text.lines().nth(1).unwrap();
    let col = line2[..line2.find("15O").unwrap()].chars().count() + 1;
    assert_eq!(positions(text), [(2, col, "E0105".to_string())]);
    let r = run(skelsim()
        .args(["check", "-", "--message-format", "json"])
        .write_stdin(text));
    let doc: serde_json::Value = serde_json::from_str(&r.stderr).unwrap();
    let d = &doc["diagnostics"][0];
    assert_eq!(d["primary"]["start"]["column"], col);
    assert_eq!(d["primary"]["end"]["column"], col + 3);
    let byte_start = d["primary"]["byte_start"].as_u64().unwrap() as usize;
    assert_eq!(&text[byte_start..byte_start + 3], "15O");
}

#[test]
fn a_folder_is_searched_recursively_and_every_file_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("nested")).unwrap();
    write(dir.path(), "a.skel", LEG);
    write(&dir.path().join("nested"), "b.skel", WITH_ERRORS);
    write(dir.path(), "notes.txt", "not a skeleton");
    let r = check_path(dir.path(), &["--message-format", "short"]);
    assert_eq!(r.code, 1, "{}{}", r.stdout, r.stderr);
    let lines = short_lines(&r.stderr);
    assert_eq!(lines.len(), 2, "{}", r.stderr);
    assert!(
        lines.iter().all(|l| l.file.ends_with("b.skel")),
        "{}",
        r.stderr
    );

    let r = check_path(dir.path(), &[]);
    assert!(
        r.stderr
            .ends_with("checked 2 skeletons: 2 errors, 0 warnings\n"),
        "{}",
        r.stderr
    );
}
