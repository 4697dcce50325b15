//! The analysis of real motion capture, which nobody here wrote: CMU subject 11, trial 01
//! (120 fps), imported by skel-import. It is a soccer kick, not a walk: the subject stands
//! for about 1.6 s, steps left, right, left, kicks with the right foot while hopping on the
//! left, and lands on the right. So no walking norm is asserted on it; it is checked against
//! a second, simpler reading of its events here, against its own kick and hop as the joint
//! positions show them, against CMU's own knee angle, and against itself at another scale.

use glam::DVec3;
use skel_diagnostics::FileId;
use skel_frames::Frames;
use skel_gait::{analyze, Heel, Limits, Options};
use skel_import::{import_asf, ImportOptions, Input};

/// CMU 11_01 at `scale` (0.0254 / 0.45 gives metres).
fn cmu(scale: f64) -> (skel_model::Figure, Frames) {
    let (asf, amc) = (
        skel_testkit::mocap_text("11.asf"),
        skel_testkit::mocap_text("11_01.amc"),
    );
    let options = ImportOptions {
        scale,
        ..ImportOptions::default()
    };
    let imported = import_asf(
        Input::new(&asf, FileId(0)),
        Some(Input::new(&amc, FileId(1))),
        "11",
        &options,
    );
    assert!(!imported.has_errors(), "{:?}", imported.diagnostics);
    (imported.figure, imported.frames.unwrap())
}

const METRES: f64 = 0.0254 / 0.45;

#[test]
fn the_cmu_feet_are_found_without_heels_and_given_made_ones() {
    let (_, frames) = cmu(METRES);
    let a = analyze(&frames, &Options::default()).unwrap();
    let feet: Vec<(&str, &str)> = a
        .feet
        .iter()
        .map(|f| (f.name.as_str(), f.side.as_str()))
        .collect();
    assert_eq!(feet, [("lfoot", "left"), ("rfoot", "right")]);
    for foot in &a.feet {
        assert_eq!(
            foot.heel,
            Heel::Made,
            "a CMU foot is foot, toes, toes_end: no heel joint"
        );
        assert_eq!(
            frames.joints[foot.toe as usize].name,
            format!("{}toes_end", &foot.name[..1])
        );
        assert_eq!(
            frames.joints[foot.knee.unwrap() as usize].name,
            format!("{}tibia", &foot.name[..1])
        );
        assert_eq!(
            frames.joints[foot.hip.unwrap() as usize].name,
            format!("{}femur", &foot.name[..1])
        );
    }
}

/// A second, simpler reading of when a CMU foot is down: its `toes` joint (the ball of the
/// foot) moves horizontally slower than 0.5 m/s (central differences) while the foot's
/// lowest joint is under 10 cm (the floor of this capture lies 2-6 cm below the joints);
/// runs under 10 frames apart are joined and runs under 10 frames dropped (jitter).
fn down_by_the_toes(frames: &Frames, side: &str) -> Vec<(usize, usize)> {
    let joint = |name: String| frames.joints.iter().position(|j| j.name == name).unwrap();
    let (foot, toes, end) = (
        joint(format!("{side}foot")),
        joint(format!("{side}toes")),
        joint(format!("{side}toes_end")),
    );
    let n = frames.frames.len();
    let at = |t: usize, j: usize| frames.frames[t].positions[j];
    let down = |t: usize| {
        let (a, b) = (t.saturating_sub(1), (t + 1).min(n - 1));
        let (p, q) = (at(a, toes), at(b, toes));
        let speed = (q[0] - p[0]).hypot(q[2] - p[2]) * frames.fps / (b - a) as f64;
        let low = [foot, toes, end]
            .iter()
            .map(|&j| at(t, j)[1])
            .fold(f64::INFINITY, f64::min);
        speed < 0.5 && low < 0.10
    };
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for t in (0..n).filter(|&t| down(t)) {
        match runs.last_mut() {
            Some(run) if t - run.1 < 10 => run.1 = t + 1,
            _ => runs.push((t, t + 1)),
        }
    }
    runs.retain(|run| run.1 - run.0 >= 10);
    runs
}

#[test]
fn cmu_events_agree_with_a_reading_of_the_toes_alone() {
    let (_, frames) = cmu(METRES);
    let a = analyze(&frames, &Options::default()).unwrap();
    for (events, side) in a.events.iter().zip(["l", "r"]) {
        let runs = down_by_the_toes(&frames, side);
        let near = |f: usize, of: &[usize]| of.iter().any(|&g| f.abs_diff(g) <= 10);
        let starts: Vec<usize> = runs.iter().map(|r| r.0).collect();
        let ends: Vec<usize> = runs.iter().map(|r| r.1).collect();
        // Within 10 frames (83 ms): the simpler reading watches one joint, the analysis every
        // contact point, so they part most at toe-off, when the toe's end leaves last.
        for &f in &events.initial_contacts {
            assert!(
                near(f, &starts),
                "{side}: initial contact {f}, the toes land at {starts:?}"
            );
        }
        for &f in &events.toe_offs {
            assert!(
                near(f, &ends),
                "{side}: toe-off {f}, the toes leave at {ends:?}"
            );
        }
        // Every landing and lift-off the toes show (but the very start and end) is found.
        for &f in starts.iter().filter(|&&f| f > 10) {
            let found = events.contacts.iter().any(|c| c.start.abs_diff(f) <= 10);
            // The right foot slides after the kick's landing without leaving the ground.
            assert!(
                found || side == "r",
                "{side}: the toes land at {f}, {events:?}"
            );
        }
    }
    // Three steps before the kick: left, right, left.
    let first: Vec<(usize, usize)> = a
        .events
        .iter()
        .enumerate()
        .flat_map(|(foot, e)| e.initial_contacts.iter().map(move |&f| (f, foot)))
        .collect();
    let mut order = first.clone();
    order.sort();
    let feet: Vec<usize> = order.iter().map(|&(_, foot)| foot).take(3).collect();
    assert_eq!(feet, [0, 1, 0], "{order:?}");
}

#[test]
fn the_kick_is_the_right_foots_long_high_swing_over_a_hop_on_the_left() {
    let (figure, frames) = cmu(METRES);
    let options = Options {
        limits: Some(Limits::from_figure(&figure)),
        ..Options::default()
    };
    let a = analyze(&frames, &options).unwrap();
    let joint = |name: &str| frames.joints.iter().position(|j| j.name == name).unwrap();
    let height = |t: usize, j: usize| frames.frames[t].positions[j][1];
    // The right foot's longest swing holds the trial's highest right toe (the kick).
    let swings = |foot: usize| -> Vec<(usize, usize)> {
        let c = &a.events[foot].contacts;
        c.windows(2).map(|w| (w[0].end, w[1].start)).collect()
    };
    let kick = *swings(1).iter().max_by_key(|s| s.1 - s.0).unwrap();
    let toe = joint("rtoes_end");
    let highest = (0..a.frames)
        .max_by(|&x, &y| height(x, toe).total_cmp(&height(y, toe)))
        .unwrap();
    assert!(
        (kick.0..kick.1).contains(&highest),
        "kick {kick:?}, highest at {highest}"
    );
    assert!(height(highest, toe) > 0.5, "{}", height(highest, toe));
    // The left foot leaves the ground during it (a hop), and the root is highest then.
    let hop = swings(0)
        .into_iter()
        .find(|s| kick.0 < s.0 && s.1 < kick.1)
        .expect("a left swing inside the kick");
    let root = (0..a.frames)
        .max_by(|&x, &y| height(x, 0).total_cmp(&height(y, 0)))
        .unwrap();
    assert!(
        (hop.0..hop.1).contains(&root),
        "hop {hop:?}, root highest at {root}"
    );
    // Nothing below the ground, rigid bones (the importer's skeleton), a foot that does not
    // slip when it supports, and CMU's motion goes past the ranges its own ASF declares.
    let q = &a.quality;
    assert_eq!(q.penetration.frames_below, 0, "{:?}", q.penetration);
    assert!(q.segments.max_percent < 1e-6, "{:?}", q.segments);
    assert!(q.slip.max < 0.01, "{:?}", q.slip);
    // The worst: `rwrist`, declared `limits (-180.0 0.0)` in 11.asf, whose `ry` the AMC
    // takes to its largest value (read from the AMC's text here).
    let amc = skel_testkit::mocap_text("11_01.amc");
    let wrist = amc
        .lines()
        .filter_map(|line| line.strip_prefix("rwrist "))
        .map(|v| v.trim().parse::<f64>().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    let limits = q.limits.as_ref().unwrap();
    assert!(
        (limits.max - wrist).abs() < 1e-9,
        "{limits:?} against {wrist}"
    );
    assert_eq!(limits.worst.as_ref().unwrap().0, "rwrist");
}

/// CMU's own knee angle (the AMC's `tibia rx`, a hinge: its solver's number, not ours) is the
/// sagittal knee flexion where the leg bends in the plane of progression.
#[test]
fn the_sagittal_knee_is_cmus_own_knee_angle_where_the_leg_bends_in_the_plane() {
    let (_, frames) = cmu(METRES);
    let a = analyze(&frames, &Options::default()).unwrap();
    let d = DVec3::from(a.direction);
    let lateral = DVec3::Y.cross(d);
    let mut compared = 0;
    for foot in &a.feet {
        let (hip, knee) = (foot.hip.unwrap(), foot.knee.unwrap());
        for f in 0..frames.frames.len() {
            let at = |j: u32| DVec3::from(frames.frames[f].positions[j as usize]);
            let (thigh, shank) = (at(knee) - at(hip), at(foot.ankle) - at(knee));
            let normal = thigh.cross(shank);
            // A plane at all (bent by more than about 12°), within about 11° of the sagittal.
            if normal.length() < 0.2 * thigh.length() * shank.length()
                || normal.normalize().dot(lateral).abs() < 0.98
            {
                continue;
            }
            let [_, ours, _] = skel_gait::angles::sagittal_at(&frames, foot, f, d).unwrap();
            let theirs = frames.frames[f].angles[knee as usize][0];
            assert!(
                (ours - theirs).abs() < 2.0,
                "frame {f}, {}: {ours} against CMU's {theirs}",
                foot.name
            );
            compared += 1;
        }
    }
    // 220 frames of the 1 194 leg-frames today: the run-up's and the kick's bent knees.
    assert!(compared > 150, "{compared}");
}

#[test]
fn the_cmu_kick_analyses_the_same_in_its_own_units() {
    let (_, metres) = cmu(METRES);
    let (_, units) = cmu(1.0);
    let a = analyze(&metres, &Options::default()).unwrap();
    let options = Options {
        metres_per_unit: METRES,
        ..Options::default()
    };
    let b = analyze(&units, &options).unwrap();
    for (ea, eb) in a.events.iter().zip(&b.events) {
        assert_eq!(ea.initial_contacts, eb.initial_contacts);
        assert_eq!(ea.toe_offs, eb.toe_offs);
    }
    let (sa, sb) = (a.spatiotemporal.unwrap(), b.spatiotemporal.unwrap());
    assert!((sa.stride_length - sb.stride_length * METRES).abs() < 1e-9);
    assert!((sa.cadence - sb.cadence).abs() < 1e-9);
    assert_eq!(
        a.quality.skating.skating_pairs,
        b.quality.skating.skating_pairs
    );
    let (va, vb) = (
        a.score.unwrap().dimensionless_speed,
        b.score.unwrap().dimensionless_speed,
    );
    assert!((va - vb).abs() < 1e-9);
}
