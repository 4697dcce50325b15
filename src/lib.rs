//! The command-line programs' shared code: finding files, reading them into a
//! [`SourceMap`](skel_report::SourceMap), writing them atomically, and `skelsim`'s
//! subcommands (`check`, `run`, `repl`, `walk`, `render`, `play`, `import`, `export`) and
//! `skelfmt`, a module each. The binaries in `src/bin/` are thin wrappers around it.
//!
//! This is the one layer that speaks to a terminal: the libraries in `crates/` return data
//! and diagnostics and never print or exit (the workspace's lints deny it there), and the
//! programs decide what reaches standard output and error, and with which exit status.
#![allow(clippy::print_stdout, clippy::print_stderr, clippy::exit)]

pub mod analyze;
pub mod check;
pub mod export;
pub mod files;
pub mod fmt;
pub mod import;
pub mod play;
pub mod progress;
pub mod render;
pub mod repl;
pub mod sim;
pub mod walk;

/// The bundled figures, embedded so that `skelsim check` with no paths has something to check
/// on a fresh machine (and so the binary works outside the repository). The table lives in
/// `skel-model`, so that the language server can use it too.
pub use skel_model::bundled::FIGURES as BUNDLED;

/// Parses a program's arguments with clap; on an error prints clap's message and exits with
/// [`exit::USAGE_OR_IO`] (`--help` and `--version` exit with [`exit::OK`]).
pub fn parse_args<C: clap::Parser>(args: impl IntoIterator<Item = std::ffi::OsString>) -> C {
    match C::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() {
                exit::USAGE_OR_IO
            } else {
                exit::OK
            };
            let _ = e.print();
            std::process::exit(code);
        }
    }
}

/// Exit codes, the same for every skel program.
pub mod exit {
    /// No errors (and, with `--deny-warnings`, no warnings).
    pub const OK: i32 = 0;
    /// The files have errors.
    pub const PROBLEMS: i32 = 1;
    /// Bad usage, or a file could not be read.
    pub const USAGE_OR_IO: i32 = 2;
}
