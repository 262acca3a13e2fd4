//! Stability over time: how much each method's water changes from one
//! frame to the next against how much the traced reference's does, and how
//! often its lookups along the waterlines flip between sky and object
//! against how often the truth does.
//!
//! A method can look best in a still frame and worst in motion: where its
//! hit-or-miss decisions at a silhouette flip from frame to frame, the
//! reflection shimmers though the scene hardly moved. Frames are compared
//! in pairs 1/30 s apart, over the pixels that are water in both.

use super::truth::TracedFrame;
use waterline::gpu::readback::FloatImage;

/// The time between the frames compared: one frame at 30 frames a second.
pub const FLICKER_STEP_S: f32 = 1.0 / 30.0;

/// The truth at one water pixel, for the comparison with the next frame.
#[derive(Clone, Copy, Debug)]
pub(super) struct TruthClass {
    /// Its true reflected hit is within the band's distance.
    near: bool,
    /// Its reflected ray meets nothing.
    sky: bool,
}

/// What a frame leaves for the comparison with the next, per output pixel.
pub(super) struct FrameState {
    /// Luma of the picture (sRGB levels, 0..255).
    luma: Vec<f32>,
    /// Whether the pixel's reflection is the sky (for a method: its lookup
    /// read only sky; for the reference: the truth's ray meets nothing).
    sky: Vec<bool>,
}

/// Per output pixel, the truth's class; None where it is not water or its
/// perturbed ray points below the horizon.
pub(super) fn truth_classes(traced: &TracedFrame) -> Vec<Option<TruthClass>> {
    let width = traced.views.output_size.width;
    let mut classes = vec![None; (width * traced.views.output_size.height) as usize];
    for (&(x, y), truth) in traced.pixels.iter().zip(&traced.truths) {
        if let Some(t) = truth {
            let near = t.hit.is_some_and(|h| h.distance < super::BAND_DISTANCE);
            classes[(y * width + x) as usize] = Some(TruthClass { near, sky: t.hit.is_none() });
        }
    }
    classes
}

fn luma(picture: &image::RgbImage) -> Vec<f32> {
    picture.pixels().map(|p| 0.2126 * p.0[0] as f32 + 0.7152 * p.0[1] as f32 + 0.0722 * p.0[2] as f32).collect()
}

/// A method's state: its picture, and where its lookup read only sky (the
/// analysis output's distance at the lookup, `sky_distance` there).
pub(super) fn method_state(picture: &image::RgbImage, analysis: &FloatImage, sky_distance: f32) -> FrameState {
    let sky = analysis.texels.iter().map(|t| t[2] >= sky_distance * 0.999).collect();
    FrameState { luma: luma(picture), sky }
}

/// The references' states, supersampled and of one ray per pixel centre:
/// their pictures, and where the truth's ray meets nothing.
pub(super) fn reference_states(traced: &TracedFrame, classes: &[Option<TruthClass>]) -> [FrameState; 2] {
    let sky: Vec<bool> = classes.iter().map(|c| c.is_some_and(|c| c.sky)).collect();
    [&traced.reference, &traced.centre].map(|picture| FrameState { luma: luma(picture), sky: sky.clone() })
}

/// Frame-to-frame change, summed over pairs of frames.
#[derive(Clone, Debug, Default)]
pub(super) struct Flicker {
    /// |luma change| summed over the pixels that are water in both frames.
    change_sum: f64,
    pixels: usize,
    /// Band pixels (the truth's hit near in either frame) and those whose
    /// sky-or-object state differs between the two frames.
    band_pixels: usize,
    band_flips: usize,
}

impl Flicker {
    /// The change from `before` to `after` over the pixels whose truth is
    /// known in both.
    pub(super) fn between(
        classes: (&[Option<TruthClass>], &[Option<TruthClass>]),
        before: &FrameState,
        after: &FrameState,
    ) -> Flicker {
        let mut f = Flicker::default();
        for (i, (a, b)) in classes.0.iter().zip(classes.1).enumerate() {
            let (Some(a), Some(b)) = (a, b) else { continue };
            f.change_sum += (after.luma[i] - before.luma[i]).abs() as f64;
            f.pixels += 1;
            if a.near || b.near {
                f.band_pixels += 1;
                f.band_flips += (before.sky[i] != after.sky[i]) as usize;
            }
        }
        f
    }

    pub(super) fn add(&mut self, other: &Flicker) {
        self.change_sum += other.change_sum;
        self.pixels += other.pixels;
        self.band_pixels += other.band_pixels;
        self.band_flips += other.band_flips;
    }

    /// The mean |luma change| per water pixel and frame (sRGB levels).
    pub(super) fn change(&self) -> f64 {
        if self.pixels == 0 {
            f64::NAN
        } else {
            self.change_sum / self.pixels as f64
        }
    }

    /// The share of band pixels that flip between sky and object.
    pub(super) fn flip_rate(&self) -> f64 {
        super::metrics::rate(self.band_flips, self.band_pixels)
    }
}
