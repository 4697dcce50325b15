//! Sagittal joint angles measured from joint positions in the plane of progression, and the
//! gait cycle normalised to 51 points (0, 2, …, 100% from initial contact to the next).
//!
//! In the plane spanned by the stride's direction of progression `d` (horizontal) and the
//! vertical `u`, a segment's **inclination** is its angle from the downward vertical,
//! positive when its lower end is ahead (`atan2(v·d, −v·u)` for the segment `v` pointing
//! down the leg). Then, in degrees, with the clinical signs:
//! - **hip flexion +**: the thigh's (hip → knee) inclination;
//! - **knee flexion +**: the thigh's inclination minus the shank's (knee → ankle);
//! - **ankle dorsiflexion +**: the foot's (ankle → ball) pitch, toe up positive, less its
//!   pitch when the foot is flat ([`crate::Foot::flat_pitch`]), minus the shank's
//!   inclination: 0 with the shank upright and the foot flat. The foot runs to the ball, as
//!   the clinical foot runs to the metatarsal heads, so the toes' bending is not ankle motion.
//!
//! The hip angle is the thigh's against the vertical, not against a pelvis: a stick figure
//! has no pelvic landmarks. [`crate::norms`] compares it with the norm's hip flexion minus
//! the same children's pelvic tilt, which is the thigh's inclination in the laboratory.

use crate::events::Stride;
use crate::feet::Foot;
use glam::DVec3;
use serde::Serialize;
use skel_frames::Frames;

/// Points in a normalised cycle: every 2% from 0 to 100%.
pub const CYCLE_POINTS: usize = 51;

/// One variable over the normalised cycle: the mean and standard deviation over strides.
#[derive(Clone, Debug, Serialize)]
pub struct Cycle {
    pub mean: Vec<f64>,
    pub sd: Vec<f64>,
}

/// One leg's sagittal angles over its normalised cycle.
#[derive(Clone, Debug, Serialize)]
pub struct LegAngles {
    /// The index of the foot in [`crate::Analysis::feet`].
    pub foot: usize,
    pub strides: usize,
    pub hip: Cycle,
    pub knee: Cycle,
    pub ankle: Cycle,
    /// The mean toe-off, in percent of the cycle.
    pub toe_off_percent: f64,
}

/// Every leg's angles (the legs with a hip, a knee and at least one stride).
#[derive(Clone, Debug, Serialize)]
pub struct Sagittal {
    pub legs: Vec<LegAngles>,
}

fn inclination(v: DVec3, d: DVec3) -> f64 {
    v.dot(d).atan2(-v.y).to_degrees()
}

/// `[hip flexion, knee flexion, ankle dorsiflexion]` in degrees, in the plane of
/// progression `direction` (horizontal, unit), or `None` for a foot without a hip and knee.
pub fn sagittal_at(
    frames: &Frames,
    foot: &Foot,
    frame: usize,
    direction: DVec3,
) -> Option<[f64; 3]> {
    let (hip, knee) = (foot.hip?, foot.knee?);
    let at = |j: u32| DVec3::from(frames.frames[frame].positions[j as usize]);
    let thigh = inclination(at(knee) - at(hip), direction);
    let shank = inclination(at(foot.ankle) - at(knee), direction);
    let axis = at(foot.ball) - at(foot.ankle);
    let pitch = axis.y.atan2(axis.dot(direction)).to_degrees() - foot.flat_pitch;
    Some([thigh, thigh - shank, pitch - shank])
}

/// A stride's angles at the 51 points of its cycle, interpolated between frames.
fn stride_cycle(frames: &Frames, foot: &Foot, stride: &Stride) -> Option<Vec<[f64; 3]>> {
    let direction = DVec3::from(stride.direction);
    let per_frame: Vec<[f64; 3]> = (stride.start..=stride.end)
        .map(|f| sagittal_at(frames, foot, f, direction))
        .collect::<Option<_>>()?;
    let span = (stride.end - stride.start) as f64;
    Some(
        (0..CYCLE_POINTS)
            .map(|p| {
                let t = span * p as f64 / (CYCLE_POINTS - 1) as f64;
                let (i, w) = (t.floor() as usize, t.fract());
                let next = (i + 1).min(per_frame.len() - 1);
                std::array::from_fn(|k| per_frame[i][k] * (1.0 - w) + per_frame[next][k] * w)
            })
            .collect(),
    )
}

fn cycle_of(curves: &[Vec<[f64; 3]>], k: usize) -> Cycle {
    let n = curves.len() as f64;
    let mean: Vec<f64> = (0..CYCLE_POINTS)
        .map(|p| curves.iter().map(|c| c[p][k]).sum::<f64>() / n)
        .collect();
    let sd = (0..CYCLE_POINTS)
        .map(|p| {
            (curves
                .iter()
                .map(|c| (c[p][k] - mean[p]).powi(2))
                .sum::<f64>()
                / n)
                .sqrt()
        })
        .collect();
    Cycle { mean, sd }
}

/// Each leg's angles averaged over its steady strides.
pub(crate) fn sagittal(frames: &Frames, feet: &[Foot], strides: &[Stride]) -> Sagittal {
    let legs = feet
        .iter()
        .enumerate()
        .filter_map(|(index, foot)| {
            let own: Vec<&Stride> = strides
                .iter()
                .filter(|s| s.foot == index && s.steady)
                .collect();
            let curves: Vec<Vec<[f64; 3]>> = own
                .iter()
                .map(|s| stride_cycle(frames, foot, s))
                .collect::<Option<_>>()?;
            if curves.is_empty() {
                return None;
            }
            let toe_off = own.iter().map(|s| s.stance_percent).sum::<f64>() / own.len() as f64;
            Some(LegAngles {
                foot: index,
                strides: curves.len(),
                hip: cycle_of(&curves, 0),
                knee: cycle_of(&curves, 1),
                ankle: cycle_of(&curves, 2),
                toe_off_percent: toe_off,
            })
        })
        .collect();
    Sagittal { legs }
}
