//! Gait events and the spatio-temporal parameters: each foot's contacts (a foot is down
//! while any of its contact points is planted: within contact height of the ground and
//! not moving faster than the skating speed), its initial
//! contacts (heel strikes, when the heel is the lowest point as the foot lands) and
//! toe-offs, and strides from one initial contact to the next of the same foot.

use crate::feet::{Foot, Scale};
use glam::DVec3;
use serde::Serialize;
use skel_frames::Frames;

/// One contact of a foot with the ground: frames `start..end`.
#[derive(Clone, Debug, Serialize)]
pub struct Contact {
    pub start: usize,
    /// The first frame after it (the frame count when the foot is still down at the end).
    pub end: usize,
    /// What touched first: `heel` when the heel point is the lowest as the foot lands,
    /// else the name of the lowest joint. `None` when the foot was down in frame 0.
    pub strike: Option<String>,
    /// What left last: `toe` when the toe is the lowest point in the last frame of the
    /// contact, else the lowest joint's name (`heel` for a made heel). `None` when the foot
    /// is still down at the end.
    pub off: Option<String>,
}

/// One stride of one foot: from an initial contact to the next.
#[derive(Clone, Debug, Serialize)]
pub struct Stride {
    /// The index of the foot in [`crate::Analysis::feet`].
    pub foot: usize,
    pub start: usize,
    pub end: usize,
    /// Seconds.
    pub time: f64,
    /// The heel point's horizontal travel between the two contacts, in figure units.
    pub length: f64,
    /// `length / time`.
    pub speed: f64,
    /// The share of the stride the foot is down, in percent.
    pub stance_percent: f64,
    /// The share of the stride two or more feet are down, in percent.
    pub double_support_percent: f64,
    /// The direction of progression (horizontal, unit): the stride's own.
    pub direction: [f64; 3],
}

/// The means over every stride of every foot.
#[derive(Clone, Debug, Serialize)]
pub struct Spatiotemporal {
    pub strides: usize,
    pub stride_length: f64,
    pub stride_time: f64,
    /// Footfalls per minute: steps per minute for a biped (`60 × feet / stride time`).
    pub cadence: f64,
    pub speed: f64,
    pub stance_percent: f64,
    pub double_support_percent: f64,
}

/// Whether the foot is down in each frame: some contact point is planted.
pub(crate) fn down(frames: &Frames, foot: &Foot, scale: &Scale) -> Vec<bool> {
    crate::feet::planted(frames, foot, scale)
        .iter()
        .map(|points| points.iter().any(|&p| p))
        .collect()
}

/// The name of the foot's lowest contact point in a frame.
fn lowest_point(frames: &Frames, foot: &Foot, frame: usize) -> String {
    let points = foot.points_at(frames, frame);
    let lowest = (0..points.len())
        .min_by(|&a, &b| points[a].y.total_cmp(&points[b].y))
        .expect("a foot has contact points");
    match foot.contacts.get(lowest).copied() {
        None => "heel".to_string(),
        Some(j) if Some(j) == foot.heel => "heel".to_string(),
        Some(j) if j == foot.toe => "toe".to_string(),
        Some(j) => frames.joints[j as usize].name.clone(),
    }
}

/// The runs of `true` in `down`, as contacts.
pub(crate) fn contacts(frames: &Frames, foot: &Foot, down: &[bool]) -> Vec<Contact> {
    let mut contacts = Vec::new();
    let mut start = None;
    for f in 0..=down.len() {
        match (start, down.get(f).copied().unwrap_or(false)) {
            (None, true) => start = Some(f),
            (Some(s), false) => {
                contacts.push(Contact {
                    start: s,
                    end: f,
                    strike: (s > 0).then(|| lowest_point(frames, foot, s)),
                    off: (f < down.len()).then(|| lowest_point(frames, foot, f - 1)),
                });
                start = None;
            }
            _ => {}
        }
    }
    contacts
}

fn horizontal(v: DVec3) -> DVec3 {
    DVec3::new(v.x, 0.0, v.z)
}

/// The strides of one foot: between consecutive initial contacts.
pub(crate) fn strides(
    frames: &Frames,
    index: usize,
    foot: &Foot,
    contacts: &[Contact],
    feet_down: &[usize],
) -> Vec<Stride> {
    let strikes: Vec<&Contact> = contacts.iter().filter(|c| c.strike.is_some()).collect();
    strikes
        .windows(2)
        .map(|pair| {
            let (start, end) = (pair[0].start, pair[1].start);
            let frames_long = (end - start) as f64;
            let travel = horizontal(foot.heel_at(frames, end) - foot.heel_at(frames, start));
            let time = frames_long / frames.fps;
            let doubles = feet_down[start..end].iter().filter(|&&n| n >= 2).count();
            Stride {
                foot: index,
                start,
                end,
                time,
                length: travel.length(),
                speed: travel.length() / time,
                stance_percent: 100.0 * (pair[0].end.min(end) - start) as f64 / frames_long,
                double_support_percent: 100.0 * doubles as f64 / frames_long,
                direction: travel.normalize_or(DVec3::Z).to_array(),
            }
        })
        .collect()
}

/// The means over all strides, or `None` without a stride.
pub(crate) fn spatiotemporal(strides: &[Stride], feet: usize) -> Option<Spatiotemporal> {
    if strides.is_empty() {
        return None;
    }
    let mean = |f: fn(&Stride) -> f64| strides.iter().map(f).sum::<f64>() / strides.len() as f64;
    let stride_time = mean(|s| s.time);
    Some(Spatiotemporal {
        strides: strides.len(),
        stride_length: mean(|s| s.length),
        stride_time,
        cadence: 60.0 * feet as f64 / stride_time,
        speed: mean(|s| s.speed),
        stance_percent: mean(|s| s.stance_percent),
        double_support_percent: mean(|s| s.double_support_percent),
    })
}
