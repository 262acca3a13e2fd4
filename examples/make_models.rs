//! Writes the Wavefront OBJ models used by the scenes into `assets/models/`.
//!
//! Run with `cargo run --example make_models`. Standalone: only `std`, no use
//! of the `waterline` library, so it works whatever state the library is in.
//!
//! Conventions for every model: Y up, metres, unit-ish sizes (scenes scale
//! them), triangles only, counter-clockwise winding seen from outside (front
//! face), positions/normals/texture coordinates written with 4 decimals and
//! each pool (`v`, `vt`, `vn`) deduplicated separately, so faces index them
//! independently (`f v/vt/vn`).
//!
//! Before writing, every mesh is checked: no degenerate triangles after
//! rounding, vertex normals agree with the face winding, and closed models
//! are watertight (every edge shared by exactly two triangles, in opposite
//! directions) with a positive signed volume (outward winding).
//! Afterwards the triangle total of each scene in `assets/scenes/` is printed
//! (from its `model = "..."` lines).

use std::collections::HashMap;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

type V3 = [f64; 3];
type V2 = [f64; 2];

fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn length(a: V3) -> f64 {
    dot(a, a).sqrt()
}
fn normalize(a: V3) -> V3 {
    let l = length(a);
    if l > 0.0 {
        scale(a, 1.0 / l)
    } else {
        [0.0, 1.0, 0.0]
    }
}

// ---------------------------------------------------------------------------
// Mesh with one index for all attributes; the writer splits the pools.

#[derive(Default)]
struct Mesh {
    pos: Vec<V3>,
    nrm: Vec<V3>,
    uv: Vec<V2>,
    tris: Vec<[u32; 3]>,
}

impl Mesh {
    fn vertex(&mut self, p: V3, n: V3, uv: V2) -> u32 {
        self.pos.push(p);
        self.nrm.push(n);
        self.uv.push(uv);
        (self.pos.len() - 1) as u32
    }

    fn tri(&mut self, a: u32, b: u32, c: u32) {
        self.tris.push([a, b, c]);
    }

    /// Triangles (a, b, c) and (a, c, d) of the quad a-b-c-d (CCW from outside).
    fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        self.tri(a, b, c);
        self.tri(a, c, d);
    }

    /// Replaces every normal by the area-weighted sum of the normals of the
    /// faces that use the vertex (smooth across shared vertices, hard where
    /// vertices are duplicated).
    fn smooth_normals(&mut self) {
        let mut acc = vec![[0.0; 3]; self.pos.len()];
        for t in &self.tris {
            let [a, b, c] = t.map(|i| self.pos[i as usize]);
            let n = cross(sub(b, a), sub(c, a)); // length = 2 * area
            for &i in t {
                acc[i as usize] = add(acc[i as usize], n);
            }
        }
        self.nrm = acc.into_iter().map(normalize).collect();
    }

    fn append(&mut self, other: Mesh) {
        let base = self.pos.len() as u32;
        self.pos.extend(other.pos);
        self.nrm.extend(other.nrm);
        self.uv.extend(other.uv);
        self.tris.extend(other.tris.into_iter().map(|t| t.map(|i| i + base)));
    }
}

// ---------------------------------------------------------------------------
// Deterministic value noise.

fn hash3(x: i32, y: i32, z: i32, seed: u32) -> f64 {
    let mut h = seed.wrapping_mul(0x9E37_79B9)
        ^ (x as u32).wrapping_mul(0x85EB_CA6B)
        ^ (y as u32).wrapping_mul(0xC2B2_AE35)
        ^ (z as u32).wrapping_mul(0x27D4_EB2F);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2C1B_3C6D);
    h ^= h >> 12;
    h = h.wrapping_mul(0x297A_2D39);
    h ^= h >> 15;
    (h as f64 / u32::MAX as f64) * 2.0 - 1.0
}

fn smoothstep(t: f64) -> f64 {
    t * t * (3.0 - 2.0 * t)
}

/// Trilinear value noise in [-1, 1] with smoothstep interpolation.
fn value_noise(p: V3, seed: u32) -> f64 {
    let f = p.map(f64::floor);
    let [ix, iy, iz] = f.map(|v| v as i32);
    let [tx, ty, tz] = [smoothstep(p[0] - f[0]), smoothstep(p[1] - f[1]), smoothstep(p[2] - f[2])];
    let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
    let c = |dx, dy, dz| hash3(ix + dx, iy + dy, iz + dz, seed);
    let x00 = lerp(c(0, 0, 0), c(1, 0, 0), tx);
    let x10 = lerp(c(0, 1, 0), c(1, 1, 0), tx);
    let x01 = lerp(c(0, 0, 1), c(1, 0, 1), tx);
    let x11 = lerp(c(0, 1, 1), c(1, 1, 1), tx);
    lerp(lerp(x00, x10, ty), lerp(x01, x11, ty), tz)
}

/// Fractal sum of value noise, normalised so the result stays in [-1, 1].
fn fbm(p: V3, octaves: u32, seed: u32) -> f64 {
    let (mut sum, mut amp, mut norm, mut freq) = (0.0, 1.0, 0.0, 1.0);
    for o in 0..octaves {
        sum += amp * value_noise(scale(p, freq), seed.wrapping_add(o * 1013));
        norm += amp;
        amp *= 0.5;
        freq *= 2.03;
    }
    sum / norm
}

// ---------------------------------------------------------------------------
// Models.

/// Axis-aligned box from `min` to `max`, hard normals, 12 triangles.
fn make_box(min: V3, max: V3) -> Mesh {
    let mut m = Mesh::default();
    let c = scale(add(min, max), 0.5);
    let h = scale(sub(max, min), 0.5);
    // (normal, u, v) with u x v = normal, so corners -u-v, +u-v, +u+v, -u+v
    // are counter-clockwise seen from outside.
    let faces: [(V3, V3, V3); 6] = [
        ([1., 0., 0.], [0., 0., -1.], [0., 1., 0.]),
        ([-1., 0., 0.], [0., 0., 1.], [0., 1., 0.]),
        ([0., 1., 0.], [1., 0., 0.], [0., 0., -1.]),
        ([0., -1., 0.], [1., 0., 0.], [0., 0., 1.]),
        ([0., 0., 1.], [1., 0., 0.], [0., 1., 0.]),
        ([0., 0., -1.], [-1., 0., 0.], [0., 1., 0.]),
    ];
    let mul = |a: V3, b: V3| [a[0] * b[0], a[1] * b[1], a[2] * b[2]];
    for (n, u, v) in faces {
        let centre = add(c, mul(n, h));
        let (u, v) = (mul(u, h), mul(v, h));
        let corner = |su: f64, sv: f64| add(centre, add(scale(u, su), scale(v, sv)));
        let a = m.vertex(corner(-1., -1.), n, [0., 0.]);
        let b = m.vertex(corner(1., -1.), n, [1., 0.]);
        let cc = m.vertex(corner(1., 1.), n, [1., 1.]);
        let d = m.vertex(corner(-1., 1.), n, [0., 1.]);
        m.quad(a, b, cc, d);
    }
    m
}

/// Vertical cylinder, radius 0.5, y from 0 to 1, capped, hard edge at caps.
fn make_post(segments: u32) -> Mesh {
    let mut m = Mesh::default();
    let r = 0.5;
    let ring = |k: u32| {
        let t = 2.0 * PI * k as f64 / segments as f64;
        (t.cos(), t.sin())
    };
    // Side: seam column duplicated for the texture coordinate u = 1.
    let mut bottom = Vec::new();
    let mut top = Vec::new();
    for k in 0..=segments {
        let (c, s) = ring(k);
        let n = [c, 0.0, s];
        let u = k as f64 / segments as f64;
        bottom.push(m.vertex([r * c, 0.0, r * s], n, [u, 0.0]));
        top.push(m.vertex([r * c, 1.0, r * s], n, [u, 1.0]));
    }
    for k in 0..segments as usize {
        m.quad(bottom[k], top[k], top[k + 1], bottom[k + 1]);
    }
    // Caps: fans around a centre vertex, uv = planar xz.
    for (y, n) in [(0.0, [0.0, -1.0, 0.0]), (1.0, [0.0, 1.0, 0.0])] {
        let centre = m.vertex([0.0, y, 0.0], n, [0.5, 0.5]);
        let rim: Vec<u32> = (0..segments)
            .map(|k| {
                let (c, s) = ring(k);
                m.vertex([r * c, y, r * s], n, [0.5 + r * c, 0.5 + r * s])
            })
            .collect();
        for k in 0..segments as usize {
            let (a, b) = (rim[k], rim[(k + 1) % segments as usize]);
            if y > 0.5 {
                m.tri(centre, b, a);
            } else {
                m.tri(centre, a, b);
            }
        }
    }
    m
}

/// UV sphere, radius 1, centred at the origin, smooth (analytic) normals.
/// `segments` around y, `rings` from pole to pole.
fn make_sphere(segments: u32, rings: u32) -> Mesh {
    let mut m = Mesh::default();
    let point = |i: u32, j: u32| {
        let theta = PI * i as f64 / rings as f64; // 0 at +y
        let phi = 2.0 * PI * j as f64 / segments as f64;
        [theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin()]
    };
    // Rings 1..rings-1, with the seam column duplicated for u.
    let mut grid = Vec::new();
    for i in 1..rings {
        let row: Vec<u32> = (0..=segments)
            .map(|j| {
                let p = point(i, j);
                let uv = [j as f64 / segments as f64, 1.0 - i as f64 / rings as f64];
                m.vertex(p, p, uv)
            })
            .collect();
        grid.push(row);
    }
    // phi grows towards -z, so (ring i, j) -> (ring i+1, j) -> (ring i+1, j+1)
    // is counter-clockwise seen from outside.
    for i in 0..grid.len() - 1 {
        for j in 0..segments as usize {
            let (a, b) = (grid[i][j], grid[i + 1][j]);
            let (c, d) = (grid[i + 1][j + 1], grid[i][j + 1]);
            m.quad(a, b, c, d);
        }
    }
    // Poles: one position, one texture coordinate per segment (u centred).
    let last = grid.len() - 1;
    for j in 0..segments as usize {
        let u = (j as f64 + 0.5) / segments as f64;
        let north = m.vertex([0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [u, 1.0]);
        m.tri(north, grid[0][j], grid[0][j + 1]);
        let south = m.vertex([0.0, -1.0, 0.0], [0.0, -1.0, 0.0], [u, 0.0]);
        m.tri(south, grid[last][j + 1], grid[last][j]);
    }
    m
}

/// Icosphere of radius 1 with `levels` subdivisions (20 * 4^levels triangles),
/// shared vertices.
fn make_icosphere(levels: u32) -> Mesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut pos: Vec<V3> = [
        [-1., t, 0.],
        [1., t, 0.],
        [-1., -t, 0.],
        [1., -t, 0.],
        [0., -1., t],
        [0., 1., t],
        [0., -1., -t],
        [0., 1., -t],
        [t, 0., -1.],
        [t, 0., 1.],
        [-t, 0., -1.],
        [-t, 0., 1.],
    ]
    .into_iter()
    .map(normalize)
    .collect();
    let mut tris: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    // Make every face outward (robust against a mistyped table).
    for t in &mut tris {
        let [a, b, c] = t.map(|i| pos[i as usize]);
        if dot(cross(sub(b, a), sub(c, a)), add(add(a, b), c)) < 0.0 {
            t.swap(1, 2);
        }
    }
    for _ in 0..levels {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut midpoint = |a: u32, b: u32, pos: &mut Vec<V3>| {
            let key = (a.min(b), a.max(b));
            *mid.entry(key).or_insert_with(|| {
                pos.push(normalize(add(pos[a as usize], pos[b as usize])));
                (pos.len() - 1) as u32
            })
        };
        let mut next = Vec::with_capacity(tris.len() * 4);
        for [a, b, c] in tris {
            let ab = midpoint(a, b, &mut pos);
            let bc = midpoint(b, c, &mut pos);
            let ca = midpoint(c, a, &mut pos);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        tris = next;
    }
    let mut m = Mesh::default();
    for p in pos {
        m.vertex(p, p, [0.5 + 0.5 * p[0], 0.5 + 0.5 * p[2]]);
    }
    m.tris = tris;
    m
}

/// Icosphere (1280 triangles) with ±25 % radial value noise, flattened in y,
/// smooth normals recomputed from the faces. Texture coordinates: planar xz.
fn make_rock() -> Mesh {
    let mut m = make_icosphere(3);
    for p in &mut m.pos {
        let d = *p; // unit direction
        let n = 0.7 * fbm(scale(d, 1.6), 3, 7) + 0.3 * fbm(scale(d, 4.3), 2, 19);
        let r = 1.0 + 0.25 * (1.6 * n).clamp(-1.0, 1.0);
        *p = [d[0] * r, d[1] * r * 0.72, d[2] * r];
    }
    for (p, uv) in m.pos.iter().zip(&mut m.uv) {
        *uv = [0.5 + 0.4 * p[0], 0.5 + 0.4 * p[2]];
    }
    m.smooth_normals();
    m
}

/// Square heightfield over x, z in [-0.5, 0.5], `n` x `n` quads, y in [-1, 0].
fn make_seafloor(n: u32) -> Mesh {
    let mut m = Mesh::default();
    let height = |x: f64, z: f64| {
        let broad = fbm([x * 3.0 + 11.3, 0.37, z * 3.0 - 4.1], 2, 101);
        let fine = fbm([x * 11.0, 5.71, z * 11.0], 3, 202);
        (-0.5 + 0.38 * broad + 0.1 * fine).clamp(-1.0, 0.0)
    };
    let stride = n + 1;
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            let (x, z) = (u - 0.5, v - 0.5);
            m.vertex([x, height(x, z), z], [0.0, 1.0, 0.0], [u, v]);
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = j * stride + i; // (x_i, z_j)
            let b = a + stride; // (x_i, z_j+1)
            let c = b + 1; // (x_i+1, z_j+1)
            let d = a + 1; // (x_i+1, z_j)
                           // a->b is +z, b->c is +x: z cross x = +y, counter-clockwise from above.
            m.quad(a, b, c, d);
        }
    }
    m.smooth_normals();
    m
}

/// Boat hull: length 1 along z (stern transom at -0.5, pointed bow at +0.5),
/// beam about 0.35, keel about 0.2 below the waterline y = 0, sheer line
/// from y = 0.12 (stern) to y = 0.16 (bow), closed by a flat deck and a
/// transom. Smooth normals within the shell, hard edges at the sheer line,
/// the transom and the stem.
fn make_hull() -> Mesh {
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

    // Profile point `k` in 0..COLS of station s: (x, y).
    let profile = |s: f64, k: usize| -> (f64, f64) {
        let (side, m) = if k < PER_SIDE { (-1.0, PER_SIDE - k) } else { (1.0, k - PER_SIDE) };
        let (b, d, h, e) = (half_beam(s), depth(s), sheer(s), fullness(s));
        if m <= LOWER {
            let phi = 0.5 * PI * m as f64 / LOWER as f64;
            let x = b * phi.sin().powf(2.0 / e);
            let y = -d * phi.cos().powf(2.0 / e);
            (side * x, y)
        } else {
            let t = (m - LOWER) as f64 / UPPER as f64;
            let y = h * t;
            (side * b * (1.0 + 0.1 * t), y) // slight flare
        }
    };

    // Shell: one shared grid, smooth normals within it.
    let mut shell = Mesh::default();
    let mut grid = vec![[0u32; COLS]; STATIONS + 1];
    for (i, row) in grid.iter_mut().enumerate() {
        let s = i as f64 / STATIONS as f64;
        for (k, idx) in row.iter_mut().enumerate() {
            let (x, y) = profile(s, k);
            *idx = shell.vertex([x, y, s - 0.5], [0.0, 0.0, 0.0], [k as f64 / (COLS - 1) as f64, s]);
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
    let up = [0.0, 1.0, 0.0];
    let mut port = Vec::new();
    let mut star = Vec::new();
    for i in 0..=STATIONS {
        let s = i as f64 / STATIONS as f64;
        let (xp, y) = profile(s, 0);
        let (xs, _) = profile(s, COLS - 1);
        let w = 2.0 * 0.175 * 1.1;
        port.push(deck.vertex([xp, y, s - 0.5], up, [0.5 + xp / w, s]));
        star.push(deck.vertex([xs, y, s - 0.5], up, [0.5 + xs / w, s]));
    }
    for i in 0..STATIONS {
        // star->port is -x, i grows +z: -x cross ... ; (port_i, port_i+1, star_i+1):
        // +z then +x: z cross x = +y.
        if i + 1 == STATIONS {
            deck.tri(port[i], port[i + 1], star[i]); // bow: port and starboard meet
        } else {
            deck.quad(port[i], port[i + 1], star[i + 1], star[i]);
        }
    }
    deck.smooth_normals();

    // Transom: flat fan at z = -0.5 over the stern profile, closed by the deck edge.
    let mut transom = Mesh::default();
    let back = [0.0, 0.0, -1.0];
    let w = 2.0 * 0.175 * 1.1;
    let ring: Vec<(f64, f64)> = (0..COLS).map(|k| profile(0.0, k)).collect();
    let cy = 0.5 * (ring[PER_SIDE].1 + ring[0].1) * 0.8;
    let depth0 = depth(0.0) + sheer(0.0);
    let tuv = |x: f64, y: f64| [0.5 + x / w, (y + depth(0.0)) / depth0];
    let centre = transom.vertex([0.0, cy, -0.5], back, tuv(0.0, cy));
    let rim: Vec<u32> = ring.iter().map(|&(x, y)| transom.vertex([x, y, -0.5], back, tuv(x, y))).collect();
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

// ---------------------------------------------------------------------------
// Writing and checking.

fn fmt_num(x: f64) -> String {
    let mut s = format!("{:.4}", x);
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" {
        s = "0".into();
    }
    s
}

/// A deduplicated pool of formatted attribute lines; returns 1-based indices.
#[derive(Default)]
struct Pool {
    lines: Vec<String>,
    index: HashMap<String, u32>,
}

impl Pool {
    fn add(&mut self, line: String) -> u32 {
        if let Some(&i) = self.index.get(&line) {
            return i;
        }
        self.lines.push(line.clone());
        let i = self.lines.len() as u32;
        self.index.insert(line, i);
        i
    }
}

struct Written {
    text: String,
    triangles: usize,
    positions: usize,
    /// Rounded positions and position indices per triangle, for the checks.
    rounded: Vec<V3>,
    tris: Vec<[u32; 3]>,
}

fn write_obj(name: &str, description: &str, mesh: &Mesh) -> Written {
    let mut v = Pool::default();
    let mut vt = Pool::default();
    let mut vn = Pool::default();
    let mut idx = Vec::with_capacity(mesh.pos.len());
    for i in 0..mesh.pos.len() {
        let p = mesh.pos[i];
        let n = normalize(mesh.nrm[i]);
        let t = mesh.uv[i];
        idx.push((
            v.add(format!("v {} {} {}", fmt_num(p[0]), fmt_num(p[1]), fmt_num(p[2]))),
            vt.add(format!("vt {} {}", fmt_num(t[0]), fmt_num(t[1]))),
            vn.add(format!("vn {} {} {}", fmt_num(n[0]), fmt_num(n[1]), fmt_num(n[2]))),
        ));
    }
    let mut text = String::new();
    writeln!(text, "# {name}.obj: {description}").unwrap();
    writeln!(text, "# Generated by `cargo run --example make_models` (waterline); do not edit by hand.").unwrap();
    writeln!(
        text,
        "# Y up, metres, counter-clockwise front faces. {} positions, {} texture coordinates, {} normals, {} triangles.",
        v.lines.len(),
        vt.lines.len(),
        vn.lines.len(),
        mesh.tris.len()
    )
    .unwrap();
    writeln!(text, "o {name}").unwrap();
    for pool in [&v, &vt, &vn] {
        for l in &pool.lines {
            text.push_str(l);
            text.push('\n');
        }
    }
    writeln!(text, "s off").unwrap();
    for t in &mesh.tris {
        let c = t.map(|i| idx[i as usize]);
        writeln!(
            text,
            "f {}/{}/{} {}/{}/{} {}/{}/{}",
            c[0].0, c[0].1, c[0].2, c[1].0, c[1].1, c[1].2, c[2].0, c[2].1, c[2].2
        )
        .unwrap();
    }
    let rounded = v
        .lines
        .iter()
        .map(|l| {
            let mut it = l[2..].split(' ').map(|s| s.parse::<f64>().unwrap());
            [it.next().unwrap(), it.next().unwrap(), it.next().unwrap()]
        })
        .collect();
    let tris = mesh.tris.iter().map(|t| t.map(|i| idx[i as usize].0 - 1)).collect();
    Written { text, triangles: mesh.tris.len(), positions: v.lines.len(), rounded, tris }
}

fn check(name: &str, mesh: &Mesh, w: &Written, closed: bool) {
    // Degenerate triangles after rounding.
    let mut degenerate = 0;
    for t in &w.tris {
        let [a, b, c] = t.map(|i| w.rounded[i as usize]);
        if length(cross(sub(b, a), sub(c, a))) < 1e-9 {
            degenerate += 1;
        }
    }
    assert_eq!(degenerate, 0, "{name}: {degenerate} degenerate triangles");
    // Vertex normals agree with the winding.
    for t in &mesh.tris {
        let [a, b, c] = t.map(|i| mesh.pos[i as usize]);
        let f = normalize(cross(sub(b, a), sub(c, a)));
        for &i in t {
            let d = dot(f, normalize(mesh.nrm[i as usize]));
            assert!(
                d > 0.0,
                "{name}: vertex normal opposes face winding (dot {d}) at {:?} face {:?} n {:?}",
                mesh.pos[i as usize],
                f,
                mesh.nrm[i as usize]
            );
        }
    }
    if closed {
        // Every directed edge must be matched by its reverse exactly once.
        let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
        for t in &w.tris {
            for e in 0..3 {
                let (a, b) = (t[e], t[(e + 1) % 3]);
                *edges.entry((a, b)).or_default() += 1;
            }
        }
        for (&(a, b), &n) in &edges {
            assert_eq!(n, 1, "{name}: directed edge {a}->{b} used {n} times");
            assert_eq!(edges.get(&(b, a)).copied().unwrap_or(0), 1, "{name}: edge {a}->{b} has no opposite (hole)");
        }
        let vol: f64 = w
            .tris
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| w.rounded[i as usize]);
                dot(a, cross(b, c)) / 6.0
            })
            .sum();
        assert!(vol > 0.0, "{name}: negative volume {vol}: inside out");
    }
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("assets/models");
    std::fs::create_dir_all(&dir).expect("create assets/models");

    let models: Vec<(&str, &str, Mesh, bool)> = vec![
        ("post", "vertical cylinder, radius 0.5, y 0..1, 24 segments, capped", make_post(24), true),
        ("box", "unit cube, -0.5..0.5 on each axis, hard normals", make_box([-0.5; 3], [0.5; 3]), true),
        (
            "sphere",
            "UV sphere, radius 1, centred at the origin, 48 segments x 24 rings, smooth normals",
            make_sphere(48, 24),
            true,
        ),
        (
            "rock",
            "icosphere (3 subdivisions) radius ~1 with +-25% radial value noise, flattened in y",
            make_rock(),
            true,
        ),
        (
            "hull",
            "boat hull, length 1 along z (bow at +z), beam ~0.35, keel ~0.2 below the waterline y = 0, decked",
            make_hull(),
            true,
        ),
        ("seafloor", "heightfield, x and z -0.5..0.5, 64 x 64 quads, y in [-1, 0]", make_seafloor(64), false),
        (
            "wall",
            "thin vertical slab, x -0.5..0.5, y 0..1, z -0.05..0.05",
            make_box([-0.5, 0.0, -0.05], [0.5, 1.0, 0.05]),
            true,
        ),
    ];

    let mut counts: HashMap<String, usize> = HashMap::new();
    let mut total_bytes = 0;
    println!("{:<10} {:>9} {:>9} {:>9}", "model", "triangles", "positions", "bytes");
    for (name, description, mesh, closed) in &models {
        let w = write_obj(name, description, mesh);
        check(name, mesh, &w, *closed);
        let path = dir.join(format!("{name}.obj"));
        std::fs::write(&path, &w.text).unwrap_or_else(|e| panic!("write {}: {e}", path.display()));
        total_bytes += w.text.len();
        println!("{:<10} {:>9} {:>9} {:>9}", name, w.triangles, w.positions, w.text.len());
        counts.insert(format!("{name}.obj"), w.triangles);
    }
    println!("{:<10} {:>29}", "total", total_bytes);

    scene_totals(&root.join("assets/scenes"), &counts);
}

/// Prints each scene's triangle total, summing the models named on its
/// `model = "..."` lines (a line scan, not a TOML parse).
fn scene_totals(dir: &Path, counts: &HashMap<String, usize>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let (mut objects, mut triangles) = (0, 0);
        for line in text.lines() {
            let line = line.trim();
            if let Some(rest) = line.strip_prefix("model") {
                let Some(value) = rest.trim_start().strip_prefix('=') else {
                    continue;
                };
                let value = value.trim().trim_matches('"');
                let name = Path::new(value).file_name().unwrap().to_string_lossy().into_owned();
                match counts.get(&name) {
                    Some(n) => {
                        objects += 1;
                        triangles += n;
                    }
                    None => println!("  {}: unknown model {value}", file.display()),
                }
            }
        }
        println!(
            "scene {}: {objects} objects, {triangles} geometry triangles",
            file.file_name().unwrap().to_string_lossy()
        );
    }
}
