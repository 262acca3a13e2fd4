//! HDR-FLIP (Andersson, Nilsson, Shirley and Akenine-Möller 2021): the
//! error between two pictures of linear radiance as the worst LDR-FLIP
//! over the exposures a viewer might choose. nv-flip's Rust binding offers
//! LDR-FLIP alone (its C++ HDR code is not exposed), so HDR-FLIP is built
//! here on it, as FLIP's own tool does it:
//! - the exposures run from `log2(x_max / Y_max)` to `log2(x_max /
//!   Y_median)` of the reference's luminance, where `x_max` is where the
//!   tone mapper reaches 0.85, in `max(2, ceil(stop - start))` even steps;
//! - at each, both pictures are exposed and tone mapped with ACES (FLIP's
//!   default, the curve `picture::ToneMapping::Aces` shows), and LDR-FLIP
//!   compares them;
//! - each pixel's error is its largest over the exposures.
//!
//! One difference from FLIP's tool: each tone-mapped picture is quantised
//! to 8-bit sRGB before LDR-FLIP (the binding takes 8-bit images), an
//! error of at most half a level per channel.

use glam::Vec3;

use waterline::picture::{aces, ACES};

/// The most exposures compared: a reference with a sun's disc beside deep
/// shadow spans some 20 stops; beyond this many the steps are widened.
pub const MAX_EXPOSURES: usize = 32;

/// The exposures (stops) HDR-FLIP compared the pictures at.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Exposures {
    pub start: f32,
    pub stop: f32,
    pub count: usize,
}

impl Exposures {
    /// The `i`-th exposure, stops.
    pub fn at(&self, i: usize) -> f32 {
        if self.count < 2 {
            return self.start;
        }
        self.start + (self.stop - self.start) * i as f32 / (self.count - 1) as f32
    }
}

/// Luminance of linear Rec. 709 RGB, as FLIP weighs it.
pub fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// Where ACES reaches 0.85: the larger root of `(a - t d) x^2 + (b - t e) x
/// + (c - t f) = 0` in FLIP's coefficients, t = 0.85 (about 2.119).
pub fn aces_x_max() -> f32 {
    let t = 0.85;
    let [ca, cb, cc, cd, ce, cf] = ACES;
    let (a, b, c) = (ca - t * cd, cb - t * ce, cc - t * cf);
    (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)
}

/// FLIP's exposure range for `reference` (linear radiance). A reference
/// with no light at all, or whose median pixel is black, has its range
/// ended at its dimmest lit pixel instead of at infinity.
pub fn exposures(reference: &[Vec3]) -> Exposures {
    let mut luminances: Vec<f32> = reference.iter().map(|&c| luminance(c).max(0.0)).filter(|y| y.is_finite()).collect();
    luminances.sort_by(f32::total_cmp);
    let x_max = aces_x_max();
    let y_max = luminances.last().copied().unwrap_or(0.0);
    if y_max <= 0.0 {
        return Exposures { start: 0.0, stop: 0.0, count: 2 };
    }
    let n = luminances.len();
    let median = if n >= 2 { 0.5 * (luminances[n / 2 - 1] + luminances[n / 2]) } else { y_max };
    let dimmest = luminances.iter().copied().find(|&y| y > 0.0).unwrap_or(y_max);
    let start = (x_max / y_max).log2();
    let stop = (x_max / if median > 0.0 { median } else { dimmest }).log2();
    let count = ((stop - start).ceil() as usize).clamp(2, MAX_EXPOSURES);
    Exposures { start, stop, count }
}

/// A picture of linear radiance at `exposure` stops, tone mapped with
/// ACES, as 8-bit sRGB.
fn exposed(width: u32, height: u32, radiance: &[Vec3], exposure: f32) -> image::RgbImage {
    let scale = exposure.exp2();
    let bytes: Vec<u8> = radiance
        .iter()
        .flat_map(|&c| {
            let c = c * scale;
            [c.x, c.y, c.z].map(|v| waterline::output::srgb8(if v.is_nan() { 0.0 } else { aces(v) }))
        })
        .collect();
    image::RgbImage::from_raw(width, height, bytes).expect("one colour per pixel")
}

/// A reference picture made ready for HDR-FLIP once: its exposure range
/// and its picture at each exposure, against which any number of test
/// pictures are compared (the default: an empty picture).
#[derive(Default)]
pub struct HdrFlipReference {
    width: u32,
    height: u32,
    pub range: Exposures,
    exposed: Vec<image::RgbImage>,
}

impl HdrFlipReference {
    /// `reference`: linear radiance, `width` by `height`, row by row from the top.
    pub fn new(reference: &[Vec3], width: u32, height: u32) -> HdrFlipReference {
        assert_eq!(reference.len(), (width * height) as usize, "one colour per pixel");
        let range = exposures(reference);
        let exposed = (0..range.count).map(|i| exposed(width, height, reference, range.at(i))).collect();
        HdrFlipReference { width, height, range, exposed }
    }

    /// HDR-FLIP of `test` (linear radiance of the reference's size) against
    /// the reference: each pixel's error.
    pub fn error(&self, test: &[Vec3]) -> Vec<f32> {
        assert_eq!(test.len(), (self.width * self.height) as usize, "two pictures of one size");
        let mut worst = vec![0.0f32; test.len()];
        for (i, reference) in self.exposed.iter().enumerate() {
            let error = super::stats::flip_error(reference, &exposed(self.width, self.height, test, self.range.at(i)));
            worst.iter_mut().zip(error).for_each(|(w, e)| *w = w.max(e));
        }
        worst
    }
}

/// HDR-FLIP of `test` against `reference` (linear radiance, `width` by
/// `height`, row by row from the top): each pixel's error, and the
/// exposures it was the worst of.
pub fn hdr_flip_error(reference: &[Vec3], test: &[Vec3], width: u32, height: u32) -> (Vec<f32>, Exposures) {
    let prepared = HdrFlipReference::new(reference, width, height);
    (prepared.error(test), prepared.range)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A picture of a dim gradient with a bright disc (up to 40) in it.
    fn scene(width: u32, height: u32, disc: f32) -> Vec<Vec3> {
        (0..height)
            .flat_map(|y| {
                (0..width).map(move |x| {
                    let (dx, dy) = (x as f32 - 20.0, y as f32 - 16.0);
                    if dx * dx + dy * dy < 25.0 {
                        Vec3::splat(disc)
                    } else {
                        Vec3::new(0.05, 0.1, 0.2) * (1.0 + x as f32 / width as f32)
                    }
                })
            })
            .collect()
    }

    #[test]
    fn x_max_is_where_aces_reaches_0_85() {
        let x = aces_x_max();
        assert!((aces(x) - 0.85).abs() < 1e-5, "ACES({x}) = {}", aces(x));
        assert!((x - 2.119).abs() < 0.01, "{x}");
    }

    #[test]
    fn the_range_follows_flip() {
        let picture = scene(64, 48, 40.0);
        let range = exposures(&picture);
        let x_max = aces_x_max();
        assert!((range.start - (x_max / 40.0).log2()).abs() < 1e-5, "{range:?}");
        assert!(range.stop > range.start + 4.0, "{range:?}");
        assert_eq!(range.count, ((range.stop - range.start).ceil() as usize).max(2));
        assert_eq!(range.at(0), range.start);
        assert!((range.at(range.count - 1) - range.stop).abs() < 1e-5);
        // A black picture still gives a range, and no NaN.
        let black = exposures(&vec![Vec3::ZERO; 100]);
        assert_eq!(black, Exposures { start: 0.0, stop: 0.0, count: 2 });
    }

    #[test]
    fn identical_pictures_have_no_error() {
        let picture = scene(64, 48, 40.0);
        let (error, _) = hdr_flip_error(&picture, &picture, 64, 48);
        assert!(error.iter().all(|&e| e == 0.0));
    }

    /// The point of HDR-FLIP: a highlight that is wrong above the display's
    /// white (which the clamped LDR picture cannot show) is seen, at the
    /// exposures that bring it into range; and the error is no smaller than
    /// LDR-FLIP's at any one of its exposures.
    #[test]
    fn a_wrong_highlight_is_seen_where_the_clamp_hides_it() {
        let (width, height) = (64, 48);
        let reference = scene(width, height, 40.0);
        let test = scene(width, height, 4.0);
        let clamp = waterline::picture::Picture::default();
        let ldr = super::super::stats::flip_error(
            &clamp.image(width, height, &reference),
            &clamp.image(width, height, &test),
        );
        let centre = (16 * width + 20) as usize;
        assert_eq!(ldr[centre], 0.0, "the clamp shows both discs white");
        let (hdr, range) = hdr_flip_error(&reference, &test, width, height);
        assert!(hdr[centre] > 0.3, "HDR-FLIP at the disc's centre: {}", hdr[centre]);
        let one = super::super::stats::flip_error(
            &exposed(width, height, &reference, range.start),
            &exposed(width, height, &test, range.start),
        );
        assert!(hdr.iter().zip(&one).all(|(h, o)| h >= o));
        // Away from the disc the two pictures are one.
        assert_eq!(hdr[(40 * width + 60) as usize], 0.0);
    }
}
