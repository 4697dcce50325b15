//! The server's documents and analyses.
//!
//! A figure is a pair of files, `foo.skel` and `foo.coords` in one folder; each is the open
//! document if the editor has it open, else the file on disk (read when first needed, and
//! re-read when the client reports that it changed). Analyses are cached per figure and
//! tagged with a generation that every change bumps, so stale work is recognised and dropped.
//!
//! A movement script (`.moves`) is not part of a figure: it moves one. `NAME.moves` and
//! `NAME-anything.moves` move `NAME.skel` (with `NAME.coords`) in the same folder, open or on
//! disk, else the bundled figure `NAME` ([`State::script_figure`]). A script's generation is
//! kept under its whole URI, which no figure key can be (figure keys have no extension).

use crate::line_index::{Encoding, LineIndex};
use skel_ide::{Analysis, ScriptAnalysis, Side};
use skel_syntax::ParsedCoords;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};
use tower_lsp_server::ls_types::Uri;

/// An open document.
pub struct Document {
    pub text: String,
    pub version: i32,
    pub index: Arc<LineIndex>,
    /// The text as shared with analyses and requests, made once per version (so that a
    /// request on a large document does not copy it); `None` after a change.
    pub shared: Option<Source>,
}

impl Document {
    pub fn new(text: String, version: i32) -> Document {
        Document {
            index: Arc::new(LineIndex::new(&text)),
            text,
            version,
            shared: None,
        }
    }

    /// The current text as a [`Source`].
    pub fn source(&mut self) -> Source {
        let (text, index, version) = (&self.text, &self.index, self.version);
        self.shared
            .get_or_insert_with(|| {
                Source::new(Arc::from(text.as_str()), index.clone(), Some(version))
            })
            .clone()
    }
}

/// The text of one side of a figure, with its line index.
#[derive(Clone)]
pub struct Source {
    pub text: Arc<str>,
    pub index: Arc<LineIndex>,
    pub version: Option<i32>,
    /// The text parsed as a coordinate file, once needed: kept with the text, so that
    /// re-checking a figure after a change to its skeleton does not parse it again.
    pub parsed_coords: Arc<OnceLock<ParsedCoords>>,
}

impl Source {
    pub fn new(text: Arc<str>, index: Arc<LineIndex>, version: Option<i32>) -> Source {
        Source {
            text,
            index,
            version,
            parsed_coords: Default::default(),
        }
    }

    /// The text parsed as a coordinate file.
    pub fn coords(&self) -> &ParsedCoords {
        self.parsed_coords
            .get_or_init(|| skel_syntax::parse_coords(&self.text, Side::Coords.file_id()))
    }
}

/// A figure's key: its URI without the extension. A URI with neither extension (an editor's
/// untitled buffer in skel mode, `notes.txt` opened as skel) is a skeleton on its own: its key
/// is the whole URI followed by a NUL, which no URI contains.
pub type Key = String;

#[derive(Default)]
pub struct State {
    pub encoding: Option<Encoding>,
    pub open: HashMap<Uri, Document>,
    /// Files on disk that are not open, as last read, with the stamp they had then (`None`
    /// for the source when the file did not exist).
    pub disk: HashMap<PathBuf, (Option<Source>, Stamp)>,
    pub generation: HashMap<Key, u64>,
    pub analyses: HashMap<Key, (u64, Arc<Analysis>)>,
    /// Scripts' analyses: (script generation, the figure's id and generation, analysis).
    pub script_analyses: HashMap<Uri, (u64, String, u64, Arc<ScriptAnalysis>)>,
    /// The bundled figures' analyses, made once each.
    pub bundled: HashMap<&'static str, Arc<Analysis>>,
    /// Workspace folders, for workspace symbols.
    pub roots: Vec<PathBuf>,
    /// Whether the client offered dynamic registration of file watchers.
    pub register_watchers: bool,
    pub shut_down: bool,
}

pub fn side_of(uri: &Uri) -> Side {
    if is_script(uri) {
        Side::Script
    } else if uri.as_str().ends_with(".coords") {
        Side::Coords
    } else {
        Side::Skeleton
    }
}

/// Whether a document is a movement script.
pub fn is_script(uri: &Uri) -> bool {
    uri.as_str().ends_with(".moves")
}

/// A script's key for its generation: its whole URI.
pub fn script_key(uri: &Uri) -> Key {
    uri.as_str().to_string()
}

/// The figure a script moves.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ScriptFigure {
    /// `NAME.skel` in the script's folder: the figure's key, and `NAME`.
    Local(Key, String),
    /// The bundled figure of that name.
    Bundled(&'static str),
    /// None: the skeleton files looked for.
    Missing(Vec<String>),
}

/// The figure keys a script could move, best first (see [`skel_ide::figure_candidates`]),
/// with each candidate's name.
pub fn script_candidates(uri: &Uri) -> Vec<(Key, String)> {
    let s = uri.as_str();
    let (dir, file) = match s.rfind('/') {
        Some(i) => (&s[..=i], &s[i + 1..]),
        None => ("", s),
    };
    skel_ide::figure_candidates(file)
        .into_iter()
        .map(|name| (format!("{dir}{name}"), name))
        .collect()
}

/// A file name taken from a URI, as a person reads it in a message: `élan.skel`, not
/// `%C3%A9lan.skel`.
pub fn display_name(uri_part: &str) -> String {
    percent_encoding::percent_decode_str(uri_part)
        .decode_utf8_lossy()
        .into_owned()
}

/// The figure a document belongs to.
pub fn key_of(uri: &Uri) -> Key {
    let s = uri.as_str();
    match s
        .strip_suffix(".coords")
        .or_else(|| s.strip_suffix(".skel"))
    {
        Some(base) => base.to_string(),
        None => format!("{s}\0"),
    }
}

/// The URI of one side of a figure.
pub fn uri_of(key: &Key, side: Side) -> Option<Uri> {
    if let Some(alone) = key.strip_suffix('\0') {
        // A skeleton without a coordinate file.
        return match side {
            Side::Skeleton => alone.parse().ok(),
            Side::Coords | Side::Script => None,
        };
    }
    let ext = match side {
        Side::Skeleton => ".skel",
        Side::Coords => ".coords",
        Side::Script => return None,
    };
    format!("{key}{ext}").parse().ok()
}

impl State {
    pub fn encoding(&self) -> Encoding {
        self.encoding.unwrap_or(Encoding::Utf16)
    }

    pub fn bump(&mut self, key: &Key) -> u64 {
        let g = self.generation.entry(key.clone()).or_insert(0);
        *g += 1;
        *g
    }

    pub fn current(&self, key: &Key) -> u64 {
        self.generation.get(key).copied().unwrap_or(0)
    }

    /// The text of a document: open, or on disk (as last read; see [`State::refresh_disk`]).
    pub fn source(&mut self, uri: &Uri) -> Option<Source> {
        if let Some(doc) = self.open.get_mut(uri) {
            return Some(doc.source());
        }
        let path = uri.to_file_path()?.into_owned();
        if let Some((cached, _)) = self.disk.get(&path) {
            return cached.clone();
        }
        let stamp = stamp(&path);
        let source = read_disk(&path);
        self.disk.insert(path, (source.clone(), stamp));
        source
    }

    /// Drops what was read from disk for a figure's files that are not open when a file
    /// changed since (its modification time or size), appeared or disappeared; true if any
    /// did. Clients without file watching (Neovim 0.7 has none) tell the server nothing, so
    /// every analysis of a figure checks its files on disk this way first: one `stat` each.
    pub fn refresh_disk(&mut self, key: &Key) -> bool {
        let mut changed = false;
        for side in [Side::Skeleton, Side::Coords] {
            let Some(uri) = uri_of(key, side) else {
                continue;
            };
            if self.open.contains_key(&uri) {
                continue;
            }
            let Some(path) = uri.to_file_path() else {
                continue;
            };
            let stale = self
                .disk
                .get(path.as_ref())
                .is_some_and(|(_, was)| *was != stamp(&path));
            if stale {
                self.disk.remove(path.as_ref());
                changed = true;
            }
        }
        changed
    }

    /// Forgets what was read from disk for a file, so the next use reads it again.
    pub fn forget_disk(&mut self, uri: &Uri) {
        if let Some(path) = uri.to_file_path() {
            self.disk.remove(path.as_ref());
        }
    }

    /// The figure a script moves: the first candidate whose skeleton is open or on disk,
    /// else the first that names a bundled figure.
    pub fn script_figure(&mut self, uri: &Uri) -> ScriptFigure {
        let candidates = script_candidates(uri);
        for (key, name) in &candidates {
            let exists = uri_of(key, Side::Skeleton).is_some_and(|u| self.source(&u).is_some());
            if exists {
                return ScriptFigure::Local(key.clone(), name.clone());
            }
        }
        for (_, name) in &candidates {
            if let Some(&(bundled, _, _)) = skel_model::bundled::FIGURES
                .iter()
                .find(|(n, _, _)| n == name)
            {
                return ScriptFigure::Bundled(bundled);
            }
        }
        ScriptFigure::Missing(
            candidates
                .into_iter()
                .map(|(_, name)| format!("{name}.skel"))
                .collect(),
        )
    }

    /// The scripts that move the figure `key`, with their texts: every `.moves` file in the
    /// figure's folder, on disk or open (unsaved ones too), whose figure
    /// ([`State::script_figure`]) is this one. A rename of a joint edits them, and its
    /// references include them.
    pub fn scripts_of(&mut self, key: &Key) -> Vec<(Uri, Source)> {
        let Some(folder) = uri_of(key, Side::Skeleton)
            .and_then(|u| u.to_file_path().map(|p| p.into_owned()))
            .and_then(|p| p.parent().map(std::path::Path::to_path_buf))
        else {
            return Vec::new();
        };
        let on_disk = std::fs::read_dir(&folder)
            .map(|entries| {
                entries
                    .flatten()
                    .map(|e| e.path())
                    .filter(|p| p.extension().is_some_and(|e| e == "moves"))
                    .filter_map(|p| Uri::from_file_path(&p))
                    .collect::<Vec<_>>()
            })
            .unwrap_or_default();
        let open = self.open.keys().filter(|u| {
            is_script(u)
                && u.to_file_path()
                    .is_some_and(|p| p.parent() == Some(folder.as_path()))
        });
        let mut scripts: Vec<Uri> = on_disk.into_iter().chain(open.cloned()).collect();
        scripts.sort_by(|a, b| a.as_str().cmp(b.as_str()));
        scripts.dedup();
        let mut out = Vec::new();
        for uri in scripts {
            let moves_it =
                matches!(self.script_figure(&uri), ScriptFigure::Local(k, _) if &k == key);
            if let Some(source) = self.source(&uri).filter(|_| moves_it) {
                out.push((uri, source));
            }
        }
        out
    }

    /// Both sides' texts of a figure, for an analysis.
    pub fn sources(&mut self, key: &Key) -> (Option<Source>, Option<Source>) {
        let skel = uri_of(key, Side::Skeleton).and_then(|u| self.source(&u));
        let coords = uri_of(key, Side::Coords).and_then(|u| self.source(&u));
        (skel, coords)
    }
}

/// What tells that a file on disk changed: its modification time and size, `None` when it
/// does not exist.
pub type Stamp = Option<(std::time::SystemTime, u64)>;

fn stamp(path: &std::path::Path) -> Stamp {
    let meta = std::fs::metadata(path).ok()?;
    Some((meta.modified().ok()?, meta.len()))
}

/// Reads a file that is not open. Files over 64 MiB and invalid UTF-8 are read lossily so the
/// server never fails on them.
fn read_disk(path: &std::path::Path) -> Option<Source> {
    let bytes = std::fs::read(path).ok()?;
    let text = String::from_utf8_lossy(&bytes).into_owned();
    let index = LineIndex::new(&text);
    Some(Source::new(Arc::from(text), Arc::new(index), None))
}

/// Computes the analysis of a figure from its sources.
pub fn analyse(skel: Option<&Source>, coords: Option<&Source>) -> Analysis {
    Analysis::with_parsed_coords(
        skel.map(|s| &*s.text),
        coords.map(|c| (&*c.text, c.coords())),
    )
}
