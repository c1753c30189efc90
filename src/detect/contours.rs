//! Stage 3: border following with hierarchy (Suzuki–Abe).
//!
//! The hierarchy says which white regions lie directly inside a dark region, so a marker's
//! "children" (its white cells) are counted exactly, not guessed from centroids inside a bounding
//! box as the original system did (which let a television with many shapes win).
//!
//! This is the algorithm of `imageproc::contours::find_contours`, step for step (the tests check
//! that both give the same borders, in the same order, with the same parents), written for
//! speed: the label image has a one-pixel frame of zeros so that no neighbour needs a bounds
//! check, the eight directions are offsets into it, every border's points go into one shared
//! vector, and all buffers live in a [`ContourScratch`] that a video loop reuses. imageproc's
//! version spent about 70–100 ns per contour point (a `VecDeque` rotated at every step); this one
//! spends a few.

use image::GrayImage;
use imageproc::point::Point;

/// Whether a border separates a dark region from the background around it or from a hole in it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BorderType {
    /// Between a foreground region and the background enclosing it.
    Outer,
    /// Between a foreground region and a background region it encloses.
    Hole,
}

/// One border: a range of [`ContourSet::points`] with its type and parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Border {
    /// First point in [`ContourSet::points`] and number of points.
    pub start: usize,
    pub len: usize,
    pub border_type: BorderType,
    /// Index of the enclosing border (Suzuki–Abe's hierarchy).
    pub parent: Option<usize>,
}

/// Every border of a binary image and, for each, how many borders have it as parent.
#[derive(Debug, Default, Clone)]
pub struct ContourSet {
    /// All borders' points, one after another (pixel indices, in tracing order).
    pub points: Vec<Point<i32>>,
    pub borders: Vec<Border>,
    /// `children[i]` = number of borders whose parent is `i`.
    pub children: Vec<usize>,
    /// Size of the binary image traced.
    pub width: usize,
    pub height: usize,
}

/// Reusable label image for [`find_contours_into`].
#[derive(Debug, Default, Clone)]
pub struct ContourScratch {
    labels: Vec<i32>,
    dims: (usize, usize),
}

impl ContourSet {
    /// The points of border `i`.
    pub fn points_of(&self, i: usize) -> &[Point<i32>] {
        let b = &self.borders[i];
        &self.points[b.start..b.start + b.len]
    }

    /// Number of borders nested exactly `depth` levels inside border `i` (1 = direct children).
    /// The Canny path needs depth 2: an edge ring's only direct child is its own inside.
    pub fn descendants_at(&self, i: usize, depth: usize) -> usize {
        match depth {
            0 => 1,
            1 => self.children.get(i).copied().unwrap_or(0),
            _ => self
                .borders
                .iter()
                .enumerate()
                .filter(|(_, c)| c.parent == Some(i))
                .map(|(j, _)| self.descendants_at(j, depth - 1))
                .sum(),
        }
    }

    /// Indices of outer borders (the only candidates for a marker's black border).
    pub fn outer(&self) -> impl Iterator<Item = usize> + '_ {
        self.borders
            .iter()
            .enumerate()
            .filter(|(_, c)| c.border_type == BorderType::Outer)
            .map(|(i, _)| i)
    }

    fn clear(&mut self) {
        self.points.clear();
        self.borders.clear();
        self.children.clear();
    }
}

/// Traces every border of the foreground (non-zero) regions of `binary` and counts children.
pub fn find_contours(binary: &GrayImage) -> ContourSet {
    let mut set = ContourSet::default();
    find_contours_into(binary, &mut ContourScratch::default(), &mut set);
    set
}

/// [`find_contours`] into reused buffers.
///
/// Foreground pixels on the image's first column start no outer border (as in imageproc); the
/// detector's binary images have a background frame, so this never matters there.
pub fn find_contours_into(binary: &GrayImage, scratch: &mut ContourScratch, set: &mut ContourSet) {
    set.clear();
    let (w, h) = (binary.width() as usize, binary.height() as usize);
    (set.width, set.height) = (w, h);
    if w == 0 || h == 0 {
        return;
    }
    // Labels with a zero frame: index (y + 1) * stride + (x + 1).
    let stride = w + 2;
    let labels = &mut scratch.labels;
    if labels.len() != stride * (h + 2) || scratch.dims != (w, h) {
        // The frame stays zero from here on: tracing only ever marks foreground pixels.
        labels.clear();
        labels.resize(stride * (h + 2), 0);
        scratch.dims = (w, h);
    }
    let bin = binary.as_raw();
    for (y, row) in bin.chunks_exact(w).enumerate() {
        let out = &mut labels[(y + 1) * stride + 1..][..w];
        for (o, &v) in out.iter_mut().zip(row) {
            *o = (v != 0) as i32;
        }
    }
    // Clockwise from west (y down): w, nw, n, ne, e, se, s, sw.
    let s = stride as isize;
    let off: [isize; 8] = [-1, -s - 1, -s, -s + 1, 1, s + 1, s, s - 1];
    const EAST: usize = 4;
    let mut nbd: i32 = 1;
    for y in 0..h {
        let mut lnbd: i32 = 1;
        let row0 = (y + 1) * stride + 1;
        let brow = &bin[y * w..][..w];
        let mut x = 0;
        while x < w {
            // Background never changes label: skip it eight pixels at a time.
            if x + 8 <= w {
                let chunk = u64::from_ne_bytes(brow[x..x + 8].try_into().expect("8 bytes"));
                if chunk == 0 {
                    x += 8;
                    continue;
                }
            }
            let i = row0 + x;
            let v = labels[i];
            if v == 0 {
                x += 1;
                continue;
            }
            let start = if v == 1 && x > 0 && labels[i - 1] == 0 {
                Some((0usize, BorderType::Outer))
            } else if v > 0 && x + 1 < w && labels[i + 1] == 0 {
                if v > 1 {
                    lnbd = v;
                }
                Some((EAST, BorderType::Hole))
            } else {
                None
            };
            if let Some((adj_dir, border_type)) = start {
                nbd += 1;
                let parent = if lnbd > 1 {
                    let pi = (lnbd - 2) as usize;
                    let pb = &set.borders[pi];
                    if (border_type == BorderType::Outer) ^ (pb.border_type == BorderType::Outer) {
                        Some(pi)
                    } else {
                        pb.parent
                    }
                } else {
                    None
                };
                let first = set.points.len();
                trace(labels, &off, stride, w, i, adj_dir, nbd, &mut set.points);
                set.borders.push(Border {
                    start: first,
                    len: set.points.len() - first,
                    border_type,
                    parent,
                });
                debug_assert_eq!(set.borders.len() as i32, nbd - 1);
            }
            let v = labels[i];
            if v != 1 {
                lnbd = v.abs();
            }
            x += 1;
        }
    }
    set.children.resize(set.borders.len(), 0);
    for b in 0..set.borders.len() {
        if let Some(p) = set.borders[b].parent {
            set.children[p] += 1;
        }
    }
}

/// Follows one border from pixel `i` whose zero neighbour lies in direction `adj_dir`, marking
/// it with `nbd` (negative where the pixel's east neighbour is background) and pushing its points.
#[allow(clippy::too_many_arguments)]
#[inline]
fn trace(
    labels: &mut [i32],
    off: &[isize; 8],
    stride: usize,
    w: usize,
    i: usize,
    adj_dir: usize,
    nbd: i32,
    points: &mut Vec<Point<i32>>,
) {
    const EAST: usize = 4;
    let at = |p: usize, d: usize| (p as isize + off[d]) as usize;
    let point = |p: usize| {
        let (y, x) = (p / stride - 1, p % stride - 1);
        Point::new(x as i32, y as i32)
    };
    // Clockwise from the zero neighbour for the first non-zero pixel.
    let Some(d1) = (0..8)
        .map(|k| (adj_dir + k) % 8)
        .find(|&d| labels[at(i, d)] != 0)
    else {
        points.push(point(i));
        labels[i] = -nbd;
        return;
    };
    let pos1 = at(i, d1);
    // pos2 is the previous pixel, seen from pos3 in direction d2.
    let mut d2 = d1;
    let mut pos3 = i;
    loop {
        points.push(point(pos3));
        // Counter-clockwise from the direction after pos2.
        let mut east_examined = false;
        let mut d4 = d2;
        for k in 1..=8 {
            let d = (d2 + 8 - k) % 8;
            if labels[at(pos3, d)] != 0 {
                d4 = d;
                break;
            }
            if d == EAST {
                east_examined = true;
            }
        }
        let pos4 = at(pos3, d4);
        let x3 = pos3 % stride - 1;
        if x3 + 1 == w || east_examined {
            labels[pos3] = -nbd;
        } else if labels[pos3] == 1 {
            labels[pos3] = nbd;
        }
        if pos4 == i && pos3 == pos1 {
            break;
        }
        // From pos4, the pixel just left (pos3) lies in the opposite direction.
        d2 = (d4 + 4) % 8;
        pos3 = pos4;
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
    use rand::{Rng, SeedableRng};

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
        let best = set.outer().max_by_key(|&i| set.borders[i].len).unwrap();
        assert!(set.descendants_at(best, 2) >= 3);
    }

    #[test]
    fn empty_and_tiny_images() {
        assert!(find_contours(&GrayImage::new(0, 0)).borders.is_empty());
        assert!(find_contours(&GrayImage::new(0, 7)).borders.is_empty());
        let one = GrayImage::from_raw(1, 1, vec![255]).unwrap();
        let _ = find_contours(&one);
        assert_eq!(canny_edges(&one).dimensions(), (1, 1));
    }

    /// Same borders, points, types and parents as imageproc's implementation.
    fn assert_same_as_imageproc(img: &GrayImage, what: &str) {
        let theirs: Vec<imageproc::contours::Contour<i32>> =
            imageproc::contours::find_contours(img);
        let mut scratch = ContourScratch::default();
        let mut ours = ContourSet::default();
        // Twice through the same buffers: reuse must not leak state.
        find_contours_into(img, &mut scratch, &mut ours);
        find_contours_into(img, &mut scratch, &mut ours);
        assert_eq!(ours.borders.len(), theirs.len(), "{what}: border count");
        for (i, t) in theirs.iter().enumerate() {
            let b = ours.borders[i];
            let bt = match t.border_type {
                imageproc::contours::BorderType::Outer => BorderType::Outer,
                imageproc::contours::BorderType::Hole => BorderType::Hole,
            };
            assert_eq!(b.border_type, bt, "{what}: border {i} type");
            assert_eq!(b.parent, t.parent, "{what}: border {i} parent");
            assert_eq!(
                ours.points_of(i),
                &t.points[..],
                "{what}: border {i} points"
            );
        }
    }

    #[test]
    fn identical_to_imageproc_on_random_and_structured_images() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut checked = 0;
        for case in 0..300 {
            let (w, h) = (rng.random_range(1..40u32), rng.random_range(1..30u32));
            let p = rng.random_range(0.1..0.9f64);
            // Blobs: random pixels, then a coarser pattern so that holes and nesting occur.
            let cell = rng.random_range(1..5u32);
            let pattern: Vec<bool> = (0..(w / cell + 1) * (h / cell + 1))
                .map(|_| rng.random_bool(p))
                .collect();
            let frame = case % 2 == 0;
            let img = GrayImage::from_fn(w, h, |x, y| {
                let on_frame = x == 0 || y == 0 || x + 1 == w || y + 1 == h;
                let v = pattern[((y / cell) * (w / cell + 1) + x / cell) as usize]
                    ^ rng.random_bool(0.05);
                image::Luma([if v && !(frame && on_frame) { 255 } else { 0 }])
            });
            assert_same_as_imageproc(&img, &format!("case {case} ({w}x{h})"));
            checked += 1;
        }
        for holes in [0, 1, 3, 5] {
            assert_same_as_imageproc(&ring_with_holes(holes), "ring");
            checked += 1;
        }
        assert_eq!(checked, 304);
    }
}
