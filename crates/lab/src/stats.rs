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

/// Student's t at 97.5 % (a two-sided 95 % interval) for `df` degrees of
/// freedom: the table to 30, then its expansion in 1/df (within 0.001).
pub fn student_t95(df: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
        2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::NAN,
        1..=30 => TABLE[df - 1],
        _ => 1.96 + 2.372 / df as f64 + 2.8 / (df * df) as f64,
    }
}

/// The mean of a per-pixel error over groups of pixels pooled (`parts`:
/// each group's sum and count, as each viewpoint's), with a 95 % interval
/// over the groups: the ratio estimator's, whose standard error is
/// sqrt(sum((s_i - mean n_i)^2) / ((k - 1) k nbar^2)) over the k groups that
/// have pixels, with Student's t at k - 1. The interval is NaN under two
/// groups.
pub fn pooled_mean_interval(parts: &[(f64, usize)]) -> (f64, f64, f64) {
    let groups: Vec<(f64, f64)> = parts.iter().filter(|p| p.1 > 0).map(|&(s, n)| (s, n as f64)).collect();
    let (sum, count) = groups.iter().fold((0.0, 0.0), |(s, n), g| (s + g.0, n + g.1));
    let mean = if count > 0.0 { sum / count } else { f64::NAN };
    let k = groups.len();
    if k < 2 {
        return (mean, f64::NAN, f64::NAN);
    }
    let mean_count = count / k as f64;
    let spread: f64 = groups.iter().map(|(s, n)| (s - mean * n).powi(2)).sum();
    let error = (spread / ((k - 1) as f64 * k as f64 * mean_count * mean_count)).sqrt();
    let half = student_t95(k - 1) * error;
    (mean, mean - half, mean + half)
}
