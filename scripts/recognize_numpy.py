#!/usr/bin/env python3
"""One recognition in numpy, the same computation as hopdrone's Hebbian recogniser
(src/hopfield/recognize.rs), to put `cargo bench --bench hopfield` (recognize_one/hebbian)
beside a peer measured in the same run. Run by scripts/bench-recognition.sh in a throwaway venv.

One recognition of a 10x10 read against the 10 built-in patterns:
1. Hamming distance to the 40 codewords (each pattern in its 4 rotations): the nearest one,
   unique, within the radius (min distance / 2 + 1);
2. the read turned back by that rotation, Hebbian recall: field h = P^T (P x) - K x (zero
   diagonal), sign with ties to +1, synchronous, at most 5 passes, until nothing changes;
3. known when recall ends on that pattern.
The reads are the patterns in random rotations with 10 random cells flipped, as in the Rust
benchmark. Prints the median microseconds per recognition over several repeats."""
import sys
import time
import tomllib

import numpy as np

with open(sys.argv[1], "rb") as f:
    spec = tomllib.load(f)
rows, cols = (int(x) for x in spec["size"].split("x"))
P = np.array([[c == "1" for c in p["bits"].replace(" ", "")] for p in spec["pattern"]])
K, N = P.shape
S = np.where(P, 1, -1).astype(np.int32)  # +-1 patterns, K x N


def rot(bits, k):
    return np.rot90(bits.reshape(rows, cols), k).reshape(-1)


codewords = np.array([rot(P[i], r) for r in range(4) for i in range(K)])  # (4K) x N
perms = [rot(np.arange(N), -r) for r in range(4)]  # turns a rotation-r read back
dmin = min(int((codewords[a] != codewords[b]).sum())
           for a in range(len(codewords)) for b in range(a + 1, len(codewords)))
radius = dmin // 2 + 1


def recognize(read):
    d = (codewords != read).sum(axis=1)
    j = int(d.argmin())
    if d[j] > radius or (d == d[j]).sum() > 1:
        return None
    rotation, index = divmod(j, K)
    x = np.where(read[perms[rotation]], 1, -1).astype(np.int32)
    for _ in range(5):
        h = S.T @ (S @ x) - K * x
        nxt = np.where(h >= 0, 1, -1).astype(np.int32)
        if np.array_equal(nxt, x):
            break
        x = nxt
    return (index, rotation) if np.array_equal(x, S[index]) else None


rng = np.random.default_rng(1)
reads, truth = [], []
for i in range(64):
    r = i % 4
    b = rot(P[i % K], r).copy()
    b[rng.choice(N, 10, replace=False)] ^= True
    reads.append(b)
    truth.append((i % K, r))
right = sum(recognize(b) == t for b, t in zip(reads, truth))
assert right == len(reads), f"numpy recognised {right} of {len(reads)}"

per = []
for _ in range(15):
    t = time.perf_counter()
    for b in reads:
        recognize(b)
    per.append((time.perf_counter() - t) / len(reads) * 1e6)
per.sort()
print(f"numpy {np.__version__}: {per[len(per) // 2]:.2f} us per recognition "
      f"(median of 15 x {len(reads)}; all {right} reads recognised, radius {radius})")
