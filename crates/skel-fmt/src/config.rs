//! Finding and reading `skelfmt.toml`: the one place that decides a file's options, shared by
//! `skelfmt` and the language server so that they always agree (an editor's indentation guess
//! never enters; docs/formatting.md).
//!
//! This is the library's only I/O: one lookup up the folders and one small read, kept here
//! rather than copied into each program.

use crate::FormatOptions;
use std::path::{Path, PathBuf};

/// The configuration file looked for in a file's folder and every folder above it.
pub const CONFIG_FILE: &str = "skelfmt.toml";

/// Finds `skelfmt.toml` in `start` or the nearest folder above it (a relative `start` is
/// taken from the current folder).
pub fn find_config(start: &Path) -> Option<PathBuf> {
    let start = if start.is_absolute() {
        start.to_path_buf()
    } else {
        std::env::current_dir().ok()?.join(start)
    };
    start
        .ancestors()
        .map(|dir| dir.join(CONFIG_FILE))
        .find(|c| c.is_file())
}

/// Reads a configuration file; the error names the file.
pub fn read_config(path: &Path) -> Result<FormatOptions, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
    FormatOptions::from_toml(&text).map_err(|e| format!("in `{}`: {e}", path.display()))
}

/// The options for a file: from the `skelfmt.toml` nearest to it, else the defaults.
pub fn options_for_file(file: &Path) -> Result<FormatOptions, String> {
    match find_config(file.parent().unwrap_or(Path::new("."))) {
        Some(path) => read_config(&path),
        None => Ok(FormatOptions::default()),
    }
}
