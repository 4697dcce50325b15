//! End-to-end tests of `skelsim render`: each output checked as the file it claims to be.

mod common;
use common::skelsim;
use std::path::Path;

/// Runs a script on the human into `dir/frames.json`.
fn frames(dir: &Path, script: &str) -> std::path::PathBuf {
    let moves = dir.join("s.moves");
    std::fs::write(&moves, script).unwrap();
    let out = dir.join("frames.json");
    skelsim()
        .args(["run", "human"])
        .arg(&moves)
        .arg("-o")
        .arg(&out)
        .assert()
        .success();
    out
}

fn png_size(path: &Path) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let info = decoder.read_info().expect("a PNG").info().clone();
    (info.width, info.height)
}

#[test]
fn every_kind_of_output() {
    let dir = tempfile::tempdir().unwrap();
    let input = frames(
        dir.path(),
        "bend l_elbow x -90 over 4\nkneebend depth 30 over 5\n",
    );
    let d = dir.path();
    let render = |args: &[&str], out: &str| {
        skelsim()
            .arg("render")
            .arg(&input)
            .arg("-o")
            .arg(d.join(out))
            .args(args)
            .assert()
            .success();
        d.join(out)
    };
    let png = render(&["--size", "300x200", "--frame", "4"], "f.png");
    assert_eq!(png_size(&png), (300, 200));
    let svg = render(&["--view", "four", "--labels"], "four.svg");
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("an SVG");
    assert_eq!(doc.root_element().attribute("width"), Some("512"));
    let trace = render(&["--trace", "--every", "3", "--view", "side"], "trace.svg");
    roxmltree::Document::parse(&std::fs::read_to_string(&trace).unwrap()).unwrap();
    let anim = render(&["--animate", "--size", "100x100"], "anim.svg");
    let text = std::fs::read_to_string(&anim).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(
        doc.descendants().filter(|n| n.has_tag_name("g")).count(),
        10
    );
    let gif_path = render(&["--animate", "--size", "64x64"], "anim.gif");
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(&gif_path).unwrap())
        .unwrap();
    let mut n = 0;
    while decoder.read_next_frame().unwrap().is_some() {
        n += 1;
    }
    assert_eq!(n, 10);
    let sheet = render(
        &[
            "--sheet",
            "--every",
            "2",
            "--columns",
            "3",
            "--size",
            "100x80",
        ],
        "sheet.png",
    );
    // Frames 0, 2, 4, 6, 8: two rows of three tiles, each with a 16-pixel caption.
    assert_eq!(png_size(&sheet), (300, 2 * 96));
    let each = d.join("each");
    skelsim()
        .arg("render")
        .arg(&input)
        .arg("-o")
        .arg(&each)
        .args(["--each", "--each-format", "svg", "--size", "64x64"])
        .assert()
        .success();
    let mut names: Vec<String> = std::fs::read_dir(&each)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names.len(), 10);
    assert_eq!(names[0], "frame-0000.svg");
}

#[test]
fn a_figure_renders_in_its_initial_pose() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("dragon.png");
    skelsim()
        .args([
            "render",
            "dragon",
            "--view",
            "perspective",
            "--size",
            "128x96",
            "-o",
        ])
        .arg(&out)
        .assert()
        .success();
    assert_eq!(png_size(&out), (128, 96));
}

#[test]
fn bad_requests_say_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let input = frames(dir.path(), "frame\n");
    let out = dir.path().join("x.bmp");
    skelsim()
        .arg("render")
        .arg(&input)
        .arg("-o")
        .arg(&out)
        .assert()
        .code(2)
        .stderr(predicates::str::contains(".svg, .png, .gif or .apng"));
    skelsim()
        .arg("render")
        .arg(&input)
        .args(["--frame", "9", "-o"])
        .arg(dir.path().join("x.png"))
        .assert()
        .code(2)
        .stderr(predicates::str::contains("frames 0 to 1"));
    skelsim()
        .arg("render")
        .arg(&input)
        .args(["--animate", "-o"])
        .arg(dir.path().join("x.png"))
        .assert()
        .code(2)
        .stderr(predicates::str::contains(".gif or .apng"));
    let garbled = dir.path().join("bad.json");
    std::fs::write(&garbled, "{\"format\":\"skel-frames\",\"version\":7}").unwrap();
    skelsim()
        .arg("render")
        .arg(&garbled)
        .args(["-o"])
        .arg(dir.path().join("x.png"))
        .assert()
        .code(1)
        .stderr(predicates::str::contains("not a valid frames file"));
    assert!(!dir.path().join("x.png").exists());
}
