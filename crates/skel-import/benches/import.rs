//! Speed of importing motion capture, in MB/s of source text, against `bvh_anim` in the same
//! run.
//!
//! - `amc_11_01/parse`: CMU subject 11 (`11.asf` + `11_01.amc`, 464 KiB, 597 frames) read
//!   into per-frame angle arrays ([`skel_import::parse_asf_amc`]): the part that corresponds
//!   to `bvh_anim`'s parse.
//! - `amc_11_01/import`: the whole import: that, then checking, writing and formatting the
//!   `.skel` and `.coords`, and a pose per frame through the processor's forward kinematics.
//!   Throughput is the AMC's bytes.
//! - `bvh_similar/{parse,import,bvh_anim}`: a BVH of about the AMC's size (sinusoidal.bvh
//!   with its motion lines repeated): skel's parse-only stage ([`skel_import::parse_bvh`]),
//!   skel's whole import, and `bvh_anim`'s parse (which only parses: no poses), like for
//!   like with `parse`.
//!
//! Outside the timed loops each case asserts that its import is clean and has every frame.
//!
//! `cargo bench -p skel-import --bench import`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use skel_diagnostics::FileId;
use skel_import::{import_asf, import_bvh, parse_asf_amc, parse_bvh, ImportOptions, Input};
use std::hint::black_box;
use std::time::Duration;

use skel_testkit::mocap_text as data;

/// sinusoidal.bvh with its motion lines repeated until the file is at least `size` bytes.
fn bvh_of_size(size: usize) -> (String, usize) {
    let text = data("sinusoidal.bvh");
    let (head, motion) = text.split_once("MOTION").expect("MOTION");
    let lines: Vec<&str> = motion
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with("Frame"))
        .collect();
    let mut body = String::new();
    let mut frames = 0;
    while head.len() + body.len() < size {
        body.push_str(lines[frames % lines.len()]);
        body.push('\n');
        frames += 1;
    }
    let frame_time = motion
        .lines()
        .find(|l| l.starts_with("Frame Time:"))
        .expect("Frame Time");
    (
        format!("{head}MOTION\nFrames: {frames}\n{frame_time}\n{body}"),
        frames,
    )
}

fn bench(c: &mut Criterion) {
    let asf = data("11.asf");
    let amc = data("11_01.amc");
    let options = ImportOptions::default();
    let imported = import_asf(
        Input::new(&asf, FileId(0)),
        Some(Input::new(&amc, FileId(1))),
        "11",
        &options,
    );
    assert!(!imported.has_errors());
    assert_eq!(imported.frames.as_ref().map(|f| f.frames.len()), Some(597));
    let parsed = parse_asf_amc(
        Input::new(&asf, FileId(0)),
        Input::new(&amc, FileId(1)),
        &options,
    );
    assert!(!parsed.diagnostics.iter().any(|d| d.is_error()));
    assert_eq!(parsed.motion.frames(), 597);

    let mut group = c.benchmark_group("amc_11_01");
    group.throughput(Throughput::Bytes(amc.len() as u64));
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("parse", |b| {
        b.iter(|| {
            parse_asf_amc(
                Input::new(black_box(&asf), FileId(0)),
                Input::new(black_box(&amc), FileId(1)),
                &options,
            )
        })
    });
    group.bench_function("import", |b| {
        b.iter(|| {
            import_asf(
                Input::new(black_box(&asf), FileId(0)),
                Some(Input::new(black_box(&amc), FileId(1))),
                "11",
                &options,
            )
        })
    });
    group.finish();

    let (bvh, frames) = bvh_of_size(amc.len());
    let imported = import_bvh(Input::new(&bvh, FileId(0)), "similar", &options);
    assert!(
        imported.diagnostics.is_empty(),
        "{:?}",
        imported.diagnostics
    );
    assert_eq!(
        imported.frames.as_ref().map(|f| f.frames.len()),
        Some(frames)
    );
    let parsed = parse_bvh(Input::new(&bvh, FileId(0)), &options);
    assert!(parsed.diagnostics.is_empty(), "{:?}", parsed.diagnostics);
    assert_eq!(parsed.motion.frames(), frames);
    let parsed = bvh_anim::from_str(&bvh).expect("bvh_anim reads the BVH");
    assert_eq!(parsed.frames().len(), frames);

    let mut group = c.benchmark_group("bvh_similar");
    group.throughput(Throughput::Bytes(bvh.len() as u64));
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("parse", |b| {
        b.iter(|| parse_bvh(Input::new(black_box(&bvh), FileId(0)), &options))
    });
    group.bench_function("import", |b| {
        b.iter(|| import_bvh(Input::new(black_box(&bvh), FileId(0)), "similar", &options))
    });
    group.bench_function("bvh_anim", |b| {
        b.iter(|| bvh_anim::from_str(black_box(&bvh)).expect("parses"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
