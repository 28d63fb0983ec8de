"""Embree (the `embreex` wheel) on the ray-casting cases beatsim-trace exports.

Usage: python3 embree_peer.py DIR REPEATS

DIR holds `meta.json` ({"cases": [name, ...]}) and per case
`NAME.vertices.f64` (V x 3 little-endian f64), `NAME.triangles.u32`
(T x 3), `NAME.origins.f64` and `NAME.directions.f64` (R x 3). Embree works
in single precision: the arrays are converted to float32 first (outside the
timing). `scene.run` casts the rays one by one in the calling thread
(rtcIntersect1), so the timing is single-threaded; the scene is committed
(the BVH built) by the first run, timed separately as the build.

Prints one JSON object per line per case: build_s (the first run minus a
later run's cast time), cast_s (the median over REPEATS runs), hits, the
primitive id and distance of every ray written to NAME.embree_prim.i32 and
NAME.embree_t.f32 for the caller's agreement check.
"""

import json
import statistics
import sys
import time

import numpy as np
from embreex import rtcore_scene
from embreex.mesh_construction import TriangleMesh


def load(d, name, suffix, dtype):
    return np.fromfile(f"{d}/{name}.{suffix}", dtype=dtype).reshape(-1, 3)


def case(d, name, repeats):
    vertices = load(d, name, "vertices.f64", "<f8").astype(np.float32)
    triangles = load(d, name, "triangles.u32", "<u4").astype(np.int32)
    origins = load(d, name, "origins.f64", "<f8").astype(np.float32)
    directions = load(d, name, "directions.f64", "<f8").astype(np.float32)
    scene = rtcore_scene.EmbreeScene()
    TriangleMesh(scene, vertices, triangles)
    t0 = time.perf_counter()
    first = scene.run(origins, directions, output=1)
    first_s = time.perf_counter() - t0
    casts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = scene.run(origins, directions, output=1)
        casts.append(time.perf_counter() - t0)
    cast_s = statistics.median(casts)
    prim = np.asarray(out["primID"], dtype=np.int32)
    tfar = np.asarray(out["tfar"], dtype=np.float32)
    prim.tofile(f"{d}/{name}.embree_prim.i32")
    tfar.tofile(f"{d}/{name}.embree_t.f32")
    assert np.array_equal(prim, np.asarray(first["primID"], dtype=np.int32))
    return {
        "case": name,
        "triangles": int(triangles.shape[0]),
        "rays": int(origins.shape[0]),
        "build_s": max(first_s - cast_s, 0.0),
        "cast_s": cast_s,
        "hits": int((prim >= 0).sum()),
    }


def main():
    d, repeats = sys.argv[1], int(sys.argv[2])
    meta = json.load(open(f"{d}/meta.json"))
    for name in meta["cases"]:
        print(json.dumps(case(d, name, repeats)), flush=True)


if __name__ == "__main__":
    main()
