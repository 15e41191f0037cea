#!/usr/bin/env python3
"""Writes the small assets of tests/texture_scenes/ that demos/models/samples/
does not have: holes.png (an RGBA map with round holes in its alpha, for the
alpha test) and two glTF files of quads whose texture coordinates leave
[0, 1] (wrap modes; a repeated map minified toward the horizon), with their
buffers as data URIs and the sample maps as images. Made from code alone,
CC0 like tools/make_sample_models.py, whose helpers it uses; deterministic.
    python3 tests/texture_scenes/make_assets.py"""
import base64
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
from make_sample_models import Buffer, png  # noqa: E402

SAMPLES = "../../demos/models/samples/"
NEAREST, LINEAR, TRILINEAR = 9728, 9729, 9987
REPEAT, CLAMP, MIRROR = 10497, 33071, 33648


def holes():
    """32 x 32: a warm gradient, alpha 0 in a grid of round holes with ramps at their rims."""
    texels = []
    for y in range(32):
        for x in range(32):
            d = math.hypot(x % 8 - 3.5, y % 8 - 3.5)
            texels += [200 + x, 120 + 3 * y, 40 + 2 * x, max(0, min(255, round((d - 1.5) / 1.5 * 255)))]
    with open(os.path.join(HERE, "holes.png"), "wb") as f:
        f.write(png(32, 32, texels))


def quad(corners, normal, uvs):
    """One quad's mesh: four corners counter-clockwise from the front, OpenGL
    texture coordinates (glTF's top-left origin applied here)."""
    return corners, [normal] * 4, [(s, 1 - t) for s, t in uvs], [0, 1, 2, 0, 2, 3]


def gltf(name, mesh, nodes, materials):
    """A .gltf of one quad mesh drawn by `nodes` ((translation, material) each),
    `materials` as (image, sampler) pairs."""
    buf = Buffer()
    positions, normals, uvs, indices = mesh
    attributes = {"POSITION": buf.add("3f", positions, "VEC3", 5126, 34962, minmax=True),
                  "NORMAL": buf.add("3f", normals, "VEC3", 5126, 34962),
                  "TEXCOORD_0": buf.add("2f", uvs, "VEC2", 5126, 34962)}
    index_accessor = buf.add("H", indices, "SCALAR", 5123, 34963)
    images = sorted({image for image, _ in materials})
    doc = {
        "asset": {"version": "2.0", "generator": "tests/texture_scenes/make_assets.py"},
        "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}],
        "nodes": [{"mesh": m, "translation": list(t)} for t, m in nodes],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": index_accessor, "material": k}]}
                   for k in range(len(materials))],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": k}, "metallicFactor": 0.0,
                                                "roughnessFactor": 1.0}} for k in range(len(materials))],
        "textures": [{"source": images.index(image), "sampler": k} for k, (image, _) in enumerate(materials)],
        "samplers": [dict(zip(("magFilter", "minFilter", "wrapS", "wrapT"), s)) for _, s in materials],
        "images": [{"uri": SAMPLES + image} for image in images],
        "buffers": [{"uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(buf.data)).decode(),
                     "byteLength": len(buf.data)}],
        "bufferViews": buf.views, "accessors": buf.accessors,
    }
    with open(os.path.join(HERE, name), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


def main():
    holes()
    # Unit quads facing +Z, texture coordinates -1 to 2: the wrap modes outside [0, 1].
    square = quad([(-0.5, -0.5, 0), (0.5, -0.5, 0), (0.5, 0.5, 0), (-0.5, 0.5, 0)], (0, 0, 1),
                  [(-1, -1), (2, -1), (2, 2), (-1, 2)])
    gltf("wrap_quads.gltf", square,
         [((-0.56, 0.44, 0), 0), ((0.56, 0.44, 0), 1), ((-0.56, -0.44, 0), 2), ((0.56, -0.44, 0), 3)],
         [("crate.jpg", (LINEAR, LINEAR, REPEAT, REPEAT)), ("crate.jpg", (LINEAR, LINEAR, CLAMP, CLAMP)),
          ("crate.jpg", (LINEAR, LINEAR, MIRROR, MIRROR)), ("checker.png", (NEAREST, NEAREST, MIRROR, REPEAT))])
    # A 20 x 20 floor facing +Y, texture coordinates 0 to 16: minified toward the horizon.
    floor = quad([(-10, 0, 10), (10, 0, 10), (10, 0, -10), (-10, 0, -10)], (0, 1, 0),
                 [(0, 0), (16, 0), (16, 16), (0, 16)])
    gltf("tiled_floor.gltf", floor, [((0, 0, 0), 0)], [("checker.png", (LINEAR, TRILINEAR, REPEAT, REPEAT))])


if __name__ == "__main__":
    main()
