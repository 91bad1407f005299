//! The sphere model (`core` `collision::link_spheres`) against the Panda's collision meshes:
//! it contains them, link by link and wherever the arm is, with no tolerance. Skipped,
//! saying so, when `scripts/dashboard-assets.sh` has not installed the meshes under
//! `web/dist/robot/`.

use nalgebra::Vector3;
use panda_planner::core::collision::arm_meshes::{ArmMeshes, FINGER_TRAVEL};
use panda_planner::core::collision::link_box::ArmVolumes;
use panda_planner::core::collision::link_spheres::{
    SPHERE_COUNT, sphere_link, sphere_offset, sphere_radius,
};
use panda_planner::core::collision::stl::{Triangle, parse_stl};
use panda_planner::core::collision::{LinkModel, LinkShape};
use panda_planner::core::robot::link_frames::{FRANKA_LINK_COUNT, FRANKA_LINK_NAMES, HAND};
use panda_planner::core::robot::{JointVector, RobotProfile, forward_kinematics};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

/// The triangles are split as `scripts/fit-arm-spheres.py` splits them before the fit.
const MAX_EDGE: f64 = 0.02;

fn meshes() -> Option<[Vec<Triangle>; FRANKA_LINK_COUNT]> {
    let robot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("web/dist/robot");
    let Some(version) = std::fs::read_dir(&robot)
        .ok()
        .and_then(|d| d.flatten().map(|e| e.path()).max())
    else {
        eprintln!(
            "skipped: no meshes under {}; run `bash scripts/dashboard-assets.sh`",
            robot.display()
        );
        return None;
    };
    let dir = version.join("robots/panda_description/meshes/collision");
    Some(std::array::from_fn(|link| {
        let bytes = std::fs::read(dir.join(format!("{}.stl", FRANKA_LINK_NAMES[link]))).unwrap();
        parse_stl(&bytes).unwrap()
    }))
}

/// Splits the longest edge at its midpoint until no edge is longer than [`MAX_EDGE`].
fn split(triangle: Triangle, out: &mut Vec<Triangle>) {
    let edges: Vec<f64> = (0..3)
        .map(|i| (triangle[(i + 1) % 3] - triangle[i]).norm())
        .collect();
    let i = (0..3).fold(0, |best, k| if edges[k] > edges[best] { k } else { best });
    if edges[i] <= MAX_EDGE {
        out.push(triangle);
        return;
    }
    let (a, b, c) = (triangle[i], triangle[(i + 1) % 3], triangle[(i + 2) % 3]);
    let m = (a + b) / 2.0;
    split([a, m, c], out);
    split([m, b, c], out);
}

/// Whether one sphere of `link` holds all of `points` (given in the link's frame).
fn one_sphere_holds(link: usize, points: &[Vector3<f64>]) -> bool {
    (0..SPHERE_COUNT)
        .filter(|&i| sphere_link(i) == link)
        .any(|i| {
            points
                .iter()
                .all(|p| (p - sphere_offset(i)).norm() <= sphere_radius(i))
        })
}

#[test]
fn every_mesh_triangle_lies_inside_one_sphere_of_its_link() {
    let Some(meshes) = meshes() else { return };
    let mut checked = 0;
    for (link, triangles) in meshes.iter().enumerate() {
        let mut pieces = Vec::new();
        triangles.iter().for_each(|t| split(*t, &mut pieces));
        for piece in &pieces {
            // A sphere is convex: holding the three corners, it holds the whole triangle.
            assert!(
                one_sphere_holds(link, piece),
                "{}: triangle {piece:?} sticks out of every sphere",
                FRANKA_LINK_NAMES[link]
            );
        }
        checked += pieces.len();
    }
    assert!(checked > 5000, "{checked} triangles");
}

#[test]
fn finger_surface_points_lie_inside_the_hands_spheres_at_any_opening() {
    let Some(meshes) = meshes() else { return };
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    for _ in 0..100 {
        let opening = rng.random_range(0.0..=FINGER_TRAVEL);
        let arm = ArmMeshes::new(&meshes, opening).unwrap();
        for part in arm.parts.iter().filter(|p| p.name.contains("finger")) {
            assert_eq!(part.link, HAND);
            // The corners go x, then y, then z fastest: corner 0 and its three neighbours
            // span the box; fixing one coordinate at 0 or 1 puts the point on a face.
            let [o, x, y, z] = [0, 1, 2, 4].map(|k| part.vertices[k]);
            for _ in 0..20 {
                let mut t: [f64; 3] = [rng.random(), rng.random(), rng.random()];
                t[rng.random_range(0..3)] = f64::from(u8::from(rng.random::<bool>()));
                let point = o + (x - o) * t[0] + (y - o) * t[1] + (z - o) * t[2];
                assert!(
                    one_sphere_holds(HAND, &[point]),
                    "{} at opening {opening}: {point:?}",
                    part.name
                );
            }
        }
    }
}

#[test]
fn mesh_surface_points_at_random_configurations_are_inside_the_placed_spheres() {
    let Some(meshes) = meshes() else { return };
    let limits = RobotProfile::panda().limits;
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let model = LinkModel::new(LinkShape::Spheres, 0.0).unwrap();
    for _ in 0..200 {
        let q = JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]));
        let arm = forward_kinematics(&q);
        let frames = arm.franka_frames();
        let volumes: Vec<_> = ArmVolumes::new(&arm, model).collect();
        assert_eq!(volumes.len(), SPHERE_COUNT);
        for (link, triangles) in meshes.iter().enumerate() {
            for _ in 0..50 {
                let t = &triangles[rng.random_range(0..triangles.len())];
                let (mut u, mut v): (f64, f64) = (rng.random(), rng.random());
                if u + v > 1.0 {
                    (u, v) = (1.0 - u, 1.0 - v);
                }
                let point = frames.to_base(link, &(t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v));
                let excess = volumes
                    .iter()
                    .map(|s| (point - s.a).norm() - s.radius)
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    excess <= 1e-9,
                    "{}: {excess} m outside at {q:?}",
                    FRANKA_LINK_NAMES[link]
                );
            }
        }
    }
}
