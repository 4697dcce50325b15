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

/// A PNG's straight RGBA pixels and width.
fn png_pixels(path: &Path) -> (Vec<u8>, usize) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgba);
    (pixels, info.width as usize)
}

const FOUR: [&str; 4] = ["front", "side", "top", "perspective"];

/// Each cell of `--view four` is its view drawn alone at the cell's size: nothing of another
/// view (the top view's grid, the perspective's) falls into it. Only the cell's name and
/// its border, which a view alone does not draw, may differ.
#[test]
fn each_of_the_four_views_draws_only_in_its_own_cell() {
    let dir = tempfile::tempdir().unwrap();
    let input = common::kneebend(dir.path());
    let render = |view: &str, size: &str, out: &str| {
        let path = dir.path().join(out);
        skelsim()
            .arg("render")
            .arg(&input)
            .args(["--frame", "40", "--view", view, "--size", size, "-o"])
            .arg(&path)
            .assert()
            .success();
        png_pixels(&path)
    };
    let (four, width) = render("four", "512x512", "four.png");
    assert_eq!(width, 512);
    for (k, view) in FOUR.iter().enumerate() {
        let (alone, cell) = render(view, "256x256", &format!("{view}.png"));
        let (x0, y0) = (256 * (k % 2), 256 * (k / 2));
        let name_box = |x: usize, y: usize| x < 14 + 14 * view.len() && y < 26;
        let border = |x: usize, y: usize| x < 2 || y < 2 || x >= cell - 2 || y >= cell - 2;
        let mut differing = Vec::new();
        for y in 0..cell {
            for x in 0..cell {
                if name_box(x, y) || border(x, y) {
                    continue;
                }
                let a = &alone[(y * cell + x) * 4..][..4];
                let b = &four[((y0 + y) * width + x0 + x) * 4..][..4];
                if a.iter().zip(b).any(|(a, b)| a.abs_diff(*b) > 8) {
                    differing.push((x, y));
                }
            }
        }
        assert!(
            differing.is_empty(),
            "the {view} cell has {} pixels that its view alone does not draw, such as {:?}",
            differing.len(),
            &differing[..differing.len().min(5)]
        );
    }
}

/// In SVG, every drawing of the four views is inside a group clipped to its own cell.
#[test]
fn the_four_views_in_svg_are_each_clipped_to_their_cell() {
    let dir = tempfile::tempdir().unwrap();
    let input = common::kneebend(dir.path());
    for animate in [false, true] {
        let out = dir.path().join(format!("four-{animate}.svg"));
        let mut cmd = skelsim();
        cmd.arg("render")
            .arg(&input)
            .args(["--view", "four", "--size", "400x300", "--labels"]);
        if animate {
            cmd.arg("--animate");
        }
        cmd.arg("-o").arg(&out).assert().success();
        let text = std::fs::read_to_string(&out).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        let number = |n: roxmltree::Node, a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
        let mut cells = std::collections::HashMap::new();
        for clip in doc.descendants().filter(|n| n.has_tag_name("clipPath")) {
            let rect = clip.first_element_child().unwrap();
            let cell = [
                number(rect, "x"),
                number(rect, "y"),
                number(rect, "width"),
                number(rect, "height"),
            ];
            cells.insert(clip.attribute("id").unwrap().to_string(), cell);
        }
        let mut expected: Vec<[f64; 4]> = (0..4)
            .map(|k| [200.0 * (k % 2) as f64, 150.0 * (k / 2) as f64, 200.0, 150.0])
            .collect();
        let mut found: Vec<[f64; 4]> = cells.values().copied().collect();
        found.sort_by(|a, b| a.partial_cmp(b).unwrap());
        expected.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(found, expected, "one clip per cell");
        let drawings = doc.descendants().filter(|n| {
            n.has_tag_name("line") || n.has_tag_name("circle") || n.has_tag_name("text")
        });
        let mut count = 0;
        for drawing in drawings {
            let clipped = drawing.ancestors().find_map(|a| a.attribute("clip-path"));
            let id = clipped
                .and_then(|c| c.strip_prefix("url(#")?.strip_suffix(')'))
                .unwrap_or_else(|| panic!("{:?} is not clipped to a cell", drawing));
            assert!(cells.contains_key(id), "{id} is a cell");
            count += 1;
        }
        assert!(count > 100, "{count} drawings");
    }
}

/// `--size` is each tile's size: a sheet past 100 megapixels is refused before anything is
/// drawn, saying what would fit.
#[test]
fn a_contact_sheet_too_large_is_refused_with_what_would_fit() {
    let dir = tempfile::tempdir().unwrap();
    let input = common::kneebend(dir.path());
    let out = dir.path().join("sheet.png");
    let output = skelsim()
        .arg("render")
        .arg(&input)
        .args(["--sheet", "--size", "4096x4096", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("each tile's size") && stderr.contains("megapixels"),
        "{stderr}"
    );
    assert!(!out.exists());
    // What it suggests fits: 86 frames, 4096×(4096+16) pixels a tile, at most 5 tiles.
    let every = stderr.split("--every ").nth(1).unwrap();
    let every: String = every.chars().take_while(char::is_ascii_digit).collect();
    assert_eq!(every, "18", "{stderr}");
}
