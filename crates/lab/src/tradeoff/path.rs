//! The figures of a measurement along a path: each viewpoint's, and per
//! method their mean and the viewpoint where it did worst.

use std::collections::BTreeMap;

use serde::Serialize;

use super::metrics::rate;
use super::Measured;

/// One viewpoint of a measurement along a path: where it was and what
/// each method's error was there.
#[derive(Clone, Debug, Serialize)]
pub struct Viewpoint {
    pub time: f64,
    pub camera: [f64; 3],
    pub water_pixels: usize,
    pub measured_pixels: usize,
    pub methods: BTreeMap<String, ViewpointFigures>,
}

#[derive(Clone, Debug, Serialize)]
pub struct ViewpointFigures {
    pub lookup_error_px_mean: f64,
    pub lookup_error_px_p95: f64,
    pub gap_rate: f64,
    pub contact_gap_rate: f64,
    pub flip_mean: f64,
    pub picture_flip_mean: f64,
    pub centre_flip_mean: f64,
    pub lookup_angle_deg_mean: f64,
}

/// A method over the viewpoints of a path: the mean of its per-viewpoint
/// figures and the viewpoint where it did worst.
#[derive(Clone, Debug, Serialize)]
pub struct PathFigures {
    pub lookup_error_px_mean: f64,
    pub worst_lookup_error_px_mean: f64,
    pub worst_lookup_time: f64,
    pub flip_mean: f64,
    pub worst_flip_mean: f64,
    pub worst_flip_time: f64,
    pub picture_flip_mean: f64,
    pub worst_picture_flip_mean: f64,
    pub worst_picture_flip_time: f64,
}

/// Each viewpoint's figures, and per method the mean over the viewpoints
/// and the worst of them.
pub(super) fn along_path(measured: &[Measured]) -> (Vec<Viewpoint>, BTreeMap<String, PathFigures>) {
    let viewpoints: Vec<Viewpoint> = measured
        .iter()
        .map(|m| Viewpoint {
            time: m.time,
            camera: m.camera,
            water_pixels: m.water_pixels,
            measured_pixels: m.measured_pixels,
            methods: m
                .tallies
                .iter()
                .map(|(name, _, _, t)| {
                    let errors = t.errors();
                    // The lookup's figures in the map: none for screen-space methods.
                    let in_map = |x: f64| if t.in_map { x } else { f64::NAN };
                    let figures = ViewpointFigures {
                        lookup_error_px_mean: in_map(errors.mean),
                        lookup_error_px_p95: in_map(errors.p95),
                        gap_rate: rate(t.band_sky + t.band_wrong, t.band),
                        contact_gap_rate: rate(t.contact_sky, t.contact),
                        flip_mean: in_map(t.flip_mean()),
                        picture_flip_mean: t.picture.mean(),
                        centre_flip_mean: t.centre.mean(),
                        lookup_angle_deg_mean: in_map(t.angles().mean),
                    };
                    (name.clone(), figures)
                })
                .collect(),
        })
        .collect();
    let mut path = BTreeMap::new();
    for name in viewpoints[0].methods.keys() {
        let series: Vec<(f64, &ViewpointFigures)> = viewpoints.iter().map(|v| (v.time, &v.methods[name])).collect();
        let mean = |f: &dyn Fn(&ViewpointFigures) -> f64| {
            let finite: Vec<f64> = series.iter().map(|(_, v)| f(v)).filter(|x| x.is_finite()).collect();
            // No finite value (a figure the method does not have): none.
            if finite.is_empty() {
                f64::NAN
            } else {
                finite.iter().sum::<f64>() / finite.len() as f64
            }
        };
        let worst =
            |f: &dyn Fn(&ViewpointFigures) -> f64| {
                series
                    .iter()
                    .map(|(t, v)| (f(v), *t))
                    .filter(|(x, _)| x.is_finite())
                    .fold((f64::NAN, f64::NAN), |a, b| if a.0.is_nan() || b.0 > a.0 { b } else { a })
            };
        let (worst_lookup, worst_lookup_time) = worst(&|v| v.lookup_error_px_mean);
        let (worst_flip, worst_flip_time) = worst(&|v| v.flip_mean);
        let (worst_picture, worst_picture_time) = worst(&|v| v.picture_flip_mean);
        path.insert(
            name.clone(),
            PathFigures {
                lookup_error_px_mean: mean(&|v| v.lookup_error_px_mean),
                worst_lookup_error_px_mean: worst_lookup,
                worst_lookup_time,
                flip_mean: mean(&|v| v.flip_mean),
                worst_flip_mean: worst_flip,
                worst_flip_time,
                picture_flip_mean: mean(&|v| v.picture_flip_mean),
                worst_picture_flip_mean: worst_picture,
                worst_picture_flip_time: worst_picture_time,
            },
        );
    }
    (viewpoints, path)
}
