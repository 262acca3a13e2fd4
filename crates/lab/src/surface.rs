//! The water's surface as the reference and the truth meet it: the plane
//! at the rest height, or, for displaced water, the Gerstner surface the
//! mesh follows, unfaded (the mesh fades the waves its vertices are too far
//! apart to follow; the truth does not).
//!
//! The displaced surface is S(x0) = x0 + (dx, height, dz)(x0) over the rest
//! positions x0 (`optics::gerstner`, evaluated as the GPU evaluates it, in
//! f32, at the same phase). An eye ray meets it where its height equals the
//! surface's under it; the rest position under a point is found by a fixed
//! point, x0 = xz - D(x0), which contracts by at most choppiness x sum(A |k|)
//! < 1 (the scene check refuses the rest).

use glam::{DVec2, DVec3, Vec2, Vec4};

use waterline::optics;
use waterline::passes::FrameUniforms;
use waterline::scene::Water;

/// Where an eye ray met the water.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    /// The point, eye-relative.
    pub point: DVec3,
    /// Its distance along the eye ray.
    pub distance: f64,
    /// The rest position it was moved from, eye-relative xz: where the
    /// normal map is read.
    pub rest: DVec2,
}

/// The frame's water surface (eye-relative).
#[derive(Clone, Debug)]
pub struct WaterSurface {
    /// The rest height, h - C.y.
    height: f64,
    /// How far the surface rises above and falls below it (0: flat).
    crest: f64,
    waves: Vec<Vec4>,
    choppiness: f32,
    time: f32,
    /// The eye's position in the waves' frame, within one tile (metres).
    origin: Vec2,
    /// A bound on the surface's slope over xz, for the march's steps.
    max_slope: f64,
    /// The shortest wavelength, for the march's smallest step.
    shortest: f64,
    /// The normal-map coordinate under the eye, and 1 / the tile's size.
    pub wave_origin: Vec2,
    pub inverse_tile: f32,
}

impl WaterSurface {
    /// The surface of the frame whose uniforms are `uniforms` over `water`.
    pub fn new(water: &Water, uniforms: &FrameUniforms) -> WaterSurface {
        let wave_origin = Vec2::new(uniforms.water_grid[2], uniforms.water_grid[3]);
        let inverse_tile = uniforms.wave_params[0];
        let count = uniforms.displacement[1] as usize;
        WaterSurface {
            height: uniforms.water_height as f64,
            crest: uniforms.displacement[3] as f64,
            waves: uniforms.waves[..count].iter().map(|w| Vec4::from(*w)).collect(),
            choppiness: uniforms.displacement[0],
            time: uniforms.time,
            // As water.vert forms it.
            origin: wave_origin / inverse_tile,
            max_slope: water.max_slope(),
            shortest: water
                .waves
                .iter()
                .map(|w| std::f64::consts::TAU / w.wave_vector.length())
                .fold(f64::INFINITY, f64::min),
            wave_origin,
            inverse_tile,
        }
    }

    pub fn displaced(&self) -> bool {
        self.crest > 0.0
    }

    /// The normal-map coordinate of the rest position `rest` (eye-relative xz).
    pub fn wave_uv(&self, rest: DVec2) -> Vec2 {
        self.wave_origin + Vec2::new(rest.x as f32, rest.y as f32) * self.inverse_tile
    }

    /// The displacement (dx, height, dz) of the water point at rest at
    /// `rest` (eye-relative xz).
    pub fn displacement(&self, rest: DVec2) -> DVec3 {
        let position = self.origin + Vec2::new(rest.x as f32, rest.y as f32);
        self.waves
            .iter()
            .map(|&w| optics::gerstner(w, self.choppiness, position, self.time))
            .sum::<glam::Vec3>()
            .as_dvec3()
    }

    /// The rest position whose displaced point lies over `xz`, starting
    /// from `guess`; and the surface's height there (eye-relative). The
    /// fixed point contracts by choppiness x sum(A |k|), slowly near the
    /// folding limit, so after 16 steps Newton's method takes over, with the
    /// Jacobian of x0 + D(x0) by central differences.
    fn under(&self, xz: DVec2, guess: DVec2) -> (DVec2, f64) {
        // Without choppiness the water moves only up and down.
        if self.choppiness == 0.0 {
            return (xz, self.height + self.displacement(xz).y);
        }
        let moved = |rest: DVec2| {
            let d = self.displacement(rest);
            rest + DVec2::new(d.x, d.z)
        };
        const CLOSE: f64 = 1e-7;
        let mut rest = guess;
        for step in 0..48 {
            let miss = moved(rest) - xz;
            if miss.length() < CLOSE {
                break;
            }
            rest = if step < 16 {
                rest - miss
            } else {
                let e = self.shortest * 1e-4;
                let column = |axis: DVec2| (moved(rest + axis * e) - moved(rest - axis * e)) / (2.0 * e);
                let jacobian = glam::DMat2::from_cols(column(DVec2::X), column(DVec2::Y));
                rest - jacobian.inverse() * miss
            };
        }
        (rest, self.height + self.displacement(rest).y)
    }

    /// Where the eye ray along the unit direction `dir` first meets the
    /// water; None when it does not fall to it.
    pub fn meet(&self, dir: DVec3) -> Option<SurfacePoint> {
        if dir.y >= 0.0 {
            return None;
        }
        if !self.displaced() {
            let distance = self.height / dir.y;
            let point = dir * distance;
            return Some(SurfacePoint { point, distance, rest: DVec2::new(point.x, point.z) });
        }
        // From the crests' plane down to the troughs': the camera is above
        // the highest crest (the scene check), so the ray starts above the
        // water. Each step is at most the ray's gap above the surface over
        // the fastest the gap can close (the ray's fall plus the steepest
        // slope times its run), so no crest is stepped over, and at least a
        // 64th of the shortest wavelength's run, past which only a sliver
        // of a crest can hide; the crossing is then bisected. A ray that has
        // not crossed in 4096 steps (one grazing the horizon) is bisected
        // between where it got to and the troughs' plane, where it is under
        // the water.
        let run = (dir.x * dir.x + dir.z * dir.z).sqrt();
        let closing = -dir.y + self.max_slope * run;
        let smallest = self.shortest / 64.0 / run.max(1e-9);
        let (start, end) = ((self.height + self.crest) / dir.y, (self.height - self.crest) / dir.y);
        let at = |t: f64, guess: DVec2| {
            let p = dir * t;
            let (rest, surface) = self.under(DVec2::new(p.x, p.z), guess);
            (p.y - surface, rest)
        };
        let mut t = start;
        let (mut gap, mut rest) = at(t, DVec2::new(dir.x, dir.z) * t);
        if gap <= 0.0 {
            return Some(SurfacePoint { point: dir * t, distance: t, rest });
        }
        let mut steps = 0;
        let (below, below_rest) = loop {
            let next = if steps < 4096 { (t + (gap / closing).max(smallest)).min(end) } else { end };
            let (next_gap, next_rest) = at(next, rest);
            if next_gap <= 0.0 || next >= end {
                break (next, next_rest);
            }
            (t, gap, rest) = (next, next_gap, next_rest);
            steps += 1;
        };
        // Bisect [t, below]: above the water at t, under it (or at the
        // troughs' plane) at below.
        let (mut above, mut below, mut below_rest) = (t, below, below_rest);
        for _ in 0..40 {
            let mid = 0.5 * (above + below);
            let (g, r) = at(mid, below_rest);
            if g > 0.0 {
                above = mid;
            } else {
                below = mid;
                below_rest = r;
            }
        }
        let (_, r) = at(below, below_rest);
        Some(SurfacePoint { point: dir * below, distance: below, rest: r })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn surface(choppiness: f32) -> WaterSurface {
        let waves = vec![Vec4::new(1.0, 0.3, 0.2, 3.0), Vec4::new(-0.4, 2.0, 0.1, 4.0)];
        let sines: f64 = waves.iter().map(|w| (w.z * Vec2::new(w.x, w.y).length()) as f64).sum();
        WaterSurface {
            height: -3.0,
            crest: 0.3,
            waves,
            choppiness,
            time: 1.5,
            origin: Vec2::new(2.0, 5.0),
            max_slope: sines / (1.0 - choppiness as f64 * sines),
            shortest: std::f64::consts::TAU / 2.04,
            wave_origin: Vec2::ZERO,
            inverse_tile: 1.0 / 24.0,
        }
    }

    #[test]
    fn the_met_point_lies_on_the_displaced_surface() {
        // Up to 0.96 of the folding limit (sum(A |k|) is 0.413 here).
        for choppiness in [0.0, 0.5, 0.9, 2.33] {
            let s = surface(choppiness);
            let rays = [
                DVec3::new(0.1, -0.5, -1.0),
                DVec3::new(-0.3, -0.08, -1.0),
                DVec3::new(0.7, -0.02, 0.4),
                // Grazing the horizon: thousands of steps to the crossing.
                DVec3::new(0.2, -1e-4, -1.0),
            ];
            for (i, dir) in rays.into_iter().enumerate() {
                let dir = dir.normalize();
                let met = s.meet(dir).expect("a falling ray meets the water");
                // The rest position's displaced point is the met point.
                let moved = DVec3::new(met.rest.x, s.height, met.rest.y) + s.displacement(met.rest);
                assert!(
                    (moved - met.point).length() < 1e-4,
                    "choppiness {choppiness}, ray {i}: the surface point {moved} is not the met point {}",
                    met.point
                );
                // Nothing of the ray before it is under the water.
                for k in 1..200 {
                    let p = met.point * (k as f64 / 200.0);
                    let (_, h) = s.under(DVec2::new(p.x, p.z), DVec2::new(p.x, p.z));
                    assert!(p.y >= h - 1e-5, "choppiness {choppiness}, ray {i}: the ray is under the water before it");
                }
            }
        }
    }
}
