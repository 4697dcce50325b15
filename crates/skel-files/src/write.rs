//! The one writer. A regular file is written atomically: the bytes go to a temporary file
//! beside the real file (a link is followed to it first), which is flushed to disk, given
//! the old file's permissions and owner, and renamed over it; a crash, a full disk, an
//! interruption or an error before the commit leaves the old file as it was (or no file),
//! never half written. What is not a regular file (a device such as `/dev/null`, a FIFO) is
//! written straight into: replacing it would destroy it. A read-only file is refused.
//!
//! Error messages never name the temporary file: callers name the output the user gave.

use std::fs::{File, Metadata, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Links followed before giving up, as the kernel's own limit (`ELOOP`).
const MAX_LINKS: usize = 40;

/// The file a path names once links are followed: the path itself unless it is a symbolic
/// link, else the link's target (relative targets from the link's folder), and so on. A
/// link whose target does not exist resolves to that target, which writing then creates,
/// as the shell's `>` does.
pub fn real_path(path: &Path) -> io::Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = std::fs::read_link(&current)?;
                current = match current.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            Ok(_) => return Ok(current),
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(current),
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::other(format!(
        "more than {MAX_LINKS} symbolic links in a row (a loop?)"
    )))
}

/// A file being written: see the module's documentation. Dropped without
/// [`AtomicFile::commit`], a regular file's temporary file is removed and the target is
/// untouched (what was written into a device or FIFO is written already).
pub struct AtomicFile {
    /// `None` only once committed.
    inner: Option<Inner>,
}

enum Inner {
    /// A regular file (or a new one): a temporary file beside it, renamed over it at the
    /// commit.
    Replace {
        tmp: tempfile::NamedTempFile,
        real: PathBuf,
        /// The file replaced, whose permissions and owner the new one keeps (boxed: a
        /// `Metadata` is large, and one per output is nothing).
        old: Option<Box<Metadata>>,
    },
    /// A device, a FIFO: written straight into.
    Direct(File),
}

impl AtomicFile {
    /// Starts writing `path`. Fails, changing nothing, for a folder, a read-only file or
    /// one that cannot be opened for writing.
    pub fn create(path: &Path) -> io::Result<AtomicFile> {
        let real = real_path(path)?;
        let old = match std::fs::metadata(&real) {
            Ok(m) => Some(Box::new(m)),
            Err(e) if e.kind() == io::ErrorKind::NotFound => None,
            Err(e) => return Err(e),
        };
        if let Some(m) = &old {
            if m.is_dir() {
                return Err(io::Error::new(
                    io::ErrorKind::IsADirectory,
                    "it is a folder",
                ));
            }
            if !m.is_file() {
                let file = OpenOptions::new().write(true).open(&real)?;
                return Ok(AtomicFile {
                    inner: Some(Inner::Direct(file)),
                });
            }
            if m.permissions().readonly() {
                return Err(io::Error::new(
                    io::ErrorKind::PermissionDenied,
                    "the file is read-only",
                ));
            }
            // Replacing needs only the folder's permission; refuse a file the user may not
            // write, as writing it in place would be refused. Opening changes nothing.
            OpenOptions::new().write(true).open(&real)?;
        }
        let dir = real
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let tmp =
            crate::interrupt::create_registered(|| temporary_file_in(dir)).map_err(without_path)?;
        Ok(AtomicFile {
            inner: Some(Inner::Replace { tmp, real, old }),
        })
    }

    /// Finishes the write: for a regular file, flushes the temporary file to disk, gives it
    /// the old file's permissions and owner, and renames it over the real file.
    pub fn commit(mut self) -> io::Result<()> {
        match self.inner.take() {
            None => Ok(()),
            Some(Inner::Direct(mut file)) => file.flush(),
            Some(Inner::Replace { tmp, real, old }) => {
                let tmp_path = tmp.path().to_path_buf();
                let result = replace(tmp, &real, old.as_deref());
                crate::interrupt::unregister(&tmp_path);
                result
            }
        }
    }
}

/// Commits a temporary file over `real`, keeping `old`'s permissions and owner.
fn replace(
    mut tmp: tempfile::NamedTempFile,
    real: &Path,
    old: Option<&Metadata>,
) -> io::Result<()> {
    tmp.flush()?;
    if let Some(old) = old {
        tmp.as_file().set_permissions(old.permissions())?;
        keep_owner(tmp.as_file(), old)?;
    }
    tmp.as_file().sync_all()?;
    // Between `create` and now the path may have become something else: never rename over
    // anything but a regular file (or nothing).
    match std::fs::symlink_metadata(real) {
        Ok(m) if !m.is_file() => {
            return Err(io::Error::other(
                "it stopped being a regular file while it was being written; it was left as it is",
            ))
        }
        _ => {}
    }
    tmp.persist(real).map_err(|e| without_path(e.error))?;
    // The rename itself is durable once the folder is: a crash right after still finds the
    // new file. A folder that cannot be synced (some file systems) is no error.
    if let Some(dir) = real.parent().filter(|d| !d.as_os_str().is_empty()) {
        if let Ok(dir) = File::open(dir) {
            let _ = dir.sync_all();
        }
    }
    Ok(())
}

/// A temporary file in `dir`: hidden, and created with mode 0666 less the umask (as any new
/// file), which `tempfile`'s default 0600 is not.
fn temporary_file_in(dir: &Path) -> io::Result<tempfile::NamedTempFile> {
    let mut builder = tempfile::Builder::new();
    builder.prefix(".skel-").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    builder.tempfile_in(dir)
}

/// Gives `file` the owner and group of `old`, if they differ from its own. Only the owner
/// of a file (for its group) or root can; a file that cannot keep its owner is not
/// replaced.
#[cfg(unix)]
fn keep_owner(file: &File, old: &Metadata) -> io::Result<()> {
    use std::os::unix::fs::MetadataExt;
    let new = file.metadata()?;
    if (new.uid(), new.gid()) == (old.uid(), old.gid()) {
        return Ok(());
    }
    std::os::unix::fs::fchown(file, Some(old.uid()), Some(old.gid())).map_err(|e| {
        io::Error::new(
            e.kind(),
            format!(
                "cannot keep its owner and group (uid {}, gid {}): {}",
                old.uid(),
                old.gid(),
                without_path(e)
            ),
        )
    })
}

#[cfg(not(unix))]
fn keep_owner(_: &File, _: &Metadata) -> io::Result<()> {
    Ok(())
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(Inner::Replace { tmp, .. }) = &self.inner {
            // `NamedTempFile` removes the file itself when dropped.
            crate::interrupt::unregister(tmp.path());
        }
    }
}

impl AtomicFile {
    fn file(&mut self) -> &mut File {
        match self.inner.as_mut() {
            Some(Inner::Replace { tmp, .. }) => tmp.as_file_mut(),
            Some(Inner::Direct(file)) => file,
            None => unreachable!("an AtomicFile is consumed by its commit"),
        }
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.file().write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.file().write_all(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.file().flush()
    }
}

/// Writes `bytes` to `path` through an [`AtomicFile`]: the whole file or nothing.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(bytes)?;
    file.commit()
}

/// The error without the temporary file's path, which `tempfile` appends to its messages
/// (`… at path "/dir/.skel-XXXXXX.tmp"`): the user named the output, not our temporary file.
fn without_path(e: io::Error) -> io::Error {
    if e.get_ref().is_none() {
        return e;
    }
    let text = e.to_string();
    match text.rfind(" at path ") {
        Some(end) => io::Error::new(e.kind(), text[..end].to_string()),
        None => e,
    }
}
