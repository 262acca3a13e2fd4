//! Checks run on every mesh before it is written; any failure panics.

use parry3d_f64::math::Vector;
use parry3d_f64::shape::{TriMesh, TriMeshFlags};

use crate::mesh::{unit, Mesh, Written};

pub fn check(name: &str, mesh: &Mesh, w: &Written, closed: bool) {
    // Degenerate triangles after rounding: parry only refuses repeated indices,
    // not zero-area triangles whose corners are distinct.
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

    // Topology of the file as written (rounded, deduplicated positions): parry
    // refuses an edge used twice in the same direction (non-manifold, or
    // neighbours wound opposite ways). `with_flags` drops that error, so the
    // topology is requested through `set_flags`, which returns it.
    let vertices = w.rounded.iter().map(|p| Vector::new(p.x, p.y, p.z)).collect();
    let mut trimesh = TriMesh::new(vertices, w.tris.clone()).unwrap_or_else(|e| panic!("{name}: {e}"));
    if let Err(e) = trimesh.set_flags(TriMeshFlags::HALF_EDGE_TOPOLOGY) {
        panic!("{name}: {e}");
    }

    if closed {
        // Watertight: every half-edge has a twin running the other way.
        let topology = trimesh.topology().expect("topology was computed");
        let holes = topology.half_edges.iter().filter(|e| e.twin == u32::MAX).count();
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
