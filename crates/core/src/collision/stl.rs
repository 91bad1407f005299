//! STL triangle meshes from bytes the caller has read: binary and ASCII.
//!
//! # Behaviour
//! [`parse_stl`] returns every triangle's three vertices, in file order, as `f64` metres (the
//! file's units are taken as they are). A file is binary when its length is exactly
//! `84 + 50 n` for the triangle count `n` its header gives, otherwise ASCII (`solid …`,
//! `facet normal`, `outer loop`, three `vertex x y z`, `endloop`, `endfacet`, `endsolid`);
//! the stored normals are ignored. The core does no IO: tests and benches read the files.
//!
//! # Cost
//! One pass over the bytes; the result holds 72 bytes a triangle.

use nalgebra::Vector3;
use thiserror::Error;

/// One triangle's vertices.
pub type Triangle = [Vector3<f64>; 3];

/// Why bytes are not an STL mesh.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum StlError {
    #[error("not an STL file: neither a binary mesh of the stated size nor ASCII `solid`")]
    NotStl,
    #[error("ASCII STL, line {line}: {reason}")]
    Ascii { line: usize, reason: String },
    #[error("STL mesh without triangles")]
    Empty,
}

/// The triangles of an STL file, binary or ASCII.
pub fn parse_stl(bytes: &[u8]) -> Result<Vec<Triangle>, StlError> {
    let triangles = match binary_count(bytes) {
        Some(count) => parse_binary(bytes, count),
        None => parse_ascii(bytes)?,
    };
    if triangles.is_empty() {
        return Err(StlError::Empty);
    }
    Ok(triangles)
}

fn binary_count(bytes: &[u8]) -> Option<usize> {
    let count = u32::from_le_bytes(bytes.get(80..84)?.try_into().ok()?) as usize;
    (bytes.len() == 84 + 50 * count).then_some(count)
}

fn parse_binary(bytes: &[u8], count: usize) -> Vec<Triangle> {
    let f = |at: usize| f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as f64;
    (0..count)
        .map(|t| {
            let at = 84 + 50 * t + 12; // skip the normal
            std::array::from_fn(|v| {
                let p = at + 12 * v;
                Vector3::new(f(p), f(p + 4), f(p + 8))
            })
        })
        .collect()
}

fn parse_ascii(bytes: &[u8]) -> Result<Vec<Triangle>, StlError> {
    let text = std::str::from_utf8(bytes).map_err(|_| StlError::NotStl)?;
    if !text.trim_start().starts_with("solid") {
        return Err(StlError::NotStl);
    }
    let mut triangles = Vec::new();
    let mut vertices: Vec<Vector3<f64>> = Vec::with_capacity(3);
    for (number, line) in text.lines().enumerate() {
        let error = |reason: &str| StlError::Ascii {
            line: number + 1,
            reason: reason.to_string(),
        };
        let mut words = line.split_whitespace();
        match words.next() {
            Some("vertex") => {
                let xyz: Vec<f64> = words
                    .map(str::parse)
                    .collect::<Result<_, _>>()
                    .map_err(|_| error("a vertex coordinate is not a number"))?;
                if xyz.len() != 3 || xyz.iter().any(|c| !c.is_finite()) {
                    return Err(error("a vertex needs three finite coordinates"));
                }
                if vertices.len() == 3 {
                    return Err(error("more than three vertices in a facet"));
                }
                vertices.push(Vector3::new(xyz[0], xyz[1], xyz[2]));
            }
            Some("endfacet") => {
                let [a, b, c]: [Vector3<f64>; 3] = std::mem::take(&mut vertices)
                    .try_into()
                    .map_err(|_| error("a facet needs three vertices"))?;
                triangles.push([a, b, c]);
            }
            _ => {}
        }
    }
    Ok(triangles)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binary(triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
        let mut bytes = vec![0u8; 80];
        bytes.extend((triangles.len() as u32).to_le_bytes());
        for t in triangles {
            bytes.extend([0u8; 12]);
            for v in t {
                v.iter().for_each(|c| bytes.extend(c.to_le_bytes()));
            }
            bytes.extend([0u8; 2]);
        }
        bytes
    }

    #[test]
    fn binary_and_ascii_give_the_same_triangles() {
        let t = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.5, -0.25]];
        let ascii = "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   \
                     vertex 1 0 0\n   vertex 0 0.5 -0.25\n  endloop\n endfacet\nendsolid t\n";
        let from_binary = parse_stl(&binary(&[t])).unwrap();
        assert_eq!(from_binary, parse_stl(ascii.as_bytes()).unwrap());
        assert_eq!(from_binary[0][2], Vector3::new(0.0, 0.5, -0.25));
    }

    #[test]
    fn broken_files_are_refused_with_the_reason() {
        assert_eq!(parse_stl(b"hello"), Err(StlError::NotStl));
        assert_eq!(parse_stl(&binary(&[])), Err(StlError::Empty));
        let short = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n";
        let err = parse_stl(short.as_bytes()).unwrap_err();
        assert_eq!(
            err.to_string(),
            "ASCII STL, line 5: a vertex needs three finite coordinates"
        );
        let two = "solid t\nfacet normal 0 0 1\nvertex 0 0 0\nvertex 1 0 0\nendfacet\n";
        assert!(
            parse_stl(two.as_bytes())
                .unwrap_err()
                .to_string()
                .contains("three vertices")
        );
    }
}
