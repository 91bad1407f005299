//! Schemas the derive cannot express, for fields of the wire types to name with
//! `#[schema(value_type = ...)]`: the lengths of fixed-size arrays (utoipa drops `N` of
//! `[T; N]`), the per-joint ranges of a configuration, and the lists of names. Each is built
//! from the core's constants, so the document follows the code; none of these types is
//! ever constructed. The wire types whose whole schema is written by hand keep it beside
//! them (`GainValue` in `plan`, `SampleClearance` in `final_check`).

use panda_planner_core::best_of::BestBy;
use panda_planner_core::catalogue::COURSE_KIND;
use panda_planner_core::collision::LinkShape;
use panda_planner_core::lab::SceneKind;
use panda_planner_core::planner::PlannerChoice;
use panda_planner_core::robot::{DOF, RobotProfile};
use panda_planner_core::time_law::CONTROL_PERIOD;
use utoipa::openapi::RefOr;
use utoipa::openapi::schema::{ArrayBuilder, ArrayItems, Object, ObjectBuilder, Schema, Type};
use utoipa::{PartialSchema, ToSchema};

fn numbers(count: usize) -> ArrayBuilder {
    ArrayBuilder::new()
        .items(Object::with_type(Type::Number))
        .min_items(Some(count))
        .max_items(Some(count))
}

/// `[f64; 7]`: one value per joint, joint 1 first (`JointValues`).
pub struct JointValues;

impl PartialSchema for JointValues {
    fn schema() -> RefOr<Schema> {
        numbers(DOF)
            .description(Some("One value per joint, joint 1 first."))
            .into()
    }
}

impl ToSchema for JointValues {}

/// A marker type for a fixed-size array of numbers (`[f64; N]`).
macro_rules! fixed_numbers {
    ($(#[$doc:meta])* $name:ident = $count:expr) => {
        $(#[$doc])*
        pub struct $name;

        impl PartialSchema for $name {
            fn schema() -> RefOr<Schema> {
                numbers($count).into()
            }
        }

        impl ToSchema for $name {}
    };
}

fixed_numbers!(
    /// `[f64; 6]`: an axis-aligned box, `[x_min, y_min, z_min, x_max, y_max, z_max]`.
    BoxBounds = 6
);
fixed_numbers!(
    /// `[f64; 3]`: a point or edge lengths, metres.
    Vector3 = 3
);
fixed_numbers!(
    /// `[f64; 4]`: a quaternion `[x, y, z, w]`.
    Quaternion = 4
);

/// `[&str; 2]`: a pair of names (two control points, or two Franka links).
pub struct NamePair;

impl PartialSchema for NamePair {
    fn schema() -> RefOr<Schema> {
        ArrayBuilder::new()
            .items(Object::with_type(Type::String))
            .min_items(Some(2))
            .max_items(Some(2))
            .into()
    }
}

impl ToSchema for NamePair {}

/// A start or goal configuration: seven angles, each inside the default profile's (the
/// Panda's) position limits, as `prefixItems` with `minimum`/`maximum` per joint.
pub struct JointConfiguration;

impl PartialSchema for JointConfiguration {
    fn schema() -> RefOr<Schema> {
        let limits = RobotProfile::panda().limits;
        let joints = (0..DOF).map(|j| {
            ObjectBuilder::new()
                .schema_type(Type::Number)
                .minimum(Some(limits.lower[j]))
                .maximum(Some(limits.upper[j]))
                .build()
        });
        ArrayBuilder::new()
            .min_items(Some(DOF))
            .max_items(Some(DOF))
            .prefix_items(joints)
            .items(ArrayItems::RefOrSchema(Box::new(
                Object::with_type(Type::Number).into(),
            )))
            .into()
    }
}

impl ToSchema for JointConfiguration {}

/// A string that is one of `values`.
fn one_of_strings(values: impl IntoIterator<Item = &'static str>) -> RefOr<Schema> {
    ObjectBuilder::new()
        .schema_type(Type::String)
        .enum_values(Some(values))
        .into()
}

/// A marker type for a `&'static str` (or `String`) field that takes one of a fixed set of
/// names.
macro_rules! names {
    ($(#[$doc:meta])* $name:ident = $values:expr) => {
        $(#[$doc])*
        pub struct $name;

        impl PartialSchema for $name {
            fn schema() -> RefOr<Schema> {
                one_of_strings($values)
            }
        }

        impl ToSchema for $name {}
    };
}

names!(
    /// `planner` of a request.
    PlannerName = PlannerChoice::ALL.map(PlannerChoice::as_str)
);
names!(
    /// `best_by` of a request: what makes one attempt's plan better than another's.
    BestByName = BestBy::ALL.map(BestBy::as_str)
);
names!(
    /// A link model: `segments`, `capsules` or `meshes`.
    LinkModelName = LinkShape::ALL.map(LinkShape::as_str)
);
names!(
    /// A robot profile: `panda` or `fr3`.
    ProfileName = RobotProfile::all().map(|profile| profile.name)
);
names!(
    /// The planner whose path a response carries.
    MethodName = ["apf", "rrt_connect"]
);
names!(
    /// A stage of a plan.
    StageName = ["apf", "rrt_connect", "shortcut"]
);
names!(
    /// What ended a stage: every planner status but `final_check_failed`, which only a
    /// whole plan can have.
    StageStatus = [
        "reached",
        "collision",
        "local_minimum",
        "max_iterations",
        "timeout",
        "cancelled"
    ]
);
names!(
    /// What a clearance is measured to.
    ClearanceKind = ["box", "self", "floor"]
);
names!(
    /// The rule a trajectory sample broke.
    CheckName = [
        "collision",
        "self_collision",
        "floor",
        "position",
        "velocity",
        "acceleration",
        "jerk"
    ]
);

/// A number that is always `value` (`enum: [value]`, the same as JSON Schema's `const`).
pub fn constant(value: f64) -> Object {
    ObjectBuilder::new()
        .schema_type(Type::Number)
        .enum_values(Some([value]))
        .build()
}

/// `f64` that is never negative (a distance), for the items of a `Vec<f64>`.
pub struct NonNegative;

impl PartialSchema for NonNegative {
    fn schema() -> RefOr<Schema> {
        ObjectBuilder::new()
            .schema_type(Type::Number)
            .minimum(Some(0.0))
            .into()
    }
}

impl ToSchema for NonNegative {}

/// `diagnostics.final_check.sample_period`: always the robot's control period.
pub fn control_period() -> Object {
    constant(CONTROL_PERIOD)
}

names!(
    /// An `objects` entry's `type`.
    ObjectType = ["box", "cylinder", "sphere"]
);
/// The frames a MoveIt object may be given in: the planning frame or the robot's base.
pub const FRAMES: [&str; 3] = ["", "world", "panda_link0"];

names!(
    /// A named scene's `kind`: `course`, or a lab scene's kind.
    MapKind = std::iter::once(COURSE_KIND).chain(SceneKind::ALL.map(SceneKind::name))
);

names!(
    /// A MoveIt object's `header.frame_id`: one of [`FRAMES`].
    FrameName = FRAMES
);
