//! Garbage stays cheap: the checks of the hostile inputs, at full size.
//!
//! `cargo bench -p skel-sim --bench garbage` times, with throughput in bytes:
//!
//! - `garbage/KIND`: `skel_model::check_skeleton` on 50 MB of one mistake on every token
//!   (`a a a …`, `;;;…`, `%%%…`, `4x 4x …`), which is what `skelsim check` does with it;
//! - `garbage/wiggle`: `skel_sim::check_moves` on a million lines of `wiggle` (an unknown
//!   statement) against the bundled human, which is what `skelsim run` does before it
//!   refuses to run.
//!
//! Each input is verified once, outside the timed loop: it gets the first
//! `skel_diagnostics::PER_CODE` diagnostics of its code and one summary, not one per token.
//! The memory bound is tested deterministically, with a counting allocator, in
//! `tests/garbage.rs`; this measures the time.

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use skel_diagnostics::{Code, Diagnostic, FileId, PER_CODE};
use std::hint::black_box;
use std::time::Duration;

const BYTES: usize = 50_000_000;

fn repeated(unit: &str, bytes: usize) -> String {
    unit.repeat(bytes / unit.len())
}

fn assert_capped(diagnostics: &[Diagnostic], code: Code) {
    let n = diagnostics.iter().filter(|d| d.code == code).count();
    assert_eq!(n, PER_CODE + 1, "{code:?}");
    assert!(diagnostics.len() <= PER_CODE + 3, "{}", diagnostics.len());
}

fn garbage(c: &mut Criterion) {
    let mut group = c.benchmark_group("garbage");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(1))
        .measurement_time(Duration::from_secs(20));
    for (kind, unit, code) in [
        ("names", "a ", Code::JointOutsideCompound),
        ("semicolons", ";", Code::StrayToken),
        ("percent", "%", Code::InvalidCharacter),
        ("4x", "4x ", Code::MalformedWord),
    ] {
        let text = repeated(unit, BYTES);
        assert_capped(
            &skel_model::check_skeleton(&text, FileId(0)).diagnostics,
            code,
        );
        group.throughput(Throughput::Bytes(text.len() as u64));
        group.bench_function(kind, |b| {
            b.iter(|| skel_model::check_skeleton(black_box(&text), FileId(0)))
        });
    }
    let human = skel_model::check_skeleton(skel_model::bundled::FIGURES[0].1, FileId(0)).figure;
    let text = repeated("wiggle\n", 7_000_000);
    let check = || {
        skel_sim::check_moves(
            black_box(&text),
            FileId(1),
            &human,
            skel_sim::ScriptOptions::default(),
        )
    };
    assert_capped(&check().1, Code::UnknownProgram);
    group.throughput(Throughput::Bytes(text.len() as u64));
    group.bench_function("wiggle", |b| b.iter(check));
    group.finish();
}

criterion_group!(benches, garbage);
criterion_main!(benches);
