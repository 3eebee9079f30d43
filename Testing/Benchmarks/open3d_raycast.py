"""Open3D's RaycastingScene (Embree inside) on BenchRays' rays, in its own process and Python:
the peer many Python users reach for. Run by `BenchRays --open3d PYTHON` and `matrixtree-bench` with a Python that has
open3d (Testing/Benchmarks/open3d_venv.sh makes one; tests and CI never use it).

    PYTHON open3d_raycast.py DIR REPEAT

DIR holds vertices.f64 (n x 3), triangles.i32 (m x 3) and rays.f64 (k x 6: origin, direction),
as BenchRays writes them. Writes DIR/ids.i64 (the first hit's triangle per ray, -1 for none),
DIR/t.f64 (its parameter along the ray, in units of the direction's length; inf for none)
and prints one JSON line: build seconds (adding the triangles and the first query, which is when
Open3D builds its BVH), trace seconds (best of REPEAT casts of all rays), and Open3D's version.
"""
import json
import sys
import time

import numpy as np
import open3d as o3d

folder, repeat = sys.argv[1], int(sys.argv[2])
vertices = np.fromfile(folder + "/vertices.f64").reshape(-1, 3).astype(np.float32)
triangles = np.fromfile(folder + "/triangles.i32", dtype=np.int32).reshape(-1, 3).astype(np.uint32)
rays = o3d.core.Tensor(np.fromfile(folder + "/rays.f64").reshape(-1, 6).astype(np.float32))
one = o3d.core.Tensor(np.array([[0, 0, 0, 1, 0, 0]], dtype=np.float32))
build = 1e30
for _ in range(repeat):
    start = time.perf_counter()
    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(o3d.core.Tensor(vertices), o3d.core.Tensor(triangles))
    scene.cast_rays(one)
    build = min(build, time.perf_counter() - start)
trace = 1e30
for _ in range(repeat):
    start = time.perf_counter()
    answer = scene.cast_rays(rays)
    trace = min(trace, time.perf_counter() - start)
ids = answer["primitive_ids"].numpy().astype(np.int64)
ids[ids == o3d.t.geometry.RaycastingScene.INVALID_ID] = -1
ids.tofile(folder + "/ids.i64")
answer["t_hit"].numpy().astype(np.float64).tofile(folder + "/t.f64")
print(json.dumps({"build": build, "trace": trace, "version": o3d.__version__}))
