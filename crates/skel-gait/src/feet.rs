//! Finding the feet and legs from the joint tree and the positions: no names.
//!
//! - The **ground** is the plane `y = ground` (0 unless the caller says otherwise; when no
//!   joint ever comes within contact height of it, the lowest height any joint reaches).
//! - The figure's **height** `H` is its top joint's height above the ground in frame 0, and
//!   [`Scale::factor`] `= H / 1.75 m` scales every threshold, as the motion-synthesis
//!   literature scales its 5 cm and 0.5 m/s to the figure.
//! - A **contact joint** is one (not the top node) that is within contact height of the
//!   ground in some frame. Its **foot root** (the ankle) is its highest ancestor whose median
//!   height over the frames is under a fifth of `H`: the knee, a quarter of the height up
//!   or more, is above that, the ankle below. (The median, not the lowest: a knee that
//!   swings low for a few frames, or a kneel, does not make the knee part of the foot.)
//!   Contact joints with the same root make one foot.
//! - A foot's **heel** is a contact joint behind its ankle (in the foot's own forward
//!   direction) where there is one. Otherwise, when the ankle is low (a plantigrade foot),
//!   a point made below the ankle, level with the toe in the frame the foot is flattest
//!   (its ankle and highest contact joint lowest together), carried by the ankle's orientation (a motion-capture foot is
//!   `foot toes toes_end`, with no heel); when it is high (a digitigrade foot), none
//!   ([`Heel`]). Its **toe** is the contact joint farthest ahead of the heel.
//! - The **leg** is the ankle's parent (knee) and grandparent (hip), when they exist.

use glam::{DQuat, DVec3};
use serde::Serialize;
use skel_frames::Frames;

/// Contact height and skating speed of the literature, for a 1.75 m person, in metres and
/// metres per second. The same 0.5 m/s is Ghoussayni et al.'s (2004) threshold for gait
/// events: a foot marker slower than that is on the ground.
pub const CONTACT_HEIGHT: f64 = 0.05;
pub const SKATING_SPEED: f64 = 0.5;
/// The reference height those thresholds are for, in metres.
pub const REFERENCE_HEIGHT: f64 = 1.75;
/// A foot root's median height is under this share of the figure's height.
const FOOT_ROOT_SHARE: f64 = 0.2;

/// The figure's size and the thresholds that follow from it, in figure units.
#[derive(Clone, Debug, Serialize)]
pub struct Scale {
    /// The ground plane's height.
    pub ground: f64,
    /// How the ground was chosen: `given` or `lowest` (the lowest height any joint reaches,
    /// because nothing came near the given one).
    pub ground_from: &'static str,
    /// The top joint's height above the ground in frame 0.
    pub height: f64,
    /// `height / 1.75 m`, with the height in metres.
    pub factor: f64,
    /// A joint is in contact under this height above the ground.
    pub contact_height: f64,
    /// A joint in contact skates faster than this, horizontally (units per second); a
    /// contact point slower than this (in 3D) may be planted (gait events).
    pub skating_speed: f64,
    /// The length of a figure unit in metres (for gravity in the dimensionless speed).
    pub metres_per_unit: f64,
}

/// A foot's heel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Heel {
    /// A contact joint behind the ankle.
    Joint(u32),
    /// No joint there, but the ankle is low (its height above the toe under half its
    /// distance ahead to it: a plantigrade foot, as people's): a point made below the ankle,
    /// as for motion capture's `foot toes toes_end`.
    Made,
    /// None on the ground: the ankle stands high above the toes (a digitigrade foot, as the
    /// dragon's or a dog's).
    Raised,
}

/// The ankle of a plantigrade foot is lower above its toe than this share of its horizontal
/// distance to it (people: about 0.4; the dragon's claws: 0.7).
const PLANTIGRADE_SLOPE: f64 = 0.5;

/// One foot: its joints, contact points and leg.
#[derive(Clone, Debug, Serialize)]
pub struct Foot {
    /// The foot root's (ankle's) name, for display.
    pub name: String,
    /// `left` or `right` of the direction of travel, and `front`, `middle` or `hind` when
    /// the figure has more than two feet.
    pub side: String,
    pub ankle: u32,
    pub knee: Option<u32>,
    pub hip: Option<u32>,
    /// The joints that touch the ground in some frame.
    pub contacts: Vec<u32>,
    /// The heel: a contact joint, a point made below the ankle, or none on the ground.
    pub heel: Heel,
    /// The contact joint farthest ahead of the heel (or of the ankle, for a raised heel).
    pub toe: u32,
    /// The ball of the foot: the toe's parent when that is below the ankle (`l_balloffoot`,
    /// CMU's `ltoes`), else the toe. The foot segment of the ankle angle runs from the ankle
    /// to it, as the clinical foot runs to the metatarsal heads (so the toes' own bending at
    /// push-off is not ankle motion).
    pub ball: u32,
    /// The foot segment's pitch in the frame the foot is flattest (the ankle and its highest
    /// contact joint lowest together), degrees: the ankle angle's zero, as a laboratory's standing trial sets it.
    pub flat_pitch: f64,
    /// Every joint of the foot (the ankle's subtree).
    #[serde(skip)]
    pub joints: Vec<u32>,
    /// A made heel's offset from the ankle, in the ankle's local axes.
    #[serde(skip)]
    pub(crate) heel_offset: DVec3,
}

impl Foot {
    /// The heel point's position in a frame: the heel joint or the made heel (`None` for a
    /// raised heel).
    pub fn heel_at(&self, frames: &Frames, frame: usize) -> Option<DVec3> {
        let f = &frames.frames[frame];
        match self.heel {
            Heel::Joint(j) => Some(DVec3::from(f.positions[j as usize])),
            Heel::Made => {
                let ankle = DVec3::from(f.positions[self.ankle as usize]);
                let turn = DQuat::from_array(f.orientations[self.ankle as usize]);
                Some(ankle + turn * self.heel_offset)
            }
            Heel::Raised => None,
        }
    }

    /// The foot's back end: the heel point, or the ankle for a raised heel. The foot is the
    /// segment from it to the toe.
    pub fn rear_at(&self, frames: &Frames, frame: usize) -> DVec3 {
        self.heel_at(frames, frame)
            .unwrap_or_else(|| DVec3::from(frames.frames[frame].positions[self.ankle as usize]))
    }

    /// The point a stride is measured by: the heel point, or the toe for a raised heel (both
    /// stay put while the foot is down).
    pub fn stride_point_at(&self, frames: &Frames, frame: usize) -> DVec3 {
        self.heel_at(frames, frame)
            .unwrap_or_else(|| DVec3::from(frames.frames[frame].positions[self.toe as usize]))
    }

    /// Every contact point's position in every frame (`[frame][point]`, points as
    /// [`Foot::points_at`] lists them).
    pub(crate) fn track(&self, frames: &Frames) -> Vec<Vec<DVec3>> {
        (0..frames.frames.len())
            .map(|f| self.points_at(frames, f))
            .collect()
    }

    /// Every contact point's position in a frame: the contact joints, then a made heel.
    pub fn points_at(&self, frames: &Frames, frame: usize) -> Vec<DVec3> {
        let f = &frames.frames[frame];
        let mut points: Vec<DVec3> = self
            .contacts
            .iter()
            .map(|&j| DVec3::from(f.positions[j as usize]))
            .collect();
        if self.heel == Heel::Made {
            points.extend(self.heel_at(frames, frame));
        }
        points
    }
}

pub(crate) fn height(frames: &Frames, frame: usize, joint: u32) -> f64 {
    frames.frames[frame].positions[joint as usize][1]
}

/// The median height of each joint over the frames.
fn median_heights(frames: &Frames) -> Vec<f64> {
    (0..frames.joints.len())
        .map(|j| {
            let mut heights: Vec<f64> = frames.frames.iter().map(|f| f.positions[j][1]).collect();
            heights.sort_by(f64::total_cmp);
            heights[heights.len() / 2]
        })
        .collect()
}

/// The lowest height each joint reaches over the frames.
fn lowest_heights(frames: &Frames) -> Vec<f64> {
    let mut lowest = vec![f64::INFINITY; frames.joints.len()];
    for f in &frames.frames {
        for (l, p) in lowest.iter_mut().zip(&f.positions) {
            *l = l.min(p[1]);
        }
    }
    lowest
}

/// The scale of the figure in these frames, with the ground at `ground` (or the lowest
/// height reached, when nothing comes within contact height of it).
pub(crate) fn scale(frames: &Frames, ground: f64, metres_per_unit: f64) -> Scale {
    let lowest = lowest_heights(frames);
    let first = &frames.frames[0].positions;
    let top = first.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    let lowest_any = lowest.iter().copied().fold(f64::INFINITY, f64::min);
    let measure = |ground: f64| (top - ground).max(f64::MIN_POSITIVE);
    let contact = |ground: f64| CONTACT_HEIGHT * measure(ground) / REFERENCE_HEIGHT;
    let (ground, ground_from) = if lowest_any - ground <= contact(ground) {
        (ground, "given")
    } else {
        (lowest_any, "lowest")
    };
    let height = measure(ground);
    Scale {
        ground,
        ground_from,
        height,
        factor: height * metres_per_unit / REFERENCE_HEIGHT,
        contact_height: CONTACT_HEIGHT * height / REFERENCE_HEIGHT,
        skating_speed: SKATING_SPEED * height / REFERENCE_HEIGHT,
        metres_per_unit,
    }
}

/// The feet: left, right; or with more than two, left and right of each pair from the front.
pub(crate) fn find_feet(frames: &Frames, scale: &Scale) -> Vec<Foot> {
    let lowest = lowest_heights(frames);
    let median = median_heights(frames);
    let parents: Vec<Option<u32>> = frames.joints.iter().map(|j| j.parent).collect();
    let limit = scale.ground + FOOT_ROOT_SHARE * scale.height;
    let mut roots: Vec<(u32, Vec<u32>)> = Vec::new();
    for j in 0..frames.joints.len() as u32 {
        if parents[j as usize].is_none() || lowest[j as usize] - scale.ground > scale.contact_height
        {
            continue;
        }
        let mut root = j;
        while let Some(p) = parents[root as usize] {
            if parents[p as usize].is_none() || median[p as usize] >= limit {
                break;
            }
            root = p;
        }
        match roots.iter_mut().find(|(r, _)| *r == root) {
            Some((_, contacts)) => contacts.push(j),
            None => roots.push((root, vec![j])),
        }
    }
    let mut feet: Vec<Foot> = roots
        .into_iter()
        .map(|(root, contacts)| make_foot(frames, &parents, root, contacts))
        .collect();
    name_sides(frames, scale, &mut feet);
    feet
}

fn subtree(parents: &[Option<u32>], root: u32) -> Vec<u32> {
    // Pre-order: a joint's subtree is the run of joints after it whose ancestors include it.
    let mut inside = vec![root];
    for j in root + 1..parents.len() as u32 {
        match parents[j as usize] {
            Some(p) if inside.contains(&p) => inside.push(j),
            _ => break,
        }
    }
    inside
}

/// The frame in which the foot is flattest: the ankle and the highest of its contact joints
/// are lowest together. (The ankle alone is not enough: it can be as low as in stance while
/// the heel lands and the toe is still up.)
fn flat_frame(frames: &Frames, ankle: u32, contacts: &[u32]) -> usize {
    let raised = |f: usize| {
        let highest = contacts
            .iter()
            .map(|&j| height(frames, f, j))
            .fold(f64::NEG_INFINITY, f64::max);
        height(frames, f, ankle) + highest
    };
    (0..frames.frames.len())
        .min_by(|&a, &b| raised(a).total_cmp(&raised(b)))
        .unwrap_or(0)
}

/// `v` with its vertical part removed.
pub(crate) fn horizontal(v: DVec3) -> DVec3 {
    DVec3::new(v.x, 0.0, v.z)
}

fn make_foot(frames: &Frames, parents: &[Option<u32>], ankle: u32, contacts: Vec<u32>) -> Foot {
    let flat = flat_frame(frames, ankle, &contacts);
    let at = |j: u32| DVec3::from(frames.frames[flat].positions[j as usize]);
    let ankle_at = at(ankle);
    // The foot points from the ankle to its farthest contact joint.
    let far = *contacts
        .iter()
        .max_by(|&&a, &&b| {
            let d = |j: u32| horizontal(at(j) - ankle_at).length();
            d(a).total_cmp(&d(b))
        })
        .expect("a foot has a contact joint");
    let forward = horizontal(at(far) - ankle_at).normalize_or_zero();
    let along = |j: u32| (at(j) - ankle_at).dot(forward);
    let behind = contacts
        .iter()
        .copied()
        .filter(|&j| along(j) < 0.0)
        .min_by(|&a, &b| along(a).total_cmp(&along(b)));
    let plantigrade =
        ankle_at.y - at(far).y < PLANTIGRADE_SLOPE * horizontal(at(far) - ankle_at).length();
    let (heel, rear, heel_offset) = match behind {
        Some(h) => (Heel::Joint(h), at(h), DVec3::ZERO),
        None if plantigrade => {
            let point = DVec3::new(ankle_at.x, at(far).y, ankle_at.z);
            let orientation = DQuat::from_array(frames.frames[flat].orientations[ankle as usize]);
            (
                Heel::Made,
                point,
                orientation.inverse() * (point - ankle_at),
            )
        }
        None => (Heel::Raised, ankle_at, DVec3::ZERO),
    };
    let toe = *contacts
        .iter()
        .max_by(|&&a, &&b| {
            let d = |j: u32| (at(j) - rear).dot(forward);
            d(a).total_cmp(&d(b))
        })
        .expect("a foot has a contact joint");
    let ball = parents[toe as usize]
        .filter(|&b| b != ankle && b > ankle)
        .unwrap_or(toe);
    let foot = at(ball) - ankle_at;
    let flat_pitch = foot.y.atan2(foot.dot(forward)).to_degrees();
    let knee = parents[ankle as usize].filter(|&k| parents[k as usize].is_some());
    let hip = knee
        .and_then(|k| parents[k as usize])
        .filter(|&h| parents[h as usize].is_some());
    Foot {
        name: frames.joints[ankle as usize].name.clone(),
        side: String::new(),
        ankle,
        knee,
        hip,
        contacts,
        heel,
        toe,
        ball,
        flat_pitch,
        joints: subtree(parents, ankle),
        heel_offset,
    }
}

/// The direction of travel: the top node's horizontal displacement over the frames, or the
/// feet's forward direction when it hardly moves (a kneebend).
pub(crate) fn travel_direction(frames: &Frames, feet: &[Foot], scale: &Scale) -> DVec3 {
    let top = |f: usize| DVec3::from(frames.frames[f].positions[0]);
    let moved = horizontal(top(frames.frames.len() - 1) - top(0));
    if moved.length() > scale.contact_height {
        return moved.normalize();
    }
    let forward: DVec3 = feet
        .iter()
        .map(|foot| {
            let toe = DVec3::from(frames.frames[0].positions[foot.toe as usize]);
            horizontal(toe - foot.rear_at(frames, 0)).normalize_or_zero()
        })
        .sum();
    forward.try_normalize().unwrap_or(DVec3::Z)
}

/// Sides from the positions in frame 0 against the direction of travel, and the feet in the
/// order left to right, pair by pair from the front when there are more than two.
fn name_sides(frames: &Frames, scale: &Scale, feet: &mut [Foot]) {
    if feet.is_empty() {
        return;
    }
    let forward = travel_direction(frames, feet, scale);
    let left = DVec3::Y.cross(forward); // y up, forward ahead: left is up × forward
    let place = |foot: &Foot| DVec3::from(frames.frames[0].positions[foot.ankle as usize]);
    let centre: DVec3 = feet.iter().map(place).sum::<DVec3>() / feet.len() as f64;
    let ahead = |foot: &Foot| (place(foot) - centre).dot(forward);
    let lateral = |foot: &Foot| (place(foot) - centre).dot(left);
    let ranks = front_to_back_ranks(feet.iter().map(ahead).collect());
    let order = |rank: Option<&str>| match rank {
        None | Some("front") => 0,
        Some("middle") => 1,
        _ => 2,
    };
    for (foot, rank) in feet.iter_mut().zip(&ranks) {
        let side = if lateral(foot) >= 0.0 {
            "left"
        } else {
            "right"
        };
        foot.side = match rank {
            Some(r) => format!("{side} {r}"),
            None => side.to_string(),
        };
    }
    let mut keyed: Vec<(usize, f64, Foot)> = feet
        .iter()
        .zip(&ranks)
        .map(|(foot, &rank)| (order(rank), -lateral(foot), foot.clone()))
        .collect();
    keyed.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    for (slot, (_, _, foot)) in feet.iter_mut().zip(keyed) {
        *slot = foot;
    }
}

/// `front`, `middle`, `hind` for figures with more than two feet (by pairs, front first).
fn front_to_back_ranks(ahead: Vec<f64>) -> Vec<Option<&'static str>> {
    if ahead.len() <= 2 {
        return vec![None; ahead.len()];
    }
    let mut order: Vec<usize> = (0..ahead.len()).collect();
    order.sort_by(|&a, &b| ahead[b].total_cmp(&ahead[a]));
    let pairs = ahead.len().div_ceil(2);
    let mut ranks = vec![None; ahead.len()];
    for (position, &i) in order.iter().enumerate() {
        let pair = position / 2;
        ranks[i] = Some(if pair == 0 {
            "front"
        } else if pair + 1 == pairs {
            "hind"
        } else {
            "middle"
        });
    }
    ranks
}
