//! The waves as a knob (`tradeoff --amplitudes`, `--slopes`): the water
//! displaced by Gerstner waves (`Water::displaced`) and grown, every method
//! measured against the reference at each size, until the scene check or
//! the reflection map refuses the waves; the sweep then names the limit.
//!
//! - `--amplitudes F1,...`: the waves F times as high and F times as long
//!   (the tile with them), so every slope stays: what the displacement
//!   alone does to the lookups, which take the water for a plane.
//! - `--slopes F1,...`: the waves F times as high at the same lengths, so
//!   the slopes grow F times too, up to where the widened reflection map
//!   can no longer cover the rays the waves turn.

use std::collections::BTreeMap;
use std::path::Path;

use glam::{Vec2, Vec4};
use serde::Serialize;

use super::{TradeoffOptions, TradeoffReport};
use waterline::error::{Error, Result};
use waterline::gpu::Gpu;
use waterline::optics;
use waterline::output;
use waterline::scene::{Scene, Water};
use waterline::views::MapLayout;

/// The layout of `sweep-<kind>.json` (its `schema_version`).
pub const SWEEP_SCHEMA_VERSION: u32 = 1;

/// What a sweep grows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SweepKind {
    /// Heights and lengths together: the slopes stay.
    Amplitudes,
    /// Heights alone: the slopes grow with them.
    Slopes,
}

impl SweepKind {
    pub fn name(self) -> &'static str {
        match self {
            SweepKind::Amplitudes => "amplitudes",
            SweepKind::Slopes => "slopes",
        }
    }

    /// The factors on the waves' heights and lengths at sweep factor `f`.
    fn factors(self, f: f64) -> (f64, f64) {
        match self {
            SweepKind::Amplitudes => (f, f),
            SweepKind::Slopes => (f, 1.0),
        }
    }
}

/// The waves at one step, measured over one tile of the surface.
#[derive(Clone, Debug, Serialize)]
pub struct WaveSize {
    pub factor: f64,
    /// The highest the surface can rise (the sum of the amplitudes), metres.
    pub crest_m: f64,
    /// The root mean square of the surface's height and of its slope's
    /// length, over a 256 x 256 grid of rest positions on the tile.
    pub rms_height_m: f64,
    pub rms_slope: f64,
    /// The steepest slope the scene check bounds (`Water::max_slope`).
    pub max_slope_bound: f64,
}

/// One method at one step.
#[derive(Clone, Debug, Serialize)]
pub struct SweepFigures {
    pub picture_flip_mean: f64,
    pub reflection_flip_mean: f64,
    pub lookup_angle_deg_mean: f64,
    pub contact_gap_rate: f64,
    pub gap_rate: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct SweepPoint {
    pub waves: WaveSize,
    pub methods: BTreeMap<String, SweepFigures>,
}

/// `sweep-<kind>.json`, after `schema_version` and `waterline_version`.
#[derive(Clone, Debug, Serialize)]
pub struct SweepReport {
    pub scene: String,
    pub device: String,
    pub size: [u32; 2],
    pub kind: SweepKind,
    pub choppiness: f64,
    pub reference_rays: u32,
    pub points: Vec<SweepPoint>,
    /// The first factor refused, and why (the scene check's or the
    /// reflection map's words); None when every factor was measured.
    pub limit: Option<String>,
}

/// The waves' size over one tile at `time`: the displaced surface sampled
/// at 256 x 256 rest positions, its slopes by central differences of the
/// surface as the normal map takes them.
pub fn wave_size(water: &Water, factor: f64, time: f32) -> WaveSize {
    const N: usize = 256;
    let waves: Vec<Vec4> = waterline::passes::waves::wave_constants(water).iter().map(|w| Vec4::from(*w)).collect();
    let waves = &waves[..water.waves.len()];
    let choppiness = water.choppiness() as f32;
    let step = (water.tile / N as f64) as f32;
    let at = |i: isize, j: isize| {
        let p = Vec2::new(i as f32, j as f32) * step;
        waves.iter().map(|&w| optics::gerstner(w, choppiness, p, time)).sum::<glam::Vec3>()
    };
    let (mut heights, mut slopes) = (0.0f64, 0.0f64);
    for j in 0..N as isize {
        for i in 0..N as isize {
            let along_x = (at(i + 1, j) - at(i - 1, j)) / (2.0 * step);
            let along_z = (at(i, j + 1) - at(i, j - 1)) / (2.0 * step);
            let tangent_x = glam::Vec3::new(1.0 + along_x.x, along_x.y, along_x.z);
            let tangent_z = glam::Vec3::new(along_z.x, along_z.y, 1.0 + along_z.z);
            let up = tangent_z.cross(tangent_x);
            let slope = Vec2::new(up.x, up.z) / up.y;
            heights += (at(i, j).y as f64).powi(2);
            slopes += slope.length_squared() as f64;
        }
    }
    let count = (N * N) as f64;
    WaveSize {
        factor,
        crest_m: water.waves.iter().map(|w| w.amplitude).sum(),
        rms_height_m: (heights / count).sqrt(),
        rms_slope: (slopes / count).sqrt(),
        max_slope_bound: water.max_slope(),
    }
}

/// The factors a sweep takes: some, each from a thousandth to a thousand.
pub fn check_factors(kind: SweepKind, factors: &[f64]) -> Result<()> {
    let flag = format!("--{}", kind.name());
    if factors.is_empty() {
        return Err(Error::InvalidParameter(format!("{flag} names no factor")));
    }
    if let Some(f) = factors.iter().find(|f| !(f.is_finite() && (0.001..=1000.0).contains(*f))) {
        return Err(Error::InvalidParameter(format!("{flag} {f}: each factor must be a number from 0.001 to 1000")));
    }
    Ok(())
}

/// Measures every method of `options` over the scene's water displaced and
/// grown by each of `factors` in turn (each into `out/<kind>-<f>/`, with its
/// own report), until one is refused. Returns the per-step reports and the
/// sweep's.
pub fn run(
    gpu: &Gpu,
    scene: &Scene,
    options: &TradeoffOptions,
    kind: SweepKind,
    factors: &[f64],
    out: &Path,
    staged: &mut output::Staged,
) -> Result<(Vec<TradeoffReport>, SweepReport)> {
    check_factors(kind, factors)?;
    let flag = format!("--{}", kind.name());
    let displaced = scene.water.displaced();
    let mut reports = Vec::new();
    let mut points = Vec::new();
    let mut limit = None;
    for &f in factors {
        let (height, length) = kind.factors(f);
        let water = displaced.scaled(height, length);
        let size = wave_size(&water, f, options.time);
        // The limits: the scene check's, then the reflection map's coverage
        // (the renderer's layout). Any other error is the run's.
        let checked = scene.with_water(water).map_err(Error::from).and_then(|swept| {
            MapLayout::for_scene(&swept, swept.size, options.scales)?;
            Ok(swept)
        });
        let swept = match checked {
            Ok(swept) => swept,
            Err(Error::Input { message, .. }) => {
                if points.is_empty() {
                    return Err(Error::input(
                        &scene.path,
                        format!("{flag}: the first factor, {f}, is refused already: {message}"),
                    ));
                }
                limit = Some(format!("x{f}: {message}"));
                break;
            }
            Err(e) => return Err(e),
        };
        let dir = out.join(format!("{}-{f}", kind.name()));
        let report = super::run(gpu, &swept, options, &dir, staged)?;
        super::write_report(&report, &dir, staged)?;
        let methods = report
            .methods
            .iter()
            .map(|(name, m)| {
                let figures = SweepFigures {
                    picture_flip_mean: m.picture_flip_mean,
                    reflection_flip_mean: m.reflection_flip_mean,
                    lookup_angle_deg_mean: m.lookup_angle_deg.mean,
                    contact_gap_rate: m.contact_gap_rate,
                    gap_rate: m.gap_rate,
                };
                (name.clone(), figures)
            })
            .collect();
        points.push(SweepPoint { waves: size, methods });
        reports.push(report);
    }
    let report = SweepReport {
        scene: scene.name.clone(),
        device: gpu.info.name.clone(),
        size: scene.size,
        kind,
        choppiness: displaced.choppiness(),
        reference_rays: options.reference_rays,
        points,
        limit,
    };
    Ok((reports, report))
}

impl SweepReport {
    pub fn table(&self) -> String {
        let what = match self.kind {
            SweepKind::Amplitudes => "the waves F times as high and as long (the slopes stay)",
            SweepKind::Slopes => "the waves F times as high at the same lengths (the slopes grow F times)",
        };
        let mut s = format!(
            "\nwaterline tradeoff --{}: {} at {}x{} on {}, the water displaced (Gerstner, choppiness {}), {what}; \
             each method's picture FLIP against the reference ({} rays per pixel) / the lookup's angle error (degrees)\n",
            self.kind.name(),
            self.scene,
            self.size[0],
            self.size[1],
            self.device,
            self.choppiness,
            self.reference_rays
        );
        let names: Vec<&String> = self.points.first().map(|p| p.methods.keys().collect()).unwrap_or_default();
        s += &format!("{:>7} {:>8} {:>9} {:>9}", "F", "crest m", "rms h m", "rms slope");
        for name in &names {
            s += &format!(" {:>18}", name);
        }
        s += "\n";
        for p in &self.points {
            let w = &p.waves;
            s += &format!("{:>7} {:>8.3} {:>9.4} {:>9.3}", w.factor, w.crest_m, w.rms_height_m, w.rms_slope);
            for name in &names {
                let m = &p.methods[*name];
                s += &format!(" {:>18}", format!("{:.4} / {:.2}", m.picture_flip_mean, m.lookup_angle_deg_mean));
            }
            s += "\n";
        }
        match &self.limit {
            Some(limit) => s += &format!("the limit: {limit}\n"),
            None => s += "every factor was measured (no limit reached)\n",
        }
        s
    }
}

/// Writes `sweep-<kind>.json`.
pub fn write_report(report: &SweepReport, out: &Path, staged: &mut output::Staged) -> Result<()> {
    let name = format!("sweep-{}.json", report.kind.name());
    let json = crate::json::versioned_json(&name, SWEEP_SCHEMA_VERSION, report)?;
    staged.write(&out.join(name), json.as_bytes())
}
