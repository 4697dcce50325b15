//! glTF export, read back: the document's structure (a node per joint plus the mesh's, a skin
//! over every joint, a rotation and a translation sampler per joint), the inverse bind
//! matrices against the rest pose, and the animated joint positions, composed down the node
//! tree from the keyframes' translations and rotations, against the frames.

mod common;

use common::*;
use glam::{DMat4, DQuat, DVec3};
use gltf_json as json;
use skel_export::{gltf, Motion};
use skel_frames::Frames;
use skel_model::Figure;

/// A document and its buffer.
struct Doc {
    root: json::Root,
    bin: Vec<u8>,
}

impl Doc {
    /// An accessor's floats.
    fn floats(&self, index: json::Index<json::Accessor>) -> Vec<f32> {
        let a = &self.root.accessors[index.value()];
        assert!(matches!(
            a.component_type,
            json::validation::Checked::Valid(json::accessor::GenericComponentType(
                json::accessor::ComponentType::F32
            ))
        ));
        let view = &self.root.buffer_views[a.buffer_view.unwrap().value()];
        let width = match a.type_.as_ref().unwrap() {
            json::accessor::Type::Scalar => 1,
            json::accessor::Type::Vec3 => 3,
            json::accessor::Type::Vec4 => 4,
            json::accessor::Type::Mat4 => 16,
            other => panic!("{other:?}"),
        };
        let start = view.byte_offset.map_or(0, |o| o.0) as usize
            + a.byte_offset.map_or(0, |o| o.0) as usize;
        let end = start + a.count.0 as usize * width * 4;
        assert!(end <= view.byte_offset.map_or(0, |o| o.0) as usize + view.byte_length.0 as usize);
        self.bin[start..end]
            .chunks(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect()
    }
}

fn gltf_doc(motion: &Motion) -> Doc {
    let files = gltf::write_gltf(motion, "figure.bin").unwrap();
    let root = json::Root::from_slice(files.json.as_bytes()).expect("gltf-json reads it");
    assert_eq!(root.buffers[0].uri.as_deref(), Some("figure.bin"));
    assert_eq!(root.buffers[0].byte_length.0 as usize, files.bin.len());
    Doc {
        root,
        bin: files.bin,
    }
}

fn glb_doc(motion: &Motion) -> Doc {
    let glb = gltf::write_glb(motion).unwrap();
    let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let root = json::Root::from_slice(&glb[20..20 + json_len]).unwrap();
    let bin = glb[28 + json_len..].to_vec();
    Doc { root, bin }
}

/// Every node's parent, from the children lists.
fn parents(root: &json::Root) -> Vec<Option<usize>> {
    let mut parent = vec![None; root.nodes.len()];
    for (i, node) in root.nodes.iter().enumerate() {
        for c in node.children.iter().flatten() {
            assert!(parent[c.value()].is_none(), "a node with two parents");
            parent[c.value()] = Some(i);
        }
    }
    parent
}

/// Global transforms from local (translation, rotation) pairs, parents before children.
fn compose(parent: &[Option<usize>], local: &[(DVec3, DQuat)]) -> Vec<(DVec3, DQuat)> {
    let mut global: Vec<(DVec3, DQuat)> = Vec::with_capacity(local.len());
    for (i, &(t, r)) in local.iter().enumerate() {
        global.push(match parent[i] {
            None => (t, r),
            Some(p) => {
                assert!(p < i, "parents come first");
                let (pt, pr) = global[p];
                (pt + pr * t, pr * r)
            }
        });
    }
    global
}

fn v3(a: &[f32]) -> DVec3 {
    DVec3::new(a[0] as f64, a[1] as f64, a[2] as f64)
}

fn q4(a: &[f32]) -> DQuat {
    DQuat::from_xyzw(a[0] as f64, a[1] as f64, a[2] as f64, a[3] as f64)
}

/// Checks the document against the figure and the frames; returns the worst position error.
fn check(doc: &Doc, figure: &Figure, orientations: &[DQuat], frames: Option<&Frames>) -> f64 {
    let n = figure.len();
    let root = &doc.root;
    assert_eq!(root.nodes.len(), n + 1, "a node per joint and the mesh's");
    assert_eq!(root.skins.len(), 1);
    let skin = &root.skins[0];
    assert_eq!(skin.joints.len(), n);
    for (j, node) in skin.joints.iter().enumerate() {
        assert_eq!(node.value(), j);
        assert_eq!(root.nodes[j].name.as_deref(), Some(figure.name(j as u32)));
    }
    let parent = parents(root);
    for (j, &p) in parent[..n].iter().enumerate() {
        assert_eq!(p, figure.parent(j as u32).map(|p| p as usize));
    }
    assert_eq!(parent[n], None, "the skinned mesh's node is a root");
    let scene = &root.scenes[root.scene.unwrap().value()];
    assert_eq!(
        scene.nodes.iter().map(|i| i.value()).collect::<Vec<_>>(),
        vec![0, n]
    );

    // The rest pose: nodes' TRS compose to the initial positions and orientations, and each
    // inverse bind matrix undoes its joint's global rest transform.
    let rest: Vec<(DVec3, DQuat)> = root.nodes[..n]
        .iter()
        .map(|node| {
            (
                v3(&node.translation.unwrap()),
                q4(&node.rotation.unwrap().0),
            )
        })
        .collect();
    let rest = compose(&parent[..n], &rest);
    let ibm = doc.floats(skin.inverse_bind_matrices.unwrap());
    let mut worst: f64 = 0.0;
    for j in 0..n {
        let (t, r) = rest[j];
        worst = worst.max((t - DVec3::from(figure.positions[j])).length());
        assert!(
            r.dot(orientations[j]).abs() > 1.0 - 1e-6,
            "{}",
            figure.name(j as u32)
        );
        let m: Vec<f64> = ibm[16 * j..16 * j + 16].iter().map(|&v| v as f64).collect();
        let product = DMat4::from_cols_slice(&m) * DMat4::from_rotation_translation(r, t);
        assert!(product.abs_diff_eq(DMat4::IDENTITY, 1e-5), "{product}");
    }

    let Some(frames) = frames else {
        assert!(root.animations.is_empty());
        return worst;
    };
    assert_eq!(root.animations.len(), 1);
    let animation = &root.animations[0];
    assert_eq!(animation.samplers.len(), 2 * n);
    assert_eq!(animation.channels.len(), 2 * n);
    let count = frames.frames.len();
    let times = doc.floats(animation.samplers[0].input);
    assert_eq!(times.len(), count);
    for (f, &t) in times.iter().enumerate() {
        assert!((t as f64 - f as f64 / frames.fps).abs() < 1e-6);
    }
    // Each node's keyframes, by path.
    let mut rotations: Vec<Option<Vec<f32>>> = vec![None; n];
    let mut translations: Vec<Option<Vec<f32>>> = vec![None; n];
    for channel in &animation.channels {
        let sampler = &animation.samplers[channel.sampler.value()];
        assert_eq!(
            sampler.interpolation,
            json::validation::Checked::Valid(json::animation::Interpolation::Linear)
        );
        let values = doc.floats(sampler.output);
        let node = channel.target.node.value();
        match channel.target.path.as_ref().unwrap() {
            json::animation::Property::Rotation => rotations[node] = Some(values),
            json::animation::Property::Translation => translations[node] = Some(values),
            other => panic!("{other:?}"),
        }
    }
    let picks = [0, count / 3, count / 2, count - 1];
    for &f in &picks {
        let local: Vec<(DVec3, DQuat)> = (0..n)
            .map(|j| {
                let t = translations[j].as_ref().expect("a translation channel");
                let r = rotations[j].as_ref().expect("a rotation channel");
                (v3(&t[3 * f..]), q4(&r[4 * f..]))
            })
            .collect();
        let global = compose(&parent[..n], &local);
        for (j, &(p, r)) in global.iter().enumerate() {
            worst = worst.max((p - DVec3::from(frames.frames[f].positions[j])).length());
            let q = DQuat::from_array(frames.frames[f].orientations[j]);
            assert!(
                r.normalize().dot(q).abs() > 1.0 - 1e-6,
                "frame {f} {}",
                figure.name(j as u32)
            );
        }
    }
    worst
}

#[test]
fn every_bundled_figure_in_its_initial_pose() {
    for name in ["human", "dragon", "hand"] {
        let figure = bundled(name);
        let o = vec![DQuat::IDENTITY; figure.len()];
        let motion = Motion::new(&figure, None).unwrap();
        for doc in [gltf_doc(&motion), glb_doc(&motion)] {
            let worst = check(&doc, &figure, &o, None);
            assert!(worst < 1e-6, "{name}: {worst:e}");
        }
    }
}

#[test]
fn the_human_walking_and_a_scripted_run() {
    let figure = bundled("human");
    let o = vec![DQuat::IDENTITY; figure.len()];
    for script in [WALK, SCRIPTED] {
        let frames = run(&figure, script);
        let motion = Motion::new(&figure, Some(&frames)).unwrap();
        for doc in [gltf_doc(&motion), glb_doc(&motion)] {
            let worst = check(&doc, &figure, &o, Some(&frames));
            assert!(worst < 1e-6, "worst position error {worst:e}");
        }
    }
}

#[test]
fn the_dragon_on_its_tripod_gait() {
    let figure = bundled("dragon");
    let frames = run(&figure, "tripod steps 2 fps 30\n");
    let motion = Motion::new(&figure, Some(&frames)).unwrap();
    let o = vec![DQuat::IDENTITY; figure.len()];
    let worst = check(&glb_doc(&motion), &figure, &o, Some(&frames));
    assert!(worst < 1e-6, "worst position error {worst:e}");
}

/// A figure with initial orientations keeps them: each node's global rotation is the joint's
/// local axes, in the rest pose and in every frame.
#[test]
fn initial_orientations_are_kept() {
    let figure = bundled("human");
    let o = orientations(figure.len(), 3);
    let frames = oriented_frames(&figure, &o, 9);
    let rest = Motion::with_orientations(&figure, o.clone(), None).unwrap();
    assert!(check(&gltf_doc(&rest), &figure, &o, None) < 1e-6);
    let motion = Motion::with_orientations(&figure, o.clone(), Some(&frames)).unwrap();
    let worst = check(&gltf_doc(&motion), &figure, &o, Some(&frames));
    assert!(worst < 1e-6, "worst position error {worst:e}");
}

/// The mesh: a bone per segment of non-zero length, every vertex weighted 1.0 to one joint,
/// and the bounds the spec requires on the positions.
#[test]
fn the_mesh_is_a_bone_per_segment() {
    let figure = bundled("human");
    let motion = Motion::new(&figure, None).unwrap();
    let doc = gltf_doc(&motion);
    let primitive = &doc.root.meshes[0].primitives[0];
    let attribute =
        |s: json::mesh::Semantic| primitive.attributes[&json::validation::Checked::Valid(s)];
    let positions = doc.floats(attribute(json::mesh::Semantic::Positions));
    let weights = doc.floats(attribute(json::mesh::Semantic::Weights(0)));
    let segments = (1..figure.len() as u32)
        .filter(|&j| figure.segment_length(j).unwrap() > 1e-9)
        .count();
    assert_eq!(positions.len(), segments * 6 * 3);
    assert!(weights.chunks(4).all(|w| w == [1.0, 0.0, 0.0, 0.0]));
    let accessor = &doc.root.accessors[attribute(json::mesh::Semantic::Positions).value()];
    let (min, max) = (
        accessor.min.as_ref().unwrap(),
        accessor.max.as_ref().unwrap(),
    );
    for axis in 0..3 {
        let values = positions.iter().skip(axis).step_by(3);
        let lo = values.clone().fold(f32::INFINITY, |a, &b| a.min(b));
        let hi = values.fold(f32::NEG_INFINITY, |a, &b| a.max(b));
        assert_eq!(min[axis].as_f64().unwrap() as f32, lo);
        assert_eq!(max[axis].as_f64().unwrap() as f32, hi);
    }
}
