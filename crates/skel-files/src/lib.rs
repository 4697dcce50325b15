//! How skel's programs meet the file system: the one folder walker ([`Search`]), used by
//! `skelsim check`, `skelfmt` and the language server, and the one writer
//! ([`write_atomically`], [`AtomicFile`]), used by every command that writes a file, with
//! the check that no output is an input or another output ([`check_outputs`]).
//!
//! This crate is the outermost layer's: it does I/O and nothing else. The rules it keeps
//! are the user's documentation too (`docs/files.md`):
//! - a folder is searched as ripgrep searches it: `.gitignore` (in a git repository),
//!   `.ignore` and git's excludes are honoured, hidden files and folders and any folder
//!   named `target` or `node_modules` are skipped, links are followed, and a link back to a
//!   folder being walked is reported, not walked again;
//! - a regular file is replaced atomically (a temporary file beside the real file, renamed
//!   over it) keeping its permissions and owner; a link is followed to the file it names; a
//!   device or a FIFO is written straight into; a read-only file is refused;
//! - an interrupted program (SIGINT, SIGTERM, SIGHUP) removes its temporary files first.

mod interrupt;
mod same;
mod walk;
mod write;

pub use same::{check_outputs, Role};
pub use walk::{Found, Problem, Search};
pub use write::{real_path, write_atomically, AtomicFile};
