//! `skelfmt`: format files in place (atomically), check, diff, or filter standard input.

use crate::exit;
use skel_fmt::{FileKind, FormatError, FormatOptions};
use skel_report::{Format, SourceMap};
use std::io::Write;
use std::path::{Path, PathBuf};

pub use skel_fmt::config::{find_config, CONFIG_FILE};

/// Options given on the command line; each overrides the configuration file.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    pub width: Option<usize>,
    pub indent: Option<usize>,
    pub no_align: bool,
    /// Use this configuration file instead of searching.
    pub config: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Rewrite files that change.
    Write,
    /// Write nothing; list files that would change.
    Check,
    /// Write nothing; print a unified diff.
    Diff,
}

#[derive(Clone, Debug)]
pub struct FmtOptions {
    pub paths: Vec<PathBuf>,
    pub mode: Mode,
    pub overrides: Overrides,
    /// For `-`: the path that decides the file kind, the configuration and messages.
    pub stdin_filepath: Option<PathBuf>,
    pub message_format: Format,
}

/// The options for a file: its configuration file, then the command line's overrides.
pub fn options_for(file: &Path, overrides: &Overrides) -> Result<FormatOptions, String> {
    let config = match &overrides.config {
        Some(c) => Some(c.clone()),
        None => find_config(file.parent().unwrap_or(Path::new("."))),
    };
    let mut options = match config {
        Some(path) => skel_fmt::config::read_config(&path)?,
        None => FormatOptions::default(),
    };
    if let Some(w) = overrides.width {
        options.width = w;
    }
    if let Some(i) = overrides.indent {
        options.indent = i;
    }
    if overrides.no_align {
        options.align = false;
    }
    options.validate()?;
    Ok(options)
}

/// Every `.skel` and `.coords` file under the paths, by the one folder walker (docs/files.md).
fn collect(paths: &[PathBuf]) -> crate::files::Found {
    crate::files::Search {
        extensions: &[crate::files::SKELETON_EXT, crate::files::COORDS_EXT],
        ..crate::files::Search::default()
    }
    .run(paths)
}

struct Outcome {
    changed: usize,
    unchanged: usize,
    failed: usize,
}

/// Runs `skelfmt` and returns the exit code: 0 done (or nothing to change), 1 with `--check`
/// or `--diff` when something would change, 2 when a file has syntax errors or cannot be
/// read or written (the other files are still formatted).
pub fn run(
    options: &FmtOptions,
    stdin: &mut dyn std::io::Read,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> i32 {
    let mut outcome = Outcome {
        changed: 0,
        unchanged: 0,
        failed: 0,
    };
    let stdin_mode = options.paths.len() == 1 && options.paths[0].as_os_str() == "-";
    if stdin_mode {
        let name = options
            .stdin_filepath
            .clone()
            .unwrap_or_else(|| PathBuf::from("<stdin>.skel"));
        let mut bytes = Vec::new();
        if let Err(e) = stdin.read_to_end(&mut bytes) {
            let _ = writeln!(err, "error[E0901]: cannot read standard input: {e}");
            return exit::USAGE_OR_IO;
        }
        match format_one(&name, &bytes, options, err) {
            Some(formatted) => {
                let original = String::from_utf8_lossy(&bytes);
                match options.mode {
                    Mode::Write => {
                        let _ = out.write_all(formatted.as_bytes());
                    }
                    Mode::Check if formatted != original => {
                        let _ = writeln!(out, "{}", name.display());
                        return exit::PROBLEMS;
                    }
                    Mode::Diff if formatted != original => {
                        let _ = out.write_all(diff(&name, &original, &formatted).as_bytes());
                        return exit::PROBLEMS;
                    }
                    _ => {}
                }
                return exit::OK;
            }
            None => {
                // Syntax errors: echo the input unchanged so a filter never eats a file.
                if options.mode == Mode::Write {
                    let _ = out.write_all(&bytes);
                }
                return exit::USAGE_OR_IO;
            }
        }
    }
    if options.paths.iter().any(|p| p.as_os_str() == "-") {
        let _ = writeln!(
            err,
            "error: `-` (standard input) cannot be combined with other paths"
        );
        return exit::USAGE_OR_IO;
    }
    let found = collect(&options.paths);
    crate::check::report_problems(&found.problems, err);
    outcome.failed += found.problems.iter().filter(|p| p.is_error()).count();
    let files = found.files;
    for file in files {
        let bytes = match std::fs::read(&file) {
            Ok(b) => b,
            Err(e) => {
                let _ = writeln!(err, "error[E0901]: cannot read `{}`: {e}", file.display());
                outcome.failed += 1;
                continue;
            }
        };
        let Some(formatted) = format_one(&file, &bytes, options, err) else {
            outcome.failed += 1;
            continue;
        };
        if formatted.as_bytes() == bytes.as_slice() {
            outcome.unchanged += 1;
            continue;
        }
        outcome.changed += 1;
        match options.mode {
            Mode::Check => {
                let _ = writeln!(out, "{}", file.display());
            }
            Mode::Diff => {
                let original = String::from_utf8_lossy(&bytes);
                let _ = out.write_all(diff(&file, &original, &formatted).as_bytes());
            }
            Mode::Write => {
                if let Err(e) = crate::files::write_atomically(&file, formatted.as_bytes()) {
                    let _ = writeln!(
                        err,
                        "error[E0901]: cannot write `{}`: {e}; it was left unchanged",
                        file.display()
                    );
                    outcome.changed -= 1;
                    outcome.failed += 1;
                }
            }
        }
    }
    let verb = match options.mode {
        Mode::Write => "formatted",
        Mode::Check | Mode::Diff => "would format",
    };
    let _ = writeln!(
        err,
        "{verb} {} file{}, {} unchanged{}",
        outcome.changed,
        if outcome.changed == 1 { "" } else { "s" },
        outcome.unchanged,
        if outcome.failed > 0 {
            format!(", {} with errors", outcome.failed)
        } else {
            String::new()
        }
    );
    if outcome.failed > 0 {
        exit::USAGE_OR_IO
    } else if outcome.changed > 0 && options.mode != Mode::Write {
        exit::PROBLEMS
    } else {
        exit::OK
    }
}

/// Formats one file's bytes, printing its problems to `err`; `None` when it must be left as
/// it is.
fn format_one(
    path: &Path,
    bytes: &[u8],
    options: &FmtOptions,
    err: &mut dyn Write,
) -> Option<String> {
    let format_options = match options_for(path, &options.overrides) {
        Ok(o) => o,
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            return None;
        }
    };
    let name = path.display().to_string();
    let mut map = SourceMap::new();
    let file = map.next_id();
    let (text, decode_errors) = skel_syntax::decode(bytes, file);
    map.add(name.clone(), text.as_ref());
    if !decode_errors.is_empty() {
        let _ = err.write_all(
            skel_report::render(&decode_errors, &map, options.message_format).as_bytes(),
        );
        return None;
    }
    match skel_fmt::format(&text, FileKind::from_path(path), &format_options) {
        Ok(formatted) => Some(formatted),
        Err(FormatError::Syntax(diagnostics)) => {
            let _ = err.write_all(
                skel_report::render(&diagnostics, &map, options.message_format).as_bytes(),
            );
            let _ = writeln!(err, "`{name}` has syntax errors: not formatted");
            None
        }
        Err(FormatError::Internal(why)) => {
            let _ = writeln!(
                err,
                "error: skelfmt could not format `{name}` ({why}); it was left unchanged. This is a bug: please report it with the file."
            );
            None
        }
    }
}

fn diff(path: &Path, old: &str, new: &str) -> String {
    let name = path.display().to_string();
    similar::TextDiff::from_lines(old, new)
        .unified_diff()
        .context_radius(3)
        .header(&name, &name)
        .to_string()
}
