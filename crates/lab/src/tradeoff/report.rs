//! The trade-off's report: the table it prints and the files it writes.

use std::path::Path;

use super::{Region, TradeoffReport, BAND_DISTANCE, CONTACT_DISTANCE, MIN_REGION_PIXELS};
use waterline::error::Result;
use waterline::method::Method;
use waterline::output;

impl TradeoffReport {
    /// Methods in the order of the table: the typical sweep, then the rest.
    pub fn ordered(&self) -> Vec<&str> {
        let mut names: Vec<&str> =
            self.methods.keys().map(|k| k.as_str()).filter(|k| k.starts_with("typical")).collect();
        names.sort_by(|a, b| {
            let k = |n: &str| self.methods[n].typical_k.unwrap_or(0.0);
            k(a).total_cmp(&k(b))
        });
        // The typical lookups (and their sweeps of k) first, by k; then the
        // rest in the table's order.
        for m in Method::every() {
            if !names.contains(&m.name()) && self.methods.contains_key(m.name()) {
                names.push(m.name());
            }
        }
        names
    }

    pub fn table(&self) -> String {
        let mut s = format!(
            "waterline tradeoff: {} at {}x{} (reflection map {}x{}) on {}\n",
            self.scene,
            self.size[0],
            self.size[1],
            self.reflection_map_size[0],
            self.reflection_map_size[1],
            self.device
        );
        s += &format!(
            "{} water pixels; {} with a true hit shown in the reflection map; {} in the band (true hit within {BAND_DISTANCE} m and shown in the map; {} more that near are not in the map); {} perturbed rays below the horizon\n",
            self.water_pixels, self.measured_pixels, self.band_pixels, self.band_unreachable_pixels, self.below_horizon_pixels
        );
        s += &format!("global distance: {:.2} m (the median d)\n", self.global_distance);
        s += "+us/MP: the water pass's time over typical's, paired round by round, in microseconds per megapixel of the output\n";
        s += &format!(
            "picture: FLIP of the final picture against the reference, the whole frame traced with {} rays per pixel (mean / p95 over the water pixels), shown with the scene's exposure and tone mapping ({}); HDR-FLIP: the same pictures' radiance, before tone mapping, over the exposures FLIP chooses for the reference; centre: against one ray through each pixel's centre, which aliases the waves as the renderer does; refl: the reflected colour the lookup read against the reflection traced; no answer: of a screen-space method's water pixels, where its march found nothing; angle: at P, between the point looked up and the true reflected ray (degrees); lookup px and FLIP of the reflection: in the reflection map, diagnostics\n",
            self.reference_rays,
            self.picture
        );
        s += &format!(
            "gap: in the band, lookups that sample sky or another object; contact: of the pixels whose unperturbed lookup sees geometry within {CONTACT_DISTANCE} m of the water, lookups that sample sky\n\n"
        );
        s += &format!(
            "{:<16} {:>9} {:>21} {:>12} {:>15} {:>15} {:>15} {:>15} {:>9} {:>13} {:>22} {:>8} {:>8} {:>7} {:>8} {:>8}  {}\n",
            "method",
            "water ms",
            "x dbs [95% CI]",
            "+us/MP",
            "picture FLIP",
            "HDR-FLIP",
            "centre FLIP",
            "refl FLIP",
            "no answer",
            "angle deg",
            "lookup px mean/p95/max",
            "gap",
            "contact",
            "FLIP",
            "outside",
            "k",
            "shader"
        );
        // A rate over no pixels (an empty band) is not a number: "-".
        let percent = |rate: f64, decimals: usize| {
            if rate.is_finite() {
                format!("{:.*}%", decimals, 100.0 * rate)
            } else {
                "-".to_string()
            }
        };
        for name in self.ordered() {
            let m = &self.methods[name];
            let e = &m.lookup_error_px;
            let r = &m.water_ratio_to_dbs;
            s += &format!(
                "{:<16} {:>9.2} {:>21} {:>12.0} {:>15} {:>15} {:>15} {:>15} {:>9} {:>13} {:>22} {:>8} {:>8} {:>7.4} {:>8} {:>8}  {}\n",
                name,
                m.water_ms,
                format!("{:.3} [{:.3}, {:.3}]", r.median, r.ci95_low, r.ci95_high),
                m.added_water_us_per_megapixel.median,
                format!("{:.4} / {:.3}", m.picture_flip_mean, m.picture_flip_p95),
                format!("{:.4} / {:.3}", m.picture_hdr_flip_mean, m.picture_hdr_flip_p95),
                format!("{:.4} / {:.3}", m.centre_flip_mean, m.centre_flip_p95),
                format!("{:.4} / {:.3}", m.reflection_flip_mean, m.reflection_flip_p95),
                percent(m.ssr_miss_rate, 1),
                format!("{:.2} / {:.1}", m.lookup_angle_deg.mean, m.lookup_angle_deg.p95),
                format!("{:.2} / {:.1} / {:.0}", e.mean, e.p95, e.max),
                percent(m.gap_rate, 1),
                percent(m.contact_gap_rate, 1),
                m.flip_mean,
                percent(m.outside_map_rate, 2),
                m.typical_k.map(|k| format!("{k:.2}")).unwrap_or_else(|| "-".into()),
                m.shader_model
            );
        }
        s += &self.regions_table();
        s += &self.fitted_table();
        if self.flicker_frames > 0 {
            s += &format!(
                "\nstability over {} frames {:.4} s apart after each viewpoint's: the reference's water changes by {:.3} sRGB levels of luma per frame ({:.3} with one ray per pixel centre), and {} of its band pixels flip between sky and object\n",
                self.flicker_frames,
                self.flicker_step_s,
                self.reference_flicker_levels,
                self.centre_flicker_levels,
                percent(self.truth_band_flip_rate, 2)
            );
            s += &format!("{:<16} {:>16} {:>16} {:>12}\n", "method", "flicker x ref", "x centre ref", "band flips");
            for name in self.ordered() {
                let m = &self.methods[name];
                s += &format!(
                    "{:<16} {:>16.3} {:>16.3} {:>12}\n",
                    name,
                    m.flicker_ratio,
                    m.centre_flicker_ratio,
                    percent(m.band_flip_rate, 2)
                );
            }
        }
        if !self.refractions.is_empty() {
            s += "\nthe refraction lookups, with DBS's reflection, against the refracted rays traced: lookup error (output px, where T' meets geometry), the path attenuated over against the true one, the underwater colour's FLIP and the picture's\n";
            s += &format!(
                "{:<10} {:>8} {:>8} {:>11} {:>10} {:>11} {:>13} {:>12} {:>16} {:>8}\n",
                "refraction",
                "px mean",
                "px p95",
                "path error",
                "path bias",
                "colour FLIP",
                "picture FLIP",
                "picture p95",
                "water x bend",
                "model"
            );
            for (name, r) in &self.refractions {
                s += &format!(
                    "{:<10} {:>8.2} {:>8.2} {:>11} {:>10} {:>11.4} {:>13.4} {:>12.3} {:>16} {:>8}\n",
                    name,
                    r.lookup_error_px.mean,
                    r.lookup_error_px.p95,
                    percent(r.path_error.mean, 1),
                    percent(r.path_bias, 1),
                    r.refraction_flip_mean,
                    r.picture_flip_mean,
                    r.picture_flip_p95,
                    format!(
                        "{:.3} [{:.3}, {:.3}]",
                        r.water_ratio_to_bend.median, r.water_ratio_to_bend.ci95_low, r.water_ratio_to_bend.ci95_high
                    ),
                    r.shader_model
                );
            }
        }
        if !self.wave_filters.is_empty() {
            s += &format!(
                "\nthe wave filters, with DBS, against the reference over the full-resolution normals: the picture's FLIP over the water, over the far water (footprints of {} normal-map texels or more) and the rest, the far water's luminance over the reference's, HDR-FLIP over the water; where the sun glints (the reference's glint at least {}% of its radiance: glint share of the water), HDR-FLIP there and the radiance's luminance over the reference's; the flicker over the reference's; the water pass's time over the unfiltered one's, the frame's, and the water pass's with the glint over without it (paired by round)\n",
                super::FAR_TEXELS,
                100.0 * super::filtering::GLINT_SHARE
            );
            s += &format!(
                "{:<10} {:>13} {:>12} {:>9} {:>9} {:>10} {:>11} {:>9} {:>12} {:>14} {:>13} {:>8} {:>22} {:>22} {:>22} {:>8}\n",
                "waves",
                "picture FLIP",
                "picture p95",
                "far FLIP",
                "near FLIP",
                "far share",
                "far energy",
                "HDR-FLIP",
                "glint share",
                "glint HDR-FLIP",
                "glint energy",
                "flicker",
                "water x none",
                "frame x none",
                "water glint x off",
                "model"
            );
            let interval = |r: &crate::stats::Ratio| format!("{:.3} [{:.3}, {:.3}]", r.median, r.ci95_low, r.ci95_high);
            for (name, w) in &self.wave_filters {
                s += &format!(
                    "{:<10} {:>13.4} {:>12.3} {:>9.4} {:>9.4} {:>10} {:>11.3} {:>9.4} {:>12} {:>14.4} {:>13.3} {:>8.3} {:>22} {:>22} {:>22} {:>8}\n",
                    name,
                    w.picture_flip_mean,
                    w.picture_flip_p95,
                    w.far_flip_mean,
                    w.near_flip_mean,
                    percent(w.far_share, 1),
                    w.far_luminance_ratio,
                    w.picture_hdr_flip_mean,
                    percent(w.glint_share, 1),
                    w.glint_hdr_flip_mean,
                    w.glint_luminance_ratio,
                    w.flicker_ratio,
                    interval(&w.water_ratio_to_none),
                    interval(&w.frame_ratio_to_none),
                    w.glint_water_ratio.as_ref().map_or("-".to_string(), interval),
                    w.shader_model
                );
            }
        }
        if !self.path.is_empty() {
            s += &format!(
                "\nalong the path, {} viewpoints from t = {:.2} s to {:.2} s: per viewpoint, the mean lookup error (px) and FLIP; their mean and the worst viewpoint\n",
                self.viewpoints.len(),
                self.viewpoints.first().map_or(0.0, |v| v.time),
                self.viewpoints.last().map_or(0.0, |v| v.time)
            );
            s += &format!(
                "{:<16} {:>10} {:>18} {:>10} {:>18} {:>13} {:>20}\n",
                "method",
                "px mean",
                "px worst (at t)",
                "FLIP mean",
                "FLIP worst (at t)",
                "picture mean",
                "picture worst (at t)"
            );
            for name in self.ordered() {
                let p = &self.path[name];
                s += &format!(
                    "{:<16} {:>10.2} {:>18} {:>10.4} {:>18} {:>13.4} {:>20}\n",
                    name,
                    p.lookup_error_px_mean,
                    format!("{:.2} ({:.2} s)", p.worst_lookup_error_px_mean, p.worst_lookup_time),
                    p.flip_mean,
                    format!("{:.4} ({:.2} s)", p.worst_flip_mean, p.worst_flip_time),
                    p.picture_flip_mean,
                    format!("{:.4} ({:.2} s)", p.worst_picture_flip_mean, p.worst_picture_flip_time)
                );
            }
        }
        s
    }
}

impl TradeoffReport {
    /// The picture's FLIP by region, the lookup's own beside it, and the
    /// band by object.
    fn regions_table(&self) -> String {
        let Some(first) = self.methods.values().next() else { return String::new() };
        let pixels = |r: Region| first.regions.picture(r).pixels;
        let mut s = format!(
            "\nthe picture's FLIP by region (mean over the region's pixels, with the 95 % interval over viewpoints where there are several; n/a under {MIN_REGION_PIXELS} pixels): band, R' meets geometry within {BAND_DISTANCE} m that the map shows ({} px); shown, geometry the map shows ({} px); hidden, geometry the map does not show, which no lookup can find ({} px); water, every water pixel ({} px); lookup: the reflected colour the lookup read against a perfect lookup's, in the map\n",
            pixels(Region::Band),
            pixels(Region::Shown),
            pixels(Region::Hidden),
            pixels(Region::Water)
        );
        let columns = ["band", "shown", "hidden", "water", "band HDR-FLIP", "lookup band", "lookup shown"];
        s += &format!("{:<20}", "method");
        columns.iter().for_each(|c| s += &format!(" {c:>24}"));
        s += "\n";
        for name in self.ordered() {
            let r = &self.methods[name].regions;
            let lookup = |region: Region| r.lookup_flip.get(region.name()).map_or("-".to_string(), |f| f.text());
            s += &format!("{name:<20}");
            for cell in [
                r.picture(Region::Band).text(),
                r.picture(Region::Shown).text(),
                r.picture(Region::Hidden).text(),
                r.picture(Region::Water).text(),
                r.picture_hdr_flip[Region::Band.name()].text(),
                lookup(Region::Band),
                lookup(Region::Shown),
            ] {
                s += &format!(" {cell:>24}");
            }
            s += "\n";
        }
        // The objects whose band has enough pixels for a figure; how many
        // others there are.
        let by_object = &first.regions.band_picture_flip_by_object;
        let objects: Vec<&String> = by_object.keys().filter(|o| by_object[*o].pixels >= MIN_REGION_PIXELS).collect();
        let others = by_object.len() - objects.len();
        if !by_object.is_empty() {
            s += &format!(
                "\nthe picture's FLIP along each object's own waterline (its band pixels; objects of one name together; {others} more with under {MIN_REGION_PIXELS} band pixels)\n"
            );
        }
        if !objects.is_empty() {
            s += &format!("{:<20}", "method");
            objects.iter().for_each(|o| s += &format!(" {:>24}", format!("{o} ({} px)", by_object[*o].pixels)));
            s += "\n";
            for name in self.ordered() {
                let by_object = &self.methods[name].regions.band_picture_flip_by_object;
                s += &format!("{name:<20}");
                objects.iter().for_each(|o| s += &format!(" {:>24}", by_object[*o].text()));
                s += "\n";
            }
        }
        s
    }

    /// With `--fit-k`: each typical lookup at its fitted constant.
    fn fitted_table(&self) -> String {
        let Some(first) = self.fitted_k.values().next() else { return String::new() };
        let list = |v: &[usize]| v.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(", ");
        let mut s = format!(
            "\nthe typical lookups at the k fitted to the shown region's picture FLIP on viewpoints {}, judged on viewpoints {}: the picture's FLIP there over the shown region, the band and the whole water\n",
            list(&first.fit_viewpoints),
            list(&first.judge_viewpoints)
        );
        s += &format!(
            "{:<20} {:>8} {:>24} {:>24} {:>24}   k tried (fit FLIP)\n",
            "method", "k", "shown", "band", "water"
        );
        for (name, f) in &self.fitted_k {
            let tried: Vec<String> =
                f.tried.iter().map(|t| format!("{:.3} ({:.4})", t.k, t.fit_shown_picture_flip)).collect();
            s += &format!(
                "{name:<20} {:>8.3} {:>24} {:>24} {:>24}   {}\n",
                f.k,
                f.shown_picture_flip.text(),
                f.band_picture_flip.text(),
                f.water_picture_flip.text(),
                tried.join(", ")
            );
        }
        s
    }

    /// The Pareto plot's error axis: its label, and a method's value on it.
    fn pareto_label(&self) -> String {
        match Region::named(&self.pareto_error) {
            Some(Region::Water) => "picture FLIP over the whole water".to_string(),
            Some(region) => format!("picture FLIP over the {} region", region.name()),
            None => "mean lookup error, reflection-map pixels".to_string(),
        }
    }

    fn pareto_error_of(&self, m: &super::MethodFigures) -> f64 {
        match Region::named(&self.pareto_error) {
            Some(region) => m.regions.picture(region).mean,
            None => m.lookup_error_px.mean,
        }
    }
}

/// Writes tradeoff.json and the Pareto plot (SVG and PNG) of water-pass cost
/// against the error `TradeoffReport::pareto_error` names.
/// (Staged: the caller commits them with the rest of the run's outputs.)
pub fn write_report(report: &TradeoffReport, out: &Path, staged: &mut output::Staged) -> Result<()> {
    let json = crate::json::versioned_json("tradeoff.json", super::TRADEOFF_SCHEMA_VERSION, report)?;
    staged.write(&out.join("tradeoff.json"), json.as_bytes())?;
    // The fit's grid would crowd the plot: of it, only what a fit chose.
    let chosen = |n: &str| report.fitted_k.values().any(|f| f.variant == n);
    let points: Vec<(String, f64, f64, bool)> = report
        .ordered()
        .into_iter()
        .filter(|n| !report.methods[*n].fit_only || chosen(n))
        .map(|n| {
            let m = &report.methods[n];
            (n.to_string(), m.water_ms, report.pareto_error_of(m), m.shader_model == "ps_2_0")
        })
        .collect();
    let title =
        format!("Cost against accuracy: {} {}x{}, {}", report.scene, report.size[0], report.size[1], report.device);
    let svg = crate::plot::pareto_svg(&title, ("water pass, median ms", &report.pareto_label()), &points);
    staged.write(&out.join("pareto.svg"), svg.as_bytes())?;
    if !report.viewpoints.is_empty() {
        // The paper's methods and the march along the path (the sweep's other
        // constants would crowd it).
        let shown = [
            "typical",
            "typical-fade",
            "typical-eye",
            "dbs",
            "dbp",
            "global",
            "direction",
            "secant",
            "adaptive",
            "march",
        ];
        let series: Vec<(String, Vec<(f64, f64)>)> = report
            .ordered()
            .into_iter()
            .filter(|name| shown.contains(name))
            .map(|name| {
                let points = report.viewpoints.iter().map(|v| (v.time, v.methods[name].lookup_error_px_mean)).collect();
                (name.to_string(), points)
            })
            .collect();
        let svg = crate::plot::line_chart_svg(
            &format!(
                "Mean lookup error at each viewpoint along the path: {} {}x{}",
                report.scene, report.size[0], report.size[1]
            ),
            "path time (s)",
            "reflection-map pixels",
            &series,
        );
        staged.write(&out.join("viewpoints.svg"), svg.as_bytes())?;
        staged.png(&out.join("viewpoints.png"), &crate::plot::svg_to_png(&svg)?)?;
    }
    staged.png(&out.join("pareto.png"), &crate::plot::svg_to_png(&svg)?)
}
