"""Marching cubes (scikit-image) on an n^3 grid of float64 f values, for
isocloud-bench mesh: writes the vertices (float32, grid units) and prints
the seconds of marching_cubes alone and the triangle count as JSON."""
import json
import sys
import time

import numpy as np
from skimage import measure

grid_path, n, out_path = sys.argv[1], int(sys.argv[2]), sys.argv[3]
grid = np.fromfile(grid_path, dtype=np.float64).reshape(n, n, n)
start = time.perf_counter()
verts, faces, _, _ = measure.marching_cubes(grid, 0.0)
seconds = time.perf_counter() - start
verts.astype(np.float32).tofile(out_path)
print(json.dumps({"seconds": seconds, "triangles": int(len(faces)), "vertices": int(len(verts))}))
