#!/usr/bin/env python3
"""Writes the fuzz targets' seed inputs, tests/fuzz/corpus/<target>/, deterministically.

Each terrain seed is one small valid file with the target's leading type byte (see
tests/fuzz/fuzz_targets.hpp): heightmap 0 .png, 1 .pgm, 2 .asc, 3 .csv; cloud 0 .pcd,
1 .ply; octomap 0 .bt, 1 .ot. The config seeds are the repository's own configs and studies;
the urdf seeds the sample robots and two of the import tests' robots (type byte 0: no
overlay, 1: the inertia repair), so tools/make_sample_robots.py runs first.
Usage: tools/make_fuzz_seeds.py
"""
import os
import re
import shutil
import struct
import zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
CORPUS = os.path.join(ROOT, "tests", "fuzz", "corpus")


def put(target, name, type_byte, data):
    folder = os.path.join(CORPUS, target)
    os.makedirs(folder, exist_ok=True)
    prefix = b"" if type_byte is None else bytes([type_byte])
    with open(os.path.join(folder, name), "wb") as f:
        f.write(prefix + data)


def heights(nx, ny):
    return [[(ix * 7 + iy * 13) % 17 for ix in range(nx)] for iy in range(ny)]


def png16(grid):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    raw = b"".join(b"\0" + b"".join(struct.pack(">H", v * 1000) for v in row) for row in grid)
    ihdr = struct.pack(">IIBBBBB", len(grid[0]), len(grid), 16, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def octree_bt(nodes_per_side=4):
    """A .bt tree: a chain of single inner children down to a 4 x 4 x 4 voxel block whose
    bottom layer is occupied and the rest free."""
    depth = 16
    block_depth = depth - 2  # a node at depth 14 spans 4 x 4 x 4 leaves
    out = bytearray()
    count = 1
    for _ in range(block_depth):
        out += bytes([0x03, 0x00])  # child 0 is an inner node
        count += 1

    def encode(level, z0):
        # A node at `level` covering voxels z0 .. z0 + 2**(depth - level) - 1 in z.
        nonlocal count
        bits = [0, 0]
        children = []
        for child in range(8):
            cz = z0 + ((child >> 2) & 1) * 2 ** (depth - level - 1)
            if level + 1 == depth:
                state = 2 if cz == 0 else 1  # bits (2i, 2i+1): (0, 1) occupied, (1, 0) free
            else:
                state = 3
                children.append(cz)
            bits[child // 4] |= state << (2 * (child % 4))
            count += 1
        out.extend(bytes(bits))
        for cz in children:
            encode(level + 1, cz)

    encode(block_depth, 0)
    header = ("# Octomap OcTree binary file\nid OcTree\nsize %d\nres 0.1\ndata\n" % count).encode()
    return header + bytes(out)


def main():
    shutil.rmtree(CORPUS, ignore_errors=True)
    g = heights(8, 6)
    put("heightmap", "rough.png", 0, png16(g))
    pgm = b"P5\n8 6\n65535\n" + b"".join(struct.pack(">H", v * 1000) for row in g for v in row)
    put("heightmap", "rough.pgm", 1, pgm)
    asc = "ncols 8\nnrows 6\nxllcorner 0\nyllcorner 0\ncellsize 0.05\nNODATA_value -9999\n"
    asc += "\n".join(" ".join("-9999" if (ix, iy) == (2, 3) else str(v / 100) for ix, v in enumerate(row))
                     for iy, row in enumerate(g)) + "\n"
    put("heightmap", "steps.asc", 2, asc.encode())
    put("heightmap", "grid.csv", 3, ("\n".join(",".join(str(v / 100) for v in row) for row in g) + "\n").encode())

    pts = [(ix * 0.02, iy * 0.02, ((ix + iy) % 5) * 0.01) for iy in range(5) for ix in range(5)]
    head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH %d\nHEIGHT 1\n" \
           "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA " % (len(pts), len(pts))
    put("cloud", "ascii.pcd", 0, (head + "ascii\n" + "".join("%g %g %g\n" % p for p in pts)).encode())
    put("cloud", "binary.pcd", 0, (head + "binary\n").encode() + b"".join(struct.pack("<fff", *p) for p in pts))
    ply = "ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
    put("cloud", "ascii.ply", 1, (ply % ("ascii", len(pts))).encode() + "".join("%g %g %g\n" % p for p in pts).encode())
    put("cloud", "binary.ply", 1,
        (ply % ("binary_little_endian", len(pts))).encode() + b"".join(struct.pack("<fff", *p) for p in pts))

    put("octomap", "block.bt", 0, octree_bt())
    # .ot: the same chain to a node at depth 15 whose 8 leaf children are its 2 x 2 x 2
    # voxels: the lower four occupied (log-odds 2), the upper four free (-2).
    body = bytearray()
    for _ in range(15):
        body += struct.pack("<f", 2.0) + bytes([0x01])
    body += struct.pack("<f", 2.0) + bytes([0xFF])
    for child in range(8):
        body += struct.pack("<f", 2.0 if child < 4 else -2.0) + bytes([0])
    header = "# Octomap OcTree file\nid OcTree\nsize %d\nres 0.1\ndata\n" % (16 + 8)
    put("octomap", "chain.ot", 1, header.encode() + bytes(body))

    for rel in ["configs/default.yaml", "configs/robots/hexapod.yaml", "configs/examples/stand_ode.yaml",
                "configs/examples/stand_on_pointcloud.yaml", "configs/examples/stand_on_octomap.yaml",
                "configs/studies/chapter.yaml", "configs/studies/scanned_terrain.yaml"]:
        with open(os.path.join(ROOT, rel), "rb") as f:
            text = f.read()
        if rel.startswith("configs/studies/"):
            # The fuzz target writes this base beside its scratch file.
            text = re.sub(rb"(?m)^base: .*$", b"base: gaitlab_fuzz_base.yaml", text)
        put("config", os.path.basename(rel), None, text)

    for rel, type_byte in [("configs/robots/quadruped.urdf", 0), ("configs/robots/hexapod.urdf", 0),
                           ("configs/robots/hexapod_sideways.urdf", 0),
                           ("tests/robots/biped_no_spheres.urdf", 0),
                           ("tests/robots/bad_inertia.urdf", 1)]:
        with open(os.path.join(ROOT, rel), "rb") as f:
            put("urdf", os.path.basename(rel), type_byte, f.read())


if __name__ == "__main__":
    main()
