//! Mesh files of URDF collision geometry, read for their vertices: STL (binary and
//! ASCII) and Wavefront OBJ (`v` lines). COLLADA (`.dae`) is refused with a clear error:
//! convert it to STL (e.g. with meshlab or Blender).

use std::path::Path;

use clamp_api::{Error, InputKind, Location, Result};
use nalgebra::Vector3;

/// The vertices of the mesh file at `path` (repeated vertices kept: the fit does not
/// care). An unreadable, truncated or malformed file, one without vertices, a
/// non-finite coordinate or a format other than STL and OBJ is bad input naming the file
/// (and the line of a text format).
pub fn read_vertices(path: &Path) -> Result<Vec<Vector3<f64>>> {
    let origin = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| {
        Error::input(
            &origin,
            Location::Whole,
            InputKind::Unreadable,
            format!("cannot read the mesh: {e}"),
        )
    })?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let vertices = match ext.as_str() {
        "stl" => stl(&bytes, &origin)?,
        "obj" => obj(&bytes, &origin)?,
        other => {
            return Err(Error::input(
                &origin,
                Location::Whole,
                InputKind::UnknownFormat,
                format!(
                    "meshes `.{other}` are not read; expected STL (binary or ASCII) or OBJ \
                     (convert COLLADA `.dae` to STL)"
                ),
            ))
        }
    };
    if vertices.is_empty() {
        return Err(Error::input(
            &origin,
            Location::Whole,
            InputKind::TooFewRows,
            "the mesh has no vertices".to_string(),
        ));
    }
    if let Some(v) = vertices.iter().find(|v| !v.iter().all(|x| x.is_finite())) {
        return Err(Error::input(
            &origin,
            Location::Whole,
            InputKind::NonFinite,
            format!("vertex [{}, {}, {}] is not finite", v.x, v.y, v.z),
        ));
    }
    Ok(vertices)
}

/// An STL file: binary when its size is that of its triangle count (84 + 50 n bytes),
/// ASCII otherwise.
fn stl(bytes: &[u8], origin: &str) -> Result<Vec<Vector3<f64>>> {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if n.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            let f = |o: usize| {
                f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]) as f64
            };
            let mut out = Vec::with_capacity(3 * n);
            for t in 0..n {
                let base = 84 + 50 * t + 12;
                for k in 0..3 {
                    let o = base + 12 * k;
                    out.push(Vector3::new(f(o), f(o + 4), f(o + 8)));
                }
            }
            return Ok(out);
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| {
        Error::input(
            origin,
            Location::Whole,
            InputKind::Syntax,
            "neither a binary STL (its size does not match its triangle count) nor ASCII text"
                .to_string(),
        )
    })?;
    if !text.trim_start().starts_with("solid") {
        return Err(Error::input(
            origin,
            Location::Line(1),
            InputKind::Syntax,
            "an ASCII STL starts with `solid`".to_string(),
        ));
    }
    prefixed(text, "vertex", origin)
}

/// An OBJ file's `v x y z` lines.
fn obj(bytes: &[u8], origin: &str) -> Result<Vec<Vector3<f64>>> {
    let text = std::str::from_utf8(bytes).map_err(|_| {
        Error::input(
            origin,
            Location::Whole,
            InputKind::Syntax,
            "an OBJ file is text".to_string(),
        )
    })?;
    prefixed(text, "v", origin)
}

/// The three numbers after `word` on every line that starts with it.
fn prefixed(text: &str, word: &str, origin: &str) -> Result<Vec<Vector3<f64>>> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let mut tokens = line.split_whitespace();
        if tokens.next() != Some(word) {
            continue;
        }
        let xyz: Vec<f64> = tokens
            .take(3)
            .map(str::parse::<f64>)
            .collect::<std::result::Result<_, _>>()
            .ok()
            .filter(|v: &Vec<f64>| v.len() == 3)
            .ok_or_else(|| {
                Error::input(
                    origin,
                    Location::Line(i + 1),
                    InputKind::NotANumber,
                    format!("`{}`: expected `{word} x y z`", line.trim()),
                )
            })?;
        out.push(Vector3::new(xyz[0], xyz[1], xyz[2]));
    }
    Ok(out)
}
