"""A self-test of mesh_check.py on meshes whose answers are known, written as
binary PLY by this test itself (numpy, the layout of runtime/mesh_files.h).

    /usr/bin/python3 -m unittest tests/mesh/test_mesh_check.py
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mesh_check  # noqa: E402

HEADER = """ply
format binary_little_endian 1.0
comment isocloud mesh
element vertex {v}
property float x
property float y
property float z
property float nx
property float ny
property float nz
property uchar flags
element face {f}
property list uchar int vertex_indices
element edge {e}
property int vertex1
property int vertex2
property uchar kind
end_header
"""


def write_ply(path, vertices, faces, edges=(), kinds=(), normals=None, flags=None):
    vertices = np.asarray(vertices, dtype=np.float32).reshape(-1, 3)
    faces = np.asarray(faces, dtype=np.int32).reshape(-1, 3)
    edges = np.asarray(edges, dtype=np.int32).reshape(-1, 2)
    n = len(vertices)
    if normals is None:  # away from the centre, as a convex solid's
        centred = vertices - vertices.mean(axis=0)
        normals = centred / np.linalg.norm(centred, axis=1, keepdims=True)
    vertex = np.zeros(n, dtype=[("p", "<f4", 3), ("n", "<f4", 3), ("flags", "u1")])
    vertex["p"], vertex["n"] = vertices, normals
    vertex["flags"] = 0 if flags is None else flags
    face = np.zeros(len(faces), dtype=[("count", "u1"), ("v", "<i4", 3)])
    face["count"], face["v"] = 3, faces
    edge = np.zeros(len(edges), dtype=[("v", "<i4", 2), ("kind", "u1")])
    edge["v"], edge["kind"] = edges, kinds
    with open(path, "wb") as f:
        f.write(HEADER.format(v=n, f=len(faces), e=len(edges)).encode("ascii"))
        f.write(vertex.tobytes() + face.tobytes() + edge.tobytes())


def cube(offset=(0, 0, 0)):
    """The unit cube's 8 corners (vertex i at bits x, y, z of i) and 12
    triangles, counter-clockwise seen from outside."""
    corners = np.array([[i & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)], dtype=np.float32) + offset
    sides = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    faces = [t for a, b, c, d in sides for t in ((a, b, c), (a, c, d))]
    return corners, np.array(faces)


class MeshCheckTest(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.TemporaryDirectory(prefix="mesh-check-")
        self.addCleanup(self.folder.cleanup)

    def path(self, name):
        return os.path.join(self.folder.name, name)

    def test_read_ply_gives_back_what_was_written(self):
        vertices, faces = cube()
        flags = np.arange(8) % 3
        write_ply(self.path("c.ply"), vertices, faces, [[0, 7], [1, 2]], [1, 0], flags=flags)
        mesh = mesh_check.read_ply(self.path("c.ply"))
        np.testing.assert_array_equal(mesh["vertices"], vertices)
        np.testing.assert_allclose(np.linalg.norm(mesh["normals"], axis=1), 1, rtol=1e-6)
        np.testing.assert_array_equal(mesh["flags"], flags)
        np.testing.assert_array_equal(mesh["faces"], faces)
        np.testing.assert_array_equal(mesh["edges"], [[0, 7], [1, 2]])
        np.testing.assert_array_equal(mesh["edge_kind"], [1, 0])

    def test_read_ply_refuses_a_truncated_file_and_a_face_not_a_triangle(self):
        vertices, faces = cube()
        write_ply(self.path("c.ply"), vertices, faces)
        with open(self.path("c.ply"), "rb") as f:
            data = f.read()
        with open(self.path("short.ply"), "wb") as f:
            f.write(data[:-5])
        with self.assertRaises(ValueError):
            mesh_check.read_ply(self.path("short.ply"))
        start = data.index(b"end_header\n") + 11 + 8 * 25
        with open(self.path("quad.ply"), "wb") as f:
            f.write(data[:start] + b"\x04" + data[start + 1:])
        with self.assertRaises(ValueError):
            mesh_check.read_ply(self.path("quad.ply"))

    def test_a_cube_is_closed_oriented_and_of_euler_characteristic_2(self):
        t = mesh_check.topology(cube()[1])
        self.assertEqual((t["vertices_used"], t["edges"], t["faces"]), (8, 18, 12))
        self.assertEqual(t["euler_characteristic"], 2)
        self.assertEqual(t["edge_face_counts"], {2: 18})
        self.assertEqual((t["boundary_edges"], t["non_manifold_edges"]), (0, 0))
        self.assertTrue(t["watertight"])
        self.assertTrue(t["consistently_oriented"])
        self.assertEqual(t["components"], 1)

    def test_a_cube_less_a_triangle_has_three_boundary_edges(self):
        t = mesh_check.topology(cube()[1][1:])
        self.assertEqual(t["boundary_edges"], 3)
        self.assertEqual(t["manifold_edges"], 15)
        self.assertFalse(t["watertight"])
        self.assertTrue(t["consistently_oriented"])
        self.assertEqual(t["euler_characteristic"], 1)  # a disc

    def test_a_cube_with_a_flipped_triangle_is_not_consistently_oriented(self):
        faces = cube()[1].copy()
        faces[5] = faces[5][::-1]
        t = mesh_check.topology(faces)
        self.assertTrue(t["watertight"])
        self.assertFalse(t["consistently_oriented"])
        self.assertEqual(t["misoriented_edges"], 3)  # each of its edges

    def test_two_disjoint_cubes_are_two_components_and_a_shared_edge_is_not_manifold(self):
        corners, faces = cube()
        two = np.concatenate([faces, faces + 8])
        t = mesh_check.topology(two)
        self.assertEqual(t["components"], 2)
        self.assertEqual(t["component_faces"], [12, 12])
        self.assertEqual(t["euler_characteristic"], 4)
        # A third triangle on one of the cube's edges: three faces share it.
        t = mesh_check.topology(np.concatenate([faces, [[0, 1, 8]]]))
        self.assertEqual(t["non_manifold_edges"], 1)
        self.assertFalse(t["watertight"])

    def test_duplicate_positions_are_exactly_equal_triples(self):
        corners, _ = cube()
        moved = np.concatenate([corners, corners[:2], corners[:1] + np.float32(1e-7)])
        d = mesh_check.duplicate_positions(moved)
        self.assertEqual(d, {"duplicate_vertices": 2, "duplicated_positions": 2})

    def test_line_components_are_chains_between_ends_and_junctions(self):
        edges = [[0, 1], [1, 2], [2, 3], [10, 11], [11, 12], [12, 10], [20, 21], [21, 22], [21, 23], [30, 31]]
        kinds = [0] * 9 + [1]
        chains = mesh_check.line_components(edges, kinds)
        self.assertIn([0, 1, 2, 3], chains)
        self.assertIn([20, 21], chains)
        self.assertIn([21, 22], chains)
        self.assertIn([21, 23], chains)
        loops = [c for c in chains if c[0] == c[-1]]
        self.assertEqual(len(loops), 1)
        self.assertEqual(sorted(loops[0][:-1]), [10, 11, 12])
        self.assertEqual(len(chains), 5)  # the crossing edge (kind 1) is no polyline

    def test_open3d_loads_the_cube_and_its_lines_from_ply(self):
        vertices, faces = cube()
        line = np.array([[2, 0, 0], [3, 0, 0], [4, 0, 0]], dtype=np.float32)
        outward = (vertices - 0.5) / np.linalg.norm(vertices - 0.5, axis=1, keepdims=True)
        normals = np.concatenate([outward, np.zeros((3, 3))])  # a line's vertices have none
        write_ply(self.path("cube.ply"), np.concatenate([vertices, line]), faces, [[8, 9], [9, 10], [0, 3]], [0, 0, 1],
                  normals=normals, flags=[0] * 8 + [2] * 3)
        self.assertEqual(mesh_check.open3d_counts(self.path("cube.ply")), (11, 12, 3))
        write_ply(self.path("bare.ply"), vertices, faces)  # an empty edge element
        self.assertEqual(mesh_check.open3d_counts(self.path("bare.ply")), (8, 12, 0))

    def test_the_command_line_prints_a_json_summary(self):
        vertices, faces = cube()
        write_ply(self.path("cube.ply"), vertices, faces)
        out = subprocess.run([sys.executable, mesh_check.__file__, self.path("cube.ply")], capture_output=True, text=True,
                             check=True).stdout
        result = json.loads(out)
        self.assertEqual((result["vertices"], result["faces"], result["edges"]), (8, 12, 0))
        self.assertTrue(result["topology"]["watertight"])
        self.assertEqual(result["topology"]["euler_characteristic"], 2)
        self.assertEqual(result["normals"]["unit"], 8)
        self.assertEqual(result["open3d"], {"vertices": 8, "triangles": 12, "lines": 0})


if __name__ == "__main__":
    unittest.main()
