//! The check every command makes before it runs: no output is one of its inputs, and no two
//! outputs are one file, whatever names (links, hard links, `./x`) lead to them.

use std::path::{Path, PathBuf};

/// A file a command reads or writes, with what it is to the command, for the message: an
/// input as `Role::new("the script", path)`, an output by its flag, `Role::new("-o", path)`.
#[derive(Clone, Copy, Debug)]
pub struct Role<'a> {
    pub what: &'a str,
    pub path: &'a Path,
}

impl<'a> Role<'a> {
    pub fn new(what: &'a str, path: &'a Path) -> Role<'a> {
        Role { what, path }
    }
}

/// Refuses, with a message naming both files, an output that is an input or another
/// output. Never refused: `-` (standard input or output), and whatever is not a regular
/// file (a device such as `/dev/null`, a FIFO), since writing there destroys nothing; an
/// input path that does not exist is no file (a bundled figure's name).
pub fn check_outputs(inputs: &[Role], outputs: &[Role]) -> Result<(), String> {
    let inputs: Vec<(Role, Key)> = keyed(inputs, false);
    let outputs: Vec<(Role, Key)> = keyed(outputs, true);
    for (k, (output, out_key)) in outputs.iter().enumerate() {
        if let Some((input, _)) = inputs.iter().find(|(_, key)| key.same(out_key)) {
            return Err(format!(
                "the output `{}` ({}) is the same file as {} `{}`: writing it would destroy \
                 {}; choose another output",
                output.path.display(),
                output.what,
                input.what,
                input.path.display(),
                input.what
            ));
        }
        if let Some((earlier, _)) = outputs[..k].iter().find(|(_, key)| key.same(out_key)) {
            return Err(format!(
                "the outputs `{}` ({}) and `{}` ({}) are the same file: one would overwrite \
                 the other; choose another output",
                earlier.path.display(),
                earlier.what,
                output.path.display(),
                output.what
            ));
        }
    }
    Ok(())
}

fn keyed<'a>(roles: &[Role<'a>], outputs: bool) -> Vec<(Role<'a>, Key)> {
    roles
        .iter()
        .filter_map(|role| Some((*role, Key::of(role.path, outputs)?)))
        .collect()
}

/// What makes two paths one file: the same device and inode (a hard link too), or, for an
/// output not written yet, the same absolute path once links are followed.
#[derive(Debug)]
struct Key {
    id: Option<(u64, u64)>,
    path: PathBuf,
}

impl Key {
    /// `None` for what the check leaves alone: `-`, devices and FIFOs, folders, and an
    /// input that does not exist.
    fn of(path: &Path, output: bool) -> Option<Key> {
        if path.as_os_str() == "-" {
            return None;
        }
        let real = crate::real_path(path).ok()?;
        let id = match std::fs::metadata(&real) {
            Ok(m) if m.is_file() => file_id(&m),
            Ok(_) => return None,
            Err(_) if output => None,
            Err(_) => return None,
        };
        Some(Key {
            id,
            path: absolute(&real),
        })
    }

    fn same(&self, other: &Key) -> bool {
        (self.id.is_some() && self.id == other.id) || self.path == other.path
    }
}

#[cfg(unix)]
fn file_id(m: &std::fs::Metadata) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    Some((m.dev(), m.ino()))
}

#[cfg(not(unix))]
fn file_id(_: &std::fs::Metadata) -> Option<(u64, u64)> {
    None
}

/// The path from the root, its folder's links followed where the folder exists (an output
/// may go into a folder still to be made).
fn absolute(path: &Path) -> PathBuf {
    let name = path.file_name();
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    let dir = match parent {
        Some(p) => std::fs::canonicalize(p).ok(),
        None => std::env::current_dir().ok(),
    };
    match (dir, name) {
        (Some(dir), Some(name)) => dir.join(name),
        _ => std::env::current_dir()
            .map(|cwd| cwd.join(path))
            .unwrap_or_else(|_| path.to_path_buf()),
    }
}
