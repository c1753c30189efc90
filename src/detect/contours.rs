//! Stage 3: border following with hierarchy (Suzuki–Abe, via `imageproc::contours`).
//!
//! The hierarchy says which white regions lie directly inside a dark region, so a marker's
//! "children" (its white cells) are counted exactly, not guessed from centroids inside a bounding
//! box as the original system did (which let a television with many shapes win).
//!
//! This module is a thin adapter: imageproc traces, and the set adds the child counts and the
//! traced image's size that the quad and small-blob searches need. The imageproc built here is
//! the published 0.27.0 with one patch to `find_contours` (`vendor/imageproc.patch`): the same
//! borders, order and parents, checked point for point against the published function by
//! `tests/imageproc_contours.rs`, in well under half the time (docs/detection.md, "What is
//! patched in imageproc, and why").

use image::GrayImage;
pub use imageproc::contours::BorderType;
use imageproc::contours::Contour;
use imageproc::point::Point;

/// Every border of a binary image and, for each, how many borders have it as parent.
#[derive(Debug, Default, Clone)]
pub struct ContourSet {
    /// As imageproc returns them (points are pixel indices in tracing order, `parent` indexes
    /// this vector).
    pub contours: Vec<Contour<i32>>,
    /// `children[i]` = number of borders whose parent is `i`.
    pub children: Vec<usize>,
    /// Size of the binary image traced.
    pub width: usize,
    /// Height of the binary image traced.
    pub height: usize,
}

impl ContourSet {
    /// Number of borders.
    pub fn len(&self) -> usize {
        self.contours.len()
    }

    /// Whether the image had no foreground.
    pub fn is_empty(&self) -> bool {
        self.contours.is_empty()
    }

    /// The points of border `i`.
    pub fn points_of(&self, i: usize) -> &[Point<i32>] {
        &self.contours[i].points
    }

    /// Number of borders nested exactly `depth` levels inside border `i` (1 = direct children).
    /// The Canny path needs depth 2: an edge ring's only direct child is its own inside.
    pub fn descendants_at(&self, i: usize, depth: usize) -> usize {
        match depth {
            0 => 1,
            1 => self.children.get(i).copied().unwrap_or(0),
            _ => self
                .contours
                .iter()
                .enumerate()
                .filter(|(_, c)| c.parent == Some(i))
                .map(|(j, _)| self.descendants_at(j, depth - 1))
                .sum(),
        }
    }

    /// Indices of outer borders (the only candidates for a marker's black border).
    pub fn outer(&self) -> impl Iterator<Item = usize> + '_ {
        self.contours
            .iter()
            .enumerate()
            .filter(|(_, c)| c.border_type == BorderType::Outer)
            .map(|(i, _)| i)
    }
}

/// Traces every border of the foreground (non-zero) regions of `binary` and counts children.
pub fn find_contours(binary: &GrayImage) -> ContourSet {
    let mut set = ContourSet::default();
    find_contours_into(binary, &mut set);
    set
}

/// [`find_contours`] into a reused set (its child counts keep their allocation; imageproc
/// allocates the borders).
pub fn find_contours_into(binary: &GrayImage, set: &mut ContourSet) {
    let (w, h) = (binary.width() as usize, binary.height() as usize);
    (set.width, set.height) = (w, h);
    set.contours = if w == 0 || h == 0 {
        Vec::new()
    } else {
        imageproc::contours::find_contours(binary)
    };
    set.children.clear();
    set.children.resize(set.contours.len(), 0);
    for c in &set.contours {
        if let Some(p) = c.parent {
            set.children[p] += 1;
        }
    }
}

/// The paper's Canny step, kept for comparison: edges of the binary image (foreground = edge).
pub fn canny_edges(binary: &GrayImage) -> GrayImage {
    if binary.width() < 3 || binary.height() < 3 {
        return GrayImage::new(binary.width(), binary.height());
    }
    imageproc::edges::canny(binary, 100.0, 200.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A dark square ring (foreground) with `holes` separate white windows inside.
    fn ring_with_holes(holes: u32) -> GrayImage {
        GrayImage::from_fn(60, 30, |x, y| {
            let inside_ring = (5..55).contains(&x) && (5..25).contains(&y);
            let in_hole = (0..holes).any(|k| {
                let x0 = 8 + k * 8;
                (x0..x0 + 5).contains(&x) && (9..20).contains(&y)
            });
            image::Luma([if inside_ring && !in_hole { 255 } else { 0 }])
        })
    }

    #[test]
    fn hole_count_is_the_number_of_white_windows() {
        for holes in [0, 1, 3, 5] {
            let set = find_contours(&ring_with_holes(holes));
            let outer: Vec<usize> = set.outer().collect();
            assert_eq!(outer.len(), 1, "one dark region");
            assert_eq!(set.children[outer[0]], holes as usize);
            assert_eq!(set.descendants_at(outer[0], 1), holes as usize);
        }
    }

    #[test]
    fn canny_ring_children_are_two_levels_down() {
        let edges = canny_edges(&ring_with_holes(3));
        let set = find_contours(&edges);
        let best = set.outer().max_by_key(|&i| set.points_of(i).len()).unwrap();
        assert!(set.descendants_at(best, 2) >= 3);
    }

    #[test]
    fn empty_and_tiny_images() {
        assert!(find_contours(&GrayImage::new(0, 0)).is_empty());
        assert!(find_contours(&GrayImage::new(0, 7)).is_empty());
        let one = GrayImage::from_raw(1, 1, vec![255]).unwrap();
        let _ = find_contours(&one);
        assert_eq!(canny_edges(&one).dimensions(), (1, 1));
    }
}
