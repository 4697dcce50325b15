//! Every output is the file it claims to be: the SVG parses (and has what it should), the PNG
//! decodes at the right size, the GIF and APNG have the right frame counts; and a golden-image
//! test compares a rendered frame with a stored one, within a tolerance.

use glam::{DVec2, DVec3};
use skel_diagnostics::FileId;
use skel_frames::Frames;
use skel_render::raster;
use skel_render::scene::{cameras, render_parts, segments, Layout};
use skel_render::{render_frame, render_trace, Style, View};
use skel_sim::{check_moves, run_program, Pose, Processor, RunOptions, ScriptOptions};

const HUMAN_SKEL: &str = include_str!("../../../skeletons/human.skel");
const HUMAN_COORDS: &str = include_str!("../../../skeletons/human.coords");

/// The human's frames for a script.
fn frames(script: &str) -> Frames {
    let mut checked = skel_model::check_skeleton(HUMAN_SKEL, FileId(0));
    skel_model::apply_coords_text(&mut checked, HUMAN_COORDS, FileId(1));
    let figure = checked.figure;
    let (program, diagnostics) = check_moves(script, FileId(2), &figure, ScriptOptions::default());
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let mut sim = Processor::new(figure.clone()).unwrap();
    let mut poses: Vec<Pose> = Vec::new();
    let options = RunOptions {
        strict: false,
        initial_frame: true,
    };
    run_program(&program, &mut sim, options, &mut poses, &mut |_, _| {}).unwrap();
    Frames::from_poses(&figure, &poses, 24.0)
}

#[test]
fn a_frame_as_svg_parses_and_draws_every_segment_and_joint() {
    let frames = frames("frame\n");
    let picture = render_frame(
        &frames,
        0,
        &Layout::single(View::Front, 300, 400),
        &Style::default(),
    );
    let svg = skel_render::svg::to_svg(&picture, "human");
    let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(root.attribute("width"), Some("300"));
    let lines = doc.descendants().filter(|n| n.has_tag_name("line")).count();
    let circles = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle"))
        .count();
    // Every segment (none from body), plus the ground line and its ticks.
    let segs = segments(&frames).len();
    assert!(lines > segs, "{lines} lines for {segs} segments");
    assert_eq!(circles, frames.joints.len() - 1, "a dot per joint but body");
    // Every drawn point is inside the picture.
    for c in doc.descendants().filter(|n| n.has_tag_name("circle")) {
        let x: f64 = c.attribute("cx").unwrap().parse().unwrap();
        let y: f64 = c.attribute("cy").unwrap().parse().unwrap();
        assert!((0.0..=300.0).contains(&x) && (0.0..=400.0).contains(&y));
    }
}

#[test]
fn labels_and_four_views() {
    let frames = frames("bend l_elbow x -90\n");
    let style = Style {
        labels: true,
        ..Style::default()
    };
    let svg = skel_render::svg::to_svg(
        &render_frame(&frames, 1, &Layout::four(800, 800), &style),
        "four",
    );
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .collect();
    for view in ["front", "side", "top", "perspective"] {
        assert!(texts.contains(&view), "no `{view}` caption");
    }
    assert_eq!(
        texts.iter().filter(|t| **t == "l_elbow").count(),
        4,
        "a label per view"
    );
}

#[test]
fn a_trace_overlays_frames_older_fainter() {
    let frames = frames("bend l_knee x 90 over 8\n");
    let layout = Layout::single(View::Side, 400, 400);
    let all = render_trace(&frames, 1, &layout, &Style::default());
    let every4 = render_trace(&frames, 4, &layout, &Style::default());
    let dots = |p: &skel_render::Picture| {
        p.prims
            .iter()
            .filter(|x| matches!(x, skel_render::Prim::Dot { .. }))
            .count()
    };
    let per_pose = frames.joints.len() - 1;
    assert_eq!(dots(&all), 9 * per_pose);
    // Frames 0, 4, 8.
    assert_eq!(dots(&every4), 3 * per_pose);
    let alphas: Vec<f64> = all
        .prims
        .iter()
        .filter_map(|p| match p {
            skel_render::Prim::Dot { color, .. } => Some(color.a),
            _ => None,
        })
        .collect();
    assert!(alphas[0] < 0.2 && (alphas[alphas.len() - 1] - 1.0).abs() < 1e-9);
}

#[test]
fn an_animated_svg_has_a_group_per_frame_that_loops() {
    let frames = frames("bend l_elbow x -90 over 5\n");
    let (shared, per_frame) = render_parts(
        &frames,
        &Layout::single(View::Front, 200, 200),
        &Style::default(),
    );
    let svg = skel_render::svg::to_animated_svg(&shared, &per_frame, 10.0, "anim");
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let groups: Vec<_> = doc.descendants().filter(|n| n.has_tag_name("g")).collect();
    assert_eq!(groups.len(), 6);
    for g in &groups {
        let anim = g
            .children()
            .find(|c| c.has_tag_name("animate"))
            .expect("an animate");
        assert_eq!(anim.attribute("dur"), Some("0.6s"));
        assert_eq!(anim.attribute("repeatCount"), Some("indefinite"));
    }
    assert_eq!(groups[0].attribute("visibility"), Some("visible"));
    assert_eq!(groups[3].attribute("visibility"), Some("hidden"));
}

#[test]
fn a_png_decodes_at_its_size_and_shows_the_figure() {
    let frames = frames("frame\n");
    let layout = Layout::single(View::Front, 320, 240);
    let picture = render_frame(&frames, 0, &layout, &Style::default());
    let bytes = raster::png(&picture);
    let decoder = png::Decoder::new(std::io::Cursor::new(&bytes));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (320, 240));
    // The figure is drawn where the camera puts it. Its bones are the only dark pixels (the
    // background is near white, the ground grey, the joints orange): a dark pixel at the
    // middle of every segment, and none farther from a segment than the line is wide.
    let camera = &cameras(&layout, &frames)[0];
    let at = |j: usize| {
        camera
            .project(DVec3::from_array(frames.frames[0].positions[j]))
            .0
    };
    let segs: Vec<(DVec2, DVec2)> = segments(&frames)
        .iter()
        .map(|&(a, b)| (at(a), at(b)))
        .collect();
    let bytes_per_pixel = info.line_size / info.width as usize;
    let dark: Vec<DVec2> = buf
        .chunks(bytes_per_pixel)
        .enumerate()
        .filter(|(_, px)| px[0] < 100 && px[1] < 100)
        .map(|(i, _)| {
            let (x, y) = (i % info.width as usize, i / info.width as usize);
            DVec2::new(x as f64 + 0.5, y as f64 + 0.5)
        })
        .collect();
    let distance = |p: DVec2, (a, b): (DVec2, DVec2)| {
        let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-12)).clamp(0.0, 1.0);
        p.distance(a + (b - a) * t)
    };
    let width = Style::default().line_width;
    // The joints' dots are drawn over the bones: a bone whose middle lies under any dot (a
    // short bone, or the fingers stacked in the front view) cannot show there.
    let joints: Vec<DVec2> = (0..frames.frames[0].positions.len()).map(at).collect();
    let under_a_dot = |p: DVec2| {
        let radius = Style::default().joint_radius + width / 2.0;
        joints.iter().any(|&j| j.distance(p) <= radius)
    };
    let mut seen = 0;
    for &(a, b) in &segs {
        let middle = (a + b) / 2.0;
        if under_a_dot(middle) {
            continue;
        }
        seen += 1;
        assert!(
            dark.iter().any(|&p| p.distance(middle) <= width),
            "no bone drawn at the middle {middle} of the segment {a}..{b}"
        );
    }
    // The trunk, arms and legs are long enough to show (the hands and feet are under dots).
    assert!(seen >= 12, "only {seen} of {} bones visible", segs.len());
    for &p in &dark {
        let nearest = segs
            .iter()
            .map(|&s| distance(p, s))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest <= width,
            "a dark pixel at {p}, {nearest:.1} px from every segment"
        );
    }
}

#[test]
fn gif_and_apng_have_every_frame() {
    let frames = frames("bend l_elbow x -90 over 6\n");
    let layout = Layout::single(View::Front, 96, 96);
    let pixmaps = raster::rasterize_all(
        frames.frames.len(),
        |i| render_frame(&frames, i, &layout, &Style::default()),
        &mut |_| {},
    );
    assert_eq!(pixmaps.len(), 7);
    let gif = raster::gif(&pixmaps, 12.0).unwrap();
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::io::Cursor::new(&gif))
        .expect("a GIF");
    assert_eq!((decoder.width(), decoder.height()), (96, 96));
    let mut count = 0;
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        assert_eq!(frame.delay, 8, "1/12 s in hundredths");
        count += 1;
    }
    assert_eq!(count, 7);
    let apng = raster::apng(&pixmaps, 12.0).unwrap();
    let reader = png::Decoder::new(std::io::Cursor::new(&apng))
        .read_info()
        .unwrap();
    let control = reader.info().animation_control.expect("an animated PNG");
    assert_eq!(control.num_frames, 7);
    assert_eq!(control.num_plays, 0, "loops");
}

#[test]
fn frames_render_the_same_in_parallel_as_one_by_one() {
    let frames = frames("kneebend depth 30 over 9\n");
    let layout = Layout::single(View::Side, 64, 64);
    let parallel = raster::rasterize_all(
        frames.frames.len(),
        |i| render_frame(&frames, i, &layout, &Style::default()),
        &mut |_| {},
    );
    for (i, p) in parallel.iter().enumerate() {
        assert_eq!(
            p.data(),
            raster::rasterize(&render_frame(&frames, i, &layout, &Style::default())).data()
        );
    }
}

/// Compares the perspective four-view picture of a pose with tests/golden/; set
/// SKEL_UPDATE_GOLDEN=1 to write it anew (and look at it before committing).
#[test]
fn a_rendered_frame_matches_the_golden_image() {
    let frames = frames("bend l_elbow x -90\nbend r_knee x 60\nbend skull y 30\n");
    let picture = render_frame(&frames, 3, &Layout::four(256, 256), &Style::default());
    let got = raster::rasterize(&picture);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/human-four.png");
    if std::env::var_os("SKEL_UPDATE_GOLDEN").is_some() {
        std::fs::write(path, got.encode_png().unwrap()).unwrap();
    }
    let golden =
        tiny_skia::Pixmap::decode_png(&std::fs::read(path).expect("the golden image")).unwrap();
    assert_eq!(
        (golden.width(), golden.height()),
        (got.width(), got.height())
    );
    let (mut total, mut differing) = (0u64, 0usize);
    for (a, b) in golden.data().chunks(4).zip(got.data().chunks(4)) {
        let d: u64 = a
            .iter()
            .zip(b)
            .map(|(x, y)| u64::from(x.abs_diff(*y)))
            .sum();
        total += d;
        differing += usize::from(d > 24);
    }
    let pixels = (got.width() * got.height()) as usize;
    let mean = total as f64 / (pixels * 4) as f64;
    assert!(mean < 1.0, "mean difference {mean} per channel");
    assert!(
        differing * 200 < pixels,
        "{differing} of {pixels} pixels differ"
    );
}
