//! The four scenes a reviewer asks for (quay, pier, shore, harbour-dense)
//! are what they say they are: each test checks the property the scene is
//! there to show, from its geometry as loaded, and would fail if the scene
//! were changed so that it no longer shows it. The quay and the pier are
//! also checked against the trade-off's figures: DBP's lookup error below
//! DBS's at the quay, above it under the pier.

use crate::common;

use std::process::Command;

use glam::DVec3;
use waterline::scene::{Object, Scene};

/// The scene's camera as eye rays: `ray(x, y)` through normalized-device
/// coordinates (x right, y up, -1..1), and `project` back.
struct View {
    eye: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    tan_y: f64,
    aspect: f64,
}

impl View {
    fn of(scene: &Scene) -> View {
        let eye = scene.camera.position;
        let forward = (scene.camera.target - eye).normalize();
        let right = forward.cross(DVec3::Y).normalize();
        let up = right.cross(forward);
        let tan_y = (scene.camera.fov_y / 2.0).tan();
        View { eye, forward, right, up, tan_y, aspect: scene.size[0] as f64 / scene.size[1] as f64 }
    }

    fn ray(&self, x: f64, y: f64) -> DVec3 {
        (self.forward + self.right * (x * self.tan_y * self.aspect) + self.up * (y * self.tan_y)).normalize()
    }

    /// Normalized-device x and y of `p`, if it is in front of the eye.
    fn project(&self, p: DVec3) -> Option<(f64, f64)> {
        let d = p - self.eye;
        let z = d.dot(self.forward);
        (z > 0.0).then(|| (d.dot(self.right) / (z * self.tan_y * self.aspect), d.dot(self.up) / (z * self.tan_y)))
    }

    fn in_view(&self, p: DVec3) -> bool {
        self.project(p).is_some_and(|(x, y)| x.abs() <= 1.0 && y.abs() <= 1.0)
    }
}

/// An object's triangles in world space, each with its unit face normal
/// (the models wind counter-clockwise seen from outside).
fn triangles(scene: &Scene, object: &Object) -> Vec<([DVec3; 3], DVec3)> {
    let mesh = &scene.meshes[object.mesh];
    let p = |i: u32| object.transform.transform_point3(DVec3::from(mesh.vertices[i as usize].position.map(f64::from)));
    mesh.indices
        .chunks_exact(3)
        .map(|t| {
            let corners = [p(t[0]), p(t[1]), p(t[2])];
            let normal = (corners[1] - corners[0]).cross(corners[2] - corners[0]).normalize_or_zero();
            (corners, normal)
        })
        .filter(|(_, n)| *n != DVec3::ZERO)
        .collect()
}

fn area(t: &[DVec3; 3]) -> f64 {
    (t[1] - t[0]).cross(t[2] - t[0]).length() / 2.0
}

/// Where the ray `origin + t dir` (t > 0) meets triangle `t` (Möller-Trumbore), if it does.
fn hit(origin: DVec3, dir: DVec3, t: &[DVec3; 3]) -> Option<f64> {
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let s = origin - t[0];
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = dir.dot(q) / det;
    let distance = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && distance > 1e-6).then_some(distance)
}

/// Every triangle of the scene, with its object's name.
fn all_triangles(scene: &Scene) -> Vec<(&str, [DVec3; 3], DVec3)> {
    scene
        .objects
        .iter()
        .flat_map(|o| triangles(scene, o).into_iter().map(move |(t, n)| (o.name.as_str(), t, n)))
        .collect()
}

/// The first surface the ray meets: its object's name and its face normal.
fn first_hit<'a>(all: &'a [(&'a str, [DVec3; 3], DVec3)], origin: DVec3, dir: DVec3) -> Option<(&'a str, DVec3)> {
    all.iter()
        .filter_map(|(name, t, n)| hit(origin, dir, t).map(|d| (d, *name, *n)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, name, n)| (name, n))
}

/// The mirror ray of the eye ray through (x, y): where it meets the water
/// plane and its direction up from there (the rest plane, no waves).
fn mirror_ray(scene: &Scene, view: &View, x: f64, y: f64) -> Option<(DVec3, DVec3)> {
    let dir = view.ray(x, y);
    let h = scene.water.height;
    (dir.y < 0.0).then(|| {
        let p = view.eye + dir * ((h - view.eye.y) / dir.y);
        (p, DVec3::new(dir.x, -dir.y, dir.z))
    })
}

fn object<'a>(scene: &'a Scene, name: &str) -> &'a Object {
    scene.objects.iter().find(|o| o.name == name).unwrap_or_else(|| panic!("{}: no object '{name}'", scene.name))
}

/// The quay: a wall broad and close, facing the camera squarely, in
/// steeper waves than harbor's, so that the mirror rays meet vertical
/// surfaces facing the eye, which is what DBP assumes.
#[test]
fn quay_is_a_broad_wall_facing_the_camera_in_choppy_water() {
    let scene = common::bundled("quay");
    let wall = object(&scene, "quay-wall");
    let width = wall.bounds.max.x - wall.bounds.min.x;
    assert!(width >= 60.0, "quay: the wall is {width:.1} m wide");
    assert!(
        wall.bounds.min.y < scene.water.height && wall.bounds.max.y > scene.water.height + 4.0,
        "quay: the wall stands in the water, 4 m or more above it"
    );
    let distance = scene.camera.position.z - wall.bounds.max.z;
    assert!((4.0..=15.0).contains(&distance), "quay: the camera is {distance:.1} m from the wall's face");
    let harbor = common::bundled("harbor");
    assert!(
        scene.water.max_slope() > 1.4 * harbor.water.max_slope(),
        "quay: the waves' steepest slope {:.3} is not well above harbor's {:.3}",
        scene.water.max_slope(),
        harbor.water.max_slope()
    );
    // Every mirror ray along rows across the lower half of the picture
    // meets a vertical surface facing the eye (the wall's face or what is
    // fixed flat on it), none the sky.
    let view = View::of(&scene);
    let all = all_triangles(&scene);
    let mut rays = 0;
    for y in [-0.9, -0.6, -0.3] {
        for i in 0..=20 {
            let x = -1.0 + 0.1 * i as f64;
            let (p, r) = mirror_ray(&scene, &view, x, y).expect("the lower half of the picture is water");
            let (name, n) =
                first_hit(&all, p, r).unwrap_or_else(|| panic!("quay: the mirror ray at ({x}, {y}) sees the sky"));
            assert!(n.y.abs() < 1e-3 && n.z > 0.99, "quay: the mirror ray at ({x}, {y}) meets {name} facing {n}");
            rays += 1;
        }
    }
    println!("quay: {width:.0} m of wall {distance:.1} m away; max slope {:.3} (harbor {:.3}); {rays} mirror rays all on surfaces facing the eye", scene.water.max_slope(), harbor.water.max_slope());
}

/// The pier: a deck on piles above the water, its underside facing down,
/// the camera under it, so that the mirror rays in the middle of the
/// picture meet the underside: the horizontal surface DBP's vertical plane
/// does not fit.
#[test]
fn pier_deck_is_above_the_water_with_its_underside_reflected() {
    let scene = common::bundled("pier");
    let deck = object(&scene, "deck");
    let h = scene.water.height;
    let underside = deck.bounds.min.y;
    assert!(underside > h + 1.0, "pier: the deck's underside is {:.2} m above the water", underside - h);
    let down: f64 = triangles(&scene, deck)
        .iter()
        .filter(|(t, n)| n.y < -0.999 && t.iter().all(|p| (p.y - underside).abs() < 1e-3))
        .map(|(t, _)| area(t))
        .sum();
    assert!(down >= 200.0, "pier: {down:.0} m² of the deck faces down at its underside");
    let piles = scene
        .objects
        .iter()
        .filter(|o| o.name.starts_with("pile-") && o.bounds.min.y < h && o.bounds.max.y >= underside - 0.5)
        .count();
    assert!(piles >= 8, "pier: {piles} piles stand in the water up to the deck");
    assert!(scene.camera.position.y < underside, "pier: the camera is above the underside");
    // The mirror rays across the middle of the lower half all meet the
    // deck (its underside, or the beams and stringers under it), and most
    // of them a surface facing down.
    let view = View::of(&scene);
    let all = all_triangles(&scene);
    let (mut rays, mut facing_down) = (0, 0);
    for j in 0..7 {
        for i in 0..=10 {
            let (x, y) = (-0.5 + 0.1 * i as f64, -0.8 + 0.1 * j as f64);
            let (p, r) = mirror_ray(&scene, &view, x, y).expect("the lower half of the picture is water");
            let (name, n) = first_hit(&all, p, r)
                .unwrap_or_else(|| panic!("pier: the mirror ray at ({x:.1}, {y:.1}) sees the sky"));
            assert!(
                ["deck", "beam-", "stringer-"].iter().any(|part| name.starts_with(part)),
                "pier: the mirror ray at ({x:.1}, {y:.1}) meets {name}, not the deck"
            );
            rays += 1;
            if n.y < -0.99 {
                facing_down += 1;
            }
        }
    }
    assert!(facing_down * 4 >= rays * 3, "pier: only {facing_down} of {rays} mirror rays meet a surface facing down");
    println!("pier: underside {:.2} m up, {down:.0} m² facing down, {piles} piles; {facing_down} of {rays} mirror rays meet a surface facing down", underside - h);
}

/// The shore: terrain crossing the water plane at a shallow slope, its
/// contact line across the picture, shallows in front of it.
#[test]
fn shore_terrain_crosses_the_water_at_a_shallow_slope() {
    let scene = common::bundled("shore");
    let beach = object(&scene, "beach");
    let h = scene.water.height;
    let tris = triangles(&scene, beach);
    let crossing: Vec<&([DVec3; 3], DVec3)> =
        tris.iter().filter(|(t, _)| t.iter().any(|p| p.y > h) && t.iter().any(|p| p.y < h)).collect();
    assert!(crossing.len() >= 50, "shore: only {} triangles cross the water", crossing.len());
    let slopes: Vec<f64> = crossing.iter().map(|(_, n)| n.y.clamp(-1.0, 1.0).acos().to_degrees()).collect();
    let steepest = slopes.iter().cloned().fold(0.0, f64::max);
    let mean = slopes.iter().sum::<f64>() / slopes.len() as f64;
    assert!(crossing.iter().all(|(_, n)| n.y > 0.0), "shore: the terrain faces down where it crosses the water");
    assert!(
        steepest < 15.0 && mean > 2.0,
        "shore: slopes where the terrain crosses the water {mean:.1} deg mean, {steepest:.1} deg steepest"
    );
    // The contact line runs across the picture.
    let view = View::of(&scene);
    let xs: Vec<f64> = crossing
        .iter()
        .map(|(t, _)| (t[0] + t[1] + t[2]) / 3.0)
        .filter(|c| view.in_view(*c))
        .filter_map(|c| view.project(c).map(|(x, _)| x))
        .collect();
    let spread = xs.iter().cloned().fold(f64::MIN, f64::max) - xs.iter().cloned().fold(f64::MAX, f64::min);
    assert!(!xs.is_empty() && spread > 1.2, "shore: the contact line spans {spread:.2} of the picture's width (2)");
    // Shallows: of the water the camera sees, a good part is under 1 m deep
    // over the terrain, where the refraction shows it.
    let (mut water, mut shallow) = (0, 0);
    for j in 0..18 {
        for i in 0..32 {
            let (x, y) = (-1.0 + (i as f64 + 0.5) / 16.0, -1.0 + (j as f64 + 0.5) / 9.0);
            let dir = view.ray(x, y);
            if dir.y >= 0.0 {
                continue;
            }
            let p = view.eye + dir * ((h - view.eye.y) / dir.y);
            // The first thing the eye ray meets: terrain above the water, or the water.
            if tris.iter().any(|(t, _)| hit(view.eye, dir, t).is_some_and(|d| view.eye.y + d * dir.y > h)) {
                continue;
            }
            water += 1;
            let depth = tris.iter().filter_map(|(t, _)| hit(p, DVec3::NEG_Y, t)).fold(f64::INFINITY, f64::min);
            if depth < 1.0 {
                shallow += 1;
            }
        }
    }
    assert!(
        water > 0 && shallow * 5 >= water,
        "shore: {shallow} of {water} sampled water pixels are over shallows under 1 m"
    );
    println!(
        "shore: {} triangles cross the water, slope {mean:.1} deg mean, {steepest:.1} deg steepest; contact line across {spread:.2} of 2; {shallow} of {water} water samples over shallows",
        crossing.len()
    );
}

/// The dense harbour: hundreds of objects of every bundled kind, most of
/// them in the picture.
#[test]
fn dense_harbour_has_hundreds_of_objects_in_view() {
    let scene = common::bundled("harbour-dense");
    let n = scene.objects.len();
    assert!(n >= 200, "harbour-dense: {n} objects");
    let view = View::of(&scene);
    let in_view = scene.objects.iter().filter(|o| view.in_view(o.bounds.centre())).count();
    assert!(in_view >= 150, "harbour-dense: {in_view} of {n} objects' centres are in the picture");
    for model in ["post.obj", "hull.obj", "sphere.obj", "box.obj"] {
        let count = scene.objects.iter().filter(|o| scene.meshes[o.mesh].path.ends_with(model)).count();
        assert!(count >= 9, "harbour-dense: {count} objects of {model}");
    }
    let standing = scene
        .objects
        .iter()
        .filter(|o| o.bounds.min.y < scene.water.height && o.bounds.max.y > scene.water.height)
        .count();
    assert!(standing >= 150, "harbour-dense: {standing} objects cross the water");
    let triangles: usize = scene.objects.iter().map(|o| scene.meshes[o.mesh].triangle_count()).sum();
    println!("harbour-dense: {n} objects ({in_view} in view, {standing} crossing the water), {triangles} triangles");
}

/// The purpose in figures: `waterline tradeoff` (small, validated): DBP's
/// mean lookup error is below DBS's at the quay and above it under the pier.
#[test]
fn dbp_beats_dbs_at_the_quay_and_loses_under_the_pier() {
    let mean = |name: &str| -> (f64, f64) {
        let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("scenes-tradeoff-{name}"));
        let _ = std::fs::remove_dir_all(&out);
        let output = Command::new(env!("CARGO_BIN_EXE_waterline"))
            .args(["tradeoff", "--scene", &format!("assets/scenes/{name}.toml"), "--methods", "dbs,dbp"])
            .args(["--size", "384x216", "--frames", "2", "--warmup", "1", "--validate", "--out"])
            .arg(&out)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("run waterline tradeoff");
        assert!(output.status.success(), "tradeoff on {name} failed:\n{}", String::from_utf8_lossy(&output.stderr));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("tradeoff.json")).expect("read")).expect("parses");
        let px = |m: &str| json["methods"][m]["lookup_error_px"]["mean"].as_f64().expect("a mean lookup error");
        let (dbs, dbp) = (px("dbs"), px("dbp"));
        println!("{name}: mean lookup error DBS {dbs:.3} px, DBP {dbp:.3} px (384x216)");
        (dbs, dbp)
    };
    let (dbs, dbp) = mean("quay");
    assert!(dbp < 0.8 * dbs, "quay: DBP's lookup error {dbp:.3} px is not well below DBS's {dbs:.3}");
    let (dbs, dbp) = mean("pier");
    assert!(dbp > 1.05 * dbs, "pier: DBP's lookup error {dbp:.3} px is not above DBS's {dbs:.3}");
}
