//! The scene renderer's tests: exact cells, corners by the pinhole and the lens, anti-aliasing,
//! poses, determinism and odd scenes.

use super::*;
use crate::grid::{BitGrid, GridSize};
use crate::render::marker::marker_image;
use glam::{DMat3, DVec2, DVec3, Vec2};

fn grid() -> BitGrid {
    let bits = (0..100).map(|i| (i * 7 + i / 10) % 3 != 0).collect();
    BitGrid::new(GridSize::DEFAULT, bits).unwrap()
}

fn close(a: Vec2, b: Vec2, tol: f32) -> bool {
    a.distance(b) <= tol
}

#[test]
fn fronto_parallel_render_has_exact_cells() {
    // 12 border cells × 20 px = 240 px; top-left of the quiet zone at (320, 200).
    let g = grid();
    let scene = Scene::new()
        .background(Background::Flat(128))
        .marker(MarkerPlacement::facing(
            g.clone(),
            240.0,
            Vec2::new(480.0, 360.0),
            0.0,
        ));
    let out = scene.render();
    let flat = marker_image(&g, 20, 2);
    for y in 0..720u32 {
        for x in 0..960u32 {
            let inside = (320..320 + 320).contains(&x) && (200..200 + 320).contains(&y);
            let want = if inside {
                flat.get_pixel(x - 320, y - 200)[0]
            } else {
                128
            };
            assert_eq!(out.image.get_pixel(x, y)[0], want, "pixel ({x}, {y})");
        }
    }
    let t = &out.markers[0];
    let want = [
        (360.0, 240.0),
        (600.0, 240.0),
        (600.0, 480.0),
        (360.0, 480.0),
    ];
    for (c, w) in t.corners.iter().zip(want) {
        assert!(close(*c, Vec2::from(w), 1e-3), "{c} vs {w:?}");
    }
    assert!(t.visible && t.facing && t.in_front && t.in_frame);
    assert!((t.px_per_cell - 20.0).abs() < 1e-3);
    assert!(close(t.cell_center(0, 0), Vec2::new(390.0, 270.0), 1e-3));
}

#[test]
fn roll_turns_clockwise_and_moves_corner_zero() {
    let g = grid();
    let c = Vec2::new(400.0, 300.0);
    let scene = Scene::new().marker(MarkerPlacement::facing(g.clone(), 240.0, c, 90.0));
    let out = scene.render();
    let t = &out.markers[0];
    assert!(
        close(t.corners[0], Vec2::new(520.0, 180.0), 1e-3),
        "{:?}",
        t.corners
    );
    assert!(close(t.corners[1], Vec2::new(520.0, 420.0), 1e-3));
    // The image reads as the grid turned clockwise: compare with the flat rotated marker.
    let flat = marker_image(&g.rotate_cw(), 20, 0);
    for y in 0..240u32 {
        for x in 0..240u32 {
            assert_eq!(
                out.image.get_pixel(280 + x, 180 + y)[0],
                flat.get_pixel(x, y)[0],
                "({x}, {y})"
            );
        }
    }
}

#[test]
fn corners_follow_the_pinhole_model() {
    let g = grid();
    let m = MarkerPlacement::at_distance(g, 0.24, 2.0)
        .angles(30.0, -20.0, 10.0)
        .offset(0.1, -0.05);
    let t = &Scene::new().marker(m.clone()).truths()[0];
    // Recompute by hand: rotation R = Ry(-yaw)·Rx(-pitch)·Rz(roll) on the plane corners.
    let (yaw, pitch, roll) = (
        30f64.to_radians(),
        (-20f64).to_radians(),
        10f64.to_radians(),
    );
    let rz = DMat3::from_rotation_z(roll);
    let rx = DMat3::from_rotation_x(-pitch);
    let ry = DMat3::from_rotation_y(-yaw);
    let r = ry * rx * rz;
    let cam = Camera::tello();
    let half = 0.12;
    let pts = [(-half, -half), (half, -half), (half, half), (-half, half)];
    for (i, (x, y)) in pts.into_iter().enumerate() {
        let p = r * DVec3::new(x, y, 0.0) + DVec3::new(0.1, -0.05, 2.0);
        let want = cam.project(p).as_vec2();
        assert!(
            close(t.corners[i], want, 1e-3),
            "{i}: {} vs {want}",
            t.corners[i]
        );
    }
    // Positive yaw turns the right edge away: it looks shorter than the left edge.
    let right = t.corners[1].distance(t.corners[2]);
    let left = t.corners[0].distance(t.corners[3]);
    assert!(right < left, "right {right} left {left}");
    assert!(t.visible);
    assert!((t.distance_m - (2.0f64 * 2.0 + 0.01 + 0.0025).sqrt()).abs() < 1e-9);
}

#[test]
fn edges_are_anti_aliased_by_covered_area() {
    // All-white data so the left border edge is a clean white→black step; border starts at
    // x = 360.25, so pixel 360 is 1/4 white.
    let g = BitGrid::filled(GridSize::DEFAULT, true);
    let m = MarkerPlacement::facing(g, 240.0, Vec2::new(480.25, 360.0), 0.0);
    let out = Scene::new().marker(m).render();
    for y in 250..470 {
        assert_eq!(out.image.get_pixel(359, y)[0], 255);
        assert_eq!(out.image.get_pixel(360, y)[0], 64);
        assert_eq!(out.image.get_pixel(361, y)[0], 0);
    }
    assert!(close(
        out.markers[0].corners[0],
        Vec2::new(360.25, 240.0),
        1e-3
    ));
}

#[test]
fn world_pose_places_a_marker_ahead() {
    let g = grid();
    // Camera 1 m up at the origin looking along +y (yaw 90); marker 3 m to the left (+y).
    let scene = Scene::new()
        .camera_pose(CameraPose::new(DVec3::new(0.0, 0.0, 1.0), 90.0))
        .marker(MarkerPlacement::in_world(
            g.clone(),
            0.2,
            DVec3::new(0.0, 3.0, 1.0),
            90.0,
        ))
        .marker(MarkerPlacement::in_world(
            g.clone(),
            0.2,
            DVec3::new(0.0, -3.0, 1.0),
            90.0,
        ))
        .marker(MarkerPlacement::in_world(
            g.clone(),
            0.2,
            DVec3::new(0.0, 3.0, 1.0),
            -90.0,
        ))
        .marker(MarkerPlacement::in_world(
            g,
            0.2,
            DVec3::new(3.0, 3.0, 1.0),
            90.0,
        ));
    let out = scene.render();
    let [ahead, behind, backwards, aside] = &out.markers[..] else {
        panic!("four truths");
    };
    assert!(ahead.visible);
    let side = 921.0 * 0.2 / 3.0;
    assert!(close(
        ahead.corners[0],
        Vec2::new(480.0 - side / 2.0, 360.0 - side / 2.0),
        1e-3
    ));
    assert!(!behind.in_front && !behind.visible);
    assert!(backwards.in_front && !backwards.facing && !backwards.visible);
    assert!(!aside.in_frame && !aside.visible);
    // Only the visible one is drawn: the frame is flat grey except a 61 px marker in the middle.
    let dark = out.image.pixels().filter(|p| p[0] < 100).count();
    assert!(dark > 1000 && dark < (side * side) as usize, "dark {dark}");
}

#[test]
fn corner_pose_is_exact_and_clockwise_checked() {
    let g = grid();
    let quad = [
        Vec2::new(300.0, 200.0),
        Vec2::new(620.0, 240.0),
        Vec2::new(600.0, 520.0),
        Vec2::new(330.0, 500.0),
    ];
    let scene = Scene::new().marker(MarkerPlacement::with_corners(g.clone(), quad));
    let out = scene.render();
    let t = &out.markers[0];
    for (c, q) in t.corners.iter().zip(quad) {
        assert!(close(*c, q, 1e-3));
    }
    assert!(t.visible);
    // Every data cell centre shows that cell's colour.
    for r in 0..10 {
        for c in 0..10 {
            let p = t.cell_center(r, c);
            let v = out.image.get_pixel(p.x as u32, p.y as u32)[0];
            assert_eq!(v, if g.get(r, c) { 255 } else { 0 }, "cell ({r}, {c})");
        }
    }
    let mut mirrored = quad;
    mirrored.swap(1, 3);
    let t = &Scene::new()
        .marker(MarkerPlacement::with_corners(g, mirrored))
        .truths()[0];
    assert!(!t.facing && !t.visible);
}

#[test]
fn rendering_is_deterministic_from_the_seed() {
    let mk = |seed| {
        Scene::new()
            .background(Background::clutter())
            .marker(MarkerPlacement::at_distance(grid(), 0.2, 1.5).angles(20.0, 10.0, 33.0))
            .noise(5.0)
            .blur(0.8)
            .seed(seed)
            .render()
            .image
    };
    assert_eq!(mk(1), mk(1));
    assert_ne!(mk(1), mk(2));
}

#[test]
fn odd_scenes_do_not_panic() {
    let g = grid();
    let scene = Scene::new()
        .marker(MarkerPlacement::at_distance(g.clone(), 0.2, 0.0))
        .marker(MarkerPlacement::at_distance(g.clone(), 0.2, -1.0))
        .marker(MarkerPlacement::at_distance(g.clone(), 0.2, 0.05).angles(80.0, 0.0, 0.0))
        .marker(MarkerPlacement::at_distance(g.clone(), 0.2, 1.0).angles(90.0, 0.0, 0.0))
        .marker(MarkerPlacement::at_distance(g.clone(), 0.2, 1e6))
        .marker(MarkerPlacement::facing(g.clone(), 0.0, Vec2::ZERO, 0.0))
        .marker(MarkerPlacement::with_corners(g.clone(), [Vec2::ZERO; 4]));
    let out = scene.render();
    assert_eq!(out.markers.len(), 7);
    assert!(!out.markers[0].visible && !out.markers[1].visible);
    assert!(!out.markers[6].visible);
    // Straddling the camera plane (the left edge is behind): drawn in part, reported not in
    // front.
    let straddle = Scene::new()
        .marker(MarkerPlacement::at_distance(g.clone(), 0.2, 0.05).angles(80.0, 0.0, 0.0))
        .render();
    assert!(!straddle.markers[0].in_front && !straddle.markers[0].visible);
    assert!(straddle.image.pixels().any(|p| p[0] == 0));
    // A marker straddling the camera plane is drawn in part, not at all behind.
    let tiny = Scene::new()
        .camera(Camera::tello_scaled(8, 6))
        .marker(MarkerPlacement::facing(
            grid(),
            4.0,
            Vec2::new(4.0, 3.0),
            45.0,
        ))
        .render();
    assert_eq!(tiny.image.dimensions(), (8, 6));
}

#[test]
fn paper_sheet_surrounds_the_marker_on_a_darker_table() {
    let g = grid();
    let out = Scene::new()
        .background(Background::paper_on_table())
        .marker(MarkerPlacement::facing(
            g,
            120.0,
            Vec2::new(480.0, 360.0),
            0.0,
        ))
        .render();
    // Quiet zone spans 80 px each side of the border's 60 px half side; the sheet is 10 %
    // wider than the quiet zone (176 px) and √2 taller (249 px).
    let px = |x, y| out.image.get_pixel(x, y)[0];
    assert_eq!(px(480 - 85, 360), 255, "sheet left of the quiet zone");
    assert_eq!(px(480, 360 - 120), 255, "sheet above the quiet zone");
    assert!(px(480 - 95, 360) < 100, "table beyond the sheet's side");
    assert!(px(480, 360 - 130) < 100, "table beyond the sheet's top");
    assert!(px(20, 20) < 100);
}

#[test]
fn nearer_markers_cover_farther_ones() {
    let white = BitGrid::filled(GridSize::DEFAULT, true);
    let black = BitGrid::filled(GridSize::DEFAULT, false);
    // Listed near first: drawing order must follow depth, not the list.
    let out = Scene::new()
        .marker(MarkerPlacement::at_distance(white, 0.2, 1.0).quiet(0))
        .marker(MarkerPlacement::at_distance(black, 0.6, 2.0).quiet(0))
        .render();
    let c = out.image.get_pixel(480, 360)[0];
    assert_eq!(c, 255, "the near white marker's centre shows");
    assert_eq!(
        out.image.get_pixel(480 + 120, 360)[0],
        0,
        "the far black one around it"
    );
}

/// A wide-angle lens: strong barrel distortion with some decentring.
fn fisheye() -> Camera {
    Camera {
        k1: -0.26,
        k2: 0.08,
        p1: 0.0015,
        p2: -0.001,
        k3: 0.0,
        ..Camera::pinhole(960, 720, 700.0, 703.0, 472.0, 366.0)
    }
}

#[test]
fn distorted_render_edges_are_where_the_lens_projects_them() {
    // All-white data: the border's outer left edge is a clean white (quiet zone) → black step.
    let cam = fisheye();
    let m = MarkerPlacement::at_distance(BitGrid::filled(GridSize::DEFAULT, true), 0.36, 1.0)
        .angles(15.0, -10.0, 0.0)
        .offset(-0.3, 0.05);
    let mut scene = Scene::new().camera(cam).marker(m.clone());
    scene.antialias = 16;
    let out = scene.render();
    let t = &out.markers[0];
    assert!(t.visible);
    // The 3-D left edge x = −half of the border, in the camera frame (same rotation as
    // `corners_follow_the_pinhole_model`).
    let r =
        DMat3::from_rotation_y((-15f64).to_radians()) * DMat3::from_rotation_x(10f64.to_radians());
    let centre = DVec3::new(-0.3, 0.05, 1.0);
    let half = 0.18;
    let edge = |s: f64| r * DVec3::new(-half, s, 0.0) + centre;
    // Ground-truth corners are the lens's projection of the 3-D corners.
    let corners3 = [(-half, -half), (half, -half), (half, half), (-half, half)];
    for (c, (x, y)) in t.corners.iter().zip(corners3) {
        let want = cam.project(r * DVec3::new(x, y, 0.0) + centre).as_vec2();
        assert!(close(*c, want, 1e-3), "{c} vs {want}");
    }
    let (mut rows, mut off_pinhole, mut worst) = (0, 0.0f64, 0.0f64);
    let mut measured = Vec::new();
    // Rows crossed by the middle of the edge (away from the corners, within the black border).
    let (y_top, y_bot) = (cam.project(edge(-0.12)).y, cam.project(edge(0.12)).y);
    for y in (y_top.ceil() as u32)..(y_bot.floor() as u32) {
        let yc = y as f64 + 0.5;
        // The edge point projecting to this row's centre, by bisection along the edge.
        let (mut lo, mut hi) = (-0.12, 0.12);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if cam.project(edge(mid)).y < yc {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let want = cam.project(edge(lo));
        // Area left of the edge in this row = white coverage summed over the transition.
        let a = want.x.floor() as u32 - 4;
        let white: f64 = (a..a + 9)
            .map(|x| out.image.get_pixel(x, y)[0] as f64 / 255.0)
            .sum();
        let got = a as f64 + white;
        worst = worst.max((got - want.x).abs());
        off_pinhole = off_pinhole.max((cam.project_pinhole(edge(lo)).x - want.x).abs());
        measured.push(DVec2::new(got, yc));
        rows += 1;
    }
    assert!(rows > 150, "{rows} rows");
    assert!(worst < 0.03, "edge off the lens projection by {worst} px");
    // Not vacuous: the lens moves the edge by pixels and bends it visibly.
    assert!(off_pinhole > 5.0, "{off_pinhole}");
    let (first, last) = (measured[0], measured[measured.len() - 1]);
    let bow = measured
        .iter()
        .map(|p| {
            let d = last - first;
            ((p.x - first.x) * d.y - (p.y - first.y) * d.x).abs() / d.length()
        })
        .fold(0.0, f64::max);
    assert!(bow > 0.8, "the straight edge should bow, by {bow} px");
    // The same scene through a pinhole is today's exact render.
    let plain = Scene::new().marker(m).render();
    assert!(!plain.markers[0].camera.is_distorted());
}

#[test]
fn placements_from_a_pose_round_trip_through_the_truth() {
    let mut checked = 0;
    for (yaw, pitch, roll) in [(0.0, 0.0, 0.0), (30.0, -20.0, 10.0), (-70.0, 45.0, 170.0)] {
        let m = MarkerPlacement::at_distance(grid(), 0.2, 1.5)
            .angles(yaw, pitch, roll)
            .offset(0.2, -0.1);
        let (r, t) = Scene::new().marker(m).truths()[0].marker_pose.unwrap();
        assert!((t - DVec3::new(0.2, -0.1, 1.5)).length() < 1e-12);
        assert!((r.determinant() - 1.0).abs() < 1e-12);
        let again = MarkerPlacement::with_pose(grid(), 0.2, r, t);
        let (r2, t2) = Scene::new().marker(again).truths()[0].marker_pose.unwrap();
        assert!((r2 - r).abs_diff_eq(DMat3::ZERO, 1e-12) && t2.distance(t) < 1e-12);
        checked += 1;
    }
    assert_eq!(checked, 3);
}

#[test]
fn distorted_background_follows_the_same_lens() {
    // An ideal background: black left of x = 300, white right of it.
    let (w, h) = (960u32, 720u32);
    let bg = GrayImage::from_fn(w, h, |x, _| image::Luma([if x < 300 { 0 } else { 255 }]));
    let cam = fisheye();
    let out = Scene::new()
        .camera(cam)
        .background(Background::Image(std::sync::Arc::new(bg)))
        .render();
    let mut rows = 0;
    let mut moved = 0.0f64;
    for y in (40..680).step_by(20) {
        let v = |x: u32| out.image.get_pixel(x, y)[0] as f64;
        let x = (1..w - 1)
            .find(|&x| v(x) >= 127.5)
            .expect("an edge in every row");
        // Sub-pixel crossing between the centres of pixels x−1 and x.
        let f = (127.5 - v(x - 1)) / (v(x) - v(x - 1));
        let obs = DVec2::new(x as f64 - 0.5 + f, y as f64 + 0.5);
        let ideal = cam.undistort(obs);
        assert!((ideal.x - 300.0).abs() < 0.3, "row {y}: ideal {ideal}");
        moved = moved.max((obs.x - 300.0).abs());
        rows += 1;
    }
    assert_eq!(rows, 32);
    assert!(moved > 10.0, "{moved}");
}

#[test]
fn corner_placements_keep_their_corners_through_a_lens() {
    let quad = [
        Vec2::new(100.0, 80.0),
        Vec2::new(420.0, 120.0),
        Vec2::new(400.0, 420.0),
        Vec2::new(130.0, 400.0),
    ];
    let t = &Scene::new()
        .camera(fisheye())
        .marker(MarkerPlacement::with_corners(grid(), quad))
        .truths()[0];
    for (c, q) in t.corners.iter().zip(quad) {
        assert!(close(*c, q, 1e-3), "{c} vs {q}");
    }
    assert!(t.visible);
    assert!(close(t.border_point(1.0, 1.0), quad[2], 1e-3));
}

#[test]
fn lighting_extremes_bound_the_luma() {
    let base = Scene::new()
        .background(Background::clutter())
        .marker(MarkerPlacement::at_distance(grid(), 0.2, 1.0))
        .noise(0.0);
    let dark = base.clone().lighting(Lighting::dark()).render().image;
    assert!(dark.pixels().all(|p| p[0] <= 60));
    assert!(dark.pixels().any(|p| p[0] >= 59));
    let bright = base.clone().lighting(Lighting::bright()).render().image;
    assert!(bright.pixels().all(|p| p[0] >= 200));
    let grad = base.lighting(Lighting::strong_gradient()).render();
    let t = &grad.markers[0];
    // The marker's white cells are dimmer on its left than on its right.
    let (l, r) = (t.border_point(0.02, 0.5), t.border_point(0.98, 0.5));
    let quiet = |p: Vec2, dx: f32| grad.image.get_pixel((p.x + dx) as u32, p.y as u32)[0];
    assert!(quiet(l, -5.0) + 20 < quiet(r, 5.0));
}

#[test]
fn a_frame_drawn_on_its_backdrop_is_the_whole_render_pixel_for_pixel() {
    let g = grid();
    let near = || MarkerPlacement::at_distance(g.clone(), 0.2, 0.8).angles(25.0, -10.0, 33.0);
    let far = || MarkerPlacement::at_distance(g.clone(), 0.15, 2.0).angles(-30.0, 5.0, 0.0);
    let at_edge = || MarkerPlacement::facing(g.clone(), 300.0, Vec2::new(40.0, 700.0), 12.0);
    let straddling = || MarkerPlacement::at_distance(g.clone(), 0.2, 0.05).angles(80.0, 0.0, 0.0);
    let lit = Lighting::levels(30.0, 220.0).with_gradient(0.4 / 480.0, -0.2 / 360.0);
    let room = Background::clutter().prerendered(960, 720, 3);
    let scenes = [
        Scene::new().marker(near()),
        Scene::new()
            .background(room.clone())
            .marker(near())
            .marker(far()),
        Scene::new()
            .background(Background::paper_on_table())
            .marker(far())
            .blur(1.3)
            .seed(9),
        Scene::new()
            .background(Background::clutter())
            .marker(at_edge())
            .lighting(lit)
            .blur(0.7),
        Scene::new().marker(straddling()),
        Scene::new().background(room).lighting(lit),
        Scene::new()
            .camera(fisheye())
            .background(Background::clutter())
            .marker(near()),
    ];
    let mut checked = 0;
    for (i, scene) in scenes.iter().enumerate() {
        let backdrop = scene
            .backdrop()
            .expect("no noise, no realism: drawn in parts");
        assert!(backdrop.fits(scene));
        let (whole, parts) = (scene.render(), scene.render_on(&backdrop));
        let differ = whole
            .image
            .iter()
            .zip(parts.image.iter())
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(differ, 0, "scene {i}: {differ} pixels differ");
        assert_eq!(whole.markers, parts.markers, "scene {i}");
        checked += 1;
    }
    assert_eq!(checked, scenes.len());
    // The marker moved: the same backdrop still fits, and the frame follows the marker.
    let moved = Scene::new().marker(near().angles(10.0, -10.0, 33.0));
    let backdrop = scenes[0].backdrop().unwrap();
    assert!(backdrop.fits(&moved));
    assert_eq!(moved.render_on(&backdrop).image, moved.render().image);
    assert_ne!(moved.render_on(&backdrop).image, scenes[0].render().image);
    // Noise and the realistic camera cover the whole frame anew: no backdrop, and a backdrop
    // made for another scene is ignored rather than drawn on.
    let noisy = Scene::new().marker(near()).noise(2.0).seed(4);
    assert!(noisy.backdrop().is_none() && !backdrop.fits(&noisy));
    assert_eq!(noisy.render_on(&backdrop).image, noisy.render().image);
    assert!(Scene::new().realistic_tello().backdrop().is_none());
    let other = Scene::new().background(Background::Flat(90)).marker(near());
    assert!(!backdrop.fits(&other));
    assert_eq!(other.render_on(&backdrop).image, other.render().image);
}
