//! Whole-pipeline unit tests on simple synthetic images (the scene tests live in tests/detect*.rs).
use super::*;

#[test]
fn tiny_and_empty_images_do_not_panic() {
    let det = Detector::default();
    for (w, h) in [(0, 0), (1, 1), (0, 5), (7, 3), (8, 8), (30, 1), (64, 64)] {
        for v in [0u8, 255] {
            assert!(det
                .detect(&GrayImage::from_pixel(w, h, image::Luma([v])))
                .is_empty());
        }
    }
}

#[test]
fn reorder_and_rotate_to_print() {
    let c = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.0, 1.0),
    ];
    assert_eq!(reorder_corners(c, 1), [c[1], c[2], c[3], c[0]]);
    assert_eq!(reorder_corners(c, 4), c);
    let size = GridSize::new(4, 6).unwrap();
    let mut g = BitGrid::filled(size, false);
    g.set(0, 0, true);
    let d = Detection::new(c, g.rotated(1), 1.0, 1.0);
    let p = d.rotated_to_print(1);
    assert_eq!(p.bits, g);
    assert_eq!((p.rows, p.cols), (4, 6));
    assert_eq!(p.corners[0], c[1]);
}

/// A small-marker window follows borders only in a rectangle around its blob: a dark bar that
/// runs on past the rectangle is cut into a quad-shaped region by it, which is not taken for a
/// candidate, while a square lying wholly inside it with light around is.
#[test]
fn quads_cut_by_the_traced_rectangle_are_dropped() {
    let det = Detector::default();
    let mut img = GrayImage::from_pixel(60, 60, image::Luma([200]));
    // The bar: x 6..20, y 6..52. The square: x 32..50, y 20..38.
    for y in 0..60 {
        for x in 0..60 {
            if ((6..20).contains(&x) && (6..52).contains(&y))
                || ((32..50).contains(&x) && (20..38).contains(&y))
            {
                img.put_pixel(x, y, image::Luma([40]));
            }
        }
    }
    let quads_of = |img: &GrayImage, rect: Option<[u32; 4]>| {
        let mut b = PassBuffers::default();
        det.quads_in(&view(img), 1, 61, rect, &mut b, &mut StageTimes::default())
    };
    let quads = |rect| quads_of(&img, rect);
    let centre = |q: &quad::Quad| q.corners.iter().copied().sum::<Vec2>() / 4.0;
    // The whole image: the bar and the square are both quads.
    let whole = quads(None);
    assert_eq!(whole.len(), 2, "{whole:?}");
    // Rows 10..48 only: the bar reaches the rectangle's top and bottom and is dropped; the
    // square is kept, its corners relative to the rectangle.
    let cut = quads(Some([0, 10, 60, 48]));
    assert_eq!(cut.len(), 1, "{cut:?}");
    let c = centre(&cut[0]) + Vec2::new(0.0, 10.0);
    assert!(c.distance(Vec2::new(41.0, 29.0)) < 1.0, "{c}");
    // The rule is the edge alone: a rectangle leaving the bar's ends a pixel of background
    // inside it keeps the bar.
    let mut short = img.clone();
    for y in (0..12).chain(46..60) {
        for x in 6..20 {
            short.put_pixel(x, y, image::Luma([200]));
        }
    }
    let kept = quads_of(&short, Some([0, 10, 60, 48]));
    assert_eq!(kept.len(), 2, "{kept:?}");
}

#[test]
fn reaches_edge_is_any_pixel_on_the_outermost_ring() {
    let p = |x, y| imageproc::point::Point::new(x, y);
    let inside = [p(1, 1), p(8, 1), p(8, 5), p(1, 5)];
    assert!(!reaches_edge(&inside, 10, 7));
    let cases = [p(0, 3), p(3, 0), p(9, 3), p(3, 6)];
    for e in cases {
        let mut pts = inside.to_vec();
        pts.push(e);
        assert!(reaches_edge(&pts, 10, 7), "{e:?}");
    }
    assert!(!reaches_edge(&[], 10, 7));
    assert_eq!(cases.len(), 4);
}

/// An axis-aligned 6×6 marker drawn at 20 px per cell (ink 20, white 150) on grey, from
/// `bits` (row-major, true = white); the marker's outer border starts at (60, 60).
fn drawn_marker(bits: &[bool]) -> GrayImage {
    let cell = 20u32;
    let mut img = GrayImage::from_pixel(400, 400, image::Luma([128]));
    for y in 20..300 {
        for x in 20..300 {
            img.put_pixel(x, y, image::Luma([150]));
        }
    }
    for r in 0..8u32 {
        for c in 0..8u32 {
            let white = (1..7).contains(&r)
                && (1..7).contains(&c)
                && bits[(r as usize - 1) * 6 + c as usize - 1];
            let v = if white { 150 } else { 20 };
            for y in 0..cell {
                for x in 0..cell {
                    img.put_pixel(60 + c * cell + x, 60 + r * cell + y, image::Luma([v]));
                }
            }
        }
    }
    img
}

/// A white cell whose middle holds a dot darker than the ink still reads white by its mean (eight
/// of the patch's nine samples are white), but its middle spans more than the marker's contrast,
/// which no marker's cell does (a dark square holding a brighter card does): with
/// `max_cell_spread` the reading is refused (`Reject::Textured`), without it the same image is
/// read, so the check is what refuses it.
#[test]
fn a_cell_whose_middle_is_not_one_grey_is_refused() {
    let bits: Vec<bool> = (0..36).map(|i| (i * 7 + i / 5) % 3 == 0).collect();
    let grid = GridSize::new(6, 6).unwrap();
    let plain = drawn_marker(&bits);
    let mut dotted = plain.clone();
    // The first white data cell, its centre (at 20 px per cell, the border first).
    let i = bits.iter().position(|&b| b).unwrap() as u32;
    let (cx, cy) = (60 + (i % 6 + 1) * 20 + 10, 60 + (i / 6 + 1) * 20 + 10);
    for y in cy - 2..cy + 2 {
        for x in cx - 2..cx + 2 {
            dotted.put_pixel(x, y, image::Luma([0]));
        }
    }
    let on = Detector::new(DetectorConfig::for_grid(grid));
    let off = Detector::new(DetectorConfig {
        max_cell_spread: 0.0,
        ..DetectorConfig::for_grid(grid)
    });
    let read = |d: &Detector, img: &GrayImage| {
        d.detect(img)
            .iter()
            .filter(|m| {
                (0..4).any(|k| m.bits == BitGrid::new(grid, bits.clone()).unwrap().rotated(k))
            })
            .count()
    };
    assert_eq!(
        read(&on, &plain),
        1,
        "the plain marker reads with the check on"
    );
    assert_eq!(
        read(&off, &dotted),
        1,
        "the dotted marker reads without the check"
    );
    assert!(
        on.detect(&dotted).is_empty(),
        "the dotted marker is refused with the check"
    );
}
