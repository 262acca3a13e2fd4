//! The regions of the water over which the picture's error is averaged:
//! where the reflections matter, apart from the whole water. The protocol
//! (docs/tradeoff.md, "The regions"):
//!
//! - the masks come from the truth traced at each water pixel, never from a
//!   method: **band**, R' meets geometry within [`BAND_DISTANCE`] of the
//!   water point and the reflection map shows it (the gap rate's band);
//!   **shown**, R' meets geometry the map shows; **hidden**, R' meets
//!   geometry the map does not show (occluded there, or outside it), which
//!   no lookup into the map can find; **water**, every water pixel. Band is
//!   inside shown; shown and hidden are apart; what is in neither meets the
//!   sky, or points below the horizon;
//! - an error map is computed once over the whole image (FLIP's filters see
//!   the neighbourhood a viewer sees), then averaged inside each mask;
//! - a region's figure is its mean over every viewpoint's pixels pooled,
//!   with its pixel count and, over two viewpoints or more, a 95 % interval
//!   over viewpoints; under [`MIN_REGION_PIXELS`] pixels it is not a number
//!   (written n/a, `null` in the JSON).

use std::collections::BTreeMap;

use serde::Serialize;

use super::truth::Truth;
use super::BAND_DISTANCE;

/// A region's figure over fewer pixels than this is not reported: a few
/// hundred pixels along one edge move its mean by more than the gaps
/// between methods.
pub const MIN_REGION_PIXELS: usize = 500;

/// A region of the water (the module's protocol).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Region {
    Band,
    Shown,
    Hidden,
    Water,
}

impl Region {
    pub const ALL: [Region; 4] = [Region::Band, Region::Shown, Region::Hidden, Region::Water];

    pub fn name(self) -> &'static str {
        match self {
            Region::Band => "band",
            Region::Shown => "shown",
            Region::Hidden => "hidden",
            Region::Water => "water",
        }
    }

    /// The region named `name`, if there is one.
    pub fn named(name: &str) -> Option<Region> {
        Region::ALL.into_iter().find(|r| r.name() == name)
    }

    /// Whether a water pixel whose truth is `truth` lies in the region.
    pub(super) fn contains(self, truth: &Option<Truth>) -> bool {
        let hit = truth.as_ref().and_then(|t| t.hit.map(|h| (h, t.uv.is_some())));
        match self {
            Region::Water => true,
            Region::Shown => matches!(hit, Some((_, true))),
            Region::Hidden => matches!(hit, Some((_, false))),
            Region::Band => matches!(hit, Some((h, true)) if h.distance < BAND_DISTANCE),
        }
    }
}

/// One viewpoint's masks: the pixels of each region, and the band's pixels
/// by the name of the object their R' meets (objects of one name pooled).
pub(super) struct Masks {
    regions: [Vec<(u32, u32)>; 4],
    pub(super) band_by_object: BTreeMap<String, Vec<(u32, u32)>>,
}

impl Masks {
    /// The masks of the water pixels `pixels`, whose truths are `truths`;
    /// `object_names[i]` names the tracer's object `i`.
    pub(super) fn of(pixels: &[(u32, u32)], truths: &[Option<Truth>], object_names: &[&str]) -> Masks {
        let regions = Region::ALL
            .map(|region| pixels.iter().zip(truths).filter(|(_, t)| region.contains(t)).map(|(p, _)| *p).collect());
        let mut band_by_object: BTreeMap<String, Vec<(u32, u32)>> = BTreeMap::new();
        for (p, truth) in pixels.iter().zip(truths) {
            if let (true, Some(hit)) = (Region::Band.contains(truth), truth.as_ref().and_then(|t| t.hit)) {
                band_by_object.entry(object_names[hit.object].to_string()).or_default().push(*p);
            }
        }
        Masks { regions, band_by_object }
    }

    pub(super) fn get(&self, region: Region) -> &[(u32, u32)] {
        &self.regions[region as usize]
    }
}

/// A per-pixel error's sum and count inside one mask, per viewpoint: they
/// pool over viewpoints and give the interval between them.
#[derive(Clone, Debug, Default)]
pub(super) struct RegionTally {
    viewpoints: Vec<(f64, usize)>,
}

impl RegionTally {
    /// One viewpoint's `error` (a map `width` wide, row by row) over `pixels`.
    pub(super) fn of(error: &[f32], width: u32, pixels: &[(u32, u32)]) -> RegionTally {
        let sum = pixels.iter().map(|&(x, y)| error[(y * width + x) as usize] as f64).sum();
        RegionTally { viewpoints: vec![(sum, pixels.len())] }
    }

    pub(super) fn add(&mut self, other: &RegionTally) {
        self.viewpoints.extend_from_slice(&other.viewpoints);
    }

    pub(super) fn figure(&self) -> RegionFigure {
        let pixels = self.viewpoints.iter().map(|v| v.1).sum();
        if pixels < MIN_REGION_PIXELS {
            return RegionFigure { pixels, mean: f64::NAN, ci95_low: f64::NAN, ci95_high: f64::NAN };
        }
        // FLIP and HDR-FLIP lie in [0, 1], and so does the interval (clamp
        // keeps a NaN, where max would not).
        let (mean, low, high) = crate::stats::pooled_mean_interval(&self.viewpoints);
        RegionFigure { pixels, mean, ci95_low: low.clamp(0.0, 1.0), ci95_high: high.clamp(0.0, 1.0) }
    }
}

/// One error over one region: the mean over its pixels pooled over the
/// viewpoints, with the 95 % interval over viewpoints (NaN, written null,
/// with one viewpoint; clamped to FLIP's [0, 1]), and how many pixels it is
/// over. The mean is NaN
/// under `MIN_REGION_PIXELS` pixels.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct RegionFigure {
    pub pixels: usize,
    pub mean: f64,
    pub ci95_low: f64,
    pub ci95_high: f64,
}

impl RegionFigure {
    /// "0.1234 [0.1100, 0.1300]", or "0.1234" with one viewpoint, or
    /// "n/a" under `MIN_REGION_PIXELS` pixels.
    pub fn text(&self) -> String {
        match (self.mean.is_finite(), self.ci95_low.is_finite()) {
            (false, _) => "n/a".into(),
            (true, false) => format!("{:.4}", self.mean),
            (true, true) => format!("{:.4} [{:.4}, {:.4}]", self.mean, self.ci95_low, self.ci95_high),
        }
    }
}

/// A method's errors by region, pooled over viewpoints.
#[derive(Clone, Debug, Default)]
pub(super) struct RegionTallies {
    /// FLIP of the picture, HDR-FLIP of its radiance, and FLIP of the
    /// reflected colour the lookup read against a perfect lookup's (the
    /// lookup's own error; none for the screen-space methods), each by
    /// region in `Region::ALL`'s order.
    pub(super) picture: [RegionTally; 4],
    pub(super) picture_hdr: [RegionTally; 4],
    pub(super) lookup: Option<[RegionTally; 4]>,
    /// The picture's FLIP over the band, by object name.
    pub(super) band_by_object: BTreeMap<String, RegionTally>,
}

impl RegionTallies {
    /// One viewpoint's: the error maps over `masks`.
    pub(super) fn of(
        masks: &Masks,
        width: u32,
        (picture, picture_hdr, lookup): (&[f32], &[f32], Option<&[f32]>),
    ) -> RegionTallies {
        let by_region = |error: &[f32]| Region::ALL.map(|r| RegionTally::of(error, width, masks.get(r)));
        RegionTallies {
            picture: by_region(picture),
            picture_hdr: by_region(picture_hdr),
            lookup: lookup.map(by_region),
            band_by_object: masks
                .band_by_object
                .iter()
                .map(|(name, pixels)| (name.clone(), RegionTally::of(picture, width, pixels)))
                .collect(),
        }
    }

    pub(super) fn add(&mut self, other: &RegionTallies) {
        let add = |a: &mut [RegionTally; 4], b: &[RegionTally; 4]| a.iter_mut().zip(b).for_each(|(a, b)| a.add(b));
        add(&mut self.picture, &other.picture);
        add(&mut self.picture_hdr, &other.picture_hdr);
        match (&mut self.lookup, &other.lookup) {
            (Some(a), Some(b)) => add(a, b),
            (None, Some(b)) => self.lookup = Some(b.clone()),
            _ => {}
        }
        for (name, tally) in &other.band_by_object {
            self.band_by_object.entry(name.clone()).or_default().add(tally);
        }
    }

    pub(super) fn figures(&self) -> RegionFigures {
        let by_name = |tallies: &[RegionTally; 4]| {
            Region::ALL.iter().zip(tallies).map(|(r, t)| (r.name().to_string(), t.figure())).collect()
        };
        RegionFigures {
            picture_flip: by_name(&self.picture),
            picture_hdr_flip: by_name(&self.picture_hdr),
            lookup_flip: self.lookup.as_ref().map(by_name).unwrap_or_default(),
            band_picture_flip_by_object: self.band_by_object.iter().map(|(n, t)| (n.clone(), t.figure())).collect(),
        }
    }
}

/// tradeoff.json's `methods.<name>.regions`.
#[derive(Clone, Debug, Default, Serialize)]
pub struct RegionFigures {
    /// By region name (band, shown, hidden, water).
    pub picture_flip: BTreeMap<String, RegionFigure>,
    pub picture_hdr_flip: BTreeMap<String, RegionFigure>,
    /// The lookup's own error in the map (empty for the screen-space methods).
    pub lookup_flip: BTreeMap<String, RegionFigure>,
    /// The picture's FLIP over each object's own band, by object name.
    pub band_picture_flip_by_object: BTreeMap<String, RegionFigure>,
}

impl RegionFigures {
    /// The picture's FLIP over `region`.
    pub fn picture(&self, region: Region) -> RegionFigure {
        self.picture_flip[region.name()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raytrace::Hit;
    use glam::{DVec3, Vec2, Vec3};

    /// A water pixel's truth: R' meets object `object` at `distance` (None:
    /// the sky), shown in the map or not.
    fn truth(hit: Option<(usize, f64)>, shown: bool) -> Option<Truth> {
        let hit =
            hit.map(|(object, distance)| Hit { distance, point: DVec3::ZERO, normal: DVec3::Y, object, triangle: 0 });
        Some(Truth {
            uv: shown.then_some(Vec2::splat(0.5)),
            hit,
            colour: Vec3::ZERO,
            surface_point: DVec3::ZERO,
            reflect_dir: DVec3::Y,
        })
    }

    #[test]
    fn the_masks_follow_the_truth() {
        let pixels: Vec<(u32, u32)> = (0..7).map(|x| (x, 0)).collect();
        let truths = vec![
            truth(Some((0, 0.5)), true),  // band (post)
            truth(Some((1, 0.9)), true),  // band (boat)
            truth(Some((0, 1.0)), true),  // shown, at the band's distance: not in it
            truth(Some((1, 0.2)), false), // hidden, however near
            truth(Some((0, 30.0)), false),
            truth(None, true), // the sky
            None,              // below the horizon
        ];
        let masks = Masks::of(&pixels, &truths, &["post", "boat"]);
        let xs = |r: Region| masks.get(r).iter().map(|p| p.0).collect::<Vec<_>>();
        assert_eq!(xs(Region::Band), [0, 1]);
        assert_eq!(xs(Region::Shown), [0, 1, 2]);
        assert_eq!(xs(Region::Hidden), [3, 4]);
        assert_eq!(xs(Region::Water), [0, 1, 2, 3, 4, 5, 6]);
        assert_eq!(masks.band_by_object["post"], [(0, 0)]);
        assert_eq!(masks.band_by_object["boat"], [(1, 0)]);
        assert_eq!(Region::named("hidden"), Some(Region::Hidden));
        assert_eq!(Region::named("contact"), None);
        // The Pareto plot's axes are the regions and the lookup's error.
        let axes: Vec<&str> = std::iter::once("lookup").chain(Region::ALL.iter().map(|r| r.name())).collect();
        assert_eq!(super::super::TradeoffOptions::PARETO_ERRORS.to_vec(), axes);
    }

    /// The synthetic test of the protocol: a post's reflection in calm
    /// water, and a lookup that reads it `shift` map pixels too far down, as
    /// typical's does at the base, so that the sky shows in the top `shift`
    /// rows of the band under the post. On a 0/1 error map (the pixel is
    /// wrong) the band's figure must be exactly shift / band rows, and the
    /// whole water's that diluted by the band's share; with FLIP, each row
    /// shifted must add one band row's share of the FLIP between the post's
    /// colour and the sky's.
    #[test]
    fn a_lookup_shifted_by_a_known_amount_gives_the_band_error_it_should() {
        let (width, height) = (256u32, 192u32);
        // The waterline at row 64; the post's reflection spans columns
        // 96..160 below it; the band is its first 32 rows (true hits within
        // the band's distance), then 64 more rows of the post further off.
        let (waterline, post, band_rows, post_rows) = (64u32, 96..160u32, 32u32, 96u32);
        let pixels: Vec<(u32, u32)> = (waterline..height).flat_map(|y| (0..width).map(move |x| (x, y))).collect();
        let truths: Vec<Option<Truth>> = pixels
            .iter()
            .map(|&(x, y)| {
                let below = y - waterline;
                if post.contains(&x) && below < post_rows {
                    // 1 m along R' per band's height.
                    truth(Some((0, below as f64 / band_rows as f64)), true)
                } else {
                    truth(None, true)
                }
            })
            .collect();
        let masks = Masks::of(&pixels, &truths, &["post"]);
        assert_eq!(masks.get(Region::Band).len(), (post.len() as u32 * band_rows) as usize);

        let (sky, wood) = (image::Rgb([150u8, 180, 220]), image::Rgb([70u8, 45, 30]));
        let reflection = |shift: u32| {
            image::RgbImage::from_fn(width, height, |x, y| {
                let on_post = post.contains(&x) && y >= waterline + shift && y < waterline + post_rows;
                if y >= waterline && on_post {
                    wood
                } else {
                    sky
                }
            })
        };
        let reference = reflection(0);
        let uniform_flip = crate::stats::flip_error(
            &image::RgbImage::from_pixel(64, 64, sky),
            &image::RgbImage::from_pixel(64, 64, wood),
        )[32 * 64 + 32] as f64;
        let mut band_flip = Vec::new();
        for shift in [1u32, 2, 4, 8, 16, 24] {
            let picture = reflection(shift);
            let wrong: Vec<f32> =
                reference.pixels().zip(picture.pixels()).map(|(a, b)| if a == b { 0.0 } else { 1.0 }).collect();
            let band = RegionTally::of(&wrong, width, masks.get(Region::Band)).figure();
            let water = RegionTally::of(&wrong, width, masks.get(Region::Water)).figure();
            let expected = shift as f64 / band_rows as f64;
            assert!((band.mean - expected).abs() < 1e-12, "shift {shift}: band {} against {expected}", band.mean);
            let share = band.pixels as f64 / water.pixels as f64;
            assert!((water.mean - expected * share).abs() < 1e-12, "shift {shift}: water {}", water.mean);

            // FLIP, over the whole picture, then inside the masks: the
            // whole water's figure is the band's diluted by the band's share
            // (FLIP's filters spill a little past the band's edges).
            let flip = crate::stats::flip_error(&reference, &picture);
            let band = RegionTally::of(&flip, width, masks.get(Region::Band)).figure();
            let water = RegionTally::of(&flip, width, masks.get(Region::Water)).figure();
            let diluted = band.mean * share;
            assert!(
                (water.mean - diluted).abs() < 0.15 * diluted,
                "shift {shift}: water FLIP {:.4} against the band's {:.4} diluted to {diluted:.4}",
                water.mean,
                band.mean
            );
            band_flip.push((shift, band.mean));
        }
        // FLIP grows with the shift; at the moved edge it adds a constant
        // (its edge and filter terms), so past the filters' width (a few
        // pixels) each row shifted adds one band row's share of the FLIP
        // between the post's colour and the sky's, within 5 %.
        assert!(band_flip.windows(2).all(|w| w[1].1 > w[0].1), "band FLIP does not grow with the shift: {band_flip:?}");
        for w in band_flip.windows(2).filter(|w| w[0].0 >= 8) {
            let ((s0, f0), (s1, f1)) = (w[0], w[1]);
            let expected = (s1 - s0) as f64 / band_rows as f64 * uniform_flip;
            assert!(
                ((f1 - f0) - expected).abs() < 0.05 * expected,
                "shift {s0} to {s1}: band FLIP rose {:.4}, against {expected:.4}",
                f1 - f0
            );
        }
    }

    #[test]
    fn regions_pool_over_viewpoints_with_an_interval_between_them() {
        // Three viewpoints, 400 pixels each, errors 0.3, 0.4 and 0.5.
        let mut tally = RegionTally::default();
        for e in [0.3f32, 0.4, 0.5] {
            let error = vec![e; 400];
            let pixels: Vec<(u32, u32)> = (0..400).map(|x| (x, 0)).collect();
            tally.add(&RegionTally::of(&error, 400, &pixels));
        }
        let f = tally.figure();
        assert_eq!(f.pixels, 1200);
        assert!((f.mean - 0.4).abs() < 1e-6);
        // Equal counts: the interval is the mean's over the three, with
        // Student's t at 2 degrees of freedom: 0.4 +- 4.303 * 0.1 / sqrt(3).
        let half = 4.303 * 0.1 / 3f64.sqrt();
        assert!((f.ci95_low - (0.4 - half)).abs() < 1e-3, "{f:?}");
        assert!((f.ci95_high - (0.4 + half)).abs() < 1e-3, "{f:?}");
        assert_eq!(f.text(), format!("0.4000 [{:.4}, {:.4}]", f.ci95_low, f.ci95_high));

        // One viewpoint: no interval; under the floor: no figure.
        let one = RegionTally::of(&[0.5; 600], 600, &(0..600).map(|x| (x, 0)).collect::<Vec<_>>()).figure();
        assert_eq!(one.text(), "0.5000");
        let few = RegionTally::of(&[0.5; 600], 600, &(0..499).map(|x| (x, 0)).collect::<Vec<_>>()).figure();
        assert_eq!((few.pixels, few.text()), (499, "n/a".to_string()));
    }

    #[test]
    fn unequal_viewpoints_pool_by_pixel_with_the_ratio_estimators_interval() {
        // Sums and counts (0.1 over 1000 px, 0.4 over 200, 0.25 over 600), and
        // a viewpoint with no pixels in the region, which counts for nothing.
        let parts = [(100.0, 1000), (80.0, 200), (150.0, 600), (0.0, 0)];
        let (mean, low, high) = crate::stats::pooled_mean_interval(&parts);
        // By hand: R = 330 / 1800; residuals s - R n = -83.33, 43.33, 40.0;
        // their squares sum to 10 422.2; nbar = 600, k = 3, so the standard
        // error is sqrt(10 422.2 / (2 * 3 * 600^2)) = 0.069 46, times t(2).
        let r: f64 = 330.0 / 1800.0;
        let spread: f64 =
            [(100.0f64, 1000.0f64), (80.0, 200.0), (150.0, 600.0)].iter().map(|(s, n)| (s - r * n).powi(2)).sum();
        assert!((spread - 10_422.2).abs() < 0.1, "{spread}");
        let half = 4.303 * (spread / (2.0 * 3.0 * 600.0 * 600.0)).sqrt();
        assert!((mean - r).abs() < 1e-12 && (half - 0.2989).abs() < 1e-3, "{mean} {half}");
        assert!((low - (r - half)).abs() < 1e-3 && (high - (r + half)).abs() < 1e-3, "{low} {high}");
        // A mean of the three means would be 0.25, not the pooled 0.1833.
        assert!((mean - 0.25).abs() > 0.05);
        // The region's figure clamps the interval to FLIP's range.
        let mut tally = RegionTally::default();
        for (s, n) in [(100.0, 1000), (80.0, 200), (150.0, 600)] {
            tally.add(&RegionTally { viewpoints: vec![(s, n)] });
        }
        let f = tally.figure();
        assert_eq!((f.ci95_low, f.ci95_high.to_bits()), (0.0, (r + half).min(1.0).to_bits()));
        assert!(f.ci95_high > f.mean);
        // Student's t: the table, then its expansion, meeting at 30.
        assert_eq!(crate::stats::student_t95(1), 12.706);
        assert!((crate::stats::student_t95(31) - 2.040).abs() < 1e-3);
        assert!((crate::stats::student_t95(120) - 1.980).abs() < 1e-3);
        assert!(crate::stats::student_t95(0).is_nan());
    }
}
