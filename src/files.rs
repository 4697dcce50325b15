//! Finding skeleton and coordinate files, and pairing them.

use std::path::{Path, PathBuf};

pub const SKELETON_EXT: &str = "skel";
pub const COORDS_EXT: &str = "coords";

/// A skeleton to check and the coordinate file that goes with it, if any.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Job {
    pub skeleton: PathBuf,
    pub coords: Option<PathBuf>,
}

/// Expands paths (files or folders, searched recursively in name order) into check jobs.
/// A `.coords` file named on its own is checked against the `.skel` beside it; each skeleton
/// is checked once. Paths that do not exist are returned as errors.
pub fn collect_jobs(paths: &[PathBuf], coords_override: Option<&Path>) -> (Vec<Job>, Vec<String>) {
    let mut skeletons = Vec::new();
    let mut errors = Vec::new();
    for path in paths {
        if path.is_dir() {
            walk(path, &mut skeletons, &mut errors);
        } else if path.exists() || path.as_os_str() == "-" {
            match path.extension().and_then(|e| e.to_str()) {
                Some(COORDS_EXT) => {
                    let skel = path.with_extension(SKELETON_EXT);
                    if skel.exists() {
                        skeletons.push(skel);
                    } else {
                        errors.push(format!(
                            "`{}` has no skeleton `{}` beside it to be checked against",
                            path.display(),
                            skel.display()
                        ));
                    }
                }
                _ => skeletons.push(path.clone()),
            }
        } else {
            errors.push(format!("`{}` does not exist", path.display()));
        }
    }
    let mut seen = std::collections::HashSet::new();
    skeletons.retain(|p| seen.insert(p.clone()));
    let jobs = skeletons
        .into_iter()
        .map(|skeleton| {
            let coords = match coords_override {
                Some(c) => Some(c.to_path_buf()),
                None => Some(skeleton.with_extension(COORDS_EXT)).filter(|c| c.is_file()),
            };
            Job { skeleton, coords }
        })
        .collect();
    (jobs, errors)
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>, errors: &mut Vec<String>) {
    // An explicit stack: folder depth is the user's, not ours to recurse on.
    let mut stack = vec![dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let entries = match std::fs::read_dir(&dir) {
            Ok(e) => e,
            Err(e) => {
                errors.push(format!("cannot read folder `{}`: {e}", dir.display()));
                continue;
            }
        };
        let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        paths.sort();
        let mut subdirs = Vec::new();
        for path in paths {
            if path.is_dir() {
                subdirs.push(path);
            } else if path.extension().and_then(|e| e.to_str()) == Some(SKELETON_EXT) {
                out.push(path);
            }
        }
        stack.extend(subdirs.into_iter().rev());
    }
}

/// Reads a file's bytes; `-` is standard input.
pub fn read(path: &Path) -> std::io::Result<Vec<u8>> {
    if path.as_os_str() == "-" {
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin(), &mut bytes)?;
        Ok(bytes)
    } else {
        std::fs::read(path)
    }
}

/// A file written atomically: the bytes go to a temporary file in the same folder, which
/// [`AtomicFile::commit`] flushes to disk and renames over the target. A crash, a full disk
/// or an error before the commit leaves the target as it was (or absent), never half
/// written; dropped uncommitted, the temporary file is removed.
pub struct AtomicFile {
    tmp: tempfile::NamedTempFile,
    path: PathBuf,
}

impl AtomicFile {
    pub fn create(path: &Path) -> std::io::Result<AtomicFile> {
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let tmp = tempfile::Builder::new()
            .prefix(".skel-")
            .suffix(".tmp")
            .tempfile_in(dir)?;
        Ok(AtomicFile {
            tmp,
            path: path.to_path_buf(),
        })
    }

    /// Renames the written file over the target, with the given permissions (by default,
    /// the temporary file's: readable and writable by the user only, as `tempfile` makes it,
    /// widened to the usual 0644 where that means anything).
    pub fn commit(self, permissions: Option<std::fs::Permissions>) -> std::io::Result<()> {
        use std::io::Write;
        let mut tmp = self.tmp;
        tmp.flush()?;
        tmp.as_file().sync_all()?;
        let permissions = match permissions {
            Some(p) => p,
            None => default_permissions(tmp.path())?,
        };
        std::fs::set_permissions(tmp.path(), permissions)?;
        tmp.persist(&self.path).map_err(|e| e.error)?;
        Ok(())
    }
}

/// Writes `bytes` to `path` through an [`AtomicFile`]: the whole file or nothing.
pub fn write_atomically(
    path: &Path,
    bytes: &[u8],
    permissions: Option<std::fs::Permissions>,
) -> std::io::Result<()> {
    use std::io::Write;
    let mut file = AtomicFile::create(path)?;
    file.write_all(bytes)?;
    file.commit(permissions)
}

#[cfg(unix)]
fn default_permissions(_: &Path) -> std::io::Result<std::fs::Permissions> {
    use std::os::unix::fs::PermissionsExt;
    Ok(std::fs::Permissions::from_mode(0o644))
}

#[cfg(not(unix))]
fn default_permissions(path: &Path) -> std::io::Result<std::fs::Permissions> {
    Ok(std::fs::metadata(path)?.permissions())
}

impl std::io::Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.tmp.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.tmp.flush()
    }
}
