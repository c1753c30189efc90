#!/usr/bin/env python3
"""Checks that the Python package's build resolves hopdrone's dependencies with the same
features as `cargo test --release` at the repository's root, so that maturin reuses the test
build of hopdrone instead of compiling it again (minutes of CI on two cores).

Feature unification differs between the two builds in two ways: hopdrone's dev-dependencies
turn on features in its normal dependencies during `cargo test`, and numpy (through ndarray)
turns on others in the package's build. Each side's Cargo.toml names the other's; this script
says what to add when a dependency change breaks the parity. Run from anywhere:

    python3 python/check_features.py          # prints the differences, exits 1 if any
"""

import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def features(package, edges):
    out = subprocess.run(
        ["cargo", "tree", "-p", package, "-e", edges, "-f", "{p}|{f}", "--prefix", "none"],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    found = {}
    for line in out.splitlines():
        line = line.replace(" (*)", "").strip()
        if "|" not in line:
            continue
        pkg, feats = line.split("|", 1)
        pkg = pkg.strip()
        if pkg.startswith("hopdrone"):
            continue
        found.setdefault(pkg, set()).update(f for f in feats.strip().split(",") if f)
    return found


def main():
    test = features("hopdrone", "normal,build,dev")
    package = features("hopdrone-python", "normal,build")
    shared = sorted(set(test) & set(package))
    diffs = 0
    for pkg in shared:
        only_test = test[pkg] - package[pkg]
        only_pkg = package[pkg] - test[pkg]
        if only_test or only_pkg:
            diffs += 1
            print(f"{pkg}:")
            if only_test:
                print(f"  on in `cargo test` only: {', '.join(sorted(only_test))} (add to python/Cargo.toml)")
            if only_pkg:
                print(f"  on in the package only: {', '.join(sorted(only_pkg))} (add to the root's dev-dependencies)")
    if diffs:
        print(f"{diffs} shared dependencies differ in features: maturin will compile hopdrone again")
        return 1
    print(f"features agree on all {len(shared)} shared dependencies: maturin reuses the test build of hopdrone")
    return 0


if __name__ == "__main__":
    sys.exit(main())
