//! From radiance to a picture: the exposure and the tone mapping, applied
//! to every HDR target at output (PNG files, the window) and in the same
//! way to the traced reference, so that the two are compared as a person
//! would see them. The GLSL copy is `crates/shaders/shaders-glsl/lib/picture.glsl`
//! (`tests/optics_gpu.rs` holds the two together).
//!
//! The renderer's colour targets hold linear radiance in half floats (16
//! bits per channel, up to 65504), so nothing is clamped before this last
//! step.

use glam::Vec3;

/// Linear to sRGB-encoded 8 bits, clamped to [0, 1]: the last step of
/// every picture, after its exposure and tone mapping (`picture::Picture`).
pub fn srgb8(linear: f32) -> u8 {
    let c = linear.clamp(0.0, 1.0);
    let s = if c <= 0.0031308 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0 + 0.5) as u8
}

/// An sRGB-encoded 8-bit level back to linear, `srgb8`'s inverse.
pub fn srgb8_to_linear(level: u8) -> f32 {
    let s = level as f32 / 255.0;
    if s <= 0.04045 {
        s / 12.92
    } else {
        ((s + 0.055) / 1.055).powf(2.4)
    }
}

/// How linear radiance, once exposed, is brought into the display's 0..1.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ToneMapping {
    /// Clamped to 0..1: what waterline always did, and the default, so a
    /// scene that stays within range looks as it did.
    #[default]
    Clamp,
    /// The ACES filmic curve as fitted by Narkowicz (2015), with his 0.6
    /// pre-exposure: `x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)` of
    /// `0.6 x`, per channel. It is the curve HDR-FLIP's default tone mapper
    /// uses (`lab::hdr_flip`), so the two see highlights alike.
    Aces,
}

impl ToneMapping {
    pub const ALL: [ToneMapping; 2] = [ToneMapping::Clamp, ToneMapping::Aces];

    /// Its name in scene files and reports.
    pub fn name(self) -> &'static str {
        match self {
            ToneMapping::Clamp => "clamp",
            ToneMapping::Aces => "aces",
        }
    }

    pub fn from_name(name: &str) -> Option<ToneMapping> {
        ToneMapping::ALL.into_iter().find(|t| t.name() == name)
    }

    /// The operator's index in the GLSL copy (`wl_picture`'s `tone_mapping`).
    pub fn index(self) -> u32 {
        self as u32
    }
}

/// The coefficients of ACES as FLIP writes it, `(a x^2 + b x + c) / (d x^2 +
/// e x + f)`: Narkowicz's fit with his 0.6 folded in.
pub const ACES: [f32; 6] = [0.6 * 0.6 * 2.51, 0.6 * 0.03, 0.0, 0.6 * 0.6 * 2.43, 0.6 * 0.59, 0.14];

/// ACES of one linear value (non-negative; negatives give 0).
pub fn aces(x: f32) -> f32 {
    // Bounded so that x^2 stays finite (the curve is 1 to f32's precision
    // long before).
    let x = x.clamp(0.0, 1e18);
    let [a, b, c, d, e, f] = ACES;
    ((a * x * x + b * x + c) / (d * x * x + e * x + f)).clamp(0.0, 1.0)
}

/// The exposure and the operator of a scene's pictures (`[picture]` in its
/// file).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Picture {
    /// Stops: radiance is multiplied by 2^exposure before tone mapping.
    pub exposure: f32,
    pub tone_mapping: ToneMapping,
}

impl std::fmt::Display for Picture {
    /// As reports name it: "aces at +0.5 stops".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} at {:+} stops", self.tone_mapping.name(), self.exposure)
    }
}

impl Picture {
    /// The multiplier of the exposure.
    pub fn scale(&self) -> f32 {
        self.exposure.exp2()
    }

    /// Linear radiance to linear display values in 0..1 (not NaN: a NaN
    /// channel shows as 0, as the GPU's clamp leaves it).
    pub fn map(&self, radiance: Vec3) -> Vec3 {
        let exposed = radiance * self.scale();
        let mapped = match self.tone_mapping {
            ToneMapping::Clamp => exposed,
            ToneMapping::Aces => Vec3::new(aces(exposed.x), aces(exposed.y), aces(exposed.z)),
        };
        let clean = |v: f32| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
        Vec3::new(clean(mapped.x), clean(mapped.y), clean(mapped.z))
    }

    /// Linear radiance to 8-bit sRGB, as the PNG files and the window show it.
    pub fn encode(&self, radiance: Vec3) -> [u8; 3] {
        self.map(radiance).to_array().map(srgb8)
    }

    /// A picture of linear radiance, row by row from the top, as 8-bit sRGB.
    pub fn image(&self, width: u32, height: u32, radiance: &[Vec3]) -> image::RgbImage {
        let bytes: Vec<u8> = radiance.iter().flat_map(|&c| self.encode(c)).collect();
        image::RgbImage::from_raw(width, height, bytes).expect("one colour per pixel")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aces_is_narkowicz_fit_and_monotonic() {
        // Narkowicz's form of the same curve, at 0.6 x.
        let narkowicz = |x: f32| {
            let x = 0.6 * x;
            (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)
        };
        let mut last = -1.0;
        for i in 0..2000 {
            let x = i as f32 * 0.01;
            let y = aces(x);
            assert!((y - narkowicz(x).min(1.0)).abs() < 1e-6, "at {x}: {y} against {}", narkowicz(x));
            assert!(y >= last, "not monotonic at {x}");
            last = y;
        }
        assert_eq!(aces(0.0), 0.0);
        assert!(aces(1e30) <= 1.0 && aces(1e30) > 0.99);
    }

    #[test]
    fn clamp_at_zero_exposure_is_the_old_output() {
        let picture = Picture::default();
        for v in [-1.0, 0.0, 0.001, 0.2, 0.5, 0.99, 1.0, 7.0, f32::INFINITY] {
            let expected = srgb8(v);
            assert_eq!(picture.encode(Vec3::splat(v)), [expected; 3], "at {v}");
        }
        assert_eq!(picture.encode(Vec3::NAN), [0; 3]);
    }

    #[test]
    fn exposure_is_in_stops() {
        let picture = Picture { exposure: -2.0, tone_mapping: ToneMapping::Clamp };
        assert!((picture.map(Vec3::splat(2.0)).x - 0.5).abs() < 1e-6);
        let aces = Picture { exposure: 1.0, tone_mapping: ToneMapping::Aces };
        assert!((aces.map(Vec3::splat(0.5)).x - super::aces(1.0)).abs() < 1e-6);
    }
}
