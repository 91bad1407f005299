//! The time law: a jerk-limited rest-to-rest motion along each straight joint-space segment
//! of a path, so that the arm moves exactly on the segments the validity checker approved.
//!
//! # Behaviour
//! Segment `k` from `w_k` to `w_{k+1}` is run as `q(t) = w_k + (w_{k+1} − w_k) s(t)` with
//! `s` its [`segment_profile`], a [`JerkProfile::rest_to_rest`] from 0 to 1 under the
//! tightest joint's limits, so that every joint stays within its own velocity, acceleration
//! and jerk limit and the joints arrive together. The arm is at rest (zero velocity and acceleration) at every waypoint, the start and the goal.
//! Equal consecutive waypoints make a segment with no motion ([`JerkProfile::still`]).
//!
//! The waypoints and each segment's constant-jerk phases define the trajectory exactly:
//! [`Trajectory::from_profiles`] rebuilds, bit for bit, the trajectory whose
//! [`Trajectory::profiles`] it is given, which is how the plan response carries it and how the
//! robot client evaluates it with this same code.
//!
//! # Cost
//! Building is O(segments); evaluating at a time is a binary search over the segments and
//! over one profile's phases, or, for times in order ([`Trajectory::on_path`] with a
//! [`PathCursor`]), a walk forward from where the last one lay.

use crate::robot::{DOF, JointVector};
use crate::time_law::{JerkProfile, MotionLimits, segment_profile};
use thiserror::Error;

/// Position, velocity, acceleration and jerk of every joint at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointMotion {
    pub position: JointVector,
    pub velocity: JointVector,
    pub acceleration: JointVector,
    pub jerk: JointVector,
}

/// One straight segment and its 1-D profile along it.
#[derive(Debug, Clone, PartialEq)]
struct Segment {
    from: JointVector,
    to: JointVector,
    start_time: f64,
    profile: JerkProfile,
}

impl Segment {
    fn end_time(&self) -> f64 {
        self.start_time + self.profile.duration()
    }

    fn at(&self, t: f64) -> JointMotion {
        let delta = self.to - self.from;
        let s = self.profile.at(t - self.start_time);
        JointMotion {
            position: self.position_at(t, s.position),
            velocity: delta * s.velocity,
            acceleration: delta * s.acceleration,
            jerk: delta * s.jerk,
        }
    }

    /// The position at `t`, where the path parameter is `s`: the waypoint it ends at once
    /// the profile is over.
    fn position_at(&self, t: f64, s: f64) -> JointVector {
        if t >= self.end_time() {
            self.to
        } else {
            self.from + (self.to - self.from) * s
        }
    }

    /// The position at `t` and the path parameter there (1 once the profile is over), the
    /// profile's phase found onward from `phase` ([`JerkProfile::at_onward`]).
    fn on_path(&self, t: f64, phase: &mut usize) -> (JointVector, f64) {
        if t >= self.end_time() {
            (self.to, 1.0)
        } else {
            let s = self.profile.at_onward(t - self.start_time, phase).position;
            (self.position_at(t, s), s)
        }
    }
}

/// Where the last position asked of [`Trajectory::on_path`] lay (the segment and its
/// profile's phase), from which the next, no earlier, is found by walking forward.
#[derive(Debug, Clone, Copy, Default)]
pub struct PathCursor {
    segment: usize,
    phase: usize,
}

/// Where a position lies on a trajectory's path: on segment `segment` (from waypoint
/// `segment` to `segment + 1`) at path parameter `s` from 0 to 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    pub segment: usize,
    pub s: f64,
}

/// Which part of a trajectory a time falls in.
enum Located {
    Start,
    Goal,
    On(usize),
}

/// Profiles that do not fit the waypoints they are to time.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ProfileMismatch {
    #[error("{profiles} segment profiles for {waypoints} waypoints (one per consecutive pair)")]
    Count { profiles: usize, waypoints: usize },
    #[error("segment {index} joins two different waypoints but its profile does not move")]
    Still { index: usize },
    #[error("segment {index} joins two equal waypoints but its profile moves")]
    Moving { index: usize },
}

/// A timed path: continuous in position, velocity and acceleration, at rest at both ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    waypoints: Vec<JointVector>,
    segments: Vec<Segment>,
}

/// The largest |velocity|, |acceleration| and |jerk| each joint reaches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peaks {
    pub velocity: [f64; DOF],
    pub acceleration: [f64; DOF],
    pub jerk: [f64; DOF],
}

impl Trajectory {
    /// Times the straight segments between consecutive `waypoints` (at least one) under
    /// `limits`. Repeated waypoints add no motion.
    pub fn new(waypoints: &[JointVector], limits: &MotionLimits) -> Self {
        assert!(
            !waypoints.is_empty(),
            "a trajectory needs at least one waypoint"
        );
        let profiles = waypoints
            .windows(2)
            .map(|pair| segment_profile(&(pair[1] - pair[0]), limits))
            .collect();
        Trajectory::assemble(waypoints, profiles)
    }

    /// The trajectory through `waypoints` (at least one) whose segment `k`, from waypoint `k`
    /// to `k + 1`, runs `profiles[k]` (from rest at 0 to rest at 1; [`JerkProfile::still`]
    /// between equal waypoints): the inverse of [`Trajectory::profiles`].
    pub fn from_profiles(
        waypoints: &[JointVector],
        profiles: Vec<JerkProfile>,
    ) -> Result<Self, ProfileMismatch> {
        if waypoints.is_empty() || profiles.len() != waypoints.len() - 1 {
            return Err(ProfileMismatch::Count {
                profiles: profiles.len(),
                waypoints: waypoints.len(),
            });
        }
        for (index, (pair, profile)) in waypoints.windows(2).zip(&profiles).enumerate() {
            let moves = pair[1] != pair[0];
            let still = profile.duration() == 0.0;
            match (moves, still) {
                (true, true) => return Err(ProfileMismatch::Still { index }),
                (false, false) => return Err(ProfileMismatch::Moving { index }),
                _ => {}
            }
        }
        Ok(Trajectory::assemble(waypoints, profiles))
    }

    /// Chains one profile per consecutive pair of `waypoints`.
    fn assemble(waypoints: &[JointVector], profiles: Vec<JerkProfile>) -> Self {
        let mut segments = Vec::with_capacity(profiles.len());
        let mut time = 0.0;
        for (pair, profile) in waypoints.windows(2).zip(profiles) {
            let segment = Segment {
                from: pair[0],
                to: pair[1],
                start_time: time,
                profile,
            };
            time = segment.end_time();
            segments.push(segment);
        }
        Trajectory {
            waypoints: waypoints.to_vec(),
            segments,
        }
    }

    /// Each segment's profile along its path parameter, segment `k` from waypoint `k` to
    /// `k + 1`.
    pub fn profiles(&self) -> impl ExactSizeIterator<Item = &JerkProfile> {
        self.segments.iter().map(|s| &s.profile)
    }

    /// The waypoints the arm moves between, start first and goal last.
    pub fn waypoints(&self) -> &[JointVector] {
        &self.waypoints
    }

    /// Time from the start to rest at the goal, s.
    pub fn duration(&self) -> f64 {
        self.segments.last().map_or(0.0, Segment::end_time)
    }

    pub fn start(&self) -> JointVector {
        self.waypoints[0]
    }

    pub fn goal(&self) -> JointVector {
        self.waypoints[self.waypoints.len() - 1]
    }

    /// The motion at time `t`: at rest at the start before 0 and at the goal after the end.
    /// (Without segments every waypoint is the start.)
    pub fn at(&self, t: f64) -> JointMotion {
        let at_rest = |position| JointMotion {
            position,
            velocity: JointVector::zeros(),
            acceleration: JointVector::zeros(),
            jerk: JointVector::zeros(),
        };
        match self.locate(t) {
            Located::Start => at_rest(self.start()),
            Located::Goal => at_rest(self.goal()),
            Located::On(index) => self.segments[index].at(t),
        }
    }

    /// The position at `t`, to the bit [`Trajectory::at`]'s, and where it lies on the path;
    /// `None` for a trajectory without segments. For times asked in order: `cursor` (from
    /// its default before the first) is where the last one lay, and the segment and phase of
    /// `t` are found by walking forward from it instead of by binary searches. The segments
    /// and phases start in order, so the walk stops where the searches would.
    pub fn on_path(&self, t: f64, cursor: &mut PathCursor) -> (JointVector, Option<PathPoint>) {
        let last = self.segments.len().checked_sub(1);
        let onward = || {
            while self
                .segments
                .get(cursor.segment + 1)
                .is_some_and(|next| next.start_time <= t)
            {
                cursor.segment += 1;
                cursor.phase = 0;
            }
            cursor.segment
        };
        match self.locate_by(t, onward) {
            Located::Start => (self.start(), last.map(|_| PathPoint { segment: 0, s: 0.0 })),
            Located::Goal => (
                self.goal(),
                last.map(|segment| PathPoint { segment, s: 1.0 }),
            ),
            Located::On(segment) => {
                let (position, s) = self.segments[segment].on_path(t, &mut cursor.phase);
                (position, Some(PathPoint { segment, s }))
            }
        }
    }

    /// The part of the trajectory `t` falls in: before the motion (or without segments),
    /// after it, or on one segment, found by a binary search.
    fn locate(&self, t: f64) -> Located {
        self.locate_by(t, || {
            self.segments
                .partition_point(|s| s.start_time <= t)
                .saturating_sub(1)
        })
    }

    /// [`Trajectory::locate`] with the segment of a time inside the motion found by `segment`.
    fn locate_by(&self, t: f64, segment: impl FnOnce() -> usize) -> Located {
        if t <= 0.0 || self.segments.is_empty() {
            return Located::Start;
        }
        if t >= self.duration() {
            return Located::Goal;
        }
        Located::On(segment())
    }

    /// The peaks each joint reaches over the whole trajectory.
    pub fn peaks(&self) -> Peaks {
        let mut peaks = Peaks {
            velocity: [0.0; DOF],
            acceleration: [0.0; DOF],
            jerk: [0.0; DOF],
        };
        for segment in &self.segments {
            let delta = segment.to - segment.from;
            let along = segment.profile.peaks();
            for j in 0..DOF {
                let scale = delta[j].abs();
                peaks.velocity[j] = peaks.velocity[j].max(scale * along.velocity);
                peaks.acceleration[j] = peaks.acceleration[j].max(scale * along.acceleration);
                peaks.jerk[j] = peaks.jerk[j].max(scale * along.jerk);
            }
        }
        peaks
    }
}
