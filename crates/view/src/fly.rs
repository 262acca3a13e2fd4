//! The window's flying camera: mouse look while a button is held, WASD to
//! move, Q and E down and up, Shift for faster. It never goes into the
//! water: its height is held `WATER_MARGIN` above it.

use glam::DVec3;

use waterline::scene::Camera;

/// The lowest the flying camera goes above the water, metres. Decision: a
/// few centimetres, well above the 2 µm the renderer accepts, so that a
/// camera skimming the surface still sees the reflections meet their
/// objects rather than a sliver of water.
pub const WATER_MARGIN: f64 = 0.05;
/// Metres per second at normal speed, and how much faster Shift is.
pub const SPEED: f64 = 4.0;
pub const FAST: f64 = 5.0;
/// Radians of turn per pixel of mouse motion.
pub const LOOK_PER_PIXEL: f64 = 0.003;
/// The steepest the camera looks up or down (the renderer refuses a view
/// straight up or down).
const MAX_PITCH: f64 = 85.0 * std::f64::consts::PI / 180.0;

/// Which movement keys are held.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Held {
    pub forward: bool,
    pub back: bool,
    pub left: bool,
    pub right: bool,
    pub down: bool,
    pub up: bool,
    pub fast: bool,
}

/// A camera flown by hand: where it is, where it looks (yaw about +y from
/// -z, pitch up from the horizontal) and its field of view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlyCamera {
    pub position: DVec3,
    pub yaw: f64,
    pub pitch: f64,
    pub fov_y: f64,
}

impl FlyCamera {
    /// The flying camera at `camera`'s place, looking where it looks.
    pub fn from_camera(camera: &Camera) -> FlyCamera {
        let d = (camera.target - camera.position).normalize();
        FlyCamera {
            position: camera.position,
            yaw: (-d.x).atan2(-d.z),
            pitch: d.y.clamp(-1.0, 1.0).asin().clamp(-MAX_PITCH, MAX_PITCH),
            fov_y: camera.fov_y,
        }
    }

    pub fn forward(&self) -> DVec3 {
        DVec3::new(-self.yaw.sin() * self.pitch.cos(), self.pitch.sin(), -self.yaw.cos() * self.pitch.cos())
    }

    pub fn camera(&self) -> Camera {
        Camera { position: self.position, target: self.position + self.forward(), fov_y: self.fov_y }
    }

    /// Turns by a mouse motion of (dx, dy) pixels: right turns right, down looks down.
    pub fn look(&mut self, dx: f64, dy: f64) {
        self.yaw -= dx * LOOK_PER_PIXEL;
        self.pitch = (self.pitch - dy * LOOK_PER_PIXEL).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Moves for `seconds` with the keys `held`: along the view's
    /// horizontal heading (so that looking down does not dive), sideways,
    /// and straight up or down; then held above the water at `water_height`.
    pub fn fly(&mut self, held: Held, seconds: f64, water_height: f64) {
        let heading = DVec3::new(-self.yaw.sin(), 0.0, -self.yaw.cos());
        let right = DVec3::new(self.yaw.cos(), 0.0, -self.yaw.sin());
        let axis = |plus: bool, minus: bool| (plus as i32 - minus as i32) as f64;
        let direction = heading * axis(held.forward, held.back)
            + right * axis(held.right, held.left)
            + DVec3::Y * axis(held.up, held.down);
        let speed = if held.fast { SPEED * FAST } else { SPEED };
        if let Some(direction) = direction.try_normalize() {
            self.position += direction * speed * seconds.max(0.0);
        }
        self.keep_above(water_height);
    }

    /// Holds the camera `WATER_MARGIN` above the water.
    pub fn keep_above(&mut self, water_height: f64) {
        self.position.y = self.position.y.max(water_height + WATER_MARGIN);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn harbor_like() -> FlyCamera {
        FlyCamera::from_camera(&Camera {
            position: DVec3::new(0.0, 3.0, 22.0),
            target: DVec3::new(0.0, 0.8, 0.0),
            fov_y: 50f64.to_radians(),
        })
    }

    #[test]
    fn the_fly_camera_looks_where_the_camera_looked() {
        let fly = harbor_like();
        let expected = (DVec3::new(0.0, 0.8, 0.0) - DVec3::new(0.0, 3.0, 22.0)).normalize();
        assert!((fly.forward() - expected).length() < 1e-12, "{} against {expected}", fly.forward());
        let camera = fly.camera();
        assert!(camera.problem(0.0, 0.0).is_none());
    }

    #[test]
    fn w_moves_along_the_heading_and_shift_is_faster() {
        let mut fly = harbor_like();
        let start = fly.position;
        fly.fly(Held { forward: true, ..Held::default() }, 1.0, 0.0);
        let moved = fly.position - start;
        assert!((moved.length() - SPEED).abs() < 1e-9 && moved.y.abs() < 1e-12 && moved.z < 0.0, "{moved}");
        let before = fly.position;
        fly.fly(Held { forward: true, fast: true, ..Held::default() }, 1.0, 0.0);
        assert!(((fly.position - before).length() - SPEED * FAST).abs() < 1e-9);
        // Sideways: D moves to the camera's right (+x when looking along -z).
        let before = fly.position;
        fly.fly(Held { right: true, ..Held::default() }, 0.5, 0.0);
        assert!((fly.position - before).x > 0.0);
    }

    #[test]
    fn the_camera_never_goes_into_the_water() {
        let mut fly = harbor_like();
        for _ in 0..100 {
            fly.fly(Held { down: true, fast: true, ..Held::default() }, 0.5, 0.0);
            assert!(fly.position.y >= WATER_MARGIN - 1e-12, "{}", fly.position.y);
        }
        assert!((fly.position.y - WATER_MARGIN).abs() < 1e-12);
        assert!(fly.camera().problem(0.0, 0.0).is_none());
    }

    #[test]
    fn looking_stops_short_of_straight_up_or_down() {
        let mut fly = harbor_like();
        fly.look(0.0, 1e6);
        assert!((fly.pitch + MAX_PITCH).abs() < 1e-12);
        assert!(fly.camera().problem(0.0, 0.0).is_none(), "a camera looking down is still valid");
        fly.look(0.0, -2e6);
        assert!((fly.pitch - MAX_PITCH).abs() < 1e-12);
        let yaw = fly.yaw;
        fly.look(100.0, 0.0);
        assert!(fly.yaw < yaw, "moving the mouse right turns right");
    }
}
