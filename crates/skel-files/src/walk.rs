//! The one folder walker, on ripgrep's `ignore` crate, so that a folder is searched the way
//! ripgrep searches it (see the crate's documentation for the rules).

use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// Folders never searched below a folder given: build output and npm packages, which hold
/// copies (or nothing) of a project's figures. A folder of either name given as a path
/// itself is searched.
pub const SKIPPED_FOLDERS: [&str; 2] = ["target", "node_modules"];

/// What to look for under folders.
#[derive(Clone, Debug)]
pub struct Search<'a> {
    /// File extensions searched for in folders, without the dot (`skel`). A file given as a
    /// path itself is taken whatever its extension.
    pub extensions: &'a [&'a str],
    /// Stop after this many files (a language server's scan of a workspace).
    pub max_files: usize,
}

impl Default for Search<'_> {
    fn default() -> Self {
        Search {
            extensions: &[],
            max_files: usize::MAX,
        }
    }
}

/// The files found, in the order of the paths given and, in a folder, of their names; each
/// file once, under the first name it was found by.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Found {
    pub files: Vec<PathBuf>,
    pub problems: Vec<Problem>,
}

/// A path that could not be searched, or a loop that was not walked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Problem {
    /// A path given that does not exist.
    Missing(PathBuf),
    /// A folder that cannot be read, or a matching file that cannot be looked at (such as a
    /// link to nothing).
    Unreadable { path: PathBuf, error: String },
    /// A link to a folder that is already being walked (`sub/loop -> ..`): not walked
    /// again. A warning, not an error: every file was found once.
    Loop { link: PathBuf, ancestor: PathBuf },
}

impl Problem {
    /// A loop is only a warning: nothing was missed.
    pub fn is_error(&self) -> bool {
        !matches!(self, Problem::Loop { .. })
    }
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Problem::Missing(path) => write!(f, "`{}` does not exist", path.display()),
            Problem::Unreadable { path, error } => {
                write!(f, "cannot read `{}`: {error}", path.display())
            }
            Problem::Loop { link, ancestor } => write!(
                f,
                "`{}` links back to `{}`, which is already being searched: not searched again",
                link.display(),
                ancestor.display()
            ),
        }
    }
}

impl Search<'_> {
    /// Searches `paths`: a file is taken as it is (`-`, standard input, too); a folder is
    /// walked.
    pub fn run(&self, paths: &[PathBuf]) -> Found {
        let mut found = Found::default();
        let mut seen = HashSet::new();
        for path in paths {
            if found.files.len() >= self.max_files {
                break;
            }
            if path.as_os_str() == "-" {
                found.files.push(path.clone());
                continue;
            }
            match std::fs::metadata(path) {
                Ok(m) if m.is_dir() => self.walk(path, &mut found, &mut seen),
                Ok(_) => take(path, &mut found, &mut seen),
                Err(_) if std::fs::symlink_metadata(path).is_ok() => {
                    found.problems.push(Problem::Unreadable {
                        path: path.clone(),
                        error: "it is a link to nothing".to_string(),
                    })
                }
                Err(_) => found.problems.push(Problem::Missing(path.clone())),
            }
        }
        found
    }

    fn walk(&self, root: &Path, found: &mut Found, seen: &mut HashSet<PathBuf>) {
        let walker = ignore::WalkBuilder::new(root)
            .follow_links(true)
            .sort_by_file_name(|a, b| a.cmp(b))
            .filter_entry(|entry| {
                let folder = entry.file_type().is_some_and(|t| t.is_dir());
                let skipped = entry
                    .file_name()
                    .to_str()
                    .is_some_and(|name| SKIPPED_FOLDERS.contains(&name));
                entry.depth() == 0 || !(folder && skipped)
            })
            .build();
        for result in walker {
            if found.files.len() >= self.max_files {
                return;
            }
            match result {
                Ok(entry) if entry.file_type().is_some_and(|t| t.is_file()) => {
                    if self.wanted(entry.path()) {
                        take(entry.path(), found, seen);
                    }
                }
                Ok(_) => {}
                Err(error) => self.problem(error, found),
            }
        }
    }

    fn wanted(&self, path: &Path) -> bool {
        path.extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| self.extensions.contains(&e))
    }

    /// Records a walk error: a loop always; an unreadable path if it is a folder or a file
    /// that would have been taken.
    fn problem(&self, error: ignore::Error, found: &mut Found) {
        let (path, error) = unwrap(error);
        match error {
            ignore::Error::Loop { ancestor, child } => found.problems.push(Problem::Loop {
                link: child,
                ancestor,
            }),
            error => {
                let Some(path) = path else { return };
                if self.wanted(&path) || path.is_dir() {
                    found.problems.push(Problem::Unreadable {
                        path,
                        error: error.to_string(),
                    });
                }
            }
        }
    }
}

/// A walk error without the layers that say where it happened: the path, and the error.
fn unwrap(error: ignore::Error) -> (Option<PathBuf>, ignore::Error) {
    let mut path = None;
    let mut error = error;
    loop {
        error = match error {
            ignore::Error::WithPath { path: p, err } => {
                path.get_or_insert(p);
                *err
            }
            ignore::Error::WithDepth { err, .. } | ignore::Error::WithLineNumber { err, .. } => {
                *err
            }
            other => return (path, other),
        };
    }
}

/// Takes a file once, whatever names lead to it (links, `./x` and `x`).
fn take(path: &Path, found: &mut Found, seen: &mut HashSet<PathBuf>) {
    let key = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    if seen.insert(key) {
        found.files.push(path.to_path_buf());
    }
}
