//! The dense re-check of returned paths and trajectories: an independent check, at least as
//! strict as the service's own, that every plan a test gets back is free and within the
//! robot's limits.
//!
//! # What it checks
//! - Every 1 ms command of the trajectory ([`commands`], integrated here from the wire's
//!   waypoints and jerk phases), from t = 0 to the first at or after the end: no arm volume
//!   touches an obstacle or the floor, no checked pair of Franka's self-collision capsules
//!   touches, every joint in its range and the backward-difference velocity, acceleration
//!   and jerk within the robot profile's limits (`assert_within_robot_limits`).
//! - Every straight segment between the trajectory's waypoints (the motion the arm follows)
//!   at [`RESOLUTION`] of arm-point displacement: each segment is cut into steps none of
//!   which moves any point of the volumes farther than 0.5 mm, by this module's own bound per
//!   radian ([`arm::Arm::sweep_radii`]), and every step's end is checked. That is the
//!   resolution the service's motion checks kept near obstacles until 2026-12-23, here
//!   everywhere, so map1's 6.35 mm plate cannot fall between two checked states. Measured, it is cheap enough for every
//!   plan of the tests (the book's testing page has the figures), so the 1 ms-samples-only
//!   fallback is not needed.
//! - Every returned path row: free.
//! - The response's reported minimum clearances (the final check's closest obstacle, self
//!   pair and floor, with their sample; the rows' `path_clearance`) agree with this check's
//!   own exact distances within [`TOLERANCE`], and none of its own distances is smaller.
//!
//! # Why it is independent
//! It builds its own parry shapes ([`world`], [`arm`]) from the scene's and the link model's
//! data and asks only parry's generic `query::distance` (GJK, exact up to its tolerance). It
//! uses the core's forward kinematics and Franka frames, the link list, the capsule radii,
//! Franka's self-collision capsules, pairs and margin as data, and the loaded mesh vertices;
//! never the validity checker, the arm clearance queries, the final check or the segment and
//! box closed forms.
//!
//! # How strict
//! Contact is a distance ≤ 0 (touching counts, as the course's checker has it), with the
//! model's radius and margin; the floor rule exempts only the volumes no joint moves, as the
//! product's does. Failures name the sample or segment, the time, the volume and the obstacle.

pub mod arm;
pub mod commands;
pub mod plan;
pub mod problem;
pub mod world;

use arm::{Arm, Placed, Posed, self_capsule_pairs};
use panda_planner::core::robot::{JointLimits, JointVector};
use parry3d_f64::math::Pose;
use parry3d_f64::query;
use parry3d_f64::shape::{HalfSpace, Shape};
use world::World;

/// The largest arm-point displacement between two checked states of a segment, metres (the
/// service's `MOTION_RESOLUTION`, which its motion checks now keep between self-collision
/// capsules only).
pub const RESOLUTION: f64 = 0.0005;

/// How far a reported clearance may lie from this check's own, metres. parry's GJK stops
/// when the gap between its bounds on the squared distance is within √(10 ε) ≈ 4.7e-8 of it,
/// i.e. about 2.4e-8 of the distance (under 5e-8 m within the arm's 2 m reach), and the
/// service's closed forms or GJK carry their own rounding of the same order: 1e-6 m is twenty
/// times that and still 1/500 of the motion resolution.
pub const TOLERANCE: f64 = 1e-6;

/// The same against a cylinder, the one curved obstacle GJK meets here: against it parry's
/// GJK may end on its no-progress exit before the relative bound. Measured on lab-table
/// (a finger box against a can), the service's distance lay 9.5 µm above the true one, bracketed
/// within 1.2e-8 m by an inscribed 4096-sided prism, and this check's 0.09 µm below it.
/// 20 µm is twice the worst seen and 1/25 of the motion resolution.
pub const CURVED_TOLERANCE: f64 = 2e-5;

/// What a volume touches.
#[derive(Debug, Clone, PartialEq)]
pub enum Hit {
    /// An obstacle: its index in the scene and its name as the service gives it (`box 0`,
    /// `object "can"`; one object's primitives share its name).
    Obstacle {
        volume: String,
        index: usize,
        obstacle: String,
    },
    /// The floor at its height.
    Floor { volume: String, height: f64 },
    /// Two of Franka's self-collision capsules (their links).
    SelfCollision {
        first: &'static str,
        second: &'static str,
    },
}

impl std::fmt::Display for Hit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Hit::Obstacle {
                volume,
                index,
                obstacle,
            } => write!(f, "{volume} touches {obstacle} (obstacle {index})"),
            Hit::Floor { volume, height } => {
                write!(f, "{volume} touches the floor at z = {height} m")
            }
            Hit::SelfCollision { first, second } => {
                write!(f, "Franka's capsules of {first} and {second} touch")
            }
        }
    }
}

/// Where a contact was found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Place {
    /// A 1 ms command, with its time.
    Sample { index: usize, t: f64 },
    /// A state of a straight segment between waypoints `index` and `index + 1`, at the
    /// fraction `s` of it.
    Segment { index: usize, s: f64 },
    /// A returned path row.
    Row { index: usize },
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Place::Sample { index, t } => write!(f, "sample {index} (t = {t:.3} s)"),
            Place::Segment { index, s } => write!(
                f,
                "segment {index} (waypoint {index} to {}) at s = {s:.6}",
                index + 1
            ),
            Place::Row { index } => write!(f, "path row {index}"),
        }
    }
}

/// A contact the check found.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    pub place: Place,
    pub hit: Hit,
    /// The clearance, metres (≤ 0).
    pub distance: f64,
}

impl std::fmt::Display for Finding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {} ({:.6} m)", self.place, self.hit, self.distance)
    }
}

/// The nearest of one kind at one configuration: distance and the two names.
#[derive(Debug, Clone, PartialEq)]
pub struct Nearest {
    pub distance: f64,
    pub hit: Hit,
}

/// One configuration measured exactly.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    pub obstacle: Option<Nearest>,
    pub itself: Nearest,
    pub floor: Option<Nearest>,
}

impl Measured {
    /// The first contact, if any: an obstacle, then the floor, then the arm itself.
    pub fn contact(&self) -> Option<&Nearest> {
        [
            self.obstacle.as_ref(),
            self.floor.as_ref(),
            Some(&self.itself),
        ]
        .into_iter()
        .flatten()
        .find(|nearest| nearest.distance <= 0.0)
    }
}

/// The smallest of each kind over a checked set of configurations, with where.
#[derive(Debug, Clone, Default)]
pub struct Minimums {
    pub obstacle: Option<(Nearest, usize)>,
    pub itself: Option<(Nearest, usize)>,
    pub floor: Option<(Nearest, usize)>,
}

fn keep_smaller(best: &mut Option<(Nearest, usize)>, candidate: &Option<Nearest>, at: usize) {
    if let Some(c) = candidate
        && best.as_ref().is_none_or(|(b, _)| c.distance < b.distance)
    {
        *best = Some((c.clone(), at));
    }
}

impl Minimums {
    fn keep(&mut self, measured: &Measured, at: usize) {
        keep_smaller(&mut self.obstacle, &measured.obstacle, at);
        keep_smaller(&mut self.itself, &Some(measured.itself.clone()), at);
        keep_smaller(&mut self.floor, &measured.floor, at);
    }
}

/// The scene, the arm and the robot's limits of one plan.
pub struct DenseCheck {
    pub world: World,
    pub arm: Arm,
    pub limits: JointLimits,
    self_pairs: Vec<(usize, usize, &'static str, &'static str)>,
}

fn distance(pose1: &Pose, shape1: &dyn Shape, pose2: &Pose, shape2: &dyn Shape) -> f64 {
    query::distance(pose1, shape1, pose2, shape2)
        .expect("parry measures every pair of convex shapes here")
        .distance
}

/// The clearance between self-collision capsules `a` and `b`.
fn capsule_clearance(posed: &Posed, a: usize, b: usize) -> f64 {
    let (ca, cb) = (&posed.self_capsules[a], &posed.self_capsules[b]);
    distance(&Pose::IDENTITY, &ca.axis, &Pose::IDENTITY, &cb.axis) - ca.radius - cb.radius
}

impl DenseCheck {
    pub fn new(world: World, arm: Arm, limits: JointLimits) -> Self {
        DenseCheck {
            world,
            arm,
            limits,
            self_pairs: self_capsule_pairs(),
        }
    }

    /// Every exact clearance at `q`.
    pub fn measure(&self, q: &JointVector) -> Measured {
        let posed = self.arm.posed(q);
        Measured {
            obstacle: self.nearest_obstacle(&posed),
            itself: self.nearest_self(&posed),
            floor: self.lowest(&posed),
        }
    }

    /// The clearance of a placed volume from obstacle `o`.
    fn obstacle_clearance(&self, volume: &Placed, o: usize) -> f64 {
        let solid = &self.world.solids[o];
        distance(
            &volume.pose(),
            volume.shape(),
            &solid.pose,
            solid.shape.as_ref(),
        ) - volume.inflation(self.arm.mesh_margin())
    }

    /// The first volume–obstacle pair in contact at `posed`, if any: only the pairs whose
    /// bounding ball reaches the obstacle's bounding box are measured.
    fn obstacle_contact(&self, posed: &Posed) -> Option<Nearest> {
        for (v, volume) in posed.volumes.iter().enumerate() {
            let (centre, radius) = volume.bounding_ball();
            let inflation = volume.inflation(self.arm.mesh_margin());
            for (o, solid) in self.world.solids.iter().enumerate() {
                if solid.ball_distance_bound(centre, radius) - inflation > 0.0 {
                    continue;
                }
                let distance = self.obstacle_clearance(volume, o);
                if distance <= 0.0 {
                    return Some(Nearest {
                        distance,
                        hit: Hit::Obstacle {
                            volume: self.arm.name(v).to_string(),
                            index: o,
                            obstacle: solid.label.clone(),
                        },
                    });
                }
            }
        }
        None
    }

    /// The clearance of a placed volume from the floor at `height`.
    fn floor_clearance(&self, volume: &Placed, height: f64, floor: &HalfSpace) -> f64 {
        distance(
            &volume.pose(),
            volume.shape(),
            &World::floor_pose(height),
            floor,
        ) - volume.inflation(self.arm.mesh_margin())
    }

    /// The nearest volume–obstacle pair, exactly: a pair whose bounding ball lies no nearer
    /// than the best so far cannot be nearer and is not measured.
    fn nearest_obstacle(&self, posed: &Posed) -> Option<Nearest> {
        let mut best: Option<(f64, usize, usize)> = None;
        for (v, volume) in posed.volumes.iter().enumerate() {
            let (centre, radius) = volume.bounding_ball();
            let inflation = volume.inflation(self.arm.mesh_margin());
            for (o, solid) in self.world.solids.iter().enumerate() {
                let bound = solid.ball_distance_bound(centre, radius) - inflation;
                if best.is_some_and(|b| bound >= b.0) {
                    continue;
                }
                let d = self.obstacle_clearance(volume, o);
                if best.is_none_or(|b| d < b.0) {
                    best = Some((d, v, o));
                }
            }
        }
        best.map(|(distance, v, index)| Nearest {
            distance,
            hit: Hit::Obstacle {
                volume: self.arm.name(v).to_string(),
                index,
                obstacle: self.world.solids[index].label.clone(),
            },
        })
    }

    fn nearest_self(&self, posed: &Posed) -> Nearest {
        let (distance, first, second) = self
            .self_pairs
            .iter()
            .map(|&(a, b, first, second)| (capsule_clearance(posed, a, b), first, second))
            .fold((f64::INFINITY, "", ""), |best, pair| {
                if pair.0 < best.0 { pair } else { best }
            });
        Nearest {
            distance,
            hit: Hit::SelfCollision { first, second },
        }
    }

    fn lowest(&self, posed: &Posed) -> Option<Nearest> {
        let (height, floor) = self.world.floor.as_ref()?;
        posed
            .volumes
            .iter()
            .enumerate()
            .filter(|(v, _)| self.arm.above_floor(*v))
            .map(|(v, volume)| (self.floor_clearance(volume, *height, floor), v))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(distance, v)| Nearest {
                distance,
                hit: Hit::Floor {
                    volume: self.arm.name(v).to_string(),
                    height: *height,
                },
            })
    }

    /// The distance at `q` of the pair `hit` names (the nearest of its capsules for a self
    /// pair); `None` when the arm or the scene has no such pair.
    pub fn measure_named(&self, q: &JointVector, hit: &Hit) -> Option<f64> {
        let posed = self.arm.posed(q);
        let volume_index =
            |name: &str| (0..posed.volumes.len()).find(|&v| self.arm.name(v) == name);
        match hit {
            Hit::Obstacle { volume, index, .. } => {
                let placed = &posed.volumes[volume_index(volume)?];
                (*index < self.world.solids.len()).then(|| self.obstacle_clearance(placed, *index))
            }
            Hit::Floor { volume, height } => {
                let placed = &posed.volumes[volume_index(volume)?];
                let (_, floor) = self.world.floor.as_ref()?;
                Some(self.floor_clearance(placed, *height, floor))
            }
            Hit::SelfCollision { first, second } => self
                .self_pairs
                .iter()
                .filter(|p| (p.2, p.3) == (*first, *second))
                .map(|&(a, b, _, _)| capsule_clearance(&posed, a, b))
                .reduce(f64::min),
        }
    }

    fn contact_at(&self, q: &JointVector, place: Place) -> Result<Measured, Finding> {
        let measured = self.measure(q);
        match measured.contact() {
            Some(nearest) => Err(Finding {
                place,
                hit: nearest.hit.clone(),
                distance: nearest.distance,
            }),
            None => Ok(measured),
        }
    }

    /// Checks every 1 ms command for contact; the smallest clearances over them, by index.
    pub fn check_samples(&self, samples: &[JointVector]) -> Result<Minimums, Finding> {
        let mut minimums = Minimums::default();
        for (index, q) in samples.iter().enumerate() {
            let t = index as f64 * commands::PERIOD;
            let measured = self.contact_at(q, Place::Sample { index, t })?;
            minimums.keep(&measured, index);
        }
        Ok(minimums)
    }

    /// A contact at `q`, if any, as [`Measured::contact`] finds it, measuring only what can
    /// be in contact (the segments' states need no nearest pair).
    fn contact_only(&self, q: &JointVector, place: Place) -> Result<(), Finding> {
        let posed = self.arm.posed(q);
        let contact = self
            .obstacle_contact(&posed)
            .or_else(|| self.lowest(&posed).filter(|n| n.distance <= 0.0))
            .or_else(|| Some(self.nearest_self(&posed)).filter(|n| n.distance <= 0.0));
        match contact {
            Some(nearest) => Err(Finding {
                place,
                hit: nearest.hit,
                distance: nearest.distance,
            }),
            None => Ok(()),
        }
    }

    /// Checks the straight segments through `waypoints` at [`RESOLUTION`]; the number of
    /// states checked.
    pub fn check_segments(&self, waypoints: &[JointVector]) -> Result<usize, Finding> {
        let radii = self.arm.sweep_radii();
        let mut states = 0;
        if let Some(first) = waypoints.first() {
            self.contact_only(first, Place::Segment { index: 0, s: 0.0 })?;
            states += 1;
        }
        for (index, pair) in waypoints.windows(2).enumerate() {
            let delta = pair[1] - pair[0];
            let sweep: f64 = (0..delta.len()).map(|j| delta[j].abs() * radii[j]).sum();
            let steps = (sweep / RESOLUTION).ceil().max(1.0) as usize;
            for k in 1..=steps {
                let s = k as f64 / steps as f64;
                self.contact_only(&(pair[0] + delta * s), Place::Segment { index, s })?;
            }
            states += steps;
        }
        Ok(states)
    }

    /// Checks every path row for contact; the smallest clearances over them, by row.
    pub fn check_rows(&self, rows: &[JointVector]) -> Result<(Minimums, Vec<Measured>), Finding> {
        let mut minimums = Minimums::default();
        let mut measured = Vec::with_capacity(rows.len());
        for (index, q) in rows.iter().enumerate() {
            let m = self.contact_at(q, Place::Row { index })?;
            minimums.keep(&m, index);
            measured.push(m);
        }
        Ok((minimums, measured))
    }
}
