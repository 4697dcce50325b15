//! The analysis against frames built here with known answers: a walker whose contacts,
//! strides and leg angles are set by construction, heading 30° off the z axis (so the plane
//! of progression is not a coordinate plane), and still figures with one fault injected each.

use glam::DVec3;
use skel_frames::{FrameData, Frames, JointInfo};
use skel_gait::{analyze, Heel, Limits, Options};

const FPS: f64 = 100.0;
/// Frames per stride, stride length, stance frames.
const T: usize = 100;
const STRIDE: f64 = 1.2;
const STANCE: usize = 60;
const THIGH: f64 = 0.45;
const SHANK: f64 = 0.43;
const FOOT: f64 = 0.25;

fn heading() -> DVec3 {
    DVec3::new(30f64.to_radians().sin(), 0.0, 30f64.to_radians().cos())
}

fn joint(name: &str, parent: Option<u32>, axes: &[&str]) -> JointInfo {
    JointInfo {
        name: name.into(),
        parent,
        axes: axes.iter().map(|a| a.to_string()).collect(),
    }
}

/// body, pelvis, then per leg hip knee ankle toe heel, then a head on the pelvis.
fn biped_joints() -> Vec<JointInfo> {
    let mut joints = vec![joint("body", None, &[]), joint("pelvis", Some(0), &[])];
    for side in ["l", "r"] {
        let hip = joints.len() as u32;
        joints.push(joint(&format!("{side}_hip"), Some(1), &[]));
        joints.push(joint(&format!("{side}_knee"), Some(hip), &["x"]));
        joints.push(joint(&format!("{side}_ankle"), Some(hip + 1), &[]));
        joints.push(joint(&format!("{side}_toe"), Some(hip + 2), &[]));
        joints.push(joint(&format!("{side}_heel"), Some(hip + 2), &[]));
    }
    joints.push(joint("head", Some(1), &[]));
    joints
}

/// The walker's first initial contact per leg (left, right).
const FIRST_CONTACT: [usize; 2] = [10, 60];

/// The phase of a leg in its cycle, 0 at initial contact.
fn phase(frame: usize, leg: usize) -> f64 {
    ((frame + T - FIRST_CONTACT[leg]) % T) as f64 / T as f64
}

fn hip_angle(p: f64) -> f64 {
    5.0 + 20.0 * (2.0 * std::f64::consts::PI * p).cos()
}

/// 5° at 22% of the cycle (mid-stance), 60° at 72% (swing), as people's knees.
fn knee_angle(p: f64) -> f64 {
    let wave = (1.0 - (2.0 * std::f64::consts::PI * (p - 0.22)).cos()) / 2.0;
    5.0 + 55.0 * wave.powi(4)
}

/// The heel's place along the heading: the stance it is in (or last left) and the next.
fn heel_along(frame: usize, leg: usize) -> (f64, f64) {
    let since = (frame + T - FIRST_CONTACT[leg]) % T;
    let stance_start = frame as f64 - since as f64; // may be negative before the first
    let n = ((stance_start - FIRST_CONTACT[leg] as f64) / T as f64).round();
    let here = n * STRIDE + leg as f64 * STRIDE / 2.0;
    if since < STANCE {
        (here, 0.0)
    } else {
        let w = (since - STANCE) as f64 / (T - STANCE) as f64;
        (here + w * STRIDE, 0.1)
    }
}

fn walker_frame(frame: usize) -> FrameData {
    let d = heading();
    let left = DVec3::Y.cross(d);
    let mut positions = vec![DVec3::ZERO; 13];
    let travel = STRIDE * frame as f64 / T as f64;
    positions[0] = d * travel + DVec3::Y * 0.95;
    positions[1] = positions[0] - DVec3::Y * 0.05;
    for (leg, first) in FIRST_CONTACT.iter().enumerate() {
        let base = 2 + 5 * leg;
        let lateral = if leg == 0 { 0.1 } else { -0.1 };
        let (along, lift) = heel_along(frame, leg);
        let since = (frame + T - first) % T;
        // The heel lands first and the toe leaves last: the other end is raised then.
        let (heel_up, toe_up) = match since {
            0 => (0.0, 0.06),
            s if s == STANCE - 1 => (0.06, 0.0),
            _ => (0.0, 0.0),
        };
        let heel = d * along + left * lateral + DVec3::Y * (lift + heel_up);
        positions[base + 4] = heel;
        positions[base + 3] = d * (along + FOOT) + left * lateral + DVec3::Y * (lift + toe_up);
        // The leg is built up from the foot: the ankle above the heel, then the shank and
        // the thigh at the constructed angles (the hips are where the leg puts them).
        let p = phase(frame, leg);
        let (thigh, shank) = (
            hip_angle(p).to_radians(),
            (hip_angle(p) - knee_angle(p)).to_radians(),
        );
        let down = |a: f64| d * a.sin() - DVec3::Y * a.cos();
        positions[base + 2] = d * (along + 0.05) + left * lateral + DVec3::Y * (lift + 0.08);
        positions[base + 1] = positions[base + 2] - down(shank) * SHANK;
        positions[base] = positions[base + 1] - down(thigh) * THIGH;
    }
    positions[12] = positions[1] + DVec3::Y * 0.8;
    FrameData {
        positions: positions.iter().map(|p| p.to_array()).collect(),
        orientations: vec![[0.0, 0.0, 0.0, 1.0]; 13],
        angles: biped_joints()
            .iter()
            .map(|j| vec![0.0; j.axes.len()])
            .collect(),
    }
}

fn walker(frames: usize) -> Frames {
    Frames {
        format: skel_frames::FORMAT.into(),
        version: skel_frames::VERSION,
        fps: FPS,
        joints: biped_joints(),
        frames: (0..frames).map(walker_frame).collect(),
    }
}

#[test]
fn the_walkers_feet_sides_heels_and_toes_are_found_from_the_tree_and_positions() {
    let analysis = analyze(&walker(310), &Options::default()).unwrap();
    let names: Vec<(&str, &str)> = analysis
        .feet
        .iter()
        .map(|f| (f.name.as_str(), f.side.as_str()))
        .collect();
    assert_eq!(names, [("l_ankle", "left"), ("r_ankle", "right")]);
    for foot in &analysis.feet {
        assert_eq!(foot.heel, Heel::Joint(foot.ankle + 2));
        assert_eq!(foot.toe, foot.ankle + 1);
        assert_eq!(
            (foot.knee, foot.hip),
            (Some(foot.ankle - 1), Some(foot.ankle - 2))
        );
    }
    let d = heading();
    let direction = DVec3::from(analysis.direction);
    assert!((direction - d).length() < 1e-9, "{direction}");
}

#[test]
fn events_strides_cadence_speed_stance_and_double_support_are_the_constructed_ones() {
    let analysis = analyze(&walker(310), &Options::default()).unwrap();
    let left = &analysis.events[0];
    assert_eq!(left.heel_strikes, [10, 110, 210]);
    assert_eq!(left.toe_offs, [70, 170, 270]);
    let right = &analysis.events[1];
    assert_eq!(right.heel_strikes, [60, 160, 260]);
    // The right foot is down at frame 0 (since its contact at -40): no initial contact there.
    assert_eq!(right.contacts[0].start, 0);
    assert!(right.contacts[0].strike.is_none());
    assert_eq!(right.toe_offs, [20, 120, 220]);
    let st = analysis.spatiotemporal.as_ref().unwrap();
    assert_eq!(st.strides, 4);
    assert!(
        (st.stride_length - STRIDE).abs() < 1e-9,
        "{}",
        st.stride_length
    );
    assert!((st.stride_time - 1.0).abs() < 1e-12);
    assert!((st.cadence - 120.0).abs() < 1e-9);
    assert!((st.speed - STRIDE).abs() < 1e-9);
    assert!((st.stance_percent - 60.0).abs() < 1e-9);
    assert!(
        (st.double_support_percent - 20.0).abs() < 1e-9,
        "{}",
        st.double_support_percent
    );
    for stride in &analysis.strides {
        assert!((DVec3::from(stride.direction) - heading()).length() < 1e-9);
    }
}

#[test]
fn normalised_hip_and_knee_curves_are_the_constructed_angles() {
    let analysis = analyze(&walker(310), &Options::default()).unwrap();
    assert_eq!(analysis.sagittal.legs.len(), 2);
    for leg in &analysis.sagittal.legs {
        assert_eq!(leg.strides, 2);
        for p in 0..skel_gait::CYCLE_POINTS {
            let phase = p as f64 / 50.0;
            let hip = hip_angle(phase);
            assert!(
                (leg.hip.mean[p] - hip).abs() < 1e-9,
                "hip at {p}: {} vs {hip}",
                leg.hip.mean[p]
            );
            let knee = knee_angle(phase);
            assert!(
                (leg.knee.mean[p] - knee).abs() < 1e-9,
                "knee at {p}: {} vs {knee}",
                leg.knee.mean[p]
            );
            assert!(leg.hip.sd[p] < 1e-9);
            // Mid-stance the foot is flat: dorsiflexion is minus the shank's inclination.
            if (2..28).contains(&p) {
                let ankle = -(hip - knee);
                assert!((leg.ankle.mean[p] - ankle).abs() < 1e-9, "ankle at {p}");
            }
        }
        assert!((leg.toe_off_percent - 60.0).abs() < 1e-9);
    }
}

#[test]
fn sagittal_angles_follow_the_clinical_signs() {
    // One frame by hand: thigh 30° forward, shank 10° back of vertical (knee 40°), the foot
    // (ankle → toe, the walker's ball) pitched 10° toe up from where it lies flat:
    // dorsiflexion 10 + 10 = 20°.
    let d = heading();
    let down = |deg: f64| d * deg.to_radians().sin() - DVec3::Y * deg.to_radians().cos();
    let mut frames = walker(2);
    let f = &mut frames.frames[0].positions;
    let hip = DVec3::from(f[2]);
    let knee = hip + down(30.0) * THIGH;
    let ankle = knee + down(-10.0) * SHANK;
    let heel = ankle - DVec3::Y * 0.05;
    // Flat, the walker's toe is 0.20 ahead of its ankle and 0.08 below it.
    let flat = 0.08f64.atan2(0.20) - 10f64.to_radians();
    let reach = 0.20f64.hypot(0.08);
    let toe = ankle + (d * flat.cos() - DVec3::Y * flat.sin()) * reach;
    (f[3], f[4], f[5], f[6]) = (
        knee.to_array(),
        ankle.to_array(),
        toe.to_array(),
        heel.to_array(),
    );
    let analysis = analyze(&walker(310), &Options::default()).unwrap();
    let foot = &analysis.feet[0];
    let [h, k, a] = skel_gait::angles::sagittal_at(&frames, foot, 0, d).unwrap();
    assert!(
        (h - 30.0).abs() < 1e-9 && (k - 40.0).abs() < 1e-9 && (a - 20.0).abs() < 1e-9,
        "{h} {k} {a}"
    );
}

/// A figure standing still, both feet flat, for `n` frames.
fn standing(n: usize) -> Frames {
    let mut frames = walker(1);
    let still = frames.frames[0].clone();
    frames.frames = vec![still; n];
    for f in &mut frames.frames {
        for leg in 0..2 {
            let base = 2 + 5 * leg;
            f.positions[base + 3][1] = 0.0;
            f.positions[base + 4][1] = 0.0;
        }
    }
    frames
}

#[test]
fn slip_of_a_supporting_toe_is_measured_from_where_its_support_began() {
    let mut frames = standing(40);
    // The left heel lifts off at frame 10 and the toe then slides 3 mm a frame for 10 frames.
    for (f, frame) in frames.frames.iter_mut().enumerate().skip(10) {
        frame.positions[6][1] = 0.02;
        frame.positions[5][2] += 0.003 * (f.min(20) - 10) as f64;
    }
    let analysis = analyze(&frames, &Options::default()).unwrap();
    let slip = &analysis.quality.slip;
    assert!((slip.max - 0.03).abs() < 1e-12, "{slip:?}");
    assert_eq!(slip.worst, Some((0, 20)));
    assert!(
        slip.max_percent_of_stride.is_none(),
        "no stride, no percentage"
    );
}

#[test]
fn skating_counts_the_frame_pairs_with_a_foot_joint_in_contact_moving_fast() {
    let mut frames = standing(40);
    // 1 cm a frame at 100 fps is 1 m/s, over the 0.5 m/s threshold: frames 10..20 (10 pairs).
    // The toe then stays where it got to.
    for (f, frame) in frames.frames.iter_mut().enumerate().skip(10) {
        frame.positions[10][0] += 0.01 * (f.min(20) - 10) as f64;
    }
    let skating = analyze(&frames, &Options::default())
        .unwrap()
        .quality
        .skating;
    assert_eq!(
        (skating.pairs, skating.contact_pairs, skating.skating_pairs),
        (39, 39, 10)
    );
    assert!((skating.ratio - 10.0 / 39.0).abs() < 1e-12);
    // 0.4 cm a frame (0.4 m/s) does not skate.
    let mut slow = standing(40);
    for (f, frame) in slow.frames.iter_mut().enumerate() {
        frame.positions[10][0] += 0.004 * f as f64;
    }
    assert_eq!(
        analyze(&slow, &Options::default())
            .unwrap()
            .quality
            .skating
            .skating_pairs,
        0
    );
}

#[test]
fn penetration_segment_drift_and_limit_excursions_are_found_where_they_were_put() {
    let mut frames = standing(20);
    // The heel sinks 2 cm (which stretches the ankle-heel segment by less than 2 cm) and
    // the head rises 3 cm off the pelvis: the worst drift is the head's.
    frames.frames[5].positions[6][1] = -0.02;
    frames.frames[7].positions[12][1] += 0.03;
    frames.frames[9].angles[3] = vec![-7.5];
    let mut limits = Limits {
        ranges: vec![Vec::new(); 13],
    };
    limits.ranges[3] = vec![Some((0.0, 150.0))];
    let options = Options {
        limits: Some(limits),
        ..Options::default()
    };
    let q = analyze(&frames, &options).unwrap().quality;
    assert!((q.penetration.depth - 0.02).abs() < 1e-12);
    assert_eq!(q.penetration.worst, Some(("l_heel".to_string(), 5)));
    assert_eq!(q.penetration.frames_below, 1);
    assert!((q.segments.max - 0.03).abs() < 1e-12, "{:?}", q.segments);
    assert_eq!(q.segments.worst, Some(("head".to_string(), 7)));
    let limits = q.limits.unwrap();
    assert_eq!(limits.count, 1);
    assert!((limits.max - 7.5).abs() < 1e-12);
    assert_eq!(
        limits.worst,
        Some(("l_knee".to_string(), "x".to_string(), 9))
    );
}

#[test]
fn the_units_do_not_matter() {
    let frames = walker(310);
    let mut inches = frames.clone();
    for f in &mut inches.frames {
        for p in &mut f.positions {
            *p = p.map(|v| v / 0.0254);
        }
    }
    let (a, b) = (
        analyze(&frames, &Options::default()).unwrap(),
        analyze(&inches, &Options::default()).unwrap(),
    );
    assert_eq!(a.events[0].heel_strikes, b.events[0].heel_strikes);
    assert_eq!(a.events[1].toe_offs, b.events[1].toe_offs);
    let (sa, sb) = (a.spatiotemporal.unwrap(), b.spatiotemporal.unwrap());
    assert!((sa.stride_length / 0.0254 - sb.stride_length).abs() < 1e-9);
    assert!((sa.cadence - sb.cadence).abs() < 1e-9);
    assert!((a.sagittal.legs[0].knee.mean[20] - b.sagittal.legs[0].knee.mean[20]).abs() < 1e-9);
}

#[test]
fn bad_frames_are_refused_with_the_place() {
    let mut frames = walker(3);
    frames.frames[2].positions[4][1] = f64::NAN;
    let e = analyze(&frames, &Options::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "frame 2, joint `l_ankle`: a position is not a finite number"
    );
    let one = walker(1);
    assert_eq!(
        analyze(&one, &Options::default()).unwrap_err().to_string(),
        "1 frame(s): a gait analysis needs at least two"
    );
    // A figure that grows up from its top node: nothing below the top node touches.
    let mut tree = walker(3);
    for f in &mut tree.frames {
        for (j, p) in f.positions.iter_mut().enumerate() {
            p[1] = if j == 0 { 0.0 } else { 1.0 + j as f64 * 0.1 };
        }
    }
    let e = analyze(&tree, &Options::default()).unwrap_err().to_string();
    assert!(
        e.starts_with("no feet: no joint below the top node comes within"),
        "{e}"
    );
    assert!(
        e.contains("the lowest joint below the top node is `pelvis`"),
        "{e}"
    );
    let mut limits = Limits::default();
    limits.ranges.push(Vec::new());
    let options = Options {
        limits: Some(limits),
        ..Options::default()
    };
    let e = analyze(&walker(3), &options).unwrap_err().to_string();
    assert_eq!(
        e,
        "the figure does not fit the frames: it has 1 joints and the frames 13"
    );
}
