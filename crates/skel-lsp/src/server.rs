//! The language server: every capability is registered in `initialize`, and each request is
//! answered from a cached [`Analysis`] by the feature functions of `skel-ide`.
//!
//! Concurrency: requests run concurrently, so
//! - document changes are applied as they arrive: the transport ([`crate::transport`]) finishes
//!   each notification before it reads the next message, so a request sees every change sent
//!   before it;
//! - all work that depends on the size of a document (analysis, formatting, every feature)
//!   runs on the blocking pool via `compute`, never on the message loop, and a panic there
//!   becomes an error response instead of a dead server;
//! - diagnostics are debounced and dropped when stale ([`crate::scheduler`]).

use crate::convert::{self, Sources};
use crate::line_index::{Encoding, LineIndex};
use crate::preview::{self, PlayerResult, PreviewParams, PreviewResult};
use crate::state::{
    self, is_script, key_of, script_key, side_of, uri_of, Document, Key, ScriptFigure, Source,
    State,
};
use skel_ide::{Analysis, ScriptAnalysis, Side};
use std::sync::{Arc, Mutex, MutexGuard};
use tower_lsp_server::jsonrpc::{Error, ErrorCode, Result};
use tower_lsp_server::ls_types::*;
use tower_lsp_server::{Client, ClientSocket, LanguageServer, LspService};

/// The service: the protocol's methods and skel's own (`skel/preview`, `skel/player`).
pub fn service() -> (LspService<Backend>, ClientSocket) {
    LspService::build(Backend::new)
        .custom_method(preview::PREVIEW, Backend::preview)
        .custom_method(preview::PLAYER, Backend::player)
        .finish()
}

pub struct Backend {
    pub(crate) client: Client,
    pub(crate) state: Arc<Mutex<State>>,
}

/// A figure's analysis with the sources it was made from.
pub(crate) struct Snapshot {
    key: Key,
    /// The figure's generation the analysis is of.
    pub(crate) generation: u64,
    /// Whether a file on disk had changed unannounced (the analysis is of the new text, and
    /// the figure's diagnostics need publishing again).
    disk_changed: bool,
    analysis: Arc<Analysis>,
    skel: Option<Source>,
    coords: Option<Source>,
    encoding: Encoding,
}

impl Snapshot {
    fn sources(&self) -> Sources<'_> {
        Sources {
            key: Some(&self.key),
            skel: self.skel.as_ref(),
            coords: self.coords.as_ref(),
            script: None,
            encoding: self.encoding,
        }
    }
}

/// A script's analysis against its figure, with the sources it was made from.
pub(crate) struct ScriptSnapshot {
    uri: Uri,
    pub(crate) script: Source,
    analysis: Arc<ScriptAnalysis>,
    /// The figure's snapshot when it is files (not a bundled figure).
    figure: Option<Snapshot>,
    /// The skeleton files looked for, when no figure was found.
    missing: Option<Vec<String>>,
    encoding: Encoding,
}

impl ScriptSnapshot {
    fn sources(&self) -> Sources<'_> {
        Sources {
            key: self.figure.as_ref().map(|f| &f.key),
            skel: self.figure.as_ref().and_then(|f| f.skel.as_ref()),
            coords: self.figure.as_ref().and_then(|f| f.coords.as_ref()),
            script: Some((&self.uri, &self.script)),
            encoding: self.encoding,
        }
    }

    fn offset(&self, position: Position) -> usize {
        self.sources().offset(Side::Script, position)
    }

    /// The script's diagnostics: its own (secondary labels into the skeleton as related
    /// information), and, with no figure, one at the top saying which files were looked for.
    pub(crate) fn diagnostics(&self) -> Vec<Diagnostic> {
        let mut out = convert::to_lsp(self.analysis.diagnostics(), &self.sources());
        if let Some(looked_for) = &self.missing {
            let names: Vec<String> = looked_for.iter().map(|n| state::display_name(n)).collect();
            out.insert(
                0,
                Diagnostic {
                    range: Range::default(),
                    severity: Some(DiagnosticSeverity::WARNING),
                    code: Some(NumberOrString::String(
                        skel_diagnostics::Code::NoFigureForScript
                            .as_str()
                            .to_string(),
                    )),
                    source: Some("skel".to_string()),
                    message: skel_ide::no_figure_message(&names),
                    ..Default::default()
                },
            );
        }
        out
    }

    /// [`Self::diagnostics`], and what running the script finds (W0501, E0502, E0503), as
    /// `skelsim run --check` runs it, within the editor's budget (docs/lsp.md, "Scripts run as
    /// you type"); `cancelled` stops the run when a newer change superseded it. A run the
    /// budget cut short adds an information on the first line saying how far it got.
    pub(crate) fn checked_and_run(&self, cancelled: &dyn Fn() -> bool) -> Vec<Diagnostic> {
        let mut out = self.diagnostics();
        let Some(run) = skel_ide::run_script(&self.analysis, skel_ide::Budget::EDITOR, cancelled)
        else {
            return out;
        };
        out.extend(convert::to_lsp(run.diagnostics.iter(), &self.sources()));
        if let Some(message) = run.cut_short() {
            out.push(Diagnostic {
                range: Range::default(),
                severity: Some(DiagnosticSeverity::INFORMATION),
                source: Some("skel".to_string()),
                message,
                ..Default::default()
            });
        }
        out
    }
}

/// The most joints a workspace-symbol search answers with: enough to pick from, few enough
/// to send at once.
const WORKSPACE_SYMBOLS: usize = 1000;

/// Runs `f` on the blocking pool; a panic becomes an internal-error response.
pub(crate) async fn compute<T: Send + 'static>(
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T> {
    tokio::task::spawn_blocking(f).await.map_err(|e| Error {
        code: ErrorCode::InternalError,
        message: format!(
            "skel-lsp: the request failed inside the server ({e}); the server keeps running"
        )
        .into(),
        data: None,
    })
}

fn invalid(message: String) -> Error {
    Error {
        code: ErrorCode::InvalidParams,
        message: message.into(),
        data: None,
    }
}

impl Backend {
    pub fn new(client: Client) -> Backend {
        Backend {
            client,
            state: Arc::new(Mutex::new(State::default())),
        }
    }

    pub(crate) fn lock(&self) -> MutexGuard<'_, State> {
        // A panic while holding the lock leaves plain data behind; keep serving.
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The current analysis of the figure `uri` belongs to, computing it if needed. When a
    /// file of the figure changed on disk unannounced, its diagnostics are published again.
    async fn snapshot(&self, uri: &Uri) -> Result<Snapshot> {
        let snap = snapshot(&self.state, uri).await?;
        if snap.disk_changed {
            self.schedule(snap.key.clone());
        }
        Ok(snap)
    }

    /// Applies a document's content changes as they arrive (the transport hands them over in
    /// the client's order, before it reads the next message). The version is not a sequence to
    /// wait on: clients may skip numbers (Neovim sends `b:changedtick`, 0→4→5→20). It only
    /// recognises a duplicate or stale change (a version not above the document's), which is
    /// dropped, and tags what is published.
    fn apply_changes(
        &self,
        uri: &Uri,
        version: i32,
        changes: Vec<TextDocumentContentChangeEvent>,
    ) -> bool {
        let mut st = self.lock();
        let encoding = st.encoding();
        let Some(doc) = st.open.get_mut(uri) else {
            return false;
        };
        if version <= doc.version {
            crate::log_line(&format!(
                "a change to {} at version {version}, not after the document's {}: ignored as stale",
                uri.as_str(),
                doc.version
            ));
            return false;
        }
        apply(doc, changes, encoding);
        doc.version = version;
        true
    }
}

impl Backend {
    /// The current analysis of a script, for a request.
    async fn script_snapshot(&self, uri: &Uri) -> Result<ScriptSnapshot> {
        script_snapshot(&self.state, uri).await
    }

    /// `skel/preview`: a script's frames, run within the preview's budget and stopped when
    /// a newer change supersedes it, or a figure at rest (docs/lsp.md, "Preview").
    pub async fn preview(&self, params: PreviewParams) -> Result<PreviewResult> {
        let uri = params.text_document.uri;
        let mut result = if is_script(&uri) {
            let snap = self.script_snapshot(&uri).await?;
            let key = script_key(&uri);
            let generation = self.lock().current(&key);
            let state = self.state.clone();
            let superseded =
                move || crate::scheduler::current_generation(&state, &key) != generation;
            compute(move || {
                match skel_ide::preview_script(
                    &snap.analysis,
                    skel_ide::Budget::PREVIEW,
                    &superseded,
                ) {
                    Ok(p) => preview::to_result(p, &snap.sources(), Side::Script),
                    Err(why) => preview::nothing(why, snap.script.version),
                }
            })
            .await?
        } else {
            let snap = self.snapshot(&uri).await?;
            let side = side_of(&uri);
            compute(move || {
                let sources = snap.sources();
                match skel_ide::preview_figure(&snap.analysis) {
                    Ok(p) => preview::to_result(p, &sources, side),
                    Err(why) => preview::nothing(why, sources.source(side).and_then(|s| s.version)),
                }
            })
            .await?
        };
        result.uri = Some(uri);
        Ok(result)
    }

    /// `skel/player`: the page that draws a preview's frames.
    pub async fn player(&self) -> Result<PlayerResult> {
        Ok(preview::player())
    }
}

/// A script's analysis against its figure, from the cache when neither changed.
pub(crate) async fn script_snapshot(
    state: &Arc<Mutex<State>>,
    uri: &Uri,
) -> Result<ScriptSnapshot> {
    let key = script_key(uri);
    let (generation, figure, script, encoding) = {
        let mut st = state.lock().unwrap_or_else(|e| e.into_inner());
        let figure = st.script_figure(uri);
        let script = st
            .source(uri)
            .unwrap_or_else(|| Source::new(Arc::from(""), Arc::new(LineIndex::new("")), None));
        (st.current(&key), figure, script, st.encoding())
    };
    // The figure's analysis, its id and generation (for the cache) and its label (for hovers).
    let (figure_snap, figure_analysis, figure_id, figure_generation, label, missing) = match &figure
    {
        ScriptFigure::Local(fkey, name) => {
            let skel_uri = uri_of(fkey, Side::Skeleton).ok_or_else(|| {
                invalid(format!("skel-lsp: no skeleton URI for {}", uri.as_str()))
            })?;
            let snap = snapshot(state, &skel_uri).await?;
            let generation = state.lock().map(|s| s.current(fkey)).unwrap_or(0);
            let analysis = snap.analysis.clone();
            (
                Some(snap),
                Some(analysis),
                format!("local:{fkey}"),
                generation,
                format!("`{}.skel` beside the script", state::display_name(name)),
                None,
            )
        }
        ScriptFigure::Bundled(name) => {
            let name: &'static str = name;
            let cached = state.lock().ok().and_then(|s| s.bundled.get(name).cloned());
            let analysis = match cached {
                Some(a) => a,
                None => {
                    let a = Arc::new(
                        compute(move || {
                            let (skel, coords) =
                                skel_model::bundled::find(name).unwrap_or(("", ""));
                            Analysis::new(Some(skel), Some(coords))
                        })
                        .await?,
                    );
                    if let Ok(mut st) = state.lock() {
                        st.bundled.insert(name, a.clone());
                    }
                    a
                }
            };
            (
                None,
                Some(analysis),
                format!("bundled:{name}"),
                0,
                format!("the bundled figure `{name}`"),
                None,
            )
        }
        ScriptFigure::Missing(looked_for) => (
            None,
            None,
            "none".to_string(),
            0,
            String::new(),
            Some(looked_for.clone()),
        ),
    };
    let cached = {
        let st = state.lock().unwrap_or_else(|e| e.into_inner());
        st.script_analyses
            .get(uri)
            .filter(|(g, id, fg, _)| {
                *g == generation && *id == figure_id && *fg == figure_generation
            })
            .map(|c| c.3.clone())
    };
    let analysis = match cached {
        Some(a) => a,
        None => {
            let text = script.text.clone();
            let a = Arc::new(
                compute(move || ScriptAnalysis::new(&text, figure_analysis, &label)).await?,
            );
            let mut st = state.lock().unwrap_or_else(|e| e.into_inner());
            if st.current(&key) == generation {
                st.script_analyses.insert(
                    uri.clone(),
                    (generation, figure_id, figure_generation, a.clone()),
                );
            }
            a
        }
    };
    Ok(ScriptSnapshot {
        uri: uri.clone(),
        script,
        analysis,
        figure: figure_snap,
        missing,
        encoding,
    })
}

fn apply(doc: &mut Document, changes: Vec<TextDocumentContentChangeEvent>, encoding: Encoding) {
    for change in changes {
        match change.range {
            Some(range) => {
                let start = doc.index.offset(&doc.text, range.start, encoding);
                let end = doc.index.offset(&doc.text, range.end, encoding).max(start);
                doc.text.replace_range(start..end, &change.text);
            }
            None => doc.text = change.text,
        }
        doc.index = Arc::new(LineIndex::new(&doc.text));
    }
    doc.shared = None;
}

pub(crate) async fn snapshot(state: &Arc<Mutex<State>>, uri: &Uri) -> Result<Snapshot> {
    let key = key_of(uri);
    let (generation, cached, skel, coords, encoding, disk_changed) = {
        let mut st = state.lock().unwrap_or_else(|e| e.into_inner());
        let disk_changed = st.refresh_disk(&key);
        if disk_changed {
            st.bump(&key);
        }
        let generation = st.current(&key);
        let cached = st
            .analyses
            .get(&key)
            .filter(|(g, _)| *g == generation)
            .map(|(_, a)| a.clone());
        let (skel, coords) = st.sources(&key);
        (
            generation,
            cached,
            skel,
            coords,
            st.encoding(),
            disk_changed,
        )
    };
    let analysis = match cached {
        Some(a) => a,
        None => {
            let (s, c) = (skel.clone(), coords.clone());
            let a = Arc::new(compute(move || state::analyse(s.as_ref(), c.as_ref())).await?);
            let mut st = state.lock().unwrap_or_else(|e| e.into_inner());
            if st.current(&key) == generation {
                st.analyses.insert(key.clone(), (generation, a.clone()));
            }
            a
        }
    };
    Ok(Snapshot {
        key,
        generation,
        disk_changed,
        analysis,
        skel,
        coords,
        encoding,
    })
}

/// Publishes the diagnostics of both sides of a figure (those that exist).
pub(crate) async fn publish(client: &Client, snap: &Snapshot) {
    for side in [Side::Skeleton, Side::Coords] {
        let Some(source) = (match side {
            Side::Skeleton => snap.skel.as_ref(),
            Side::Coords => snap.coords.as_ref(),
            Side::Script => None,
        }) else {
            continue;
        };
        let Some(uri) = uri_of(&snap.key, side) else {
            continue;
        };
        let diagnostics = convert::diagnostics(&snap.analysis, &snap.sources(), side);
        client
            .publish_diagnostics(uri, diagnostics, source.version)
            .await;
    }
}

fn full_range(source: &Source, encoding: Encoding) -> Range {
    source
        .index
        .range(&source.text, 0, source.text.len(), encoding)
}

impl LanguageServer for Backend {
    async fn initialize(&self, params: InitializeParams) -> Result<InitializeResult> {
        let offered = params
            .capabilities
            .general
            .as_ref()
            .and_then(|g| g.position_encodings.as_ref())
            .is_some_and(|e| e.contains(&PositionEncodingKind::UTF8));
        let encoding = if offered {
            Encoding::Utf8
        } else {
            Encoding::Utf16
        };
        let watch = params
            .capabilities
            .workspace
            .as_ref()
            .and_then(|w| w.did_change_watched_files.as_ref())
            .and_then(|d| d.dynamic_registration)
            .unwrap_or(false);
        {
            let mut st = self.lock();
            st.encoding = Some(encoding);
            st.register_watchers = watch;
            #[allow(deprecated)]
            let root = params
                .root_uri
                .as_ref()
                .and_then(|u| u.to_file_path())
                .map(|p| p.into_owned());
            st.roots = params
                .workspace_folders
                .iter()
                .flatten()
                .filter_map(|f| f.uri.to_file_path().map(|p| p.into_owned()))
                .chain(root)
                .collect();
        }
        Ok(InitializeResult {
            offset_encoding: None,
            server_info: Some(ServerInfo {
                name: "skel-lsp".to_string(),
                version: Some(env!("CARGO_PKG_VERSION").to_string()),
            }),
            capabilities: ServerCapabilities {
                position_encoding: Some(match encoding {
                    Encoding::Utf8 => PositionEncodingKind::UTF8,
                    Encoding::Utf16 => PositionEncodingKind::UTF16,
                }),
                text_document_sync: Some(TextDocumentSyncCapability::Options(
                    TextDocumentSyncOptions {
                        open_close: Some(true),
                        change: Some(TextDocumentSyncKind::INCREMENTAL),
                        save: Some(TextDocumentSyncSaveOptions::Supported(true)),
                        ..Default::default()
                    },
                )),
                hover_provider: Some(HoverProviderCapability::Simple(true)),
                definition_provider: Some(OneOf::Left(true)),
                references_provider: Some(OneOf::Left(true)),
                document_highlight_provider: Some(OneOf::Left(true)),
                rename_provider: Some(OneOf::Right(RenameOptions {
                    prepare_provider: Some(true),
                    work_done_progress_options: Default::default(),
                })),
                document_symbol_provider: Some(OneOf::Left(true)),
                workspace_symbol_provider: Some(OneOf::Left(true)),
                folding_range_provider: Some(FoldingRangeProviderCapability::Simple(true)),
                inlay_hint_provider: Some(OneOf::Left(true)),
                code_lens_provider: Some(CodeLensOptions {
                    resolve_provider: Some(false),
                }),
                selection_range_provider: Some(SelectionRangeProviderCapability::Simple(true)),
                completion_provider: Some(CompletionOptions {
                    trigger_characters: Some(vec!["(".to_string(), " ".to_string()]),
                    ..Default::default()
                }),
                semantic_tokens_provider: Some(
                    SemanticTokensServerCapabilities::SemanticTokensOptions(
                        SemanticTokensOptions {
                            legend: convert::legend(),
                            full: Some(SemanticTokensFullOptions::Bool(true)),
                            range: None,
                            work_done_progress_options: Default::default(),
                        },
                    ),
                ),
                code_action_provider: Some(CodeActionProviderCapability::Options(
                    CodeActionOptions {
                        code_action_kinds: Some(vec![
                            CodeActionKind::QUICKFIX,
                            CodeActionKind::REFACTOR,
                        ]),
                        ..Default::default()
                    },
                )),
                document_formatting_provider: Some(OneOf::Left(true)),
                document_range_formatting_provider: Some(OneOf::Left(true)),
                ..Default::default()
            },
        })
    }

    async fn initialized(&self, _: InitializedParams) {
        // Watch the skeletons and coordinate files that are not open (the pair of an open one,
        // the figure of an open script), and scripts; only with a client that offered dynamic
        // registration (the others get the modification-time check of `State::source`).
        if !self.lock().register_watchers {
            return;
        }
        let watchers = ["**/*.skel", "**/*.coords", "**/*.moves"]
            .iter()
            .map(|g| FileSystemWatcher {
                glob_pattern: GlobPattern::String(g.to_string()),
                kind: None,
            })
            .collect();
        let registration = Registration {
            id: "skel-watch".to_string(),
            method: "workspace/didChangeWatchedFiles".to_string(),
            register_options: serde_json::to_value(DidChangeWatchedFilesRegistrationOptions {
                watchers,
            })
            .ok(),
        };
        // In the background: notifications are handled before the next message is read, and
        // the client's answer is one of those messages.
        let client = self.client.clone();
        tokio::spawn(async move {
            let _ = client.register_capability(vec![registration]).await;
        });
    }

    async fn shutdown(&self) -> Result<()> {
        self.lock().shut_down = true;
        Ok(())
    }

    async fn did_open(&self, params: DidOpenTextDocumentParams) {
        let doc = params.text_document;
        let key = key_of(&doc.uri);
        {
            let mut st = self.lock();
            st.open
                .insert(doc.uri.clone(), Document::new(doc.text, doc.version));
        }
        if is_script(&doc.uri) {
            self.schedule_script(doc.uri);
        } else {
            self.schedule(key);
        }
    }

    async fn did_change(&self, params: DidChangeTextDocumentParams) {
        let uri = params.text_document.uri;
        if self.apply_changes(&uri, params.text_document.version, params.content_changes) {
            self.schedule_document(uri);
        }
    }

    async fn did_save(&self, params: DidSaveTextDocumentParams) {
        self.lock().forget_disk(&params.text_document.uri);
    }

    async fn did_close(&self, params: DidCloseTextDocumentParams) {
        let uri = params.text_document.uri;
        {
            let mut st = self.lock();
            st.open.remove(&uri);
            st.forget_disk(&uri);
        }
        // Its problems stay listed only while it is open; its pair, if open, is re-checked
        // against the file on disk (and if not, its problems are withdrawn too).
        self.client
            .publish_diagnostics(uri.clone(), Vec::new(), None)
            .await;
        if is_script(&uri) {
            self.lock().script_analyses.remove(&uri);
        } else {
            self.schedule(key_of(&uri));
        }
    }

    async fn did_change_watched_files(&self, params: DidChangeWatchedFilesParams) {
        let mut keys = Vec::new();
        let mut deleted = Vec::new();
        {
            let mut st = self.lock();
            for change in &params.changes {
                st.forget_disk(&change.uri);
                if is_script(&change.uri) {
                    continue; // an open script is its document; one on disk is not checked
                }
                keys.push(key_of(&change.uri));
                if change.typ == FileChangeType::DELETED && !st.open.contains_key(&change.uri) {
                    deleted.push(change.uri.clone());
                }
            }
        }
        // A deleted file that is not open has no problems any more (re-checking its figure
        // publishes only the files that exist).
        for uri in deleted {
            self.client.publish_diagnostics(uri, Vec::new(), None).await;
        }
        keys.sort();
        keys.dedup();
        for key in keys {
            self.schedule(key);
        }
    }

    async fn hover(&self, params: HoverParams) -> Result<Option<Hover>> {
        let at = params.text_document_position_params;
        if is_script(&at.text_document.uri) {
            let snap = self.script_snapshot(&at.text_document.uri).await?;
            return compute(move || {
                let offset = snap.offset(at.position);
                skel_ide::script_hover(&snap.analysis, offset).map(|h| Hover {
                    contents: HoverContents::Markup(MarkupContent {
                        kind: MarkupKind::Markdown,
                        value: h.markdown,
                    }),
                    range: Some(snap.sources().range(h.place)),
                })
            })
            .await;
        }
        let snap = self.snapshot(&at.text_document.uri).await?;
        let side = side_of(&at.text_document.uri);
        compute(move || {
            let offset = snap.sources().offset(side, at.position);
            skel_ide::hover(&snap.analysis, side, offset).map(|h| Hover {
                contents: HoverContents::Markup(MarkupContent {
                    kind: MarkupKind::Markdown,
                    value: h.markdown,
                }),
                range: Some(snap.sources().range(h.place)),
            })
        })
        .await
    }

    async fn goto_definition(
        &self,
        params: GotoDefinitionParams,
    ) -> Result<Option<GotoDefinitionResponse>> {
        let at = params.text_document_position_params;
        if is_script(&at.text_document.uri) {
            let snap = self.script_snapshot(&at.text_document.uri).await?;
            return compute(move || {
                let places = skel_ide::script_definition(&snap.analysis, snap.offset(at.position));
                let locations: Vec<Location> = places
                    .into_iter()
                    .filter_map(|p| snap.sources().location(p))
                    .collect();
                (!locations.is_empty()).then_some(GotoDefinitionResponse::Array(locations))
            })
            .await;
        }
        let snap = self.snapshot(&at.text_document.uri).await?;
        let side = side_of(&at.text_document.uri);
        compute(move || {
            let offset = snap.sources().offset(side, at.position);
            let places = skel_ide::definition(&snap.analysis, side, offset);
            let locations: Vec<Location> = places
                .into_iter()
                .filter_map(|p| snap.sources().location(p))
                .collect();
            (!locations.is_empty()).then_some(GotoDefinitionResponse::Array(locations))
        })
        .await
    }

    async fn references(&self, params: ReferenceParams) -> Result<Option<Vec<Location>>> {
        let at = params.text_document_position;
        if is_script(&at.text_document.uri) {
            return Ok(None);
        }
        let snap = self.snapshot(&at.text_document.uri).await?;
        let side = side_of(&at.text_document.uri);
        let include = params.context.include_declaration;
        let scripts = self.lock().scripts_of(&snap.key);
        let encoding = snap.encoding;
        compute(move || {
            let offset = snap.sources().offset(side, at.position);
            let places = skel_ide::references(&snap.analysis, side, offset, include);
            let mut out: Vec<Location> = places
                .into_iter()
                .filter_map(|p| snap.sources().location(p))
                .collect();
            if let Some(joint) = joint_named_at(&snap, side, offset) {
                out.extend(
                    script_edits(&scripts, &joint, "", encoding)
                        .map(|(uri, e)| Location::new(uri, e.range)),
                );
            }
            Some(out)
        })
        .await
    }

    async fn document_highlight(
        &self,
        params: DocumentHighlightParams,
    ) -> Result<Option<Vec<DocumentHighlight>>> {
        let at = params.text_document_position_params;
        if is_script(&at.text_document.uri) {
            let snap = self.script_snapshot(&at.text_document.uri).await?;
            return compute(move || {
                let offset = snap.offset(at.position);
                let sources = snap.sources();
                Some(
                    skel_ide::script_highlights(&snap.analysis, offset)
                        .into_iter()
                        .map(|p| DocumentHighlight {
                            range: sources.range(p),
                            kind: Some(DocumentHighlightKind::READ),
                        })
                        .collect(),
                )
            })
            .await;
        }
        let snap = self.snapshot(&at.text_document.uri).await?;
        let side = side_of(&at.text_document.uri);
        compute(move || {
            let offset = snap.sources().offset(side, at.position);
            Some(
                skel_ide::highlights(&snap.analysis, side, offset)
                    .into_iter()
                    .map(|(p, def)| DocumentHighlight {
                        range: snap.sources().range(p),
                        kind: Some(if def {
                            DocumentHighlightKind::WRITE
                        } else {
                            DocumentHighlightKind::READ
                        }),
                    })
                    .collect(),
            )
        })
        .await
    }

    async fn prepare_rename(
        &self,
        params: TextDocumentPositionParams,
    ) -> Result<Option<PrepareRenameResponse>> {
        if is_script(&params.text_document.uri) {
            let snap = self.script_snapshot(&params.text_document.uri).await?;
            return compute(move || {
                let offset = snap.offset(params.position);
                let place = skel_ide::script_joint_at(&snap.analysis, offset)
                    .filter(|_| snap.figure.is_some())
                    .filter(|_| !skel_ide::script_definition(&snap.analysis, offset).is_empty());
                match place {
                    Some(p) => Ok(Some(PrepareRenameResponse::Range(snap.sources().range(p)))),
                    None => Err(invalid(
                        "there is no joint of a figure with files here to rename".to_string(),
                    )),
                }
            })
            .await?;
        }
        let snap = self.snapshot(&params.text_document.uri).await?;
        let side = side_of(&params.text_document.uri);
        compute(move || {
            let offset = snap.sources().offset(side, params.position);
            skel_ide::prepare_rename(&snap.analysis, side, offset)
                .map(|p| PrepareRenameResponse::Range(snap.sources().range(p)))
        })
        .await?
        .map(Some)
        .map_err(invalid)
    }

    async fn rename(&self, params: RenameParams) -> Result<Option<WorkspaceEdit>> {
        let at = params.text_document_position;
        if is_script(&at.text_document.uri) {
            return self.rename_from_script(at, params.new_name).await;
        }
        let snap = self.snapshot(&at.text_document.uri).await?;
        let side = side_of(&at.text_document.uri);
        let new_name = params.new_name;
        let scripts = self.lock().scripts_of(&snap.key);
        let encoding = snap.encoding;
        compute(move || {
            let offset = snap.sources().offset(side, at.position);
            rename_everywhere(&snap, side, offset, &new_name, &scripts, encoding).map(Some)
        })
        .await?
        .map_err(invalid)
    }

    async fn document_symbol(
        &self,
        params: DocumentSymbolParams,
    ) -> Result<Option<DocumentSymbolResponse>> {
        let uri = params.text_document.uri;
        if is_script(&uri) {
            let snap = self.script_snapshot(&uri).await?;
            return compute(move || {
                let symbols = skel_ide::script_symbols(&snap.analysis);
                let mut out = convert::document_symbols(&symbols, &snap.sources());
                script_symbol_kinds(&mut out);
                Some(DocumentSymbolResponse::Nested(out))
            })
            .await;
        }
        let snap = self.snapshot(&uri).await?;
        let side = side_of(&uri);
        compute(move || {
            let symbols = skel_ide::symbols(&snap.analysis, side);
            Some(DocumentSymbolResponse::Nested(convert::document_symbols(
                &symbols,
                &snap.sources(),
            )))
        })
        .await
    }

    async fn symbol(
        &self,
        params: WorkspaceSymbolParams,
    ) -> Result<Option<WorkspaceSymbolResponse>> {
        let query = params.query;
        // Every figure open, and every skeleton under the workspace folders.
        let (mut uris, roots): (Vec<Uri>, _) = {
            let st = self.lock();
            let uris = st
                .open
                .keys()
                .filter(|u| !is_script(u))
                .filter_map(|u| uri_of(&key_of(u), Side::Skeleton))
                .collect();
            (uris, st.roots.clone())
        };
        uris.extend(compute(move || skeletons_under(&roots)).await?);
        uris.sort();
        uris.dedup();
        let mut out = Vec::new();
        for uri in uris {
            let snap = self.snapshot(&uri).await?;
            if snap.skel.is_none() {
                continue;
            }
            let q = query.clone();
            let limit = WORKSPACE_SYMBOLS - out.len();
            let found = compute(move || {
                let sources = snap.sources();
                skel_ide::joint_search(&snap.analysis, &q, limit)
                    .into_iter()
                    .filter_map(|m| {
                        #[allow(deprecated)]
                        sources
                            .location(m.placed)
                            .map(|location| SymbolInformation {
                                name: m.name,
                                kind: SymbolKind::OBJECT,
                                tags: None,
                                deprecated: None,
                                location,
                                container_name: m.parent,
                            })
                    })
                    .collect::<Vec<_>>()
            })
            .await?;
            out.extend(found);
            if out.len() >= WORKSPACE_SYMBOLS {
                break;
            }
        }
        Ok(Some(WorkspaceSymbolResponse::Flat(out)))
    }

    /// "▶ Preview" above the first line of every skeleton, coordinate file and script: the
    /// VS Code extension's `skel.openPreview` command with the document (docs/lsp.md,
    /// "Preview"). Other clients get the frames through `skel/preview` themselves.
    async fn code_lens(&self, params: CodeLensParams) -> Result<Option<Vec<CodeLens>>> {
        Ok(Some(vec![CodeLens {
            range: Range::default(),
            command: Some(Command {
                title: "▶ Preview".to_string(),
                command: "skel.openPreview".to_string(),
                arguments: Some(vec![serde_json::json!(params.text_document.uri)]),
            }),
            data: None,
        }]))
    }

    /// Segment lengths after a coordinate file's lines (docs/lsp.md).
    async fn inlay_hint(&self, params: InlayHintParams) -> Result<Option<Vec<InlayHint>>> {
        let uri = params.text_document.uri;
        if is_script(&uri) || side_of(&uri) != Side::Coords {
            return Ok(Some(Vec::new()));
        }
        let snap = self.snapshot(&uri).await?;
        let range = params.range;
        compute(move || {
            let sources = snap.sources();
            let hints = skel_ide::inlay_hints(&snap.analysis)
                .into_iter()
                .filter_map(|h| {
                    let position = sources.position(h.side, h.at);
                    (range.start <= position && position <= range.end).then_some(InlayHint {
                        position,
                        label: InlayHintLabel::String(h.label),
                        kind: None,
                        text_edits: None,
                        tooltip: None,
                        padding_left: Some(true),
                        padding_right: None,
                        data: None,
                    })
                });
            Some(hints.collect())
        })
        .await
    }

    async fn folding_range(&self, params: FoldingRangeParams) -> Result<Option<Vec<FoldingRange>>> {
        let uri = params.text_document.uri;
        let (folds, source) = if is_script(&uri) {
            let snap = self.script_snapshot(&uri).await?;
            compute(move || (skel_ide::script_folding_ranges(&snap.analysis), snap.script)).await?
        } else {
            let snap = self.snapshot(&uri).await?;
            let side = side_of(&uri);
            let Some(source) = snap.sources().source(side).cloned() else {
                return Ok(None);
            };
            compute(move || (skel_ide::folding_ranges(&snap.analysis, side), source)).await?
        };
        compute(move || {
            let mut seen = std::collections::HashSet::new();
            Some(
                folds
                    .into_iter()
                    .filter_map(|f| {
                        let (a, b) = (source.index.line_of(f.start), source.index.line_of(f.end));
                        (b > a && seen.insert(a)).then(|| FoldingRange {
                            start_line: a,
                            end_line: b,
                            kind: Some(match f.kind {
                                skel_ide::FoldKind::Comment => FoldingRangeKind::Comment,
                                skel_ide::FoldKind::Region => FoldingRangeKind::Region,
                            }),
                            ..Default::default()
                        })
                    })
                    .collect(),
            )
        })
        .await
    }

    async fn selection_range(
        &self,
        params: SelectionRangeParams,
    ) -> Result<Option<Vec<SelectionRange>>> {
        let uri = params.text_document.uri;
        if is_script(&uri) {
            return Ok(None);
        }
        let snap = self.snapshot(&uri).await?;
        let side = side_of(&uri);
        compute(move || {
            Some(
                params
                    .positions
                    .iter()
                    .map(|p| {
                        let offset = snap.sources().offset(side, *p);
                        let places = skel_ide::selection_ranges(&snap.analysis, side, offset);
                        convert::selection_range(&places, &snap.sources())
                    })
                    .collect(),
            )
        })
        .await
    }

    async fn completion(&self, params: CompletionParams) -> Result<Option<CompletionResponse>> {
        let at = params.text_document_position;
        let completions = if is_script(&at.text_document.uri) {
            let snap = self.script_snapshot(&at.text_document.uri).await?;
            compute(move || skel_ide::script_completions(&snap.analysis, snap.offset(at.position)))
                .await?
        } else {
            let snap = self.snapshot(&at.text_document.uri).await?;
            let side = side_of(&at.text_document.uri);
            compute(move || {
                let offset = snap.sources().offset(side, at.position);
                skel_ide::completions(&snap.analysis, side, offset)
            })
            .await?
        };
        compute(move || {
            let items = completions
                .into_iter()
                .map(|c| CompletionItem {
                    label: c.label,
                    kind: Some(match c.kind {
                        skel_ide::CompletionKind::Joint => CompletionItemKind::VARIABLE,
                        skel_ide::CompletionKind::Axis => CompletionItemKind::ENUM_MEMBER,
                        skel_ide::CompletionKind::Keyword => CompletionItemKind::KEYWORD,
                    }),
                    detail: Some(c.detail),
                    sort_text: Some(c.sort),
                    insert_text: Some(c.insert),
                    ..Default::default()
                })
                .collect();
            Some(CompletionResponse::Array(items))
        })
        .await
    }

    async fn semantic_tokens_full(
        &self,
        params: SemanticTokensParams,
    ) -> Result<Option<SemanticTokensResult>> {
        let uri = params.text_document.uri;
        if is_script(&uri) {
            return Ok(None); // the editor's grammar colours scripts
        }
        let snap = self.snapshot(&uri).await?;
        let side = side_of(&uri);
        compute(move || {
            let source = snap.sources().source(side).cloned()?;
            let tokens = skel_ide::semantic_tokens(&snap.analysis, side);
            Some(SemanticTokensResult::Tokens(SemanticTokens {
                result_id: None,
                data: convert::semantic_tokens(&tokens, &source, snap.encoding),
            }))
        })
        .await
    }

    async fn code_action(&self, params: CodeActionParams) -> Result<Option<CodeActionResponse>> {
        let uri = params.text_document.uri;
        if is_script(&uri) {
            return Ok(None);
        }
        let snap = self.snapshot(&uri).await?;
        let side = side_of(&uri);
        let range = params.range;
        compute(move || {
            let sources = snap.sources();
            let (start, end) = (
                sources.offset(side, range.start),
                sources.offset(side, range.end),
            );
            let all = convert::diagnostics(&snap.analysis, &sources, side);
            let side_diags: Vec<usize> = snap
                .analysis
                .checked
                .diagnostics
                .iter()
                .enumerate()
                .filter(|(_, d)| Side::of(d.primary.span.file) == side)
                .map(|(i, _)| i)
                .collect();
            let actions = skel_ide::code_actions(&snap.analysis, side, start, end)
                .into_iter()
                .map(|a| {
                    let diagnostic = a
                        .fixes
                        .and_then(|i| side_diags.iter().position(|&k| k == i))
                        .and_then(|k| all.get(k).cloned());
                    CodeActionOrCommand::CodeAction(CodeAction {
                        title: a.title,
                        kind: Some(if a.fixes.is_some() {
                            CodeActionKind::QUICKFIX
                        } else {
                            CodeActionKind::REFACTOR
                        }),
                        diagnostics: diagnostic.map(|d| vec![d]),
                        edit: Some(workspace_edit(&snap, a.edits)),
                        is_preferred: a.preferred.then_some(true),
                        ..Default::default()
                    })
                })
                .collect();
            Some(actions)
        })
        .await
    }

    async fn formatting(&self, params: DocumentFormattingParams) -> Result<Option<Vec<TextEdit>>> {
        let uri = params.text_document.uri;
        if is_script(&uri) {
            return Ok(None); // skelfmt does not format scripts
        }
        let source = self.lock().source(&uri);
        let encoding = self.lock().encoding();
        let kind = file_kind(&uri);
        compute(move || {
            let Some(source) = source else {
                return Ok(None);
            };
            let options = format_options(&uri)?;
            let Ok(formatted) = skel_fmt::format(&source.text, kind, &options) else {
                return Ok(None); // syntax errors: the diagnostics say where; nothing changes
            };
            Ok((formatted != *source.text)
                .then(|| vec![TextEdit::new(full_range(&source, encoding), formatted)]))
        })
        .await?
    }

    async fn range_formatting(
        &self,
        params: DocumentRangeFormattingParams,
    ) -> Result<Option<Vec<TextEdit>>> {
        let uri = params.text_document.uri;
        if is_script(&uri) {
            return Ok(None);
        }
        let source = self.lock().source(&uri);
        let encoding = self.lock().encoding();
        let kind = file_kind(&uri);
        compute(move || {
            let Some(source) = source else {
                return Ok(None);
            };
            let options = format_options(&uri)?;
            let text = &source.text;
            let start = source.index.offset(text, params.range.start, encoding);
            let end = source.index.offset(text, params.range.end, encoding);
            let Ok(edit) = skel_fmt::format_range(text, start..end, kind, &options) else {
                return Ok(None);
            };
            if text[edit.range.clone()] == edit.new_text {
                return Ok(Some(Vec::new()));
            }
            Ok(Some(vec![TextEdit::new(
                source
                    .index
                    .range(text, edit.range.start, edit.range.end, encoding),
                edit.new_text,
            )]))
        })
        .await?
    }
}

fn file_kind(uri: &Uri) -> skel_fmt::FileKind {
    match side_of(uri) {
        Side::Coords => skel_fmt::FileKind::Coords,
        Side::Skeleton | Side::Script => skel_fmt::FileKind::Skeleton,
    }
}

/// A script's outline: blocks as namespaces, requests as events, motor programs as functions.
fn script_symbol_kinds(symbols: &mut [DocumentSymbol]) {
    let mut stack: Vec<&mut DocumentSymbol> = symbols.iter_mut().collect();
    while let Some(s) = stack.pop() {
        s.kind = match s.detail.as_deref() {
            Some("repeat block" | "together block") => SymbolKind::NAMESPACE,
            Some("motor program") => SymbolKind::FUNCTION,
            _ => SymbolKind::EVENT,
        };
        if let Some(children) = s.children.as_mut() {
            stack.extend(children.iter_mut());
        }
    }
}

/// The options `skelfmt` would use for this file: its `skelfmt.toml` (the nearest one up
/// the folders), else skelfmt's defaults. The editor's `tabSize` and `insertSpaces` are not
/// used: they are a guess (VS Code guesses "Spaces: 3" from the continuation lines of block
/// comments), and the canonical layout must not depend on one, so the server and
/// `skelfmt --check` always agree. A broken `skelfmt.toml` is an error response naming it.
fn format_options(uri: &Uri) -> Result<skel_fmt::FormatOptions> {
    let Some(path) = uri.to_file_path() else {
        return Ok(skel_fmt::FormatOptions::default()); // an untitled buffer
    };
    skel_fmt::config::options_for_file(&path).map_err(|message| Error {
        code: ErrorCode::ServerError(-32803), // RequestFailed
        message: format!("skelfmt: {message}").into(),
        data: None,
    })
}

impl Backend {
    /// A rename started on a joint's name in a script: the joint is renamed where it is
    /// declared, so everything a rename from the skeleton edits is edited.
    async fn rename_from_script(
        &self,
        at: TextDocumentPositionParams,
        new_name: String,
    ) -> Result<Option<WorkspaceEdit>> {
        let snap = self.script_snapshot(&at.text_document.uri).await?;
        let Some(figure_key) = snap.figure.as_ref().map(|f| f.key.clone()) else {
            return Err(invalid(
                "this script moves a bundled figure (or none): there are no files to rename the joint in"
                    .to_string(),
            ));
        };
        let scripts = self.lock().scripts_of(&figure_key);
        compute(move || {
            let offset = snap.offset(at.position);
            let figure = snap.figure.as_ref().expect("checked above");
            let place = skel_ide::script_joint_at(&snap.analysis, offset)
                .and_then(|_| skel_ide::script_definition(&snap.analysis, offset).pop())
                .ok_or_else(|| "there is no joint of the figure here to rename".to_string())?;
            rename_everywhere(
                figure,
                place.side,
                place.start,
                &new_name,
                &scripts,
                snap.encoding,
            )
            .map(Some)
        })
        .await?
        .map_err(invalid)
    }
}

/// Renames the joint under `offset` in a figure's file: in the skeleton, the coordinates and
/// every script that moves the figure ([`State::scripts_of`]).
fn rename_everywhere(
    snap: &Snapshot,
    side: Side,
    offset: usize,
    new_name: &str,
    scripts: &[(Uri, Source)],
    encoding: Encoding,
) -> std::result::Result<WorkspaceEdit, String> {
    let edits = skel_ide::rename(&snap.analysis, side, offset, new_name)?;
    let mut edit = workspace_edit(snap, edits);
    let Some(joint) = joint_named_at(snap, side, offset) else {
        return Ok(edit);
    };
    let in_scripts: Vec<(Uri, TextEdit)> =
        script_edits(scripts, &joint, new_name, encoding).collect();
    if !in_scripts.is_empty() && skel_syntax::moves::KEYWORDS.contains(&new_name) {
        return Err(format!(
            "`{new_name}` is a word of the script language, and a script moves `{joint}`: choose another name"
        ));
    }
    let changes = edit.changes.get_or_insert_with(Default::default);
    for (uri, e) in in_scripts {
        changes.entry(uri).or_default().push(e);
    }
    Ok(edit)
}

/// The joint named under `offset` in a figure's file, if one is (what a rename renames).
fn joint_named_at(snap: &Snapshot, side: Side, offset: usize) -> Option<String> {
    let place = skel_ide::prepare_rename(&snap.analysis, side, offset).ok()?;
    let sources = snap.sources();
    let text = &sources.source(place.side)?.text;
    text.get(place.start..place.end).map(str::to_string)
}

/// An edit replacing each use of `joint` in each script with `new_text` (for references, the
/// edits' ranges are the uses).
fn script_edits<'s>(
    scripts: &'s [(Uri, Source)],
    joint: &'s str,
    new_text: &'s str,
    encoding: Encoding,
) -> impl Iterator<Item = (Uri, TextEdit)> + 's {
    scripts.iter().flat_map(move |(uri, source)| {
        skel_ide::joint_uses(&source.text, joint)
            .into_iter()
            .map(move |r| {
                let range = source.index.range(&source.text, r.start, r.end, encoding);
                (uri.clone(), TextEdit::new(range, new_text.to_string()))
            })
    })
}

fn workspace_edit(snap: &Snapshot, edits: Vec<(skel_ide::Place, String)>) -> WorkspaceEdit {
    let mut changes: std::collections::HashMap<Uri, Vec<TextEdit>> = Default::default();
    let sources = snap.sources();
    for (place, text) in edits {
        if let Some(uri) = uri_of(&snap.key, place.side) {
            changes
                .entry(uri)
                .or_default()
                .push(TextEdit::new(sources.range(place), text));
        }
    }
    WorkspaceEdit {
        changes: Some(changes),
        ..Default::default()
    }
}

/// Skeleton files under the workspace folders (at most a few thousand, for workspace
/// symbols), by the one folder walker the command line uses (`.gitignore` honoured, loops
/// not walked; docs/files.md).
fn skeletons_under(roots: &[std::path::PathBuf]) -> Vec<Uri> {
    skel_files::Search {
        extensions: &["skel"],
        max_files: 2000,
    }
    .run(roots)
    .files
    .iter()
    .filter_map(Uri::from_file_path)
    .collect()
}
