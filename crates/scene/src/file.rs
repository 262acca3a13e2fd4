//! The scene file's format: what serde reads from the TOML, and the line
//! (and column) an error is about.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::Error;
use crate::Result;

// See assets/scenes/*.toml and docs/scenes.md.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SceneFile {
    pub(super) camera: CameraFile,
    pub(super) sun: SunFile,
    pub(super) sky: SkyFile,
    pub(super) water: WaterFile,
    /// The exposure and the tone mapping (none: the clamp at 0 stops).
    pub(super) picture: Option<PictureFile>,
    /// A glTF file whose whole scene is geometry, beside or instead of
    /// `objects`.
    pub(super) geometry: Option<GeometryFile>,
    #[serde(default)]
    pub(super) objects: Vec<ObjectFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct GeometryFile {
    pub(super) model: PathBuf,
    pub(super) position: Option<[f64; 3]>,
    pub(super) rotation_degrees: Option<[f64; 3]>,
    pub(super) scale: Option<[f64; 3]>,
}

/// Which of the geometry file's cameras: its index in the file's
/// `cameras`, or its name.
#[derive(Deserialize, Clone, Debug)]
#[serde(untagged)]
pub(super) enum CameraChoice {
    Index(usize),
    Name(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CameraFile {
    /// The still camera; absent when the camera follows `path`.
    pub(super) position: Option<[f64; 3]>,
    pub(super) target: Option<[f64; 3]>,
    /// The geometry file's camera, instead of position and target.
    pub(super) from_geometry: Option<CameraChoice>,
    /// Required unless the camera comes from the geometry file.
    pub(super) fov_y_degrees: Option<f64>,
    pub(super) size: [u32; 2],
    #[serde(default)]
    pub(super) path: Vec<CameraKeyFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CameraKeyFile {
    pub(super) time: f64,
    pub(super) position: [f64; 3],
    pub(super) target: [f64; 3],
    /// `camera.fov_y_degrees` unless given.
    pub(super) fov_y_degrees: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ObjectKeyFile {
    pub(super) time: f64,
    pub(super) position: [f64; 3],
    /// Degrees about x, y and z, applied as yaw (y), then pitch (x), then
    /// roll (z) in the object's own frame.
    #[serde(default)]
    pub(super) rotation_degrees: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SunFile {
    pub(super) direction: [f64; 3],
    pub(super) colour: [f64; 3],
    pub(super) ambient: [f64; 3],
}

#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct PictureFile {
    /// Stops (0 unless given).
    pub(super) exposure: Option<f64>,
    /// "clamp" (the default) or "aces".
    pub(super) tone_mapping: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SkyFile {
    pub(super) zenith: [f64; 3],
    pub(super) horizon: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct WaterFile {
    pub(super) height: f64,
    /// Old files bounded the water by a rectangle; it now reaches the
    /// horizon. Read only to say so.
    pub(super) centre: Option<toml::Value>,
    pub(super) extent: Option<toml::Value>,
    pub(super) grid: [u32; 2],
    pub(super) tile: f64,
    pub(super) colour: [f64; 3],
    pub(super) density: f64,
    pub(super) ior: f64,
    pub(super) typical_k: f64,
    #[serde(default)]
    pub(super) waves: Vec<WaveFile>,
    /// "flat" (the default) or "gerstner".
    pub(super) displacement: Option<String>,
    /// Gerstner's horizontal motion over the amplitude, 0..1 (0 unless given).
    pub(super) choppiness: Option<f64>,
    /// The wind speed, m/s, whose unresolved ripples spread the sun's glint
    /// (Cox and Munk); no glint unless given.
    pub(super) wind_speed: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct WaveFile {
    pub(super) amplitude: f64,
    pub(super) wavelength: f64,
    pub(super) direction_degrees: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ObjectFile {
    pub(super) name: String,
    pub(super) model: PathBuf,
    /// Where the object stands; absent when it follows `path`.
    pub(super) position: Option<[f64; 3]>,
    pub(super) rotation_y_degrees: Option<f64>,
    /// Degrees about x, y and z, applied as the keyframes' are.
    pub(super) rotation_degrees: Option<[f64; 3]>,
    pub(super) scale: [f64; 3],
    /// Multiplies the model's own colours (white when it has none).
    pub(super) colour: Option<[f64; 3]>,
    pub(super) texture: Option<PathBuf>,
    #[serde(default)]
    pub(super) path: Vec<ObjectKeyFile>,
}

/// Parses the TOML; an error names the line and column and, for a value of
/// the wrong kind, the key (`camera.size: invalid type ...`).
pub(super) fn parse_scene_file(path: &Path, text: &str) -> Result<SceneFile> {
    let deserializer = toml::Deserializer::parse(text).map_err(|e| toml_error(path, text, &e, ""))?;
    serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let key = e.path().to_string();
        let key = if key == "." { String::new() } else { format!("{key}: ") };
        toml_error(path, text, e.inner(), &key)
    })
}

pub(super) fn toml_error(path: &Path, text: &str, e: &toml::de::Error, key: &str) -> Error {
    let message = format!("{key}{}", e.message().trim().replace('\n', " "));
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map(|i| i + 1).unwrap_or(0) + 1;
            Error::input(path, format!("line {line}, column {column}: {message}"))
        }
        None => Error::input(path, message),
    }
}

/// The line (1-based) of the value an error message begins with: a key
/// such as `water.typical_k`, `water.waves[1].amplitude` or
/// `objects[2] ('post').colour`. None when the message names no key, or
/// the key is not written in the file (a default).
pub(super) fn value_line(text: &str, message: &str) -> Option<usize> {
    // The key path: table names and indices, then the key.
    let mut rest = message;
    let mut table = Vec::new();
    let mut index = None;
    loop {
        let end = rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(rest.len());
        if end == 0 {
            return None;
        }
        let name = &rest[..end];
        rest = &rest[end..];
        if let Some(after) = rest.strip_prefix('[') {
            let close = after.find(']')?;
            // An array of tables inside one (`objects[2].path[1]`): its
            // headers repeat for each parent, which this search does not
            // tell apart.
            if index.is_some() {
                return None;
            }
            index = Some(after[..close].parse::<usize>().ok()?);
            rest = &after[close + 1..];
            // `objects[i] ('name')`: the object's name is not part of the key.
            if let Some(quoted) = rest.strip_prefix(" ('") {
                rest = &quoted[quoted.find("')")? + 2..];
            }
            table.push(name);
        } else if let Some(after) = rest.strip_prefix('.') {
            table.push(name);
            index = None;
            rest = after;
            continue;
        } else {
            if table.is_empty() {
                return None;
            }
            let header = table.join(".");
            return key_line(text, &header, index, name);
        }
        rest = rest.strip_prefix('.')?;
    }
}

/// The line of `key` in table `header` (its `index`-th `[[header]]` when
/// it is an array of tables).
pub(super) fn key_line(text: &str, header: &str, index: Option<usize>, key: &str) -> Option<usize> {
    let mut seen = 0;
    let mut inside = false;
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.starts_with('[') {
            let name = line.trim_start_matches('[').trim_end_matches(']').trim();
            inside = false;
            if name == header {
                match index {
                    Some(i) if line.starts_with("[[") => {
                        inside = seen == i;
                        seen += 1;
                    }
                    None if !line.starts_with("[[") => inside = true,
                    _ => {}
                }
            }
            continue;
        }
        if inside {
            if let Some(after) = line.strip_prefix(key) {
                if after.trim_start().starts_with('=') {
                    return Some(n + 1);
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_errors_find_their_line() {
        let text = "[camera]\nposition = [0, 1, 2]\n\n[water]\n# a comment\ntypical_k = 1e300\n[[water.waves]]\n\
                    amplitude = 1\n[[water.waves]]\namplitude = -1\n[[objects]]\nname = \"a\"\n[[objects]]\n\
                    colour = [1, 2, 3]\n";
        assert_eq!(value_line(text, "camera.position = [nan] is not finite"), Some(2));
        assert_eq!(value_line(text, "water.typical_k = 1e300 is outside 0..100"), Some(6));
        assert_eq!(value_line(text, "water.waves[1].amplitude = -1"), Some(10));
        assert_eq!(value_line(text, "objects[1] ('b').colour = [1, 2, 3] has"), Some(14));
        assert_eq!(value_line(text, "water.density = 1 (a default)"), None);
        assert_eq!(value_line(text, "the camera (y = 0) is on the water"), None);
        assert_eq!(value_line(text, "objects[1] ('b').path[0].time = nan"), None);
        let path = "[camera]\nfov_y_degrees = 50\n[[camera.path]]\ntime = 0\n[[camera.path]]\ntime = 1\n";
        assert_eq!(value_line(path, "camera.path[1].time = 1 .. camera.path[2].time = 2: dips"), Some(6));
    }
}
