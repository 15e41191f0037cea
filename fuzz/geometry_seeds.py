#!/usr/bin/env python3
"""Writes the seed inputs of fuzz_geometry into fuzz/corpus/geometry/, in the
byte layout fuzz_geometry.cpp reads (run it again after changing that layout).

Layout: shape byte (one of the renderer sizes), then per frame: flags (1 two
sided, 2 sRGB, 4 camera follows), shading, reflection, cull, [camera: eye,
target, up, fov, near, far], background, light count and lights, material,
draw count - 1, and per draw: model kind (0 identity, 1 translation, 2 any
matrix) and its values, vertex count, positions, normals kind (0 none, 1 a
wrong count, 2+ one per vertex) and normals, index count, index bytes.
A value is a kind byte (< 128: int16 / 4096, < 208: int16 / 64, < 240: a
special value by index, else 4 raw bytes) and its payload."""
import pathlib
import struct

SPECIAL = {'0': 0, '1e30': 6, '-1e30': 7, 'inf': 12, '-inf': 13, 'nan': 14}


def value(x):
    if isinstance(x, str):
        return bytes([208, SPECIAL[x]])
    if abs(x) < 8 and float(x * 4096).is_integer():
        return bytes([0]) + struct.pack('>h', int(x * 4096))
    return bytes([128]) + struct.pack('>h', int(round(x * 64)))


def values(*xs):
    return b''.join(value(x) for x in xs)


def options(flags=0, shading=2, reflection=0, cull=2, camera=b''):
    return bytes([flags, shading, reflection, cull]) + camera


def light(kind, position=(0, 0, 0), direction=(0, -1, 0), ambient=(0, 0, 0), cutoff=180, exponent=0):
    return (bytes([kind]) + values(*position) + values(*direction) + values(*ambient) + values(1, 1, 1) +
            values(1, 1, 1) + values(1, 0, 0) + values(cutoff, exponent))


LIGHTS = bytes([3]) + light(0, ambient=(0.1, 0.1, 0.1)) + light(1, direction=(-1, -1, -1)) + \
    light(3, position=(0, 0, 2), direction=(0, 0, -1), cutoff=30, exponent=4)
MATERIAL = values(0.2, 0.2, 0.2) + values(0.8, 0.5, 0.3) + values(0.5, 0.5, 0.5) + values(0, 0, 0) + values(8)


def mesh(positions, indices, normals=None, model=b'\x00'):
    out = model + bytes([len(positions)]) + b''.join(values(*p) for p in positions)
    out += bytes([0]) if normals is None else bytes([2]) + b''.join(values(*n) for n in normals)
    return out + bytes([len(indices)]) + bytes(indices)


def frame(draws):
    return values(0, 0, 0) + LIGHTS + MATERIAL + bytes([len(draws) - 1]) + b''.join(draws)


# Shapes, as indices into fuzz_geometry.cpp's sizes table.
S_7x5, S_8x8, S_17x33, S_64x64, S_72x65 = 3, 4, 5, 6, 7
TRIANGLE = [(-1, -1, 0), (1, -1, 0), (0, 1, 0)]
QUAD = [(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)]
CAMERA = values(0, 0, 3, 0, 0, 0, 0, 1, 0, 60, 0.5, 7)
SEEDS = {
    'triangle': bytes([S_64x64]) + options() + frame([mesh(TRIANGLE, [0, 1, 2])]),
    'quad_normals': bytes([S_17x33]) + options(shading=1) +
    frame([mesh(QUAD, [0, 1, 2, 0, 2, 3], normals=[(0, 0, 1)] * 4)]),
    'non_finite': bytes([S_7x5]) + options() +
    frame([mesh([('nan', 0, 0), (1, -1, 0), ('inf', 1, 0), ('1e30', 0, 0), (0, 1, 0)], [0, 1, 2, 1, 3, 4, 1, 2, 4])]),
    'near_plane': bytes([S_64x64]) + options(flags=4, camera=CAMERA) +
    frame([mesh([(-1, -1, 3.2), (1, -1, -1), (0, 1, 2.6)], [0, 1, 2])]),
    'full_model': bytes([S_17x33]) + options(shading=0) +
    frame([mesh(TRIANGLE, [0, 1, 2], model=bytes([2]) + values(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, -0.5, 0, 0, -0.1, 0.001))]),
    'bad_index': bytes([S_8x8]) + options() +
    frame([mesh(TRIANGLE, [0, 1, 2]), mesh(TRIANGLE, [0, 1, 250, 0xde, 0xad, 0xbe, 0xef])]),
    'two_frames': bytes([S_72x65]) + options(shading=1, cull=0) + frame([mesh(TRIANGLE, [0, 2, 1])]) +
    options(reflection=1) + frame([mesh(TRIANGLE, [0, 1, 2])]),
}

folder = pathlib.Path(__file__).parent / 'corpus' / 'geometry'
for name, data in SEEDS.items():
    (folder / name).write_bytes(data)
