//! Stage 3: border following with hierarchy (Suzuki–Abe, via `imageproc`).
//!
//! The hierarchy says which white regions lie directly inside a dark region, so a marker's
//! "children" (its white cells) are counted exactly, not guessed from centroids inside a bounding
//! box as the original system did (which let a television with many shapes win).

use image::GrayImage;
use imageproc::contours::{BorderType, Contour};

/// Contours of the binary image plus, for each, how many contours have it as parent.
#[derive(Debug, Default, Clone)]
pub struct ContourSet {
    /// As `imageproc` returns them (points are pixel indices, `parent` indexes this vector).
    pub contours: Vec<Contour<i32>>,
    /// `children[i]` = number of contours whose `parent` is `i`.
    pub children: Vec<usize>,
}

impl ContourSet {
    /// Number of contours nested exactly `depth` levels inside contour `i` (1 = direct children).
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
    let contours: Vec<Contour<i32>> = if binary.width() == 0 || binary.height() == 0 {
        Vec::new()
    } else {
        imageproc::contours::find_contours(binary)
    };
    let mut children = vec![0usize; contours.len()];
    for c in &contours {
        if let Some(p) = c.parent {
            if let Some(n) = children.get_mut(p) {
                *n += 1;
            }
        }
    }
    ContourSet { contours, children }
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
        let best = set
            .outer()
            .max_by_key(|&i| set.contours[i].points.len())
            .unwrap();
        assert!(set.descendants_at(best, 2) >= 3);
    }

    #[test]
    fn empty_and_tiny_images() {
        assert!(find_contours(&GrayImage::new(0, 0)).contours.is_empty());
        assert!(find_contours(&GrayImage::new(0, 7)).contours.is_empty());
        let one = GrayImage::from_raw(1, 1, vec![255]).unwrap();
        let _ = find_contours(&one);
        assert_eq!(canny_edges(&one).dimensions(), (1, 1));
    }
}
