//! The geometry of a walk: a leg as two links in its sagittal plane, angles and headings,
//! and rigid motions of the ground plane.
//!
//! A vector in a leg's sagittal plane is a [`DVec2`] whose `x` is up (the global y) and
//! whose `y` is ahead (the global z, or the foot's heading): the leg's pitch angles turn
//! `x` toward `y` (a positive angle about the global x swings a hanging segment back).

use super::Leg;
use crate::motor::walk::plan::RANGE_MARGIN;
use glam::{DQuat, DVec2, DVec3};
use skel_model::{AngleRange, Axis, Figure, JointId};

/// A leg's measured geometry.
#[derive(Clone, Debug)]
pub(crate) struct Geometry {
    /// Initial positions of hip, knee, ankle.
    pub(super) hip0: DVec3,
    pub(super) ankle0: DVec3,
    /// Thigh (hip to knee) and shank (knee to ankle) in the sagittal plane.
    pub(super) thigh: DVec2,
    pub(super) shank: DVec2,
    /// Knee range, and the sign of flexion (+1: the range reaches further above 0).
    pub(crate) kmin: f64,
    pub(crate) kmax: f64,
    pub(super) sign: f64,
    /// Every joint of the foot (the ankle's subtree but the ankle) with its initial
    /// position, and whether it is carried by the ball of the foot.
    pub(super) foot: Vec<(JointId, DVec3, bool)>,
    pub(super) ball0: Option<DVec3>,
    /// The heel's initial place: the heel joint's, or a point made from the foot
    /// (`roles::made_heel`) for a foot that rolls without one; None for a flat foot.
    pub(super) heel0: Option<DVec3>,
    /// The leg's own frame: the turn taking the global x to the knee's hinge (its local x
    /// at rest; the identity for a figure without `axis` clauses). The leg bends in the
    /// plane across it, as a straight human leg bends in the global y-z plane.
    pub(crate) hinge: DQuat,
    /// The ankle's offset from the hip along the hinge at rest: how far the leg's plane
    /// stands off the hip (an imported CMU leg, splayed 20°, has 0).
    pub(super) plane_x: f64,
}

impl Geometry {
    /// A leg's geometry from the figure's initial coordinates and orientations, or why it
    /// has none (its knee declares no x).
    pub(crate) fn of(figure: &Figure, leg: &Leg) -> Result<Geometry, String> {
        let pos = |j: JointId| DVec3::from(figure.positions[j as usize]);
        let (hip0, knee0, ankle0) = (pos(leg.hip), pos(leg.knee), pos(leg.ankle));
        let (kmin, kmax) = match figure.axes[leg.knee as usize].get(Axis::X).map(|d| d.range) {
            Some(AngleRange::Limited { min, max }) => (min.min(max), min.max(max)),
            Some(AngleRange::Free) => (-180.0, 180.0),
            None => {
                return Err(format!(
                    "the knee `{}` does not declare x",
                    figure.name(leg.knee)
                ))
            }
        };
        let sign = if -kmin > kmax { -1.0 } else { 1.0 };
        let n = DQuat::from_array(figure.orientation(leg.knee)).normalize() * DVec3::X;
        let hinge = DQuat::from_rotation_arc(DVec3::X, n.normalize());
        let in_leg = |v: DVec3| hinge.inverse() * v;
        let heel0 = match (leg.heel, leg.toe) {
            (Some(h), _) => Some(pos(h)),
            (None, Some(toe)) if leg.ball.is_some() => Some(DVec3::from(
                crate::motor::roles::made_heel(figure, leg.ankle, toe),
            )),
            _ => None,
        };
        let ball_range = leg.ball.map(|b| figure.subtree(b));
        let foot = figure
            .subtree(leg.ankle)
            .skip(1)
            .map(|j| {
                let carried = ball_range.as_ref().is_some_and(|r| r.contains(&j));
                (j, pos(j), carried)
            })
            .collect();
        Ok(Geometry {
            hip0,
            ankle0,
            thigh: yz(in_leg(knee0 - hip0)),
            shank: yz(in_leg(ankle0 - knee0)),
            kmin,
            kmax,
            sign,
            foot,
            ball0: leg.ball.map(pos),
            heel0,
            hinge,
            plane_x: in_leg(ankle0 - hip0).x,
        })
    }

    /// How far the leg is bent from straight (degrees, the angle between thigh and shank)
    /// with its hip at `d` from its ankle (hip − ankle), its plane through the ankle.
    pub(crate) fn bend_at(&self, d: DVec3) -> f64 {
        let (l1, l2, c, _) = self.lengths();
        let r2 = d.length_squared() - self.plane_x * self.plane_x;
        ((r2 - l1 * l1 - l2 * l2) / (2.0 * c))
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees()
    }

    /// How far the hip must drop straight down from `d` (hip − ankle) for the leg to be
    /// bent `bend` degrees from straight, and the bend reached (within 0…179°, and the
    /// hip above the ankle).
    pub(crate) fn drop_for(&self, d: DVec3, bend: f64) -> (f64, f64) {
        let (l1, l2, c, _) = self.lengths();
        let bend = bend.clamp(0.0, 179.0);
        let r2 = l1 * l1 + l2 * l2 + 2.0 * c * bend.to_radians().cos();
        let across = d.x * d.x + d.z * d.z - self.plane_x * self.plane_x;
        let up = (r2 - across).max(0.0).sqrt();
        (d.y - up, self.bend_at(DVec3::new(d.x, up, d.z)))
    }

    /// `v` (a foot's offset) pitched by `deg` degrees about the leg's hinge: about the
    /// global x for a leg without `axis` clauses, as [`rot3`].
    pub(super) fn pitch(&self, deg: f64, v: DVec3) -> DVec3 {
        self.hinge * rot3(deg, self.hinge.inverse() * v)
    }

    /// `v` in the leg's plane when the foot heads `heading` degrees: (up, ahead).
    pub(super) fn sagittal(&self, heading: f64, v: DVec3) -> DVec2 {
        yz(self.hinge.inverse() * (DQuat::from_rotation_y(-heading.to_radians()) * v))
    }

    /// The abduction (degrees about the foot's forward axis, `v` in the foot's heading's
    /// frame: ankle − hip) that brings the ankle into the leg's plane: the hinge turned by
    /// it has `v`'s component `plane_x` along it. Of the two, the one nearer 0.
    pub(super) fn abduction(&self, v: DVec3) -> f64 {
        let n = self.hinge * DVec3::X;
        // (Rz(β) n) · v = a cos β + b sin β + n.z v.z
        let a = n.x * v.x + n.y * v.y;
        let b = n.x * v.y - n.y * v.x;
        let c = self.plane_x - n.z * v.z;
        let r = a.hypot(b);
        if r < 1e-12 {
            return 0.0;
        }
        let phi = b.atan2(a);
        let spread = (c / r).clamp(-1.0, 1.0).acos();
        let (p, m) = (
            wrap((phi + spread).to_degrees()),
            wrap((phi - spread).to_degrees()),
        );
        if p.abs() <= m.abs() {
            p
        } else {
            m
        }
    }

    /// The thigh's and the shank's lengths, the product of the two, and the knee's angle
    /// at which the leg is as it stands at rest (degrees from the thigh to the shank).
    pub(super) fn lengths(&self) -> (f64, f64, f64, f64) {
        let (a, b) = (self.thigh, self.shank);
        let c = a.dot(b);
        let s = b.perp_dot(a);
        (a.length(), b.length(), c.hypot(s), s.atan2(c).to_degrees())
    }

    /// The longest hip-to-ankle distance the knee's range allows.
    pub(super) fn reach(&self) -> f64 {
        let (l1, l2, c, delta) = self.lengths();
        let k = delta.clamp(self.kmin, self.kmax);
        (l1 * l1 + l2 * l2 + 2.0 * c * (k - delta).to_radians().cos())
            .max(0.0)
            .sqrt()
    }

    /// Thigh pitch and knee angle putting the ankle at `d` (ankle − hip, in the sagittal
    /// plane) from the hip. `current`: the knee now; `stance` keeps to the solution nearest
    /// it.
    pub(super) fn solve(&self, d: DVec2, current: f64, stance: bool) -> (f64, f64) {
        let (l1, l2, c, delta) = self.lengths();
        let r2 = d.length_squared();
        let cos = ((r2 - l1 * l1 - l2 * l2) / (2.0 * c)).clamp(-1.0, 1.0);
        let a = cos.acos().to_degrees();
        let (plus, minus) = (delta + a, delta - a);
        // A knee that can bend one way only (the dragon's) has one branch in its range:
        // a stance keeps to the one nearest the knee now among those in range.
        let inside = |k: f64| k >= self.kmin - 1e-9 && k <= self.kmax + 1e-9;
        let k = if stance {
            let nearer = (plus - current).abs() <= (minus - current).abs();
            match (inside(plus), inside(minus)) {
                (true, false) => plus,
                (false, true) => minus,
                _ if nearer => plus,
                _ => minus,
            }
        } else if self.sign > 0.0 {
            plus
        } else {
            minus
        };
        let k = k.clamp(self.kmin, self.kmax);
        let v = self.thigh + rot(k, self.shank);
        let t = wrap(d.to_angle().to_degrees() - v.to_angle().to_degrees());
        (t, k)
    }
}

/// The ankle's x range, [`RANGE_MARGIN`] inside its bounds (unbounded if free).
pub(super) fn ankle_range(figure: &Figure, leg: &Leg) -> (f64, f64) {
    x_range(figure, leg.ankle)
}

/// A joint's x range, [`RANGE_MARGIN`] inside its bounds (unbounded if free).
pub(super) fn x_range(figure: &Figure, joint: JointId) -> (f64, f64) {
    match figure.axes[joint as usize].get(Axis::X).map(|d| d.range) {
        Some(AngleRange::Limited { min, max }) => {
            (min.min(max) + RANGE_MARGIN, min.max(max) - RANGE_MARGIN)
        }
        _ => (f64::NEG_INFINITY, f64::INFINITY),
    }
}

/// `v` in a sagittal plane turned by `deg` degrees (up toward ahead).
pub(super) fn rot(deg: f64, v: DVec2) -> DVec2 {
    DVec2::from_angle(deg.to_radians()).rotate(v)
}

/// An angle in degrees, in (−180, 180].
pub(super) fn wrap(a: f64) -> f64 {
    let mut a = a % 360.0;
    if a > 180.0 {
        a -= 360.0;
    }
    if a <= -180.0 {
        a += 360.0;
    }
    a
}

/// `v` in the sagittal plane through the global z: (up, ahead).
pub(super) fn yz(v: DVec3) -> DVec2 {
    DVec2::new(v.y, v.z)
}

/// `v` in the sagittal plane of a leg heading `heading` degrees: (up, ahead).
pub(super) fn sagittal(heading: f64, v: DVec3) -> DVec2 {
    yz(DQuat::from_rotation_y(-heading.to_radians()) * v)
}

/// The heading (degrees about y from +z) of a frame's z axis, seen from above.
pub(super) fn heading_of(q: DQuat) -> f64 {
    let z = q * DVec3::Z;
    z.x.atan2(z.z).to_degrees()
}

/// `v` turned by `deg` degrees about the global x.
pub(super) fn rot3(deg: f64, v: DVec3) -> DVec3 {
    DQuat::from_rotation_x(deg.to_radians()) * v
}

/// The smoothstep of `s` clamped to 0…1: 0 and 1 with zero slope at both ends.
pub(super) fn smooth(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// The pitch (about x) of a frame whose x axis is the global x.
pub(super) fn pitch(q: DQuat) -> f64 {
    let y = q * DVec3::Y;
    y.z.atan2(y.y).to_degrees()
}

/// A rigid motion of the ground plane: a turn about y by `yaw` degrees, then a shift.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Rigid {
    pub(super) yaw: f64,
    pub(super) shift: DVec3,
}

impl Rigid {
    pub(super) const IDENTITY: Rigid = Rigid {
        yaw: 0.0,
        shift: DVec3::ZERO,
    };

    /// A turn by `yaw` degrees about the vertical through `centre`.
    pub(super) fn turn_about(yaw: f64, centre: DVec3) -> Rigid {
        let c = DVec3::new(centre.x, 0.0, centre.z);
        Rigid {
            yaw,
            shift: c - DQuat::from_rotation_y(yaw.to_radians()) * c,
        }
    }

    pub(super) fn apply(&self, p: DVec3) -> DVec3 {
        DQuat::from_rotation_y(self.yaw.to_radians()) * p + self.shift
    }

    /// `self` after `then`... that is, `self ∘ inner`: `inner` first.
    pub(super) fn after(&self, inner: &Rigid) -> Rigid {
        Rigid {
            yaw: self.yaw + inner.yaw,
            shift: DQuat::from_rotation_y(self.yaw.to_radians()) * inner.shift + self.shift,
        }
    }
}
