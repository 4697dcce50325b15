//! Importing the real files in `tests/data/mocap/` (CMU subject 11, `11.asf` and
//! `11_01.amc` with CRLF line endings, and `sinusoidal.bvh`), and checking the result
//! against an **independent** reading of the same files written here: its own small ASF,
//! AMC and BVH parsers and its own matrix forward kinematics (glam `DMat3`, not the
//! processor's quaternions), sharing no code with the importer.
//!
//! The conventions it encodes are the formats' own (CMU's viewer and AMCParser): an ASF
//! bone's `axis a b c XYZ` is `C = Rz(c)·Ry(b)·Rx(a)`; its AMC angles for `dof rx ry rz`
//! are `M = Rz·Ry·Rx`; its local transform is `C·M·C⁻¹`, composed from the root down; its
//! end is its start plus the global rotation times `direction × length`. A BVH joint's
//! rotation is the product of its rotation channels in the written order, and a child's
//! position is its parent's plus the parent's global rotation times the child's `OFFSET`.

use glam::{DMat3, DVec3};
use skel_diagnostics::FileId;
use skel_import::{import_asf, import_bvh, ImportOptions, Imported, Input};
use std::collections::HashMap;

use skel_testkit::mocap_text as data;

fn rot(axis: char, degrees: f64) -> DMat3 {
    let r = degrees.to_radians();
    match axis.to_ascii_lowercase() {
        'x' => DMat3::from_rotation_x(r),
        'y' => DMat3::from_rotation_y(r),
        'z' => DMat3::from_rotation_z(r),
        _ => panic!("axis {axis}"),
    }
}

/// Rotations applied one after another about fixed axes: the first is rightmost.
fn fixed(axes: &[char], degrees: &[f64]) -> DMat3 {
    axes.iter()
        .zip(degrees)
        .fold(DMat3::IDENTITY, |m, (&a, &d)| rot(a, d) * m)
}

fn assert_clean(imported: &Imported) {
    let mut checked = skel_model::check_skeleton(&imported.skel_text, FileId(0));
    skel_model::apply_coords_text(&mut checked, &imported.coords_text, FileId(1));
    assert!(
        checked.diagnostics.is_empty(),
        "the written files do not check clean: {:#?}\n{}\n{}",
        checked.diagnostics,
        imported.skel_text,
        imported.coords_text
    );
}

/// The figure's size: the diagonal of its initial positions' bounding box.
fn size(imported: &Imported) -> f64 {
    let ps: Vec<DVec3> = imported
        .figure
        .positions
        .iter()
        .map(|&p| DVec3::from(p))
        .collect();
    let lo = ps
        .iter()
        .fold(DVec3::splat(f64::INFINITY), |a, &p| a.min(p));
    let hi = ps
        .iter()
        .fold(DVec3::splat(f64::NEG_INFINITY), |a, &p| a.max(p));
    (hi - lo).length()
}

// ---- an independent ASF/AMC reader ----

struct Bone {
    dir: DVec3,
    length: f64,
    axis: [f64; 3],
    order: Vec<char>,
    dofs: Vec<char>,
}

struct Skeleton {
    bones: HashMap<String, Bone>,
    children: HashMap<String, Vec<String>>,
    root_order: Vec<String>,
}

fn read_asf(text: &str) -> Skeleton {
    let mut bones = HashMap::new();
    let mut children: HashMap<String, Vec<String>> = HashMap::new();
    let mut root_order = Vec::new();
    let mut section = String::new();
    let mut current: Option<(String, Bone)> = None;
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        if w.is_empty() || w[0].starts_with('#') {
            continue;
        }
        if w[0].starts_with(':') {
            section = w[0].to_string();
            continue;
        }
        let num = |i: usize| -> f64 { w[i].parse().unwrap() };
        match (section.as_str(), w[0]) {
            (":root", "order") => root_order = w[1..].iter().map(|s| s.to_string()).collect(),
            (":bonedata", "begin") => {
                current = Some((
                    String::new(),
                    Bone {
                        dir: DVec3::ZERO,
                        length: 0.0,
                        axis: [0.0; 3],
                        order: vec!['X', 'Y', 'Z'],
                        dofs: Vec::new(),
                    },
                ))
            }
            (":bonedata", "end") => {
                let (name, bone) = current.take().unwrap();
                bones.insert(name, bone);
            }
            (":bonedata", "name") => current.as_mut().unwrap().0 = w[1].to_string(),
            (":bonedata", "direction") => {
                current.as_mut().unwrap().1.dir = DVec3::new(num(1), num(2), num(3))
            }
            (":bonedata", "length") => current.as_mut().unwrap().1.length = num(1),
            (":bonedata", "axis") => {
                let b = &mut current.as_mut().unwrap().1;
                b.axis = [num(1), num(2), num(3)];
                b.order = w[4].chars().collect();
            }
            (":bonedata", "dof") => {
                current.as_mut().unwrap().1.dofs =
                    w[1..].iter().map(|d| d.chars().nth(1).unwrap()).collect()
            }
            (":hierarchy", "begin" | "end") => {}
            (":hierarchy", parent) => children
                .entry(parent.to_string())
                .or_default()
                .extend(w[1..].iter().map(|s| s.to_string())),
            _ => {}
        }
    }
    Skeleton {
        bones,
        children,
        root_order,
    }
}

/// Each AMC frame: bone name → values.
fn read_amc(text: &str) -> Vec<HashMap<String, Vec<f64>>> {
    let mut frames: Vec<HashMap<String, Vec<f64>>> = Vec::new();
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        if w.is_empty() || w[0].starts_with('#') || w[0].starts_with(':') {
            continue;
        }
        if w.len() == 1 && w[0].parse::<u32>().is_ok() {
            frames.push(HashMap::new());
            continue;
        }
        let values = w[1..].iter().map(|v| v.parse().unwrap()).collect();
        frames.last_mut().unwrap().insert(w[0].to_string(), values);
    }
    frames
}

/// Joint positions of one AMC frame by skel joint name: each bone's start, `B_end` for a
/// bone's end when it has no children, `body` for the root.
fn asf_positions(skel: &Skeleton, frame: &HashMap<String, Vec<f64>>) -> HashMap<String, DVec3> {
    let root = &frame["root"];
    let mut t = DVec3::ZERO;
    let mut r_axes = Vec::new();
    let mut r_deg = Vec::new();
    for (channel, &v) in skel.root_order.iter().zip(root) {
        match channel.to_ascii_lowercase().as_str() {
            "tx" => t.x = v,
            "ty" => t.y = v,
            "tz" => t.z = v,
            r => {
                r_axes.push(r.chars().nth(1).unwrap());
                r_deg.push(v);
            }
        }
    }
    let mut out = HashMap::new();
    out.insert("body".to_string(), t);
    let mut stack: Vec<(String, DMat3, DVec3)> = skel.children["root"]
        .iter()
        .map(|c| (c.clone(), fixed(&r_axes, &r_deg), t))
        .collect();
    while let Some((name, parent, start)) = stack.pop() {
        let bone = &skel.bones[&name];
        let c = fixed(&bone.order, &bone.axis);
        let m = match frame.get(&name) {
            Some(values) => fixed(&bone.dofs, values),
            None => DMat3::IDENTITY,
        };
        let global = parent * c * m * c.inverse();
        let end = start + global * (bone.dir.normalize() * bone.length);
        out.insert(name.clone(), start);
        match skel.children.get(&name) {
            Some(kids) => stack.extend(kids.iter().map(|k| (k.clone(), global, end))),
            None => {
                out.insert(format!("{name}_end"), end);
            }
        }
    }
    out
}

#[test]
fn cmu_subject_11_imports_clean_and_matches_an_independent_computation() {
    let asf_text = data("11.asf");
    let amc_text = data("11_01.amc");
    assert!(
        asf_text.contains("\r\n") && amc_text.contains("\r\n"),
        "CRLF, as CMU ships them"
    );
    let imported = import_asf(
        Input::new(&asf_text, FileId(0)),
        Some(Input::new(&amc_text, FileId(1))),
        "11",
        &ImportOptions::default(),
    );
    // The motion goes outside CMU's own limits in places: warnings, nothing else.
    assert!(
        imported
            .diagnostics
            .iter()
            .all(|d| d.code == skel_diagnostics::Code::MotionOutsideLimits),
        "{:#?}",
        imported.diagnostics
    );
    assert_clean(&imported);

    let skel = read_asf(&asf_text);
    let fig = &imported.figure;
    // 30 bones (ids 1 to 30), body, and a leaf for each of the 7 bones without children.
    assert_eq!(skel.bones.len(), 30);
    assert_eq!(fig.len(), 1 + 30 + 7);

    // Bone lengths: from a bone's joint to its end (a child's joint, or `B_end`).
    for (name, bone) in &skel.bones {
        let j = fig.joint(name).unwrap_or_else(|| panic!("joint {name}"));
        let end = fig.children(j).next().expect("every bone has an end joint");
        let length = DVec3::from(fig.positions[end as usize])
            .distance(DVec3::from(fig.positions[j as usize]));
        assert!(
            (length - bone.length).abs() < 1e-8,
            "{name}: {length} against {}",
            bone.length
        );
    }

    let frames = imported.frames.as_ref().expect("frames");
    let amc = read_amc(&amc_text);
    assert_eq!(frames.frames.len(), 597);
    assert_eq!(amc.len(), 597);
    assert_eq!(frames.fps, 120.0);
    let tolerance = 1e-6 * size(&imported);
    let names: Vec<&str> = frames.joints.iter().map(|j| j.name.as_str()).collect();
    for f in [0, 1, 2, 100, 298, 450, 595, 596] {
        let expected = asf_positions(&skel, &amc[f]);
        assert_eq!(expected.len(), names.len());
        for (j, name) in names.iter().enumerate() {
            let got = DVec3::from(frames.frames[f].positions[j]);
            let want = expected[*name];
            assert!(
                got.distance(want) < tolerance,
                "frame {f}, {name}: {got} against {want}"
            );
        }
    }
}

// ---- an independent BVH reader ----

struct BvhJoint {
    name: String,
    parent: Option<usize>,
    offset: DVec3,
    channels: Vec<String>,
}

fn read_bvh(text: &str) -> (Vec<BvhJoint>, Vec<Vec<f64>>) {
    let mut joints: Vec<BvhJoint> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    let mut lines = text.lines();
    for line in lines.by_ref() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first().copied() {
            Some("ROOT" | "JOINT") => joints.push(BvhJoint {
                name: w[1].to_string(),
                parent: stack.last().copied(),
                offset: DVec3::ZERO,
                channels: Vec::new(),
            }),
            Some("End") => joints.push(BvhJoint {
                name: format!("{}_end", joints[*stack.last().unwrap()].name),
                parent: stack.last().copied(),
                offset: DVec3::ZERO,
                channels: Vec::new(),
            }),
            Some("{") => stack.push(joints.len() - 1),
            Some("}") => {
                stack.pop();
            }
            Some("OFFSET") => {
                let v: Vec<f64> = w[1..4].iter().map(|s| s.parse().unwrap()).collect();
                joints.last_mut().unwrap().offset = DVec3::new(v[0], v[1], v[2]);
            }
            Some("CHANNELS") => {
                joints.last_mut().unwrap().channels = w[2..].iter().map(|s| s.to_string()).collect()
            }
            Some("MOTION") => break,
            _ => {}
        }
    }
    let frames = lines
        .filter(|l| !l.trim().is_empty() && !l.starts_with("Frame"))
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    (joints, frames)
}

fn bvh_positions(joints: &[BvhJoint], values: &[f64]) -> Vec<DVec3> {
    let mut global = vec![DMat3::IDENTITY; joints.len()];
    let mut pos = vec![DVec3::ZERO; joints.len()];
    let mut k = 0;
    for (i, j) in joints.iter().enumerate() {
        let mut local = DMat3::IDENTITY;
        let mut t = DVec3::ZERO;
        for c in &j.channels {
            let v = values[k];
            k += 1;
            match c.as_str() {
                "Xposition" => t.x = v,
                "Yposition" => t.y = v,
                "Zposition" => t.z = v,
                // Intrinsic, in the written order: each rotation is right-multiplied.
                r => local *= rot(r.chars().next().unwrap(), v),
            }
        }
        match j.parent {
            None => {
                pos[i] = j.offset + t;
                global[i] = local;
            }
            Some(p) => {
                pos[i] = pos[p] + global[p] * j.offset;
                global[i] = global[p] * local;
            }
        }
    }
    pos
}

#[test]
fn sinusoidal_bvh_imports_clean_and_matches_an_independent_computation() {
    let text = data("sinusoidal.bvh");
    let imported = import_bvh(
        Input::new(&text, FileId(0)),
        "sinusoidal",
        &ImportOptions::default(),
    );
    assert!(
        imported.diagnostics.is_empty(),
        "{:#?}",
        imported.diagnostics
    );
    assert_clean(&imported);
    let (joints, values) = read_bvh(&text);
    let fig = &imported.figure;
    assert_eq!(fig.len(), joints.len());
    for (i, j) in joints.iter().enumerate().skip(1) {
        let id = fig.joint(&j.name).unwrap();
        assert_eq!(
            fig.segment_length(id),
            Some(j.offset.length()),
            "{}",
            j.name
        );
        assert_eq!(id as usize, i);
    }
    let frames = imported.frames.as_ref().expect("frames");
    assert_eq!(frames.frames.len(), 120);
    assert_eq!(values.len(), 120);
    assert!((frames.fps - 60.0).abs() < 1e-9);
    let tolerance = 1e-6 * size(&imported).max(1.0);
    for f in [0, 1, 30, 45, 60, 89, 118, 119] {
        let want = bvh_positions(&joints, &values[f]);
        for (j, w) in want.iter().enumerate() {
            let got = DVec3::from(frames.frames[f].positions[j]);
            assert!(
                got.distance(*w) < tolerance,
                "frame {f}, {}: {got} against {w}",
                joints[j].name
            );
        }
    }
}

/// sinusoidal.bvh turns one axis at a time and never the root; this figure turns every
/// joint about three axes in different written orders, the root included, so the order of
/// composition is what the comparison tests.
#[test]
fn bvh_rotation_orders_compose_as_written() {
    let mut text = String::from(
        "HIERARCHY\nROOT hips\n{\n\tOFFSET 0.5 1 -0.25\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n\tJOINT spine\n\t{\n\t\tOFFSET 0 0.3 0.05\n\t\tCHANNELS 3 Yrotation Xrotation Zrotation\n\t\tJOINT neck\n\t\t{\n\t\t\tOFFSET 0.02 0.4 0\n\t\t\tCHANNELS 3 Xrotation Zrotation Yrotation\n\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 0.2 0.1\n\t\t\t}\n\t\t}\n\t}\n\tJOINT thigh\n\t{\n\t\tOFFSET 0.1 -0.1 0\n\t\tCHANNELS 2 Zrotation Xrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -0.45 0.02\n\t\t}\n\t}\n}\nMOTION\nFrames: 20\nFrame Time: 0.05\n",
    );
    for f in 0..20 {
        let t = f as f64;
        let values = [
            0.1 * t,
            1.0,
            -0.05 * t,
            17.0 + 3.0 * t,
            -40.0 + 5.0 * t,
            120.0 - 7.0 * t,
            33.0 - 2.0 * t,
            -71.0 + 4.5 * t,
            15.0 + t,
            -25.0 + 6.0 * t,
            80.0 - 9.0 * t,
            44.0,
            -60.0 + 8.0 * t,
            35.0 - 3.0 * t,
        ];
        let line: Vec<String> = values.iter().map(|v| format!("{v}")).collect();
        text.push_str(&line.join(" "));
        text.push('\n');
    }
    let imported = import_bvh(
        Input::new(&text, FileId(0)),
        "orders",
        &ImportOptions::default(),
    );
    assert!(
        imported.diagnostics.is_empty(),
        "{:#?}",
        imported.diagnostics
    );
    assert_clean(&imported);
    // Declared in the written order (the formatter aligns the columns).
    let declarations = imported
        .skel_text
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        declarations.contains("spine: y -180 180 x -180 180 z -180 180;"),
        "{}",
        imported.skel_text
    );
    let (joints, values) = read_bvh(&text);
    let frames = imported.frames.as_ref().expect("frames");
    let tolerance = 1e-6 * size(&imported);
    for (f, frame_values) in values.iter().enumerate() {
        let want = bvh_positions(&joints, frame_values);
        for (j, w) in want.iter().enumerate() {
            let got = DVec3::from(frames.frames[f].positions[j]);
            assert!(
                got.distance(*w) < tolerance,
                "frame {f}, {}: {got} against {w}",
                joints[j].name
            );
        }
    }
}

/// The parse-only stage reads the angles the whole import poses: every frame's angles, per
/// joint in declaration order, are the frames' angles, for the CMU clip and the BVH.
#[test]
fn the_parse_only_stage_reads_the_angles_the_import_poses() {
    let options = ImportOptions::default();
    let asf = data("11.asf");
    let amc = data("11_01.amc");
    let bvh = data("sinusoidal.bvh");
    let cases = [
        (
            skel_import::parse_asf_amc(
                Input::new(&asf, FileId(0)),
                Input::new(&amc, FileId(1)),
                &options,
            ),
            import_asf(
                Input::new(&asf, FileId(0)),
                Some(Input::new(&amc, FileId(1))),
                "11",
                &options,
            ),
        ),
        (
            skel_import::parse_bvh(Input::new(&bvh, FileId(0)), &options),
            import_bvh(Input::new(&bvh, FileId(0)), "sinusoidal", &options),
        ),
    ];
    for (parsed, imported) in cases {
        assert_eq!(parsed.diagnostics, imported.diagnostics);
        let frames = imported.frames.expect("motion");
        assert_eq!(parsed.joints, imported.figure.len());
        assert_eq!(parsed.motion.frames(), frames.frames.len());
        assert!(frames.frames.len() > 100);
        for (f, frame) in frames.frames.iter().enumerate() {
            for (j, angles) in frame.angles.iter().enumerate() {
                let read = &parsed.motion.angles[f * parsed.joints + j];
                assert_eq!(angles[..], read[..angles.len()], "frame {f}, joint {j}");
            }
        }
    }
}
