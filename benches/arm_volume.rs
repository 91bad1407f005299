//! `cargo bench --bench arm_volume`: how well the link models cover the Panda's collision
//! meshes, measured against the meshes themselves (`core` `collision::arm_meshes`).
//!
//! Two figures per link model (the course's segments, Franka's capsules, and the meshes
//! model, the meshes' own solids):
//!
//! 1. **Containment**: points sampled uniformly on every collision mesh's surface (and the
//!    finger boxes' corners, fingers fully open) at uniformly random configurations inside
//!    the Panda's limits; a point is covered when it lies inside some link's volume
//!    (`segment distance − radius ≤ 0`; for the meshes model, the model's own clearance from
//!    a cube of [`POINT_HALF`] around the point, ≤ 0). Prints the share of points outside and
//!    the largest excess (how far outside the model the worst point is).
//! 2. **Acceptance** in generated scenes in MotionBenchMaker's style (table with cans, shelf
//!    with boards and cans, cage of posts and beams, axis-aligned boxes for now), each
//!    placed with seeded jitter in front of the robot: pick poses are uniformly random
//!    configurations whose meshes are free of every box (fingers fully open) and whose hand
//!    (link 7, hand, fingers) is within 5 cm of a box. Prints the share of those poses each
//!    model accepts (clearance > 0 from every box).
//!
//! The meshes are example-robot-data's, which `scripts/dashboard-assets.sh` installs under
//! `web/dist/robot/`; without them the bench says so and exits. Run without `--bench` (as
//! `cargo test --all-targets` does) it only smoke-tests itself on a few samples.

use nalgebra::Vector3;
use panda_planner::core::collision::arm_meshes::{ArmMeshes, FINGER_TRAVEL, LoadedMeshes};
use panda_planner::core::collision::stl::{Triangle, parse_stl};
use panda_planner::core::collision::{LinkModel, LinkShape, Obstacles, arm_clearance};
use panda_planner::core::robot::link_frames::FRANKA_LINK_NAMES;
use panda_planner::core::robot::{JointVector, LINKS, RobotProfile, forward_kinematics};
use panda_planner::core::scene::{BoxObstacle, Scene};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

/// The models compared: the course's segments, Franka's capsules and the meshes.
fn models(meshes: LoadedMeshes) -> [LinkModel; 3] {
    [
        LinkModel::SEGMENTS,
        LinkModel::CAPSULES,
        LinkModel::with_meshes(meshes, 0.0).unwrap(),
    ]
}

/// Half the side of the cube that stands for a sampled point in the meshes model's
/// containment test, metres: the excess it reports is the point's within `√3 ·` this.
const POINT_HALF: f64 = 1e-6;

/// How near a box the hand must be for a pose to count as a pick pose, metres.
const NEAR: f64 = 0.05;

fn mesh_dir() -> Option<PathBuf> {
    let robot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("web/dist/robot");
    let mut versions: Vec<PathBuf> = std::fs::read_dir(&robot)
        .ok()?
        .flatten()
        .map(|e| e.path())
        .collect();
    versions.sort();
    let dir = versions
        .pop()?
        .join("robots/panda_description/meshes/collision");
    dir.is_dir().then_some(dir)
}

fn load(dir: &std::path::Path) -> [Vec<Triangle>; 9] {
    std::array::from_fn(|link| {
        let path = dir.join(format!("{}.stl", FRANKA_LINK_NAMES[link]));
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        parse_stl(&bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    })
}

fn random_q(rng: &mut ChaCha8Rng) -> JointVector {
    let limits = RobotProfile::panda().limits;
    JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]))
}

/// How far `point` lies outside `model`'s volume at `q` (≤ 0 inside).
fn excess(
    arm: &panda_planner::core::robot::ArmState,
    model: LinkModel,
    point: &Vector3<f64>,
) -> f64 {
    if model.shape() == LinkShape::Meshes {
        let (lo, hi) = (point.add_scalar(-POINT_HALF), point.add_scalar(POINT_HALF));
        let cube = BoxObstacle::from_bounds([lo.x, lo.y, lo.z, hi.x, hi.y, hi.z]).unwrap();
        let obstacles = Obstacles::new(&Scene::new(vec![cube]));
        return arm_clearance(arm, &obstacles, model).map_or(f64::INFINITY, |c| c.distance);
    }
    (0..LINKS.len())
        .map(|i| {
            let (a, b) = (&arm.points[LINKS[i].from], &arm.points[LINKS[i].to]);
            let ab = b - a;
            let t = ((point - a).dot(&ab) / ab.norm_squared().max(1e-18)).clamp(0.0, 1.0);
            (point - (a + ab * t)).norm() - model.radius(i)
        })
        .fold(f64::INFINITY, f64::min)
}

fn sample_triangle(rng: &mut ChaCha8Rng, t: &Triangle) -> Vector3<f64> {
    let (mut u, mut v): (f64, f64) = (rng.random(), rng.random());
    if u + v > 1.0 {
        (u, v) = (1.0 - u, 1.0 - v);
    }
    t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v
}

fn containment(meshes: &[Vec<Triangle>; 9], loaded: LoadedMeshes, configs: usize, per_link: usize) {
    let arm_meshes = loaded.meshes();
    println!(
        "| model | configurations | points | outside | largest excess (m) | part of the worst point |"
    );
    println!("|---|---|---|---|---|---|");
    for model in models(loaded) {
        let name = model.shape().as_str();
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let (mut points, mut outside, mut worst, mut worst_part) =
            (0usize, 0usize, f64::NEG_INFINITY, String::new());
        for _ in 0..configs {
            let q = random_q(&mut rng);
            let arm = forward_kinematics(&q);
            let frames = arm.franka_frames();
            let mut check = |p: Vector3<f64>, part: &str| {
                let e = excess(&arm, model, &p);
                points += 1;
                if e > 0.0 {
                    outside += 1;
                }
                if e > worst {
                    worst = e;
                    worst_part = part.to_string();
                }
            };
            for (link, triangles) in meshes.iter().enumerate() {
                let area: Vec<f64> = triangles
                    .iter()
                    .map(|t| (t[1] - t[0]).cross(&(t[2] - t[0])).norm())
                    .collect();
                let total: f64 = area.iter().sum();
                for _ in 0..per_link {
                    let mut pick = rng.random::<f64>() * total;
                    let t = area
                        .iter()
                        .position(|a| {
                            pick -= a;
                            pick <= 0.0
                        })
                        .unwrap_or(area.len() - 1);
                    let local = sample_triangle(&mut rng, &triangles[t]);
                    check(frames.to_base(link, &local), FRANKA_LINK_NAMES[link]);
                }
            }
            for part in arm_meshes
                .parts
                .iter()
                .filter(|p| p.name.contains("finger"))
            {
                for corner in &part.vertices {
                    check(part.to_base(&frames, corner), part.name);
                }
            }
        }
        println!(
            "| {name} | {configs} | {points} | {outside} ({:.2}%) | {worst:.4} | {worst_part} |",
            100.0 * outside as f64 / points as f64
        );
    }
}

fn cuboid(rng: &mut ChaCha8Rng, centre: [f64; 3], size: [f64; 3], jitter: f64) -> BoxObstacle {
    let c: Vec<f64> = (0..3)
        .map(|i| centre[i] + rng.random_range(-jitter..=jitter))
        .collect();
    BoxObstacle::from_bounds([
        c[0] - size[0] / 2.0,
        c[1] - size[1] / 2.0,
        c[2] - size[2] / 2.0,
        c[0] + size[0] / 2.0,
        c[1] + size[1] / 2.0,
        c[2] + size[2] / 2.0,
    ])
    .unwrap()
}

/// A scene of `kind` in front of the robot (+x), seeded.
fn lab_scene(kind: &str, seed: u64) -> Scene {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let x = rng.random_range(0.45..0.65);
    let y = rng.random_range(-0.15..0.15);
    let mut boxes = Vec::new();
    match kind {
        "table" => {
            let top = rng.random_range(0.0..0.25);
            boxes.push(cuboid(
                &mut rng,
                [x + 0.1, y, top - 0.02],
                [0.6, 1.0, 0.04],
                0.0,
            ));
            for _ in 0..4 {
                let (cx, cy) = (
                    x + rng.random_range(-0.15..0.3),
                    y + rng.random_range(-0.4..0.4),
                );
                boxes.push(cuboid(
                    &mut rng,
                    [cx, cy, top + 0.06],
                    [0.06, 0.06, 0.12],
                    0.0,
                ));
            }
        }
        "shelf" => {
            let (depth, width, height) = (0.35, 0.8, 1.2);
            let front = x;
            let cx = front + depth / 2.0;
            boxes.push(cuboid(
                &mut rng,
                [front + depth, y, height / 2.0],
                [0.02, width, height],
                0.0,
            ));
            for side in [-1.0, 1.0] {
                boxes.push(cuboid(
                    &mut rng,
                    [cx, y + side * width / 2.0, height / 2.0],
                    [depth, 0.02, height],
                    0.0,
                ));
            }
            let boards = [0.2, 0.5, 0.8, 1.2];
            for &z in &boards {
                boxes.push(cuboid(&mut rng, [cx, y, z], [depth, width, 0.02], 0.0));
            }
            for _ in 0..3 {
                let z = boards[rng.random_range(0..3)];
                let (cx2, cy) = (
                    front + rng.random_range(0.05..0.3),
                    y + rng.random_range(-0.3..0.3),
                );
                boxes.push(cuboid(
                    &mut rng,
                    [cx2, cy, z + 0.01 + 0.06],
                    [0.06, 0.06, 0.12],
                    0.0,
                ));
            }
        }
        "cage" => {
            let (half_x, half_y, height) = (0.25, 0.35, 0.8);
            let cx = x + 0.1;
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    boxes.push(cuboid(
                        &mut rng,
                        [cx + sx * half_x, y + sy * half_y, height / 2.0],
                        [0.04, 0.04, height],
                        0.0,
                    ));
                }
                boxes.push(cuboid(
                    &mut rng,
                    [cx + sx * half_x, y, height],
                    [0.04, 2.0 * half_y, 0.04],
                    0.0,
                ));
            }
            boxes.push(cuboid(
                &mut rng,
                [cx + half_x, y, height / 2.0],
                [0.02, 2.0 * half_y, height],
                0.0,
            ));
            boxes.push(cuboid(
                &mut rng,
                [cx, y, 0.0],
                [2.0 * half_x, 2.0 * half_y, 0.02],
                0.0,
            ));
            let (cx2, cy) = (
                cx + rng.random_range(-0.15..0.15),
                y + rng.random_range(-0.25..0.25),
            );
            boxes.push(cuboid(&mut rng, [cx2, cy, 0.07], [0.06, 0.06, 0.12], 0.0));
        }
        _ => unreachable!(),
    }
    Scene::new(boxes)
}

const KINDS: [&str; 3] = ["table", "shelf", "cage"];

fn acceptance(loaded: LoadedMeshes, scenes: u64, poses_per_scene: usize) {
    let arm_meshes = loaded.meshes();
    let models = models(loaded);
    let hand_parts: Vec<usize> = (0..arm_meshes.parts.len())
        .filter(|&i| arm_meshes.parts[i].link >= 7)
        .collect();
    println!(
        "| scene kind | scenes | mesh-free pick poses | drawn | {} |",
        models
            .map(|m| format!("{} accepts", m.shape().as_str()))
            .join(" | ")
    );
    println!("|---|---|---|---|{}", "---|".repeat(models.len()));
    for kind in KINDS {
        let (mut poses, mut drawn) = (0usize, 0usize);
        let mut accepted = models.map(|_| 0usize);
        for s in 0..scenes {
            let scene = lab_scene(kind, 1000 + s);
            let obstacles = Obstacles::new(&scene);
            let mut rng = ChaCha8Rng::seed_from_u64(2000 + s);
            let mut found = 0;
            while found < poses_per_scene && drawn < 2_000_000 {
                drawn += 1;
                let q = random_q(&mut rng);
                let arm = forward_kinematics(&q);
                let frames = arm.franka_frames();
                let Some(mesh) = arm_meshes.clearance(&frames, &obstacles) else {
                    continue;
                };
                if mesh.distance <= 0.0 {
                    continue;
                }
                let hand_near = arm_meshes
                    .part_clearance(&frames, &obstacles, &hand_parts)
                    .is_some_and(|c| c.distance < NEAR);
                if !hand_near {
                    continue;
                }
                found += 1;
                for (m, model) in models.iter().enumerate() {
                    if arm_clearance(&arm, &obstacles, *model).is_some_and(|c| c.distance > 0.0) {
                        accepted[m] += 1;
                    }
                }
            }
            poses += found;
        }
        let shares: Vec<String> = accepted
            .iter()
            .map(|&a| format!("{a} ({:.1}%)", 100.0 * a as f64 / poses.max(1) as f64))
            .collect();
        println!(
            "| {kind} | {scenes} | {poses} | {drawn} | {} |",
            shares.join(" | ")
        );
    }
}

fn main() {
    let smoke = !std::env::args().any(|arg| arg == "--bench");
    let Some(dir) = mesh_dir() else {
        println!(
            "arm_volume: no collision meshes under web/dist/robot; run `bash scripts/dashboard-assets.sh` first"
        );
        return;
    };
    let meshes = load(&dir);
    let arm_meshes = LoadedMeshes::keep(ArmMeshes::new(&meshes, FINGER_TRAVEL).unwrap());
    println!("meshes: {}", dir.display());
    let (configs, per_link, scenes, poses) = if smoke {
        (5, 20, 1, 2)
    } else {
        (2000, 200, 20, 25)
    };
    println!(
        "\nContainment ({configs} random configurations, {per_link} surface points per link mesh, finger box corners, fingers open {FINGER_TRAVEL} m):\n"
    );
    containment(&meshes, arm_meshes, configs, per_link);
    println!(
        "\nAcceptance of mesh-free pick poses (hand within {NEAR} m of a box; {scenes} scenes per kind, {poses} poses per scene):\n"
    );
    acceptance(arm_meshes, scenes, poses);
}
