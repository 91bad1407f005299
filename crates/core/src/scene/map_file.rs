//! The course's text map format, read strictly.
//!
//! # Behaviour
//! Each line is trimmed. Blank lines, lines starting with `#` and `boundary` lines are
//! skipped (the course loader ignores boundaries too). A `block` line must carry exactly six
//! finite numbers `x_min y_min z_min x_max y_max z_max` with min ≤ max on every axis. Anything
//! else is an error that names the 1-based line number. Unlike the course loader, the first
//! line is not skipped unread and a line with leading whitespace is not silently dropped.

use super::obstacle::{BoxError, BoxObstacle, Scene};
use thiserror::Error;

/// What is wrong with a map file, and on which line (1-based).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MapFileError {
    #[error(
        "line {line}: a block needs 6 values (x_min y_min z_min x_max y_max z_max), got {count}"
    )]
    WrongValueCount { line: usize, count: usize },
    #[error("line {line}: {word:?} is not a number")]
    NotANumber { line: usize, word: String },
    #[error("line {line}: {source}")]
    InvalidBox { line: usize, source: BoxError },
    #[error("line {line}: unknown element {word:?} (expected block, boundary or a # comment)")]
    UnknownElement { line: usize, word: String },
}

/// Parses course map text into a scene.
pub fn parse_map_file(text: &str) -> Result<Scene, MapFileError> {
    let mut boxes = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let mut words = raw.split_whitespace();
        match words.next() {
            None => {}
            Some(word) if word.starts_with('#') => {}
            Some("boundary") => {}
            Some("block") => boxes.push(parse_block(line, words)?),
            Some(word) => {
                return Err(MapFileError::UnknownElement {
                    line,
                    word: word.to_string(),
                });
            }
        }
    }
    Ok(Scene::new(boxes))
}

fn parse_block<'a>(
    line: usize,
    words: impl Iterator<Item = &'a str>,
) -> Result<BoxObstacle, MapFileError> {
    let words: Vec<&str> = words.collect();
    if words.len() != 6 {
        return Err(MapFileError::WrongValueCount {
            line,
            count: words.len(),
        });
    }
    let mut bounds = [0.0; 6];
    for (slot, word) in bounds.iter_mut().zip(&words) {
        *slot = word.parse().map_err(|_| MapFileError::NotANumber {
            line,
            word: word.to_string(),
        })?;
    }
    BoxObstacle::from_bounds(bounds).map_err(|source| MapFileError::InvalidBox { line, source })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_course_forms_and_skips_comments_blanks_and_boundaries() {
        let text = "# map\r\n\r\nboundary -400 -400 -200 400 400 500\r\n  block .15 -.300 0.496825  .45 .300 0.503175\r\n";
        let scene = parse_map_file(text).unwrap();
        assert_eq!(scene.obstacles.len(), 1);
        assert_eq!(
            scene.boxes().next().unwrap().bounds(),
            [0.15, -0.3, 0.496825, 0.45, 0.3, 0.503175]
        );
    }

    #[test]
    fn empty_text_is_an_empty_scene() {
        assert!(parse_map_file("").unwrap().obstacles.is_empty());
    }

    #[test]
    fn wrong_value_count_names_the_line() {
        let err = parse_map_file("# a\nblock 1 2 3 4 5\n").unwrap_err();
        assert_eq!(err, MapFileError::WrongValueCount { line: 2, count: 5 });
        assert_eq!(
            err.to_string(),
            "line 2: a block needs 6 values (x_min y_min z_min x_max y_max z_max), got 5"
        );
        let err = parse_map_file("block 1 2 3 4 5 6 7").unwrap_err();
        assert_eq!(err, MapFileError::WrongValueCount { line: 1, count: 7 });
    }

    #[test]
    fn non_numbers_and_non_finite_values_name_the_line() {
        let err = parse_map_file("\n\nblock 0 0 0 1 1 one").unwrap_err();
        assert_eq!(
            err,
            MapFileError::NotANumber {
                line: 3,
                word: "one".into()
            }
        );
        let err = parse_map_file("block 0 0 0 1 inf 1").unwrap_err();
        assert_eq!(
            err.to_string(),
            "line 1: y_max = inf is not a finite number"
        );
        let err = parse_map_file("block NaN 0 0 1 1 1").unwrap_err();
        assert!(err.to_string().starts_with("line 1: x_min = NaN"), "{err}");
    }

    #[test]
    fn min_above_max_names_the_line_and_axis() {
        let err = parse_map_file("# x\nblock 0 0 1 1 1 0.5\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "line 2: z_min = 1 is greater than z_max = 0.5"
        );
    }

    #[test]
    fn unknown_elements_are_refused() {
        let err = parse_map_file("blok 0 0 0 1 1 1").unwrap_err();
        assert_eq!(
            err,
            MapFileError::UnknownElement {
                line: 1,
                word: "blok".into()
            }
        );
    }
}
