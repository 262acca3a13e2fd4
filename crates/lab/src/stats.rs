//! The statistics the lab reports with: quantiles, summaries, and the
//! median of paired ratios with a distribution-free confidence interval.

use serde::Serialize;

#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub median: f64,
    pub p5: f64,
    pub p95: f64,
    pub mean: f64,
}

/// The median of per-round ratios with a distribution-free 95 % confidence
/// interval (order statistics of the paired ratios).
#[derive(Clone, Debug, Serialize)]
pub struct Ratio {
    pub median: f64,
    pub ci95_low: f64,
    pub ci95_high: f64,
}

/// The value at quantile `q` of sorted `values` (linear interpolation).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let position = q.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let (lo, hi) = (position.floor() as usize, position.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (position - lo as f64)
}

pub fn summary(values: &[f64]) -> Summary {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    Summary {
        median: quantile(&sorted, 0.5),
        p5: quantile(&sorted, 0.05),
        p95: quantile(&sorted, 0.95),
        mean: sorted.iter().sum::<f64>() / sorted.len().max(1) as f64,
    }
}

/// Median of paired ratios with the order-statistic 95 % interval: the
/// j-th and (n-j+1)-th smallest of n values (counting from 1),
/// j = floor(n/2 - 1.96 sqrt(n)/2), at least 1.
pub fn paired_ratio(ratios: &[f64]) -> Ratio {
    let mut sorted = ratios.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    if n == 0 {
        return Ratio { median: f64::NAN, ci95_low: f64::NAN, ci95_high: f64::NAN };
    }
    let half_width = 1.96 * (n as f64).sqrt() / 2.0;
    let j = ((n as f64 / 2.0 - half_width).floor() as usize).max(1);
    let (low, high) = (j - 1, (n - j).min(n - 1));
    Ratio { median: quantile(&sorted, 0.5), ci95_low: sorted[low], ci95_high: sorted[high] }
}

/// NVIDIA's FLIP error of `test` against `reference` (8-bit sRGB images of
/// one size), per pixel, row by row from the top.
pub fn flip_error(reference: &image::RgbImage, test: &image::RgbImage) -> Vec<f32> {
    let (w, h) = reference.dimensions();
    nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, reference.as_raw()),
        nv_flip::FlipImageRgb8::with_data(w, h, test.as_raw()),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    )
    .to_vec()
}

/// The mean FLIP error of `test` against `reference` over the whole image.
pub fn flip_mean(reference: &image::RgbImage, test: &image::RgbImage) -> f64 {
    let error = flip_error(reference, test);
    error.iter().map(|&e| e as f64).sum::<f64>() / error.len().max(1) as f64
}
