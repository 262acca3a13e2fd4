//! What a method's lookups are measured by against the truth: the lookup
//! error in map pixels and as an angle at P, the gap along the waterlines,
//! the contact lines, FLIP of the reflected colour, lookups outside the
//! map; and its whole picture's FLIP against the traced reference; counted
//! per viewpoint and pooled.

use glam::Vec2;

use super::truth::{inside, MapFrame, Truth};
use super::{ErrorSummary, BAND_DISTANCE, CONTACT_DISTANCE, HEAT_MAP_MAX_PX};
use crate::raytrace::SceneTracer;
use crate::stats;
use waterline::gpu::readback::FloatImage;
use waterline::output;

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
    /// The angle at P between the looked-up point and R', degrees.
    pub(super) angles_deg: Vec<f64>,
    /// The final picture's FLIP against the reference, over the water
    /// pixels, and against the reference of one ray per pixel centre.
    pub(super) picture: PictureError,
    pub(super) centre: PictureError,
    /// HDR-FLIP of the final picture's radiance against the reference's,
    /// over the water pixels (`lab::hdr_flip`).
    pub(super) picture_hdr: PictureError,
    /// The reflected colour the lookup read against the traced reflection.
    pub(super) reflection: PictureError,
    /// Whether the lookup reads the reflection map, so that the figures of
    /// the lookup in the map apply (not for the screen-space methods).
    pub(super) in_map: bool,
    /// Screen-space methods: water pixels, and those the march had no
    /// answer for.
    pub(super) ssr_water: usize,
    pub(super) ssr_misses: usize,
    /// The change over the frames after it (`--flicker`).
    pub(super) flicker: super::flicker::Flicker,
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
    /// The errors over the regions of the water (`regions`), per viewpoint.
    pub(super) regions: super::regions::RegionTallies,
}

impl Tally {
    /// The counts of `errors`, with the lookup's FLIP over the water pixels.
    pub(super) fn of(errors: &MethodErrors, lookup: &PictureError, pictures: [PictureError; 3]) -> Tally {
        let [picture, centre, reflection] = pictures;
        Tally {
            flip_sum: lookup.sum,
            flip_pixels: lookup.count,
            picture,
            centre,
            reflection,
            in_map: true,
            ..errors.counts.clone()
        }
    }

    /// A screen-space method's: its pictures' figures and its coverage;
    /// none of the lookup in the map.
    pub(super) fn screen_space(pictures: [PictureError; 2], coverage: crate::ssr::SsrCoverage) -> Tally {
        let [picture, centre] = pictures;
        Tally { picture, centre, ssr_water: coverage.water, ssr_misses: coverage.misses, ..Tally::default() }
    }

    pub(super) fn add(&mut self, other: &Tally) {
        self.errors_px.extend_from_slice(&other.errors_px);
        self.angles_deg.extend_from_slice(&other.angles_deg);
        self.picture.add(&other.picture);
        self.centre.add(&other.centre);
        self.picture_hdr.add(&other.picture_hdr);
        self.reflection.add(&other.reflection);
        self.in_map = other.in_map;
        self.ssr_water += other.ssr_water;
        self.ssr_misses += other.ssr_misses;
        self.flicker.add(&other.flicker);
        self.band += other.band;
        self.band_sky += other.band_sky;
        self.band_wrong += other.band_wrong;
        self.contact += other.contact;
        self.contact_sky += other.contact_sky;
        self.outside += other.outside;
        self.valid += other.valid;
        self.flip_sum += other.flip_sum;
        self.flip_pixels += other.flip_pixels;
        self.regions.add(&other.regions);
    }

    pub(super) fn errors(&self) -> ErrorSummary {
        summary(&self.errors_px)
    }

    pub(super) fn angles(&self) -> ErrorSummary {
        summary(&self.angles_deg)
    }

    pub(super) fn flip_mean(&self) -> f64 {
        self.flip_sum / self.flip_pixels.max(1) as f64
    }
}

pub(super) fn summary(values: &[f64]) -> ErrorSummary {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    ErrorSummary {
        mean: sorted.iter().sum::<f64>() / sorted.len().max(1) as f64,
        p95: stats::quantile(&sorted, 0.95),
        max: sorted.last().copied().unwrap_or(f64::NAN),
    }
}

/// Bins of the picture's FLIP histogram over 0..1: its p95 is read from
/// them, to a thousandth, without keeping every pixel's error.
const PICTURE_BINS: usize = 1000;

/// FLIP of a picture against the reference over some pixels: their sum
/// and histogram, which pool over viewpoints.
#[derive(Clone, Debug, Default)]
pub(super) struct PictureError {
    sum: f64,
    count: usize,
    bins: Vec<u64>,
}

impl PictureError {
    /// FLIP of `picture` against `reference` over `pixels`.
    pub(super) fn of(reference: &image::RgbImage, picture: &image::RgbImage, pixels: &[(u32, u32)]) -> PictureError {
        PictureError::of_each(reference, picture, &[pixels]).pop().expect("one set")
    }

    /// The same over each set of pixels, from one FLIP of the picture.
    pub(super) fn of_each(
        reference: &image::RgbImage,
        picture: &image::RgbImage,
        sets: &[&[(u32, u32)]],
    ) -> Vec<PictureError> {
        PictureError::of_error_map(&stats::flip_error(reference, picture), reference.width(), sets)
    }

    /// HDR-FLIP of `radiance` against the reference over each set of
    /// pixels, from one HDR-FLIP of the picture.
    pub(super) fn of_radiance_each(
        reference: &crate::hdr_flip::HdrFlipReference,
        radiance: &[glam::Vec3],
        width: u32,
        sets: &[&[(u32, u32)]],
    ) -> Vec<PictureError> {
        PictureError::of_error_map(&reference.error(radiance), width, sets)
    }

    /// An error map (`width` wide, row by row) over `pixels`.
    pub(super) fn of_map(error: &[f32], width: u32, pixels: &[(u32, u32)]) -> PictureError {
        PictureError::of_error_map(error, width, &[pixels]).pop().expect("one set")
    }

    /// An error map (`width` wide, row by row) over each set of pixels.
    fn of_error_map(error: &[f32], width: u32, sets: &[&[(u32, u32)]]) -> Vec<PictureError> {
        sets.iter()
            .map(|pixels| {
                let mut result = PictureError { bins: vec![0; PICTURE_BINS], ..Default::default() };
                for &(x, y) in pixels.iter() {
                    let e = error[(y * width + x) as usize] as f64;
                    result.sum += e;
                    result.count += 1;
                    result.bins[((e * PICTURE_BINS as f64) as usize).min(PICTURE_BINS - 1)] += 1;
                }
                result
            })
            .collect()
    }

    /// How many pixels it is over.
    pub(super) fn pixels(&self) -> usize {
        self.count
    }

    pub(super) fn add(&mut self, other: &PictureError) {
        self.sum += other.sum;
        self.count += other.count;
        if self.bins.is_empty() {
            self.bins = vec![0; PICTURE_BINS];
        }
        self.bins.iter_mut().zip(&other.bins).for_each(|(a, b)| *a += b);
    }

    pub(super) fn mean(&self) -> f64 {
        if self.count == 0 {
            f64::NAN
        } else {
            self.sum / self.count as f64
        }
    }

    /// The 95th percentile: the upper edge of the bin where it falls.
    pub(super) fn p95(&self) -> f64 {
        let target = (0.95 * self.count as f64).ceil() as u64;
        let mut seen = 0;
        for (i, n) in self.bins.iter().enumerate() {
            seen += n;
            if seen >= target.max(1) {
                return (i + 1) as f64 / PICTURE_BINS as f64;
            }
        }
        f64::NAN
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
        // The angle to the true hit, where R' meets geometry (where it meets
        // the sky, a lookup of the sky reads it along the eye's ray to the
        // looked-up point, off R' by that point's parallax: not a hit).
        if truth.hit.is_some() {
            let shown = frame.shown_direction(truth.surface_point, uv);
            errors.angles_deg.push(shown.dot(truth.reflect_dir).clamp(-1.0, 1.0).acos().to_degrees());
        }
        let c = frame.reflection.bilinear(uv, false).truncate();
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
