//! The water: its waves, how its surface moves, and what of them the
//! renderer can render (`Water::wave_problem`).

use glam::{DVec2, Vec3};

/// One sine of the height map, its wave vector snapped to the tile's lattice.
#[derive(Clone, Copy, Debug)]
pub struct Wave {
    pub amplitude: f64,
    /// Wave vector (radians per metre) in x and z.
    pub wave_vector: DVec2,
    /// Angular frequency from deep-water dispersion, `w = sqrt(g |k|)`.
    pub angular_frequency: f64,
}

/// How the water's surface moves (`water.displacement` in a scene file).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Displacement {
    /// The paper's water: a flat plane at the rest height, the waves in the
    /// normal map alone.
    Flat,
    /// The mesh moves with the waves, each a Gerstner wave
    /// (`crates/shaders/shaders-glsl/lib/waves.glsl`) whose horizontal motion is
    /// `choppiness` (0..1) times its amplitude.
    Gerstner { choppiness: f64 },
}

#[derive(Clone, Debug)]
pub struct Water {
    /// The plane y = height, to the horizon every way.
    pub height: f64,
    /// The projected grid's quads across and up the view.
    pub grid: [u32; 2],
    pub tile: f64,
    pub colour: Vec3,
    pub density: f64,
    pub ior: f64,
    pub typical_k: f64,
    pub waves: Vec<Wave>,
    pub displacement: Displacement,
    /// The wind speed (m/s, as Cox and Munk measured it, 12.5 m up) whose
    /// ripples, too small for the height map, spread the sun's glint; None:
    /// no glint, the sun only a disc in the reflected sky (the paper's).
    pub wind_speed: Option<f64>,
}

/// The fastest wind the glint takes, m/s: Cox and Munk measured up to
/// about 14 m/s; beyond a gale the sea is foam, which waterline does not
/// model.
pub const MAX_WIND_SPEED: f64 = 30.0;

/// The most waves the height-map shader takes (its push constants).
pub const MAX_WAVES: usize = 6;
pub(super) const GRAVITY: f64 = 9.81;

impl Water {
    /// The steepest slope the waves can reach, a bound on the surface's
    /// gradient: the sum of `A |k|`, over 1 - choppiness times that where
    /// the Gerstner crests sharpen (the normal's horizontal part is at most
    /// the sum, its vertical part at least 1 - choppiness times it). The
    /// reflection field of view follows from it.
    pub fn max_slope(&self) -> f64 {
        let sines = self.sine_slope();
        sines / (1.0 - self.choppiness() * sines).max(1e-9)
    }

    /// The mean square slope of the height map's waves, the sum of
    /// `(A |k|)^2 / 2` (Gerstner's sharpening aside).
    pub fn resolved_mean_square_slope(&self) -> f64 {
        self.waves.iter().map(|w| (w.amplitude * w.wave_vector.length()).powi(2) / 2.0).sum()
    }

    /// The slopes' variance per axis that the glint adds to what the normal
    /// map resolves, None without wind. Cox and Munk's clean sea has a mean
    /// square slope of 0.003 + 5.12e-3 W (both axes together); what the
    /// height map's waves already hold is taken off it, and the rest is
    /// split evenly between x and z (their up- and crosswind difference,
    /// 3.16e-3 W against 0.003 + 1.92e-3 W, is not modelled). Never below
    /// the sun disc's own spread (`optics::MIN_GLINT_VARIANCE`).
    pub fn unresolved_slope_variance(&self) -> Option<f64> {
        self.wind_speed.map(|w| {
            let total = 0.003 + 5.12e-3 * w;
            ((total - self.resolved_mean_square_slope()) / 2.0).max(crate::optics::MIN_GLINT_VARIANCE as f64)
        })
    }

    /// The sum of `A |k|`: the steepest slope of the waves as sines.
    pub fn sine_slope(&self) -> f64 {
        self.waves.iter().map(|w| w.amplitude * w.wave_vector.length()).sum()
    }

    /// The Gerstner waves' horizontal motion over their amplitude; 0 when the
    /// water is flat.
    pub fn choppiness(&self) -> f64 {
        match self.displacement {
            Displacement::Flat => 0.0,
            Displacement::Gerstner { choppiness } => choppiness,
        }
    }

    /// How far the surface rises above (and falls below) the rest height:
    /// the sum of the amplitudes when the mesh is displaced, else 0. The
    /// camera must be above it, the projected grid reaches past the screen
    /// by it, and the main view draws what rises above the troughs.
    pub fn crest(&self) -> f64 {
        match self.displacement {
            Displacement::Flat => 0.0,
            Displacement::Gerstner { .. } => self.waves.iter().map(|w| w.amplitude).sum(),
        }
    }

    /// The waves `height` times as high and `length` times as long, the
    /// tile with them (so each wave keeps its place on the tile's lattice),
    /// the frequencies from deep-water dispersion again: the trade-off's
    /// sweeps. Equal factors keep every slope; `length` 1 multiplies the
    /// slopes by `height`.
    pub fn scaled(&self, height: f64, length: f64) -> Water {
        let mut water = self.clone();
        water.tile *= length;
        for w in &mut water.waves {
            w.amplitude *= height;
            w.wave_vector /= length;
            w.angular_frequency = (GRAVITY * w.wave_vector.length()).sqrt();
        }
        water
    }

    /// This water displaced by Gerstner waves: its own choppiness if it is
    /// displaced already, else 0 (the waves move the mesh up and down only).
    pub fn displaced(&self) -> Water {
        let choppiness = self.choppiness();
        Water { displacement: Displacement::Gerstner { choppiness }, ..self.clone() }
    }

    /// What cannot be rendered of these waves, named: a slope beyond what
    /// the reflection can be widened to, or Gerstner waves that fold over
    /// themselves.
    pub fn wave_problem(&self) -> Option<String> {
        let folding = self.choppiness() * self.sine_slope();
        if folding >= 1.0 {
            return Some(format!(
                "water.choppiness = {} times the waves' summed slope sum(A |k|) = {:.3} is {folding:.3}: at 1 and above \
                 the Gerstner surface folds over itself; lower the choppiness or the amplitudes",
                self.choppiness(),
                self.sine_slope()
            ));
        }
        if self.max_slope() > MAX_SLOPE {
            return Some(format!(
                "the waves' steepest slope ({:.2}) is beyond {MAX_SLOPE} (63 degrees): the reflection cannot be widened \
                 that far",
                self.max_slope()
            ));
        }
        None
    }
}

/// The steepest wave slope waterline renders: the reflection map's field of
/// view is widened by twice its angle (`views::MapLayout`).
pub const MAX_SLOPE: f64 = 2.0;
