"""isocloud mesh as a user runs it, checked by mesh_check.py (which shares no
code with the mesher), Open3D and scikit-image's marching cubes.

Run by ctest with ISOCLOUD naming the program; /usr/bin/python3 (Debian's
numpy, python3-open3d and python3-skimage)."""

import json
import math
import os
import subprocess
import tempfile
import unittest

import numpy as np
from skimage import measure

import mesh_check

ISOCLOUD = os.environ.get("ISOCLOUD", "isocloud")
STEINER = "x^2*y^2 + y^2*z^2 + z^2*x^2 - x*y*z"
BOX = ("--box", "-1,1,-1,1,-1,1")


def run(*args):
    return subprocess.run([ISOCLOUD, *args], capture_output=True, text=True, timeout=300)


def sphere_distance(p):
    return np.abs(np.linalg.norm(p, axis=1) - 0.8)


def torus_distance(p):
    ring = np.hypot(p[:, 0], p[:, 1]) - 0.6
    return np.abs(np.hypot(ring, p[:, 2]) - 0.3)


SURFACES = {
    "sphere": ("x^2+y^2+z^2-0.64", sphere_distance, 2),
    "torus": ("(x^2+y^2+z^2+0.27)^2-1.44*(x^2+y^2)", torus_distance, 0),
}


def grid_values(name, n):
    """f of SURFACES[name] at the corners of the n^3 cells of [-1, 1]^3."""
    t = np.linspace(-1, 1, n + 1)
    x, y, z = np.meshgrid(t, t, t, indexing="ij")
    if name == "sphere":
        return x * x + y * y + z * z - 0.64
    return (x * x + y * y + z * z + 0.27) ** 2 - 1.44 * (x * x + y * y)


class MeshCase(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.TemporaryDirectory()
        self.addCleanup(self.folder.cleanup)

    def path(self, name):
        return os.path.join(self.folder.name, name)

    def mesh(self, formula, out, *extra, depth=7):
        answer = run("mesh", formula, *BOX, "--depth", str(depth), "-o", self.path(out), "--stats", self.path(out + ".json"), *extra)
        self.assertEqual(answer.returncode, 0, answer.stderr)
        with open(self.path(out + ".json")) as f:
            return json.load(f)


class SmoothClosedSurfaces(MeshCase):
    def test_sphere_and_torus_are_watertight_manifold_and_on_the_surface(self):
        for name, (formula, distance, euler) in SURFACES.items():
            for depth in (7, 8):
                with self.subTest(surface=name, depth=depth):
                    self.mesh(formula, name + ".ply", depth=depth)
                    mesh = mesh_check.read_ply(self.path(name + ".ply"))
                    top = mesh_check.topology(mesh["faces"])
                    self.assertTrue(top["watertight"])
                    self.assertEqual(top["non_manifold_edges"], 0)
                    self.assertEqual(top["boundary_edges"], 0)
                    self.assertTrue(top["consistently_oriented"])
                    self.assertEqual(top["euler_characteristic"], euler)
                    self.assertEqual(top["components"], 1)
                    self.assertEqual(mesh_check.duplicate_positions(mesh["vertices"])["duplicate_vertices"], 0)
                    diagonal = math.sqrt(3) * 2 / 2 ** depth
                    ours = distance(mesh["vertices"].astype(np.float64)).max()
                    self.assertLess(ours, diagonal)
                    # Marching cubes on the same lattice (the mesher's is moved by a
                    # fraction of a node, which does not favour it on these surfaces).
                    n = 2 ** depth
                    verts, faces, _, _ = measure.marching_cubes(grid_values(name, n), 0.0, spacing=(2 / n,) * 3)
                    theirs = distance(verts - 1.0).max()
                    self.assertLess(ours, theirs)


class SteinersSurface(MeshCase):
    def test_one_piece_with_six_half_rays(self):
        stats = self.mesh(STEINER, "steiner.ply")
        mesh = mesh_check.read_ply(self.path("steiner.ply"))
        top = mesh_check.topology(mesh["faces"])
        self.assertEqual(top["components"], 1)
        self.assertEqual(top["boundary_edges"], 0)
        self.assertEqual(mesh_check.duplicate_positions(mesh["vertices"])["duplicate_vertices"], 0)
        self.assertGreater(stats["crossing_edges"], 0)
        lines = mesh_check.line_components(mesh["edges"], mesh["edge_kind"])
        self.assertEqual(len(lines), 6)
        diagonal = math.sqrt(3) * 2 / 2 ** 7
        covered = set()
        for chain in lines:
            p = mesh["vertices"][chain].astype(np.float64)
            on_line = (mesh["flags"][chain] & 2) != 0
            axis = int(np.argmax(np.abs(p).max(axis=0)))
            off = np.linalg.norm(np.delete(p, axis, axis=1), axis=1)
            # The line's own vertices follow the ray; an end on the mesh is its
            # vertex nearest the line, by the pinch point.
            self.assertLess(off[on_line].max(), diagonal)
            self.assertLess(off.max(), 2 * diagonal)
            along = np.abs(p[:, axis])
            self.assertLess(along.min(), 0.5 + 2 * diagonal)
            self.assertGreater(along.max(), 1 - 2 * diagonal)
            # No gap along the ray longer than two node diagonals.
            steps = np.linalg.norm(np.diff(p, axis=0), axis=1)
            self.assertLess(steps.max(), 2 * diagonal + 0.5)
            covered.add((axis, bool(p[np.argmax(along), axis] > 0)))
        self.assertEqual(len(covered), 6)

    def test_thickened_is_closed(self):
        stats = self.mesh(STEINER, "thick.ply", "--thicken", "0.02", depth=6)
        self.assertEqual(stats["tubes"], 6)
        mesh = mesh_check.read_ply(self.path("thick.ply"))
        top = mesh_check.topology(mesh["faces"])
        self.assertEqual(top["boundary_edges"], 0)
        self.assertTrue(all(int(k) % 2 == 0 for k in top["edge_face_counts"]))
        self.assertEqual(len(mesh["edges"][mesh["edge_kind"] == 0]), 0)


class Formats(MeshCase):
    def test_open3d_loads_ply_obj_and_stl_with_the_counts_written(self):
        stats = {ext: self.mesh(STEINER, "s." + ext, depth=5) for ext in ("ply", "obj", "stl")}
        ply = mesh_check.read_ply(self.path("s.ply"))
        in_faces = len(np.unique(ply["faces"]))
        for ext, written in stats.items():
            with self.subTest(format=ext):
                self.assertEqual(written, stats["ply"] | {k: written[k] for k in ("seconds", "engine_seconds")})
                vertices, triangles, lines = mesh_check.open3d_counts(self.path("s." + ext))
                self.assertEqual(triangles, written["triangles"])
                # Open3D reads OBJ's vertices that faces name; STL has three a
                # triangle, which Open3D joins where position and facet normal agree.
                if ext == "stl":
                    self.assertLessEqual(vertices, 3 * written["triangles"])
                    self.assertGreaterEqual(vertices, in_faces)
                else:
                    self.assertEqual(vertices, {"ply": written["vertices"], "obj": in_faces}[ext])
                if ext == "ply":
                    self.assertEqual(lines, written["line_segments"] + written["crossing_edges"])


class BadInput(MeshCase):
    def refused(self, out, *args):
        answer = run("mesh", *args, "-o", self.path(out))
        self.assertNotEqual(answer.returncode, 0)
        self.assertTrue(answer.stderr)
        self.assertFalse(os.path.exists(self.path(out)))
        self.assertEqual([f for f in os.listdir(self.folder.name) if f.startswith(".") or out in f], [])
        return answer.stderr

    def test_no_sign_change(self):
        self.assertIn("changes sign nowhere", self.refused("none.ply", "x^2+y^2+z^2+1", "--depth", "5"))

    def test_unknown_extension(self):
        self.assertIn(".xyz", self.refused("m.xyz", "sphere", "--depth", "5"))

    def test_unwritable_path(self):
        answer = run("mesh", "sphere", "--depth", "5", "-o", self.path("missing/m.ply"))
        self.assertNotEqual(answer.returncode, 0)
        self.assertIn("missing", answer.stderr)

    def test_bad_formula_names_the_place(self):
        said = self.refused("m.ply", "x^2+*y", "--depth", "5")
        self.assertIn("1:5", said)
        self.assertIn("^", said)


if __name__ == "__main__":
    unittest.main()
