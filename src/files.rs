//! Finding skeleton and coordinate files, and pairing them; reading them; and the one
//! writer and the one folder walker, from `skel-files` (docs/files.md).

use std::path::{Path, PathBuf};

pub use skel_files::{
    check_outputs, real_path, write_atomically, AtomicFile, Found, Problem, Role, Search,
};

pub const SKELETON_EXT: &str = "skel";
pub const COORDS_EXT: &str = "coords";

/// A skeleton to check and the coordinate file that goes with it, if any.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Job {
    pub skeleton: PathBuf,
    pub coords: Option<PathBuf>,
}

/// What [`collect_jobs`] found: the jobs, and the paths that could not be searched (errors)
/// or loops that were not walked (warnings), as [`Problem`]s.
#[derive(Debug, Default)]
pub struct Jobs {
    pub jobs: Vec<Job>,
    pub problems: Vec<Problem>,
}

/// Expands paths (files, or folders searched by the one walker, [`Search`]) into check
/// jobs. A `.coords` file named on its own is checked against the `.skel` beside it; each
/// skeleton is checked once, whatever names lead to it. `-` is standard input.
pub fn collect_jobs(paths: &[PathBuf], coords_override: Option<&Path>) -> Jobs {
    let mut problems = Vec::new();
    let mut named = Vec::new();
    for path in paths {
        if path.extension().and_then(|e| e.to_str()) != Some(COORDS_EXT) {
            named.push(path.clone());
            continue;
        }
        let skel = path.with_extension(SKELETON_EXT);
        if !path.exists() {
            problems.push(Problem::Missing(path.clone()));
        } else if skel.exists() {
            named.push(skel);
        } else {
            problems.push(Problem::Unreadable {
                path: path.clone(),
                error: format!(
                    "it has no skeleton `{}` beside it to be checked against",
                    skel.display()
                ),
            });
        }
    }
    let found = Search {
        extensions: &[SKELETON_EXT],
        ..Search::default()
    }
    .run(&named);
    problems.extend(found.problems);
    let jobs = found
        .files
        .into_iter()
        .map(|skeleton| {
            let coords = match coords_override {
                Some(c) => Some(c.to_path_buf()),
                None => Some(skeleton.with_extension(COORDS_EXT)).filter(|c| c.is_file()),
            };
            Job { skeleton, coords }
        })
        .collect();
    Jobs { jobs, problems }
}

/// Checks that no output is an input or another output ([`check_outputs`]); if one is,
/// prints why to `err` and returns `false`: the command then writes nothing (exit 2).
pub fn outputs_are_safe(inputs: &[Role], outputs: &[Role], err: &mut dyn std::io::Write) -> bool {
    match check_outputs(inputs, outputs) {
        Ok(()) => true,
        Err(message) => {
            let _ = writeln!(err, "error: {message}");
            false
        }
    }
}

/// The files a figure argument reads, for [`check_outputs`]: the `.skel` file and its
/// coordinates (`--coords`, or the `.coords` beside it); none for a bundled figure's name.
pub fn figure_files(figure: &Path, coords: Option<&Path>) -> Vec<(&'static str, PathBuf)> {
    let mut files = Vec::new();
    if figure.exists() {
        files.push(("the figure", figure.to_path_buf()));
        let coords = coords.map_or_else(|| figure.with_extension(COORDS_EXT), Path::to_path_buf);
        files.push(("the figure's coordinates", coords));
    } else if let Some(c) = coords {
        files.push(("the figure's coordinates", c.to_path_buf()));
    }
    files
}

/// Roles for [`check_outputs`] from named paths.
pub fn roles<'a>(files: &'a [(&'a str, PathBuf)]) -> Vec<Role<'a>> {
    files
        .iter()
        .map(|(what, path)| Role::new(what, path))
        .collect()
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
