#!/usr/bin/env python3
"""Writes the sample terrains in terrains/ that come from formulas, deterministically.

  rough_16bit.png   256 x 256, 16-bit grayscale: a rubble-like field of overlapping bumps,
                    a gentle ridge and a flat square in the middle (the start zone).
                    Gray level g maps to height g / 65535 * 0.08 m (height_range [0, 0.08]).
  rough_16bit.png.yaml  its terrain.heightmap stage (resolution, height range), read by
                    `gaitlab terrain info` beside the image, the way `terrain convert` writes one.
  steps.asc         ESRI ASCII grid, 80 x 60 cells of 5 cm: three 2 cm steps up along +x,
                    with a NODATA hole.

Only the standard library: the PNG is written with zlib and struct, so the bytes depend on
nothing but this script (zlib's output is stable for a fixed level).
Usage: tools/make_sample_terrains.py [OUTPUT_DIR]   (default: terrains/)
"""
import os
import struct
import sys
import zlib


def rough_height(x, y, n):
    """Height in [0, 1] at pixel (x, y) of an n x n field; row 0 is the north edge."""
    u, v = x / (n - 1), y / (n - 1)
    h = 0.5
    # Bumps on a jittered lattice: fixed pseudo-random offsets from integer hashing.
    for i in range(8):
        for j in range(8):
            seed = (i * 73856093) ^ (j * 19349663)
            cx = (i + 0.5 + ((seed % 1000) / 1000.0 - 0.5) * 0.6) / 8
            cy = (j + 0.5 + (((seed // 1000) % 1000) / 1000.0 - 0.5) * 0.6) / 8
            amp = (((seed // 1000000) % 1000) / 1000.0 - 0.5) * 0.8
            r2 = ((u - cx) ** 2 + (v - cy) ** 2) / (0.06 ** 2)
            if r2 < 1:
                h += amp * (1 - r2) ** 3
    h += 0.1 * (u - 0.5)  # a gentle ridge
    if abs(u - 0.5) < 0.08 and abs(v - 0.5) < 0.08:
        h = 0.5  # the flat start zone
    return min(1.0, max(0.0, h))


def png_16bit_gray(width, height, pixel):
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    raw = bytearray()
    for y in range(height):
        raw.append(0)  # filter: none
        for x in range(width):
            raw += struct.pack(">H", pixel(x, y))
    header = struct.pack(">IIBBBBB", width, height, 16, 0, 0, 0, 0)  # 16-bit grayscale
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(bytes(raw), 9)) +
            chunk(b"IEND", b""))


def steps_asc():
    ncols, nrows, cell = 80, 60, 0.05
    lines = [f"ncols {ncols}", f"nrows {nrows}", "xllcorner 0", "yllcorner 0", f"cellsize {cell}",
             "NODATA_value -9999"]
    for r in range(nrows):
        row = []
        for c in range(ncols):
            if 28 <= r < 32 and 10 <= c < 14:
                row.append("-9999")  # a hole in the survey
            else:
                row.append(f"{0.02 * min(3, max(0, (c - 20) // 15)):.3f}")
        lines.append(" ".join(row))
    return "\n".join(lines) + "\n"


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "terrains")
    n = 256
    with open(os.path.join(out, "rough_16bit.png"), "wb") as f:
        f.write(png_16bit_gray(n, n, lambda x, y: int(round(rough_height(x, y, n) * 65535))))
    with open(os.path.join(out, "rough_16bit.png.yaml"), "w") as f:
        f.write("# terrain.heightmap stage for rough_16bit.png (tools/make_sample_terrains.py)\n"
                "type: terrain.heightmap\nparams:\n  file: rough_16bit.png\n"
                "  resolution: 0.02\n  height_range: [0, 0.08]  # black..white\n")
    with open(os.path.join(out, "steps.asc"), "w") as f:
        f.write(steps_asc())


if __name__ == "__main__":
    main()
