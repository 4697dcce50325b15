//! glTF 2.0: a node per joint (local translation and rotation of the initial pose), a skin
//! over them with inverse bind matrices, a simple skinned mesh (an octahedral bone per
//! segment) so that viewers show the figure, and, with frames, an animation with a rotation
//! and a translation channel per joint. Built as `gltf-json` values; written as `.gltf` JSON
//! with a `.bin` buffer beside it, or as one binary `.glb`.
//!
//! Units are the coordinate file's (metres for the bundled figures) and y is up, which is
//! glTF's convention already. A node's global rotation is the joint's local axes (`F_j`), so
//! a joint's initial orientation is kept: the node's rest rotation is `O_parent⁻¹ · O_j`.
//!
//! The bone of the segment from a joint `p` to its dependent `j` is an octahedron: its base
//! and its ring of four vertices (a tenth of the way along, a tenth of its length wide) are
//! weighted 1.0 to `p`, its tip 1.0 to `j`. A segment is rigid in `p`'s axes, so the bone
//! moves with `p`; the tip follows `j` where the link is not rigid (`body`'s dependents,
//! since `body` is a reference frame). Zero-length segments get no bone.

use crate::{ExportError, Motion};
use glam::{DAffine3, DQuat, DVec3};
use gltf_json as json;
use json::validation::{Checked::Valid, USize64};
use skel_model::JointId;
use std::collections::BTreeMap;

/// How far along a bone its ring of vertices sits, and its radius, as fractions of its length.
const RING_AT: f64 = 0.1;
const RING_RADIUS: f64 = 0.1;

/// The most joints a skin can index: `JOINTS_0` is at most 16 bits per component.
pub const MAX_JOINTS: usize = 65_536;

/// The files of a `.gltf` export: the JSON document and the buffer it names.
#[derive(Clone, Debug)]
pub struct GltfFiles {
    pub json: String,
    pub bin: Vec<u8>,
}

/// A glTF document and its one buffer.
struct Built {
    root: json::Root,
    bin: Vec<u8>,
}

/// The `.gltf` JSON (pretty-printed) and its buffer, which the JSON names as `bin_uri`
/// (a relative URI: the `.bin` file's name beside the `.gltf`).
pub fn write_gltf(motion: &Motion, bin_uri: &str) -> Result<GltfFiles, ExportError> {
    let mut built = build(motion)?;
    built.root.buffers[0].uri = Some(uri_escape(bin_uri));
    let json = built.root.to_string_pretty().map_err(json_error)?;
    Ok(GltfFiles {
        json,
        bin: built.bin,
    })
}

/// One binary `.glb` file: the JSON chunk, then the buffer as the binary chunk.
pub fn write_glb(motion: &Motion) -> Result<Vec<u8>, ExportError> {
    let built = build(motion)?;
    let mut json = built.root.to_string().map_err(json_error)?.into_bytes();
    // Chunks are 4-byte aligned: JSON padded with spaces, binary with zeros.
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut bin = built.bin;
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let total = u32::try_from(total).map_err(|_| {
        ExportError::TooBig(format!(
            "a GLB file holds at most 4 GiB, this is {total} bytes"
        ))
    })?;
    let mut out = Vec::with_capacity(total as usize);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&total.to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    Ok(out)
}

fn json_error(e: serde_json::Error) -> ExportError {
    ExportError::BadFrames(format!("cannot write the glTF JSON: {e}"))
}

/// A relative URI for a file name: unreserved characters as they are, the rest
/// percent-encoded.
fn uri_escape(name: &str) -> String {
    let mut out = String::new();
    for b in name.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// The buffer being filled, and the document's views and accessors into it.
struct Buffers {
    bin: Vec<u8>,
    root: json::Root,
}

impl Buffers {
    /// Appends bytes as a buffer view (4-byte aligned).
    fn view(
        &mut self,
        bytes: &[u8],
        target: Option<json::buffer::Target>,
    ) -> json::Index<json::buffer::View> {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64(bytes.len() as u64),
            byte_offset: Some(USize64(offset as u64)),
            byte_stride: None,
            name: None,
            target: target.map(Valid),
            extensions: None,
            extras: Default::default(),
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn accessor(
        &mut self,
        view: json::Index<json::buffer::View>,
        byte_offset: usize,
        count: usize,
        component: json::accessor::ComponentType,
        type_: json::accessor::Type,
        min: Option<serde_json::Value>,
        max: Option<serde_json::Value>,
    ) -> json::Index<json::Accessor> {
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: (byte_offset > 0).then_some(USize64(byte_offset as u64)),
            count: USize64(count as u64),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }
}

/// A value as glTF stores it, a 32-bit float; a value beyond that range (which would be
/// written as infinity, or `null` in the JSON) is refused, naming what it belongs to.
fn f32_of(v: f64, what: &dyn Fn() -> String) -> Result<f32, ExportError> {
    let single = v as f32;
    if single.is_finite() {
        Ok(single)
    } else {
        Err(ExportError::TooBig(format!(
            "{} holds {v:e}, beyond glTF's 32-bit floats (at most about ±3.4e38)",
            what()
        )))
    }
}

fn f32s(
    values: impl IntoIterator<Item = f64>,
    what: &dyn Fn() -> String,
) -> Result<Vec<u8>, ExportError> {
    let mut bytes = Vec::new();
    for v in values {
        bytes.extend(f32_of(v, what)?.to_le_bytes());
    }
    Ok(bytes)
}

fn vec3(v: DVec3, what: &dyn Fn() -> String) -> Result<[f32; 3], ExportError> {
    Ok([f32_of(v.x, what)?, f32_of(v.y, what)?, f32_of(v.z, what)?])
}

fn quat(q: DQuat, what: &dyn Fn() -> String) -> Result<[f32; 4], ExportError> {
    let [x, y, z, w] = q.to_array();
    Ok([
        f32_of(x, what)?,
        f32_of(y, what)?,
        f32_of(z, what)?,
        f32_of(w, what)?,
    ])
}

/// The componentwise minimum and maximum of f32 vectors, as JSON arrays (what the spec
/// requires for POSITION accessors and animation inputs).
fn bounds<const N: usize>(
    items: impl IntoIterator<Item = [f32; N]>,
) -> (serde_json::Value, serde_json::Value) {
    let mut lo = [f32::INFINITY; N];
    let mut hi = [f32::NEG_INFINITY; N];
    for v in items {
        for i in 0..N {
            lo[i] = lo[i].min(v[i]);
            hi[i] = hi[i].max(v[i]);
        }
    }
    (
        serde_json::json!(lo.to_vec()),
        serde_json::json!(hi.to_vec()),
    )
}

/// A joint's node transform relative to its parent's in a frame: the translation and
/// rotation that place its axes (`F_j`) at its position.
fn local_trs(motion: &Motion, frame: usize, joint: JointId) -> (DVec3, DQuat) {
    let (p, q) = (
        motion.position(frame, joint),
        motion.orientation(frame, joint),
    );
    match motion.figure().parent(joint) {
        Some(parent) => {
            let inv = motion.orientation(frame, parent).inverse();
            (
                inv.mul_vec3(p - motion.position(frame, parent)),
                (inv * q).normalize(),
            )
        }
        None => (p, q),
    }
}

/// The joint's transform relative to its parent in the initial pose.
fn rest_trs(motion: &Motion, joint: JointId) -> (DVec3, DQuat) {
    let (p, q) = (motion.rest_position(joint), motion.rest_orientation(joint));
    match motion.figure().parent(joint) {
        Some(parent) => {
            let inv = motion.rest_orientation(parent).inverse();
            (
                inv.mul_vec3(p - motion.rest_position(parent)),
                (inv * q).normalize(),
            )
        }
        None => (p, q),
    }
}

/// The mesh's vertices (initial pose, global coordinates), the joint each is weighted to, and
/// the triangles, outward-facing.
struct Bones {
    positions: Vec<DVec3>,
    joints: Vec<u16>,
    triangles: Vec<[u32; 3]>,
}

fn bones(motion: &Motion) -> Bones {
    let figure = motion.figure();
    let mut b = Bones {
        positions: Vec::new(),
        joints: Vec::new(),
        triangles: Vec::new(),
    };
    for j in 0..figure.len() as JointId {
        let Some(p) = figure.parent(j) else { continue };
        let (from, to) = (motion.rest_position(p), motion.rest_position(j));
        let length = (to - from).length();
        if length <= motion.tolerance() {
            continue;
        }
        let d = (to - from) / length;
        let u = d.any_orthonormal_vector();
        let v = d.cross(u);
        let first = b.positions.len() as u32;
        let centre = from + d * (RING_AT * length);
        b.positions.push(from);
        b.joints.push(p as u16);
        for k in 0..4 {
            let (s, c) = (k as f64 * std::f64::consts::FRAC_PI_2).sin_cos();
            b.positions
                .push(centre + (u * c + v * s) * (RING_RADIUS * length));
            b.joints.push(p as u16);
        }
        b.positions.push(to);
        b.joints.push(j as u16);
        let middle = from + (to - from) * 0.5;
        let (base, tip) = (first, first + 5);
        for k in 0..4u32 {
            let (r0, r1) = (first + 1 + k, first + 1 + (k + 1) % 4);
            for mut t in [[base, r1, r0], [tip, r0, r1]] {
                let [a, b2, c] = t.map(|i| b.positions[i as usize]);
                let normal = (b2 - a).cross(c - a);
                let outward = (a + b2 + c) / 3.0 - middle;
                if normal.dot(outward) < 0.0 {
                    t.swap(1, 2);
                }
                b.triangles.push(t);
            }
        }
    }
    b
}

fn build(motion: &Motion) -> Result<Built, ExportError> {
    use json::accessor::{ComponentType as C, Type as T};
    let figure = motion.figure();
    let n = figure.len();
    if n > MAX_JOINTS {
        return Err(ExportError::TooBig(format!(
            "a glTF skin indexes at most {MAX_JOINTS} joints; the figure has {n}"
        )));
    }
    let mut buffers = Buffers {
        bin: Vec::new(),
        root: json::Root {
            asset: json::Asset {
                generator: Some(format!(
                    "skel {} (skelsim export)",
                    env!("CARGO_PKG_VERSION")
                )),
                ..Default::default()
            },
            ..Default::default()
        },
    };

    // Nodes: one per joint, in pre-order, then the mesh's.
    for j in 0..n as JointId {
        let (t, r) = rest_trs(motion, j);
        let what = || format!("the initial pose of `{}`", figure.name(j));
        let children: Vec<json::Index<json::Node>> =
            figure.children(j).map(json::Index::new).collect();
        buffers.root.push(json::Node {
            name: Some(figure.name(j).to_string()),
            translation: Some(vec3(t, &what)?),
            rotation: Some(json::scene::UnitQuaternion(quat(r, &what)?)),
            children: (!children.is_empty()).then_some(children),
            ..Default::default()
        });
    }
    let mut scene_nodes = vec![json::Index::new(0)];

    // The skin: every joint, with the inverse of its initial global transform.
    let ibm: Vec<f64> = (0..n as JointId)
        .flat_map(|j| {
            let bind = DAffine3::from_rotation_translation(
                motion.rest_orientation(j),
                motion.rest_position(j),
            );
            glam::DMat4::from(bind.inverse()).to_cols_array()
        })
        .collect();
    let view = buffers.view(&f32s(ibm, &|| "the inverse bind matrices".into())?, None);
    let ibm = buffers.accessor(view, 0, n, C::F32, T::Mat4, None, None);
    let skin = buffers.root.push(json::Skin {
        extensions: None,
        extras: Default::default(),
        inverse_bind_matrices: Some(ibm),
        joints: (0..n as u32).map(json::Index::new).collect(),
        name: Some(figure.name(0).to_string()),
        skeleton: Some(json::Index::new(0)),
    });

    // The mesh, if any segment has a length.
    let bones = bones(motion);
    if !bones.positions.is_empty() {
        let count = bones.positions.len();
        let positions = bones
            .positions
            .iter()
            .map(|&p| vec3(p, &|| "the bone mesh".into()))
            .collect::<Result<Vec<[f32; 3]>, _>>()?;
        let (min, max) = bounds(positions.iter().copied());
        let bytes: Vec<u8> = positions
            .iter()
            .flatten()
            .flat_map(|c| c.to_le_bytes())
            .collect();
        let view = buffers.view(&bytes, Some(json::buffer::Target::ArrayBuffer));
        let position = buffers.accessor(view, 0, count, C::F32, T::Vec3, Some(min), Some(max));
        let bytes: Vec<u8> = bones
            .joints
            .iter()
            .flat_map(|&j| [j, 0, 0, 0])
            .flat_map(|c| c.to_le_bytes())
            .collect();
        let view = buffers.view(&bytes, Some(json::buffer::Target::ArrayBuffer));
        let joints = buffers.accessor(view, 0, count, C::U16, T::Vec4, None, None);
        let view = buffers.view(
            &f32s((0..count).flat_map(|_| [1.0, 0.0, 0.0, 0.0]), &String::new)?,
            Some(json::buffer::Target::ArrayBuffer),
        );
        let weights = buffers.accessor(view, 0, count, C::F32, T::Vec4, None, None);
        let indices = bones.triangles.iter().flatten().copied();
        let (bytes, component) = if count <= u16::MAX as usize {
            (
                indices
                    .flat_map(|i| (i as u16).to_le_bytes())
                    .collect::<Vec<u8>>(),
                C::U16,
            )
        } else {
            (indices.flat_map(|i| i.to_le_bytes()).collect(), C::U32)
        };
        let view = buffers.view(&bytes, Some(json::buffer::Target::ElementArrayBuffer));
        let indices = buffers.accessor(
            view,
            0,
            bones.triangles.len() * 3,
            component,
            T::Scalar,
            None,
            None,
        );
        let mut attributes = BTreeMap::new();
        attributes.insert(Valid(json::mesh::Semantic::Positions), position);
        attributes.insert(Valid(json::mesh::Semantic::Joints(0)), joints);
        attributes.insert(Valid(json::mesh::Semantic::Weights(0)), weights);
        let mesh = buffers.root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(format!("{} bones", figure.name(0))),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: None,
                extras: Default::default(),
                indices: Some(indices),
                material: None,
                mode: Valid(json::mesh::Mode::Triangles),
                targets: None,
            }],
            weights: None,
        });
        // A skinned mesh's node is a root of the scene and has no transform of its own.
        let node = buffers.root.push(json::Node {
            name: Some("bones".to_string()),
            mesh: Some(mesh),
            skin: Some(skin),
            ..Default::default()
        });
        scene_nodes.push(node);
    }

    if motion.is_animated() {
        let frames = motion.len();
        let times: Vec<f64> = (0..frames).map(|f| f as f64 / motion.fps()).collect();
        let (min, max) = bounds(times.iter().map(|&t| [t as f32]));
        let view = buffers.view(&f32s(times, &|| "the animation's times".into())?, None);
        let input = buffers.accessor(view, 0, frames, C::F32, T::Scalar, Some(min), Some(max));
        // Every joint's rotations, then every joint's translations, in one view.
        let mut data: Vec<f64> = Vec::with_capacity(n * frames * 7);
        for j in 0..n as JointId {
            let mut previous = DQuat::IDENTITY;
            for f in 0..frames {
                let (_, mut q) = local_trs(motion, f, j);
                // q and −q are the same rotation; keep neighbours in the same hemisphere so
                // that interpolation takes the short way.
                if q.dot(previous) < 0.0 {
                    q = -q;
                }
                previous = q;
                data.extend([q.x, q.y, q.z, q.w]);
            }
        }
        let rotations_end = data.len() * 4;
        for j in 0..n as JointId {
            for f in 0..frames {
                let (t, _) = local_trs(motion, f, j);
                data.extend([t.x, t.y, t.z]);
            }
        }
        let view = buffers.view(
            &f32s(data, &|| {
                "the animation's rotations and translations".into()
            })?,
            None,
        );
        let mut samplers = Vec::with_capacity(2 * n);
        let mut channels = Vec::with_capacity(2 * n);
        for j in 0..n {
            let rotation =
                buffers.accessor(view, j * frames * 16, frames, C::F32, T::Vec4, None, None);
            let translation = buffers.accessor(
                view,
                rotations_end + j * frames * 12,
                frames,
                C::F32,
                T::Vec3,
                None,
                None,
            );
            for (output, path) in [
                (rotation, json::animation::Property::Rotation),
                (translation, json::animation::Property::Translation),
            ] {
                channels.push(json::animation::Channel {
                    sampler: json::Index::new(samplers.len() as u32),
                    target: json::animation::Target {
                        extensions: None,
                        extras: Default::default(),
                        node: json::Index::new(j as u32),
                        path: Valid(path),
                    },
                    extensions: None,
                    extras: Default::default(),
                });
                samplers.push(json::animation::Sampler {
                    extensions: None,
                    extras: Default::default(),
                    input,
                    interpolation: Valid(json::animation::Interpolation::Linear),
                    output,
                });
            }
        }
        buffers.root.push(json::Animation {
            extensions: None,
            extras: Default::default(),
            channels,
            name: Some("frames".to_string()),
            samplers,
        });
    }

    while !buffers.bin.len().is_multiple_of(4) {
        buffers.bin.push(0);
    }
    let length = buffers.bin.len();
    buffers.root.push(json::Buffer {
        byte_length: USize64(length as u64),
        name: None,
        uri: None,
        extensions: None,
        extras: Default::default(),
    });
    let scene = buffers.root.push(json::Scene {
        extensions: None,
        extras: Default::default(),
        name: Some(figure.name(0).to_string()),
        nodes: scene_nodes,
    });
    buffers.root.scene = Some(scene);
    Ok(Built {
        root: buffers.root,
        bin: buffers.bin,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_names_become_relative_uris() {
        assert_eq!(uri_escape("walk.bin"), "walk.bin");
        assert_eq!(uri_escape("my walk#1.bin"), "my%20walk%231.bin");
        assert_eq!(uri_escape("é.bin"), "%C3%A9.bin");
    }

    #[test]
    fn every_bone_faces_outward_and_is_weighted_to_its_ends() {
        let figure = crate::motion::tests::leg();
        let motion = Motion::new(&figure, None).unwrap();
        let b = bones(&motion);
        // body→hip has no length: bones for hip→knee and knee→ankle.
        assert_eq!(b.positions.len(), 12);
        assert_eq!(b.triangles.len(), 16);
        assert_eq!(&b.joints[..6], &[1, 1, 1, 1, 1, 2]);
        assert_eq!(&b.joints[6..], &[2, 2, 2, 2, 2, 3]);
        for (bone, tris) in b.triangles.chunks(8).enumerate() {
            let verts = &b.positions[bone * 6..bone * 6 + 6];
            let middle = (verts[0] + verts[5]) * 0.5;
            for t in tris {
                let [a, b2, c] = t.map(|i| b.positions[i as usize]);
                let outward = (a + b2 + c) / 3.0 - middle;
                assert!((b2 - a).cross(c - a).dot(outward) > 0.0);
            }
        }
    }

    #[test]
    fn a_glb_is_the_json_and_the_buffer_in_aligned_chunks() {
        let figure = crate::motion::tests::leg();
        let motion = Motion::new(&figure, None).unwrap();
        let glb = write_glb(&motion).unwrap();
        assert_eq!(&glb[..4], b"glTF");
        assert_eq!(
            u32::from_le_bytes(glb[8..12].try_into().unwrap()) as usize,
            glb.len()
        );
        let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
        assert_eq!(json_len % 4, 0);
        let root = json::Root::from_slice(&glb[20..20 + json_len]).unwrap();
        let bin_at = 20 + json_len;
        let bin_len = u32::from_le_bytes(glb[bin_at..bin_at + 4].try_into().unwrap()) as usize;
        assert_eq!(&glb[bin_at + 4..bin_at + 8], b"BIN\0");
        assert_eq!(root.buffers[0].byte_length.0 as usize, bin_len);
        assert!(root.buffers[0].uri.is_none());
        assert_eq!(root.nodes.len(), 5);
        assert!(root.animations.is_empty());
    }
}
