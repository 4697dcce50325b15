//! What both exporters read: a figure's initial pose and a sequence of poses checked against
//! it, with every joint's rotation away from the initial pose.

use glam::{DQuat, DVec3};
use skel_frames::Frames;
use skel_model::{Figure, JointId};
use std::fmt;

/// The frame rate recorded for a figure exported without frames (`skelsim run`'s default).
pub const DEFAULT_FPS: f64 = 30.0;

/// Why a figure or its frames cannot be exported.
#[derive(Clone, Debug, PartialEq)]
pub enum ExportError {
    /// Some joint of the figure has no (finite) initial position.
    NoCoordinates,
    /// The frames were made from another figure: the message names the first difference.
    NotThisFigure(String),
    /// The frames cannot be exported as they are (no frames, a bad rate, an orientation that
    /// is not a rotation).
    BadFrames(String),
    /// The figure is too big for the format (glTF skins index joints with 16 bits).
    TooBig(String),
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExportError::NoCoordinates => {
                write!(f, "the figure has no initial coordinates for every joint")
            }
            ExportError::NotThisFigure(m) | ExportError::BadFrames(m) | ExportError::TooBig(m) => {
                f.write_str(m)
            }
        }
    }
}

impl std::error::Error for ExportError {}

/// The initial orientation of every joint's local axes (its coordinate line's `axis`
/// clause), a unit quaternion taking local to global coordinates: the identity for a joint
/// without one.
pub fn initial_orientations(figure: &Figure) -> Vec<DQuat> {
    (0..figure.len() as JointId)
        .map(|j| DQuat::from_array(figure.orientation(j)))
        .collect()
}

/// One pose, as the exporters read it.
#[derive(Clone, Debug)]
struct Pose {
    positions: Vec<DVec3>,
    /// Normalised.
    orientations: Vec<DQuat>,
}

/// A figure and the poses to export: the frames, or the initial pose alone.
#[derive(Clone, Debug)]
pub struct Motion<'a> {
    figure: &'a Figure,
    rest_positions: Vec<DVec3>,
    rest_orientations: Vec<DQuat>,
    leaf: Vec<bool>,
    fps: f64,
    poses: Vec<Pose>,
    animated: bool,
    tolerance: f64,
}

impl<'a> Motion<'a> {
    /// The figure (with its initial orientations) and, if given, frames of it, checked to be
    /// of this figure: the same joints in the same order, with the same parents and axes.
    pub fn new(figure: &'a Figure, frames: Option<&Frames>) -> Result<Motion<'a>, ExportError> {
        Motion::with_orientations(figure, initial_orientations(figure), frames)
    }

    /// [`Motion::new`] with the initial orientations given: one unit quaternion per joint.
    pub fn with_orientations(
        figure: &'a Figure,
        orientations: Vec<DQuat>,
        frames: Option<&Frames>,
    ) -> Result<Motion<'a>, ExportError> {
        let n = figure.len();
        if n == 0
            || figure.positions.len() != n
            || figure
                .positions
                .iter()
                .any(|p| !p.iter().all(|c| c.is_finite()))
        {
            return Err(ExportError::NoCoordinates);
        }
        if orientations.len() != n {
            return Err(ExportError::NotThisFigure(format!(
                "{} initial orientations for {n} joints",
                orientations.len()
            )));
        }
        let rest_orientations: Vec<DQuat> = orientations
            .iter()
            .enumerate()
            .map(|(j, q)| {
                unit(*q).ok_or_else(|| {
                    ExportError::BadFrames(format!(
                        "the initial orientation of `{}` is not a rotation",
                        figure.name(j as JointId)
                    ))
                })
            })
            .collect::<Result<_, _>>()?;
        let rest_positions: Vec<DVec3> = figure.positions.iter().map(|&p| DVec3::from(p)).collect();
        let mut leaf = vec![true; n];
        for j in 0..n as JointId {
            if let Some(p) = figure.parent(j) {
                leaf[p as usize] = false;
            }
        }
        let (lo, hi) = rest_positions.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let size = (hi - lo).length().max(1e-3);
        let (fps, poses, animated) = match frames {
            None => (
                DEFAULT_FPS,
                vec![Pose {
                    positions: rest_positions.clone(),
                    orientations: rest_orientations.clone(),
                }],
                false,
            ),
            Some(frames) => {
                check_joints(figure, frames)?;
                (frames.fps, poses_of(figure, frames)?, true)
            }
        };
        Ok(Motion {
            figure,
            rest_positions,
            rest_orientations,
            leaf,
            fps,
            poses,
            animated,
            tolerance: size * 1e-9,
        })
    }

    pub fn figure(&self) -> &Figure {
        self.figure
    }

    /// Frames per second.
    pub fn fps(&self) -> f64 {
        self.fps
    }

    /// How many poses: the frames', or 1 for the initial pose alone.
    pub fn len(&self) -> usize {
        self.poses.len()
    }

    pub fn is_empty(&self) -> bool {
        self.poses.is_empty()
    }

    /// Whether the poses are frames (`false`: the initial pose alone).
    pub fn is_animated(&self) -> bool {
        self.animated
    }

    /// Whether the joint has no dependents (a heel, a toe tip).
    pub fn is_leaf(&self, joint: JointId) -> bool {
        self.leaf[joint as usize]
    }

    /// Distances below this are rounding: a billionth of the figure's size.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    pub fn rest_position(&self, joint: JointId) -> DVec3 {
        self.rest_positions[joint as usize]
    }

    pub fn rest_orientation(&self, joint: JointId) -> DQuat {
        self.rest_orientations[joint as usize]
    }

    /// The joint's position in a frame.
    pub fn position(&self, frame: usize, joint: JointId) -> DVec3 {
        self.poses[frame].positions[joint as usize]
    }

    /// The joint's local axes in a frame (local to global).
    pub fn orientation(&self, frame: usize, joint: JointId) -> DQuat {
        self.poses[frame].orientations[joint as usize]
    }

    /// `G_j = F_j · O_j⁻¹`: how far the joint's axes have turned from the initial pose, as a
    /// rotation of global coordinates. A segment from the joint to a dependent is rigid in
    /// these axes, so each joint's offset from its parent is the parent's `G` applied to the
    /// initial offset (except below `body`, which is a reference frame, not a bone).
    pub fn turned(&self, frame: usize, joint: JointId) -> DQuat {
        (self.orientation(frame, joint) * self.rest_orientation(joint).inverse()).normalize()
    }
}

/// A unit quaternion, or `None` for one that is not a rotation.
fn unit(q: DQuat) -> Option<DQuat> {
    let len = q.length();
    (len.is_finite() && len > 1e-9).then(|| q / len)
}

/// Checks that frames list the figure's joints: same names, order, parents and axes.
fn check_joints(figure: &Figure, frames: &Frames) -> Result<(), ExportError> {
    let infos = skel_frames::joint_infos(figure);
    if frames.joints.len() != infos.len() {
        return Err(ExportError::NotThisFigure(format!(
            "the frames have {} joints and the figure {}",
            frames.joints.len(),
            infos.len()
        )));
    }
    let name_of = |parent: Option<u32>| match parent {
        Some(p) => format!("`{}`", infos[p as usize].name),
        None => "none (the top node)".to_string(),
    };
    for (j, (theirs, ours)) in frames.joints.iter().zip(&infos).enumerate() {
        if theirs.name != ours.name {
            return Err(ExportError::NotThisFigure(format!(
                "joint {j} is `{}` in the frames and `{}` in the figure",
                theirs.name, ours.name
            )));
        }
        if theirs.parent != ours.parent {
            let theirs_parent = match theirs.parent {
                Some(p) => format!("`{}`", frames.joints[p as usize].name),
                None => "none (the top node)".to_string(),
            };
            return Err(ExportError::NotThisFigure(format!(
                "`{}`'s parent is {theirs_parent} in the frames and {} in the figure",
                ours.name,
                name_of(ours.parent)
            )));
        }
        if theirs.axes != ours.axes {
            let list = |axes: &[String]| {
                if axes.is_empty() {
                    "none".to_string()
                } else {
                    axes.join(" ")
                }
            };
            return Err(ExportError::NotThisFigure(format!(
                "`{}` declares the axes {} in the frames and {} in the figure",
                ours.name,
                list(&theirs.axes),
                list(&ours.axes)
            )));
        }
    }
    Ok(())
}

fn poses_of(figure: &Figure, frames: &Frames) -> Result<Vec<Pose>, ExportError> {
    if !(frames.fps.is_finite() && frames.fps > 0.0) {
        return Err(ExportError::BadFrames(format!(
            "the frame rate {} is not a positive number of frames per second",
            frames.fps
        )));
    }
    if frames.frames.is_empty() {
        return Err(ExportError::BadFrames(
            "the frames file has no frames".into(),
        ));
    }
    let n = figure.len();
    frames
        .frames
        .iter()
        .enumerate()
        .map(|(i, frame)| {
            if frame.positions.len() != n || frame.orientations.len() != n {
                return Err(ExportError::BadFrames(format!(
                    "frame {i} does not have all {n} joints"
                )));
            }
            let positions = frame
                .positions
                .iter()
                .enumerate()
                .map(|(j, &p)| {
                    let p = DVec3::from(p);
                    if p.is_finite() {
                        Ok(p)
                    } else {
                        Err(ExportError::BadFrames(format!(
                            "frame {i}: the position of `{}` is not finite",
                            figure.name(j as JointId)
                        )))
                    }
                })
                .collect::<Result<_, _>>()?;
            let orientations = frame
                .orientations
                .iter()
                .enumerate()
                .map(|(j, &q)| {
                    unit(DQuat::from_array(q)).ok_or_else(|| {
                        ExportError::BadFrames(format!(
                            "frame {i}: the orientation of `{}` ({q:?}) is not a rotation",
                            figure.name(j as JointId)
                        ))
                    })
                })
                .collect::<Result<_, _>>()?;
            Ok(Pose {
                positions,
                orientations,
            })
        })
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use skel_diagnostics::FileId;

    pub(crate) fn leg() -> Figure {
        let mut checked = skel_model::check_skeleton(
            "hip: x -120 30 y -45 45 z -30 45;\nknee: x 0 135;\nbegin body (hip knee ankle) end",
            FileId(0),
        );
        skel_model::apply_coords_text(
            &mut checked,
            "body: 0 1 0; hip: 0 1 0; knee: 0 0.5 0; ankle: 0 0 0;",
            FileId(1),
        );
        assert!(!checked.has_errors(), "{:?}", checked.diagnostics);
        checked.figure
    }

    fn frames_of(figure: &Figure) -> Frames {
        let sim = skel_sim::Processor::new(figure.clone()).unwrap();
        Frames::from_poses(figure, &[sim.pose().clone()], 24.0)
    }

    #[test]
    fn frames_of_another_figure_are_refused_with_the_first_difference() {
        let figure = leg();
        let mut frames = frames_of(&figure);
        assert!(Motion::new(&figure, Some(&frames)).is_ok());
        frames.joints[2].name = "elbow".into();
        assert_eq!(
            Motion::new(&figure, Some(&frames)).unwrap_err(),
            ExportError::NotThisFigure(
                "joint 2 is `elbow` in the frames and `knee` in the figure".into()
            )
        );
        let mut frames = frames_of(&figure);
        frames.joints[3].parent = Some(1);
        assert_eq!(
            Motion::new(&figure, Some(&frames)).unwrap_err().to_string(),
            "`ankle`'s parent is `hip` in the frames and `knee` in the figure"
        );
        let mut frames = frames_of(&figure);
        frames.joints[2].axes = vec!["x".into(), "z".into()];
        assert_eq!(
            Motion::new(&figure, Some(&frames)).unwrap_err().to_string(),
            "`knee` declares the axes x z in the frames and x in the figure"
        );
        let mut frames = frames_of(&figure);
        frames.joints.pop();
        assert_eq!(
            Motion::new(&figure, Some(&frames)).unwrap_err().to_string(),
            "the frames have 3 joints and the figure 4"
        );
    }

    #[test]
    fn frames_that_cannot_be_exported_are_refused() {
        let figure = leg();
        let mut frames = frames_of(&figure);
        frames.frames[0].orientations[1] = [0.0; 4];
        assert!(matches!(
            Motion::new(&figure, Some(&frames)),
            Err(ExportError::BadFrames(m)) if m.contains("`hip`") && m.contains("not a rotation")
        ));
        let mut frames = frames_of(&figure);
        frames.frames.clear();
        assert!(matches!(
            Motion::new(&figure, Some(&frames)),
            Err(ExportError::BadFrames(_))
        ));
        let mut frames = frames_of(&figure);
        frames.fps = 0.0;
        assert!(matches!(
            Motion::new(&figure, Some(&frames)),
            Err(ExportError::BadFrames(_))
        ));
        let mut unplaced = figure.clone();
        unplaced.positions[3] = [f64::NAN; 3];
        assert_eq!(
            Motion::new(&unplaced, None).unwrap_err(),
            ExportError::NoCoordinates
        );
    }

    #[test]
    fn the_initial_pose_alone_is_one_unanimated_pose() {
        let figure = leg();
        let motion = Motion::new(&figure, None).unwrap();
        assert_eq!(motion.len(), 1);
        assert!(!motion.is_animated());
        assert_eq!(motion.fps(), DEFAULT_FPS);
        assert!(motion.is_leaf(3) && !motion.is_leaf(2));
        assert_eq!(motion.turned(0, 2), DQuat::IDENTITY);
    }
}
