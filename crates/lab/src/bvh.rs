//! The tracer's acceleration structure: a bounding volume hierarchy over
//! the scene's triangles, built by binned surface-area splits, and the
//! first front face along a ray (Möller and Trumbore's test, in f64).
//!
//! A triangle's front is the side its counter-clockwise winding faces, as
//! the rasterizer culls: a ray that meets a back face passes through it.

use glam::DVec3;

/// Triangles per leaf at most, and the bins a split is chosen among.
const LEAF_SIZE: usize = 4;
const BINS: usize = 12;

/// An axis-aligned box.
#[derive(Clone, Copy, Debug)]
struct Bounds {
    min: DVec3,
    max: DVec3,
}

impl Bounds {
    const EMPTY: Bounds = Bounds { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) };

    fn grow(self, p: DVec3) -> Bounds {
        Bounds { min: self.min.min(p), max: self.max.max(p) }
    }

    fn join(self, other: Bounds) -> Bounds {
        Bounds { min: self.min.min(other.min), max: self.max.max(other.max) }
    }

    /// Half the surface area (the split cost compares areas only).
    fn half_area(self) -> f64 {
        let d = (self.max - self.min).max(DVec3::ZERO);
        d.x * d.y + d.y * d.z + d.z * d.x
    }

    /// Where `origin + t dir` enters the box, if it does before `t_max`
    /// (`inverse` is 1 / dir per axis).
    fn entry(&self, origin: DVec3, inverse: DVec3, t_max: f64) -> Option<f64> {
        let a = (self.min - origin) * inverse;
        let b = (self.max - origin) * inverse;
        // A NaN (0 times infinity: a ray in the box's face plane) must not
        // make a box disappear: min/max of glam take the non-NaN operand.
        let near = a.min(b).max_element().max(0.0);
        let far = a.max(b).min_element().min(t_max);
        (near <= far).then_some(near)
    }
}

/// A node: a leaf holds `count` triangles from `first` in `order`; an
/// inner node (count 0) has its children at `first` and `first + 1`.
#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Bounds,
    first: u32,
    count: u32,
}

/// The hierarchy and the triangles it holds, by their index in the list it
/// was built from.
#[derive(Clone, Debug)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Triangle indices, leaf by leaf.
    order: Vec<u32>,
    triangles: Vec<[DVec3; 3]>,
}

impl Bvh {
    /// The hierarchy over `triangles` (each counter-clockwise seen from its
    /// front); none may be empty of area (the tracer leaves those out).
    pub fn new(triangles: Vec<[DVec3; 3]>) -> Bvh {
        let centroids: Vec<DVec3> = triangles.iter().map(|t| (t[0] + t[1] + t[2]) / 3.0).collect();
        let bounds: Vec<Bounds> = triangles.iter().map(|t| t.iter().fold(Bounds::EMPTY, |b, &p| b.grow(p))).collect();
        let mut bvh = Bvh { nodes: Vec::new(), order: (0..triangles.len() as u32).collect(), triangles };
        if !bvh.order.is_empty() {
            bvh.nodes.push(Node { bounds: Bounds::EMPTY, first: 0, count: bvh.order.len() as u32 });
            bvh.split(0, &centroids, &bounds);
        }
        bvh
    }

    /// Fits node `index` to its triangles and splits it where the binned
    /// surface-area heuristic finds a split cheaper than the leaf.
    fn split(&mut self, index: usize, centroids: &[DVec3], bounds: &[Bounds]) {
        let Node { first, count, .. } = self.nodes[index];
        let range = first as usize..(first + count) as usize;
        let fit = self.order[range.clone()].iter().fold(Bounds::EMPTY, |b, &t| b.join(bounds[t as usize]));
        self.nodes[index].bounds = fit;
        if range.len() <= LEAF_SIZE {
            return;
        }
        let spread = self.order[range.clone()].iter().fold(Bounds::EMPTY, |b, &t| b.grow(centroids[t as usize]));
        let extent = spread.max - spread.min;
        let axis = if extent.x >= extent.y && extent.x >= extent.z {
            0
        } else if extent.y >= extent.z {
            1
        } else {
            2
        };
        if extent[axis] <= 0.0 {
            return; // every centroid at one point: nothing to split by
        }
        let bin_of = |t: u32| {
            let f = (centroids[t as usize][axis] - spread.min[axis]) / extent[axis];
            ((f * BINS as f64) as usize).min(BINS - 1)
        };
        let mut bins = [(Bounds::EMPTY, 0usize); BINS];
        for &t in &self.order[range.clone()] {
            let b = &mut bins[bin_of(t)];
            *b = (b.0.join(bounds[t as usize]), b.1 + 1);
        }
        // The cost of each split between bin i and i + 1: the two sides'
        // areas times their triangle counts.
        let mut best = (f64::INFINITY, 0);
        for i in 0..BINS - 1 {
            let side =
                |bins: &[(Bounds, usize)]| bins.iter().fold((Bounds::EMPTY, 0), |(b, n), (c, m)| (b.join(*c), n + m));
            let (left, nl) = side(&bins[..=i]);
            let (right, nr) = side(&bins[i + 1..]);
            if nl == 0 || nr == 0 {
                continue;
            }
            let cost = left.half_area() * nl as f64 + right.half_area() * nr as f64;
            if cost < best.0 {
                best = (cost, i);
            }
        }
        if best.0 >= fit.half_area() * range.len() as f64 {
            return; // no split pays for itself
        }
        let slice = &mut self.order[range.clone()];
        let mut left = 0;
        for i in 0..slice.len() {
            if bin_of(slice[i]) <= best.1 {
                slice.swap(i, left);
                left += 1;
            }
        }
        let children = self.nodes.len() as u32;
        self.nodes.push(Node { bounds: Bounds::EMPTY, first, count: left as u32 });
        self.nodes.push(Node { bounds: Bounds::EMPTY, first: first + left as u32, count: count - left as u32 });
        self.nodes[index] = Node { bounds: fit, first: children, count: 0 };
        self.split(children as usize, centroids, bounds);
        self.split(children as usize + 1, centroids, bounds);
    }

    /// The first front face along `origin + t dir` for t in [0, t_max]:
    /// its t and its index among the triangles the hierarchy was built
    /// from. Of two at the same t, the one of lower index.
    pub fn cast(&self, origin: DVec3, dir: DVec3, t_max: f64) -> Option<(f64, usize)> {
        let root = self.nodes.first()?;
        let inverse = DVec3::ONE / dir;
        let mut best: Option<(f64, usize)> = None;
        let mut limit = t_max;
        let mut stack: Vec<(u32, f64)> = Vec::with_capacity(64);
        if let Some(t) = root.bounds.entry(origin, inverse, limit) {
            stack.push((0, t));
        }
        while let Some((index, entry)) = stack.pop() {
            if entry > limit {
                continue;
            }
            let node = self.nodes[index as usize];
            if node.count > 0 {
                for &t in &self.order[node.first as usize..(node.first + node.count) as usize] {
                    if let Some(hit) = front_face_hit(&self.triangles[t as usize], origin, dir) {
                        let closer = match best {
                            None => hit <= limit,
                            Some((b, i)) => hit < b || (hit == b && (t as usize) < i),
                        };
                        if closer {
                            best = Some((hit, t as usize));
                            limit = hit;
                        }
                    }
                }
                continue;
            }
            // The nearer child is searched first: pushed last.
            let children = [node.first, node.first + 1];
            let entries = children.map(|c| self.nodes[c as usize].bounds.entry(origin, inverse, limit));
            let near_first = match entries {
                [Some(a), Some(b)] => a <= b,
                _ => true,
            };
            let order = if near_first { [1, 0] } else { [0, 1] };
            for k in order {
                if let Some(t) = entries[k] {
                    stack.push((children[k], t));
                }
            }
        }
        best
    }
}

/// Where `origin + t dir` (t >= 0) meets the triangle's front face, by
/// Möller and Trumbore's test: None for a back face, a ray in its plane,
/// or a miss. The edges count as the triangle's.
fn front_face_hit(triangle: &[DVec3; 3], origin: DVec3, dir: DVec3) -> Option<f64> {
    let [a, b, c] = *triangle;
    let (e1, e2) = (b - a, c - a);
    let p = dir.cross(e2);
    // det = -dir . (e1 x e2): positive where the ray meets the front.
    let det = e1.dot(p);
    if det <= 0.0 {
        return None;
    }
    let s = origin - a;
    let u = s.dot(p);
    if u < 0.0 || u > det {
        return None;
    }
    let q = s.cross(e1);
    let v = dir.dot(q);
    if v < 0.0 || u + v > det {
        return None;
    }
    let t = e2.dot(q) / det;
    (t >= 0.0).then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator, so that the test needs no crate.
    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }

        fn point(&mut self, scale: f64) -> DVec3 {
            DVec3::new(self.next() - 0.5, self.next() - 0.5, self.next() - 0.5) * scale
        }
    }

    /// Every triangle tried, for the hierarchy to be held to.
    fn brute_force(triangles: &[[DVec3; 3]], origin: DVec3, dir: DVec3, t_max: f64) -> Option<(f64, usize)> {
        let mut best: Option<(f64, usize)> = None;
        for (i, t) in triangles.iter().enumerate() {
            if let Some(hit) = front_face_hit(t, origin, dir) {
                if hit <= t_max && best.is_none_or(|(b, _)| hit < b) {
                    best = Some((hit, i));
                }
            }
        }
        best
    }

    /// Small random triangles in a box and random rays through it: the
    /// hierarchy finds what trying every triangle finds, hit for hit.
    #[test]
    fn the_hierarchy_finds_what_every_triangle_tried_finds() {
        let mut rng = Lcg(7);
        let triangles: Vec<[DVec3; 3]> = (0..2000)
            .map(|_| {
                let centre = rng.point(20.0);
                [centre + rng.point(3.0), centre + rng.point(3.0), centre + rng.point(3.0)]
            })
            .collect();
        let bvh = Bvh::new(triangles.clone());
        let mut hits = 0;
        for _ in 0..3000 {
            let origin = rng.point(30.0);
            let dir = (rng.point(2.0) - origin * 0.02).normalize();
            let t_max = 5.0 + 40.0 * rng.next();
            let expected = brute_force(&triangles, origin, dir, t_max);
            assert_eq!(bvh.cast(origin, dir, t_max), expected, "from {origin} along {dir}");
            hits += expected.is_some() as usize;
        }
        assert!(hits > 300, "only {hits} rays hit: the test says little");
    }

    /// Back faces are passed through; a ray along an axis (1 / 0 in the
    /// box test) still finds its triangle; nothing beyond t_max is hit.
    #[test]
    fn back_faces_pass_and_axis_rays_hit() {
        // Facing +z (counter-clockwise seen from +z).
        let front = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, -1.0, 0.0), DVec3::new(0.0, 1.0, 0.0)];
        let bvh = Bvh::new(vec![front]);
        assert_eq!(bvh.cast(DVec3::new(0.0, 0.0, 5.0), DVec3::NEG_Z, 10.0), Some((5.0, 0)));
        assert_eq!(bvh.cast(DVec3::new(0.0, 0.0, -5.0), DVec3::Z, 10.0), None, "a back face");
        assert_eq!(bvh.cast(DVec3::new(0.0, 0.0, 5.0), DVec3::NEG_Z, 4.0), None, "beyond t_max");
        assert_eq!(Bvh::new(Vec::new()).cast(DVec3::ZERO, DVec3::X, 1.0), None);
    }
}
