//! The live preview's protocol (docs/lsp.md, "Preview"): two requests of skel's own, which any
//! client may send.
//!
//! - `skel/preview` `{ textDocument }` → the frames to show beside that document: a script's
//!   run, or its figure at rest for a `.skel` or `.coords` file; with the statement that made
//!   each frame and each joint's declaration. When there is nothing to show (errors, no
//!   figure) the answer says why, and a client keeps showing what it had.
//! - `skel/player` → the player page (`skelsim play`'s, skel-render's `player.html`), for a
//!   client to draw the frames with: the one drawing code of the player and the preview.

use crate::convert::Sources;
use serde::{Deserialize, Serialize};
use skel_ide::{Preview, Side};
use tower_lsp_server::ls_types as lsp;

pub const PREVIEW: &str = "skel/preview";
pub const PLAYER: &str = "skel/player";

#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct PreviewParams {
    pub text_document: lsp::TextDocumentIdentifier,
}

/// The answer to `skel/preview`.
#[derive(Debug, Default, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct PreviewResult {
    pub uri: Option<lsp::Uri>,
    /// The version of the document the frames are of (`null` for a file only on disk).
    pub version: Option<i32>,
    /// `skel-frames` version 1 (docs/movement.md); `null` when there is nothing to show.
    pub frames: Option<skel_frames::Frames>,
    /// Why there is nothing to show, when `frames` is `null`.
    pub reason: Option<String>,
    /// The statements that made the frames, in frame order.
    pub statements: Vec<StatementResult>,
    /// Each joint's declaration in the skeleton, by the index of `frames.joints` (`null` for
    /// a bundled figure, whose files the client cannot open).
    pub joints: Vec<Option<lsp::Location>>,
    /// Frames the whole script makes (more than `frames` holds when the budget cut it).
    pub total: u64,
    /// Set when the budget cut the run short: what to tell the user.
    pub cut_short: Option<String>,
}

/// Frames `first .. first + count` were made by the statement at `range` of the script.
#[derive(Debug, Serialize)]
pub struct StatementResult {
    pub first: u64,
    pub count: u64,
    pub range: lsp::Range,
}

#[derive(Debug, Serialize)]
pub struct PlayerResult {
    pub html: String,
}

/// The protocol's form of a preview, with places mapped through `sources`.
pub fn to_result(preview: Preview, sources: &Sources<'_>, side: Side) -> PreviewResult {
    let source = sources.source(side);
    PreviewResult {
        uri: None,
        version: source.and_then(|s| s.version),
        statements: preview
            .statements
            .iter()
            .map(|s| StatementResult {
                first: s.first,
                count: s.count,
                range: sources.range(skel_ide::Place {
                    side: Side::Script,
                    start: s.start,
                    end: s.end,
                }),
            })
            .collect(),
        joints: preview
            .joints
            .iter()
            .map(|p| p.and_then(|p| sources.location(p)))
            .collect(),
        total: preview.total,
        cut_short: preview.cut_short,
        frames: Some(preview.frames),
        reason: None,
    }
}

/// The answer when there is nothing to show.
pub fn nothing(reason: &str, version: Option<i32>) -> PreviewResult {
    PreviewResult {
        version,
        reason: Some(reason.to_string()),
        ..PreviewResult::default()
    }
}

/// The player page, with no frames in it: the client sends them (docs/lsp.md).
pub fn player() -> PlayerResult {
    PlayerResult {
        html: skel_render::player::player_html(EMPTY_FRAMES, "skel preview"),
    }
}

const EMPTY_FRAMES: &str =
    r#"{"format":"skel-frames","version":1,"fps":30,"joints":[],"frames":[]}"#;
