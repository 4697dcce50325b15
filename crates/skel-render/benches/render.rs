//! Frames per second rendering the human at 512×512, to SVG and to PNG, on one core and on
//! all (`cargo bench -p skel-render --bench render`). Criterion reports frames/s as
//! elements/s. The frames are a 48-frame knee bend and back, so every frame differs.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use skel_diagnostics::FileId;
use skel_frames::Frames;
use skel_render::raster;
use skel_render::scene::{Layout, Renderer};
use skel_render::{Style, View};
use skel_sim::{check_moves, run_program, Pose, Processor, RunOptions, ScriptOptions};

const HUMAN_SKEL: &str = include_str!("../../../skeletons/human.skel");
const HUMAN_COORDS: &str = include_str!("../../../skeletons/human.coords");

fn human_frames() -> Frames {
    let mut checked = skel_model::check_skeleton(HUMAN_SKEL, FileId(0));
    skel_model::apply_coords_text(&mut checked, HUMAN_COORDS, FileId(1));
    let figure = checked.figure;
    let script = "kneebend depth 40 lean 10 over 24\nkneebend depth -40 lean -10 over 23\n";
    let (program, diagnostics) = check_moves(script, FileId(2), &figure, ScriptOptions::default());
    assert!(diagnostics.is_empty());
    let mut sim = Processor::new(figure.clone()).unwrap();
    let mut poses: Vec<Pose> = Vec::new();
    let options = RunOptions {
        strict: false,
        initial_frame: true,
    };
    run_program(&program, &mut sim, options, &mut poses, &mut |_, _| {}).unwrap();
    Frames::from_poses(&figure, &poses, 30.0)
}

fn bench(c: &mut Criterion) {
    let frames = human_frames();
    let n = frames.frames.len();
    let style = Style::default();
    let mut group = c.benchmark_group("render_human_512");
    group.sample_size(20);
    group.measurement_time(std::time::Duration::from_secs(4));
    for (name, view) in [
        ("front", View::Front),
        ("perspective", View::DEFAULT_PERSPECTIVE),
    ] {
        let layout = Layout::single(view, 512, 512);
        let renderer = Renderer::new(&frames, &layout, &style);
        group.throughput(Throughput::Elements(1));
        let mut i = 0;
        group.bench_function(BenchmarkId::new("svg_one_core", name), |b| {
            b.iter(|| {
                i = (i + 1) % n;
                skel_render::svg::to_svg(&renderer.frame(i), "bench").len()
            })
        });
        group.bench_function(BenchmarkId::new("png_one_core", name), |b| {
            b.iter(|| {
                i = (i + 1) % n;
                raster::png(&renderer.frame(i)).len()
            })
        });
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(BenchmarkId::new("svg_all_cores", name), |b| {
            b.iter(|| {
                raster::par_map(
                    n,
                    |i| skel_render::svg::to_svg(&renderer.frame(i), "bench").len(),
                    &mut |_| {},
                )
            })
        });
        group.bench_function(BenchmarkId::new("png_all_cores", name), |b| {
            b.iter(|| raster::par_map(n, |i| raster::png(&renderer.frame(i)).len(), &mut |_| {}))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
