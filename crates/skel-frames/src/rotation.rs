//! Rotations about a joint's declared axes, and their inverse: the decomposition of a
//! relative rotation into angles about the declared axes, in declaration order.
//!
//! A joint's angles `(θ1, θ2, θ3)` about its declared axes `(a1, a2, a3)` describe its
//! rotation relative to its initial frame as its parent carries it (the parent's frame times
//! the joint's initial orientation relative to the parent's, `O_p⁻¹ · O_j`: the identity
//! for joints without an `axis` clause) as the *intrinsic* sequence
//! `R = R_a1(θ1) · R_a2(θ2) · R_a3(θ3)`: a gimbal whose first ring is mounted on the parent.
//! The functions here work on that relative rotation, in the joint's initial local axes;
//! `Processor::relative_rotation` computes it from a pose.
//! A joint that declares fewer than three axes is decomposed with the missing axes appended
//! (in x, y, z order); their angles are the rotation it made about axes it does not declare.

use glam::{DMat3, DQuat, DVec3};
use skel_model::{Axis, AxisSet};

/// The largest turn about an undeclared axis that counts as none, in degrees: rounding, not
/// motion.
pub const UNDECLARED_TOLERANCE: f64 = 1e-6;

/// The unit vector of an axis.
pub fn unit(axis: Axis) -> DVec3 {
    match axis {
        Axis::X => DVec3::X,
        Axis::Y => DVec3::Y,
        Axis::Z => DVec3::Z,
    }
}

/// The rotation by `degrees` about a coordinate axis.
pub fn about(axis: Axis, degrees: f64) -> DQuat {
    DQuat::from_axis_angle(unit(axis), degrees.to_radians())
}

/// `(sin x, cos x)` for `x` in radians, within a few units in the last place of the exact
/// values (the tests compare it with the standard library's over a wide range).
///
/// Forward kinematics spends most of its time on the sine and cosine of half of every angle
/// (a CMU skeleton has 59 angles per frame), and `f64::sin_cos` is two library calls that
/// reduce the argument twice. This reduces it once (Cody–Waite, by π/2, exact for angles up
/// to millions of turns; beyond that it defers to the library) and evaluates both fdlibm
/// kernels' polynomials on `[-π/4, π/4]`: several times faster, and branch-light.
#[inline]
#[allow(clippy::excessive_precision)] // fdlibm's constants, as published
pub fn sin_cos(x: f64) -> (f64, f64) {
    // π/2 in three parts: the first has 33 significant bits, so `k · PIO2_1` is exact for
    // |k| < 2^20 (fdlibm's `pio2_1`, `pio2_2`, `pio2_2t`).
    const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
    const PIO2_2: f64 = 6.077_100_506_303_965_976_6e-11;
    const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
    // fdlibm's __kernel_sin and __kernel_cos coefficients.
    const S: [f64; 6] = [
        -1.666_666_666_666_663_243_48e-1,
        8.333_333_333_322_489_461_24e-3,
        -1.984_126_982_985_794_931_34e-4,
        2.755_731_370_707_006_767_89e-6,
        -2.505_076_025_340_686_341_95e-8,
        1.589_690_995_211_550_102_21e-10,
    ];
    const C: [f64; 6] = [
        4.166_666_666_666_660_190_37e-2,
        -1.388_888_888_887_410_957_49e-3,
        2.480_158_728_947_672_941_78e-5,
        -2.755_731_435_139_066_330_35e-7,
        2.087_572_321_298_174_827_90e-9,
        -1.135_964_755_778_819_482_65e-11,
    ];
    // Rounded to the nearest integer by adding and removing 1.5 · 2^52 (`f64::round` is a
    // library call on x86-64 without SSE4.1, as slow as the rest together).
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let q = x * std::f64::consts::FRAC_2_PI;
    if q.is_nan() || q.abs() >= 1_048_576.0 {
        return x.sin_cos();
    }
    let k = (q + ROUND) - ROUND;
    let r = (x - k * PIO2_1) - k * PIO2_2 - k * PIO2_2T;
    let z = r * r;
    let sin = r + r * z * (S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])))));
    let cos = 1.0 - 0.5 * z
        + z * z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    match (k as i64) & 3 {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

/// The declared axes of a joint followed by the undeclared ones: a permutation of x, y, z.
pub fn full_order(axes: &AxisSet) -> [Axis; 3] {
    let mut order = [Axis::X; 3];
    let mut n = 0;
    for decl in axes.iter() {
        order[n] = decl.axis;
        n += 1;
    }
    for axis in [Axis::X, Axis::Y, Axis::Z] {
        if !order[..n].contains(&axis) {
            order[n] = axis;
            n += 1;
        }
    }
    order
}

/// The rotation `R_a1(θ1) · R_a2(θ2) · R_a3(θ3)` for the given order and angles in degrees.
pub fn compose(order: [Axis; 3], degrees: [f64; 3]) -> DQuat {
    about(order[0], degrees[0]) * about(order[1], degrees[1]) * about(order[2], degrees[2])
}

/// The two solutions of the intrinsic Tait–Bryan decomposition of `rotation` in `order`, in
/// degrees: `R = R_a(α) R_b(β) R_c(γ)`, with `|β| ≤ 90°` for the first and the second being
/// `(α + 180°, 180° − β, γ + 180°)`.
pub fn decompose_both(rotation: DQuat, order: [Axis; 3]) -> [[f64; 3]; 2] {
    let m = DMat3::from_quat(rotation.normalize());
    // r(row, col); glam stores columns.
    let r = |row: usize, col: usize| m.col(col)[row];
    let (i, j, k) = (order[0].index(), order[1].index(), order[2].index());
    // +1 for the cyclic orders xyz, yzx, zxy; −1 for the others.
    let s = if (j + 3 - i) % 3 == 1 { 1.0 } else { -1.0 };
    let sin_b = (s * r(i, k)).clamp(-1.0, 1.0);
    let cos_b = (r(i, i).powi(2) + r(i, j).powi(2)).sqrt();
    let b = sin_b.atan2(cos_b);
    let (a, c) = if cos_b > 1e-12 {
        ((-s * r(j, k)).atan2(r(k, k)), (-s * r(i, j)).atan2(r(i, i)))
    } else {
        // Gimbal lock: only α ± γ is defined; put it all in α.
        ((s * r(k, j)).atan2(r(j, j)), 0.0)
    };
    let first = [a.to_degrees(), b.to_degrees(), c.to_degrees()];
    let second = [first[0] + 180.0, 180.0 - first[1], first[2] + 180.0];
    [first, second]
}

/// `angle + 360° · n` closest to `near`.
pub fn unwrap_near(angle: f64, near: f64) -> f64 {
    angle - 360.0 * ((angle - near) / 360.0).round()
}

/// `angle` in `(-180°, 180°]`.
pub fn wrap(angle: f64) -> f64 {
    let a = unwrap_near(angle, 0.0);
    if a <= -180.0 {
        a + 360.0
    } else {
        a
    }
}

/// A joint's angles about its declared axes, and how far it has turned about the others.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decomposed {
    /// Angles about the declared axes, in declaration order, in degrees; the rest are 0.
    pub angles: [f64; 3],
    /// The largest turn about an undeclared axis, in degrees (0 for a joint that declares
    /// all three).
    pub undeclared: f64,
}

/// Decomposes a joint's rotation relative to its initial frame (see the module
/// documentation) about its declared axes, picking of
/// the two solutions (and of the turns by 360°) the one nearest `previous`, its angles
/// before the move, so that angles change continuously.
pub fn decompose(rotation: DQuat, axes: &AxisSet, previous: [f64; 3]) -> Decomposed {
    let n = axes.len();
    if n == 0 {
        // Rigid: any turn is about an undeclared axis.
        let angle = rotation
            .normalize()
            .angle_between(DQuat::IDENTITY)
            .to_degrees();
        return Decomposed {
            angles: [0.0; 3],
            undeclared: angle,
        };
    }
    let order = full_order(axes);
    let mut best: Option<(f64, Decomposed)> = None;
    for solution in decompose_both(rotation, order) {
        let mut angles = [0.0; 3];
        let mut distance = 0.0;
        let mut undeclared: f64 = 0.0;
        for (slot, &value) in solution.iter().enumerate() {
            if slot < n {
                angles[slot] = unwrap_near(value, previous[slot]);
                distance += (angles[slot] - previous[slot]).abs();
            } else {
                undeclared = undeclared.max(wrap(value).abs());
            }
        }
        // Prefer the solution that turns least about undeclared axes, then the nearest.
        let key = undeclared * 1e6 + distance;
        if best.is_none_or(|(k, _)| key < k) {
            best = Some((key, Decomposed { angles, undeclared }));
        }
    }
    best.expect("two solutions").1
}

#[cfg(test)]
mod tests {
    use super::*;
    use skel_model::{AngleRange, AxisDecl};

    const ORDERS: [[Axis; 3]; 6] = [
        [Axis::X, Axis::Y, Axis::Z],
        [Axis::X, Axis::Z, Axis::Y],
        [Axis::Y, Axis::X, Axis::Z],
        [Axis::Y, Axis::Z, Axis::X],
        [Axis::Z, Axis::X, Axis::Y],
        [Axis::Z, Axis::Y, Axis::X],
    ];

    fn set(axes: &[Axis]) -> AxisSet {
        let mut set = AxisSet::default();
        for &axis in axes {
            set.push(AxisDecl {
                axis,
                written: (-180.0, 180.0),
                range: AngleRange::Free,
            });
        }
        set
    }

    #[test]
    fn decomposition_inverts_composition_in_every_order() {
        let samples = [
            [10.0, 20.0, 30.0],
            [-75.0, 45.0, 170.0],
            [120.0, -80.0, -20.0],
            [0.0, 0.0, 0.0],
            [-179.0, 1.0, 89.0],
        ];
        for order in ORDERS {
            for angles in samples {
                let q = compose(order, angles);
                let d = decompose(q, &set(&order), angles);
                for i in 0..3 {
                    assert!(
                        (d.angles[i] - angles[i]).abs() < 1e-9,
                        "{order:?} {angles:?} -> {:?}",
                        d.angles
                    );
                }
                assert!(d.undeclared < 1e-9);
                // And the first solution always recomposes to the same rotation.
                let [first, second] = decompose_both(q, order);
                for solution in [first, second] {
                    let back = compose(order, solution);
                    assert!(back.dot(q).abs() > 1.0 - 1e-12, "{order:?} {solution:?}");
                }
            }
        }
    }

    #[test]
    fn sin_cos_agrees_with_the_standard_library() {
        let mut worst: f64 = 0.0;
        let mut check = |x: f64| {
            let (s, c) = sin_cos(x);
            let (es, ec) = x.sin_cos();
            worst = worst.max((s - es).abs()).max((c - ec).abs());
        };
        // Every hundredth of a degree of half-angles up to ±10 turns, and quadrant edges.
        for i in -360_000..=360_000 {
            check(f64::from(i) * 0.01f64.to_radians() * 0.5);
        }
        for k in -40..=40 {
            let edge = f64::from(k) * std::f64::consts::FRAC_PI_4;
            for d in [-1e-12, -1e-300, 0.0, 1e-300, 1e-12] {
                check(edge + d);
            }
        }
        for x in [1e5, -3e6, 1e7, 1e300, 123_456.789] {
            check(x);
        }
        assert!(worst < 1e-15, "{worst:e}");
        assert!(sin_cos(f64::NAN).0.is_nan());
    }

    #[test]
    fn a_turn_about_an_undeclared_axis_is_measured() {
        let hinge = set(&[Axis::X]);
        let q = about(Axis::X, 30.0) * about(Axis::Y, 5.0);
        let d = decompose(q, &hinge, [0.0; 3]);
        assert!((d.angles[0] - 30.0).abs() < 1e-9);
        assert!((d.undeclared - 5.0).abs() < 1e-9);
        let rigid = decompose(about(Axis::Z, 12.0), &AxisSet::default(), [0.0; 3]);
        assert!((rigid.undeclared - 12.0).abs() < 1e-9);
    }

    #[test]
    fn angles_follow_the_previous_ones_past_180() {
        let hinge = set(&[Axis::Z]);
        let d = decompose(about(Axis::Z, 190.0), &hinge, [175.0, 0.0, 0.0]);
        assert!((d.angles[0] - 190.0).abs() < 1e-9, "{:?}", d.angles);
        let d = decompose(about(Axis::Z, -190.0), &hinge, [-175.0, 0.0, 0.0]);
        assert!((d.angles[0] + 190.0).abs() < 1e-9, "{:?}", d.angles);
    }
}
