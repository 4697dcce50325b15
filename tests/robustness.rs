//! "Any bytes in, a diagnostic out", all the way through: random, mutated and 100 000-level
//! deep inputs checked and rendered in every format on a small stack, CRLF files rendered on
//! the same lines as LF files, and the real `skelsim` binary on deep and garbage files (exit
//! code 1, a diagnostic code in the output, never a crash).
//!
//! The parser's and the checker's own properties are in `crates/skel-syntax/tests/robustness.rs`
//! and `crates/skel-model/tests/robustness.rs` (proptest); this file uses a small seeded
//! generator instead, as the root package does not depend on proptest.

// It reports what it measured on stderr (`--nocapture`); the print lints are for libraries.
#![allow(clippy::print_stderr)]

use assert_cmd::Command;
use skel::check::check_texts;
use skel_diagnostics::Diagnostic;
use skel_model::display::{binary_tree, joint_tree};
use skel_model::Checked;
use skel_report::{render, Format, SourceMap};
use std::time::{Duration, Instant};

/// Every case runs on a stack this small: an input-driven recursion would overflow it.
const SMALL_STACK: usize = 256 * 1024;

const DEADLINE: Duration = Duration::from_secs(120);

const DEEP: usize = 100_000;

const FORMATS: [Format; 4] = [
    Format::Short,
    Format::Json,
    Format::Human { color: false },
    Format::Human { color: true },
];

/// Runs `f` on a small stack, within the deadline (see [`skel_testkit::bounded`]).
fn bounded<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    skel_testkit::bounded(what, SMALL_STACK, DEADLINE, f)
}

/// What one file gave: its diagnostics and every rendering of them.
struct Outcome {
    checked: Checked,
    short: String,
    json: serde_json::Value,
    human: String,
    trees: (String, String),
}

/// Checks a skeleton (and coordinate file) as `skelsim check` does, prints both trees and
/// renders the diagnostics in every format, checking that the renderings agree.
fn check_and_render(what: &str, skel: Vec<u8>, coords: Option<Vec<u8>>) -> Outcome {
    let what = what.to_string();
    bounded(&what.clone(), move || {
        let mut map = SourceMap::new();
        let coords = coords.as_ref().map(|c| ("in.coords", c.as_slice()));
        let checked = check_texts(&mut map, "in.skel", &skel, coords);
        let trees = (joint_tree(&checked.figure), binary_tree(&checked.figure));
        let d = &checked.diagnostics;
        let mut rendered = FORMATS.map(|f| render(d, &map, f));
        let json: serde_json::Value = serde_json::from_str(&rendered[1])
            .unwrap_or_else(|e| panic!("{what}: the JSON does not parse: {e}"));
        check_json(&what, &json, d, &map);
        check_short(&what, &rendered[0], &json);
        for (i, human) in rendered[2..].iter().enumerate() {
            check_human(&what, human, d, i == 1);
        }
        check_human_positions(&what, d, &map, &json);
        Outcome {
            checked,
            short: std::mem::take(&mut rendered[0]),
            json,
            human: std::mem::take(&mut rendered[2]),
            trees,
        }
    })
}

fn check_json(what: &str, json: &serde_json::Value, d: &[Diagnostic], map: &SourceMap) {
    assert_eq!(json["version"], 1, "{what}");
    let list = json["diagnostics"]
        .as_array()
        .expect("a list of diagnostics");
    assert_eq!(list.len(), d.len(), "{what}");
    for (j, d) in list.iter().zip(d) {
        assert_eq!(j["code"], d.code.as_str(), "{what}");
        let labels = std::iter::once(&j["primary"]).chain(j["secondary"].as_array().unwrap());
        for label in labels {
            let file = map.text(skel_diagnostics::FileId(if label["file"] == "in.skel" {
                0
            } else {
                1
            }));
            let (start, end) = (
                label["byte_start"].as_u64().unwrap() as usize,
                label["byte_end"].as_u64().unwrap() as usize,
            );
            assert!(
                start <= end && end <= file.len(),
                "{what}: {start}..{end} outside {}",
                file.len()
            );
            assert!(
                file.is_char_boundary(start) && file.is_char_boundary(end),
                "{what}"
            );
            for at in ["start", "end"] {
                assert!(label[at]["line"].as_u64().unwrap() >= 1, "{what}");
                assert!(label[at]["column"].as_u64().unwrap() >= 1, "{what}");
            }
        }
    }
}

/// One line per diagnostic, at the JSON's line and column.
fn check_short(what: &str, short: &str, json: &serde_json::Value) {
    let list = json["diagnostics"].as_array().unwrap();
    let lines: Vec<&str> = short.lines().collect();
    assert_eq!(lines.len(), list.len(), "{what}: {short}");
    for (line, j) in lines.iter().zip(list) {
        let p = &j["primary"];
        let expected = format!(
            "{}:{}:{}: {}[{}]: ",
            p["file"].as_str().unwrap(),
            p["start"]["line"],
            p["start"]["column"],
            j["severity"].as_str().unwrap(),
            j["code"].as_str().unwrap()
        );
        assert!(
            line.starts_with(&expected),
            "{what}: `{line}` does not start with `{expected}`"
        );
    }
}

fn check_human(what: &str, human: &str, d: &[Diagnostic], color: bool) {
    if d.is_empty() {
        assert!(human.is_empty(), "{what}: {human}");
        return;
    }
    for d in d.iter().take(100) {
        assert!(
            human.contains(d.code.as_str()),
            "{what}: no {} in the human rendering (color {color})",
            d.code.as_str()
        );
    }
}

/// The human rendering of each diagnostic names the same line and column as the JSON (and
/// the short format), whatever line breaks and characters the file holds. Except at the end
/// of a file that ends with a line break: ariadne puts that on the last line, after its
/// break, where codespan starts a new (empty) line.
fn check_human_positions(what: &str, d: &[Diagnostic], map: &SourceMap, json: &serde_json::Value) {
    for (i, d) in d.iter().enumerate().take(40) {
        let text = map.text(d.primary.span.file);
        if d.primary.span.start as usize == text.len() && text.ends_with('\n') {
            continue;
        }
        let human = skel_report::render_human(std::slice::from_ref(d), map, false);
        let p = &json["diagnostics"][i]["primary"];
        let expected = format!(
            "{}:{}:{}",
            p["file"].as_str().unwrap(),
            p["start"]["line"],
            p["start"]["column"]
        );
        let found = match human.find("╭─[ ") {
            Some(at) => human[at + "╭─[ ".len()..].split(" ]").next().unwrap(),
            // A diagnostic on a very long line gets the short form.
            None => human.split(": ").next().unwrap(),
        };
        assert_eq!(found, expected, "{what}: {}\n{human}", d.code.as_str());
    }
}

fn codes(d: &[Diagnostic]) -> Vec<&'static str> {
    d.iter().map(|d| d.code.as_str()).collect()
}

// ---- Random and mutated inputs, from a seeded generator ----

/// xorshift64*: deterministic, so a failure names its case number.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

const FRAGMENTS: &[&str] = &[
    "begin",
    "end",
    "body",
    "(",
    ")",
    ":",
    ";",
    "x",
    "y",
    "-150",
    "12.5",
    "1.2.3",
    "/*",
    "*/",
    "/* c */",
    "@",
    "\0",
    "é",
    "\u{3000}",
    "\u{FFFD}",
    "\r\n",
    "\n",
    "\r",
    "\t",
    " ",
    "   ",
    "l_knee",
    "a: x 0 1;",
    "l_knee: 0.1 0.2 0.3;",
    "begin body (a b) end",
    "\u{1F600}",
    "\u{200B}",
    "\u{202E}",
];

fn random_input(rng: &mut Rng) -> Vec<u8> {
    let mut bytes = Vec::new();
    for _ in 0..rng.below(300) {
        match rng.below(4) {
            0 => bytes.push(rng.next() as u8),
            1 => bytes.extend_from_slice(
                [&b"\xff"[..], b"\xc3", b"\xe2\x82", b"\xed\xa0\x80"][rng.below(4)],
            ),
            _ => bytes.extend_from_slice(FRAGMENTS[rng.below(FRAGMENTS.len())].as_bytes()),
        }
    }
    bytes
}

fn mutate(rng: &mut Rng, text: &str) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    for _ in 0..1 + rng.below(6) {
        let n = bytes.len();
        let at = rng.below(n + 1);
        let len = rng.below(80).min(n - at);
        match rng.below(4) {
            0 => {
                bytes.drain(at..at + len);
            }
            1 => {
                let piece = random_input(rng);
                bytes.splice(at..at, piece.into_iter().take(20));
            }
            2 => {
                let copy = bytes[at..at + len].to_vec();
                bytes.splice(at..at, copy);
            }
            _ => {
                if n > 0 {
                    let i = rng.below(n);
                    bytes[i] = rng.next() as u8;
                }
            }
        }
    }
    bytes
}

const BUNDLED: &[(&str, &str)] = &[
    (
        include_str!("../skeletons/human.skel"),
        include_str!("../skeletons/human.coords"),
    ),
    (
        include_str!("../skeletons/dragon.skel"),
        include_str!("../skeletons/dragon.coords"),
    ),
    (
        include_str!("../skeletons/hand.skel"),
        include_str!("../skeletons/hand.coords"),
    ),
];

#[test]
fn random_inputs_render_in_every_format() {
    let mut rng = Rng(0x5eed_0001);
    for case in 0..300 {
        let skel = random_input(&mut rng);
        let coords = random_input(&mut rng);
        check_and_render(&format!("random case {case}"), skel, Some(coords));
    }
}

#[test]
fn mutated_files_render_in_every_format() {
    let mut rng = Rng(0x5eed_0002);
    for case in 0..300 {
        let (skel, coords) = BUNDLED[case % BUNDLED.len()];
        let skel = mutate(&mut rng, skel);
        let coords = if case % 2 == 0 {
            mutate(&mut rng, coords)
        } else {
            coords.as_bytes().to_vec()
        };
        check_and_render(&format!("mutated case {case}"), skel, Some(coords));
    }
}

#[test]
fn bundled_files_render_nothing() {
    for (skel, coords) in BUNDLED {
        let o = check_and_render(
            "bundled",
            skel.as_bytes().to_vec(),
            Some(coords.as_bytes().to_vec()),
        );
        assert!(o.checked.diagnostics.is_empty());
        assert!(o.short.is_empty() && o.human.is_empty());
    }
}

// ---- 100 000 levels of nesting ----

fn nested_compounds() -> String {
    let mut text = String::from("begin body\n");
    for i in 1..=DEEP {
        text.push_str(&format!("begin j{i} "));
    }
    text.push_str("leaf ");
    text.push_str(&"end ".repeat(DEEP));
    text.push_str("end\n");
    text
}

fn limbs_in_compounds(closed: bool) -> String {
    let mut text = String::from("begin body\n");
    for i in 1..=DEEP {
        text.push_str(&format!("( a{i} begin b{i}\n"));
    }
    text.push_str("leaf\n");
    if closed {
        text.push_str(&"end )\n".repeat(DEEP));
        text.push_str("end\n");
    }
    text
}

fn timed(what: &str, text: String) -> Outcome {
    let started = Instant::now();
    let o = check_and_render(what, text.into_bytes(), None);
    eprintln!(
        "{what}: {} joints, {} diagnostics, {:?}",
        o.checked.figure.len(),
        o.checked.diagnostics.len(),
        started.elapsed()
    );
    o
}

#[test]
fn deep_valid_files_render_and_print() {
    let o = timed("nested compounds", nested_compounds());
    assert!(o.checked.diagnostics.is_empty());
    assert_eq!(o.trees.0.lines().count(), DEEP + 2);
    assert_eq!(o.trees.1.lines().count(), DEEP + 2);
    assert!(o
        .trees
        .0
        .ends_with(&format!("[depth {}] leaf  (rigid)\n", DEEP + 1)));
    let max = o.checked.figure.depth.iter().max().copied();
    assert_eq!(max, Some(DEEP as u32 + 1));

    let o = timed("limbs in compounds", limbs_in_compounds(true));
    assert!(o.checked.diagnostics.is_empty());
    assert_eq!(o.trees.1.lines().count(), 2 * DEEP + 2);
    let mut limb = String::from("begin body (");
    for i in 0..DEEP {
        limb.push_str(&format!(" j{i}"));
    }
    limb.push_str(") end");
    let o = timed("long limb", limb);
    assert!(o.checked.diagnostics.is_empty());
    assert_eq!(o.trees.0.lines().count(), DEEP + 1);
}

#[test]
fn deep_broken_files_render() {
    let o = timed(
        "limbs in compounds, never closed",
        limbs_in_compounds(false),
    );
    // One per unclosed construct up to the limit, and one that sums up the rest.
    assert_eq!(
        o.checked.diagnostics.len(),
        skel_syntax::UNCLOSED_REPORTED + 1
    );
    // The innermost `begin` is reported on its line, the last but one of the file.
    let first = &o.json["diagnostics"][0];
    assert_eq!(first["code"], "E0012");
    assert_eq!(
        first["primary"]["start"]["line"], 1,
        "the outermost, `begin body`"
    );
    let lines: Vec<u64> = o.json["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["primary"]["start"]["line"].as_u64().unwrap())
        .collect();
    assert_eq!(*lines.last().unwrap(), DEEP as u64 + 1, "{lines:?}");
    assert!(o.human.contains("more compounds or limbs are never closed"));

    for (what, text) in [
        ("100 000 `(`", "(".repeat(DEEP)),
        (
            "100 000 `( a` lines",
            format!("begin body\n{}", "( a\n".repeat(DEEP)),
        ),
        ("100 000 `begin`", "begin ".repeat(DEEP)),
        (
            "100 000 `)` lines",
            format!("begin body a\n{}end", ")\n".repeat(DEEP)),
        ),
        (
            "100 000 `)` on one line",
            format!("begin body a {} end", ")".repeat(DEEP)),
        ),
        ("100 000 `/* `", "/* ".repeat(DEEP)),
    ] {
        let o = timed(what, text);
        assert!(o.checked.has_errors(), "{what}");
    }
}

// ---- CRLF ----

/// (code, start line, start column, end line, end column) of every label of every diagnostic.
fn json_positions(json: &serde_json::Value) -> Vec<(String, Vec<[u64; 4]>)> {
    json["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| {
            let labels = std::iter::once(&d["primary"]).chain(d["secondary"].as_array().unwrap());
            let at = |l: &serde_json::Value, k: &str| l[k]["line"].as_u64().unwrap();
            let col = |l: &serde_json::Value, k: &str| l[k]["column"].as_u64().unwrap();
            (
                d["code"].as_str().unwrap().to_string(),
                labels
                    .map(|l| [at(l, "start"), col(l, "start"), at(l, "end"), col(l, "end")])
                    .collect(),
            )
        })
        .collect()
}

#[test]
fn crlf_files_report_on_the_same_lines_as_lf_files() {
    let broken = "a: x 0;\nb: y 1 2 3\nc: q 0 1;\n/* x */ begin body (a b\n  begin wrist\n  (c d 4)\n  )\nend extra\nd: x 0 1;\n/* open";
    let broken_coords = "a: 1 2;\nb: 1 2 3 4;\nzz: 0 0 0;\nwrist: nan 0 0;\n";
    let mut cases: Vec<(String, String)> = BUNDLED
        .iter()
        .map(|(s, c)| (s.to_string(), c.to_string()))
        .collect();
    cases.push((broken.to_string(), broken_coords.to_string()));
    cases.push((
        BUNDLED[0].0.replace("l_knee", "l_kne"),
        BUNDLED[0].1.to_string(),
    ));
    for (i, (skel, coords)) in cases.into_iter().enumerate() {
        let crlf = |t: &str| t.replace('\n', "\r\n").into_bytes();
        let lf = check_and_render(
            "lf",
            skel.clone().into_bytes(),
            Some(coords.clone().into_bytes()),
        );
        let cr = check_and_render("crlf", crlf(&skel), Some(crlf(&coords)));
        assert_eq!(
            json_positions(&lf.json),
            json_positions(&cr.json),
            "case {i}"
        );
        let lines = |s: &str| -> Vec<String> {
            s.lines()
                .map(|l| l.split(": ").next().unwrap().to_string())
                .collect()
        };
        assert_eq!(lines(&lf.short), lines(&cr.short), "case {i}");
        if i >= BUNDLED.len() {
            assert!(!lf.checked.diagnostics.is_empty());
        }
    }
}

// ---- The binary ----

fn skelsim() -> Command {
    let mut cmd = Command::cargo_bin("skelsim").expect("the skelsim binary");
    cmd.timeout(Duration::from_secs(120));
    cmd
}

/// Runs `skelsim check` on `path` and returns the exit code and all it wrote: the trees of
/// `--tree` (stdout), then the diagnostics (stderr); never a crash.
fn run_check(path: &std::path::Path, args: &[&str]) -> (i32, String) {
    let output = skelsim()
        .arg("check")
        .args(args)
        .arg(path)
        .output()
        .expect("run skelsim");
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    let code = output
        .status
        .code()
        .unwrap_or_else(|| panic!("skelsim was killed by a signal: {stderr}"));
    assert_ne!(code, 101, "skelsim panicked: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    (
        code,
        String::from_utf8_lossy(&output.stdout).into_owned() + &stderr,
    )
}

fn has_code(out: &str) -> bool {
    out.contains("[E0") || out.contains("\"E0") || out.contains("[W0")
}

#[test]
fn the_binary_survives_deep_and_garbage_files() {
    let dir = tempfile::tempdir().unwrap();

    let deep = dir.path().join("deep.skel");
    std::fs::write(&deep, nested_compounds()).unwrap();
    let (code, out) = run_check(&deep, &["--tree=binary"]);
    assert_eq!(code, 0, "{}", &out[out.len().saturating_sub(500)..]);
    assert!(out.lines().count() > DEEP);

    let unclosed = dir.path().join("unclosed.skel");
    std::fs::write(&unclosed, limbs_in_compounds(false)).unwrap();
    for format in ["human", "short", "json"] {
        let (code, out) = run_check(&unclosed, &["--message-format", format]);
        assert_eq!(code, 1, "{format}: {out}");
        assert!(out.contains("E0012"), "{format}: {out}");
    }
    let (code, out) = run_check(&unclosed, &["--tree"]);
    assert_eq!(code, 1);
    assert!(out.contains("E0011") || out.contains("E0012"));

    let mut rng = Rng(0x5eed_0003);
    for case in 0..12 {
        let garbage = dir.path().join(format!("garbage{case}.skel"));
        let mut bytes: Vec<u8> = (0..4096).map(|_| rng.next() as u8).collect();
        if case % 2 == 1 {
            bytes = random_input(&mut rng);
            bytes.extend_from_slice(b"\xff(");
        }
        std::fs::write(&garbage, &bytes).unwrap();
        for format in ["human", "short", "json"] {
            let (code, out) = run_check(&garbage, &["--message-format", format]);
            assert_eq!(code, 1, "case {case}, {format}: {out}");
            assert!(has_code(&out), "case {case}, {format}: {out}");
        }
        // And through standard input, with a broken coordinate file.
        let coords = dir.path().join(format!("garbage{case}.coords"));
        std::fs::write(&coords, random_input(&mut rng)).unwrap();
        let output = skelsim()
            .args(["check", "--message-format", "short", "--coords"])
            .arg(&coords)
            .arg("-")
            .write_stdin(bytes)
            .output()
            .unwrap();
        assert_eq!(output.status.code(), Some(1), "case {case}");
        assert!(has_code(&String::from_utf8_lossy(&output.stderr)));
    }
}

#[test]
fn the_binary_reports_a_garbage_coordinate_file() {
    let dir = tempfile::tempdir().unwrap();
    let skel = dir.path().join("human.skel");
    std::fs::write(&skel, BUNDLED[0].0).unwrap();
    let mut rng = Rng(0x5eed_0004);
    let bytes: Vec<u8> = (0..2000).map(|_| rng.next() as u8).collect();
    std::fs::write(dir.path().join("human.coords"), bytes).unwrap();
    let (code, out) = run_check(&skel, &["--message-format", "short"]);
    assert_eq!(code, 1);
    assert!(out.contains("human.coords:") && has_code(&out), "{out}");
    assert!(codes(
        &check_and_render("coords", BUNDLED[0].0.into(), Some(vec![0xff; 10]))
            .checked
            .diagnostics
    )
    .contains(&"E0001"));
}

// ---- Regressions ----

/// A diagnostic with labels in two files, after non-ASCII text: ariadne 0.6 in byte mode took
/// a character offset for a byte offset there (a wrong column, or a panic mid-character).
#[test]
fn a_two_file_diagnostic_after_non_ascii_text_renders() {
    let skel = format!("/* {} */\nbegin body (a) end\n", "é".repeat(21));
    let o = check_and_render(
        "two files",
        skel.clone().into_bytes(),
        Some(b"body: 0 0 0;\n".to_vec()),
    );
    assert_eq!(codes(&o.checked.diagnostics), ["E0302"]);
    assert!(o.human.contains("in.skel:2:13"), "{}", o.human);

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("accents.skel");
    std::fs::write(&path, skel).unwrap();
    std::fs::write(dir.path().join("accents.coords"), "body: 0 0 0;\n").unwrap();
    let (code, out) = run_check(&path, &[]);
    assert_eq!(code, 1);
    assert!(out.contains("accents.skel:2:13"), "{out}");
}

/// Form feeds, vertical tabs, lone CRs and Unicode line separators are white space, not line
/// breaks: every format puts a diagnostic after them on the same line.
#[test]
fn unusual_white_space_does_not_shift_lines_in_human_output() {
    for ws in ["\x0c", "\x0b", "\r", "\u{85}", "\u{2028}", "\u{2029}"] {
        let skel = format!("a: x 0 1;{ws}\nbegin body{ws}(a{ws}a){ws}end\n");
        let o = check_and_render("white space", skel.into_bytes(), None);
        assert_eq!(codes(&o.checked.diagnostics), ["E0204"], "{ws:?}");
        let line = o.json["diagnostics"][0]["primary"]["start"]["line"].clone();
        assert_eq!(line, 2, "{ws:?}");
        assert!(o.human.contains("in.skel:2:"), "{ws:?}: {}", o.human);
    }
}
