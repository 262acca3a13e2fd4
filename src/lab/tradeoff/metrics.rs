//! What a method's lookups are measured by against the truth: the lookup
//! error in map pixels, the gap along the waterlines, the contact lines,
//! FLIP, lookups outside the map; counted per viewpoint and pooled.

use glam::Vec2;

use super::truth::{bilinear, inside, MapFrame, Truth};
use super::{ErrorSummary, BAND_DISTANCE, CONTACT_DISTANCE, HEAT_MAP_MAX_PX};
use crate::gpu::readback::FloatImage;
use crate::lab::raytrace::SceneTracer;
use crate::lab::stats;
use crate::output;

/// Per-method results of the analysis frame: the heat map, the colour each
/// water pixel's lookup read, and the counts (with no FLIP yet).
pub(super) struct MethodErrors {
    pub(super) heat: image::RgbImage,
    pub(super) colour: Vec<[u8; 3]>,
    pub(super) counts: Tally,
}

/// One method's counts, over one viewpoint or pooled over several.
#[derive(Clone, Debug, Default)]
pub(super) struct Tally {
    pub(super) errors_px: Vec<f64>,
    pub(super) band: usize,
    pub(super) band_sky: usize,
    pub(super) band_wrong: usize,
    pub(super) contact: usize,
    pub(super) contact_sky: usize,
    pub(super) outside: usize,
    pub(super) valid: usize,
    /// FLIP summed over `flip_pixels` water pixels.
    pub(super) flip_sum: f64,
    pub(super) flip_pixels: usize,
}

impl Tally {
    /// The counts of `errors`, with its FLIP mean over its water pixels.
    pub(super) fn of(errors: &MethodErrors, flip_mean: f64, water_pixels: usize) -> Tally {
        Tally { flip_sum: flip_mean * water_pixels as f64, flip_pixels: water_pixels, ..errors.counts.clone() }
    }

    pub(super) fn add(&mut self, other: &Tally) {
        self.errors_px.extend_from_slice(&other.errors_px);
        self.band += other.band;
        self.band_sky += other.band_sky;
        self.band_wrong += other.band_wrong;
        self.contact += other.contact;
        self.contact_sky += other.contact_sky;
        self.outside += other.outside;
        self.valid += other.valid;
        self.flip_sum += other.flip_sum;
        self.flip_pixels += other.flip_pixels;
    }

    pub(super) fn errors(&self) -> ErrorSummary {
        let mut sorted = self.errors_px.clone();
        sorted.sort_by(f64::total_cmp);
        ErrorSummary {
            mean: sorted.iter().sum::<f64>() / sorted.len().max(1) as f64,
            p95: stats::quantile(&sorted, 0.95),
            max: sorted.last().copied().unwrap_or(f64::NAN),
        }
    }

    pub(super) fn flip_mean(&self) -> f64 {
        self.flip_sum / self.flip_pixels.max(1) as f64
    }
}

/// A rate over no pixels (an empty band) is not a number.
pub(super) fn rate(n: usize, of: usize) -> f64 {
    if of == 0 {
        f64::NAN
    } else {
        n as f64 / of as f64
    }
}

pub(super) fn method_errors(
    frame: &MapFrame,
    tracer: &SceneTracer,
    analysis: &FloatImage,
    pixels: &[(u32, u32)],
    truths: &[Option<Truth>],
) -> MethodErrors {
    let views = frame.views;
    let (width, height) = (views.output_size.width, views.output_size.height);
    let map = Vec2::new(views.reflection_size.width as f32, views.reflection_size.height as f32);
    let lut = nv_flip::magma_lut().to_vec();
    let mut heat = image::RgbImage::new(width, height);
    let mut colour = vec![[0u8; 3]; (width * height) as usize];
    let mut errors = Tally::default();
    for (&(x, y), truth) in pixels.iter().zip(truths) {
        let Some(truth) = truth else {
            heat.put_pixel(x, y, image::Rgb([40, 40, 60]));
            continue;
        };
        let t = analysis.at(x, y);
        let (uv, looked_up, unperturbed) = (Vec2::new(t[0], t[1]), t[2], t[3]);
        errors.valid += 1;
        if unperturbed < CONTACT_DISTANCE {
            errors.contact += 1;
            if looked_up >= views.sky_distance * 0.999 {
                errors.contact_sky += 1;
            }
        }
        if !inside(uv) {
            errors.outside += 1;
        }
        let c = bilinear(frame.reflection, uv, false).truncate();
        colour[(y * width + x) as usize] = c.to_array().map(output::srgb8);
        match (truth.uv, truth.hit) {
            (Some(true_uv), Some(_)) => {
                let e = ((uv - true_uv) * map).length() as f64;
                errors.errors_px.push(e);
                let level = ((e as f32 / HEAT_MAP_MAX_PX).clamp(0.0, 1.0) * 255.0) as usize;
                heat.put_pixel(x, y, image::Rgb([lut[3 * level], lut[3 * level + 1], lut[3 * level + 2]]));
            }
            _ => heat.put_pixel(x, y, image::Rgb([90, 90, 90])),
        }
        // The band: pixels whose true hit is near (along each waterline) and
        // shows in the reflection map, so that a lookup can find it.
        if let (Some(hit), Some(_)) = (truth.hit.filter(|h| h.distance < BAND_DISTANCE), truth.uv) {
            errors.band += 1;
            if looked_up >= views.sky_distance * 0.999 {
                errors.band_sky += 1;
            } else if frame.shown_object(tracer, uv).is_some_and(|object| object != hit.object) {
                // (A lookup the map shows as geometry where the tracer finds
                // none sits on a silhouette, within a texel: not counted.)
                errors.band_wrong += 1;
            }
        }
    }
    MethodErrors { heat, colour, counts: errors }
}

/// Mean FLIP error between two images over the listed pixels.
pub(super) fn flip_over(reference: &image::RgbImage, test: &image::RgbImage, pixels: &[(u32, u32)]) -> f64 {
    let width = reference.width();
    let error = stats::flip_error(reference, test);
    let sum: f64 = pixels.iter().map(|&(x, y)| error[(y * width + x) as usize] as f64).sum();
    sum / pixels.len().max(1) as f64
}
