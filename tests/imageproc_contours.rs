//! imageproc's `find_contours` as this project builds it (vendor/imageproc, patched for speed by
//! vendor/imageproc.patch: docs/detection.md, "What is patched in imageproc, and why") gives
//! exactly the borders, order, border types and parents of imageproc 0.27.0 as published.
//!
//! `reference_find_contours` below is that published function, copied from imageproc 0.27.0's
//! src/contours.rs (MIT licence, Copyright (c) 2015 PistonDevelopers; vendor/imageproc/LICENSE)
//! with only its generic point type fixed to `i32`. It is the oracle: every image below is traced
//! by both and the results must be equal, point for point.

use std::collections::VecDeque;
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
use imageproc::point::Point;

fn to_i32(p: Point<usize>) -> Point<i32> {
    Point::new(p.x as i32, p.y as i32)
}

// ---- imageproc 0.27.0, src/contours.rs (MIT), as published ----
fn reference_find_contours(image: &GrayImage, threshold: u8) -> Vec<Contour<i32>> {
    let width = image.width() as usize;
    let height = image.height() as usize;
    let mut image_values = vec![0i32; height * width];

    let at = |x, y| x + width * y;
    let get_position_if_non_zero_pixel = |image: &[i32], curr: Point<i32>| {
        let (x, y) = (curr.x, curr.y);
        let in_bounds = x > -1 && x < width as i32 && y > -1 && y < height as i32;

        if in_bounds && image[at(x as usize, y as usize)] != 0 {
            Some(Point::new(x as usize, y as usize))
        } else {
            None
        }
    };

    for y in 0..height {
        for x in 0..width {
            if image.get_pixel(x as u32, y as u32).0[0] > threshold {
                image_values[at(x, y)] = 1;
            }
        }
    }

    let mut diffs = VecDeque::from(vec![
        Point::new(-1, 0),  // w
        Point::new(-1, -1), // nw
        Point::new(0, -1),  // n
        Point::new(1, -1),  // ne
        Point::new(1, 0),   // e
        Point::new(1, 1),   // se
        Point::new(0, 1),   // s
        Point::new(-1, 1),  // sw
    ]);

    let mut contours: Vec<Contour<i32>> = Vec::new();
    let mut curr_border_num = 1;

    for y in 0..height {
        let mut parent_border_num = 1;

        for x in 0..width {
            if image_values[at(x, y)] == 0 {
                continue;
            }

            if let Some((adj, border_type)) = if image_values[at(x, y)] == 1
                && x > 0
                && image_values[at(x - 1, y)] == 0
            {
                Some((Point::new(x - 1, y), BorderType::Outer))
            } else if image_values[at(x, y)] > 0 && x + 1 < width && image_values[at(x + 1, y)] == 0
            {
                if image_values[at(x, y)] > 1 {
                    parent_border_num = image_values[at(x, y)] as usize;
                }
                Some((Point::new(x + 1, y), BorderType::Hole))
            } else {
                None
            } {
                curr_border_num += 1;

                let parent = if parent_border_num > 1 {
                    let parent_index = parent_border_num - 2;
                    let parent_contour = &contours[parent_index];
                    if (border_type == BorderType::Outer)
                        ^ (parent_contour.border_type == BorderType::Outer)
                    {
                        Some(parent_index)
                    } else {
                        parent_contour.parent
                    }
                } else {
                    None
                };

                let mut contour_points = Vec::new();
                let curr = Point::new(x, y);
                rotate_to_value(&mut diffs, to_i32(adj) - to_i32(curr));

                if let Some(pos1) = diffs.iter().find_map(|diff| {
                    get_position_if_non_zero_pixel(&image_values, to_i32(curr) + *diff)
                }) {
                    let mut pos2 = pos1;
                    let mut pos3 = curr;

                    loop {
                        contour_points.push(Point::new(pos3.x as i32, pos3.y as i32));
                        rotate_to_value(&mut diffs, to_i32(pos2) - to_i32(pos3));
                        let pos4 = diffs
                            .iter()
                            .rev() // counter-clockwise
                            .find_map(|diff| {
                                get_position_if_non_zero_pixel(&image_values, to_i32(pos3) + *diff)
                            })
                            .unwrap();

                        let mut is_right_edge = false;
                        for diff in diffs.iter().rev() {
                            if *diff == (to_i32(pos4) - to_i32(pos3)) {
                                break;
                            }
                            if *diff == Point::new(1, 0) {
                                is_right_edge = true;
                                break;
                            }
                        }

                        if pos3.x + 1 == width || is_right_edge {
                            image_values[at(pos3.x, pos3.y)] = -curr_border_num;
                        } else if image_values[at(pos3.x, pos3.y)] == 1 {
                            image_values[at(pos3.x, pos3.y)] = curr_border_num;
                        }

                        if pos4 == curr && pos3 == pos1 {
                            break;
                        }

                        pos2 = pos3;
                        pos3 = pos4;
                    }
                } else {
                    contour_points.push(Point::new(x as i32, y as i32));
                    image_values[at(x, y)] = -curr_border_num;
                }
                contours.push(Contour::new(contour_points, border_type, parent));
            }

            if image_values[at(x, y)] != 1 {
                parent_border_num = image_values[at(x, y)].unsigned_abs() as usize;
            }
        }
    }

    contours
}

fn rotate_to_value<T: Eq + Copy>(values: &mut VecDeque<T>, value: T) {
    let rotate_pos = values.iter().position(|x| *x == value).unwrap();
    values.rotate_left(rotate_pos);
}

// ---- end of imageproc 0.27.0 ----

/// Asserts that the patched and the published tracer agree on `image` at `threshold`; returns
/// the number of border points compared.
fn assert_same(what: &str, image: &GrayImage, threshold: u8) -> usize {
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
    points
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
                points += assert_same(&format!("{w}x{h} at {density} %"), &img, 0);
                borders += reference_find_contours(&img, 0).len();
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
        points += assert_same(
            &format!("round {round}: {w}x{h}, blocks of {block}"),
            &img,
            threshold,
        );
        borders += reference_find_contours(&img, threshold).len();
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
            points += assert_same(&format!("render {i}"), &threshold(&img), 0);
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
        points += assert_same(&photo.path, &threshold(&img), 0);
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
