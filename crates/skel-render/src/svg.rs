//! Pictures as SVG: a still picture, and an animated SVG that plays a sequence in any
//! browser (SMIL, discrete visibility per frame, looping).

use crate::scene::{Anchor, Picture, Prim};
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

fn prims(out: &mut String, prims: &[Prim]) {
    for prim in prims {
        let _ = match prim {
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
    prims(&mut out, &picture.prims);
    out.push_str("</svg>\n");
    out
}

/// An animated SVG: the shared picture once, then one group per frame, each visible for
/// `1/fps` seconds in turn, looping.
pub fn to_animated_svg(shared: &Picture, frames: &[Vec<Prim>], fps: f64, title: &str) -> String {
    let mut out = String::new();
    header(&mut out, shared, title);
    prims(&mut out, &shared.prims);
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
        prims(&mut out, frame);
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    out
}
