//! Pictures as SVG: a still picture, and an animated SVG that plays a sequence in any
//! browser (SMIL, discrete visibility per frame, looping).

use crate::scene::{Anchor, Cell, Picture, Prim};
use skel_diagnostics::decimal;
use std::fmt::Write;

/// A number for SVG: two decimals at most, no trailing zeros.
fn n(v: f64) -> String {
    decimal(v, 2)
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn opacity(a: f64) -> String {
    if a >= 0.999 {
        String::new()
    } else {
        format!(" opacity=\"{}\"", n(a))
    }
}

/// Writes primitives; a `Clip` opens a group clipped to its cell (closing the one before),
/// and the list's end closes it.
fn prims(out: &mut String, prims: &[Prim], clips: &[Cell]) {
    let mut open = false;
    for prim in prims {
        let _ = match prim {
            Prim::Clip(cell) => {
                if open {
                    out.push_str("</g>\n");
                }
                open = true;
                let id = clips.iter().position(|c| c == cell).unwrap_or(0);
                writeln!(out, "<g clip-path=\"url(#cell{id})\">")
            }
            Prim::Line { a, b, width, color } => writeln!(
                out,
                "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{}\"{}/>",
                n(a.x),
                n(a.y),
                n(b.x),
                n(b.y),
                color.hex(),
                n(*width),
                opacity(color.a)
            ),
            Prim::Dot {
                centre,
                radius,
                color,
            } => writeln!(
                out,
                "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\"{}/>",
                n(centre.x),
                n(centre.y),
                n(*radius),
                color.hex(),
                opacity(color.a)
            ),
            Prim::Text {
                at,
                text,
                size,
                color,
                anchor,
            } => writeln!(
                out,
                "<text x=\"{}\" y=\"{}\" font-size=\"{}\" fill=\"{}\"{}{}>{}</text>",
                n(at.x),
                n(at.y),
                n(*size),
                color.hex(),
                opacity(color.a),
                if *anchor == Anchor::Middle {
                    " text-anchor=\"middle\""
                } else {
                    ""
                },
                escape(text)
            ),
        };
    }
    if open {
        out.push_str("</g>\n");
    }
}

/// Every cell clipped to, once each, in order of first use.
fn clips_of<'a>(lists: impl IntoIterator<Item = &'a [Prim]>) -> Vec<Cell> {
    let mut clips: Vec<Cell> = Vec::new();
    for prim in lists.into_iter().flatten() {
        if let Prim::Clip(cell) = prim {
            if !clips.contains(cell) {
                clips.push(*cell);
            }
        }
    }
    clips
}

/// The clip paths the picture's groups refer to.
fn clip_paths(out: &mut String, clips: &[Cell]) {
    if clips.is_empty() {
        return;
    }
    out.push_str("<defs>\n");
    for (id, cell) in clips.iter().enumerate() {
        let _ = writeln!(
            out,
            "<clipPath id=\"cell{id}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
            n(cell.origin.x),
            n(cell.origin.y),
            n(cell.width),
            n(cell.height)
        );
    }
    out.push_str("</defs>\n");
}

fn header(out: &mut String, picture: &Picture, title: &str) {
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" stroke-linecap=\"round\" font-family=\"sans-serif\">",
        w = picture.width,
        h = picture.height
    );
    let _ = writeln!(out, "<title>{}</title>", escape(title));
    let _ = writeln!(
        out,
        "<rect width=\"100%\" height=\"100%\" fill=\"{}\"/>",
        picture.background.hex()
    );
}

/// A still picture.
pub fn to_svg(picture: &Picture, title: &str) -> String {
    let mut out = String::new();
    header(&mut out, picture, title);
    let clips = clips_of([picture.prims.as_slice()]);
    clip_paths(&mut out, &clips);
    prims(&mut out, &picture.prims, &clips);
    out.push_str("</svg>\n");
    out
}

/// An animated SVG: the shared picture once, then one group per frame, each visible for
/// `1/fps` seconds in turn, looping.
pub fn to_animated_svg(shared: &Picture, frames: &[Vec<Prim>], fps: f64, title: &str) -> String {
    let mut out = String::new();
    header(&mut out, shared, title);
    let clips =
        clips_of(std::iter::once(shared.prims.as_slice()).chain(frames.iter().map(Vec::as_slice)));
    clip_paths(&mut out, &clips);
    prims(&mut out, &shared.prims, &clips);
    let count = frames.len().max(1);
    let total = count as f64 / fps;
    for (i, frame) in frames.iter().enumerate() {
        let (t0, t1) = (i as f64 / count as f64, (i + 1) as f64 / count as f64);
        let (values, times) = if count == 1 {
            ("visible".to_string(), "0".to_string())
        } else if i == 0 {
            (
                "visible;hidden".to_string(),
                format!("0;{}", decimal(t1, 6)),
            )
        } else if i + 1 == count {
            (
                "hidden;visible".to_string(),
                format!("0;{}", decimal(t0, 6)),
            )
        } else {
            (
                "hidden;visible;hidden".to_string(),
                format!("0;{};{}", decimal(t0, 6), decimal(t1, 6)),
            )
        };
        let _ = writeln!(
            out,
            "<g id=\"f{i}\" visibility=\"{}\"><animate attributeName=\"visibility\" calcMode=\"discrete\" values=\"{values}\" keyTimes=\"{times}\" dur=\"{}s\" repeatCount=\"indefinite\"/>",
            if i == 0 { "visible" } else { "hidden" },
            decimal(total, 6)
        );
        prims(&mut out, frame, &clips);
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    out
}
