//! Gait events and the spatio-temporal parameters.
//!
//! - The **floor** in a frame is the lowest any foot's contact point is within half a
//!   second either side: the ground the figure stands on there, which in motion capture is
//!   rarely the plane `y = 0`. Each contact point has its own floor too: the lowest it gets
//!   itself in that time, but no higher than the contact height above the floor (in motion
//!   capture a planted toe's end and a planted heel do not sit at the same height, and in
//!   CMU 11_01 the toes rest 2 cm up at one end of the room and 6 cm at the other).
//! - A contact point is **planted** in a frame when it is within the contact height of its
//!   floor and slower than the skating speed (0.5 m/s for a 1.75 m figure: Ghoussayni et al.
//!   2004's threshold for foot markers, here in 3D) into or out of the frame: so the frame
//!   a point arrives at rest in, and the last before it leaves, count. A foot swinging low
//!   past the ground is fast, so it is not planted.
//! - A foot is **down** while any of its contact points is planted: it lands when the first
//!   point stops (the heel, in a heel strike) and lifts off when the last one starts (the
//!   toe), as the multi-marker form of the velocity rule has it. A foot that stops being
//!   planted has **left the ground** only if, before it is planted again, all its contact
//!   points are at once more than the contact height from where they were: otherwise the
//!   contact goes on (a heel raised on a planted toe, a toe whose speed wavers about the
//!   threshold as it rolls, a foot jittering in place).
//! - Each run of frames down is a **contact**; its first frame is an **initial contact**
//!   (a **heel strike** when the heel is the foot's lowest point then), the first frame after
//!   it a **toe-off**. A foot that does not leave the ground before its first planted frame
//!   was down from the first frame (no initial contact: it was not seen landing), and one
//!   that does not leave it after its last is down to the end. A **stride** runs from one initial contact to the next of the same foot.

use crate::feet::{horizontal, Foot, Heel, Scale};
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
    /// The stride point's ([`Foot::stride_point_at`]) horizontal travel between the two
    /// contacts, in figure units.
    pub length: f64,
    /// `length / time`.
    pub speed: f64,
    /// The share of the stride the foot is down, in percent.
    pub stance_percent: f64,
    /// The share of the stride two or more feet are down, in percent.
    pub double_support_percent: f64,
    /// The direction of progression (horizontal, unit): the stride's own.
    pub direction: [f64; 3],
    /// Whether it is a gait cycle: for a biped, the other foot lands exactly once in it (as
    /// in walking and running; not a hop, nor the stride of a kick the other foot stepped
    /// twice in); for other figures, every stride.
    pub cycle: bool,
    /// Whether it is a steady gait cycle: a cycle whose length is within 20% of the median
    /// of the cycles' (not the short step that brings the feet together at a stop). The
    /// means, the angles and the scores are over these, as a gait laboratory measures
    /// steady walking.
    pub steady: bool,
}

/// The means over every steady gait cycle ([`Stride::steady`]) of every foot.
#[derive(Clone, Debug, Serialize)]
pub struct Spatiotemporal {
    /// How many strides the means are over.
    pub strides: usize,
    pub stride_length: f64,
    pub stride_time: f64,
    /// Footfalls per minute: steps per minute for a biped (`60 × feet / stride time`).
    pub cadence: f64,
    pub speed: f64,
    pub stance_percent: f64,
    pub double_support_percent: f64,
}

/// How far either side of a frame the floor is looked for, in seconds: a walk has a foot
/// down at least this often, and a jump's flight is shorter than twice this.
const FLOOR_WINDOW: f64 = 0.5;

/// The floor under each frame, and each contact point's own (see the module's
/// documentation).
pub(crate) struct Floors {
    /// The lowest any foot's contact point is within [`FLOOR_WINDOW`] either side.
    pub figure: Vec<f64>,
    /// Per foot, `[frame][point]`: the lowest the point itself is within the window, but no
    /// higher than the contact height above `figure`.
    pub points: Vec<Vec<Vec<f64>>>,
}

/// The minimum of `values` over `i - w ..= i + w`, for each `i` (a monotonic queue).
fn sliding_min(values: &[f64], w: usize) -> Vec<f64> {
    let mut queue: std::collections::VecDeque<usize> = std::collections::VecDeque::new();
    let mut next = 0;
    (0..values.len())
        .map(|i| {
            while next <= (i + w).min(values.len() - 1) {
                while queue.back().is_some_and(|&b| values[b] >= values[next]) {
                    queue.pop_back();
                }
                queue.push_back(next);
                next += 1;
            }
            while queue.front().is_some_and(|&f| f + w < i) {
                queue.pop_front();
            }
            values[queue[0]]
        })
        .collect()
}

/// The floors, from the feet's [`Foot::track`]s.
pub(crate) fn floors(fps: f64, tracks: &[Vec<Vec<DVec3>>], scale: &Scale) -> Floors {
    let frames = tracks.first().map_or(0, Vec::len);
    let window = (FLOOR_WINDOW * fps).round().max(1.0) as usize;
    let lowest: Vec<f64> = (0..frames)
        .map(|f| {
            tracks
                .iter()
                .flat_map(|track| track[f].iter().map(|p| p.y))
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    let figure = sliding_min(&lowest, window);
    let points = tracks
        .iter()
        .map(|track| {
            let own: Vec<Vec<f64>> = (0..track[0].len())
                .map(|k| {
                    let heights: Vec<f64> = track.iter().map(|points| points[k].y).collect();
                    sliding_min(&heights, window)
                })
                .collect();
            (0..frames)
                .map(|f| {
                    own.iter()
                        .map(|o| o[f].min(figure[f] + scale.contact_height))
                        .collect()
                })
                .collect()
        })
        .collect();
    Floors { figure, points }
}

/// Which contact points are planted in each frame (`[frame][point]`): within the contact
/// height of their floor and slower than the skating speed into or out of the frame.
fn planted(track: &[Vec<DVec3>], floor: &[Vec<f64>], scale: &Scale, fps: f64) -> Vec<Vec<bool>> {
    let step = scale.skating_speed / fps;
    (0..track.len())
        .map(|f| {
            (0..track[f].len())
                .map(|k| {
                    let p = track[f][k];
                    let slow = |g: Option<usize>| {
                        g.and_then(|g| track.get(g))
                            .is_some_and(|q| q[k].distance(p) <= step)
                    };
                    let low = p.y - floor[f][k] <= scale.contact_height;
                    low && (slow(f.checked_sub(1)) || slow(Some(f + 1)))
                })
                .collect()
        })
        .collect()
}

/// Whether the foot was off the ground at some frame of `frames`: all its points more than
/// the contact height from where they were in frame `reference` (a frame it was planted in).
fn left_ground(
    track: &[Vec<DVec3>],
    scale: &Scale,
    reference: usize,
    frames: std::ops::Range<usize>,
) -> bool {
    let start = &track[reference];
    frames.into_iter().any(|f| {
        track[f]
            .iter()
            .zip(start)
            .all(|(p, s)| p.distance(*s) > scale.contact_height)
    })
}

/// The runs of frames in which the foot is down, as `start..end`: runs of frames with a
/// planted point, joined across gaps in which the foot did not leave the ground, and
/// reaching back to the first frame (on to the last) when it does not leave it before the
/// first run (after the last).
fn down_runs(
    track: &[Vec<DVec3>],
    floor: &[Vec<f64>],
    scale: &Scale,
    fps: f64,
) -> Vec<(usize, usize)> {
    let planted = planted(track, floor, scale, fps);
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for (f, points) in planted.iter().enumerate() {
        if !points.iter().any(|&p| p) {
            continue;
        }
        match runs.last_mut() {
            Some(run) if run.1 == f => run.1 = f + 1,
            Some(run) if !left_ground(track, scale, run.1 - 1, run.1..f) => run.1 = f + 1,
            _ => runs.push((f, f + 1)),
        }
    }
    let count = track.len();
    if let Some(first) = runs.first_mut() {
        if !left_ground(track, scale, first.0, 0..first.0) {
            first.0 = 0;
        }
    }
    if let Some(last) = runs.last_mut() {
        if !left_ground(track, scale, last.1 - 1, last.1..count) {
            last.1 = count;
        }
    }
    runs
}

/// The name of the foot's lowest contact point in a frame.
fn lowest_point(frames: &Frames, foot: &Foot, points: &[DVec3]) -> String {
    let lowest = (0..points.len())
        .min_by(|&a, &b| points[a].y.total_cmp(&points[b].y))
        .expect("a foot has contact points");
    match foot.contacts.get(lowest).copied() {
        None => "heel".to_string(),
        Some(j) if foot.heel == Heel::Joint(j) => "heel".to_string(),
        Some(j) if j == foot.toe => "toe".to_string(),
        Some(j) => frames.joints[j as usize].name.clone(),
    }
}

/// The foot's contacts with the ground (see the module's documentation).
pub(crate) fn contacts(
    frames: &Frames,
    foot: &Foot,
    track: &[Vec<DVec3>],
    floor: &[Vec<f64>],
    scale: &Scale,
) -> Vec<Contact> {
    let count = track.len();
    down_runs(track, floor, scale, frames.fps)
        .into_iter()
        .map(|(start, end)| Contact {
            start,
            end,
            strike: (start > 0).then(|| lowest_point(frames, foot, &track[start])),
            off: (end < count).then(|| lowest_point(frames, foot, &track[end - 1])),
        })
        .collect()
}

/// Whether the foot is down in each frame, from its contacts.
pub(crate) fn down(contacts: &[Contact], frames: usize) -> Vec<bool> {
    let mut down = vec![false; frames];
    for c in contacts {
        down[c.start..c.end].fill(true);
    }
    down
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
            let point = |f: usize| foot.stride_point_at(frames, f);
            let travel = horizontal(point(end) - point(start));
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
                cycle: true,
                steady: true,
            }
        })
        .collect()
}

/// A steady stride's length is within this share of the median cycle's.
const STEADY_SHARE: f64 = 0.2;

/// Marks the strides that are not gait cycles ([`Stride::cycle`]: for a biped only) and
/// those that are not steady ([`Stride::steady`]); `initial_contacts` are each foot's.
pub(crate) fn mark_cycles(strides: &mut [Stride], initial_contacts: &[Vec<usize>]) {
    if initial_contacts.len() == 2 {
        for s in strides.iter_mut() {
            let other = &initial_contacts[1 - s.foot];
            s.cycle = other.iter().filter(|&&f| f > s.start && f < s.end).count() == 1;
        }
    }
    let mut lengths: Vec<f64> = strides
        .iter()
        .filter(|s| s.cycle)
        .map(|s| s.length)
        .collect();
    lengths.sort_by(f64::total_cmp);
    let median = lengths.get(lengths.len() / 2).copied().unwrap_or(0.0);
    for s in strides {
        s.steady = s.cycle && (s.length - median).abs() <= STEADY_SHARE * median;
    }
}

/// The means over the steady strides, or `None` without one.
pub(crate) fn spatiotemporal(strides: &[Stride], feet: usize) -> Option<Spatiotemporal> {
    let strides: Vec<&Stride> = strides.iter().filter(|s| s.steady).collect();
    if strides.is_empty() {
        return None;
    }
    let mean =
        |f: fn(&Stride) -> f64| strides.iter().map(|&s| f(s)).sum::<f64>() / strides.len() as f64;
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
