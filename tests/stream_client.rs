//! The robot client's library parts for real: plans read back and checked, playback into
//! the simulated Panda, the stop from any point of a motion, and broken trajectories meeting
//! the robot's rules (the Panda's, and the FR3's on a simulated FR3).

use crate::common::{
    GOAL, START, VIA, assert_within_robot_limits, distance_to_polyline, panda_with, plan_through,
};
use panda_planner::api::PlanStatus;
use panda_planner::api::trajectory::TrajectoryReport;
use panda_planner::api::{PlanResponse, RequestLimits, parse_plan_request, plan_job};
use panda_planner::core::pipeline;
use panda_planner::core::planner::{Status, Termination};
use panda_planner::core::robot::{JointVector, RobotProfile};
use panda_planner_client::backend::{Command, Cycle, MotionMonitor, SimulatedPanda};
use panda_planner_client::fetch::read_plan_file;
use panda_planner_client::plan::ReceivedPlan;
use panda_planner_client::plan::{PlanError, StreamPlan};
use panda_planner_client::playback::{Ending, Playback};
use panda_planner_client::report::Outcome;
use panda_planner_client::sink::{CommandLog, LogFormat};
use panda_planner_client::stream::{START_TOLERANCE, StreamOptions, stream};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

fn good_plan() -> StreamPlan {
    StreamPlan::new(&plan_through(
        &[START, VIA, GOAL],
        &RobotProfile::panda().limits,
    ))
    .unwrap()
}

/// Two configurations inside the FR3's joint ranges (joint 6 above 0.8521).
const FR3_START: [f64; 7] = [-0.5, 0.2, 0.3, -2.0, 0.1, 1.8, 0.5];
const FR3_GOAL: [f64; 7] = [0.6, -0.3, -0.4, -1.5, 0.3, 2.4, -0.3];

fn positions(log: &CommandLog) -> Vec<JointVector> {
    log.commands().iter().map(|c| c.position).collect()
}

#[test]
fn a_plan_streams_to_the_sim_and_reaches_the_goal() {
    let plan = good_plan();
    let limits = RobotProfile::panda().limits;
    let mut sim = SimulatedPanda::new(RobotProfile::panda(), plan.start());
    let mut log = CommandLog::default();
    let stop = Arc::new(AtomicBool::new(false));
    let report = stream(
        &plan,
        &mut sim,
        stop,
        &StreamOptions::default(),
        &mut log,
        &mut |_| {},
    );
    assert_eq!(report.outcome, Outcome::Reached, "{}", report.message);
    assert_eq!(report.commands_sent as usize, plan.setpoints.len());
    assert!(report.final_error.unwrap() < 1e-12);
    let sent = positions(&log);
    assert_within_robot_limits("streamed plan", &sent, &limits);
    assert_eq!(sent[sent.len() - 1], plan.goal());
    assert!(log.commands().last().unwrap().finished);
}

/// Streams `plan` into a simulated `profile` robot whose last command was `commanded`.
fn stream_from(
    plan: &StreamPlan,
    profile: RobotProfile,
    commanded: JointVector,
) -> (panda_planner_client::report::StreamReport, CommandLog) {
    let mut sim = SimulatedPanda::new(profile, commanded);
    let mut log = CommandLog::default();
    let stop = Arc::new(AtomicBool::new(false));
    let report = stream(
        plan,
        &mut sim,
        stop,
        &StreamOptions::default(),
        &mut log,
        &mut |_| {},
    );
    (report, log)
}

#[test]
fn a_plan_starting_exactly_at_the_commanded_position_streams_without_an_approach() {
    let plan = good_plan();
    let (report, log) = stream_from(&plan, RobotProfile::panda(), plan.start());
    assert_eq!(report.outcome, Outcome::Reached, "{}", report.message);
    assert_eq!(report.commands_sent as usize, plan.setpoints.len());
    assert_eq!(positions(&log)[0], plan.start());
}

#[test]
fn a_start_within_the_tolerance_begins_exactly_at_the_commanded_position() {
    let plan = good_plan();
    let limits = RobotProfile::panda().limits;
    let mut commanded = plan.start();
    commanded[2] += 0.5 * START_TOLERANCE;
    commanded[5] -= 0.9 * START_TOLERANCE;
    let (report, log) = stream_from(&plan, RobotProfile::panda(), commanded);
    assert_eq!(report.outcome, Outcome::Reached, "{}", report.message);
    let sent = positions(&log);
    assert_eq!(
        sent[0], commanded,
        "the first command is the commanded position, bit for bit"
    );
    assert!(report.commands_sent as usize > plan.setpoints.len());
    assert_within_robot_limits("approach", &sent, &limits);
}

#[test]
fn a_start_offset_of_1e_3_rad_is_refused_naming_the_joint_and_the_difference() {
    let plan = good_plan();
    let mut commanded = plan.start();
    commanded[4] -= 1e-3;
    let (report, log) = stream_from(&plan, RobotProfile::panda(), commanded);
    assert_eq!(report.outcome, Outcome::Refused);
    assert!(
        report
            .message
            .contains("joint 5 is 0.001000 rad from the trajectory's start"),
        "{}",
        report.message
    );
    assert!(
        report.message.contains("tolerance of 0.00005 rad"),
        "{}",
        report.message
    );
    assert!(log.commands().is_empty());
}

#[test]
fn a_plan_made_for_another_profile_is_refused_before_anything_moves() {
    let mut plan = good_plan();
    plan.robot = "fr3".into();
    let (report, log) = stream_from(&plan, RobotProfile::panda(), plan.start());
    assert_eq!(report.outcome, Outcome::Refused);
    assert!(
        report
            .message
            .contains("the plan was made for the fr3 profile but the robot is panda"),
        "{}",
        report.message
    );
    assert!(log.commands().is_empty());
    let fr3 = StreamPlan::new(&plan_through(
        &[FR3_START, FR3_GOAL],
        &RobotProfile::fr3().limits,
    ))
    .unwrap();
    assert_eq!(
        fr3.robot, "panda",
        "a plan that does not say is the Panda's"
    );
    let mut fr3 = fr3;
    fr3.robot = "fr3".into();
    let (report, log) = stream_from(&fr3, RobotProfile::fr3(), fr3.start());
    assert_eq!(report.outcome, Outcome::Reached, "{}", report.message);
    assert_within_robot_limits("fr3 plan", &positions(&log), &RobotProfile::fr3().limits);
}

/// Plays `plan` cycle by cycle, raising the stop flag before cycle `stop_at`.
fn play_and_stop(plan: &StreamPlan, stop_at: usize) -> (Vec<Command>, Ending) {
    let stop = Arc::new(AtomicBool::new(false));
    let limits = RobotProfile::panda().limits;
    let mut playback = Playback::new(plan, plan.start(), &limits, Arc::clone(&stop));
    let mut commands = Vec::new();
    for cycle in 0.. {
        if cycle == stop_at {
            stop.store(true, Ordering::Relaxed);
        }
        let command = playback.next(&Cycle {
            measured: plan.start(),
            ticks: u64::from(cycle > 0),
        });
        commands.push(command);
        if command.finished {
            break;
        }
    }
    (commands, playback.ending())
}

#[test]
fn a_stop_from_any_point_comes_to_rest_on_the_path_within_the_limits() {
    let plan = good_plan();
    let limits = RobotProfile::panda().limits;
    let total = plan.setpoints.len();
    for stop_at in (1..total - 1).step_by(13) {
        let (commands, ending) = play_and_stop(&plan, stop_at);
        assert_eq!(ending, Ending::Stopped, "stop at {stop_at}");
        let sent: Vec<JointVector> = commands.iter().map(|c| c.position).collect();
        let label = format!("stop at {stop_at}");
        assert_within_robot_limits(&label, &sent, &limits);
        let mut monitor = MotionMonitor::new(limits, plan.start());
        sent.iter()
            .try_for_each(|q| monitor.command(q))
            .and_then(|()| monitor.finish())
            .unwrap();
        for (k, q) in sent.iter().enumerate() {
            let off = distance_to_polyline(q, &plan.waypoints);
            assert!(off < 1e-9, "{label}: command {k} is {off} rad off the path");
        }
        assert!(
            commands.len() < total + 2,
            "{label}: the stop took longer than the motion"
        );
    }
}

#[test]
fn a_stop_in_the_middle_stops_short_of_the_goal() {
    let plan = good_plan();
    let (commands, _) = play_and_stop(&plan, plan.setpoints.len() / 3);
    let last = commands.last().unwrap().position;
    assert!((last - plan.goal()).norm() > 0.1);
}

/// Streams a plan timed under wrong limits into the simulator and returns the robot's
/// error names.
fn sim_errors(plan: &StreamPlan, preflight: bool) -> (Outcome, Vec<String>, u64) {
    let mut sim = SimulatedPanda::new(RobotProfile::panda(), plan.start());
    let mut log = CommandLog::default();
    let options = StreamOptions {
        preflight,
        ..StreamOptions::default()
    };
    let stop = Arc::new(AtomicBool::new(false));
    let report = stream(plan, &mut sim, stop, &options, &mut log, &mut |_| {});
    (report.outcome, report.robot_errors, report.commands_sent)
}

#[test]
fn broken_trajectories_fail_in_the_sim_with_the_robots_error_names() {
    let cases = [
        (
            "jerk",
            3.0,
            "joint_motion_generator_acceleration_discontinuity",
        ),
        (
            "acceleration",
            2.0,
            "joint_motion_generator_velocity_discontinuity",
        ),
        (
            "velocity",
            1.5,
            "joint_motion_generator_velocity_limits_violation",
        ),
    ];
    for (kind, factor, name) in cases {
        let broken = StreamPlan::new(&plan_through(
            &[START, VIA, GOAL],
            &panda_with(kind, factor),
        ))
        .unwrap();
        let (outcome, errors, sent) = sim_errors(&broken, false);
        assert_eq!(
            (outcome, errors),
            (Outcome::RobotError, vec![name.to_string()]),
            "{kind} x{factor}"
        );
        assert!(sent > 0);
        let (outcome, errors, sent) = sim_errors(&broken, true);
        assert_eq!(
            (outcome, errors, sent),
            (Outcome::Refused, vec![name.to_string()], 0),
            "preflight, {kind}"
        );
    }
}

/// A goal inside the FR3's ranges reached mostly by joint 2 (1.4 rad, the others at most
/// 0.2 rad): timed for the Panda, joint 2 cruises near the Panda's 2.175 rad/s, beyond the
/// FR3's 1.0, while every acceleration and jerk stays within the FR3's (joint 2's 7.5 rad/s²
/// and 3750 rad/s³ against 10 and 5000).
const FR3_SHOULDER_GOAL: [f64; 7] = [-0.3, -1.2, 0.4, -1.8, 0.2, 2.0, 0.6];

#[test]
fn the_sim_enforces_the_fr3_limits_on_a_panda_timed_plan_labelled_fr3() {
    let fr3 = RobotProfile::fr3();
    let mut too_fast = StreamPlan::new(&plan_through(
        &[FR3_START, FR3_SHOULDER_GOAL],
        &RobotProfile::panda().limits,
    ))
    .unwrap();
    too_fast.robot = "fr3".into();
    // The first command whose backward-difference velocity on joint 2 is beyond the FR3's.
    let first_too_fast = too_fast
        .setpoints
        .windows(2)
        .position(|w| (w[1].position[1] - w[0].position[1]).abs() / 0.001 > fr3.limits.velocity[1])
        .expect("the Panda timing moves joint 2 faster than the FR3 may")
        + 1;
    let (report, log) = stream_from(&too_fast, fr3.clone(), too_fast.start());
    assert_eq!(
        (report.outcome, report.robot_errors.clone()),
        (
            Outcome::RobotError,
            vec!["joint_motion_generator_velocity_limits_violation".to_string()]
        ),
        "{}",
        report.message
    );
    assert!(
        report
            .message
            .contains(&format!("command {first_too_fast}, joint 2: velocity "))
            && report.message.contains("beyond the limit 1)"),
        "{}",
        report.message
    );
    assert!(
        (report.commands_sent as usize) < too_fast.setpoints.len(),
        "{} of {} commands sent",
        report.commands_sent,
        too_fast.setpoints.len()
    );
    let stopped_at = report.final_error.unwrap();
    assert!(
        stopped_at > 1.0,
        "the arm stopped {stopped_at} rad from the goal"
    );
    assert_ne!(positions(&log).last(), Some(&too_fast.goal()));
    // The preflight refuses it before anything moves.
    let mut sim = SimulatedPanda::new(fr3.clone(), too_fast.start());
    let options = StreamOptions {
        preflight: true,
        ..StreamOptions::default()
    };
    let mut log = CommandLog::default();
    let stop = Arc::new(AtomicBool::new(false));
    let refused = stream(&too_fast, &mut sim, stop, &options, &mut log, &mut |_| {});
    assert_eq!(
        (refused.outcome, refused.robot_errors, refused.commands_sent),
        (
            Outcome::Refused,
            vec!["joint_motion_generator_velocity_limits_violation".to_string()],
            0
        ),
        "{}",
        refused.message
    );

    // The same motion timed for the FR3 streams to the goal within every FR3 limit.
    let mut timed =
        StreamPlan::new(&plan_through(&[FR3_START, FR3_SHOULDER_GOAL], &fr3.limits)).unwrap();
    timed.robot = "fr3".into();
    assert!(timed.setpoints.len() > too_fast.setpoints.len());
    let (report, log) = stream_from(&timed, fr3.clone(), timed.start());
    assert_eq!(report.outcome, Outcome::Reached, "{}", report.message);
    assert_eq!(report.commands_sent as usize, timed.setpoints.len());
    let sent = positions(&log);
    assert_within_robot_limits("fr3-timed plan", &sent, &fr3.limits);
    assert_eq!(sent.last(), Some(&timed.goal()));
}

/// A change that breaks a plan's trajectory.
type Spoil = dyn Fn(&mut TrajectoryReport);

/// The detail `StreamPlan::new` refuses `plan` with after `spoil` changed its trajectory.
fn refusal(spoil: impl Fn(&mut TrajectoryReport)) -> String {
    let mut plan = plan_through(&[START, VIA, GOAL], &RobotProfile::panda().limits);
    spoil(plan.trajectory.as_mut().unwrap());
    match StreamPlan::new(&plan) {
        Err(PlanError::Trajectory(detail)) => detail,
        other => panic!("not refused for its trajectory: {other:?}"),
    }
}

/// In process, the service's pipeline and answer and the client's evaluation: a seeded
/// map3 plan answered in the default (sample-free) form, read back by the client and streamed
/// into the simulator, sends bit for bit the 1 ms commands the final check ran over.
#[test]
fn the_streamed_commands_are_bit_for_bit_the_ones_the_final_check_approved() {
    let pair = panda_planner::core::scene::COURSE_PAIRS
        .iter()
        .find(|p| p.map == "map3")
        .unwrap();
    let body = serde_json::json!({"map": "map3", "start": pair.start, "goal": pair.goal});
    let request = parse_plan_request(body.to_string().as_bytes()).unwrap();
    let job = plan_job(request, &RequestLimits::default()).unwrap();
    let result = pipeline::run(&job, &Termination::with_timeout(job.timeout), 1000);
    assert_eq!(result.status, Status::Reached, "{}", result.message);
    let check = &result.final_check.as_ref().unwrap().check;
    assert!(check.passed());
    let approved: Vec<JointVector> = result
        .trajectory
        .as_ref()
        .unwrap()
        .trajectory
        .samples(0.001)
        .map(|s| s.position)
        .collect();
    assert_eq!(approved.len(), check.samples);

    let answer = serde_json::to_string(&PlanResponse::new(&job, &result)).unwrap();
    let received: ReceivedPlan = serde_json::from_str(&answer).unwrap();
    assert!(received.trajectory.as_ref().unwrap().samples.is_none());
    let plan = StreamPlan::new(&received).unwrap();
    let (report, log) = stream_from(&plan, RobotProfile::panda(), plan.start());
    assert_eq!(report.outcome, Outcome::Reached, "{}", report.message);
    let sent = positions(&log);
    assert_eq!(sent.len(), approved.len());
    if let Some(k) = (0..sent.len()).find(|&k| sent[k] != approved[k]) {
        panic!(
            "command {k}: {:?} sent, {:?} approved",
            sent[k], approved[k]
        );
    }
}

#[test]
fn segments_that_do_not_define_a_motion_are_refused_naming_the_field() {
    let cases: [(&str, Box<Spoil>); 6] = [
        (
            "trajectory.segments: 1 for 3 waypoints, expected one per consecutive pair",
            Box::new(|t| {
                t.segments.pop();
            }),
        ),
        (
            "trajectory.segments: 0 for 3 waypoints",
            Box::new(|t| t.segments.clear()),
        ),
        (
            "trajectory.segments[1].phases[2]: duration NaN and jerk",
            Box::new(|t| t.segments[1].phases[2].duration = f64::NAN),
        ),
        (
            "trajectory.segments[0].phases[0]: duration -0.001",
            Box::new(|t| t.segments[0].phases[0].duration = -0.001),
        ),
        (
            "trajectory.segments[1].phases: they end at position",
            Box::new(|t| t.segments[1].phases[3].duration *= 1.5),
        ),
        (
            "trajectory.waypoints[2] has a value that is not a finite number",
            Box::new(|t| t.waypoints[2][4] = f64::INFINITY),
        ),
    ];
    for (expected, spoil) in cases {
        let detail = refusal(spoil);
        assert!(detail.starts_with(expected), "{detail}");
    }
    let still = refusal(|t| t.segments[0].phases.clear());
    assert_eq!(
        still,
        "trajectory.segments: segment 0 joins two different waypoints but its profile does not move"
    );
    // Phases stretched to a duration the robot cannot take as 1 ms commands.
    let endless = refusal(|t| {
        for phase in &mut t.segments[0].phases {
            phase.duration *= 1e3;
            phase.jerk *= 1e-9;
        }
    });
    assert!(endless.starts_with("trajectory.segments"), "{endless}");
}

#[test]
fn samples_in_the_plan_are_not_what_is_streamed() {
    // Samples at another period (or altered ones) do not change the commands: the client
    // evaluates the segments.
    let plain = plan_through(&[START, VIA, GOAL], &RobotProfile::panda().limits);
    let mut with_samples = plain.clone();
    let report = with_samples.trajectory.as_mut().unwrap();
    report.sample_period = Some(0.004);
    report.samples = Some(Vec::new());
    assert_eq!(
        StreamPlan::new(&with_samples).unwrap(),
        StreamPlan::new(&plain).unwrap()
    );
}

#[test]
fn a_plan_without_a_trajectory_is_not_streamed() {
    let mut plan = plan_through(&[START, GOAL], &RobotProfile::panda().limits);
    plan.status = PlanStatus::LocalMinimum;
    plan.trajectory = None;
    plan.trajectory_error = Some("no trajectory: the plan ended with status local_minimum".into());
    let error = StreamPlan::new(&plan).unwrap_err().to_string();
    assert!(
        error.starts_with("the plan has no trajectory (status local_minimum"),
        "{error}"
    );
}

#[test]
fn a_saved_plan_response_is_read_back_and_the_command_log_written() {
    let dir = std::env::temp_dir().join(format!("panda-stream-client-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("plan.json");
    let received = plan_through(&[START, GOAL], &RobotProfile::panda().limits);
    let document = serde_json::json!({
        "status": "reached",
        "message": received.message,
        "trajectory": received.trajectory,
        "trajectory_error": null,
        "path": [START, GOAL],
    });
    std::fs::write(&file, serde_json::to_vec(&document).unwrap()).unwrap();
    let read = read_plan_file(file.to_str().unwrap()).unwrap();
    // The trajectory comes back bit for bit (serde_json's float_roundtrip), so the client
    // streams exactly the commands of the plan it saved.
    assert_eq!(read.status.as_str(), "reached");
    assert_eq!(read.trajectory, received.trajectory);
    assert_eq!(
        StreamPlan::new(&read).unwrap(),
        StreamPlan::new(&received).unwrap()
    );
    assert!(
        read_plan_file(dir.join("missing.json").to_str().unwrap())
            .unwrap_err()
            .to_string()
            .contains("cannot read")
    );

    let plan = StreamPlan::new(&read).unwrap();
    let mut log = CommandLog::default();
    for s in &plan.setpoints {
        log.push(Command {
            position: s.position,
            finished: false,
        });
    }
    let mut csv = Vec::new();
    log.write(&mut csv, LogFormat::Csv).unwrap();
    let csv = String::from_utf8(csv).unwrap();
    assert_eq!(csv.lines().count(), plan.setpoints.len() + 1);
    assert!(
        csv.starts_with("t,q1,q2,q3,q4,q5,q6,q7,finished\n0,-0.5,0.2,0.3,-2,0.1,1.8,0.5,false\n"),
        "{}",
        &csv[..120]
    );
    let mut ndjson = Vec::new();
    log.write(&mut ndjson, LogFormat::Ndjson).unwrap();
    let second: serde_json::Value =
        serde_json::from_str(String::from_utf8(ndjson).unwrap().lines().nth(1).unwrap()).unwrap();
    assert_eq!(second["t"], 0.001);
    std::fs::remove_dir_all(&dir).unwrap();
}
