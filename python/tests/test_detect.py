"""The detector from Python: the same detections as `hopdrone detect --json` on the real
photos, grey and BGR input, arrays read in place, poses."""

import json

import numpy as np
import pytest

import hopdrone
from conftest import PHOTOS, photo_groups, run_cli


def cli_detections(grid, paths, *extra):
    out = run_cli("detect", "--json", "--grid", grid, *extra, *paths)
    frames = [json.loads(line) for line in out.splitlines() if line.strip()]
    assert len(frames) == len(paths)
    return {f["source"]: f["detections"] for f in frames}


def assert_same(py_dets, cli_dets, where):
    assert len(py_dets) == len(cli_dets), f"{where}: {len(py_dets)} detections, the CLI found {len(cli_dets)}"
    for d, c in zip(py_dets, cli_dets):
        assert d.corners.dtype == np.float32 and d.corners.shape == (4, 2)
        # serde_json writes each f32 so that it reads back exactly.
        np.testing.assert_array_equal(d.corners, np.array(c["corners"], dtype=np.float32), err_msg=where)
        assert d.bits.dtype == np.uint8 and d.bits.shape == (c["rows"], c["cols"])
        assert "".join(str(b) for b in d.bits.ravel()) == c["bits"], where
        assert d.bit_string == c["bits"]
        assert np.float32(d.margin) == np.float32(c["margin"]), where


def test_real_photos_give_the_clis_detections():
    groups = photo_groups()
    photos = detections = 0
    for grid, paths in groups.items():
        cli = cli_detections(grid, paths)
        det = hopdrone.Detector(grid=grid)
        for p in paths:
            img = hopdrone.read_image(p)
            assert img.dtype == np.uint8 and img.ndim == 2
            assert hopdrone.Detector.reads_in_place(img)
            found = det.detect(img)
            assert_same(found, cli[str(p)], str(p))
            photos += 1
            detections += len(found)
    assert photos == 25
    # Most photos hold a marker of their grid; the count is the CLI's, compared one by one above.
    assert detections >= 20, detections


def test_bgr_and_strided_input_give_the_grey_detections():
    grid, paths = "6x6", photo_groups()["6x6"][:8]
    det = hopdrone.Detector(grid=grid)
    compared = 0
    for p in paths:
        grey = hopdrone.read_image(p)
        want = det.detect(grey)
        # The same grey in three channels: OpenCV's weights sum to one, so each pixel is itself.
        bgr = np.ascontiguousarray(np.stack([grey, grey, grey], axis=-1))
        assert not hopdrone.Detector.reads_in_place(bgr)
        got = det.detect(bgr)
        # A strided view of a larger array is copied first, and reads the same.
        wide = np.zeros((grey.shape[0], grey.shape[1] * 2), np.uint8)
        wide[:, ::2] = grey
        view = wide[:, ::2]
        assert not view.flags.c_contiguous and not hopdrone.Detector.reads_in_place(view)
        strided = det.detect(view)
        for other in (got, strided):
            assert len(other) == len(want)
            for a, b in zip(other, want):
                np.testing.assert_array_equal(a.corners, b.corners)
                np.testing.assert_array_equal(a.bits, b.bits)
                compared += 1
    assert compared >= 10, compared


def opencv_grey(bgr):
    """cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY) without OpenCV: BT.601 in 14-bit fixed point."""
    b, g, r = (bgr[..., i].astype(np.uint32) for i in range(3))
    return ((b * 1868 + g * 9617 + r * 4899 + 8192) >> 14).astype(np.uint8)


def test_bgr_input_reads_as_opencvs_grey():
    # What cv2.cvtColor gives for pure blue, green, red, white, black and mid grey.
    px = np.array([[[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 255], [0, 0, 0], [128, 128, 128]]], np.uint8)
    np.testing.assert_array_equal(opencv_grey(px), [[29, 150, 76, 255, 0, 128]])
    # A colour photo detects as its OpenCV grey, corner for corner.
    det = hopdrone.Detector(grid=(6, 6))
    compared = 0
    for p in photo_groups()["6x6"][:10]:
        bgr = hopdrone.read_image(p, color=True)
        assert bgr.shape[2] == 3 and bgr.dtype == np.uint8
        a, b = det.detect(bgr), det.detect(opencv_grey(bgr))
        assert len(a) == len(b)
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x.corners, y.corners)
            np.testing.assert_array_equal(x.bits, y.bits)
            compared += 1
    assert compared >= 5, compared


def test_a_rendered_marker_is_found_with_its_exact_corners():
    patterns = hopdrone.Patterns.builtin()
    found = 0
    for i in range(len(patterns)):
        name, bits = patterns[i]
        m = hopdrone.render_marker(bits, cell_px=8)
        # 10 data cells + border, quiet zone of 2 cells each side: (10 + 2 + 4) * 8 px.
        assert m.shape == (128, 128) and m.dtype == np.uint8
        assert set(np.unique(m)) == {0, 255}
        frame = np.full((300, 400), 255, np.uint8)
        frame[50:178, 100:228] = m
        dets = hopdrone.Detector().detect(frame)
        assert len(dets) == 1
        d = dets[0]
        # The border's outer edge: 2 quiet cells in from the image's corner.
        np.testing.assert_allclose(d.corners, [[116, 66], [212, 66], [212, 162], [116, 162]], atol=0.05)
        np.testing.assert_array_equal(d.bits, bits)
        assert d.margin > 0.9 and d.contrast > 0.9 and d.pose is None
        found += 1
    assert found == 10


def test_pose_is_the_clis_on_real_photos(tmp_path):
    paths = [PHOTOS / "tello" / n for n in ("1901.png", "4205.png", "5839.png", "6494.png")]
    cli = cli_detections("6x6", paths, "--marker-size", "0.1")
    det = hopdrone.Detector(grid=(6, 6), marker_size=0.1, camera=hopdrone.Camera.tello())
    poses = 0
    for p in paths:
        found = det.detect(hopdrone.read_image(p))
        assert len(found) == len(cli[str(p)])
        for d, c in zip(found, cli[str(p)]):
            if c["pose"] is None:
                assert d.pose is None
                continue
            # The CLI rounds to 1e-6.
            np.testing.assert_allclose(d.pose.t, c["pose"]["t"], atol=2e-6)
            np.testing.assert_allclose(d.pose.R.ravel(), c["pose"]["R"], atol=2e-6)
            assert abs(d.pose.distance - c["pose"]["distance"]) < 2e-6
            assert abs(d.pose.reproj_px - c["pose"]["reproj_px"]) < 2e-6
            assert abs(d.pose.ambiguity - c["pose"]["ambiguity"]) < 2e-6
            poses += 1
    assert poses >= 3, poses


def test_pose_of_a_marker_at_a_known_place():
    # A pinhole camera (fx = fy = 600) and a fronto-parallel marker whose border is 120 px:
    # a 0.12 m marker is then 0.6 m away, its centre (dx, dy) px off the principal point.
    cam = hopdrone.Camera(600, 600, 320, 240, width=640, height=480)
    bits = hopdrone.Patterns.builtin()[3][1]
    m = hopdrone.render_marker(bits, cell_px=10)  # border 120 px, quiet zone 20 px each side
    checked = 0
    for (x0, y0) in [(140, 80), (260, 140), (300, 200)]:
        frame = np.full((480, 640), 255, np.uint8)
        frame[y0 : y0 + 160, x0 : x0 + 160] = m
        cx, cy = x0 + 80, y0 + 80  # the marker's centre, in the crate's pixel convention
        det = hopdrone.Detector(marker_size=0.12, camera=cam)
        (d,) = det.detect(frame)
        p = d.pose
        assert p is not None and p.t.shape == (3,) and p.R.shape == (3, 3)
        np.testing.assert_allclose(p.t, [(cx - 320) / 600 * 0.6, (cy - 240) / 600 * 0.6, 0.6], atol=2e-3)
        assert abs(p.distance - np.linalg.norm(p.t)) < 1e-9
        # Facing the camera: R is a rotation whose marker normal points along the optical axis.
        np.testing.assert_allclose(p.R @ p.R.T, np.eye(3), atol=1e-9)
        assert abs(abs(p.R[2, 2]) - 1) < 0.02
        assert p.reproj_px < 0.1
        checked += 1
    assert checked == 3


def test_config_dict_and_file(tmp_path):
    d = hopdrone.Detector(config={"grid": "6x6", "decimate": 1, "min_margin": 0.3})
    assert d.grid == (6, 6) and d.config["decimate"] == 1 and d.config["min_margin"] == pytest.approx(0.3)
    # grid= and decimate= override the config, as --grid and --decimate do.
    d = hopdrone.Detector(grid=(5, 5), decimate=2, config={"grid": {"rows": 6, "cols": 6}})
    assert d.grid == (5, 5) and d.config["decimate"] == 2
    # Every key round-trips, from a dict and from a TOML file.
    full = hopdrone.Detector().config
    assert len(full) >= 25
    assert hopdrone.Detector(config=full).config == full
    f = tmp_path / "det.toml"
    f.write_text('min_contrast = 30.0\n[grid]\nrows = 7\ncols = 7\n')
    d = hopdrone.Detector(config=f)
    assert d.grid == (7, 7) and d.config["min_contrast"] == 30.0
    assert hopdrone.Detector(config=str(f)).grid == (7, 7)


def test_detect_releases_the_gil():
    import threading
    import time

    # Noise: many candidates, so one call takes long enough (hundreds of ms) to watch.
    img = np.random.default_rng(0).integers(0, 256, (2400, 3200), dtype=np.uint8)
    det = hopdrone.Detector(decimate=1)
    stamps, done = [], threading.Event()

    def spin():
        while not done.is_set():
            stamps.append(time.perf_counter())

    t = threading.Thread(target=spin)
    t.start()
    try:
        start = time.perf_counter()
        det.detect(img)
        end = time.perf_counter()
    finally:
        done.set()
        t.join()
    inside = [s for s in stamps if start < s < end]
    # With the GIL held for the call, the other thread could not run at all inside it.
    assert len(inside) > 1000, (len(inside), end - start)
    gaps = np.diff([start, *inside, end])
    assert gaps.max() < 0.5 * (end - start), (gaps.max(), end - start)
