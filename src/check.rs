//! `skelsim check`: validate skeletons and their coordinate files, reporting every problem.

use crate::exit;
use crate::files::{collect_jobs, read, Job, Jobs, Problem};
use skel_diagnostics::{count, Code, Diagnostic, Severity};
use skel_model::Checked;
use skel_report::{Format, SourceMap};
use std::io::Write;
use std::path::PathBuf;

/// Which tree `--tree` prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TreeKind {
    Joint,
    Binary,
}

#[derive(Clone, Debug)]
pub struct CheckOptions {
    pub paths: Vec<PathBuf>,
    pub coords: Option<PathBuf>,
    pub format: Format,
    pub deny_warnings: bool,
    pub tree: Option<TreeKind>,
}

/// The outcome of checking one skeleton.
pub struct Report {
    pub name: String,
    pub checked: Checked,
}

/// Checks one skeleton text, with its coordinates if given, registering both in `map`.
pub fn check_texts(
    map: &mut SourceMap,
    skel_name: &str,
    skel_bytes: &[u8],
    coords: Option<(&str, &[u8])>,
) -> Checked {
    let skel_file = map.next_id();
    let (text, mut decode_diags) = skel_syntax::decode(skel_bytes, skel_file);
    let id = map.add(skel_name, text.as_ref());
    debug_assert_eq!(id, skel_file);
    let mut checked = skel_model::check_skeleton(&text, skel_file);
    checked.diagnostics.append(&mut decode_diags);
    if let Some((coords_name, coords_bytes)) = coords {
        let coords_file = map.next_id();
        let (ctext, mut cdiags) = skel_syntax::decode(coords_bytes, coords_file);
        map.add(coords_name, ctext.as_ref());
        skel_model::apply_coords_text(&mut checked, &ctext, coords_file);
        checked.diagnostics.append(&mut cdiags);
    }
    skel_diagnostics::sort_diagnostics(&mut checked.diagnostics);
    checked
}

/// Runs `skelsim check` and returns the exit code. The trees `--tree` asks for go to `out`;
/// every diagnostic (in any `--message-format`) and the summary go to `err`, as in every
/// other command (docs/diagnostics.md, "Which stream").
pub fn run(options: &CheckOptions, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let mut map = SourceMap::new();
    let mut reports = Vec::new();
    // Files that cannot be read (E0901): diagnostics like the others, in every format.
    let mut file_errors: Vec<Diagnostic> = Vec::new();
    if options.paths.is_empty() {
        if options.coords.is_some() {
            let _ = writeln!(err, "error: --coords needs the skeleton it belongs to");
            return exit::USAGE_OR_IO;
        }
        for (name, skel, coords) in crate::BUNDLED {
            let skel_name = format!("<bundled>/{name}.skel");
            let coords_name = format!("<bundled>/{name}.coords");
            let checked = check_texts(
                &mut map,
                &skel_name,
                skel.as_bytes(),
                Some((&coords_name, coords.as_bytes())),
            );
            reports.push(Report {
                name: skel_name,
                checked,
            });
        }
    } else {
        let Jobs { jobs, problems } = collect_jobs(&options.paths, options.coords.as_deref());
        // A folder with nothing to check is most likely the wrong folder: a warning (W0903),
        // so that `--deny-warnings` makes it fail.
        if jobs.is_empty() && problems.iter().all(|p| !p.is_error()) {
            for folder in options.paths.iter().filter(|p| p.is_dir()) {
                let name = folder.display().to_string();
                let message = format!("`{name}` holds no skeleton (.skel file) to check");
                file_errors.push(map.whole_file(name, Code::NothingToCheck, message));
            }
        }
        for problem in &problems {
            match problem {
                Problem::Missing(path) | Problem::Unreadable { path, .. } => file_errors
                    .push(map.file_error(path.display().to_string(), problem.to_string())),
                Problem::Loop { .. } => {
                    let _ = writeln!(err, "warning: {problem}");
                }
            }
        }
        if options.coords.is_some() && jobs.len() > 1 {
            let _ = writeln!(
                err,
                "error: --coords applies to one skeleton, but {} were given",
                jobs.len()
            );
            return exit::USAGE_OR_IO;
        }
        for Job { skeleton, coords } in jobs {
            let skel_bytes = match read(&skeleton) {
                Ok(b) => b,
                Err(e) => {
                    let name = skeleton.display().to_string();
                    let message = format!("cannot read `{name}`: {e}");
                    file_errors.push(map.file_error(name, message));
                    continue;
                }
            };
            let coords_bytes = match &coords {
                Some(c) => match read(c) {
                    Ok(b) => Some((c.display().to_string(), b)),
                    Err(e) => {
                        let name = c.display().to_string();
                        let message = format!("cannot read `{name}`: {e}");
                        file_errors.push(map.file_error(name, message));
                        None
                    }
                },
                None => None,
            };
            let name = skeleton.display().to_string();
            let checked = check_texts(
                &mut map,
                &name,
                &skel_bytes,
                coords_bytes
                    .as_ref()
                    .map(|(n, b)| (n.as_str(), b.as_slice())),
            );
            reports.push(Report { name, checked });
        }
    }

    if let Some(kind) = options.tree {
        for report in &reports {
            let tree = match kind {
                TreeKind::Joint => skel_model::display::joint_tree(&report.checked.figure),
                TreeKind::Binary => skel_model::display::binary_tree(&report.checked.figure),
            };
            let _ = writeln!(out, "{}:", report.name);
            let _ = out.write_all(tree.as_bytes());
        }
    }

    let io_failed = file_errors.iter().any(Diagnostic::is_error);
    let mut all: Vec<Diagnostic> = file_errors;
    all.extend(
        reports
            .iter()
            .flat_map(|r| r.checked.diagnostics.iter().cloned()),
    );
    if options.deny_warnings {
        for d in &mut all {
            d.severity = Severity::Error;
        }
    }
    let errors = all.iter().filter(|d| d.severity == Severity::Error).count();
    let warnings = all.len() - errors;
    let _ = err.write_all(skel_report::render(&all, &map, options.format).as_bytes());
    if let Format::Human { .. } = options.format {
        let _ = writeln!(
            err,
            "checked {}: {}, {}",
            count(reports.len(), "skeleton"),
            count(errors, "error"),
            count(warnings, "warning")
        );
    }
    if io_failed {
        exit::USAGE_OR_IO
    } else if errors > 0 {
        exit::PROBLEMS
    } else {
        exit::OK
    }
}

/// Prints what the folder walk could not search (errors) or would not walk again (loops, a
/// warning); `true` if any is an error.
pub fn report_problems(problems: &[Problem], err: &mut dyn Write) -> bool {
    for problem in problems {
        let _ = if problem.is_error() {
            writeln!(err, "error[E0901]: {problem}")
        } else {
            writeln!(err, "warning: {problem}")
        };
    }
    problems.iter().any(Problem::is_error)
}
