//! `skelfmt`: the canonical formatter of skeleton (`.skel`) and coordinate (`.coords`) files.

// A program: it prints and exits with a status (the libraries may not; Cargo.toml's lints).
#![allow(clippy::print_stdout, clippy::print_stderr, clippy::exit)]

use clap::Parser;
use skel::fmt::{FmtOptions, Mode, Overrides};
use skel_report::Format;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "skelfmt",
    version,
    about = "Format skeleton and coordinate files canonically, keeping every comment",
    long_about = "Format skeleton (.skel) and coordinate (.coords) files in place, canonically, keeping every comment. \
Only files that change are rewritten, atomically. A file with syntax errors is left untouched and its diagnostics are printed.\n\n\
Options come from skelfmt.toml in the file's folder or the nearest folder above it (keys: width, indent, align), \
then from the flags below.\n\nExit status: 0 done, 1 with --check or --diff when a file would change, 2 syntax errors or I/O problems."
)]
struct Cli {
    /// Files or folders (searched for .skel and .coords files as ripgrep searches: .gitignore
    /// honoured, hidden files, target/ and node_modules/ skipped); `-` reads standard input and
    /// writes the result to standard output.
    #[arg(required = true)]
    paths: Vec<PathBuf>,
    /// Write nothing; list the files that would change and exit 1 if any would.
    #[arg(long, conflicts_with = "diff")]
    check: bool,
    /// Write nothing; print a unified diff of what would change and exit 1 if anything would.
    #[arg(long)]
    diff: bool,
    /// With `-`: the file's path, for its kind (.coords or .skel), configuration and messages.
    #[arg(long, value_name = "PATH")]
    stdin_filepath: Option<PathBuf>,
    /// Maximum line width (default 80).
    #[arg(long, value_name = "N")]
    width: Option<usize>,
    /// Spaces per nesting level (default 2).
    #[arg(long, value_name = "N")]
    indent: Option<usize>,
    /// Do not align the columns of consecutive declarations and coordinate lines.
    #[arg(long)]
    no_align: bool,
    /// Use this configuration file instead of looking for skelfmt.toml.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// How to print diagnostics of files with syntax errors.
    #[arg(long, value_name = "FORMAT", default_value = "human", value_parser = ["human", "short", "json"])]
    message_format: String,
}

fn main() {
    let cli: Cli = skel::parse_args(std::env::args_os());
    let options = FmtOptions {
        paths: cli.paths,
        mode: if cli.check {
            Mode::Check
        } else if cli.diff {
            Mode::Diff
        } else {
            Mode::Write
        },
        overrides: Overrides {
            width: cli.width,
            indent: cli.indent,
            no_align: cli.no_align,
            config: cli.config,
        },
        stdin_filepath: cli.stdin_filepath,
        message_format: match cli.message_format.as_str() {
            "short" => Format::Short,
            "json" => Format::Json,
            _ => Format::Human { color: false },
        },
    };
    let code = skel::fmt::run(
        &options,
        &mut std::io::stdin().lock(),
        &mut std::io::stdout().lock(),
        &mut std::io::stderr().lock(),
    );
    std::process::exit(code);
}
