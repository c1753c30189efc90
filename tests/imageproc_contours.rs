//! imageproc's `find_contours` as this project builds it (vendor/imageproc, patched for speed by
//! vendor/imageproc.patch: docs/detection.md, "What is patched in imageproc, and why") gives
//! exactly the borders, order, border types and parents of imageproc 0.27.0 as published.
//!
//! `imageproc_published` is that published function (MIT licence, vendor/imageproc/LICENSE). It is
//! the oracle: every image below is traced by both and the results must be equal, point for point.

use std::path::Path;

use glam::Vec2;
use hopdrone::detect::decimate::decimate;
use hopdrone::detect::threshold::{adaptive_threshold, window_size};
use hopdrone::detect::DetectorConfig;
use hopdrone::experiment::photos::PhotoSet;
use hopdrone::render::background::Background;
use hopdrone::render::scene::{MarkerPlacement, Scene};
use hopdrone::{BitGrid, GridSize};
use image::{GrayImage, Luma};
use imageproc::contours::{find_contours_with_threshold, BorderType, Contour};

mod imageproc_published;
use imageproc_published::find_contours_with_threshold as reference_find_contours;

/// Asserts that the patched and the published tracer agree on `image` at `threshold`; returns
/// the numbers of borders and of border points compared.
fn assert_same(what: &str, image: &GrayImage, threshold: u8) -> (usize, usize) {
    let want = reference_find_contours(image, threshold);
    let got: Vec<Contour<i32>> = find_contours_with_threshold(image, threshold);
    assert_eq!(got.len(), want.len(), "{what}: number of borders");
    let mut points = 0;
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!(g.border_type, w.border_type, "{what}: border {i} type");
        assert_eq!(g.parent, w.parent, "{what}: border {i} parent");
        assert_eq!(g.points, w.points, "{what}: border {i} points");
        points += w.points.len();
    }
    (want.len(), points)
}

/// xorshift64*: the random images must not depend on a crate's generator changing.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

#[test]
fn random_images_of_every_small_shape_trace_as_published() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let (mut images, mut borders, mut points) = (0, 0, 0);
    for w in 1..=12u32 {
        for h in 1..=12u32 {
            for density in [10u64, 35, 50, 65, 90] {
                let img = GrayImage::from_fn(w, h, |_, _| {
                    Luma([if rng.below(100) < density { 255 } else { 0 }])
                });
                let (b, p) = assert_same(&format!("{w}x{h} at {density} %"), &img, 0);
                (borders, points) = (borders + b, points + p);
                images += 1;
            }
        }
    }
    // Larger images of blocks, so that regions nest several levels deep, and grey levels, so that
    // the threshold matters.
    for round in 0..300 {
        let (w, h) = (1 + rng.below(90) as u32, 1 + rng.below(70) as u32);
        let block = 1 + rng.below(6) as u32;
        let seed = rng.next();
        let img = GrayImage::from_fn(w, h, |x, y| {
            let mut cell = Rng(seed ^ (u64::from(x / block) << 32 | u64::from(y / block)) | 1);
            cell.next();
            Luma([cell.next() as u8])
        });
        let threshold = [0u8, 1, 100, 127, 200, 254, 255][round % 7];
        let (b, p) = assert_same(
            &format!("round {round}: {w}x{h}, blocks of {block}"),
            &img,
            threshold,
        );
        (borders, points) = (borders + b, points + p);
        images += 1;
    }
    println!("{images} random images, {borders} borders, {points} points: identical");
    assert_eq!(images, 12 * 12 * 5 + 300);
    assert!(
        borders > 5_000 && points > 50_000,
        "{borders} borders, {points} points"
    );
}

#[test]
fn rendered_frames_and_real_photos_trace_as_published() {
    let mut images = 0;
    let mut points = 0;
    // Rendered Tello frames (clutter, noise), thresholded as the detector does, decimated by 2
    // and at full resolution.
    for (i, bg) in [
        Background::clutter(),
        Background::paper_on_table(),
        Background::TvDistractor,
    ]
    .into_iter()
    .enumerate()
    {
        let grid = BitGrid::new(
            GridSize::DEFAULT,
            (0..GridSize::DEFAULT.cells())
                .map(|k| (k * 7 + i) % 3 == 0)
                .collect(),
        )
        .unwrap();
        let r = Scene::new()
            .background(bg)
            .marker(MarkerPlacement::facing(
                grid,
                150.0,
                Vec2::new(420.0, 330.0),
                17.0,
            ))
            .noise(3.0)
            .seed(i as u64 + 1)
            .render();
        for img in [decimate(&r.image, 2), r.image.clone()] {
            points += assert_same(&format!("render {i}"), &threshold(&img), 0).1;
            images += 1;
        }
    }
    // The real photos, decimated to at most about 1 Mpx (tracing the published way is slow).
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("testdata/realphotos");
    let set = PhotoSet::load(&dir).expect("testdata/realphotos holds truth.json and groups.txt");
    for photo in &set.photos {
        let path = set.path_of(photo);
        let img = image::open(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .into_luma8();
        let factor = ((img.width() * img.height()) as f64 / 1.0e6)
            .sqrt()
            .ceil()
            .max(1.0) as u32;
        let img = decimate(&img, factor);
        points += assert_same(&photo.path, &threshold(&img), 0).1;
        images += 1;
    }
    println!("{images} thresholded frames, {points} border points: identical");
    assert_eq!(images, 6 + 25);
    assert!(points > 500_000, "{points} points");
}

/// The detector's binary image (its default window, offset and minimum deviation).
fn threshold(img: &GrayImage) -> GrayImage {
    let c = DetectorConfig::default();
    let window = window_size(img.width(), img.height(), c.threshold_window_frac);
    adaptive_threshold(img, window, c.threshold_offset, c.threshold_min_std)
}

#[test]
fn the_outer_and_hole_borders_of_a_ring_are_found() {
    // A sanity check of the comparison itself: a known answer, not only agreement.
    let img = GrayImage::from_fn(9, 9, |x, y| {
        let ring = (1..8).contains(&x)
            && (1..8).contains(&y)
            && !((3..6).contains(&x) && (3..6).contains(&y));
        Luma([if ring { 255 } else { 0 }])
    });
    assert_same("ring", &img, 0);
    let c: Vec<Contour<i32>> = find_contours_with_threshold(&img, 0);
    assert_eq!(c.len(), 2);
    assert_eq!((c[0].border_type, c[0].parent), (BorderType::Outer, None));
    assert_eq!((c[1].border_type, c[1].parent), (BorderType::Hole, Some(0)));
    assert_eq!(
        c[0].points.len(),
        24,
        "the ring's outer square, 7 px a side"
    );
    // The hole border runs through the pixels that touch the 3×3 hole at a side: three per side.
    assert_eq!(c[1].points.len(), 12, "around the 3×3 hole");
}
