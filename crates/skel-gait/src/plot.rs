//! SVG pictures of an analysis, as strings (the caller writes them):
//! - [`footfalls`]: which feet are down over time, one row per foot, a black bar for each
//!   contact (the gait diagram of Hildebrand and of Muybridge's plates);
//! - [`angle_plot`]: one joint's sagittal angle over the normalised cycle, every leg's mean
//!   curve, with the normative mean and ±1 SD band of the speed group when norms are given,
//!   and each leg's toe-off.

use crate::analysis::Analysis;
use crate::angles::{Cycle, CYCLE_POINTS};
use crate::norms::Norms;
use std::fmt::Write;

const WIDTH: f64 = 720.0;
const LEFT: f64 = 120.0;
const RIGHT: f64 = 24.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 48.0;
const ROW: f64 = 30.0;
/// A colour per leg, then repeating.
const COLOURS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
];

/// The three sagittal angles a plot can show.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Joint {
    Hip,
    Knee,
    Ankle,
}

impl Joint {
    pub const ALL: [Joint; 3] = [Joint::Hip, Joint::Knee, Joint::Ankle];

    pub fn name(self) -> &'static str {
        ["hip", "knee", "ankle"][self as usize]
    }

    fn title(self) -> &'static str {
        [
            "hip flexion (+) / extension (−): the thigh against the vertical",
            "knee flexion (+) / extension (−)",
            "ankle dorsiflexion (+) / plantarflexion (−)",
        ][self as usize]
    }
}

/// Numbers in SVG: two decimals are sub-pixel.
fn n(v: f64) -> String {
    let text = format!("{v:.2}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn header(out: &mut String, height: f64, title: &str) {
    let _ = write!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" \
         font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n\
         <text x=\"{x}\" y=\"22\" font-size=\"14\">{title}</text>\n",
        w = n(WIDTH),
        h = n(height),
        x = n(LEFT),
    );
}

/// Tick values from `lo` to `hi` at a round step, about `count` of them.
fn ticks(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    let raw = (hi - lo).max(1e-9) / count as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * magnitude);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// The footfall diagram: a row per foot, time across, black where the foot is down.
pub fn footfalls(analysis: &Analysis) -> String {
    let rows = analysis.feet.len() as f64;
    let height = TOP + rows * ROW + BOTTOM;
    let seconds = (analysis.frames - 1).max(1) as f64 / analysis.fps;
    let x = |t: f64| LEFT + (WIDTH - LEFT - RIGHT) * t / seconds;
    let mut out = String::new();
    header(
        &mut out,
        height,
        "Footfalls: each foot's contacts with the ground over time",
    );
    for (i, (foot, events)) in analysis.feet.iter().zip(&analysis.events).enumerate() {
        let y = TOP + i as f64 * ROW;
        let _ = writeln!(
            out,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{} ({})</text>",
            n(LEFT - 8.0),
            n(y + ROW * 0.62),
            escape(&foot.name),
            escape(&foot.side)
        );
        let _ = writeln!(
            out,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#eeeeee\"/>",
            n(LEFT),
            n(y + 4.0),
            n(WIDTH - LEFT - RIGHT),
            n(ROW - 8.0)
        );
        for c in &events.contacts {
            let (a, b) = (
                c.start as f64 / analysis.fps,
                (c.end - 1) as f64 / analysis.fps,
            );
            let _ = writeln!(
                out,
                "<rect class=\"contact\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"black\"/>",
                n(x(a)),
                n(y + 4.0),
                n((x(b) - x(a)).max(1.0)),
                n(ROW - 8.0)
            );
        }
    }
    let base = TOP + rows * ROW;
    axis_line(&mut out, base);
    for t in ticks(0.0, seconds, 8) {
        tick(&mut out, x(t), base, &n(t));
    }
    let _ = writeln!(
        out,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">time (s)</text>\n</svg>",
        n((LEFT + WIDTH - RIGHT) / 2.0),
        n(base + 36.0)
    );
    out
}

fn axis_line(out: &mut String, y: f64) {
    let _ = writeln!(
        out,
        "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"black\"/>",
        n(LEFT),
        n(WIDTH - RIGHT),
        y = n(y)
    );
}

fn tick(out: &mut String, x: f64, y: f64, label: &str) {
    let _ = writeln!(
        out,
        "<line x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\" stroke=\"black\"/>\
         <text x=\"{x}\" y=\"{}\" text-anchor=\"middle\">{label}</text>",
        n(y),
        n(y + 5.0),
        n(y + 18.0),
        x = n(x)
    );
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn polyline(points: impl Iterator<Item = (f64, f64)>) -> String {
    points
        .map(|(x, y)| format!("{},{}", n(x), n(y)))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The curves one angle plot draws: each leg's mean, and the norm's mean and SD.
struct Curves<'a> {
    legs: Vec<(&'a str, &'a Cycle, f64)>,
    norm: Option<Cycle>,
}

fn curves<'a>(analysis: &'a Analysis, joint: Joint, norms: Option<&Norms>) -> Curves<'a> {
    let legs = analysis
        .sagittal
        .legs
        .iter()
        .map(|leg| {
            let cycle = match joint {
                Joint::Hip => &leg.hip,
                Joint::Knee => &leg.knee,
                Joint::Ankle => &leg.ankle,
            };
            (
                analysis.feet[leg.foot].side.as_str(),
                cycle,
                leg.toe_off_percent,
            )
        })
        .collect();
    let group = analysis.score.as_ref().map(|s| s.group);
    let norm = norms.zip(group).map(|(norms, group)| {
        let g = norms.group(group);
        match joint {
            Joint::Hip => g.thigh(),
            Joint::Knee => g.knee.clone(),
            Joint::Ankle => g.ankle.clone(),
        }
    });
    Curves { legs, norm }
}

/// One joint's angle over the normalised cycle: each leg's mean curve, the normative band.
pub fn angle_plot(analysis: &Analysis, joint: Joint, norms: Option<&Norms>) -> String {
    let curves = curves(analysis, joint, norms);
    let height = 360.0;
    let (plot_top, plot_bottom) = (TOP + 20.0, height - BOTTOM);
    let mut values: Vec<f64> = curves
        .legs
        .iter()
        .flat_map(|(_, c, _)| c.mean.iter().copied())
        .collect();
    if let Some(norm) = &curves.norm {
        values.extend(
            norm.mean
                .iter()
                .zip(&norm.sd)
                .flat_map(|(m, s)| [m - s, m + s]),
        );
    }
    let lo = (values.iter().copied().fold(f64::INFINITY, f64::min) / 10.0).floor() * 10.0;
    let hi = (values.iter().copied().fold(f64::NEG_INFINITY, f64::max) / 10.0).ceil() * 10.0;
    let (lo, hi) = if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (-10.0, 10.0)
    };
    let x = |p: f64| LEFT + (WIDTH - LEFT - RIGHT) * p / 100.0;
    let y = |deg: f64| plot_bottom - (plot_bottom - plot_top) * (deg - lo) / (hi - lo);
    let percent = |i: usize| 100.0 * i as f64 / (CYCLE_POINTS - 1) as f64;
    let mut out = String::new();
    header(&mut out, height, joint.title());
    if let Some(norm) = &curves.norm {
        let upper = (0..CYCLE_POINTS).map(|i| (x(percent(i)), y(norm.mean[i] + norm.sd[i])));
        let lower = (0..CYCLE_POINTS)
            .rev()
            .map(|i| (x(percent(i)), y(norm.mean[i] - norm.sd[i])));
        let _ = writeln!(
            out,
            "<polygon class=\"norm-band\" points=\"{}\" fill=\"#cccccc\" fill-opacity=\"0.6\"/>\n\
             <polyline class=\"norm-mean\" points=\"{}\" fill=\"none\" stroke=\"#555555\" stroke-dasharray=\"5,4\"/>",
            polyline(upper.chain(lower)),
            polyline((0..CYCLE_POINTS).map(|i| (x(percent(i)), y(norm.mean[i]))))
        );
    }
    for t in ticks(lo, hi, 6) {
        let _ = writeln!(
            out,
            "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#dddddd\"/>\
             <text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}°</text>",
            n(LEFT),
            n(WIDTH - RIGHT),
            n(LEFT - 6.0),
            n(y(t) + 4.0),
            n(t),
            y = n(y(t))
        );
    }
    for (k, (side, cycle, toe_off)) in curves.legs.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let _ = writeln!(
            out,
            "<polyline class=\"leg\" points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\"/>\n\
             <line x1=\"{tx}\" y1=\"{}\" x2=\"{tx}\" y2=\"{}\" stroke=\"{colour}\" stroke-dasharray=\"2,3\"/>\n\
             <text x=\"{}\" y=\"{}\" fill=\"{colour}\">{} (toe-off {}%)</text>",
            polyline((0..CYCLE_POINTS).map(|i| (x(percent(i)), y(cycle.mean[i])))),
            n(plot_top),
            n(plot_bottom),
            n(LEFT + 8.0 + 200.0 * k as f64),
            n(TOP + 8.0),
            escape(side),
            n(toe_off.round()),
            tx = n(x(*toe_off)),
        );
    }
    if curves.norm.is_some() {
        let _ = writeln!(
            out,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#555555\">norm ±1 SD (Schwartz et al. 2008)</text>",
            n(WIDTH - RIGHT),
            n(TOP + 8.0)
        );
    }
    axis_line(&mut out, plot_bottom);
    for p in (0..=100).step_by(10) {
        tick(&mut out, x(p as f64), plot_bottom, &p.to_string());
    }
    let _ = writeln!(
        out,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">gait cycle (%), from initial contact</text>\n</svg>",
        n((LEFT + WIDTH - RIGHT) / 2.0),
        n(height - 10.0)
    );
    out
}
