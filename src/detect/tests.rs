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
