//! `skel-lsp`: the skel language server, over stdio. Editors start it; see editors/.

// A program: it prints and exits with a status (the libraries may not; Cargo.toml's lints).
#![allow(clippy::print_stdout, clippy::print_stderr, clippy::exit)]

fn main() {
    if std::env::args().any(|a| a == "--version" || a == "-V") {
        println!("skel-lsp {}", env!("CARGO_PKG_VERSION"));
        return;
    }
    if std::env::args().any(|a| a == "--help" || a == "-h") {
        println!("skel-lsp: the skel language server. It speaks the Language Server Protocol on standard input and output; start it from your editor (see editors/ in the skel repository).");
        return;
    }
    match skel_lsp::run_stdio() {
        // Exit at once: work still running on the blocking pool (an analysis of a large file)
        // must not keep an orphaned server alive once its editor is gone.
        Ok(code) => std::process::exit(code),
        Err(e) => {
            eprintln!("skel-lsp: cannot start the runtime: {e}");
            std::process::exit(2);
        }
    }
}
