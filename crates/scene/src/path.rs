//! Keyframed motion: the camera's path and the paths of objects that move.
//! Positions (and the camera's target) follow a centripetal Catmull-Rom
//! spline through their keyframes; the field of view is interpolated
//! linearly and rotations by an eased slerp. The scene loader checks a path
//! where it is sampled, not only at its keyframes (`sample_times`).

use glam::{DMat4, DQuat, DVec3};

use crate::Camera;

/// Samples per keyframe interval at which the loader checks a path.
pub const CHECK_SAMPLES: usize = 64;

/// One keyframe of the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraKey {
    /// Seconds.
    pub time: f64,
    pub position: DVec3,
    pub target: DVec3,
    /// Vertical field of view, radians.
    pub fov_y: f64,
}

/// The camera over time: two or more keyframes in increasing time.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraPath {
    pub keys: Vec<CameraKey>,
}

impl CameraPath {
    /// The camera at `time`, held at the first or last keyframe outside
    /// the path's span.
    pub fn at(&self, time: f64) -> Camera {
        let times: Vec<f64> = self.keys.iter().map(|k| k.time).collect();
        let (i, u) = locate(&times, time);
        let key = |j: usize| &self.keys[j.min(self.keys.len() - 1)];
        let positions: Vec<DVec3> = self.keys.iter().map(|k| k.position).collect();
        let targets: Vec<DVec3> = self.keys.iter().map(|k| k.target).collect();
        Camera {
            position: catmull_rom(&positions, i, u),
            target: catmull_rom(&targets, i, u),
            fov_y: key(i).fov_y + (key(i + 1).fov_y - key(i).fov_y) * u,
        }
    }

    pub fn span(&self) -> (f64, f64) {
        (self.keys[0].time, self.keys[self.keys.len() - 1].time)
    }

    /// The widest field of view along the path (linear between keyframes,
    /// so at a keyframe) and that keyframe's index.
    pub fn widest(&self) -> (f64, usize) {
        self.keys.iter().enumerate().map(|(i, k)| (k.fov_y, i)).fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
    }
}

/// One keyframe of an object that moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectKey {
    pub time: f64,
    pub position: DVec3,
    pub rotation: DQuat,
}

/// An object's position and rotation over time (its scale is fixed).
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectPath {
    pub keys: Vec<ObjectKey>,
    pub scale: DVec3,
}

impl ObjectPath {
    /// Object to world at `time` (held outside the path's span).
    pub fn at(&self, time: f64) -> DMat4 {
        let times: Vec<f64> = self.keys.iter().map(|k| k.time).collect();
        let (i, u) = locate(&times, time);
        let positions: Vec<DVec3> = self.keys.iter().map(|k| k.position).collect();
        let position = catmull_rom(&positions, i, u);
        let (a, b) = (self.keys[i].rotation, self.keys[(i + 1).min(self.keys.len() - 1)].rotation);
        // Eased: the turn slows to a stop at each keyframe, as a boat
        // rocking between two tilts does, and never passes either.
        let eased = u * u * (3.0 - 2.0 * u);
        let rotation = a.slerp(b, eased).normalize();
        DMat4::from_scale_rotation_translation(self.scale, rotation, position)
    }

    pub fn span(&self) -> (f64, f64) {
        (self.keys[0].time, self.keys[self.keys.len() - 1].time)
    }
}

/// The keyframe interval holding `time` and how far along it `time` is,
/// in [0, 1]; before the first keyframe (0, 0), after the last (last, 0).
/// `times` increase strictly.
fn locate(times: &[f64], time: f64) -> (usize, f64) {
    let last = times.len() - 1;
    if last == 0 || time.is_nan() || time <= times[0] {
        return (0, 0.0);
    }
    if time >= times[last] {
        return (last, 0.0);
    }
    let i = times.partition_point(|&t| t <= time) - 1;
    (i, ((time - times[i]) / (times[i + 1] - times[i])).clamp(0.0, 1.0))
}

/// The times at which a path over keyframes at `times` is checked: every
/// keyframe and `CHECK_SAMPLES - 1` points inside each interval, with the
/// interval each lies in.
pub fn sample_times(times: &[f64]) -> Vec<(usize, f64)> {
    let mut samples = vec![(0, times[0])];
    for i in 0..times.len().saturating_sub(1) {
        for s in 1..=CHECK_SAMPLES {
            let u = s as f64 / CHECK_SAMPLES as f64;
            samples.push((i, times[i] + (times[i + 1] - times[i]) * u));
        }
    }
    samples
}

/// The centripetal Catmull-Rom spline through `points`, a fraction `u` of
/// the way along the segment from point `i` to point `i + 1` (Barry and
/// Goldman's pyramid, knots spaced by the square root of the distance).
/// The centripetal spacing is what keeps the curve free of the loops and
/// cusps the uniform spline makes where keyframes bunch up, and close to
/// the polyline through them. It may still swing a little outside the
/// hull of a segment's two keyframes where the path turns (the loader's
/// sampled check is what guarantees the camera stays above the water).
/// The ends take mirrored neighbours, so the first and last segments bend
/// no more than the path does. Coincident keyframes hold still.
pub fn catmull_rom(points: &[DVec3], i: usize, u: f64) -> DVec3 {
    let n = points.len();
    let p1 = points[i.min(n - 1)];
    if i + 1 >= n {
        return p1;
    }
    let p2 = points[i + 1];
    const SAME: f64 = 1e-12;
    let span = (p2 - p1).length();
    if span <= SAME {
        return p1;
    }
    let p0 = if i > 0 && (p1 - points[i - 1]).length() > SAME { points[i - 1] } else { 2.0 * p1 - p2 };
    let p3 = if i + 2 < n && (points[i + 2] - p2).length() > SAME { points[i + 2] } else { 2.0 * p2 - p1 };
    let k0 = 0.0;
    let k1 = k0 + (p1 - p0).length().sqrt();
    let k2 = k1 + span.sqrt();
    let k3 = k2 + (p3 - p2).length().sqrt();
    let k = k1 + (k2 - k1) * u;
    let lerp = |a: DVec3, b: DVec3, ka: f64, kb: f64| a * ((kb - k) / (kb - ka)) + b * ((k - ka) / (kb - ka));
    let a1 = lerp(p0, p1, k0, k1);
    let a2 = lerp(p1, p2, k1, k2);
    let a3 = lerp(p2, p3, k2, k3);
    let b1 = lerp(a1, a2, k0, k2);
    let b2 = lerp(a2, a3, k1, k3);
    lerp(b1, b2, k1, k2)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(points: &[[f64; 3]]) -> Vec<DVec3> {
        points.iter().map(|&p| DVec3::from(p)).collect()
    }

    #[test]
    fn the_spline_passes_through_its_keyframes() {
        let points = path(&[[0.0, 1.0, 0.0], [3.0, 2.0, 1.0], [4.0, 1.5, 7.0], [10.0, 3.0, 7.5]]);
        for i in 0..points.len() - 1 {
            assert!((catmull_rom(&points, i, 0.0) - points[i]).length() < 1e-12);
            assert!((catmull_rom(&points, i, 1.0) - points[i + 1]).length() < 1e-12);
        }
    }

    #[test]
    fn keyframes_on_a_line_give_no_overshoot() {
        // Unevenly spaced along x: the uniform spline overshoots past a
        // keyframe when a short interval follows a long one; the
        // centripetal one stays monotone here.
        let points = path(&[[0.0, 1.0, 0.0], [10.0, 1.0, 0.0], [10.5, 1.0, 0.0], [30.0, 1.0, 0.0]]);
        let mut last = -1.0;
        for i in 0..points.len() - 1 {
            for s in 0..=100 {
                let p = catmull_rom(&points, i, s as f64 / 100.0);
                assert!(p.x >= last - 1e-9, "x went back from {last} to {} in interval {i}", p.x);
                assert!(p.x >= points[i].x - 1e-9 && p.x <= points[i + 1].x + 1e-9, "left interval {i}: {p}");
                assert!((p.y - 1.0).abs() < 1e-12 && p.z.abs() < 1e-12);
                last = p.x;
            }
        }
    }

    #[test]
    fn the_spline_is_continuous_in_position_and_direction_at_keyframes() {
        let points = path(&[[0.0, 1.0, 0.0], [3.0, 2.0, 1.0], [4.0, 1.5, 7.0], [10.0, 3.0, 7.5]]);
        let e = 1e-6;
        for i in 1..points.len() - 1 {
            let before = (catmull_rom(&points, i - 1, 1.0) - catmull_rom(&points, i - 1, 1.0 - e)).normalize();
            let after = (catmull_rom(&points, i, e) - catmull_rom(&points, i, 0.0)).normalize();
            assert!(before.dot(after) > 0.9999, "a kink at keyframe {i}: {before} then {after}");
        }
    }

    #[test]
    fn coincident_keyframes_hold_still() {
        let points = path(&[[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [5.0, 2.0, 3.0]]);
        assert_eq!(catmull_rom(&points, 0, 0.5), points[0]);
        let p = catmull_rom(&points, 1, 0.5);
        assert!(p.is_finite() && p.x > 1.0 && p.x < 5.0, "{p}");
    }

    #[test]
    fn locate_holds_outside_the_span() {
        let times = [0.0, 2.0, 5.0];
        assert_eq!(locate(&times, -1.0), (0, 0.0));
        assert_eq!(locate(&times, 1.0), (0, 0.5));
        assert_eq!(locate(&times, 2.0), (1, 0.0));
        assert_eq!(locate(&times, 9.0), (2, 0.0));
        assert_eq!(locate(&times, f64::NAN), (0, 0.0));
        assert_eq!(locate(&[4.0], 9.0), (0, 0.0));
    }

    #[test]
    fn rotations_stop_at_their_keyframes() {
        let tilt = |deg: f64| DQuat::from_rotation_z(deg.to_radians());
        let path = ObjectPath {
            keys: vec![
                ObjectKey { time: 0.0, position: DVec3::ZERO, rotation: tilt(-5.0) },
                ObjectKey { time: 1.0, position: DVec3::X, rotation: tilt(5.0) },
            ],
            scale: DVec3::ONE,
        };
        let angle = |t: f64| {
            let (_, r, _) = path.at(t).to_scale_rotation_translation();
            r.to_euler(glam::EulerRot::XYZ).2.to_degrees()
        };
        assert!((angle(0.0) + 5.0).abs() < 1e-9 && (angle(1.0) - 5.0).abs() < 1e-9);
        assert!(angle(0.5).abs() < 1e-9);
        // Eased: a hundredth of the way in, it has turned far less than a hundredth.
        assert!(angle(0.01) + 5.0 < 0.01 * 10.0 * 0.1);
        for s in 0..=100 {
            let a = angle(s as f64 / 100.0);
            assert!((-5.0 - 1e-9..=5.0 + 1e-9).contains(&a), "{a} passes a keyframe's tilt");
        }
    }
}
