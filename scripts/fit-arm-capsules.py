#!/usr/bin/env python3
"""Fits capsules around the Panda's collision meshes, link by link, on given axis lines,
and prints them in the form a Rust table of capsules in Franka's link frames would take.

Reads the binary STL collision meshes of example-robot-data (installed by
scripts/dashboard-assets.sh into web/dist/robot/) and the finger boxes of its URDF. Each
link's triangles are split until no edge is longer than 20 mm; each triangle goes to the
axis line (AXES: the link's joint axis and the next joint's axis) its farthest vertex is
nearest, and every line gets the shortest capsule on it that contains all its triangles'
vertices. A capsule is convex, so it then contains those triangles whole: the union of a
link's capsules contains its mesh surface, before the printed radii are rounded outward
(by 0.5 mm and up to the next 0.5 mm).

Status (2026-12-16): these lines give radii of 0.07-0.10 m on links 1-7, fatter than
today's 0.06 m capsules, because the meshes are convex hulls whose faces bridge a link's
two housings far from both axes; a tight containing model needs bridge capsules or
spheres (see docs/benchmarks/2026-12-16-arm-volume.md). Not used by the code yet.

    python3 scripts/fit-arm-capsules.py [web/dist/robot/example-robot-data@6.0.0]
"""
import glob
import sys

import numpy as np

# The capsule axes of every Franka link (link0..link7, hand), each a line in the link's
# frame: a point and a unit direction. They are the link's own joint axis (z) and the next
# joint's axis through its origin, as the housings of the real links are built; the hand
# gets two lines across its width. Each triangle goes to the line it lies closest to.
X, Y, Z = (1, 0, 0), (0, 1, 0), (0, 0, 1)
AXES = {
    "link0": [((0, 0, 0), Z), ((-0.09, 0, 0), Z)],
    "link1": [((0, 0, 0), Z), ((0, 0, 0), Y)],
    "link2": [((0, 0, 0), Z), ((0, 0, 0), Y)],
    "link3": [((0, 0, 0), Z), ((0.0825, 0, 0), Y)],
    "link4": [((0, 0, 0), Z), ((-0.0825, 0, 0), Y)],
    "link5": [((0, 0, 0), Z), ((0, 0.08, 0), Z), ((0, 0, 0), Y)],
    "link6": [((0, 0, 0), Z), ((0.088, 0, 0), Y)],
    "link7": [((0, 0, 0), Z)],
    "hand": [((0, 0, 0), Y), ((0, 0, 0.04), Y)],
}
MAX_EDGE = 0.02
FINGER_Z = 0.0584  # panda_finger_joint1 origin in the hand frame
FINGER_TRAVEL = (0.0, 0.04)  # the prismatic joint's limits: every opening is covered
# URDF finger collision boxes (left finger): (xyz, roll, size)
FINGER_BOXES = [((0, 18.5e-3, 11e-3), 0.0, (22e-3, 15e-3, 20e-3)),
                ((0, 6.8e-3, 2.2e-3), 0.0, (22e-3, 8.8e-3, 3.8e-3)),
                ((0, 15.9e-3, 28.35e-3), np.pi / 6, (17.5e-3, 7e-3, 23.5e-3)),
                ((0, 7.58e-3, 45.25e-3), 0.0, (17.5e-3, 15.2e-3, 18.5e-3))]


def read_stl(path):
    data = open(path, "rb").read()
    n = int(np.frombuffer(data, "<u4", 1, 80)[0])
    rec = np.frombuffer(data, np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), n, 84)
    return rec["v"].astype(np.float64)


def subdivide(tris):
    out = []
    stack = list(tris)
    while stack:
        t = stack.pop()
        edges = [np.linalg.norm(t[(i + 1) % 3] - t[i]) for i in range(3)]
        i = int(np.argmax(edges))
        if edges[i] <= MAX_EDGE:
            out.append(t)
            continue
        a, b, c = t[i], t[(i + 1) % 3], t[(i + 2) % 3]
        m = (a + b) / 2
        stack.append(np.array([a, m, c]))
        stack.append(np.array([m, b, c]))
    return np.array(out)


def fit_on_line(points, origin, direction):
    """The capsule with its axis on the line (origin, direction) containing `points`: the
    radius is their farthest distance from the line, the ends as short as that allows."""
    origin, direction = np.array(origin, float), np.array(direction, float)
    t = (points - origin) @ direction
    perp = np.linalg.norm(points - origin - np.outer(t, direction), axis=1)
    r = perp.max()
    h = np.sqrt(np.maximum(r * r - perp * perp, 0.0))
    t1, t0 = (t - h).max(), (t + h).min()
    if t1 < t0:
        t0 = t1 = (t0 + t1) / 2
    vol = np.pi * r * r * (t1 - t0) + 4 / 3 * np.pi * r ** 3
    return vol, origin + direction * t0, origin + direction * t1, r


def line_distance(points, origin, direction):
    origin, direction = np.array(origin, float), np.array(direction, float)
    t = (points - origin) @ direction
    return np.linalg.norm(points - origin - np.outer(t, direction), axis=1)


def fit_link(tris, lines):
    """Each triangle to the line its farthest vertex is nearest, then a capsule per line."""
    far = np.array([line_distance(tris.reshape(-1, 3), o, d).reshape(-1, 3).max(axis=1)
                    for o, d in lines])
    label = np.argmin(far, axis=0)
    return [fit_on_line(tris[label == j].reshape(-1, 3), *lines[j])
            for j in range(len(lines)) if (label == j).any()]


def box_vertices(xyz, roll, size):
    c, s = np.cos(roll), np.sin(roll)
    rot = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    corners = np.array([[x, y, z] for x in (-.5, .5) for y in (-.5, .5) for z in (-.5, .5)]) * size
    return corners @ rot.T + np.array(xyz)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else sorted(glob.glob("web/dist/robot/example-robot-data@*"))[-1]
    mesh_dir = f"{root}/robots/panda_description/meshes/collision"
    rows = []
    for index, (name, lines) in enumerate(AXES.items()):
        tris = subdivide(read_stl(f"{mesh_dir}/{name}.stl"))
        for vol, a, b, r in fit_link(tris, lines):
            rows.append((index, name, a, b, r, vol))
    for sign, name in ((1, "left finger"), (-1, "right finger")):
        pts = []
        for opening in FINGER_TRAVEL:
            for xyz, roll, size in FINGER_BOXES:
                v = box_vertices(xyz, roll, size)
                pts.append(v * [1, sign, 1] + [0, sign * opening, FINGER_Z])
        pts = np.concatenate(pts)
        vol, a, b, r = fit_on_line(pts, (0, pts[:, 1].mean(), 0), Z)
        rows.append((8, name, a, b, r, vol))
    total = 0.0
    for index, name, a, b, r, vol in rows:
        total += vol
        r = np.ceil((r + 5e-4) * 2000) / 2000
        fa = ", ".join(f"{x:.4f}" for x in a)
        fb = ", ".join(f"{x:.4f}" for x in b)
        print(f"    capsule({index}, [{fa}], [{fb}], {r:.4f}), // {name}, {vol * 1e6:.0f} cm³ before rounding")
    print(f"// {len(rows)} capsules, {total * 1e6:.0f} cm³ in all before rounding")


if __name__ == "__main__":
    main()
