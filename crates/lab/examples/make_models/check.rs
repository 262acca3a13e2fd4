//! Checks run on every mesh before it is written; any failure panics.

use std::collections::HashSet;

use crate::mesh::{unit, Mesh, Written};

pub fn check(name: &str, mesh: &Mesh, w: &Written, closed: bool) {
    // Degenerate triangles after rounding: zero-area triangles, whether or
    // not their corners are distinct.
    let degenerate = w
        .tris
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|i| w.rounded[i as usize]);
            (b - a).cross(c - a).length() < 1e-9
        })
        .count();
    assert_eq!(degenerate, 0, "{name}: {degenerate} degenerate triangles");

    // Vertex normals agree with the winding, so lighting and culling agree.
    for t in &mesh.tris {
        let [a, b, c] = t.map(|i| mesh.pos[i as usize]);
        let f = unit((b - a).cross(c - a));
        for &i in t {
            let (p, n) = (mesh.pos[i as usize], mesh.nrm[i as usize]);
            let d = f.dot(unit(n));
            assert!(d > 0.0, "{name}: vertex normal opposes face winding (dot {d}) at {p} face {f} n {n}");
        }
    }

    // Topology of the file as written (rounded, deduplicated positions): no
    // edge is used twice in the same direction (non-manifold, or neighbours
    // wound opposite ways).
    let mut edges = HashSet::new();
    for t in &w.tris {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            assert!(edges.insert((a, b)), "{name}: the edge {a}-{b} is used twice in one direction");
        }
    }

    if closed {
        // Watertight: every edge has a twin running the other way.
        let holes = edges.iter().filter(|(a, b)| !edges.contains(&(*b, *a))).count();
        assert_eq!(holes, 0, "{name}: {holes} edges without an opposite (hole)");
        // Positive signed volume: the closed surface is wound outwards.
        let vol: f64 = w
            .tris
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| w.rounded[i as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum();
        assert!(vol > 0.0, "{name}: negative volume {vol}: inside out");
    }
}
