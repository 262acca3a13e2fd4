//! Axis-aligned bounds, and the cover of many boxes by a few that the
//! march's bounds are made of.

use glam::DVec3;

/// Axis-aligned bounds in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: DVec3,
    pub max: DVec3,
}

impl Bounds {
    pub fn empty() -> Bounds {
        Bounds { min: DVec3::splat(f64::INFINITY), max: DVec3::splat(f64::NEG_INFINITY) }
    }
    pub fn include(&mut self, p: DVec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    pub fn union(&mut self, other: &Bounds) {
        self.include(other.min);
        self.include(other.max);
    }
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }
    pub fn centre(&self) -> DVec3 {
        0.5 * (self.min + self.max)
    }
    pub fn volume(&self) -> f64 {
        if self.is_empty() {
            0.0
        } else {
            let size = self.max - self.min;
            size.x * size.y * size.z
        }
    }
    pub fn union_of(a: &Bounds, b: &Bounds) -> Bounds {
        let mut u = *a;
        u.union(b);
        u
    }
    pub fn corners(&self) -> [DVec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            DVec3::new(a.x, a.y, a.z),
            DVec3::new(b.x, a.y, a.z),
            DVec3::new(a.x, b.y, a.z),
            DVec3::new(b.x, b.y, a.z),
            DVec3::new(a.x, a.y, b.z),
            DVec3::new(b.x, a.y, b.z),
            DVec3::new(a.x, b.y, b.z),
            DVec3::new(b.x, b.y, b.z),
        ]
    }
}

/// At most `count` boxes that together cover every box of `boxes` (empty
/// ones left out). Agglomerative: the two boxes whose union adds the least
/// volume to what they cover merge first, so that a few tall, thin objects
/// keep boxes of their own and do not stretch one box over the rest. A ray
/// outside every box meets nothing inside them. More than
/// `COVER_PRESORT` boxes are first gathered in runs along the longest axis
/// of the whole, so that the merging (cubic in the number of boxes) works
/// on at most that many.
pub fn cover(boxes: &[Bounds], count: usize) -> Vec<Bounds> {
    const COVER_PRESORT: usize = 64;
    let mut boxes: Vec<Bounds> = boxes.iter().copied().filter(|b| !b.is_empty()).collect();
    if count == 0 {
        return Vec::new();
    }
    if boxes.len() > COVER_PRESORT {
        let mut whole = Bounds::empty();
        boxes.iter().for_each(|b| whole.union(b));
        let size = whole.max - whole.min;
        let axis = if size.x >= size.y && size.x >= size.z {
            0
        } else if size.y >= size.z {
            1
        } else {
            2
        };
        boxes.sort_by(|a, b| a.centre()[axis].total_cmp(&b.centre()[axis]));
        let run = boxes.len().div_ceil(COVER_PRESORT);
        boxes = boxes.chunks(run).map(|c| c.iter().fold(Bounds::empty(), |acc, b| Bounds::union_of(&acc, b))).collect();
    }
    while boxes.len() > count {
        let mut best = (f64::INFINITY, 0, 1);
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                let growth = Bounds::union_of(&boxes[i], &boxes[j]).volume() - boxes[i].volume() - boxes[j].volume();
                if growth < best.0 {
                    best = (growth, i, j);
                }
            }
        }
        let (_, i, j) = best;
        let merged = Bounds::union_of(&boxes[i], &boxes[j]);
        boxes.swap_remove(j);
        boxes[i] = merged;
    }
    boxes
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(min: [f64; 3], size: [f64; 3]) -> Bounds {
        let min = DVec3::from(min);
        Bounds { min, max: min + DVec3::from(size) }
    }

    fn contains(outer: &Bounds, inner: &Bounds) -> bool {
        outer.min.cmple(inner.min).all() && outer.max.cmpge(inner.max).all()
    }

    /// Deterministic boxes scattered over 200 m, 0.1 m to 20 m in size.
    fn scattered(n: usize) -> Vec<Bounds> {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| {
                let min = [200.0 * next() - 100.0, 0.0, 200.0 * next() - 100.0];
                cube(min, [0.1 + 20.0 * next(), 0.1 + 20.0 * next(), 0.1 + 20.0 * next()])
            })
            .collect()
    }

    #[test]
    fn cover_holds_every_box_in_at_most_count() {
        for n in [0, 1, 5, 30, 64, 65, 300] {
            let boxes = scattered(n);
            for count in [1, 3, 8, 24] {
                let covered = cover(&boxes, count);
                assert_eq!(covered.len(), n.min(count), "{n} boxes into {count}");
                for (i, b) in boxes.iter().enumerate() {
                    assert!(covered.iter().any(|c| contains(c, b)), "{n} into {count}: box {i} {b:?} is not covered");
                }
                if n <= count {
                    assert_eq!(covered, boxes, "{n} boxes fit {count} slots as they are");
                }
            }
        }
    }

    #[test]
    fn cover_keeps_tall_thin_objects_apart() {
        // Harbor's case: many low objects near each other, two towers beside
        // them. Merging a tower into the rest would raise that box to the
        // tower's top over all of them.
        let mut boxes: Vec<Bounds> =
            (0..20).map(|i| cube([i as f64 * 2.0, 0.0, (i % 4) as f64 * 3.0], [0.5, 3.0, 0.5])).collect();
        let towers = [cube([-20.0, 0.0, 5.0], [1.2, 18.0, 1.2]), cube([60.0, 0.0, -10.0], [1.2, 20.0, 1.2])];
        boxes.extend(towers);
        let covered = cover(&boxes, 3);
        for tower in &towers {
            assert!(covered.contains(tower), "the tower {tower:?} has no box of its own: {covered:?}");
        }
    }

    #[test]
    fn cover_leaves_out_empty_boxes_and_handles_none() {
        assert!(cover(&[], 8).is_empty());
        assert!(cover(&[Bounds::empty(), Bounds::empty()], 8).is_empty());
        assert!(cover(&scattered(5), 0).is_empty());
        let one = cube([1.0, 2.0, 3.0], [1.0, 1.0, 1.0]);
        assert_eq!(cover(&[Bounds::empty(), one], 8), vec![one]);
    }
}
