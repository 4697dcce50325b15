//! Writes a generated figure's files: `cargo run --release -p skel-gen --example generate --
//! JOINTS [SEED] [DIR]` writes `DIR/gen.skel`, `gen.coords`, `gen.bvh` and `gen.json` (DIR
//! defaults to the current directory) and prints the figure's shape.

// A program of its own: it reports on stdout and stderr; the print lints are for libraries.
#![allow(clippy::print_stdout)]

fn main() {
    let mut args = std::env::args().skip(1);
    let joints: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1000);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let dir = std::path::PathBuf::from(args.next().unwrap_or_else(|| ".".to_string()));
    let g = skel_gen::skeleton(joints, seed);
    let files = [
        ("gen.skel", g.skel.clone()),
        ("gen.coords", g.coords.clone()),
        ("gen.bvh", skel_gen::bvh(&g)),
        ("gen.json", skel_gen::json(&g)),
    ];
    for (name, text) in &files {
        let path = dir.join(name);
        std::fs::write(&path, text)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        println!(
            "{}: {} bytes ({:.1} per joint)",
            path.display(),
            text.len(),
            text.len() as f64 / g.len() as f64
        );
    }
    let mut dependents = [0usize; 7];
    for c in &g.children {
        dependents[c.len().min(6)] += 1;
    }
    println!(
        "{} joints, {} declared, deepest at {}; joints with 0, 1, .., 6+ dependents: {dependents:?}",
        g.len(),
        g.declared_count(),
        g.max_depth()
    );
}
