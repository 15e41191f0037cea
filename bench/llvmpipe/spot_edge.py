#!/usr/bin/env python3
"""Where is a pixel relative to a spot light's cone, in double precision?

Usage: bench/llvmpipe/spot_edge.py SCENE.json X,Y [X,Y ...]

For each pixel center, casts the camera ray (the scene format's look-at
camera and symmetric perspective), intersects it with the triangles of every
sphere object (built as docs/scene-format.md prescribes, without rounding to
float), and prints cos(angle to the spot axis) - cos(cutoff) for every spot
light: positive is inside the cone. docs/llvmpipe.md uses it for the pixels of
bench/scenes/sphere_grid.json on which Raster and llvmpipe disagree.
Only translated spheres are handled (what that scene has).
"""
import json
import math
import sys


def sub(a, b): return [x - y for x, y in zip(a, b)]
def dot(a, b): return sum(x * y for x, y in zip(a, b))
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def unit(a): return [x / math.sqrt(dot(a, a)) for x in a]


def camera_ray(scene, px, py):
    w, h = scene["image"]["width"], scene["image"]["height"]
    cam = scene["camera"]
    eye, target, up = cam["eye"], cam["target"], cam.get("up", [0, 1, 0])
    forward = unit(sub(target, eye))
    right = unit(cross(forward, up))
    true_up = cross(right, forward)
    t = math.tan(math.radians(cam.get("fov_y", 45)) / 2)
    x = (2 * px / w - 1) * t * w / h
    y = (1 - 2 * py / h) * t
    return eye, unit([forward[k] + x * right[k] + y * true_up[k] for k in range(3)])


def sphere_triangles(radius, stacks, slices, center):
    vertices = []
    for i in range(stacks + 1):
        theta = math.pi * i / stacks
        for j in range(slices + 1):
            phi = 2 * math.pi * j / slices
            n = [math.sin(theta) * math.sin(phi), math.cos(theta), math.sin(theta) * math.cos(phi)]
            vertices.append([radius * n[k] + center[k] for k in range(3)])
    row = slices + 1
    for i in range(stacks):
        for j in range(slices):
            a = i * row + j
            yield vertices[a], vertices[a + row], vertices[a + row + 1]
            yield vertices[a], vertices[a + row + 1], vertices[a + 1]


def nearest_hit(origin, d, scene):
    best = None
    for obj in scene["objects"]:
        sphere = obj["mesh"].get("sphere") if isinstance(obj["mesh"], dict) else None
        if sphere is None:
            continue
        center = obj.get("transform", {}).get("translate", [0, 0, 0])
        for p0, p1, p2 in sphere_triangles(sphere["radius"], sphere["stacks"], sphere["slices"], center):
            e1, e2 = sub(p1, p0), sub(p2, p0)
            pv = cross(d, e2)
            det = dot(e1, pv)
            if abs(det) < 1e-18:
                continue
            tv = sub(origin, p0)
            u = dot(tv, pv) / det
            qv = cross(tv, e1)
            v = dot(d, qv) / det
            s = dot(e2, qv) / det
            if u >= 0 and v >= 0 and u + v <= 1 and s > 0 and (best is None or s < best):
                best = s
    return None if best is None else [origin[k] + best * d[k] for k in range(3)]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    scene = json.load(open(sys.argv[1]))
    spots = [light for light in scene["lights"] if light["type"] == "spot"]
    for arg in sys.argv[2:]:
        px, py = (int(v) for v in arg.split(","))
        origin, d = camera_ray(scene, px + 0.5, py + 0.5)
        p = nearest_hit(origin, d, scene)
        if p is None:
            print(f"pixel ({px}, {py}): no sphere")
            continue
        for spot in spots:
            l = unit(sub(spot["position"], p))
            cos_angle = -dot(l, unit(spot["direction"]))
            margin = cos_angle - math.cos(math.radians(spot["cutoff"]))
            print(f"pixel ({px}, {py}): cos(angle) - cos(cutoff) = {margin:+.3e} "
                  f"({'inside' if margin >= 0 else 'outside'})")


if __name__ == "__main__":
    main()
