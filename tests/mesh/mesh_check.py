#!/usr/bin/python3
"""An independent check of isocloud's mesh files: it shares no code with the
mesher or its writers (runtime/mesh_files.cpp), only the file layout.

    /usr/bin/python3 tests/mesh/mesh_check.py FILE.ply   # prints a JSON summary

The binary PLY that isocloud writes (runtime/mesh_files.h):

    element vertex V: float x y z nx ny nz, uchar flags
    element face F:   list uchar int vertex_indices (triangles)
    element edge E:   int vertex1 vertex2, uchar kind (0 polyline segment,
                      1 crossing edge)

read_ply parses it with numpy (any element order, and a file without the
edge element); topology() and line_components() say what the faces and
edges make; open3d_counts() says what Open3D makes of a file (PLY, OBJ or
STL), as a user's program would load it. Run with Debian's python3, which
has numpy and open3d.
"""

import json
import os
import sys

import numpy as np

# Vertex flags (runtime/mesh.h, MeshVertexFlag).
FLAGS = {"on_singularity": 1, "on_line": 2, "isolated_point": 4, "on_thickening": 8}

_PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "<i2", "int16": "<i2", "ushort": "<u2", "uint16": "<u2",
    "int": "<i4", "int32": "<i4", "uint": "<u4", "uint32": "<u4",
    "float": "<f4", "float32": "<f4", "double": "<f8", "float64": "<f8",
}


def _parse_header(data):
    """The elements of a binary little-endian PLY header, in order, as
    (name, count, properties), each property (name, dtype) or, for a list,
    (name, (count dtype, item dtype)); and where the body starts."""
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        raise ValueError("not a PLY file")
    lines = data[:end].decode("ascii").splitlines()
    elements = []
    for line in lines[1:]:
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "format":
            if words[1:] != ["binary_little_endian", "1.0"]:
                raise ValueError("only binary_little_endian 1.0 is read, not " + " ".join(words[1:]))
        elif words[0] == "element":
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property" and words[1] == "list":
            elements[-1][2].append((words[4], (_PLY_TYPES[words[2]], _PLY_TYPES[words[3]])))
        elif words[0] == "property":
            elements[-1][2].append((words[2], _PLY_TYPES[words[1]]))
        else:
            raise ValueError("unexpected header line: " + line)
    return elements, end + len(b"end_header\n")


def _read_element(data, at, count, properties):
    """The records of one element as a structured array, and where the next
    element starts. A list property is read as three items (triangles): a
    record whose list says otherwise is an error."""
    fields = []
    lists = []
    for name, kind in properties:
        if isinstance(kind, tuple):
            fields += [(name + "_count", kind[0]), (name, kind[1], (3,))]
            lists.append(name)
        else:
            fields.append((name, kind))
    dtype = np.dtype(fields)
    if at + count * dtype.itemsize > len(data):
        raise ValueError("the file ends inside its records")
    records = np.frombuffer(data, dtype=dtype, count=count, offset=at)
    for name in lists:
        wrong = np.flatnonzero(records[name + "_count"] != 3)
        if wrong.size:
            raise ValueError("face %d has %d vertices, not 3" % (wrong[0], records[name + "_count"][wrong[0]]))
    return records, at + count * dtype.itemsize


def read_ply(path):
    """The mesh in an isocloud PLY file, as numpy arrays: vertices (n, 3),
    normals (n, 3), flags (n,), faces (m, 3), edges (k, 2), edge_kind (k,)."""
    with open(path, "rb") as f:
        data = f.read()
    elements, at = _parse_header(data)
    read = {}
    for name, count, properties in elements:
        read[name], at = _read_element(data, at, count, properties)
    if at != len(data):
        raise ValueError("%d bytes after the last element" % (len(data) - at))
    vertex = read.get("vertex")
    face = read.get("face")
    edge = read.get("edge")
    empty = np.zeros(0, dtype=[("x", "<f4")])

    def columns(records, names, dtype):
        records = empty if records is None else records
        if not len(records):
            return np.zeros((0, len(names)), dtype=dtype)
        return np.stack([records[n].astype(dtype) for n in names], axis=1)

    return {
        "vertices": columns(vertex, ("x", "y", "z"), np.float32),
        "normals": columns(vertex, ("nx", "ny", "nz"), np.float32),
        "flags": np.zeros(0, np.uint8) if vertex is None else vertex["flags"].astype(np.uint8),
        "faces": np.zeros((0, 3), np.int64) if face is None else face["vertex_indices"].astype(np.int64),
        "edges": columns(edge, ("vertex1", "vertex2"), np.int64),
        "edge_kind": np.zeros(0, np.uint8) if edge is None else edge["kind"].astype(np.uint8),
    }


def _union_find(count, pairs):
    """The root of each of `count` items once the pairs are joined: union by
    hooking the larger root under the smaller, find by pointer jumping, a
    round over all pairs at once (numpy) until no pair has two roots."""
    parent = np.arange(count)
    a, b = pairs[:, 0], pairs[:, 1]
    while True:
        while True:  # every item straight to its root
            grand = parent[parent]
            if np.array_equal(grand, parent):
                break
            parent = grand
        ra, rb = parent[a], parent[b]
        apart = ra != rb
        if not apart.any():
            return parent
        low, high = np.minimum(ra[apart], rb[apart]), np.maximum(ra[apart], rb[apart])
        np.minimum.at(parent, high, low)  # parent[i] <= i always: no cycles


def topology(faces):
    """What the triangles make: edges by the number of faces sharing them,
    Euler's V - E + F over the vertices the faces use, connected components
    (faces joined through shared vertices), whether every edge of two faces
    is used once in each direction, and faces that repeat a vertex."""
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    undirected = np.sort(directed, axis=1)
    keys, inverse, sharing = np.unique(undirected, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    # Directions: +1 where an edge is used from its lower vertex.
    forward = np.bincount(inverse, weights=(directed[:, 0] < directed[:, 1]), minlength=len(keys))
    manifold = sharing == 2
    consistent = manifold & (forward == 1)
    used = np.unique(faces)
    components = []
    if len(faces):
        index = np.searchsorted(used, faces)  # vertices renumbered 0..len(used)
        joined = np.concatenate([index[:, [0, 1]], index[:, [1, 2]]])
        root = _union_find(len(used), joined)[index[:, 0]]
        components = sorted(np.bincount(np.unique(root, return_inverse=True)[1].reshape(-1)).tolist(), reverse=True)
    histogram = {int(k): int(n) for k, n in zip(*np.unique(sharing, return_counts=True))}
    boundary = int(np.sum(sharing == 1))
    non_manifold = int(np.sum(sharing > 2))
    return {
        "vertices_used": int(len(used)),
        "edges": int(len(keys)),
        "faces": int(len(faces)),
        "edge_face_counts": histogram,
        "boundary_edges": boundary,
        "manifold_edges": int(np.sum(manifold)),
        "non_manifold_edges": non_manifold,
        "euler_characteristic": int(len(used) - len(keys) + len(faces)),
        "components": len(components),
        "component_faces": components,
        "misoriented_edges": int(np.sum(manifold & ~consistent)),
        "consistently_oriented": bool(np.all(consistent[manifold])),
        "watertight": boundary == 0 and non_manifold == 0 and len(faces) > 0,
        "degenerate_faces": int(np.sum((faces[:, 0] == faces[:, 1]) | (faces[:, 1] == faces[:, 2]) | (faces[:, 2] == faces[:, 0]))),
    }


def duplicate_positions(vertices):
    """How many vertices have the exact position (equal float triples) of an
    earlier one, and at how many positions that happens."""
    vertices = np.asarray(vertices).reshape(-1, 3)
    if not len(vertices):
        return {"duplicate_vertices": 0, "duplicated_positions": 0}
    _, counts = np.unique(vertices, axis=0, return_counts=True)
    return {"duplicate_vertices": int(len(vertices) - len(counts)), "duplicated_positions": int(np.sum(counts > 1))}


def line_components(edges, edge_kind):
    """The polylines that the kind-0 edges make, as chains of vertex ids: a
    chain runs between vertices that are not on exactly two edges (ends and
    junctions); a closed loop starts and ends at the same vertex."""
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)[np.asarray(edge_kind) == 0]
    neighbours = {}
    for k, (a, b) in enumerate(edges.tolist()):
        neighbours.setdefault(a, []).append((b, k))
        neighbours.setdefault(b, []).append((a, k))
    walked = np.zeros(len(edges), dtype=bool)

    def walk(start, first):
        chain, here, edge = [start], start, first
        while True:
            walked[edge] = True
            here = next(v for v, k in neighbours[here] if k == edge)
            chain.append(here)
            onward = [k for _, k in neighbours[here] if not walked[k]]
            if len(neighbours[here]) != 2 or not onward:
                return chain
            edge = onward[0]

    chains = []
    for start in sorted(v for v, around in neighbours.items() if len(around) != 2):
        for _, k in neighbours[start]:
            if not walked[k]:
                chains.append(walk(start, k))
    for k in range(len(edges)):  # what is left is closed loops
        if not walked[k]:
            chains.append(walk(int(edges[k, 0]), k))
    return chains


def open3d_counts(path):
    """(vertices, triangles, lines) as Open3D loads the file: its triangle
    mesh, and for PLY its line set too (lines is None for OBJ and STL). STL
    has no shared vertices, and Open3D 0.16 merges the triangles' corners its
    own way (a cube's 36 corners become 24 vertices, 4 to a side, not 8):
    what it gives is what is reported."""
    import open3d as o3d

    with o3d.utility.VerbosityContextManager(o3d.utility.VerbosityLevel.Error):
        mesh = o3d.io.read_triangle_mesh(str(path))
        lines = None
        if str(path).lower().endswith(".ply"):
            lines = len(o3d.io.read_line_set(str(path)).lines)
    return len(mesh.vertices), len(mesh.triangles), lines


def _normal_lengths(mesh):
    """Normals by length: unit where the vertex has a gradient, zero where
    it is flagged on a singularity or a line (mesh.h); an isolated point's
    may be either."""
    length = np.linalg.norm(mesh["normals"].astype(np.float64), axis=1)
    unit = np.abs(length - 1) < 1e-4
    zero = length == 0
    flags = mesh["flags"]
    flagged = (flags & (FLAGS["on_singularity"] | FLAGS["on_line"])) != 0
    free = flagged | ((flags & FLAGS["isolated_point"]) != 0)
    return {
        "unit": int(np.sum(unit)),
        "zero": int(np.sum(zero)),
        "other": int(np.sum(~unit & ~zero)),
        "flagged_not_zero": int(np.sum(flagged & ~zero)),
        "unflagged_not_unit": int(np.sum(~free & ~unit)),
    }


def summary(path):
    """All of the above for one file, as plain values (for JSON)."""
    mesh = read_ply(path)
    n = len(mesh["vertices"])
    faces, edges, kind, flags = mesh["faces"], mesh["edges"], mesh["edge_kind"], mesh["flags"]
    referenced = np.concatenate([faces.reshape(-1), edges.reshape(-1)])
    used = np.zeros(n, dtype=bool)
    in_range = (referenced >= 0) & (referenced < n)
    used[referenced[in_range]] = True
    chains = line_components(edges, kind)
    return {
        "file": str(path),
        "vertices": n,
        "faces": int(len(faces)),
        "edges": int(len(edges)),
        "line_edges": int(np.sum(kind == 0)),
        "crossing_edges": int(np.sum(kind == 1)),
        "other_edge_kinds": int(np.sum(kind > 1)),
        "indices_out_of_range": int(np.sum(~in_range)),
        "flags": {name: int(np.sum((flags & bit) != 0)) for name, bit in FLAGS.items()},
        "unused_vertices": int(np.sum(~used & ((flags & FLAGS["isolated_point"]) == 0))),
        "normals": _normal_lengths(mesh),
        "positions": duplicate_positions(mesh["vertices"]),
        "topology": topology(faces[np.all((faces >= 0) & (faces < n), axis=1)]),
        "lines": {"polylines": len(chains), "closed": sum(c[0] == c[-1] for c in chains),
                  "vertices_per_polyline": sorted((len(c) for c in chains), reverse=True)},
        "open3d": dict(zip(("vertices", "triangles", "lines"), open3d_counts(path))),
    }


def main(argv):
    if len(argv) != 2:
        print("usage: mesh_check.py FILE.ply  (FILE.obj, FILE.stl: Open3D's counts only)", file=sys.stderr)
        return 2
    path = argv[1]
    if os.path.splitext(path)[1].lower() == ".ply":
        result = summary(path)
    else:
        result = {"file": path, "open3d": dict(zip(("vertices", "triangles", "lines"), open3d_counts(path)))}
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
