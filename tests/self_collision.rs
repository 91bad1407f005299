//! Self-collision and the floor in the core, for real: Franka's link frames agree with the
//! course's kinematics; a self-colliding start or goal is refused naming both links (the
//! hand folded onto link 5 among them); no unchecked link pair overlaps where the checked
//! ones accept, but the one the pair list names; the
//! motion check never passes through a self-collision; ordinary poses and the course pairs
//! are accepted; the floor is refused at start and goal, naming the link, and planned around.

use crate::common::SELF_COLLIDING;
use panda_planner::core::collision::self_capsules::{SELF_COLLISION_MARGIN, SELF_COLLISION_PAIRS};
use panda_planner::core::collision::{LinkModel, link_pair_clearance_in, self_clearance};
use panda_planner::core::planner::apf::{ApfParams, gradient_step, total_forces};
use panda_planner::core::planner::rrt::{RrtConnect, RrtParams};
use panda_planner::core::planner::{
    CheckedState, Hazard, PlanningProblem, ProblemError, Status, Termination,
};
use panda_planner::core::robot::link_frames::{
    FRANKA_LINK_COUNT, FRANKA_LINK_NAMES, HAND, link_frames,
};
use panda_planner::core::robot::{
    CONTROL_POINT_COUNT, DOF, HANDOUT_POSE, JointVector, RobotProfile, forward_kinematics,
};
use panda_planner::core::scene::{
    COURSE_PAIRS, Floor, MAX_FLOOR_HEIGHT, Scene, builtin_map, course_pair,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, FRAC_PI_8, PI};
use std::time::Duration;

fn random_configuration(rng: &mut ChaCha8Rng) -> JointVector {
    let limits = RobotProfile::panda().limits;
    JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]))
}

fn problem(
    scene: Scene,
    start: JointVector,
    goal: JointVector,
) -> Result<PlanningProblem, ProblemError> {
    PlanningProblem::new(
        RobotProfile::panda(),
        scene,
        LinkModel::CAPSULES,
        start,
        goal,
    )
}

/// A free configuration the tests move from.
const READY: [f64; 7] = [
    0.0,
    -FRAC_PI_4,
    0.0,
    -3.0 * FRAC_PI_4,
    0.0,
    FRAC_PI_2,
    FRAC_PI_4,
];

#[test]
fn franka_link_frames_follow_the_course_kinematics() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..200 {
        let q = random_configuration(&mut rng);
        let arm = forward_kinematics(&q);
        let frames = link_frames(&q);
        // Course joint centre i lies on joint i + 1's axis: Franka link i + 1's z axis.
        for i in 0..DOF {
            let offset = arm.points[i] - frames.origins[i + 1];
            let z = frames.rotations[i + 1].column(2);
            let off_axis = offset - z * z.dot(&offset);
            assert!(
                off_axis.norm() < 1e-9,
                "joint {} centre {} m off its axis",
                i + 1,
                off_axis.norm()
            );
        }
        // The same frames come from the course's forward kinematics without trigonometry.
        let derived = arm.franka_frames();
        for link in 0..frames.origins.len() {
            assert!(
                (derived.origins[link] - frames.origins[link]).norm() < 1e-12,
                "link {link}"
            );
            assert!(
                (derived.rotations[link] - frames.rotations[link]).norm() < 1e-12,
                "link {link}"
            );
        }
        // The hand turns with the course's end-effector frame, and Franka's TCP (0.1034 m out
        // of the hand) is the course's end effector (0.21 m past the flange's frame) to 0.4 mm.
        let (rotation, end_effector) = arm.end_effector();
        assert!((rotation - frames.rotations[HAND]).norm() < 1e-9);
        let tcp = frames.origins[HAND] + frames.rotations[HAND].column(2) * 0.1034;
        assert!(
            (tcp - end_effector).norm() < 5e-4,
            "{}",
            (tcp - end_effector).norm()
        );
    }
}

#[test]
fn a_self_colliding_start_or_goal_is_refused_naming_both_links() {
    let bad = JointVector::from(SELF_COLLIDING);
    let free = JointVector::from(READY);
    let clearance = self_clearance(&bad, SELF_COLLISION_MARGIN);
    assert!(clearance.distance < 0.0, "{clearance:?}");
    let (first, second) = clearance.names();
    for (field, start, goal) in [("start", bad, free), ("goal", free, bad)] {
        let err = problem(Scene::default(), start, goal).unwrap_err();
        match &err {
            ProblemError::SelfCollision {
                field: f,
                first: a,
                second: b,
                distance,
                ..
            } => {
                assert_eq!((*f, *a, *b), (field, first, second));
                assert!(*distance < 0.0);
            }
            other => panic!("{field}: expected a self-collision, got {other}"),
        }
        let message = err.to_string();
        assert!(
            message.starts_with(&format!(
                "{field} is in self-collision: Franka's capsules of {first} and {second} overlap by "
            )),
            "{message}"
        );
    }
}

/// Link pairs at least two apart in the chain that [`SELF_COLLISION_PAIRS`] leaves out.
fn unchecked_non_adjacent_pairs() -> impl Iterator<Item = (usize, usize)> {
    (0..FRANKA_LINK_COUNT)
        .flat_map(|a| (a + 2..FRANKA_LINK_COUNT).map(move |b| (a, b)))
        .filter(|pair| !SELF_COLLISION_PAIRS.contains(pair))
}

#[test]
fn no_unchecked_link_pair_overlaps_in_an_accepted_configuration_but_link1_and_link3() {
    // The pair list's claim (self_capsules.rs): in every configuration the checked pairs
    // accept, no other non-adjacent pair's bare capsules overlap, except link1 against
    // link3, whose capsules both wrap the joint-2 housing.
    let mut link1_link3_overlaps = 0;
    for profile in [RobotProfile::panda(), RobotProfile::fr3()] {
        let limits = &profile.limits;
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        for _ in 0..20_000 {
            let q =
                JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]));
            if self_clearance(&q, SELF_COLLISION_MARGIN).distance <= 0.0 {
                continue;
            }
            let frames = link_frames(&q);
            for (a, b) in unchecked_non_adjacent_pairs() {
                // Bare capsules: the robot's own model, no margin.
                let distance = link_pair_clearance_in(&frames, 0.0, (a, b));
                if (a, b) == (1, 3) {
                    link1_link3_overlaps += usize::from(distance <= 0.0);
                    continue;
                }
                assert!(
                    distance > 0.0,
                    "{}: unchecked {} and {} overlap by {:.4} m at {q:?}",
                    profile.name,
                    FRANKA_LINK_NAMES[a],
                    FRANKA_LINK_NAMES[b],
                    -distance
                );
            }
        }
    }
    // The one exception is real, which is why the claim names it.
    assert!(link1_link3_overlaps > 0);
}

#[test]
fn the_hand_folded_onto_link5_is_refused_naming_both() {
    // Joint 6 just above the Panda's lower limit: Franka's MoveIt pairs accept this pose,
    // yet the hand's bare capsule overlaps link 5's by about 4 cm.
    let folded = JointVector::from([2.037, 1.022, 0.356, -2.505, 2.456, -0.015, -1.034]);
    assert!(link_pair_clearance_in(&link_frames(&folded), 0.0, (5, HAND)) < -0.03);
    let err = problem(Scene::default(), JointVector::from(READY), folded).unwrap_err();
    assert!(
        err.to_string().starts_with(
            "goal is in self-collision: Franka's capsules of link5 and hand overlap by "
        ),
        "{err}"
    );
}

#[test]
fn ordinary_poses_and_every_course_pair_are_clear_of_self_collision() {
    let ordinary = [
        READY,
        HANDOUT_POSE,
        [0.0, -FRAC_PI_8, 0.0, -FRAC_PI_4, 0.0, PI, -FRAC_PI_4],
    ];
    for q in ordinary {
        let c = self_clearance(&JointVector::from(q), SELF_COLLISION_MARGIN);
        assert!(c.distance > 0.0, "{q:?}: {c:?}");
    }
    for pair in &COURSE_PAIRS {
        for q in [pair.start, pair.goal] {
            let c = self_clearance(&JointVector::from(q), SELF_COLLISION_MARGIN);
            assert!(c.distance > 0.0, "{}: {c:?}", pair.name);
        }
    }
}

/// Whether every configuration along the straight motion, at steps of at most 1e-4 rad per
/// joint (well under a millimetre of capsule motion), is clear of self-collision.
fn densely_free(from: &JointVector, to: &JointVector) -> bool {
    let steps = ((to - from).amax() / 1e-4).ceil().max(1.0) as usize;
    (0..=steps).all(|k| {
        let q = from + (to - from) * (k as f64 / steps as f64);
        self_clearance(&q, SELF_COLLISION_MARGIN).distance > 0.0
    })
}

/// An accepted motion is free when re-checked densely, and the end state's self-clearance
/// is the measured one or a lower bound on it.
fn assert_accepted_soundly(from: &JointVector, to: &JointVector, end: &CheckedState) {
    assert!(densely_free(from, to), "accepted {from:?} -> {to:?}");
    let measured = self_clearance(to, SELF_COLLISION_MARGIN).distance;
    assert!(end.self_clearance.distance <= measured + 1e-12);
}

#[test]
fn the_motion_check_never_passes_through_a_self_collision() {
    let problem = problem(Scene::default(), READY.into(), READY.into()).unwrap();
    let checker = problem.checker();
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let (mut accepted, mut refused) = (0, 0);
    for _ in 0..10_000 {
        if accepted >= 25 && refused >= 25 {
            break;
        }
        let from = checker.check_state(&random_configuration(&mut rng));
        if !from.is_free() {
            continue;
        }
        let to = random_configuration(&mut rng);
        match checker.check_motion(&from, &to) {
            Ok(end) => {
                assert_accepted_soundly(&from.q, &to, &end);
                accepted += 1;
            }
            Err(blocked) => {
                let Hazard::SelfCollision(c) = blocked.contact else {
                    panic!(
                        "only the arm itself is in this scene: {:?}",
                        blocked.contact
                    );
                };
                assert!(c.distance <= 0.0);
                assert!(self_clearance(&blocked.q, SELF_COLLISION_MARGIN).distance <= 0.0);
                refused += 1;
            }
        }
    }
    assert!(
        accepted >= 25 && refused >= 25,
        "{accepted} accepted, {refused} refused"
    );
}

#[test]
fn chained_motion_checks_carry_sound_bounds_from_one_motion_to_the_next() {
    let problem = problem(Scene::default(), READY.into(), READY.into()).unwrap();
    let checker = problem.checker();
    let limits = RobotProfile::panda().limits;
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    // A walk of short motions like the potential field's, each starting from the state the
    // last accepted one returned, so each check starts from carried per-pair bounds.
    let mut state = checker.check_state(&READY.into());
    let (mut accepted, mut refused) = (0, 0);
    for _ in 0..600 {
        let mut to = state.q + JointVector::from_fn(|_, _| rng.random_range(-0.3..=0.3));
        limits.clamp(&mut to);
        match checker.check_motion(&state, &to) {
            Ok(end) => {
                assert_accepted_soundly(&state.q, &to, &end);
                state = end;
                accepted += 1;
            }
            Err(blocked) => {
                assert!(self_clearance(&blocked.q, SELF_COLLISION_MARGIN).distance <= 0.0);
                refused += 1;
            }
        }
    }
    assert!(
        accepted >= 300 && refused >= 10,
        "{accepted} accepted, {refused} refused"
    );
}

#[test]
fn a_start_or_goal_below_the_floor_is_refused_naming_the_link() {
    // The map2 course pair starts with the end effector 1.5 cm above the base plane.
    let pair = COURSE_PAIRS.iter().find(|p| p.name == "map2-demo").unwrap();
    let scene = builtin_map("map2").unwrap().scene();
    let floorless = PlanningProblem::new(
        RobotProfile::panda(),
        scene.clone(),
        LinkModel::SEGMENTS,
        pair.start.into(),
        pair.goal.into(),
    );
    assert!(floorless.is_ok(), "the floor is off by default");
    let err = PlanningProblem::new(
        RobotProfile::panda(),
        scene.with_floor(Some(Floor::COURSE)),
        LinkModel::SEGMENTS,
        pair.start.into(),
        pair.goal.into(),
    )
    .unwrap_err();
    let ProblemError::BelowFloor {
        field,
        link,
        height,
        depth,
    } = &err
    else {
        panic!("expected the floor, got {err}");
    };
    assert_eq!((*field, *height), ("start", 0.05));
    assert!(
        link.contains("end_effector") || link.contains("hand"),
        "{link}"
    );
    assert!(*depth > 0.0 && *depth < 0.05, "{depth}");
    assert!(
        err.to_string()
            .starts_with("start is below the floor: link "),
        "{err}"
    );
}

#[test]
fn planning_goes_around_the_floor_where_the_straight_motion_dips_below_it() {
    let floor = Floor::new(MAX_FLOOR_HEIGHT).unwrap();
    let scene = Scene::default().with_floor(Some(floor));
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let mut planned = 0;
    for _ in 0..20_000 {
        if planned == 3 {
            break;
        }
        let (start, goal) = (
            random_configuration(&mut rng),
            random_configuration(&mut rng),
        );
        let Ok(problem) = problem(scene.clone(), start, goal) else {
            continue;
        };
        let checker = problem.checker();
        let blocked = checker.check_motion(&checker.check_state(&start), &goal);
        if !matches!(blocked, Err(b) if matches!(b.contact, Hazard::Floor(_))) {
            continue;
        }
        let outcome = RrtConnect::new(RrtParams::default()).unwrap().solve(
            &problem,
            1,
            &Termination::with_timeout(Duration::from_secs(10)),
        );
        assert_eq!(
            outcome.status,
            Status::Reached,
            "{}",
            outcome.summary(problem.checker().obstacles())
        );
        let mut state = checker.check_state(&outcome.path[0]);
        for q in &outcome.path[1..] {
            state = checker.check_motion(&state, q).expect("every edge is free");
            let arm = forward_kinematics(q);
            assert!(arm.points[1..].iter().all(|p| p.z > floor.height()));
        }
        planned += 1;
    }
    assert_eq!(
        planned, 3,
        "found three start/goal pairs whose straight motion dips below the floor"
    );
}

#[test]
fn the_potential_field_pushes_the_arm_up_off_a_floor_it_nears() {
    // The map2 demo start holds the end effector 1.5 cm above z = 0: a floor there is within
    // the field's influence distance, and repels like a box top.
    let pair = course_pair("map2-demo").unwrap();
    let floor = Floor::new(0.0).unwrap();
    let problem = PlanningProblem::new(
        RobotProfile::panda(),
        Scene::default().with_floor(Some(floor)),
        LinkModel::SEGMENTS,
        pair.start.into(),
        pair.goal.into(),
    )
    .unwrap();
    let checker = problem.checker();
    let goal_points = forward_kinematics(&problem.goal()).points;
    let params = ApfParams::default();
    let state = checker.check_state(&problem.start());
    let lowest = (0..CONTROL_POINT_COUNT)
        .min_by(|&a, &b| state.arm.points[a].z.total_cmp(&state.arm.points[b].z))
        .unwrap();
    let forces = |floor| {
        total_forces(
            &state.arm,
            &goal_points,
            checker.obstacles(),
            floor,
            &params,
        )
    };
    let push = forces(Some(floor))[lowest] - forces(None)[lowest];
    assert!(push.z > 0.0 && push.x == 0.0 && push.y == 0.0, "{push}");
    let step = |floor| {
        let next = gradient_step(
            &state,
            &goal_points,
            checker.obstacles(),
            floor,
            &params,
            &problem.robot().limits,
        );
        forward_kinematics(&next).points[lowest].z
    };
    assert!(
        step(Some(floor)) > step(None),
        "the step with the floor leaves point {lowest} higher"
    );
}
