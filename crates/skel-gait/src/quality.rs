//! What the eye catches in synthesised motion: feet that slide while they support, feet
//! that skate (the motion-synthesis literature's ratio), joints below the ground, angles
//! past their ranges, and segments that change length.

use crate::feet::{height, horizontal, Foot, Scale};
use glam::DVec3;
use serde::Serialize;
use skel_frames::Frames;

/// Foot slip: how far a supporting point moves horizontally while it supports.
///
/// A point supports in a frame when its foot is down (in one of its contacts), it touches
/// the ground (within 1 mm of its floor, for a 1.75 m figure), and it is its foot's lowest
/// point (or within a thousandth of the figure's height of it, so that a flat foot's heel
/// and toe both support). Its own speed plays no part: a foot sliding fast while it carries
/// the figure slips. (A foot sliding faster than the skating speed all through its stance
/// is never planted, so it has no contact: it shows as skating, and as stance missing.)
/// Each run of frames in which one point supports is one support; its slip is the farthest
/// the point gets, horizontally, from where the support began. A foot rolling over its
/// heel, ball and toe hands the support on: the heel rising behind the ball is not slipping.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Slip {
    pub supports: usize,
    /// Figure units.
    pub max: f64,
    pub mean: f64,
    /// Percent of the mean stride length (`None` without a stride).
    pub max_percent_of_stride: Option<f64>,
    pub mean_percent_of_stride: Option<f64>,
    /// Where the largest slip ends: `(foot index, frame)`.
    pub worst: Option<(usize, usize)>,
}

/// The skating ratio: the share of frame pairs `(t, t + 1)` in which a foot joint is in
/// contact in both frames (under [`Scale::contact_height`]) and moves horizontally faster
/// than [`Scale::skating_speed`].
#[derive(Clone, Debug, Default, Serialize)]
pub struct Skating {
    pub pairs: usize,
    /// Pairs in which some foot joint is in contact in both frames.
    pub contact_pairs: usize,
    pub skating_pairs: usize,
    /// `skating_pairs / pairs`.
    pub ratio: f64,
    /// `skating_pairs / contact_pairs` (0 without contact).
    pub ratio_in_contact: f64,
}

/// The lowest any joint goes below the ground.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Penetration {
    /// How far below the ground the lowest joint goes (0 when nothing is below).
    pub depth: f64,
    /// `(joint name, frame)` of the deepest point.
    pub worst: Option<(String, usize)>,
    /// Frames in which some joint is more than a thousandth of the figure's height below.
    pub frames_below: usize,
}

/// One joint axis's declared range, in degrees.
pub type Range = (f64, f64);

/// The declared ranges, per joint per declared axis (`None`: any angle), to check the
/// frames' angles against.
#[derive(Clone, Debug, Default)]
pub struct Limits {
    pub ranges: Vec<Vec<Option<Range>>>,
}

impl Limits {
    /// The ranges a checked figure declares.
    pub fn from_figure(figure: &skel_model::Figure) -> Limits {
        Limits {
            ranges: figure
                .axes
                .iter()
                .map(|axes| {
                    axes.iter()
                        .map(|decl| match decl.range {
                            skel_model::AngleRange::Limited { min, max } => Some((min, max)),
                            skel_model::AngleRange::Free => None,
                        })
                        .collect()
                })
                .collect(),
        }
    }
}

/// Angles past their declared ranges.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Excursions {
    /// `(frame, joint, axis)` triples past their range.
    pub count: usize,
    /// Degrees past the range, at the worst.
    pub max: f64,
    /// `(joint name, axis, frame)` of the worst.
    pub worst: Option<(String, String, usize)>,
}

/// How much segments change length (a rigid segment should not). The links from the top
/// node are left out: the top node is not a bone, and a pivot may move what hangs from it.
#[derive(Clone, Debug, Default, Serialize)]
pub struct SegmentDrift {
    /// The largest change from frame 0, in figure units.
    pub max: f64,
    /// The largest change as a share of the segment's length, in percent (segments shorter
    /// than a millionth of the figure's height are left out).
    pub max_percent: f64,
    /// `(joint name, frame)`: the segment from this joint's parent to it.
    pub worst: Option<(String, usize)>,
}

/// Everything the quality checks measure: slip, skating, penetration, limits, segment drift.
#[derive(Clone, Debug, Serialize)]
pub struct Quality {
    pub slip: Slip,
    pub skating: Skating,
    pub penetration: Penetration,
    /// `None` when no ranges were given (frames do not carry them).
    pub limits: Option<Excursions>,
    pub segments: SegmentDrift,
}

/// A point touches the ground within this height of its floor, for a 1.75 m figure: the
/// criterion of skel's walk tests (docs/walking.md), so that a foot still landing, a few
/// millimetres up and moving, is not counted as slipping.
const TOUCH_HEIGHT: f64 = 0.001;

/// Which of the foot's points support in a frame: touching their floor, and the foot's
/// lowest (within a thousandth of the figure's height).
fn supporting(points: &[DVec3], floor: &[f64], scale: &Scale) -> Vec<bool> {
    let lowest = points.iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
    let tie = 1e-3 * scale.height;
    let touch = TOUCH_HEIGHT * scale.height / crate::feet::REFERENCE_HEIGHT;
    points
        .iter()
        .zip(floor)
        .map(|(p, floor)| p.y - floor <= touch && p.y <= lowest + tie)
        .collect()
}

/// The slip of every support of every foot; `tracks` are the feet's contact points per
/// frame, `down` whether each foot is down in each frame (its contacts), `floors` each
/// point's floor.
pub(crate) fn slip(
    tracks: &[Vec<Vec<DVec3>>],
    down: &[Vec<bool>],
    floors: &[Vec<Vec<f64>>],
    scale: &Scale,
    stride: Option<f64>,
) -> Slip {
    let mut result = Slip::default();
    let mut total = 0.0;
    for (index, ((track, down), floor)) in tracks.iter().zip(down).zip(floors).enumerate() {
        let count = track[0].len();
        // Per point: where its current support began, and its farthest from there.
        let mut began: Vec<Option<DVec3>> = vec![None; count];
        let mut worst: Vec<f64> = vec![0.0; count];
        for f in 0..=track.len() {
            let on = match f < track.len() && down[f] {
                true => supporting(&track[f], &floor[f], scale),
                false => vec![false; count],
            };
            for k in 0..count {
                match (began[k], on[k]) {
                    (None, true) => began[k] = Some(track[f][k]),
                    (Some(start), true) => {
                        worst[k] = worst[k].max(horizontal(track[f][k] - start).length());
                        if worst[k] > result.max {
                            result.max = worst[k];
                            result.worst = Some((index, f));
                        }
                    }
                    (Some(_), false) => {
                        result.supports += 1;
                        total += worst[k];
                        began[k] = None;
                        worst[k] = 0.0;
                    }
                    (None, false) => {}
                }
            }
        }
    }
    if result.supports > 0 {
        result.mean = total / result.supports as f64;
    }
    if let Some(stride) = stride.filter(|&s| s > 0.0) {
        result.max_percent_of_stride = Some(100.0 * result.max / stride);
        result.mean_percent_of_stride = Some(100.0 * result.mean / stride);
    }
    result
}

pub(crate) fn skating(frames: &Frames, feet: &[Foot], scale: &Scale) -> Skating {
    let joints: Vec<u32> = feet.iter().flat_map(|f| f.joints.iter().copied()).collect();
    let mut result = Skating {
        pairs: frames.frames.len() - 1,
        ..Skating::default()
    };
    let low = |f: usize, j: u32| height(frames, f, j) - scale.ground < scale.contact_height;
    for t in 0..result.pairs {
        let mut contact = false;
        let mut skate = false;
        for &j in &joints {
            if low(t, j) && low(t + 1, j) {
                contact = true;
                let a = DVec3::from(frames.frames[t].positions[j as usize]);
                let b = DVec3::from(frames.frames[t + 1].positions[j as usize]);
                skate |= horizontal(a - b).length() * frames.fps > scale.skating_speed;
            }
        }
        result.contact_pairs += contact as usize;
        result.skating_pairs += skate as usize;
    }
    if result.pairs > 0 {
        result.ratio = result.skating_pairs as f64 / result.pairs as f64;
    }
    if result.contact_pairs > 0 {
        result.ratio_in_contact = result.skating_pairs as f64 / result.contact_pairs as f64;
    }
    result
}

pub(crate) fn penetration(frames: &Frames, scale: &Scale) -> Penetration {
    let mut result = Penetration::default();
    let tolerance = 1e-3 * scale.height;
    for (f, frame) in frames.frames.iter().enumerate() {
        let mut below = false;
        for (j, p) in frame.positions.iter().enumerate() {
            let depth = scale.ground - p[1];
            below |= depth > tolerance;
            if depth > result.depth {
                result.depth = depth;
                result.worst = Some((frames.joints[j].name.clone(), f));
            }
        }
        result.frames_below += below as usize;
    }
    result
}

pub(crate) fn excursions(frames: &Frames, limits: &Limits) -> Excursions {
    let mut result = Excursions::default();
    for (f, frame) in frames.frames.iter().enumerate() {
        for (j, angles) in frame.angles.iter().enumerate() {
            let ranges = limits.ranges.get(j).map(Vec::as_slice).unwrap_or(&[]);
            for (k, (&angle, range)) in angles.iter().zip(ranges).enumerate() {
                let Some((lo, hi)) = *range else { continue };
                let past = (lo - angle).max(angle - hi);
                // The processor's own tolerance for rounding: a millionth of a degree.
                if past > 1e-6 {
                    result.count += 1;
                    if past > result.max {
                        result.max = past;
                        let axis = frames.joints[j].axes.get(k).cloned().unwrap_or_default();
                        result.worst = Some((frames.joints[j].name.clone(), axis, f));
                    }
                }
            }
        }
    }
    result
}

pub(crate) fn segments(frames: &Frames, scale: &Scale) -> SegmentDrift {
    let mut result = SegmentDrift::default();
    let length = |f: usize, j: usize, p: usize| {
        let at = |k: usize| DVec3::from(frames.frames[f].positions[k]);
        at(j).distance(at(p))
    };
    for (j, joint) in frames.joints.iter().enumerate() {
        let Some(p) = joint.parent.map(|p| p as usize) else {
            continue;
        };
        if frames.joints[p].parent.is_none() {
            continue;
        }
        let rest = length(0, j, p);
        for f in 1..frames.frames.len() {
            let change = (length(f, j, p) - rest).abs();
            if change > result.max {
                result.max = change;
                result.worst = Some((joint.name.clone(), f));
            }
            if rest > 1e-6 * scale.height {
                result.max_percent = result.max_percent.max(100.0 * change / rest);
            }
        }
    }
    result
}
