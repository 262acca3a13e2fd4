//! Costs measured side by side: variants of one frame rendered in turn,
//! round after round, and each one's time over the first's paired by round
//! (steadier on a shared machine than the ratio of two medians).

use crate::stats::{paired_ratio, Ratio};
use waterline::error::Result;
use waterline::frame::Frame;
use waterline::gpu::Gpu;
use waterline::renderer::Renderer;

/// Each of `frames` against the first, `rounds` rounds of every one in
/// turn after one discarded round: its water pass's and its whole frame's
/// GPU time over the first's, the per-round ratios' median and 95 %
/// interval.
pub(super) fn against_first(
    gpu: &Gpu,
    renderer: &mut Renderer,
    frames: &[Frame],
    rounds: usize,
) -> Result<Vec<(Ratio, Ratio)>> {
    let times = rounds_of(gpu, renderer, frames, rounds)?;
    Ok(times.iter().map(|variant| paired(variant, &times[0])).collect())
}

/// Each frame's `(water pass, whole frame)` GPU times, milliseconds, over
/// `rounds` rounds of every one in turn after one discarded round.
pub(super) fn rounds_of(gpu: &Gpu, renderer: &mut Renderer, frames: &[Frame], rounds: usize) -> Result<Vec<Times>> {
    let water_pass = waterline::renderer::Pass::Water;
    let mut times = vec![Vec::new(); frames.len()];
    for round in 0..=rounds.max(1) {
        for (n, frame) in frames.iter().enumerate() {
            let stats = renderer.render(gpu, frame)?;
            if round > 0 {
                times[n].push((stats.pass_ms[water_pass], stats.gpu_ms));
            }
        }
    }
    Ok(times)
}

/// One frame's `(water pass, whole frame)` times, round by round.
pub(super) type Times = Vec<(f64, f64)>;

/// `variant`'s water pass and whole frame over `base`'s, paired by round.
pub(super) fn paired(variant: &Times, base: &Times) -> (Ratio, Ratio) {
    let ratio = |f: fn(&(f64, f64)) -> f64| {
        let ratios: Vec<f64> = variant.iter().zip(base).map(|(a, b)| f(a) / f(b)).collect();
        paired_ratio(&ratios)
    };
    (ratio(|t| t.0), ratio(|t| t.1))
}
