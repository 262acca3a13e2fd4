//! The Fresnel table (built on the GPU from the GLSL optics) against the
//! exact formula and physical facts.

use crate::common;

use waterline::optics::{self, AIR_IOR, WATER_IOR};
use waterline::passes::fresnel::{FRESNEL_MAX_SIGMA, FRESNEL_SLOPE_ROWS, FRESNEL_TABLE_SIZE};
use waterline::Method;

/// Unpolarised reflectance from the textbook formula, in f64, written out
/// independently of crates/scene/src/optics.rs.
fn exact_reflectance(theta_i: f64, n1: f64, n2: f64) -> f64 {
    let sin_t = n1 / n2 * theta_i.sin();
    if sin_t >= 1.0 {
        return 1.0;
    }
    let theta_t = sin_t.asin();
    let (ci, ct) = (theta_i.cos(), theta_t.cos());
    let rs = ((n1 * ci - n2 * ct) / (n1 * ci + n2 * ct)).powi(2);
    let rp = ((n1 * ct - n2 * ci) / (n1 * ct + n2 * ci)).powi(2);
    0.5 * (rs + rp)
}

#[test]
fn the_table_on_the_gpu_matches_the_exact_formula() {
    let text = common::scene_header([0.0, 2.0, 0.0], [0.0, 0.0, -8.0], [64, 48]) + &common::water("");
    let scene = common::inline_scene("fresnel", &text);
    let gpu = common::gpu();
    let renderer = common::render(&gpu, &scene, Method::DBS, false);
    let table = renderer.read_fresnel_table(&gpu).expect("fresnel table");
    drop(renderer);
    common::finish(&gpu);

    assert_eq!(table.width, FRESNEL_TABLE_SIZE);
    let (n1, n2) = (AIR_IOR as f64, WATER_IOR as f64);
    let mut worst = 0.0f64;
    for i in 0..table.width {
        let cos_alpha = i as f64 / (table.width - 1) as f64;
        let alpha = cos_alpha.acos();
        let theta = (alpha.sin() / n2).asin();
        let reflectance = exact_reflectance(alpha, n1, n2);
        let transmittance = 1.0 - exact_reflectance(theta, n2, n1);
        let t = table.at(i, 0);
        worst = worst.max((t[0] as f64 - reflectance).abs()).max((t[1] as f64 - transmittance).abs());
        // Energy: reflectance and transmittance of the same interface at
        // matching angles sum to one (Stokes reciprocity), within the f32
        // rounding of the two angles near grazing.
        assert!((t[0] + t[1] - 1.0).abs() < 1e-4, "entry {i}: R + T = {}", t[0] + t[1]);
        // And the Rust optics agree with the GPU's.
        let (r, tr) = optics::fresnel_terms(cos_alpha as f32, WATER_IOR);
        assert!(
            (r - t[0]).abs() < 1e-4 && (tr - t[1]).abs() < 1e-4,
            "entry {i}: Rust ({r}, {tr}) vs GPU ({}, {})",
            t[0],
            t[1]
        );
    }
    println!("largest difference from the exact formula: {worst:.2e}");
    assert!(worst < 1e-4, "the table differs from the exact formula by {worst}");
    let last = table.at(table.width - 1, 0);
    assert!((last[0] - 0.0204).abs() < 1e-4, "reflectance at normal incidence is {}", last[0]);
    assert!((table.at(0, 0)[0] - 1.0).abs() < 1e-6, "reflectance at grazing incidence is {}", table.at(0, 0)[0]);

    // The rows below the first: the reflectance averaged over the slopes of
    // filtered waves, as the Rust optics average it, and what such an
    // average must do.
    assert_eq!(table.height, FRESNEL_SLOPE_ROWS);
    for j in 1..table.height {
        let sigma = j as f32 / (table.height - 1) as f32 * FRESNEL_MAX_SIGMA;
        for i in 0..table.width {
            let cos_alpha = i as f32 / (table.width - 1) as f32;
            let t = table.at(i, j);
            let rust = optics::mean_fresnel_reflectance(cos_alpha, sigma, AIR_IOR, WATER_IOR);
            assert!((t[0] - rust).abs() < 1e-4, "({i}, {j}): GPU {} vs Rust {rust}", t[0]);
            assert!((t[0] + t[1] - 1.0).abs() < 1e-5 && (0.0..=1.0).contains(&t[0]), "({i}, {j}): {t:?}");
        }
        // Looking straight down, tilted normals reflect more than the mean
        // one; at grazing, some slopes face the eye and reflect less than 1.
        let (down, grazing) = (table.at(table.width - 1, j)[0], table.at(0, j)[0]);
        assert!(down >= table.at(table.width - 1, j - 1)[0] - 1e-6, "row {j}: straight down {down}");
        assert!(grazing <= table.at(0, j - 1)[0] + 1e-6, "row {j}: grazing {grazing}");
    }
    let last = table.height - 1;
    let (down, grazing) = (table.at(table.width - 1, last)[0], table.at(0, last)[0]);
    assert!(down > 0.022 && grazing < 0.9, "at sigma {FRESNEL_MAX_SIGMA}: straight down {down}, grazing {grazing}");
}

#[test]
fn fresnel_facts() {
    // Normal incidence: ((n - 1) / (n + 1))^2 = 0.0204.
    assert!((optics::fresnel_reflectance(1.0, AIR_IOR, WATER_IOR) - 0.0204).abs() < 1e-4);
    // Grazing: everything is reflected.
    assert!((optics::fresnel_reflectance(0.0, AIR_IOR, WATER_IOR) - 1.0).abs() < 1e-6);
    // Brewster's angle, atan(n2 / n1) = 53.1 degrees: p-reflectance vanishes.
    let brewster = (WATER_IOR / AIR_IOR).atan();
    assert!((brewster.to_degrees() - 53.1).abs() < 0.05);
    let (rs, rp) = optics::fresnel_polarised(brewster.cos(), AIR_IOR, WATER_IOR);
    assert!(rp < 1e-10 && rs > 0.05, "at Brewster's angle rs = {rs}, rp = {rp}");
    // Total internal reflection from water beyond asin(1 / 1.333) = 48.6 degrees.
    let critical = (AIR_IOR / WATER_IOR).asin().to_degrees();
    assert!((critical - 48.6).abs() < 0.05, "critical angle {critical}");
    for degrees in [48.7f32, 60.0, 80.0, 89.9, 90.0] {
        let r = optics::fresnel_reflectance(degrees.to_radians().cos(), WATER_IOR, AIR_IOR);
        assert_eq!(r, 1.0, "from water at {degrees} degrees: R = {r}");
    }
    let below = optics::fresnel_reflectance(48.5f32.to_radians().cos(), WATER_IOR, AIR_IOR);
    assert!(below < 1.0, "from water at 48.5 degrees: R = {below}");
    // Every angle on both sides stays finite and within [0, 1].
    for i in 0..=9000 {
        let c = (i as f32 / 100.0).to_radians().cos();
        for (a, b) in [(AIR_IOR, WATER_IOR), (WATER_IOR, AIR_IOR)] {
            let r = optics::fresnel_reflectance(c, a, b);
            assert!(r.is_finite() && (0.0..=1.0).contains(&r), "R({c}, {a}, {b}) = {r}");
        }
    }
}
