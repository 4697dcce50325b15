//! Temporary files removed when the program is interrupted: every live [`AtomicFile`]'s
//! temporary path is registered here, and the first registration starts a thread that waits
//! for SIGINT, SIGTERM or SIGHUP, removes every registered file, and then lets the signal do
//! what it does by default (so the exit status still says which signal ended the program).
//!
//! [`AtomicFile`]: crate::AtomicFile

use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporary files written now. A short list: one per output being written.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Makes a temporary file with `create` and registers it, to be removed if the program is
/// interrupted. The list stays locked from before the file exists until it is on the list,
/// so an interruption in between waits, and still finds it.
pub(crate) fn create_registered(
    create: impl FnOnce() -> std::io::Result<tempfile::NamedTempFile>,
) -> std::io::Result<tempfile::NamedTempFile> {
    install();
    let mut live = lock();
    let file = create()?;
    live.push(file.path().to_path_buf());
    Ok(file)
}

/// Forgets a temporary file: it was renamed into place, or removed.
pub(crate) fn unregister(path: &Path) {
    let mut live = lock();
    if let Some(i) = live.iter().position(|p| p == path) {
        live.swap_remove(i);
    }
}

fn lock() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    // A panic while holding the lock leaves a list that is still a valid list.
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

#[cfg(unix)]
fn install() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        // Without the handler an interruption leaves the file behind, as before; writing
        // still works, so a failure to install is not the write's failure.
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
            return;
        };
        let _ = std::thread::Builder::new()
            .name("skel-files-interrupt".into())
            .spawn(move || {
                if let Some(signal) = signals.forever().next() {
                    for path in lock().drain(..) {
                        let _ = std::fs::remove_file(path);
                    }
                    let _ = signal_hook::low_level::emulate_default_handler(signal);
                    // Only reached if the default action is to ignore the signal.
                    std::process::exit(128 + signal);
                }
            });
    });
}

#[cfg(not(unix))]
fn install() {}
