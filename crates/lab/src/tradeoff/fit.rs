//! `--fit-k`: the typical lookups at the constant an engine would tune
//! them to. Over a grid of k, the k whose picture is closest to the
//! reference where R' meets geometry the map shows (the shown region) on
//! half of a path's viewpoints is chosen, and judged on the other half: a
//! k fitted and judged on the same frames would flatter it. The whole
//! water's error at that k is published beside it, since the local error
//! alone, where the shift only does harm, drives k towards a flat mirror.

use std::collections::BTreeMap;

use serde::Serialize;

use super::regions::{Region, RegionFigure, RegionTally};
use super::Measured;
use waterline::error::{Error, Result};
use waterline::method::{LookupParameter, Method};

/// How many constants the fit tries between its range's ends (spaced
/// evenly in log k), besides the sweep's.
pub const FIT_K_STEPS: usize = 9;
/// The largest constant a scene may give (`water.typical_k`).
const MAX_K: f64 = 100.0;

/// The constants `--fit-k LO,HI` tries.
pub fn grid((lo, hi): (f64, f64)) -> Vec<f64> {
    (0..FIT_K_STEPS).map(|i| lo * (hi / lo).powf(i as f64 / (FIT_K_STEPS - 1) as f64)).collect()
}

/// Refuses a range the fit cannot use, or a path too short to split.
pub fn check(range: (f64, f64), viewpoints: usize) -> Result<()> {
    let (lo, hi) = range;
    if !(lo.is_finite() && hi.is_finite() && 0.0 < lo && lo < hi && hi <= MAX_K) {
        return Err(Error::InvalidParameter(format!(
            "--fit-k {lo},{hi}: give the range of k as LO,HI with 0 < LO < HI <= {MAX_K}"
        )));
    }
    if viewpoints < 2 {
        return Err(Error::InvalidParameter(format!(
            "--fit-k with --viewpoints {viewpoints}: it fits k on half of the viewpoints and judges it on the other half, so give 2 or more"
        )));
    }
    Ok(())
}

/// One constant tried: the picture's FLIP over the shown region on the
/// fitting viewpoints.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Tried {
    pub k: f64,
    pub fit_shown_picture_flip: f64,
}

/// tradeoff.json's `fitted_k.<method>`.
#[derive(Clone, Debug, Serialize)]
pub struct FittedK {
    /// The constant chosen, and the variant measured with it.
    pub k: f64,
    pub variant: String,
    /// The viewpoints (indices along the path) it was fitted on (the even
    /// ones) and judged on (the odd ones).
    pub fit_viewpoints: Vec<usize>,
    pub judge_viewpoints: Vec<usize>,
    pub tried: Vec<Tried>,
    /// On the judging viewpoints, at k: the picture's FLIP over the shown
    /// region, the band and the whole water.
    pub shown_picture_flip: RegionFigure,
    pub band_picture_flip: RegionFigure,
    pub water_picture_flip: RegionFigure,
}

/// The picture's FLIP over `region` of variant `n` pooled over `viewpoints`.
fn pooled(measured: &[Measured], n: usize, region: Region, viewpoints: &[usize]) -> RegionFigure {
    let mut tally = RegionTally::default();
    for &v in viewpoints {
        tally.add(&measured[v].tallies[n].3.regions.picture[region as usize]);
    }
    tally.figure()
}

/// For each method that reads the typical constant, the fit over every
/// constant it was measured with.
pub(super) fn fit(measured: &[Measured]) -> Result<BTreeMap<String, FittedK>> {
    let fit_viewpoints: Vec<usize> = (0..measured.len()).step_by(2).collect();
    let judge_viewpoints: Vec<usize> = (1..measured.len()).step_by(2).collect();
    let mut methods: Vec<Method> = Vec::new();
    for t in &measured[0].tallies {
        if !methods.contains(&t.1) {
            methods.push(t.1);
        }
    }
    let mut fitted = BTreeMap::new();
    for method in methods.into_iter().filter(|m| m.reads(LookupParameter::TypicalK)) {
        let mut tried: Vec<(usize, Tried)> = measured[0]
            .tallies
            .iter()
            .enumerate()
            .filter(|(_, t)| t.1 == method)
            .map(|(n, t)| {
                let error = pooled(measured, n, Region::Shown, &fit_viewpoints).mean;
                (n, Tried { k: t.2.unwrap_or(f64::NAN), fit_shown_picture_flip: error })
            })
            .collect();
        tried.sort_by(|a, b| a.1.k.total_cmp(&b.1.k));
        let Some(&(best, chosen)) = tried
            .iter()
            .filter(|(_, t)| t.fit_shown_picture_flip.is_finite())
            .min_by(|a, b| a.1.fit_shown_picture_flip.total_cmp(&b.1.fit_shown_picture_flip))
        else {
            return Err(Error::InvalidParameter(format!(
                "--fit-k: the viewpoints it fits on show {}'s region of shown reflections over fewer than {} pixels, so no k can be fitted; give more viewpoints or a larger --size",
                method.name(),
                super::MIN_REGION_PIXELS
            )));
        };
        let judged = |region: Region| pooled(measured, best, region, &judge_viewpoints);
        fitted.insert(
            method.name().to_string(),
            FittedK {
                k: chosen.k,
                variant: measured[0].tallies[best].0.clone(),
                fit_viewpoints: fit_viewpoints.clone(),
                judge_viewpoints: judge_viewpoints.clone(),
                tried: tried.iter().map(|t| t.1).collect(),
                shown_picture_flip: judged(Region::Shown),
                band_picture_flip: judged(Region::Band),
                water_picture_flip: judged(Region::Water),
            },
        );
    }
    Ok(fitted)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_spans_the_range_evenly_in_log_k() {
        let g = grid((0.1, 10.0));
        assert_eq!(g.len(), FIT_K_STEPS);
        assert!((g[0] - 0.1).abs() < 1e-12 && (g[FIT_K_STEPS - 1] - 10.0).abs() < 1e-9);
        assert!((g[4] - 1.0).abs() < 1e-9, "{g:?}");
    }

    #[test]
    fn ranges_and_splits_that_cannot_be_measured_are_refused() {
        for range in [(0.0, 1.0), (1.0, 1.0), (2.0, 1.0), (0.1, 101.0), (f64::NAN, 1.0), (0.1, f64::INFINITY)] {
            let e = check(range, 4).expect_err("refused").to_string();
            assert!(e.contains("--fit-k") && e.contains("0 < LO < HI <= 100"), "{e}");
        }
        let e = check((0.1, 2.0), 1).expect_err("refused").to_string();
        assert!(e.contains("--fit-k") && e.contains("--viewpoints 1"), "{e}");
        check((0.1, 2.0), 2).expect("a range and a split it can use");
    }
}
