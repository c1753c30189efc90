"""Patterns, the recognizer on noisy and rotated bits, markers rendered from bits."""

import numpy as np
import pytest

import hopdrone

RULES = ["hebbian", "storkey", "pinv", "dense"]


def noisy(bits, flips, quarter_turns, rng):
    b = bits.copy().ravel()
    b[rng.choice(b.size, flips, replace=False)] ^= 1
    # np.rot90 with k < 0 turns clockwise: the pattern read turned by quarter_turns.
    return np.rot90(b.reshape(bits.shape), -quarter_turns)


@pytest.mark.parametrize("rule", RULES)
def test_noisy_rotated_bits_are_recognised_and_never_mistaken(rule):
    rng = np.random.default_rng(11)
    patterns = hopdrone.Patterns.builtin()
    rec = hopdrone.Recognizer(patterns, rule=rule)
    assert rec.rule == rule
    radius = rec.radius
    assert radius > 15
    right = wrong = rejected = 0
    for trial in range(200):
        i = int(rng.integers(len(patterns)))
        name, bits = patterns[i]
        flips = int(rng.integers(0, 16))  # within the radius: the nearest codeword is the truth
        k = int(rng.integers(4))
        got = rec.recognize(noisy(bits, flips, k, rng))
        if got is None:
            rejected += 1
        elif got == (name, 90 * k, flips):
            right += 1
        else:
            wrong += 1
    assert (right, wrong, rejected) == (200, 0, 0)
    # Beyond the radius: rejected or right, never another pattern.
    far_wrong = far_seen = 0
    for trial in range(100):
        name, bits = patterns[int(rng.integers(len(patterns)))]
        got = rec.recognize(noisy(bits, radius + 5, int(rng.integers(4)), rng))
        if got is not None:
            far_seen += 1
            far_wrong += got[0] != name
    assert far_wrong == 0
    # Random cells are no pattern.
    accepted = sum(rec.recognize(rng.integers(0, 2, (10, 10))) is not None for _ in range(200))
    assert accepted == 0
    assert rec.why_rejected(rng.integers(0, 2, (10, 10)))


def test_detections_and_bools_are_recognised():
    patterns = hopdrone.Patterns.builtin()
    rec = hopdrone.Recognizer(patterns, rule="dense")
    seen = 0
    for i in range(len(patterns)):
        name, bits = patterns[i]
        frame = np.full((240, 320), 255, np.uint8)
        m = hopdrone.render_marker(np.rot90(bits, -1), cell_px=6)  # printed turned 90° clockwise
        frame[40 : 40 + m.shape[0], 60 : 60 + m.shape[1]] = m
        (d,) = hopdrone.Detector().detect(frame)
        assert rec.recognize(d) == (name, 90, 0)
        assert rec.recognize(bits.astype(bool)) == (name, 0, 0)
        seen += 1
    assert seen == 10


def test_generate_save_load_and_sequence(tmp_path):
    p = hopdrone.Patterns.generate(6, grid=(8, 8), seed=3)
    assert len(p) == 6 and p.grid == (8, 8) and p.names == [f"p{i}" for i in range(6)]
    names = []
    for name, bits in p:
        assert bits.dtype == np.uint8 and bits.shape == (8, 8) and set(np.unique(bits)) <= {0, 1}
        names.append(name)
    assert names == p.names and p[-1][0] == "p5" and p.index("p2") == 2 and p.index("x") is None
    with pytest.raises(IndexError):
        p[6]
    # The same seed gives the same set; another seed another.
    assert hopdrone.Patterns.generate(6, grid="8x8", seed=3) == p
    assert hopdrone.Patterns.generate(6, grid=(8, 8), seed=4) != p
    f = tmp_path / "set.toml"
    p.save(f)
    q = hopdrone.Patterns.load(f)
    assert q == p and q.to_toml() == p.to_toml()
    # The CLI's default: 10x10.
    assert hopdrone.Patterns.generate(3).grid == (10, 10)
    r = hopdrone.Patterns.from_bits([("a", p[0][1]), ("b", p[1][1])])
    assert r.names == ["a", "b"]
    np.testing.assert_array_equal(r[1][1], p[1][1])


def test_render_marker_layout():
    bits = np.zeros((4, 6), np.uint8)
    bits[0, 0] = 1
    m = hopdrone.render_marker(bits, cell_px=3, quiet_cells=1)
    # (6 + 2 + 2) x (4 + 2 + 2) cells of 3 px.
    assert m.shape == (8 * 3, 10 * 3)
    assert (m[:3, :] == 255).all() and (m[:, :3] == 255).all()  # quiet zone
    assert (m[3:6, 3:27] == 0).all()  # top border row
    assert (m[6:9, 6:9] == 255).all()  # data cell (0, 0), white
    assert (m[6:9, 9:12] == 0).all()  # data cell (0, 1), black
    assert hopdrone.render_marker(bits).shape == ((4 + 2 + 4) * 10, (6 + 2 + 4) * 10)
