#!/usr/bin/env python3
"""Writes the benchmark model of `bench/compare`'s textured view row: a GLB
of a finely divided torus (256 x 196 quads: 100,352 triangles, 50,629
vertices) with normals, texture coordinates and an embedded 512 x 512 PNG
map (trilinear, repeat, four times around the ring), made from code alone
with tools/make_sample_models.py's helpers, so no big binary is committed.
Deterministic.
    python3 bench/make_textured_glb.py OUT.glb"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from make_sample_models import Buffer, mesh_accessors, png, torus, write_glb  # noqa: E402

RINGS, SIDES, SIZE = 256, 196, 512


def pattern():
    """Tiles with a gradient and thin grout, a mix of edges and smooth areas."""
    texels = []
    for y in range(SIZE):
        for x in range(SIZE):
            grout = x % 64 < 3 or y % 64 < 3
            shade = 0.5 + 0.5 * math.sin(x * 0.05) * math.cos(y * 0.03)
            texels += (30, 30, 35, 255) if grout else (int(90 + 140 * shade), int(60 + 90 * shade), 50, 255)
    return texels


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    positions, normals, uvs, indices = torus(1.0, 0.35, RINGS, SIDES)
    buf = Buffer()
    attributes, index_accessor = mesh_accessors(buf, (positions, normals, [(4 * s, t) for s, t in uvs], indices))
    image_view = buf.image(png(SIZE, SIZE, pattern()))
    doc = {
        "asset": {"version": "2.0", "generator": "bench/make_textured_glb.py"},
        "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "rotation": [0.3826834, 0.0, 0.0, 0.9238795]}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": index_accessor, "material": 0}]}],
        "materials": [{"name": "tiles", "pbrMetallicRoughness": {
            "baseColorTexture": {"index": 0}, "metallicFactor": 0.1, "roughnessFactor": 0.5}}],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}],
        "images": [{"bufferView": image_view, "mimeType": "image/png"}],
        "buffers": [{"byteLength": len(buf.data)}],
        "bufferViews": buf.views, "accessors": buf.accessors,
    }
    write_glb(sys.argv[1], doc, buf)


if __name__ == "__main__":
    main()
