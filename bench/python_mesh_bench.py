#!/usr/bin/env python3
"""A numpy mesh from Python (python/README.md, "Meshes"): what raster.Mesh
and Scene.add_object cost on a large mesh, and its render at 512x512.

    PYTHONPATH=build-python/python /usr/bin/python3 bench/python_mesh_bench.py [--rounds 15] [--threads 1]

The mesh is a UV sphere of 262,144 triangles (256 stacks, 512 slices,
131,841 vertices) with normals, uvs and RGBA colors, made by numpy. Each
round times, in turn: raster.Mesh(positions, indices, normals, uvs,
colors), scene.add_object(mesh, ...) and renderer.render(scene) on a new
scene; then the same without normals (computed from the faces). Prints
the median of each step in milliseconds.
"""
import argparse
import statistics
import time

import numpy as np

import raster

STACKS, SLICES = 256, 512


def sphere_arrays():
    theta, phi = np.meshgrid(np.linspace(0, np.pi, STACKS + 1), np.linspace(0, 2 * np.pi, SLICES + 1), indexing="ij")
    normals = np.stack([np.sin(theta) * np.cos(phi), np.cos(theta), -np.sin(theta) * np.sin(phi)], -1).reshape(-1, 3)
    a = (np.arange(STACKS)[:, None] * (SLICES + 1) + np.arange(SLICES)[None, :]).reshape(-1)
    quads = np.stack([a, a + SLICES + 1, a + SLICES + 2, a, a + SLICES + 2, a + 1], -1)
    uvs = np.stack([phi / (2 * np.pi), 1 - theta / np.pi], -1).reshape(-1, 2)
    colors = np.concatenate([0.5 + 0.5 * normals, np.ones((len(normals), 1))], 1)
    f32 = lambda x: np.ascontiguousarray(x, np.float32)
    return f32(normals * 0.9), quads.reshape(-1, 3).astype(np.uint32), f32(normals), f32(uvs), f32(colors)


def empty_scene():
    return raster.scene_from_dict({
        "format": 1,
        "image": {"width": 512, "height": 512, "background": [0.1, 0.1, 0.1]},
        "camera": {"eye": [0, 0.5, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 45},
        "lights": [{"type": "ambient", "color": [0.2, 0.2, 0.2]},
                   {"type": "directional", "direction": [-1, -1, -1], "color": [1, 1, 1]}],
        "materials": {"clay": {"diffuse": [0.8, 0.6, 0.5]}},
        # The format wants an object: a tiny cube behind the camera.
        "objects": [{"mesh": {"cube": {"size": 0.01}}, "material": "clay", "transform": {"translate": [0, 0, 5]}}],
    })


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=15)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    positions, indices, normals, uvs, colors = sphere_arrays()
    renderer = raster.Renderer(512, 512, threads=args.threads)
    cases = {"normals given": dict(normals=normals, uvs=uvs, colors=colors), "normals computed": {}}
    for name, extra in cases.items():
        times = {"Mesh": [], "add_object": [], "render": []}
        for _ in range(args.rounds):
            scene = empty_scene()
            t0 = time.perf_counter()
            mesh = raster.Mesh(positions, indices, **extra)
            t1 = time.perf_counter()
            scene.add_object(mesh, "clay")
            t2 = time.perf_counter()
            renderer.render(scene)
            t3 = time.perf_counter()
            for key, t in zip(times, (t1 - t0, t2 - t1, t3 - t2)):
                times[key].append(t * 1e3)
        medians = {k: statistics.median(v) for k, v in times.items()}
        print("%s (%d triangles, %d vertices, %d threads, medians of %d): %s, total %.2f ms" %
              (name, len(indices), len(positions), renderer.threads, args.rounds,
               ", ".join("%s %.2f ms" % kv for kv in medians.items()), sum(medians.values())))


if __name__ == "__main__":
    main()
