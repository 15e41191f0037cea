#!/usr/bin/env python3
"""Writes the sample models of demos/models/samples/ (its README says what
each shows): procedural, made here, so they carry no third-party license
(CC0). Python's standard library only, and gcc with Debian's
stb_image_write for the one JPEG (Python has no JPEG encoder).
    python3 tools/make_sample_models.py [OUT_DIR]   (default demos/models/samples)
The output is deterministic: running it again gives the same bytes."""
import base64
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import zlib


def png(width, height, rgba):
    """An 8-bit RGBA PNG of rows given top first (a flat list of bytes)."""
    raw = b"".join(b"\0" + bytes(rgba[y * width * 4:(y + 1) * width * 4]) for y in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def jpeg(width, height, rgba, path):
    """A JPEG through stb_image_write (quality 90), compiled on the fly."""
    source = r'''
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#include <stdio.h>
#include <stdlib.h>
int main(int argc, char** argv) {
    int w = atoi(argv[1]), h = atoi(argv[2]);
    unsigned char* p = malloc((size_t)w * h * 4);
    if (fread(p, 4, (size_t)w * h, stdin) != (size_t)w * h) return 1;
    return stbi_write_jpg(argv[3], w, h, 4, p, 90) ? 0 : 1;
}
'''
    with tempfile.TemporaryDirectory() as folder:
        c_file, exe = os.path.join(folder, "jpeg.c"), os.path.join(folder, "jpeg")
        with open(c_file, "w") as f:
            f.write(source)
        subprocess.run(["gcc", "-O1", "-o", exe, c_file, "-lm"], check=True)
        subprocess.run([exe, str(width), str(height), path], input=bytes(rgba), check=True)


def checker(size, cells, a, b):
    out = []
    for y in range(size):
        for x in range(size):
            c = a if ((x * cells // size) + (y * cells // size)) % 2 == 0 else b
            out += c
    return out


def cube(size):
    """24 vertices (4 per face), face normals, each face's texture coordinates
    with (0, 0) at its lower left seen from outside (glTF's top-left origin
    is applied by the caller)."""
    h = size / 2
    faces = [  # normal, right, up
        ((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
        ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
        ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
    ]
    positions, normals, uvs, indices = [], [], [], []
    for n, r, u in faces:
        base = len(positions)
        for s, t in ((0, 0), (1, 0), (1, 1), (0, 1)):
            positions.append(tuple(h * (n[k] + (2 * s - 1) * r[k] + (2 * t - 1) * u[k]) for k in range(3)))
            normals.append(n)
            uvs.append((s, t))
        indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    return positions, normals, uvs, indices


def torus(major, minor, rings, sides):
    positions, normals, uvs, indices = [], [], [], []
    for i in range(rings + 1):
        u = 2 * math.pi * i / rings
        for j in range(sides + 1):
            v = 2 * math.pi * j / sides
            positions.append(((major + minor * math.cos(v)) * math.cos(u), minor * math.sin(v),
                              -(major + minor * math.cos(v)) * math.sin(u)))
            normals.append((math.cos(v) * math.cos(u), math.sin(v), -math.cos(v) * math.sin(u)))
            uvs.append((i / rings, j / sides))
    row = sides + 1
    for i in range(rings):
        for j in range(sides):
            a = i * row + j
            indices += [a, a + row, a + row + 1, a, a + row + 1, a + 1]
    return positions, normals, uvs, indices


class Buffer:
    """glTF buffer views and accessors, appended to one binary buffer."""

    def __init__(self):
        self.data, self.views, self.accessors = bytearray(), [], []

    def add(self, fmt, rows, kind, component, target=None, minmax=False):
        while len(self.data) % 4:
            self.data.append(0)
        offset = len(self.data)
        for row in rows:
            self.data += struct.pack("<" + fmt, *(row if isinstance(row, tuple) else (row,)))
        view = {"buffer": 0, "byteOffset": offset, "byteLength": len(self.data) - offset}
        if target:
            view["target"] = target
        self.views.append(view)
        accessor = {"bufferView": len(self.views) - 1, "componentType": component, "count": len(rows), "type": kind}
        if minmax:
            accessor["min"] = [min(r[k] for r in rows) for k in range(3)]
            accessor["max"] = [max(r[k] for r in rows) for k in range(3)]
        self.accessors.append(accessor)
        return len(self.accessors) - 1

    def image(self, data):
        while len(self.data) % 4:
            self.data.append(0)
        self.views.append({"buffer": 0, "byteOffset": len(self.data), "byteLength": len(data)})
        self.data += data
        return len(self.views) - 1


def mesh_accessors(buf, mesh, colors=None):
    positions, normals, uvs, indices = mesh
    attributes = {
        "POSITION": buf.add("3f", positions, "VEC3", 5126, 34962, minmax=True),
        "NORMAL": buf.add("3f", normals, "VEC3", 5126, 34962),
        # glTF's texture origin is the image's top left.
        "TEXCOORD_0": buf.add("2f", [(s, 1 - t) for s, t in uvs], "VEC2", 5126, 34962),
    }
    if colors:
        attributes["COLOR_0"] = buf.add("4B", colors, "VEC4", 5121, 34962)
        buf.accessors[-1]["normalized"] = True
    return attributes, buf.add("H", indices, "SCALAR", 5123, 34963)


def textured_gltf(out):
    """checker_cube.gltf: a cube with a PNG checker (trilinear with mipmaps,
    repeat), a .bin buffer and an external PNG, turned 45 degrees by its node."""
    buf = Buffer()
    attributes, indices = mesh_accessors(buf, cube(1.0))
    texture = checker(64, 8, (230, 180, 40, 255), (40, 60, 140, 255))
    with open(os.path.join(out, "checker.png"), "wb") as f:
        f.write(png(64, 64, texture))
    doc = {
        "asset": {"version": "2.0", "generator": "tools/make_sample_models.py"},
        "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "rotation": [0.0, 0.3826834, 0.0, 0.9238795]}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices, "material": 0}]}],
        "materials": [{"name": "checker", "pbrMetallicRoughness": {
            "baseColorTexture": {"index": 0}, "metallicFactor": 0.0, "roughnessFactor": 0.5}}],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 10497}],
        "images": [{"uri": "checker.png"}],
        "buffers": [{"uri": "checker_cube.bin", "byteLength": len(buf.data)}],
        "bufferViews": buf.views, "accessors": buf.accessors,
    }
    with open(os.path.join(out, "checker_cube.bin"), "wb") as f:
        f.write(buf.data)
    with open(os.path.join(out, "checker_cube.gltf"), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")


def glb(out):
    """rings.glb: two nodes sharing one torus mesh (the child turned and
    scaled), an embedded PNG stripe texture (bilinear, clamp and mirror), a
    metal-ish material, and a blended, double-sided glass torus with vertex
    colors placed by a matrix."""
    buf = Buffer()
    ring = torus(0.7, 0.2, 32, 16)
    attributes, indices = mesh_accessors(buf, ring)
    colors = [(int(255 * (0.5 + 0.5 * math.cos(2 * math.pi * s))), int(255 * t), 200, 255) for s, t in ring[2]]
    glass_attributes, glass_indices = mesh_accessors(buf, ring, colors)
    stripes = []
    for y in range(32):
        for x in range(32):
            stripes += (200, 60, 50, 255) if (y // 4) % 2 == 0 else (240, 235, 220, 255)
    image_view = buf.image(png(32, 32, stripes))
    doc = {
        "asset": {"version": "2.0", "generator": "tools/make_sample_models.py"},
        "scene": 0, "scenes": [{"nodes": [0, 2]}],
        "nodes": [
            {"mesh": 0, "children": [1]},
            {"mesh": 0, "translation": [0, 0, 0], "rotation": [0.7071068, 0, 0, 0.7071068], "scale": [0.6, 0.6, 0.6]},
            {"mesh": 1, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0.9, 0, 1]},
        ],
        "meshes": [
            {"name": "ring", "primitives": [{"attributes": attributes, "indices": indices, "material": 0}]},
            {"name": "glass", "primitives": [{"attributes": glass_attributes, "indices": glass_indices, "material": 1}]},
        ],
        "materials": [
            {"name": "striped metal", "pbrMetallicRoughness": {
                "baseColorTexture": {"index": 0}, "metallicFactor": 0.6, "roughnessFactor": 0.35}},
            {"name": "glass", "alphaMode": "BLEND", "doubleSided": True, "pbrMetallicRoughness": {
                "baseColorFactor": [0.8, 0.9, 1.0, 0.4], "metallicFactor": 0.0, "roughnessFactor": 0.1}},
        ],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"minFilter": 9729, "wrapS": 33071, "wrapT": 33648}],
        "images": [{"bufferView": image_view, "mimeType": "image/png"}],
        "buffers": [{"byteLength": len(buf.data)}],
        "bufferViews": buf.views, "accessors": buf.accessors,
    }
    write_glb(os.path.join(out, "rings.glb"), doc, buf)


def write_glb(path, doc, buf):
    """A GLB of the JSON `doc` and `buf`'s data as its binary chunk."""
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    body = bytes(buf.data) + b"\0" * (-len(buf.data) % 4)
    total = 12 + 8 + len(text) + 8 + len(body)
    with open(path, "wb") as f:
        f.write(b"glTF" + struct.pack("<II", 2, total) + struct.pack("<I", len(text)) + b"JSON" + text +
                struct.pack("<I", len(body)) + b"BIN\0" + body)


def obj_mtl(out):
    """crate.obj + crate.mtl + crate.jpg: a box with a JPEG wood-like texture
    (vt), and a lid with its own material (usemtl), plus vertex colors."""
    size = 64
    wood = []
    for y in range(size):
        for x in range(size):
            grain = 0.5 + 0.5 * math.sin(x * 0.6 + 3 * math.sin(y * 0.15))
            board = 0.8 if (y // 16) % 2 else 1.0
            wood += (int((120 + 80 * grain) * board), int((75 + 50 * grain) * board), int((35 + 20 * grain) * board), 255)
    jpeg(size, size, wood, os.path.join(out, "crate.jpg"))
    with open(os.path.join(out, "crate.mtl"), "w") as f:
        f.write("# Materials of crate.obj (tools/make_sample_models.py)\n"
                "newmtl wood\nKa 1 1 1\nKd 1 1 1\nKs 0.05 0.05 0.05\nNs 10\nmap_Kd crate.jpg\n\n"
                "newmtl lid\nKa 0.6 0.1 0.1\nKd 0.6 0.1 0.1\nKs 0.5 0.5 0.5\nNs 60\n")
    positions, normals, uvs, indices = cube(1.0)
    lines = ["# A crate: a textured box and a red lid (tools/make_sample_models.py)", "mtllib crate.mtl"]
    for p in positions:
        lines.append("v %.4f %.4f %.4f" % p)
    lid = [(x * 1.1, 0.5 + 0.05 + y * 0.1, z * 1.1) for x, y, z in cube(1.0)[0]]
    for k, p in enumerate(lid):
        # Vertex colors: a light gradient over the lid.
        lines.append("v %.4f %.4f %.4f %.3f %.3f %.3f" % (p + (1.0, 0.8 + 0.2 * (k % 2), 0.8)))
    for uv in uvs:
        lines.append("vt %.4f %.4f" % uv)
    for n in normals[::4]:
        lines.append("vn %d %d %d" % n)
    lines.append("usemtl wood")
    for face in range(6):
        a = 4 * face
        lines.append("f " + " ".join("%d/%d/%d" % (a + k + 1, a + k + 1, face + 1) for k in range(4)))
    lines.append("usemtl lid")
    for face in range(6):
        a = 24 + 4 * face
        lines.append("f " + " ".join("%d//%d" % (a + k + 1, face + 1) for k in range(4)))
    with open(os.path.join(out, "crate.obj"), "w") as f:
        f.write("\n".join(lines) + "\n")


def ply(out):
    """rainbow_sphere.ply: a binary little-endian sphere with per-vertex
    uchar colors (a hue sweep around it, white at the poles), no normals (the
    reader computes them). Every point of the surface is one vertex: the
    seam column and the poles are shared, not repeated, so the normals the
    reader averages over a vertex's faces are smooth across them (a
    repeated column showed as a lit seam)."""
    stacks, slices = 16, 32
    vertices = [((0.0, 1.0, 0.0), [255, 255, 255])]
    for i in range(1, stacks):
        theta = math.pi * i / stacks
        for j in range(slices):
            phi = 2 * math.pi * j / slices
            p = (math.sin(theta) * math.sin(phi), math.cos(theta), math.sin(theta) * math.cos(phi))
            hue = j / slices
            rgb = [int(255 * (0.5 + 0.5 * math.cos(2 * math.pi * (hue - k / 3)))) for k in range(3)]
            vertices.append((p, rgb))
    vertices.append(((0.0, -1.0, 0.0), [255, 255, 255]))
    south = len(vertices) - 1

    def ring(i, j):  # vertex j (mod slices) of ring i, 1 <= i < stacks
        return 1 + (i - 1) * slices + j % slices

    faces = [(0, ring(1, j), ring(1, j + 1)) for j in range(slices)]
    for i in range(1, stacks - 1):
        for j in range(slices):
            faces.append((ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)))
    faces += [(ring(stacks - 1, j), south, ring(stacks - 1, j + 1)) for j in range(slices)]
    header = ("ply\nformat binary_little_endian 1.0\ncomment tools/make_sample_models.py\n"
              "element vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
              "property uchar red\nproperty uchar green\nproperty uchar blue\n"
              "element face %d\nproperty list uchar int vertex_indices\nend_header\n" % (len(vertices), len(faces)))
    body = b"".join(struct.pack("<3f3B", *p, *c) for p, c in vertices)
    body += b"".join(struct.pack("<B%di" % len(f), len(f), *f) for f in faces)
    with open(os.path.join(out, "rainbow_sphere.ply"), "wb") as f:
        f.write(header.encode() + body)


def stl(out):
    """stepped_pyramid.stl: a binary STL of three stacked boxes, as a slicer
    would take it (faceted, normals from the file)."""
    triangles = []
    for level in range(3):
        positions, normals, _, indices = cube(1.0)
        s, y = 1.0 - 0.3 * level, 0.25 + 0.5 * level
        for t in range(0, len(indices), 3):
            corners = [positions[indices[t + k]] for k in range(3)]
            corners = [(c[0] * s, c[1] * 0.5 + y, c[2] * s) for c in corners]
            triangles.append((normals[indices[t]], corners))
    with open(os.path.join(out, "stepped_pyramid.stl"), "wb") as f:
        f.write(b"stepped pyramid, tools/make_sample_models.py".ljust(80, b" "))
        f.write(struct.pack("<I", len(triangles)))
        for n, corners in triangles:
            f.write(struct.pack("<3f", *n) + b"".join(struct.pack("<3f", *c) for c in corners) + b"\0\0")


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "demos", "models", "samples")
    os.makedirs(out, exist_ok=True)
    textured_gltf(out)
    glb(out)
    obj_mtl(out)
    ply(out)
    stl(out)


if __name__ == "__main__":
    main()
