#!/usr/bin/env python3
"""Fits the sphere model of the Panda's links to its collision meshes and writes it as the
Rust table `crates/core/src/collision/sphere_table.rs` (or, with --check, says whether the
committed table is the one this procedure derives).

The procedure, link by link (link0..link7 and the hand, in Franka's link frames):

1. The solid: the link's collision mesh (example-robot-data's STL files, which
   scripts/dashboard-assets.sh installs under web/dist/robot/) is a convex hull, so its
   triangles' planes bound it: inside is n . x <= d for every face. The hand also carries
   the fingers: each finger as the convex hull of the corners of the URDF's four collision
   boxes at both ends of the finger joint's travel (0 to 0.04 m), so the model holds the
   fingers at any opening.
2. Targets: the triangles, split until no edge is longer than MAX_EDGE, plus the solid's
   interior points on a lattice of twice GRID, deeper than GRID (for a solid thinner
   than three GRID, a third of its thinnest extent instead of GRID).
3. Candidates: lattice points inside the solid, each the centre of a sphere of radius
   depth + TOLERANCE (FINGER_TOLERANCE for the fingers), where depth is its distance to the
   nearest face plane: such a sphere stays within that reach outside every face plane (the meshes are convex to within 1 mm).
   A target no such sphere covers (a triangle on a sharp edge) adds one candidate: the
   lattice centre nearest its centroid, grown to reach its farthest corner.
4. Greedy cover: repeatedly take the candidate that contains the most uncovered targets
   (a triangle counts when all three corners are inside one sphere: a sphere is convex, so
   it then holds the whole triangle) until every target is covered.
5. Rounding: centres to 0.01 mm, radii up by 0.01 mm more than the centre's rounding can
   move a point, so the rounded table still contains what the fit covered.

Deterministic (no randomness). `cargo test --test arm_spheres` checks the committed table
contains every split triangle of every mesh, independently of this script.

    python3 scripts/fit-arm-spheres.py [--check] [web/dist/robot/example-robot-data@6.0.0]
"""
import glob
import itertools
import sys

import numpy as np

NAMES = ["link0", "link1", "link2", "link3", "link4", "link5", "link6", "link7", "hand"]
HAND = 8
MAX_EDGE = 0.02  # metres: triangles are split until no edge is longer
GRID = 0.01  # metres: candidate centres and interior targets
TOLERANCE = 0.01  # metres: how far a sphere may reach outside its solid's face planes
FINGER_TOLERANCE = 0.012  # the same for the fingers, thin solids that need many more spheres at 10 mm
FINGER_Z = 0.0584  # panda_finger_joint1 origin in the hand frame
FINGER_TRAVEL = (0.0, 0.04)
# URDF finger collision boxes (left finger): (xyz, roll, size)
FINGER_BOXES = [((0, 18.5e-3, 11e-3), 0.0, (22e-3, 15e-3, 20e-3)),
                ((0, 6.8e-3, 2.2e-3), 0.0, (22e-3, 8.8e-3, 3.8e-3)),
                ((0, 15.9e-3, 28.35e-3), np.pi / 6, (17.5e-3, 7e-3, 23.5e-3)),
                ((0, 7.58e-3, 45.25e-3), 0.0, (17.5e-3, 15.2e-3, 18.5e-3))]
OUTPUT = "crates/core/src/collision/sphere_table.rs"


def read_stl(path):
    data = open(path, "rb").read()
    n = int(np.frombuffer(data, "<u4", 1, 80)[0])
    rec = np.frombuffer(data, np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), n, 84)
    return rec["v"].astype(np.float64)


def subdivide(tris):
    out, stack = [], list(tris)
    while stack:
        t = stack.pop()
        edges = [np.linalg.norm(t[(i + 1) % 3] - t[i]) for i in range(3)]
        i = int(np.argmax(edges))
        if edges[i] <= MAX_EDGE:
            out.append(t)
            continue
        a, b, c = t[i], t[(i + 1) % 3], t[(i + 2) % 3]
        m = (a + b) / 2
        stack += [np.array([a, m, c]), np.array([m, b, c])]
    return np.array(out)


def planes_of(points):
    """The face planes (n, d), n . x <= d inside, of the convex hull of `points`."""
    points = np.unique(np.round(points, 9), axis=0)
    planes = []
    for i, j, k in itertools.combinations(range(len(points)), 3):
        n = np.cross(points[j] - points[i], points[k] - points[i])
        if np.linalg.norm(n) < 1e-12:
            continue
        n /= np.linalg.norm(n)
        s = (points - points[i]) @ n
        if s.max() <= 1e-9:
            plane = (n, n @ points[i])
        elif s.min() >= -1e-9:
            plane = (-n, -n @ points[i])
        else:
            continue
        if not any(np.allclose(plane[0], m) and abs(plane[1] - e) < 1e-9 for m, e in planes):
            planes.append(plane)
    return planes


def hull_triangles(points, planes):
    """Triangles covering the hull's faces (a fan over each face's points)."""
    tris = []
    for n, d in planes:
        face = points[np.abs(points @ n - d) < 1e-9]
        centre = face.mean(axis=0)
        u = face[0] - centre
        u /= np.linalg.norm(u)
        v = np.cross(n, u)
        order = np.argsort(np.arctan2((face - centre) @ v, (face - centre) @ u))
        face = face[order]
        tris += [np.array([face[0], face[i], face[i + 1]]) for i in range(1, len(face) - 1)]
    return np.array(tris)


def mesh_planes(tris):
    centre = tris.reshape(-1, 3).mean(axis=0)
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    keep = np.linalg.norm(n, axis=1) > 1e-12
    n, t0 = n[keep] / np.linalg.norm(n[keep], axis=1)[:, None], tris[keep, 0]
    d = np.einsum("ij,ij->i", n, t0)
    flip = (n @ centre) > d  # orient outward
    n[flip], d[flip] = -n[flip], -d[flip]
    vertices = tris.reshape(-1, 3)
    # The meshes are convex hulls decimated to 200-300 triangles: convex to within 1 mm.
    assert ((vertices @ n.T) - d <= 2e-3).all(), "the mesh is not convex"
    return n, d


def fit(tris, normals, offsets, tolerance=TOLERANCE):
    tris = subdivide(tris)
    lo, hi = tris.reshape(-1, 3).min(axis=0), tris.reshape(-1, 3).max(axis=0)
    # A thin solid (a finger box) gets a lattice fine enough to have points inside it.
    grid = min(GRID, (hi - lo).min() / 3)
    axes = [np.arange(lo[i] + grid / 2, hi[i], grid) for i in range(3)]
    lattice = np.array(np.meshgrid(*axes, indexing="ij")).reshape(3, -1).T
    depth = (offsets[None, :] - lattice @ normals.T).min(axis=1)
    inside = depth > 0
    centres, radii = lattice[inside], depth[inside] + tolerance
    # Interior targets on a lattice twice as coarse, away from the faces.
    coarse = (np.round((lattice - lo) / grid - 0.5).astype(int) % 2 == 0).all(axis=1)
    interior = lattice[(depth > grid) & coarse]
    # Target i is covered by candidate c when all its points lie within c's radius.
    def coverage(centres, radii):
        def within(points):
            return np.concatenate([
                np.linalg.norm(chunk[:, None, :] - centres[None, :, :], axis=2) <= radii[None, :]
                for chunk in np.array_split(points, max(1, len(points) // 200))])
        return np.concatenate([within(tris[:, 0]) & within(tris[:, 1]) & within(tris[:, 2]),
                               within(interior)])
    covers = coverage(centres, radii)
    # A target no candidate covers (a triangle on a sharp edge) gets its own candidate: the
    # candidate centre nearest its centroid, grown to reach its farthest corner.
    extra_centres, extra_radii = [], []
    for target in np.flatnonzero(~covers.any(axis=1)):
        corners = tris[target] if target < len(tris) else interior[target - len(tris)][None]
        nearest = centres[int(np.argmin(np.linalg.norm(centres - corners.mean(axis=0), axis=1)))]
        extra_centres.append(nearest)
        extra_radii.append(np.linalg.norm(corners - nearest, axis=1).max())
    if extra_centres:
        extra_centres, extra_radii = np.array(extra_centres), np.array(extra_radii)
        covers = np.hstack([covers, coverage(extra_centres, extra_radii)])
        centres, radii = np.vstack([centres, extra_centres]), np.concatenate([radii, extra_radii])
    uncovered = np.ones(len(covers), bool)
    weights = covers.astype(np.float32)
    chosen = []
    while uncovered.any():
        best = int(np.argmax(uncovered.astype(np.float32) @ weights))
        chosen.append(best)
        uncovered &= ~covers[:, best]
    print(f"  {len(tris)} triangles, {len(interior)} interior points, {len(centres)} candidates:"
          f" {len(chosen)} spheres", file=sys.stderr)
    return [(centres[c], radii[c]) for c in chosen]


def finger_solids():
    """Each finger as one solid: the convex hull of its four boxes' corners at both ends of
    the finger joint's travel."""
    for sign in (1, -1):
        pts = []
        for xyz, roll, size in FINGER_BOXES:
            c, s = np.cos(roll * sign), np.sin(roll * sign)
            rot = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
            corners = np.array([[x, y, z] for x in (-.5, .5) for y in (-.5, .5) for z in (-.5, .5)]) * size
            centre = np.array(xyz) * [1, sign, 1]
            pts += [corners @ rot.T + centre + [0, sign * o, FINGER_Z] for o in FINGER_TRAVEL]
        pts = np.unique(np.round(np.concatenate(pts), 9), axis=0)
        planes = planes_of(pts)
        normals = np.array([n for n, _ in planes])
        offsets = np.array([d for _, d in planes])
        yield hull_triangles(pts, planes), normals, offsets


def derive(root):
    mesh_dir = f"{root}/robots/panda_description/meshes/collision"
    rows = []
    for link, name in enumerate(NAMES):
        print(name, file=sys.stderr)
        tris = read_stl(f"{mesh_dir}/{name}.stl")
        for centre, radius in fit(tris, *mesh_planes(tris)):
            rows.append((link, centre, radius))
        if link == HAND:
            for tris, normals, offsets in finger_solids():
                for centre, radius in fit(tris, normals, offsets, FINGER_TOLERANCE):
                    rows.append((link, centre, radius))
    return rows


def render(rows):
    n = len(rows)
    rounded = [(link, np.round(c, 5), np.ceil((r + np.sqrt(3) * 5e-6 + 1e-5) * 1e5) / 1e5)
               for link, c, r in rows]
    column = lambda values, fmt: "\n".join(f"    {fmt(v)}," for v in values)
    return f"""//! The sphere model's table: {n} spheres fixed in Franka's link frames, generated by
//! `python3 scripts/fit-arm-spheres.py` from example-robot-data's collision meshes (split
//! to {MAX_EDGE * 1e3:g} mm edges, {GRID * 1e3:g} mm lattice, spheres reaching at most
//! {TOLERANCE * 1e3:g} mm past a face plane, {FINGER_TOLERANCE * 1e3:g} mm on the fingers). Do not edit: run
//! the script again.

/// How many spheres the model has.
pub const SPHERE_COUNT: usize = {n};

/// Each sphere's link, an index into [`crate::robot::link_frames::FRANKA_LINK_NAMES`].
#[rustfmt::skip]
pub const SPHERE_LINKS: [usize; SPHERE_COUNT] = [
{column([l for l, _, _ in rounded], str)}
];

/// Each sphere's centre in its link's frame (x, y, z; metres) and its radius (metres).
#[rustfmt::skip]
pub const SPHERE_X: [f64; SPHERE_COUNT] = [
{column([c[0] for _, c, _ in rounded], lambda v: f"{v:.5f}")}
];
#[rustfmt::skip]
pub const SPHERE_Y: [f64; SPHERE_COUNT] = [
{column([c[1] for _, c, _ in rounded], lambda v: f"{v:.5f}")}
];
#[rustfmt::skip]
pub const SPHERE_Z: [f64; SPHERE_COUNT] = [
{column([c[2] for _, c, _ in rounded], lambda v: f"{v:.5f}")}
];
#[rustfmt::skip]
pub const SPHERE_RADII: [f64; SPHERE_COUNT] = [
{column([r for _, _, r in rounded], lambda v: f"{v:.5f}")}
];
""".replace("-0.00000", "0.00000")


def main():
    args = [a for a in sys.argv[1:] if a != "--check"]
    root = args[0] if args else sorted(glob.glob("web/dist/robot/example-robot-data@*"))[-1]
    text = render(derive(root))
    if "--check" in sys.argv:
        same = open(OUTPUT).read() == text
        print(f"{OUTPUT}: {'as derived' if same else 'differs from what the procedure derives'}")
        sys.exit(0 if same else 1)
    open(OUTPUT, "w").write(text)
    print(f"{OUTPUT}: {text.count(chr(10))} lines")


if __name__ == "__main__":
    main()
