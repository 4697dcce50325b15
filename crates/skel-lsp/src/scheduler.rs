//! When diagnostics are computed and published: debouncing and dropping stale work.
//!
//! Ordering is the transport's ([`crate::transport`]): each notification, document changes
//! included, is handled to the end before the next message is read, so changes are applied
//! in the client's order as they arrive, and a request sees every change sent before it.
//!
//! Here: every change to a figure (or a script) bumps its generation and schedules a
//! re-check. The re-check waits [`DEBOUNCE`] for typing to pause; it is dropped (cancelled)
//! when the generation moved on meanwhile, before the analysis and again before publishing,
//! so only the newest text's diagnostics reach the client, tagged with its version. A
//! script's re-check also runs it (within the editor's budget), and the run itself stops
//! as soon as the generation moves on.

use crate::server::{compute, publish, script_snapshot, snapshot, Backend};
use crate::state::{is_script, key_of, script_candidates, script_key, uri_of, Key, State};
use skel_ide::Side;
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tower_lsp_server::ls_types::Uri;

/// How long diagnostics wait for typing to pause.
pub const DEBOUNCE: Duration = Duration::from_millis(20);

impl Backend {
    /// Re-checks a figure after a pause and publishes its diagnostics, unless it changed again;
    /// and the open scripts that move it (or could, once its skeleton exists).
    pub(crate) fn schedule(&self, key: Key) {
        let scripts: Vec<Uri> = self
            .lock()
            .open
            .keys()
            .filter(|u| is_script(u) && script_candidates(u).iter().any(|(k, _)| *k == key))
            .cloned()
            .collect();
        for uri in scripts {
            self.schedule_script(uri);
        }
        let generation = self.lock().bump(&key);
        let state = self.state.clone();
        let client = self.client.clone();
        tokio::spawn(async move {
            tokio::time::sleep(DEBOUNCE).await;
            let current = |state: &Arc<Mutex<State>>| current_generation(state, &key);
            if current(&state) != generation {
                return;
            }
            // A figure none of whose files is open has no problems listed (a closed document's
            // are withdrawn, and so are those of its pair on disk).
            let sides: Vec<Uri> = [Side::Skeleton, Side::Coords]
                .into_iter()
                .filter_map(|side| uri_of(&key, side))
                .collect();
            let any_open = {
                let st = state.lock().unwrap_or_else(|e| e.into_inner());
                sides.iter().any(|u| st.open.contains_key(u))
            };
            if !any_open {
                for uri in sides {
                    client.publish_diagnostics(uri, Vec::new(), None).await;
                }
                return;
            }
            let Some(uri) = uri_of(&key, Side::Skeleton) else {
                return;
            };
            let Ok(snap) = snapshot(&state, &uri).await else {
                return;
            };
            // The snapshot's own generation: a file on disk that changed unannounced bumps
            // the figure's generation as the snapshot is made, and that is no newer change.
            if current(&state) != snap.generation {
                return;
            }
            publish(&client, &snap).await;
        });
    }

    /// Re-checks the figure or the script a document is.
    pub(crate) fn schedule_document(&self, uri: Uri) {
        if is_script(&uri) {
            self.schedule_script(uri);
        } else {
            self.schedule(key_of(&uri));
        }
    }

    /// Re-checks a script after a pause and publishes its diagnostics, unless it (or its
    /// figure) changed again meanwhile.
    pub(crate) fn schedule_script(&self, uri: Uri) {
        let key = script_key(&uri);
        let generation = self.lock().bump(&key);
        let state = self.state.clone();
        let client = self.client.clone();
        tokio::spawn(async move {
            tokio::time::sleep(DEBOUNCE).await;
            let current = |state: &Arc<Mutex<State>>| current_generation(state, &key);
            if current(&state) != generation {
                return;
            }
            let open = state
                .lock()
                .map(|s| s.open.contains_key(&uri))
                .unwrap_or(false);
            if !open {
                client.publish_diagnostics(uri, Vec::new(), None).await;
                return;
            }
            let Ok(snap) = script_snapshot(&state, &uri).await else {
                return;
            };
            if current(&state) != generation {
                return;
            }
            let version = snap.script.version;
            let run_state = state.clone();
            let run_key = key.clone();
            let superseded = move || current_generation(&run_state, &run_key) != generation;
            let diagnostics = match compute(move || snap.checked_and_run(&superseded)).await {
                Ok(d) => d,
                Err(_) => return,
            };
            if current(&state) != generation {
                return;
            }
            client.publish_diagnostics(uri, diagnostics, version).await;
        });
    }
}

/// The generation a key's latest change gave it (0 if the state's lock is poisoned), which a
/// debounced check compares with its own to know whether a newer change superseded it.
pub(crate) fn current_generation(state: &Mutex<State>, key: &Key) -> u64 {
    state.lock().map(|s| s.current(key)).unwrap_or(0)
}
