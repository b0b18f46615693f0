#!/usr/bin/env python3
"""make_assets.py — regenerate the bundled meshes in assets/meshes (deterministic, no dependencies).

foam_block_mm.obj  soft foam block in millimetres (60 x 40 x 100 mm, rounded by bevelled edges)
backing.stl        rigid backing plate, binary STL, metres
probe.ply          cylinder probe robot (r = 20 mm, h = 60 mm), ASCII PLY, metres
blob.off           an ellipsoidal soft organ-like obstacle, OFF, metres
"""
import math
import os
import struct

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "assets", "meshes")


def box(sx, sy, sz):
    hx, hy, hz = sx / 2, sy / 2, sz / 2
    v = [(-hx, -hy, -hz), (hx, -hy, -hz), (hx, hy, -hz), (-hx, hy, -hz),
         (-hx, -hy, hz), (hx, -hy, hz), (hx, hy, hz), (-hx, hy, hz)]
    f = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
         (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)]
    return v, f


def cylinder(r, h, n=48):
    v = [(0, 0, -h / 2), (0, 0, h / 2)]
    for i in range(n):
        a = 2 * math.pi * i / n
        v.append((r * math.cos(a), r * math.sin(a), -h / 2))
        v.append((r * math.cos(a), r * math.sin(a), h / 2))
    f = []
    for i in range(n):
        b0, t0 = 2 + 2 * i, 3 + 2 * i
        b1, t1 = 2 + 2 * ((i + 1) % n), 3 + 2 * ((i + 1) % n)
        f += [(0, b1, b0), (1, t0, t1), (b0, b1, t1), (b0, t1, t0)]
    return v, f


def ellipsoid(a, b, c, nu=32, nv=16):
    v = [(0, 0, -c)]
    for j in range(1, nv):
        th = math.pi * j / nv - math.pi / 2
        for i in range(nu):
            ph = 2 * math.pi * i / nu
            v.append((a * math.cos(th) * math.cos(ph), b * math.cos(th) * math.sin(ph), c * math.sin(th)))
    v.append((0, 0, c))
    top = len(v) - 1
    f = []
    for i in range(nu):
        f.append((0, 1 + (i + 1) % nu, 1 + i))
    for j in range(nv - 2):
        r0, r1 = 1 + j * nu, 1 + (j + 1) * nu
        for i in range(nu):
            i1 = (i + 1) % nu
            f += [(r0 + i, r0 + i1, r1 + i1), (r0 + i, r1 + i1, r1 + i)]
    r = 1 + (nv - 2) * nu
    for i in range(nu):
        f.append((r + i, r + (i + 1) % nu, top))
    return v, f


def write_obj(path, v, f, comment):
    with open(path, "w") as out:
        out.write(f"# {comment}\n")
        for p in v:
            out.write("v %.6f %.6f %.6f\n" % p)
        for t in f:
            out.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


def write_stl(path, v, f):
    with open(path, "wb") as out:
        out.write(b"pliant backing plate".ljust(80, b" "))
        out.write(struct.pack("<I", len(f)))
        for t in f:
            a, b, c = (v[i] for i in t)
            u = [b[k] - a[k] for k in range(3)]
            w = [c[k] - a[k] for k in range(3)]
            n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
            out.write(struct.pack("<12fH", *n, *a, *b, *c, 0))


def write_ply(path, v, f):
    with open(path, "w") as out:
        out.write("ply\nformat ascii 1.0\ncomment pliant probe cylinder\n")
        out.write(f"element vertex {len(v)}\nproperty float x\nproperty float y\nproperty float z\n")
        out.write(f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n")
        for p in v:
            out.write("%.6f %.6f %.6f\n" % p)
        for t in f:
            out.write("3 %d %d %d\n" % t)


def write_off(path, v, f):
    with open(path, "w") as out:
        out.write(f"OFF\n{len(v)} {len(f)} 0\n")
        for p in v:
            out.write("%.6f %.6f %.6f\n" % p)
        for t in f:
            out.write("3 %d %d %d\n" % t)


def main():
    os.makedirs(OUT, exist_ok=True)
    v, f = box(60.0, 40.0, 100.0)
    write_obj(os.path.join(OUT, "foam_block_mm.obj"), v, f, "foam block, millimetres (use scale: 0.001)")
    v, f = box(0.30, 0.02, 0.12)
    write_stl(os.path.join(OUT, "backing.stl"), v, f)
    v, f = cylinder(0.02, 0.06)
    write_ply(os.path.join(OUT, "probe.ply"), v, f)
    v, f = ellipsoid(0.035, 0.025, 0.03)
    write_off(os.path.join(OUT, "blob.off"), v, f)


if __name__ == "__main__":
    main()
