//! The boat hull, the one model with a hand-shaped profile.

use std::f64::consts::PI;

use glam::{dvec2, dvec3, DVec2, DVec3};

use crate::mesh::Mesh;

/// Boat hull: length 1 along z (stern transom at -0.5, pointed bow at +0.5),
/// beam about 0.35, keel about 0.2 below the waterline y = 0, sheer line
/// from y = 0.12 (stern) to y = 0.16 (bow), closed by a flat deck and a
/// transom. Smooth normals within the shell, hard edges at the sheer line,
/// the transom and the stem.
pub fn make_hull() -> Mesh {
    const STATIONS: usize = 32; // segments along z
    const LOWER: usize = 12; // segments per side, keel to waterline
    const UPPER: usize = 3; // segments per side, waterline to sheer
    const PER_SIDE: usize = LOWER + UPPER;
    const COLS: usize = 2 * PER_SIDE + 1; // port sheer .. keel .. starboard sheer

    // s in [0, 1] from stern to bow.
    let half_beam = |s: f64| {
        let f = if s < 0.42 {
            let u = (0.42 - s) / 0.42;
            1.0 - 0.3 * u * u
        } else {
            let u = (s - 0.42) / 0.58;
            (1.0 - u * u) * (1.0 - 0.15 * u * (1.0 - u))
        };
        0.175 * f.max(0.0)
    };
    let depth = |s: f64| {
        let aft = 1.0 - 0.35 * (1.0 - s).powi(3); // shallower at the transom
        let fwd = 1.0 - 0.55 * s.powi(3); // keel rises towards the stem
        0.2 * aft * fwd
    };
    let sheer = |s: f64| 0.12 + 0.04 * s * s;
    let fullness = |s: f64| 2.6 - 1.2 * s * s; // superellipse exponent: V-shaped at the bow

    // Profile point `k` in 0..COLS of station s, as (x, y).
    let profile = |s: f64, k: usize| -> DVec2 {
        let (side, m) = if k < PER_SIDE { (-1.0, PER_SIDE - k) } else { (1.0, k - PER_SIDE) };
        let (b, d, h, e) = (half_beam(s), depth(s), sheer(s), fullness(s));
        if m <= LOWER {
            let phi = 0.5 * PI * m as f64 / LOWER as f64;
            let x = b * phi.sin().powf(2.0 / e);
            let y = -d * phi.cos().powf(2.0 / e);
            dvec2(side * x, y)
        } else {
            let t = (m - LOWER) as f64 / UPPER as f64;
            let y = h * t;
            dvec2(side * b * (1.0 + 0.1 * t), y) // slight flare
        }
    };
    // A profile point placed at station s.
    let at = |p: DVec2, s: f64| dvec3(p.x, p.y, s - 0.5);

    // Shell: one shared grid, smooth normals within it.
    let mut shell = Mesh::default();
    let mut grid = vec![[0u32; COLS]; STATIONS + 1];
    for (i, row) in grid.iter_mut().enumerate() {
        let s = i as f64 / STATIONS as f64;
        for (k, idx) in row.iter_mut().enumerate() {
            *idx = shell.vertex(at(profile(s, k), s), DVec3::ZERO, dvec2(k as f64 / (COLS - 1) as f64, s));
        }
    }
    for i in 0..STATIONS {
        for k in 0..COLS - 1 {
            // k grows towards +x, i towards +z: x cross z = -y, outward at the keel.
            let (a, b) = (grid[i][k], grid[i][k + 1]);
            let (c, d) = (grid[i + 1][k + 1], grid[i + 1][k]);
            if i + 1 == STATIONS && k >= PER_SIDE {
                // The stem station lies in the plane x = 0: on the starboard
                // side split along b-d so no triangle lies wholly in it.
                shell.tri(a, b, d);
                shell.tri(b, c, d);
            } else {
                shell.quad(a, b, c, d);
            }
        }
    }
    shell.smooth_normals();

    // Deck: flat strip between the sheer lines at y = sheer(s), normal +y.
    let mut deck = Mesh::default();
    let w = 2.0 * 0.175 * 1.1;
    let mut port = Vec::new();
    let mut star = Vec::new();
    for i in 0..=STATIONS {
        let s = i as f64 / STATIONS as f64;
        let p = profile(s, 0);
        let q = dvec2(profile(s, COLS - 1).x, p.y);
        port.push(deck.vertex(at(p, s), DVec3::Y, dvec2(0.5 + p.x / w, s)));
        star.push(deck.vertex(at(q, s), DVec3::Y, dvec2(0.5 + q.x / w, s)));
    }
    for i in 0..STATIONS {
        // (port_i, port_i+1, star_i+1): +z then +x, and z cross x = +y.
        if i + 1 == STATIONS {
            deck.tri(port[i], port[i + 1], star[i]); // bow: port and starboard meet
        } else {
            deck.quad(port[i], port[i + 1], star[i + 1], star[i]);
        }
    }
    deck.smooth_normals();

    // Transom: flat fan at z = -0.5 over the stern profile, closed by the deck edge.
    let mut transom = Mesh::default();
    let ring: Vec<DVec2> = (0..COLS).map(|k| profile(0.0, k)).collect();
    let cy = 0.5 * (ring[PER_SIDE].y + ring[0].y) * 0.8;
    let depth0 = depth(0.0) + sheer(0.0);
    let tuv = |p: DVec2| dvec2(0.5 + p.x / w, (p.y + depth(0.0)) / depth0);
    let centre = dvec2(0.0, cy);
    let centre = transom.vertex(at(centre, 0.0), DVec3::NEG_Z, tuv(centre));
    let rim: Vec<u32> = ring.iter().map(|&p| transom.vertex(at(p, 0.0), DVec3::NEG_Z, tuv(p))).collect();
    for k in 0..COLS {
        let (a, b) = (rim[k], rim[(k + 1) % COLS]);
        // k goes port -> keel -> starboard -> (closing edge) port; seen from
        // behind (-z) that is clockwise, so reverse it.
        transom.tri(centre, b, a);
    }

    let mut hull = shell;
    hull.append(deck);
    hull.append(transom);
    hull
}
