//! Compiles the three tree-sitter grammars of `editors/tree-sitter/` (their generated
//! `parser.c`, which is committed, and their `scanner.c`) into this crate.

use std::path::PathBuf;

const GRAMMARS: &[&str] = &["skel", "coords", "moves"];

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"))
        .join("../../editors/tree-sitter");
    println!("cargo:rerun-if-changed={}", root.join("common").display());
    for grammar in GRAMMARS {
        let src = root.join(grammar).join("src");
        // The generated parser as tree-sitter's own build compiles it; the hand-written
        // scanner with every warning, which cargo shows.
        cc::Build::new()
            .std("c11")
            .include(&src)
            .warnings(false)
            .file(src.join("parser.c"))
            .compile(&format!("tree-sitter-{grammar}-parser"));
        cc::Build::new()
            .std("c11")
            .include(&src)
            .warnings(true)
            .extra_warnings(true)
            .file(src.join("scanner.c"))
            .compile(&format!("tree-sitter-{grammar}-scanner"));
        for file in ["parser.c", "scanner.c", "tree_sitter/parser.h"] {
            println!("cargo:rerun-if-changed={}", src.join(file).display());
        }
    }
    for file in ["scanner.h", "unicode.h"] {
        println!(
            "cargo:rerun-if-changed={}",
            root.join("common").join(file).display()
        );
    }
}
