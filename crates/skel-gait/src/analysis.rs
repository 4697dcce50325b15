//! The whole analysis of one frames file, and its versioned report.

use crate::angles::{self, Sagittal};
use crate::events::{self, Contact, Spatiotemporal, Stride};
use crate::feet::{self, Foot, Scale};
use crate::norms::{self, Norms, Score, SpeedGroup, GRAVITY};
use crate::quality::{self, Limits, Quality};
use glam::DVec3;
use serde::Serialize;
use skel_frames::Frames;

/// The `format` of the JSON report.
pub const REPORT_FORMAT: &str = "skel-gait-analysis";
/// Its version: changes only when a field changes meaning.
pub const REPORT_VERSION: u32 = 1;

/// What the analysis needs besides the frames.
#[derive(Clone, Debug)]
pub struct Options {
    /// The ground plane's height (when no joint ever comes near it, the lowest height any
    /// joint reaches is used instead, and the report says so).
    pub ground: f64,
    /// The length of one figure unit in metres: only gravity in the dimensionless speed
    /// needs it (1 for skel's figures and for `skelsim import --scale 0.056444`).
    pub metres_per_unit: f64,
    /// The figure's declared ranges, to check the angles against (frames do not carry them).
    pub limits: Option<Limits>,
    /// Normative curves for the Gait Profile Score.
    pub norms: Option<Norms>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            ground: 0.0,
            metres_per_unit: 1.0,
            limits: None,
            norms: None,
        }
    }
}

/// Why frames cannot be analysed; the message names the place (frame, joint).
#[derive(Clone, Debug, PartialEq)]
pub enum GaitError {
    /// Fewer than two frames.
    TooFewFrames(usize),
    /// A number that is not finite: `(what, frame, joint name)`.
    NotFinite(String, usize, String),
    /// No foot: what was found instead.
    NoFeet(String),
    /// The ranges given are for another figure.
    LimitsMismatch(String),
}

impl std::fmt::Display for GaitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GaitError::TooFewFrames(n) => {
                write!(f, "{n} frame(s): a gait analysis needs at least two")
            }
            GaitError::NotFinite(what, frame, joint) => {
                write!(
                    f,
                    "frame {frame}, joint `{joint}`: {what} is not a finite number"
                )
            }
            GaitError::NoFeet(why) => write!(f, "no feet: {why}"),
            GaitError::LimitsMismatch(why) => {
                write!(f, "the figure does not fit the frames: {why}")
            }
        }
    }
}

impl std::error::Error for GaitError {}

/// One foot's events.
#[derive(Clone, Debug, Serialize)]
pub struct FootEvents {
    pub contacts: Vec<Contact>,
    /// Frames of initial contacts made by the heel.
    pub heel_strikes: Vec<usize>,
    /// Frames of every initial contact (a heel strike or not).
    pub initial_contacts: Vec<usize>,
    /// The first frame after each contact that ends before the last frame.
    pub toe_offs: Vec<usize>,
    /// Minimum toe clearance of each swing between two contacts, in figure units, with the
    /// swing's first frame (its toe-off): `(toe-off, clearance)`.
    pub toe_clearances: Vec<(usize, f64)>,
}

/// Everything measured, as the JSON report has it.
#[derive(Clone, Debug, Serialize)]
pub struct Analysis {
    pub format: &'static str,
    pub version: u32,
    pub frames: usize,
    pub fps: f64,
    pub scale: Scale,
    /// The overall direction of travel (horizontal, unit).
    pub direction: [f64; 3],
    /// The lowest and highest floor height over the frames (the floor in a frame is the
    /// lowest any foot's contact point is within a second either side).
    pub floor: [f64; 2],
    pub feet: Vec<Foot>,
    pub events: Vec<FootEvents>,
    pub strides: Vec<Stride>,
    /// `None` without a stride.
    pub spatiotemporal: Option<Spatiotemporal>,
    pub quality: Quality,
    pub sagittal: Sagittal,
    /// Against Schwartz et al. 2008, for a figure with two feet and strides.
    pub score: Option<Score>,
}

fn check_input(frames: &Frames) -> Result<(), GaitError> {
    if frames.frames.len() < 2 {
        return Err(GaitError::TooFewFrames(frames.frames.len()));
    }
    if !(frames.fps.is_finite() && frames.fps > 0.0) {
        return Err(GaitError::NotFinite(
            "fps (positive)".into(),
            0,
            String::new(),
        ));
    }
    for (i, f) in frames.frames.iter().enumerate() {
        for (j, (p, q)) in f.positions.iter().zip(&f.orientations).enumerate() {
            let name = || frames.joints[j].name.clone();
            if !p.iter().all(|v| v.is_finite()) {
                return Err(GaitError::NotFinite("a position".into(), i, name()));
            }
            if !q.iter().all(|v| v.is_finite()) {
                return Err(GaitError::NotFinite("an orientation".into(), i, name()));
            }
        }
    }
    Ok(())
}

fn no_feet(frames: &Frames, scale: &Scale) -> GaitError {
    let (mut joint, mut frame, mut lowest) = (0, 0, f64::INFINITY);
    for (f, data) in frames.frames.iter().enumerate() {
        for (j, p) in data.positions.iter().enumerate().skip(1) {
            if p[1] < lowest {
                (joint, frame, lowest) = (j, f, p[1]);
            }
        }
    }
    let lowest_text = match frames.joints.len() {
        1 => "the figure is its top node alone".to_string(),
        _ => format!(
            "the lowest joint below the top node is `{}`, {:.4} above the ground in frame {frame}",
            frames.joints[joint].name,
            lowest - scale.ground
        ),
    };
    GaitError::NoFeet(format!(
        "no joint below the top node comes within {:.4} (5 cm for a 1.75 m figure) of the ground \
         at y = {:.4}; {lowest_text}",
        scale.contact_height, scale.ground
    ))
}

/// Minimum toe clearance of each swing: the foot's lowest point's height above the floor
/// between the two peaks of its swing (after toe-off and before the next contact), or over
/// the middle half of the swing when it has one peak.
fn toe_clearances(track: &[Vec<DVec3>], contacts: &[Contact], floor: &[f64]) -> Vec<(usize, f64)> {
    let clearance =
        |f: usize| track[f].iter().map(|p| p.y).fold(f64::INFINITY, f64::min) - floor[f];
    contacts
        .windows(2)
        .filter_map(|pair| {
            let (off, on) = (pair[0].end, pair[1].start);
            let h: Vec<f64> = (off..on).map(clearance).collect();
            let peak = |i: usize| i > 0 && i + 1 < h.len() && h[i] >= h[i - 1] && h[i] >= h[i + 1];
            let peaks: Vec<usize> = (0..h.len()).filter(|&i| peak(i)).collect();
            let (a, b) = match (peaks.first(), peaks.last()) {
                (Some(&a), Some(&b)) if a < b => (a, b),
                _ => (h.len() / 4, (3 * h.len()).div_ceil(4)),
            };
            h.get(a..b.max(a + 1).min(h.len()))
                .and_then(|mid| mid.iter().copied().reduce(f64::min))
                .map(|clearance| (off, clearance))
        })
        .collect()
}

/// The mean over the legs of thigh + shank (in frame 0) + the ankle's lowest height above
/// the floor.
fn leg_length(frames: &Frames, feet: &[Foot], floor: &[f64]) -> Option<f64> {
    let lengths: Vec<f64> = feet
        .iter()
        .filter_map(|foot| {
            let (hip, knee) = (foot.hip?, foot.knee?);
            let at = |j: u32| DVec3::from(frames.frames[0].positions[j as usize]);
            let ankle_low = (0..frames.frames.len())
                .map(|f| feet::height(frames, f, foot.ankle) - floor[f])
                .fold(f64::INFINITY, f64::min);
            Some(at(hip).distance(at(knee)) + at(knee).distance(at(foot.ankle)) + ankle_low)
        })
        .collect();
    (!lengths.is_empty()).then(|| lengths.iter().sum::<f64>() / lengths.len() as f64)
}

/// What [`score`] measures from.
struct Measured<'a> {
    spatiotemporal: Option<&'a Spatiotemporal>,
    feet: usize,
    scale: &'a Scale,
    leg_length: Option<f64>,
    events: &'a [FootEvents],
    strides: &'a [Stride],
    sagittal: &'a Sagittal,
}

/// The mean minimum toe clearance over the swings of the steady strides.
fn mean_toe_clearance(events: &[FootEvents], strides: &[Stride]) -> Option<f64> {
    let clearances: Vec<f64> = strides
        .iter()
        .filter(|s| s.steady)
        .filter_map(|s| {
            let swings = &events[s.foot].toe_clearances;
            swings
                .iter()
                .find(|(off, _)| (s.start..s.end).contains(off))
                .map(|&(_, clearance)| clearance)
        })
        .collect();
    (!clearances.is_empty()).then(|| clearances.iter().sum::<f64>() / clearances.len() as f64)
}

fn score(m: Measured, norms: Option<&Norms>) -> Option<Score> {
    let st = m.spatiotemporal?;
    let length = m.leg_length?;
    if m.feet != 2 {
        return None;
    }
    let g = GRAVITY / m.scale.metres_per_unit;
    let v = st.speed / (g * length).sqrt();
    let group = SpeedGroup::of_speed(v);
    let (lo, hi) = group.speed_range();
    let per_minute = 60.0 / (length / g).sqrt();
    let (cadence, cadence_sd) = norms::cadence_at(v);
    Some(Score {
        leg_length: length,
        dimensionless_speed: v,
        group,
        in_range: (lo..=hi).contains(&v),
        cadence: st.cadence,
        cadence_norm: cadence * per_minute,
        cadence_norm_sd: cadence_sd * per_minute,
        min_toe_clearance: mean_toe_clearance(m.events, m.strides),
        gps: norms.and_then(|n| norms::gait_profile_score(m.sagittal, n, group)),
    })
}

fn foot_events_of(contacts: Vec<Contact>, track: &[Vec<DVec3>], floor: &[f64]) -> FootEvents {
    let starts = |heel_only: bool| {
        contacts
            .iter()
            .filter(|c| match &c.strike {
                Some(what) => !heel_only || what == "heel",
                None => false,
            })
            .map(|c| c.start)
            .collect()
    };
    FootEvents {
        heel_strikes: starts(true),
        initial_contacts: starts(false),
        toe_offs: contacts
            .iter()
            .filter(|c| c.off.is_some())
            .map(|c| c.end)
            .collect(),
        toe_clearances: toe_clearances(track, &contacts, floor),
        contacts,
    }
}

/// Analyses frames: see the crate's documentation for every quantity.
pub fn analyze(frames: &Frames, options: &Options) -> Result<Analysis, GaitError> {
    check_input(frames)?;
    if let Some(limits) = &options.limits {
        if limits.ranges.len() != frames.joints.len() {
            return Err(GaitError::LimitsMismatch(format!(
                "it has {} joints and the frames {}",
                limits.ranges.len(),
                frames.joints.len()
            )));
        }
    }
    let scale = feet::scale(frames, options.ground, options.metres_per_unit);
    let feet = feet::find_feet(frames, &scale);
    if feet.is_empty() {
        return Err(no_feet(frames, &scale));
    }
    let tracks: Vec<Vec<Vec<DVec3>>> = feet.iter().map(|f| f.track(frames)).collect();
    let floors = events::floors(frames.fps, &tracks, &scale);
    let floor = &floors.figure;
    let contacts: Vec<Vec<Contact>> = (0..feet.len())
        .map(|i| events::contacts(frames, &feet[i], &tracks[i], &floors.points[i], &scale))
        .collect();
    let count = frames.frames.len();
    let down: Vec<Vec<bool>> = contacts.iter().map(|c| events::down(c, count)).collect();
    let feet_down: Vec<usize> = (0..count)
        .map(|t| down.iter().filter(|d| d[t]).count())
        .collect();
    let mut strides = Vec::new();
    let mut foot_events = Vec::new();
    for (index, (foot, contacts)) in feet.iter().zip(contacts).enumerate() {
        strides.extend(events::strides(frames, index, foot, &contacts, &feet_down));
        foot_events.push(foot_events_of(contacts, &tracks[index], floor));
    }
    let initial_contacts: Vec<Vec<usize>> = foot_events
        .iter()
        .map(|e| e.initial_contacts.clone())
        .collect();
    events::mark_cycles(&mut strides, &initial_contacts);
    let spatiotemporal = events::spatiotemporal(&strides, feet.len());
    let stride_length = spatiotemporal.as_ref().map(|s| s.stride_length);
    let quality = Quality {
        slip: quality::slip(&tracks, &down, &floors.points, &scale, stride_length),
        skating: quality::skating(frames, &feet, &scale),
        penetration: quality::penetration(frames, &scale),
        limits: options
            .limits
            .as_ref()
            .map(|l| quality::excursions(frames, l)),
        segments: quality::segments(frames, &scale),
    };
    let sagittal = angles::sagittal(frames, &feet, &strides);
    let direction = feet::travel_direction(frames, &feet, &scale).to_array();
    let score = score(
        Measured {
            spatiotemporal: spatiotemporal.as_ref(),
            feet: feet.len(),
            scale: &scale,
            leg_length: leg_length(frames, &feet, floor),
            events: &foot_events,
            strides: &strides,
            sagittal: &sagittal,
        },
        options.norms.as_ref(),
    );
    Ok(Analysis {
        format: REPORT_FORMAT,
        version: REPORT_VERSION,
        frames: frames.frames.len(),
        fps: frames.fps,
        scale,
        direction,
        floor: [
            floor.iter().copied().fold(f64::INFINITY, f64::min),
            floor.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ],
        feet,
        events: foot_events,
        strides,
        spatiotemporal,
        quality,
        sagittal,
        score,
    })
}
