//! The language server over a real pipe: the real `skel-lsp` binary, started as an editor
//! starts it, with the tests' own client (`tests/lsp_pipe/client.rs`).
//!
//! `cargo bench --bench lsp_pipe` measures, on a generated figure of 1 000 joints (skel-gen,
//! seed 1) with its coordinate file on disk:
//!
//! - `lsp_pipe/diagnostics/consecutive`: from writing a `didChange` whose version is the
//!   document's plus one, to reading the `publishDiagnostics` of that version;
//! - `lsp_pipe/diagnostics/skipping`: the same with a version that skips numbers (plus 7), as
//!   Neovim's `b:changedtick` does. The server used to hold such a change for 200 ms waiting
//!   for the versions in between; the two must now be the same.
//!
//! Both include the server's debounce (`skel_lsp::scheduler::DEBOUNCE`, 20 ms).

#[allow(dead_code)]
#[path = "../tests/lsp_pipe/client.rs"]
mod client;

use client::{file_uri, Lsp};
use criterion::{criterion_group, criterion_main, Criterion};
use serde_json::json;
use std::time::{Duration, Instant};

/// A server with one generated figure open, and the document's version.
struct Session {
    lsp: Lsp,
    uri: String,
    version: i64,
    /// Whether the text starts with the inserted space.
    spaced: bool,
    _dir: tempfile::TempDir,
}

impl Session {
    fn new() -> Session {
        let g = skel_gen::skeleton(1_000, 1);
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("gen.skel"), &g.skel).unwrap();
        std::fs::write(dir.path().join("gen.coords"), &g.coords).unwrap();
        let uri = file_uri(&dir.path().join("gen.skel"));
        let mut lsp = Lsp::start();
        lsp.initialize_plain();
        lsp.open(&uri, &g.skel, 1);
        lsp.diagnostics(&uri, Some(1));
        Session {
            lsp,
            uri,
            version: 1,
            spaced: false,
            _dir: dir,
        }
    }

    /// One edit (a space inserted or removed at the start) at the version plus `step`, and the
    /// wait for its diagnostics.
    fn edit(&mut self, step: i64) -> Duration {
        self.version += step;
        let zero = json!({"line": 0, "character": 0});
        let one = json!({"line": 0, "character": 1});
        self.spaced = !self.spaced;
        let (range, text) = if self.spaced {
            (json!({"start": zero, "end": zero}), " ")
        } else {
            (json!({"start": zero, "end": one}), "")
        };
        let start = Instant::now();
        self.lsp.change(&self.uri, self.version, Some(range), text);
        self.lsp.diagnostics(&self.uri, Some(self.version));
        start.elapsed()
    }
}

fn benches(c: &mut Criterion) {
    let mut session = Session::new();
    let mut group = c.benchmark_group("lsp_pipe/diagnostics");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    for (name, step) in [("consecutive", 1), ("skipping", 7)] {
        group.bench_function(name, |b| {
            b.iter_custom(|iters| (0..iters).map(|_| session.edit(step)).sum())
        });
    }
    group.finish();
    session.lsp.shut_down();
}

criterion_group!(lsp_pipe, benches);
criterion_main!(lsp_pipe);
