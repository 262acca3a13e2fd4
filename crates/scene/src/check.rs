//! The checks every number of a scene file passes where it is read: an
//! error names the file and the key (and so, through `file::value_line`,
//! its line).

use std::path::Path;

use glam::{DVec3, Vec3};

use super::file::{CameraFile, ObjectKeyFile};
use super::path::{CameraKey, CameraPath, ObjectKey, ObjectPath};
use super::{MAX_COLOUR, MAX_OUTPUT_SIDE};
use crate::error::{Error, Result};

/// `key`'s keyframe interval `i` over keyframes at `times`, for errors:
/// `camera.path[1].time = 2 .. camera.path[2].time = 4` (its first key
/// finds its line).
pub(super) fn interval(key: &str, times: &[f64], i: usize) -> String {
    if i + 1 < times.len() {
        format!("{key}[{i}].time = {} .. {key}[{}].time = {}", times[i], i + 1, times[i + 1])
    } else {
        format!("{key}[{i}].time = {}", times[i])
    }
}

/// Keyframe times: finite and increasing.
pub(super) fn key_times(path: &Path, key: &str, times: &[f64]) -> Result<()> {
    for (i, &t) in times.iter().enumerate() {
        finite(path, &format!("{key}[{i}].time"), t)?;
        if t.abs() > 1e9 {
            return Err(Error::input(path, format!("{key}[{i}].time = {t} s is beyond the 1e9 s waterline takes")));
        }
        if i > 0 && t <= times[i - 1] {
            return Err(Error::input(
                path,
                format!(
                    "{key}[{i}].time = {t} is not after {key}[{}].time = {}: keyframe times must increase",
                    i - 1,
                    times[i - 1]
                ),
            ));
        }
    }
    Ok(())
}

/// The camera's keyframes, checked one by one (the path between them is
/// checked where it is sampled, once the water is known).
pub(super) fn camera_path(path: &Path, camera: &CameraFile, fov_y: f64) -> Result<Option<CameraPath>> {
    if camera.path.is_empty() {
        return Ok(None);
    }
    let times: Vec<f64> = camera.path.iter().map(|k| k.time).collect();
    key_times(path, "camera.path", &times)?;
    let mut keys = Vec::new();
    for (i, k) in camera.path.iter().enumerate() {
        let key = |f: &str| format!("camera.path[{i}].{f}");
        let fov = match k.fov_y_degrees {
            Some(degrees) => {
                let degrees = finite(path, &key("fov_y_degrees"), degrees)?;
                if !(1.0..=170.0).contains(&degrees) {
                    return Err(Error::input(path, format!("{} = {degrees} is outside 1..170", key("fov_y_degrees"))));
                }
                degrees.to_radians()
            }
            None => fov_y,
        };
        keys.push(CameraKey {
            time: k.time,
            position: finite3(path, &key("position"), k.position)?,
            target: finite3(path, &key("target"), k.target)?,
            fov_y: fov,
        });
    }
    Ok(Some(CameraPath { keys }))
}

/// An object's keyframes, checked one by one.
pub(super) fn object_path(path: &Path, key: &str, file: &[ObjectKeyFile], scale: DVec3) -> Result<Option<ObjectPath>> {
    if file.is_empty() {
        return Ok(None);
    }
    let times: Vec<f64> = file.iter().map(|k| k.time).collect();
    key_times(path, key, &times)?;
    let mut keys = Vec::new();
    for (i, k) in file.iter().enumerate() {
        let field = |f: &str| format!("{key}[{i}].{f}");
        let position = finite3(path, &field("position"), k.position)?;
        let rotation = rotation(path, &field("rotation_degrees"), k.rotation_degrees)?;
        keys.push(ObjectKey { time: k.time, position, rotation });
    }
    Ok(Some(ObjectPath { keys, scale }))
}

/// Degrees about x, y and z as a rotation: yaw (y), then pitch (x), then
/// roll (z) in the object's own frame.
pub(super) fn rotation(path: &Path, what: &str, degrees: [f64; 3]) -> Result<glam::DQuat> {
    let [x, y, z] = finite3(path, what, degrees)?.to_array();
    if [x, y, z].iter().any(|a| a.abs() > 1e6) {
        return Err(Error::input(path, format!("{what} = {degrees:?} is beyond 1e6 degrees")));
    }
    Ok(glam::DQuat::from_euler(glam::EulerRot::YXZ, y.to_radians(), x.to_radians(), z.to_radians()).normalize())
}

pub(super) fn check_size(path: &Path, what: &str, size: [u32; 2]) -> Result<()> {
    if size[0] == 0 || size[1] == 0 || size[0] > MAX_OUTPUT_SIDE || size[1] > MAX_OUTPUT_SIDE {
        return Err(Error::input(
            path,
            format!("{what} = {}x{} is outside 1..{MAX_OUTPUT_SIDE} per side", size[0], size[1]),
        ));
    }
    Ok(())
}

pub(super) fn finite(path: &Path, what: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::input(path, format!("{what} = {v} is not a finite number")))
    }
}

pub(super) fn finite3(path: &Path, what: &str, v: [f64; 3]) -> Result<DVec3> {
    Ok(DVec3::new(finite(path, what, v[0])?, finite(path, what, v[1])?, finite(path, what, v[2])?))
}

pub(super) fn colour(path: &Path, what: &str, v: [f64; 3]) -> Result<Vec3> {
    let c = finite3(path, what, v)?;
    if c.min_element() < 0.0 {
        return Err(Error::input(path, format!("{what} = {v:?} has a negative component")));
    }
    if c.max_element() > MAX_COLOUR {
        return Err(Error::input(path, format!("{what} = {v:?} has a component above {MAX_COLOUR}")));
    }
    Ok(c.as_vec3())
}
