//! The frames format: a figure's poses over time, as the movement processor makes them and
//! every other program reads them. The versioned JSON form (`skel-frames` version 1,
//! documented in `docs/movement.md`) and CSV, both written frame by frame as a run makes
//! them; the JSON form can be read back. [`rotation`] says what a joint's angles mean: how
//! they compose into its rotation, and how a rotation decomposes into them.
//!
//! Invariants:
//! - Data only: knows the checked [`skel_model::Figure`] (for the joints' names, parents and
//!   axes), never the movement processor. The renderer and the exporters depend on this
//!   crate, not on `skel-sim`.
//! - No I/O of its own: writers take any [`std::io::Write`], the reader takes text.

pub mod rotation;

use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};
use skel_model::Figure;
use std::io::Write;

/// A pose: every joint's position, axes and angles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Pose {
    pub positions: Vec<DVec3>,
    /// Local to global rotation of each joint's axes.
    pub frames: Vec<DQuat>,
    /// Angles about the declared axes, in declaration order, in degrees.
    pub angles: Vec<[f64; 3]>,
}

/// Receives the frames of a run, in order.
pub trait FrameSink {
    fn frame(&mut self, pose: &Pose) -> std::io::Result<()>;
}

/// Keeps every frame in memory.
impl FrameSink for Vec<Pose> {
    fn frame(&mut self, pose: &Pose) -> std::io::Result<()> {
        self.push(pose.clone());
        Ok(())
    }
}

/// The value of the `format` field.
pub const FORMAT: &str = "skel-frames";
/// The version this crate writes and reads.
pub const VERSION: u32 = 1;
/// The playback rate frames are made at unless the user says otherwise (`skelsim run --fps`,
/// `walk`, the editor's preview).
pub const DEFAULT_FPS: f64 = 30.0;

/// A joint as the frames file describes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointInfo {
    pub name: String,
    /// The index of the parent joint; `null` for the top node.
    pub parent: Option<u32>,
    /// The declared axes, in declaration order: the order of this joint's angles.
    pub axes: Vec<String>,
}

/// One frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameData {
    /// Every joint's position, in the coordinate file's units.
    pub positions: Vec<[f64; 3]>,
    /// Every joint's local axes as a unit quaternion `[x, y, z, w]` taking local to global
    /// coordinates (in the initial pose, the joint's initial orientation from its
    /// coordinate line's `axis` clause: the identity without one).
    pub orientations: Vec<[f64; 4]>,
    /// Every joint's angles about its declared axes, in degrees (empty for a rigid joint).
    pub angles: Vec<Vec<f64>>,
}

/// A whole frames file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frames {
    pub format: String,
    pub version: u32,
    /// Playback rate, frames per second.
    pub fps: f64,
    pub joints: Vec<JointInfo>,
    pub frames: Vec<FrameData>,
}

/// The joints of a figure, as frames files list them.
pub fn joint_infos(figure: &Figure) -> Vec<JointInfo> {
    (0..figure.len() as u32)
        .map(|j| JointInfo {
            name: figure.name(j).to_string(),
            parent: figure.parent(j),
            axes: figure.axes[j as usize]
                .iter()
                .map(|d| d.axis.to_string())
                .collect(),
        })
        .collect()
}

impl Frames {
    /// Frames of a figure with no frames yet: [`Frames::push_pose`] appends them.
    pub fn new(figure: &Figure, fps: f64) -> Frames {
        Frames {
            format: FORMAT.to_string(),
            version: VERSION,
            fps,
            joints: joint_infos(figure),
            frames: Vec::new(),
        }
    }

    /// Appends a frame: a pose the movement processor made for this figure (each joint's
    /// angles cut to its declared axes). The one way frames are made from poses: a caller
    /// that makes poses one after another reuses one [`Pose`] and pushes each, with no
    /// list of poses collected first.
    pub fn push_pose(&mut self, pose: &Pose) {
        let joints = &self.joints;
        self.frames.push(FrameData {
            positions: pose.positions.iter().map(|p| p.to_array()).collect(),
            orientations: pose.frames.iter().map(|q| q.to_array()).collect(),
            angles: pose
                .angles
                .iter()
                .zip(joints)
                .map(|(a, j)| a[..j.axes.len()].to_vec())
                .collect(),
        });
    }

    /// Frames of a figure from poses the movement processor made.
    pub fn from_poses(figure: &Figure, poses: &[Pose], fps: f64) -> Frames {
        let mut frames = Frames::new(figure, fps);
        frames.frames.reserve(poses.len());
        for pose in poses {
            frames.push_pose(pose);
        }
        frames
    }
}

/// Reads a frames file and checks that it is consistent (every frame has every joint).
pub fn read_frames(text: &str) -> Result<Frames, String> {
    let frames: Frames = serde_json::from_str(text).map_err(|e| e.to_string())?;
    if frames.format != FORMAT {
        return Err(format!(
            "not a {FORMAT} file (format is `{}`)",
            frames.format
        ));
    }
    if frames.version != VERSION {
        return Err(format!(
            "{FORMAT} version {} is not supported (this is version {VERSION})",
            frames.version
        ));
    }
    let n = frames.joints.len();
    for (j, joint) in frames.joints.iter().enumerate() {
        if joint.parent.is_some_and(|p| p as usize >= j) {
            return Err(format!(
                "joint {j} (`{}`) has a parent after it",
                joint.name
            ));
        }
    }
    check_fps(frames.fps).map_err(|e| format!("`fps`: {e}"))?;
    for (i, f) in frames.frames.iter().enumerate() {
        if f.positions.len() != n || f.orientations.len() != n || f.angles.len() != n {
            return Err(format!("frame {i} does not have all {n} joints"));
        }
        for (j, a) in f.angles.iter().enumerate() {
            if a.len() != frames.joints[j].axes.len() {
                return Err(format!(
                    "frame {i}: joint `{}` has {} angles for {} axes",
                    frames.joints[j].name,
                    a.len(),
                    frames.joints[j].axes.len()
                ));
            }
        }
        check_values(&frames.joints, i, f)?;
    }
    Ok(frames)
}

/// The highest frame rate the tools accept, frames per second (the command line's `--fps`
/// and a frames file's `fps` alike).
pub const MAX_FPS: f64 = 1000.0;

/// The largest magnitude of a position coordinate in a frames file: the largest 32-bit
/// float, so that every frames file can be drawn and exported (glTF stores 32-bit floats).
pub const MAX_COORDINATE: f64 = f32::MAX as f64;

/// Checks a frame rate: a finite number above 0 and at most [`MAX_FPS`].
pub fn check_fps(fps: f64) -> Result<(), String> {
    if fps.is_finite() && fps > 0.0 && fps <= MAX_FPS {
        Ok(())
    } else {
        Err(format!(
            "{} is not a frame rate: frames per second are above 0 and at most {MAX_FPS}",
            shown(fps)
        ))
    }
}

/// Checks that every number of a frame is finite, and every position within
/// [`MAX_COORDINATE`]; the error names the frame, the joint and the value.
fn check_values(joints: &[JointInfo], frame: usize, data: &FrameData) -> Result<(), String> {
    let at =
        |j: usize, what: &str| format!("frame {frame}, joint {j} (`{}`): {what}", joints[j].name);
    for (j, p) in data.positions.iter().enumerate() {
        for (v, axis) in p.iter().zip(["x", "y", "z"]) {
            if !v.is_finite() || v.abs() > MAX_COORDINATE {
                return Err(at(
                    j,
                    &format!(
                        "position {axis} is {}, beyond the largest 32-bit float, \
                         about ±3.4e38 (positions are finite and fit in 32-bit floats)",
                        shown(*v)
                    ),
                ));
            }
        }
    }
    for (j, q) in data.orientations.iter().enumerate() {
        if let Some(v) = q.iter().find(|v| !v.is_finite() || v.abs() > 1.0 + 1e-6) {
            return Err(at(
                j,
                &format!(
                    "orientation component {} is not part of a unit quaternion",
                    shown(*v)
                ),
            ));
        }
    }
    for (j, a) in data.angles.iter().enumerate() {
        if let Some(v) = a.iter().find(|v| !v.is_finite()) {
            return Err(at(
                j,
                &format!("angle {} is not a finite number of degrees", shown(*v)),
            ));
        }
    }
    Ok(())
}

/// A number as the frames file writes it (`1e308`, not 309 digits).
fn shown(v: f64) -> String {
    serde_json::to_string(&v)
        .ok()
        .filter(|s| s != "null")
        .map_or_else(|| v.to_string(), |s| s.replace("e+", "e"))
}

fn number(out: &mut impl Write, v: f64) -> std::io::Result<()> {
    // serde_json writes the shortest text that reads back the same number.
    serde_json::to_writer(&mut *out, &v).map_err(std::io::Error::other)
}

/// Writes the JSON form frame by frame; [`JsonFrames::finish`] closes it.
pub struct JsonFrames<W: Write> {
    out: W,
    axes: Vec<usize>,
    frames: u64,
}

impl<W: Write> JsonFrames<W> {
    pub fn new(mut out: W, figure: &Figure, fps: f64) -> std::io::Result<Self> {
        write!(
            out,
            "{{\"format\":\"{FORMAT}\",\"version\":{VERSION},\"fps\":"
        )?;
        number(&mut out, fps)?;
        out.write_all(b",\"joints\":")?;
        serde_json::to_writer(&mut out, &joint_infos(figure)).map_err(std::io::Error::other)?;
        out.write_all(b",\"frames\":[")?;
        Ok(JsonFrames {
            out,
            axes: figure.axes.iter().map(|a| a.len()).collect(),
            frames: 0,
        })
    }

    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.write_all(b"\n]}\n")?;
        self.out.flush()?;
        Ok(self.out)
    }
}

impl<W: Write> FrameSink for JsonFrames<W> {
    fn frame(&mut self, pose: &Pose) -> std::io::Result<()> {
        let out = &mut self.out;
        out.write_all(if self.frames == 0 { b"\n{" } else { b",\n{" })?;
        self.frames += 1;
        out.write_all(b"\"positions\":[")?;
        for (i, p) in pose.positions.iter().enumerate() {
            out.write_all(if i == 0 { b"[" } else { b",[" })?;
            number(out, p.x)?;
            out.write_all(b",")?;
            number(out, p.y)?;
            out.write_all(b",")?;
            number(out, p.z)?;
            out.write_all(b"]")?;
        }
        out.write_all(b"],\"orientations\":[")?;
        for (i, q) in pose.frames.iter().enumerate() {
            out.write_all(if i == 0 { b"[" } else { b",[" })?;
            for (k, c) in [q.x, q.y, q.z, q.w].into_iter().enumerate() {
                if k > 0 {
                    out.write_all(b",")?;
                }
                number(out, c)?;
            }
            out.write_all(b"]")?;
        }
        out.write_all(b"],\"angles\":[")?;
        for (i, a) in pose.angles.iter().enumerate() {
            out.write_all(if i == 0 { b"[" } else { b",[" })?;
            for (k, &v) in a[..self.axes[i]].iter().enumerate() {
                if k > 0 {
                    out.write_all(b",")?;
                }
                number(out, v)?;
            }
            out.write_all(b"]")?;
        }
        out.write_all(b"]}")
    }
}

/// Writes CSV: a header, then a row per joint per frame:
/// `frame,joint,x,y,z,qx,qy,qz,qw,angle1,angle2,angle3` (angles about the declared axes, in
/// declaration order; empty where the joint declares fewer).
pub struct CsvFrames<W: Write> {
    out: W,
    names: Vec<String>,
    axes: Vec<usize>,
    frame: u64,
}

impl<W: Write> CsvFrames<W> {
    pub fn new(mut out: W, figure: &Figure) -> std::io::Result<Self> {
        writeln!(out, "frame,joint,x,y,z,qx,qy,qz,qw,angle1,angle2,angle3")?;
        Ok(CsvFrames {
            out,
            names: (0..figure.len() as u32)
                .map(|j| csv_field(figure.name(j)))
                .collect(),
            axes: figure.axes.iter().map(|a| a.len()).collect(),
            frame: 0,
        })
    }

    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Joint names are plain words, but quote anyway if one ever needs it.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

impl<W: Write> FrameSink for CsvFrames<W> {
    fn frame(&mut self, pose: &Pose) -> std::io::Result<()> {
        for j in 0..pose.positions.len() {
            let (p, q, a) = (pose.positions[j], pose.frames[j], pose.angles[j]);
            write!(self.out, "{},{},", self.frame, self.names[j])?;
            for (k, v) in [p.x, p.y, p.z, q.x, q.y, q.z, q.w].into_iter().enumerate() {
                if k > 0 {
                    self.out.write_all(b",")?;
                }
                number(&mut self.out, v)?;
            }
            for (k, &v) in a.iter().enumerate() {
                self.out.write_all(b",")?;
                if k < self.axes[j] {
                    number(&mut self.out, v)?;
                }
            }
            self.out.write_all(b"\n")?;
        }
        self.frame += 1;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(fps: &str, position: &str) -> String {
        format!(
            r#"{{"format":"skel-frames","version":1,"fps":{fps},
            "joints":[{{"name":"body","parent":null,"axes":[]}},{{"name":"knee","parent":0,"axes":["x"]}}],
            "frames":[{{"positions":[[0,0,0],[0,{position},0]],
              "orientations":[[0,0,0,1],[0,0,0,1]],"angles":[[],[10]]}}]}}"#
        )
    }

    #[test]
    fn a_sound_file_is_read() {
        let frames = read_frames(&file("30", "1.5")).unwrap();
        assert_eq!((frames.fps, frames.frames[0].positions[1][1]), (30.0, 1.5));
        assert!(read_frames(&file("1000", "3.4e38")).is_ok());
    }

    #[test]
    fn frame_rates_outside_the_range_are_refused_by_value() {
        for (fps, shown) in [
            ("0", "0.0"),
            ("-30", "-30.0"),
            ("1e308", "1e308"),
            ("1000.5", "1000.5"),
        ] {
            let e = read_frames(&file(fps, "1")).unwrap_err();
            assert!(
                e.starts_with(&format!("`fps`: {shown} is not a frame rate")),
                "{e}"
            );
        }
    }

    #[test]
    fn a_position_beyond_32_bit_floats_is_refused_with_its_frame_and_joint() {
        let e = read_frames(&file("30", "1e308")).unwrap_err();
        assert!(
            e.starts_with("frame 0, joint 1 (`knee`): position y is 1e308"),
            "{e}"
        );
        // JSON has no infinity: a number too large for f64 is serde_json's error, with a line.
        let e = read_frames(&file("30", "1e309")).unwrap_err();
        assert!(e.contains("line 3"), "{e}");
    }
}
