//! Command-line values that `panda-planner plan` and `panda-stream` both take: a map given
//! as a built-in name or a course map file, and comma-separated numbers such as a joint
//! configuration. One parser of each, so the two programs accept the same forms and say
//! the same thing about a bad one.
//!
//! The number lists are clap value parsers, and clap names the argument in front of the
//! message; the map is resolved when the command runs, so its error names the argument
//! itself.

use crate::map::{InlineText, MapSpec};
use panda_planner_core::catalogue::named_scene;
use panda_planner_core::robot::{DOF, JointVector};
use std::str::FromStr;
use thiserror::Error;

/// A command-line value that breaks its rule.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ArgError {
    #[error("{word:?} is not a number")]
    NotANumber { word: String },
    #[error("expected {DOF} comma-separated joint values, got {count}")]
    JointCount { count: usize },
    #[error("{value} is not a finite number")]
    NotFinite { value: f64 },
    #[error("{argument}: {value:?} is neither a built-in map nor a readable map file ({reason})")]
    Map {
        argument: String,
        value: String,
        reason: String,
    },
}

/// `"0,-1,0,-2,0,1.57,0"` as numbers, any count: where the count is checked with the
/// values (a request's joints, a gain of one or ten values) the message names the field as
/// the HTTP API does.
#[derive(Debug, Clone, PartialEq)]
pub struct NumberList(pub Vec<f64>);

impl FromStr for NumberList {
    type Err = ArgError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        text.split(',')
            .map(|word| {
                let word = word.trim();
                word.parse::<f64>().map_err(|_| ArgError::NotANumber {
                    word: word.to_string(),
                })
            })
            .collect::<Result<_, _>>()
            .map(NumberList)
    }
}

/// A joint configuration: seven comma-separated finite radians.
pub fn joints(text: &str) -> Result<JointVector, ArgError> {
    let NumberList(values) = text.parse()?;
    if values.len() != DOF {
        return Err(ArgError::JointCount {
            count: values.len(),
        });
    }
    if let Some(&value) = values.iter().find(|v| !v.is_finite()) {
        return Err(ArgError::NotFinite { value });
    }
    Ok(JointVector::from_column_slice(&values))
}

/// The map `value` names: a built-in map (course map or lab example) by name, else the file at that path: a JSON map
/// document (`{"boxes": …}`, `{"objects": …}` or `{"collision_objects": …}`, as the request's
/// `map`) when it starts with `{`, otherwise course map text. `argument` is the argument as
/// the caller's errors name it (`map`, `--map`).
pub fn map_spec(argument: &str, value: &str) -> Result<MapSpec, ArgError> {
    if named_scene(value).is_some() {
        return Ok(MapSpec::Name(value.to_string()));
    }
    match std::fs::read_to_string(value) {
        Ok(text) if text.trim_start().starts_with('{') => {
            serde_json::from_str(&text).map_err(|err| ArgError::Map {
                argument: argument.to_string(),
                value: value.to_string(),
                reason: format!("not a JSON map document: {err}"),
            })
        }
        Ok(text) => Ok(MapSpec::Text(InlineText { text })),
        Err(err) => Err(ArgError::Map {
            argument: argument.to_string(),
            value: value.to_string(),
            reason: err.to_string(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_json_map_file_is_read_as_a_map_document() {
        let dir = std::env::temp_dir().join(format!("panda-args-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("can.json");
        let document = r#"{"objects": [{"id": "can", "type": "cylinder", "height": 0.2, "radius": 0.04, "position": [0.5, 0, 0.1]}]}"#;
        std::fs::write(&file, document).unwrap();
        let spec = map_spec("--map", file.to_str().unwrap()).unwrap();
        assert_eq!(spec, serde_json::from_str::<MapSpec>(document).unwrap());
        assert!(matches!(spec, MapSpec::Objects(_)));
        std::fs::write(&file, r#"{"objects": 3}"#).unwrap();
        let error = map_spec("--map", file.to_str().unwrap())
            .unwrap_err()
            .to_string();
        assert!(error.contains("not a JSON map document"), "{error}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn course_maps_and_lab_examples_are_taken_by_name() {
        for name in ["map3", "lab-shelf"] {
            assert_eq!(
                map_spec("map", name).unwrap(),
                MapSpec::Name(name.to_string())
            );
        }
    }

    #[test]
    fn number_lists_take_negative_and_fractional_values_around_spaces() {
        assert_eq!(
            "-1.2, 1.57,0".parse::<NumberList>().unwrap().0,
            vec![-1.2, 1.57, 0.0]
        );
        assert_eq!("7".parse::<NumberList>().unwrap().0, vec![7.0]);
    }

    #[test]
    fn number_lists_name_the_bad_word() {
        for (text, message) in [
            ("1,x,3", "\"x\" is not a number"),
            ("1, ,3", "\"\" is not a number"),
            ("1,2,", "\"\" is not a number"),
        ] {
            let error = text.parse::<NumberList>().unwrap_err();
            assert_eq!(error.to_string(), message, "{text}");
        }
    }

    #[test]
    fn joints_are_seven_finite_numbers() {
        assert_eq!(
            joints("-1.2,0,0,-2,0,1.57,0.785").unwrap(),
            JointVector::from([-1.2, 0.0, 0.0, -2.0, 0.0, 1.57, 0.785])
        );
        for (text, message) in [
            ("-1,2", "expected 7 comma-separated joint values, got 2"),
            (
                "0,0,0,0,0,0,0,0",
                "expected 7 comma-separated joint values, got 8",
            ),
            ("0,0,0,NaN,0,0,0", "NaN is not a finite number"),
            ("0,0,0,-inf,0,0,0", "-inf is not a finite number"),
            ("0,0,zero,0,0,0,0", "\"zero\" is not a number"),
        ] {
            assert_eq!(joints(text).unwrap_err().to_string(), message, "{text}");
        }
    }

    #[test]
    fn a_map_is_a_built_in_name_or_a_readable_file() {
        assert_eq!(
            map_spec("--map", "map1").unwrap(),
            MapSpec::Name("map1".into())
        );
        let file = std::env::temp_dir().join(format!("args-map-{}.txt", std::process::id()));
        std::fs::write(&file, "block 0 0 0 1 1 1\n").unwrap();
        assert_eq!(
            map_spec("map", file.to_str().unwrap()).unwrap(),
            MapSpec::Text(InlineText {
                text: "block 0 0 0 1 1 1\n".into()
            })
        );
        std::fs::remove_file(&file).unwrap();
        let error = map_spec("--map", "no-such-map").unwrap_err().to_string();
        assert!(
            error.starts_with(
                "--map: \"no-such-map\" is neither a built-in map nor a readable map file ("
            ),
            "{error}"
        );
    }
}
