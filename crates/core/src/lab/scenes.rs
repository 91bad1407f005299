//! Seeded lab scenes in the style of MotionBenchMaker's Panda problems (Chamzas et al.,
//! "MotionBenchMaker: A Tool to Generate and Benchmark Motion Planning Datasets", RA-L 2022):
//! a table with cans, a bookshelf with boards and cans, and a cage of posts and beams, each
//! placed with seeded jitter in front of the robot. Only the style is MotionBenchMaker's; the
//! shapes, sizes and ranges here are this module's own.
//!
//! # Behaviour
//! [`SceneKind::generate`] is a pure function of (kind, seed): the same seed gives the same
//! scene, bit for bit. Each scene is built in its own frame (x pointing away from the robot,
//! z up) and then placed in the robot base frame by a seeded `Placement`: an azimuth about
//! the base's z axis, a distance in front of the base, a height, and a yaw of the whole
//! structure about its own vertical axis. So boxes come out as oriented boxes (an unturned box
//! would be an axis-aligned one, see [`Obstacle::posed_box`]), cans and posts as upright
//! cylinders. Every object has an id (`table_top`, `table_leg_2`, `can_0`, `shelf_board_1`,
//! `cage_post_3`, …) that messages and diagnostics name.
//!
//! - **Table**: a 4 cm top of seeded depth and width with four legs, three to five cans
//!   standing on the half of the top nearest the robot, and one small turned box among them.
//! - **Shelf**: a bookshelf open towards the robot: back, two sides, bottom, top and two or
//!   three boards between, turned by up to ±30° about its vertical axis, with two to four cans
//!   on its lower boards.
//! - **Cage**: four cylindrical posts, four top beams, a back beam at mid height and a base
//!   plate, with one can inside.
//!
//! Nothing is placed within [`KEEP_CLEAR`] of the base axis, where the robot's first links
//! stand.
//!
//! # Cost
//! About twenty primitives a scene, a few hundred random numbers: microseconds.

use crate::scene::{Cylinder, Obstacle, Pose, Scene};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::FRAC_PI_6;

/// How far from the base's z axis every obstacle stays, metres.
pub const KEEP_CLEAR: f64 = 0.3;

/// The kinds of generated scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SceneKind {
    Table,
    Shelf,
    Cage,
}

impl SceneKind {
    /// Every kind, in the order benches and examples list them.
    pub const ALL: [SceneKind; 3] = [SceneKind::Table, SceneKind::Shelf, SceneKind::Cage];

    /// `table`, `shelf` or `cage`.
    pub fn name(self) -> &'static str {
        match self {
            SceneKind::Table => "table",
            SceneKind::Shelf => "shelf",
            SceneKind::Cage => "cage",
        }
    }

    /// The kind with this name, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        SceneKind::ALL.into_iter().find(|kind| kind.name() == name)
    }

    /// The scene of this kind for `seed`: the same seed gives the same scene.
    pub fn generate(self, seed: u64) -> Scene {
        // Each kind draws from its own stream, so table 7 and shelf 7 are unrelated.
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(self as u64);
        let mut objects = Objects::default();
        match self {
            SceneKind::Table => table(&mut rng, &mut objects),
            SceneKind::Shelf => shelf(&mut rng, &mut objects),
            SceneKind::Cage => cage(&mut rng, &mut objects),
        }
        Scene::objects(objects.list)
    }
}

/// Where a structure stands in the base frame: its own frame turned by `azimuth` about the
/// base's z axis, moved `distance` out along x and to `height`, and turned by `yaw` about its
/// own vertical axis.
#[derive(Debug, Clone, Copy)]
struct Placement {
    frame: Isometry3<f64>,
}

impl Placement {
    fn new(azimuth: f64, distance: f64, height: f64, yaw: f64) -> Self {
        let turn = |angle: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle);
        let frame = Isometry3::from_parts(Translation3::identity(), turn(azimuth))
            * Isometry3::from_parts(Translation3::new(distance, 0.0, height), turn(yaw));
        Placement { frame }
    }

    /// A pose given in the structure's frame (centre, turn about its z), in the base frame.
    fn pose(&self, centre: [f64; 3], yaw: f64) -> Pose {
        let local = Isometry3::from_parts(
            Translation3::from(Vector3::from(centre)),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
        );
        self.frame * local
    }
}

/// The objects of a scene under construction, with their ids.
#[derive(Default)]
struct Objects {
    list: Vec<(Option<String>, Obstacle)>,
}

impl Objects {
    fn cuboid(&mut self, id: String, at: &Placement, centre: [f64; 3], size: [f64; 3]) {
        self.turned_cuboid(id, at, centre, 0.0, size);
    }

    fn turned_cuboid(
        &mut self,
        id: String,
        at: &Placement,
        centre: [f64; 3],
        yaw: f64,
        size: [f64; 3],
    ) {
        let obstacle = Obstacle::posed_box(size, at.pose(centre, yaw))
            .expect("generated boxes have positive sizes and unit orientations");
        self.list.push((Some(id), obstacle));
    }

    /// An upright cylinder standing on `floor_z` (structure frame) at `(x, y)`.
    fn can(&mut self, id: String, at: &Placement, xy: [f64; 2], floor_z: f64, can: Can) {
        let centre = [xy[0], xy[1], floor_z + can.height / 2.0];
        let cylinder = Cylinder::new(can.height, can.radius, at.pose(centre, 0.0))
            .expect("generated cans have positive sizes and unit orientations");
        self.list.push((Some(id), Obstacle::Cylinder(cylinder)));
    }
}

#[derive(Debug, Clone, Copy)]
struct Can {
    radius: f64,
    height: f64,
}

fn random_can(rng: &mut ChaCha8Rng) -> Can {
    Can {
        radius: rng.random_range(0.025..0.045),
        height: rng.random_range(0.08..0.16),
    }
}

/// Up to `count` footprints of radius `radius(i)` in the rectangle `x`, `y` that keep 2 cm
/// apart; a footprint that finds no room in 50 tries is left out.
fn spread(
    rng: &mut ChaCha8Rng,
    count: usize,
    x: (f64, f64),
    y: (f64, f64),
    radii: &[f64],
) -> Vec<[f64; 2]> {
    let mut placed: Vec<([f64; 2], f64)> = Vec::new();
    for &radius in radii.iter().take(count) {
        for _ in 0..50 {
            let at = [
                rng.random_range(x.0 + radius..x.1 - radius),
                rng.random_range(y.0 + radius..y.1 - radius),
            ];
            let free = placed.iter().all(|(other, r)| {
                let gap = ((at[0] - other[0]).powi(2) + (at[1] - other[1]).powi(2)).sqrt();
                gap >= radius + r + 0.02
            });
            if free {
                placed.push((at, radius));
                break;
            }
        }
    }
    placed.into_iter().map(|(at, _)| at).collect()
}

/// The structure frame's origin is the middle of the table top's near edge, on its surface.
fn table(rng: &mut ChaCha8Rng, objects: &mut Objects) {
    let (depth, width, thickness) = (rng.random_range(0.5..0.7), rng.random_range(0.9..1.2), 0.04);
    let at = Placement::new(
        rng.random_range(-0.4..0.4),
        rng.random_range(0.35..0.45),
        rng.random_range(-0.05..0.2),
        rng.random_range(-0.25..0.25),
    );
    objects.cuboid(
        "table_top".into(),
        &at,
        [depth / 2.0, 0.0, -thickness / 2.0],
        [depth, width, thickness],
    );
    let leg = 0.05;
    let leg_height = 0.6;
    for (i, (sx, sy)) in [(0.0, -1.0), (0.0, 1.0), (1.0, -1.0), (1.0, 1.0)]
        .into_iter()
        .enumerate()
    {
        let x = leg / 2.0 + 0.03 + sx * (depth - leg - 0.06);
        let y = sy * (width / 2.0 - leg / 2.0 - 0.03);
        objects.cuboid(
            format!("table_leg_{i}"),
            &at,
            [x, y, -thickness - leg_height / 2.0],
            [leg, leg, leg_height],
        );
    }
    let count = rng.random_range(3..=5);
    let cans: Vec<Can> = (0..count).map(|_| random_can(rng)).collect();
    let block: [f64; 3] = [
        rng.random_range(0.04..0.08),
        rng.random_range(0.04..0.1),
        rng.random_range(0.05..0.12),
    ];
    let mut radii: Vec<f64> = cans.iter().map(|c| c.radius).collect();
    radii.push(block[0].hypot(block[1]) / 2.0);
    let reach = (0.05, 0.4_f64.min(depth - 0.05));
    let spots = spread(rng, radii.len(), reach, (-0.4, 0.4), &radii);
    for (i, (spot, can)) in spots.iter().zip(&cans).enumerate() {
        objects.can(format!("can_{i}"), &at, *spot, 0.0, *can);
    }
    if spots.len() == radii.len() {
        let yaw = rng.random_range(-1.5..1.5);
        let [x, y] = spots[cans.len()];
        objects.turned_cuboid("box_0".into(), &at, [x, y, block[2] / 2.0], yaw, block);
    }
}

/// The structure frame's origin is the middle of the shelf's open front at its foot.
fn shelf(rng: &mut ChaCha8Rng, objects: &mut Objects) {
    let (depth, width, height, board) = (
        rng.random_range(0.3..0.4),
        rng.random_range(0.7..0.9),
        rng.random_range(1.0..1.3),
        0.02,
    );
    let at = Placement::new(
        rng.random_range(-0.4..0.4),
        rng.random_range(0.45..0.6),
        rng.random_range(-0.25..0.0),
        rng.random_range(-FRAC_PI_6..FRAC_PI_6),
    );
    objects.cuboid(
        "shelf_back".into(),
        &at,
        [depth - board / 2.0, 0.0, height / 2.0],
        [board, width, height],
    );
    for (side, sign) in [("left", 1.0), ("right", -1.0)] {
        objects.cuboid(
            format!("shelf_side_{side}"),
            &at,
            [depth / 2.0, sign * (width - board) / 2.0, height / 2.0],
            [depth, board, height],
        );
    }
    let between = rng.random_range(2..=3);
    let spacing = (height - board) / (between + 1) as f64;
    let mut levels = vec![board / 2.0];
    for k in 1..=between {
        levels.push(board / 2.0 + k as f64 * spacing + rng.random_range(-0.03..0.03));
    }
    levels.push(height - board / 2.0);
    let inner = width - 2.0 * board;
    for (i, &z) in levels.iter().enumerate() {
        objects.cuboid(
            format!("shelf_board_{i}"),
            &at,
            [depth / 2.0, 0.0, z],
            [depth - board, inner, board],
        );
    }
    let count = rng.random_range(2..=4);
    for i in 0..count {
        let can = random_can(rng);
        let level = levels[rng.random_range(0..levels.len() - 2)];
        let headroom = spacing - board - 0.05;
        let can = Can {
            height: can.height.min(headroom),
            ..can
        };
        let spot = spread(
            rng,
            1,
            (0.02, depth - board - 0.02),
            (-inner / 2.0, inner / 2.0),
            &[can.radius],
        );
        if let Some(spot) = spot.first() {
            objects.can(format!("can_{i}"), &at, *spot, level + board / 2.0, can);
        }
    }
}

/// The structure frame's origin is the centre of the cage's base plate, on its surface.
fn cage(rng: &mut ChaCha8Rng, objects: &mut Objects) {
    let (half_x, half_y, height) = (
        rng.random_range(0.16..0.22),
        rng.random_range(0.25..0.35),
        rng.random_range(0.6..0.8),
    );
    let at = Placement::new(
        rng.random_range(-0.4..0.4),
        rng.random_range(0.58..0.68),
        rng.random_range(-0.1..0.1),
        rng.random_range(-0.3..0.3),
    );
    let (post, beam, plate) = (rng.random_range(0.015..0.025), 0.03, 0.02);
    for (i, (sx, sy)) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)]
        .into_iter()
        .enumerate()
    {
        let pillar = Can {
            radius: post,
            height,
        };
        objects.can(
            format!("cage_post_{i}"),
            &at,
            [sx * half_x, sy * half_y],
            0.0,
            pillar,
        );
    }
    let top = height - beam / 2.0;
    for (i, sign) in [-1.0, 1.0].into_iter().enumerate() {
        objects.cuboid(
            format!("cage_beam_{i}"),
            &at,
            [sign * half_x, 0.0, top],
            [beam, 2.0 * half_y, beam],
        );
        objects.cuboid(
            format!("cage_beam_{}", i + 2),
            &at,
            [0.0, sign * half_y, top],
            [2.0 * half_x, beam, beam],
        );
    }
    objects.cuboid(
        "cage_beam_4".into(),
        &at,
        [half_x, 0.0, rng.random_range(0.35..0.55) * height],
        [beam, 2.0 * half_y, beam],
    );
    objects.cuboid(
        "cage_floor".into(),
        &at,
        [0.0, 0.0, -plate / 2.0],
        [2.0 * half_x + 0.06, 2.0 * half_y + 0.06, plate],
    );
    let can = random_can(rng);
    let spot = spread(
        rng,
        1,
        (-half_x + 0.05, half_x - 0.05),
        (-half_y + 0.05, half_y - 0.05),
        &[can.radius],
    );
    if let Some(spot) = spot.first() {
        objects.can("can_0".into(), &at, *spot, 0.0, can);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::Obstacles;
    use crate::collision::point_obstacle::closest_point;

    #[test]
    fn the_same_seed_gives_the_same_scene_and_another_seed_another() {
        for kind in SceneKind::ALL {
            assert_eq!(kind.generate(7), kind.generate(7), "{}", kind.name());
            assert_ne!(kind.generate(7), kind.generate(8), "{}", kind.name());
        }
        assert_ne!(
            SceneKind::Table.generate(7).obstacles.len(),
            0,
            "a table has objects"
        );
    }

    #[test]
    fn every_object_has_a_unique_id_and_the_kinds_expected() {
        for kind in SceneKind::ALL {
            for seed in 0..50 {
                let scene = kind.generate(seed);
                let ids: Vec<&str> = (0..scene.obstacles.len())
                    .map(|i| scene.id(i).expect("every generated object has an id"))
                    .collect();
                let mut unique = ids.clone();
                unique.sort();
                unique.dedup();
                assert_eq!(unique.len(), ids.len(), "{} {seed}: {ids:?}", kind.name());
                let cylinders = scene
                    .obstacles
                    .iter()
                    .filter(|o| matches!(o, Obstacle::Cylinder(_)))
                    .count();
                let turned_boxes = scene
                    .obstacles
                    .iter()
                    .filter(|o| matches!(o, Obstacle::OrientedBox(_)))
                    .count();
                let (min_cylinders, min_boxes) = match kind {
                    SceneKind::Table => (3, 5),
                    SceneKind::Shelf => (1, 7),
                    SceneKind::Cage => (4, 6),
                };
                assert!(
                    cylinders >= min_cylinders && turned_boxes >= min_boxes,
                    "{} {seed}: {cylinders} cylinders, {turned_boxes} oriented boxes",
                    kind.name()
                );
            }
        }
    }

    #[test]
    fn scenes_stand_in_reach_in_front_of_the_robot_and_clear_of_its_base() {
        for kind in SceneKind::ALL {
            for seed in 0..50 {
                let scene = kind.generate(seed);
                let obstacles = Obstacles::new(&scene);
                let mut nearest = f64::INFINITY;
                for (i, shape) in obstacles.shapes.iter().enumerate() {
                    // From the base axis, sampled every centimetre over the scenes' heights.
                    let from_axis = (-80..=150)
                        .map(|cm| {
                            closest_point(&Vector3::new(0.0, 0.0, cm as f64 / 100.0), shape).1
                        })
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        from_axis >= KEEP_CLEAR,
                        "{} {seed}: {} comes {from_axis:.3} m from the base axis",
                        kind.name(),
                        obstacles.label(i)
                    );
                    nearest = nearest.min(from_axis);
                    let centre = (shape.min + shape.max) / 2.0;
                    assert!(
                        centre.x > 0.0,
                        "{} {seed}: {} stands behind the robot",
                        kind.name(),
                        obstacles.label(i)
                    );
                }
                assert!(
                    nearest < 0.7,
                    "{} {seed}: nothing within the arm's reach ({nearest:.3} m)",
                    kind.name()
                );
            }
        }
    }

    #[test]
    fn kinds_are_found_by_name() {
        for kind in SceneKind::ALL {
            assert_eq!(SceneKind::from_name(kind.name()), Some(kind));
        }
        assert_eq!(SceneKind::from_name("bookshelf"), None);
    }
}
