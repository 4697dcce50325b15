//! The paper's 88-frame walk (`cargo bench -p skel-render --bench walk`): generating it with
//! the movement processor, rendering it (SVG and PNG at 512×512, and the trace of all its
//! frames), and the cost of one frame for a crowd of 1 000 walking figures. The paper took
//! 2–3 s per frame on a VAX 11/780. Beyond the paper: the dragon's tripod gait and a
//! turning walk, generated, per frame.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use skel_diagnostics::FileId;
use skel_frames::Frames;
use skel_render::raster;
use skel_render::scene::{Layout, Renderer};
use skel_render::{Style, View};
use skel_sim::motor::MotorRun;
use skel_sim::{check_moves, run_program, Op, Pose, Processor, RunOptions, ScriptOptions};

const HUMAN_SKEL: &str = include_str!("../../../skeletons/human.skel");
const HUMAN_COORDS: &str = include_str!("../../../skeletons/human.coords");
const DRAGON_SKEL: &str = include_str!("../../../skeletons/dragon.skel");
const DRAGON_COORDS: &str = include_str!("../../../skeletons/dragon.coords");
/// The dragon's tripod gait and a gentle curve, as the walk's tests run them.
const TRIPOD: &str = "tripod steps 6\n";
const TURN: &str = "walk steps 8 turn 5\n";
/// 88 frames after frame 0, as the paper's Figure 5.
const WALK: &str = "walk over 88\n";

fn figure(skel: &str, coords: &str) -> Processor {
    let mut checked = skel_model::check_skeleton(skel, FileId(0));
    skel_model::apply_coords_text(&mut checked, coords, FileId(1));
    Processor::new(checked.figure).unwrap()
}

fn human() -> Processor {
    figure(HUMAN_SKEL, HUMAN_COORDS)
}

fn walk_frames(sim: &mut Processor) -> Vec<Pose> {
    let poses = script_frames(sim, WALK);
    assert_eq!(poses.len(), 89);
    poses
}

/// A walking script's frames, strict (nothing shortened).
fn script_frames(sim: &mut Processor, script: &str) -> Vec<Pose> {
    let (program, diagnostics) =
        check_moves(script, FileId(2), sim.figure(), ScriptOptions::default());
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let mut poses: Vec<Pose> = Vec::new();
    let options = RunOptions {
        strict: true,
        initial_frame: true,
    };
    let ran = run_program(&program, sim, options, &mut poses, &mut |_, _| {}).unwrap();
    assert!(ran.is_empty(), "{ran:?}");
    poses
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("walk_88");
    group.sample_size(20);
    group.measurement_time(std::time::Duration::from_secs(4));
    group.throughput(Throughput::Elements(88));
    group.bench_function("generate", |b| {
        b.iter(|| {
            let mut sim = human();
            walk_frames(&mut sim).len()
        })
    });
    let mut sim = human();
    let poses = walk_frames(&mut sim);
    let frames = Frames::from_poses(sim.figure(), &poses, 30.0);
    let style = Style::default();
    let layout = Layout::single(View::Side, 512, 512);
    group.bench_function("generate_and_render_svg", |b| {
        b.iter(|| {
            let mut sim = human();
            let poses = walk_frames(&mut sim);
            let frames = Frames::from_poses(sim.figure(), &poses, 30.0);
            let renderer = Renderer::new(&frames, &layout, &style);
            (1..frames.frames.len())
                .map(|i| skel_render::svg::to_svg(&renderer.frame(i), "walk").len())
                .sum::<usize>()
        })
    });
    group.bench_function("render_png_one_core", |b| {
        let renderer = Renderer::new(&frames, &layout, &style);
        b.iter(|| {
            (1..frames.frames.len())
                .map(|i| raster::png(&renderer.frame(i)).len())
                .sum::<usize>()
        })
    });
    group.bench_function("render_png_all_cores", |b| {
        let renderer = Renderer::new(&frames, &layout, &style);
        b.iter(|| {
            raster::par_map(
                88,
                |i| raster::png(&renderer.frame(i + 1)).len(),
                &mut |_| {},
            )
        })
    });
    group.throughput(Throughput::Elements(1));
    group.bench_function("trace_png", |b| {
        let renderer = Renderer::new(&frames, &layout, &style);
        b.iter(|| raster::png(&renderer.trace(1)).len())
    });
    group.finish();

    // A crowd: 1 000 figures, each with its own walk, all stepped one frame.
    let mut crowd_group = c.benchmark_group("crowd_1000");
    crowd_group.sample_size(10);
    crowd_group.measurement_time(std::time::Duration::from_secs(5));
    crowd_group.throughput(Throughput::Elements(1000));
    let base = human();
    let (program, _) = check_moves(WALK, FileId(2), base.figure(), ScriptOptions::default());
    let Some(Op::Call { call, .. }) = program.ops.first().cloned() else {
        panic!("the walk is a motor program call")
    };
    let mut crowd: Vec<(Processor, Box<dyn MotorRun>)> = (0..1000)
        .map(|_| {
            let sim = base.clone();
            let run = (call.spec.start)(&call, &sim);
            (sim, run)
        })
        .collect();
    let mut frame = 0u32;
    crowd_group.bench_function("one_frame", |b| {
        b.iter(|| {
            if frame == call.frames {
                // Start the crowd's walks again, outside the figures' own state.
                for (sim, run) in &mut crowd {
                    sim.reset();
                    *run = (call.spec.start)(&call, sim);
                }
                frame = 0;
            }
            for (sim, run) in &mut crowd {
                run.step(sim, frame).unwrap();
            }
            frame += 1;
        })
    });
    crowd_group.finish();

    // Beyond the paper, per frame generated.
    let mut more = c.benchmark_group("beyond");
    more.sample_size(10);
    more.measurement_time(std::time::Duration::from_secs(4));
    for (name, skel, coords, script) in [
        ("tripod_dragon", DRAGON_SKEL, DRAGON_COORDS, TRIPOD),
        ("turn_human", HUMAN_SKEL, HUMAN_COORDS, TURN),
    ] {
        let base = figure(skel, coords);
        let frames = script_frames(&mut base.clone(), script).len() - 1;
        more.throughput(Throughput::Elements(frames as u64));
        more.bench_function(name, |b| {
            b.iter(|| script_frames(&mut base.clone(), script).len())
        });
    }
    more.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
