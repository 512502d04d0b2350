#!/usr/bin/env python3
"""Writes terrains/rubble_field.pcd: a synthetic survey of a rubble field, deterministically.

A 3 x 3 m patch of gently sloping ground at survey coordinates (UTM-like: x ~ 512000 m,
y ~ 5400000 m, z ~ 300 m, stored as float64 so nothing is lost before gaitlab recentres it),
strewn with 40 rubble blocks 2-8 cm high, 3 tufts of "vegetation" (sparse points up to
40 cm, for ground extraction to remove) and a few stray outliers. 45,000 points, binary PCD.
Python's random with a fixed seed is the same Mersenne Twister on every platform.
Usage: tools/make_sample_cloud.py [OUTPUT]   (default: terrains/rubble_field.pcd)
"""
import os
import random
import struct
import sys

X0, Y0, Z0 = 512000.0, 5400000.0, 300.0


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "terrains",
                                                             "rubble_field.pcd")
    rng = random.Random(20261214)
    blocks = [(rng.uniform(0.1, 2.9), rng.uniform(0.1, 2.9), rng.uniform(0.06, 0.2), rng.uniform(0.06, 0.2),
               rng.uniform(0.02, 0.08)) for _ in range(40)]
    blocks = [b for b in blocks if not (1.2 < b[0] < 1.8 and 1.2 < b[1] < 1.8)]  # clear start zone

    def ground(x, y):
        z = 0.02 * x + 0.01 * y
        for (bx, by, w, d, h) in blocks:
            if abs(x - bx) < w / 2 and abs(y - by) < d / 2:
                z = max(z, 0.02 * bx + 0.01 * by + h)
        return z

    points = []
    for _ in range(42000):
        x, y = rng.uniform(0, 3), rng.uniform(0, 3)
        points.append((x, y, ground(x, y) + rng.gauss(0, 0.002)))
    for (tx, ty) in [(0.5, 2.4), (2.5, 0.6), (2.2, 2.5)]:
        for _ in range(900):
            x, y = tx + rng.gauss(0, 0.05), ty + rng.gauss(0, 0.05)
            points.append((x, y, ground(x, y) + rng.uniform(0.05, 0.4)))
    for _ in range(300):
        x, y = rng.uniform(0, 3), rng.uniform(0, 3)
        points.append((x, y, ground(x, y) + rng.choice([-1, 1]) * rng.uniform(0.1, 0.5)))
    header = (
        "# .PCD v0.7 - synthetic rubble field made by tools/make_sample_cloud.py\n"
        "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\n"
        f"WIDTH {len(points)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(points)}\nDATA binary\n")
    with open(out, "wb") as f:
        f.write(header.encode())
        for (x, y, z) in points:
            f.write(struct.pack("<ddd", X0 + x, Y0 + y, Z0 + z))


if __name__ == "__main__":
    main()
