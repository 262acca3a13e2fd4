//! Generators for the simple models: box, post, spheres, rock, seafloor.

use std::collections::HashMap;
use std::f64::consts::PI;

use glam::{dvec2, dvec3, DVec3};

use crate::mesh::{unit, Mesh};
use crate::noise::fbm;

/// Axis-aligned box from `min` to `max`, hard normals, 12 triangles.
pub fn make_box(min: DVec3, max: DVec3) -> Mesh {
    let mut m = Mesh::default();
    let c = (min + max) * 0.5;
    let h = (max - min) * 0.5;
    // (normal, u, v) with u x v = normal, so corners -u-v, +u-v, +u+v, -u+v
    // are counter-clockwise seen from outside.
    let faces = [
        (DVec3::X, DVec3::NEG_Z, DVec3::Y),
        (DVec3::NEG_X, DVec3::Z, DVec3::Y),
        (DVec3::Y, DVec3::X, DVec3::NEG_Z),
        (DVec3::NEG_Y, DVec3::X, DVec3::Z),
        (DVec3::Z, DVec3::X, DVec3::Y),
        (DVec3::NEG_Z, DVec3::NEG_X, DVec3::Y),
    ];
    for (n, u, v) in faces {
        let centre = c + n * h;
        let (u, v) = (u * h, v * h);
        let corner = |su: f64, sv: f64| centre + (u * su + v * sv);
        let a = m.vertex(corner(-1., -1.), n, dvec2(0., 0.));
        let b = m.vertex(corner(1., -1.), n, dvec2(1., 0.));
        let cc = m.vertex(corner(1., 1.), n, dvec2(1., 1.));
        let d = m.vertex(corner(-1., 1.), n, dvec2(0., 1.));
        m.quad(a, b, cc, d);
    }
    m
}

/// Vertical cylinder, radius 0.5, y from 0 to 1, capped, hard edge at caps.
pub fn make_post(segments: u32) -> Mesh {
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
        let n = dvec3(c, 0.0, s);
        let u = k as f64 / segments as f64;
        bottom.push(m.vertex(dvec3(r * c, 0.0, r * s), n, dvec2(u, 0.0)));
        top.push(m.vertex(dvec3(r * c, 1.0, r * s), n, dvec2(u, 1.0)));
    }
    for k in 0..segments as usize {
        m.quad(bottom[k], top[k], top[k + 1], bottom[k + 1]);
    }
    // Caps: fans around a centre vertex, uv = planar xz.
    for (y, n) in [(0.0, DVec3::NEG_Y), (1.0, DVec3::Y)] {
        let centre = m.vertex(dvec3(0.0, y, 0.0), n, dvec2(0.5, 0.5));
        let rim: Vec<u32> = (0..segments)
            .map(|k| {
                let (c, s) = ring(k);
                m.vertex(dvec3(r * c, y, r * s), n, dvec2(0.5 + r * c, 0.5 + r * s))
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
pub fn make_sphere(segments: u32, rings: u32) -> Mesh {
    let mut m = Mesh::default();
    let point = |i: u32, j: u32| {
        let theta = PI * i as f64 / rings as f64; // 0 at +y
        let phi = 2.0 * PI * j as f64 / segments as f64;
        dvec3(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin())
    };
    // Rings 1..rings-1, with the seam column duplicated for u.
    let mut grid = Vec::new();
    for i in 1..rings {
        let row: Vec<u32> = (0..=segments)
            .map(|j| {
                let p = point(i, j);
                let uv = dvec2(j as f64 / segments as f64, 1.0 - i as f64 / rings as f64);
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
        let north = m.vertex(DVec3::Y, DVec3::Y, dvec2(u, 1.0));
        m.tri(north, grid[0][j], grid[0][j + 1]);
        let south = m.vertex(DVec3::NEG_Y, DVec3::NEG_Y, dvec2(u, 0.0));
        m.tri(south, grid[last][j + 1], grid[last][j]);
    }
    m
}

/// Icosphere of radius 1 with `levels` subdivisions (20 * 4^levels triangles),
/// shared vertices.
fn make_icosphere(levels: u32) -> Mesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut pos: Vec<DVec3> = [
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
    .map(|p| unit(DVec3::from_array(p)))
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
        if (b - a).cross(c - a).dot(a + b + c) < 0.0 {
            t.swap(1, 2);
        }
    }
    for _ in 0..levels {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut midpoint = |a: u32, b: u32, pos: &mut Vec<DVec3>| {
            let key = (a.min(b), a.max(b));
            *mid.entry(key).or_insert_with(|| {
                pos.push(unit(pos[a as usize] + pos[b as usize]));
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
        m.vertex(p, p, dvec2(0.5 + 0.5 * p.x, 0.5 + 0.5 * p.z));
    }
    m.tris = tris;
    m
}

/// Icosphere (1280 triangles) with ±25 % radial value noise, flattened in y,
/// smooth normals recomputed from the faces. Texture coordinates: planar xz.
pub fn make_rock() -> Mesh {
    let mut m = make_icosphere(3);
    for p in &mut m.pos {
        let d = *p; // unit direction
        let n = 0.7 * fbm(d * 1.6, 3, 7) + 0.3 * fbm(d * 4.3, 2, 19);
        let r = 1.0 + 0.25 * (1.6 * n).clamp(-1.0, 1.0);
        *p = dvec3(d.x * r, d.y * r * 0.72, d.z * r);
    }
    for (p, uv) in m.pos.iter().zip(&mut m.uv) {
        *uv = dvec2(0.5 + 0.4 * p.x, 0.5 + 0.4 * p.z);
    }
    m.smooth_normals();
    m
}

/// Square heightfield over x, z in [-0.5, 0.5], `n` x `n` quads, y in [-1, 0].
pub fn make_seafloor(n: u32) -> Mesh {
    let mut m = Mesh::default();
    let height = |x: f64, z: f64| {
        let broad = fbm(dvec3(x * 3.0 + 11.3, 0.37, z * 3.0 - 4.1), 2, 101);
        let fine = fbm(dvec3(x * 11.0, 5.71, z * 11.0), 3, 202);
        (-0.5 + 0.38 * broad + 0.1 * fine).clamp(-1.0, 0.0)
    };
    let stride = n + 1;
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            let (x, z) = (u - 0.5, v - 0.5);
            m.vertex(dvec3(x, height(x, z), z), DVec3::Y, dvec2(u, v));
        }
    }
    for j in 0..n {
        for i in 0..n {
            // a->b is +z, b->c is +x: z cross x = +y, counter-clockwise from above.
            let a = j * stride + i; // (x_i, z_j)
            let b = a + stride; // (x_i, z_j+1)
            let c = b + 1; // (x_i+1, z_j+1)
            let d = a + 1; // (x_i+1, z_j)
            m.quad(a, b, c, d);
        }
    }
    m.smooth_normals();
    m
}
