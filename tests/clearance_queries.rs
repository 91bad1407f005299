//! The clearance and field queries give exactly the brute-force answers, with and without
//! the broad phase, on random scenes of 1 to 1000 boxes and both link models.

use nalgebra::Vector3;
use panda_planner::core::collision::arm_boxes::{
    arm_clearance_broad_phase, arm_clearance_exhaustive,
};
use panda_planner::core::collision::segment_obstacle::segment_distance;
use panda_planner::core::collision::{ArmPart, Clearance, LinkModel, LinkShape, Obstacles};
use panda_planner::core::planner::apf::{ApfParams, total_forces};
use panda_planner::core::robot::{ArmState, JointVector, LINKS, RobotProfile, forward_kinematics};
use panda_planner::core::scene::{BoxObstacle, Scene};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Boxes of 1 to 30 cm scattered around the arm, some of them touching or overlapping it.
fn random_scene(rng: &mut ChaCha8Rng, count: usize) -> Scene {
    let boxes = (0..count)
        .map(|_| {
            let centre = Vector3::new(
                rng.random_range(-0.9..0.9),
                rng.random_range(-0.9..0.9),
                rng.random_range(-0.3..1.2),
            );
            let half = Vector3::new(
                rng.random_range(0.005..0.15),
                rng.random_range(0.005..0.15),
                rng.random_range(0.005..0.15),
            );
            let (min, max) = (centre - half, centre + half);
            BoxObstacle::from_bounds([min.x, min.y, min.z, max.x, max.y, max.z]).unwrap()
        })
        .collect();
    Scene::new(boxes)
}

fn random_configuration(rng: &mut ChaCha8Rng) -> JointVector {
    let limits = RobotProfile::panda().limits;
    JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]))
}

/// Every link against every box measured, the smallest clearance first, ties to the lower
/// link and then the lower box.
fn reference_clearance(
    arm: &ArmState,
    obstacles: &Obstacles,
    model: LinkModel,
) -> Option<Clearance> {
    let mut all = Vec::new();
    for (link, segment) in LINKS.iter().enumerate() {
        let (a, b) = (&arm.points[segment.from], &arm.points[segment.to]);
        for (obstacle, shape) in obstacles.shapes.iter().enumerate() {
            all.push(Clearance {
                distance: segment_distance(a, b, shape) - model.radius(link),
                part: ArmPart::Link(link),
                obstacle,
            });
        }
    }
    all.into_iter().min_by(|x, y| {
        (x.distance, x.part, x.obstacle)
            .partial_cmp(&(y.distance, y.part, y.obstacle))
            .unwrap()
    })
}

fn models() -> [LinkModel; 3] {
    [
        LinkModel::SEGMENTS,
        LinkModel::CAPSULES,
        LinkModel::new(LinkShape::Segments, 0.03).unwrap(),
    ]
}

#[test]
fn clearance_equals_the_brute_force_answer_with_and_without_the_broad_phase() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut contacts = 0;
    for count in [0, 1, 2, 5, 8, 40, 200, 1000] {
        let scene = random_scene(&mut rng, count);
        let obstacles = Obstacles::with_broad_phase(&scene, true);
        let broad_phase = obstacles.broad_phase().unwrap();
        let configurations = if count >= 200 { 60 } else { 300 };
        for _ in 0..configurations {
            let arm = forward_kinematics(&random_configuration(&mut rng));
            for model in models() {
                let expected = reference_clearance(&arm, &obstacles, model);
                assert_eq!(
                    arm_clearance_exhaustive(&arm, &obstacles, model),
                    expected,
                    "{count} boxes, {model:?}"
                );
                assert_eq!(
                    arm_clearance_broad_phase(&arm, &obstacles, broad_phase, model),
                    expected,
                    "{count} boxes, {model:?}"
                );
                contacts += usize::from(expected.is_some_and(|c| c.distance <= 0.0));
            }
        }
    }
    assert!(
        contacts > 100,
        "the scenes should put the arm in contact often, got {contacts}"
    );
}

#[test]
fn ties_go_to_the_lower_link_and_box_with_and_without_the_broad_phase() {
    // Ten copies of one box: every copy is equally near, so the first must be reported.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let scene = Scene::new(vec![
        BoxObstacle::from_bounds([
            0.3, -0.1, 0.3, 0.5, 0.1, 0.5
        ])
        .unwrap();
        10
    ]);
    let obstacles = Obstacles::with_broad_phase(&scene, true);
    for _ in 0..200 {
        let arm = forward_kinematics(&random_configuration(&mut rng));
        let expected = reference_clearance(&arm, &obstacles, LinkModel::CAPSULES);
        assert_eq!(expected.map(|c| c.obstacle), Some(0));
        assert_eq!(
            arm_clearance_exhaustive(&arm, &obstacles, LinkModel::CAPSULES),
            expected
        );
        let broad_phase = obstacles.broad_phase().unwrap();
        assert_eq!(
            arm_clearance_broad_phase(&arm, &obstacles, broad_phase, LinkModel::CAPSULES),
            expected
        );
    }
}

#[test]
fn the_repulsive_field_is_the_same_with_and_without_the_broad_phase() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let params = ApfParams {
        influence_distance: 0.15,
        ..ApfParams::default()
    };
    let mut pushed = 0;
    for count in [8, 60, 1000] {
        let scene = random_scene(&mut rng, count);
        let (with, without) = (
            Obstacles::with_broad_phase(&scene, true),
            Obstacles::with_broad_phase(&scene, false),
        );
        for _ in 0..200 {
            let q = random_configuration(&mut rng);
            let arm = forward_kinematics(&q);
            let goal_points = forward_kinematics(&random_configuration(&mut rng)).points;
            let field = total_forces(&arm, &goal_points, &with, None, &params);
            let attraction_only = total_forces(
                &arm,
                &goal_points,
                &Obstacles::new(&Scene::default()),
                None,
                &params,
            );
            assert_eq!(
                field,
                total_forces(&arm, &goal_points, &without, None, &params),
                "{count} boxes at {q}"
            );
            pushed += usize::from(field != attraction_only);
        }
    }
    assert!(
        pushed > 50,
        "boxes should repel the arm in many configurations, got {pushed}"
    );
}
