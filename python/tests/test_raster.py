"""The Python package against the C++ library's own goldens and rules:
pictures, zero-copy views, numpy input checks, errors, threads, leaks."""
import gc
import json
import os
import pathlib
import struct
import sys
import threading
import zlib

import numpy as np
import pytest

import raster

ROOT = pathlib.Path(os.environ.get("RASTER_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SCENES = sorted((ROOT / "tests/scenes").glob("*.json"))


def read_png(path):
    """An 8-bit RGB or RGBA non-interlaced PNG (what write_png writes) as
    (H, W, 4) uint8: an independent reader, zlib and the five row filters."""
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, color_type, _, _, interlace = header
    assert depth == 8 and color_type in (2, 6) and interlace == 0
    channels = 4 if color_type == 6 else 3
    raw = zlib.decompress(idat)
    stride = width * channels
    out = np.zeros((height, stride), np.int32)
    prev = np.zeros(stride, np.int32)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1).astype(np.int32)
        if kind == 0:
            row = line
        elif kind == 1:  # Sub: a running sum of each channel along the row
            row = np.cumsum(line.reshape(width, channels), axis=0).reshape(stride) & 255
        elif kind == 2:
            row = (line + prev) & 255
        else:  # Average and Paeth depend on the reconstructed left pixel: pixel by pixel
            row = np.zeros(stride, np.int32)
            for x in range(stride):
                a = int(row[x - channels]) if x >= channels else 0
                b = int(prev[x])
                c = int(prev[x - channels]) if x >= channels else 0
                if kind == 3:
                    p = (a + b) // 2
                else:
                    pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                    p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                row[x] = (int(line[x]) + p) & 255
        out[y] = row
        prev = row
    pixels = out.reshape(height, width, channels).astype(np.uint8)
    if channels == 3:
        pixels = np.dstack([pixels, np.full((height, width), 255, np.uint8)])
    return pixels


def triangle_mesh():
    positions = np.array([[-1, -1, 0], [1, -1, 0], [0, 1, 0]], np.float32)
    indices = np.array([[0, 1, 2]], np.uint32)
    return raster.Mesh(positions, indices)


def small_scene():
    return raster.scene_from_dict({
        "format": 1,
        "image": {"width": 64, "height": 48, "background": [0.1, 0.2, 0.3]},
        "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 45},
        "lights": [{"type": "ambient", "color": [0.2, 0.2, 0.2]},
                   {"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]}],
        "materials": {"red": {"diffuse": [0.9, 0.1, 0.1]}},
        # The format wants one object at least: a small ball off to the side,
        # away from the pixels the tests read.
        "objects": [{"mesh": {"sphere": {"radius": 0.1, "stacks": 6, "slices": 8}}, "material": "red",
                     "transform": {"translate": [1.2, 0.8, 0]}}],
    })


@pytest.mark.parametrize("path", SCENES, ids=[p.stem for p in SCENES])
def test_every_test_scene_matches_its_golden(path):
    scene = raster.load_scene(path)
    color = raster.render(scene).color
    golden = read_png(ROOT / "tests/golden" / (path.stem + ".png"))
    assert color.shape == golden.shape and color.dtype == np.uint8
    diff = np.abs(color.astype(int) - golden.astype(int))
    assert diff.max() <= 2  # the C++ image test's tolerance (tests/test_images.cpp)
    assert np.count_nonzero(diff.max(axis=2)) <= color.shape[0] * color.shape[1] // 1000


def test_write_png_is_the_view(tmp_path):
    renderer = raster.Renderer(64, 48)
    frame = renderer.render(small_scene())
    renderer.write_png(tmp_path / "out.png")
    assert np.array_equal(read_png(tmp_path / "out.png"), frame.color)


def test_views_are_zero_copy_and_follow_the_renderer():
    scene = small_scene()
    scene.add_object(triangle_mesh(), "red")
    renderer = raster.Renderer(64, 48, threads=1)
    first = renderer.render(scene)
    color, depth = first.color, first.depth
    assert color.shape == (48, 64, 4) and depth.shape == (48, 64) and depth.dtype == np.float32
    assert not color.flags.writeable and not depth.flags.writeable
    assert color.__array_interface__["data"][0] == first.color.__array_interface__["data"][0]
    center = color[24, 32].copy()
    assert center[0] > 100 and center[3] == 255  # the red triangle
    assert depth[24, 32] < 1.0 and depth[0, 0] == 1.0
    # The next render overwrites the same memory in place.
    renderer.render(small_scene())
    assert not np.array_equal(color[24, 32], center)
    assert depth[24, 32] == 1.0
    # A view keeps its renderer alive.
    del renderer, first
    gc.collect()
    assert color[0, 0, 3] == 255


def test_camera_matrices():
    scene = small_scene()
    frame = raster.render(scene)
    K = frame.K
    assert K.shape == (3, 3) and K[2, 2] == 1.0 and K[1, 0] == 0.0
    assert K[0, 2] == pytest.approx(31.5) and K[1, 2] == pytest.approx(23.5)
    fy = 24.0 / np.tan(np.radians(22.5))
    assert K[1, 1] == pytest.approx(fy, rel=1e-5) and K[0, 0] == pytest.approx(fy, rel=1e-5)
    w2c, c2w = frame.world_to_camera, frame.camera_to_world
    assert np.allclose(w2c @ c2w, np.eye(4), atol=1e-6)
    assert np.allclose(c2w[:3, 3], [0, 0, 3], atol=1e-6)


def test_depth_unprojects_to_the_triangle_plane():
    scene = small_scene()
    scene.add_object(triangle_mesh(), "red")
    frame = raster.render(scene)
    y, x = 24, 32
    d = float(frame.depth[y, x])
    near, far = frame.near, frame.far
    z = near * far / (far - d * (far - near))  # window depth to camera distance along the axis
    u, v = x, y  # OpenCV pixel of the pixel's center
    ray = np.linalg.inv(frame.K) @ np.array([u, v, 1.0])
    point = frame.camera_to_world @ np.append(ray * z, 1.0)
    assert abs(point[2]) < 1e-3


def test_camera_depth_is_the_window_depth_unprojected():
    scene = small_scene()
    scene.add_object(triangle_mesh(), "red")
    frame = raster.render(scene)
    z = frame.camera_depth()
    assert z.shape == frame.depth.shape and z.dtype == np.float32
    drawn = frame.depth < 1
    assert np.isinf(z[~drawn]).all() and drawn.any()
    near, far = frame.near, frame.far
    expected = near * far / (far - frame.depth[drawn].astype(np.float64) * (far - near))
    assert np.allclose(z[drawn], expected, rtol=1e-6)
    camera = json.loads(frame.camera_json())
    assert camera["width"] == z.shape[1] and np.allclose(camera["K"], frame.K)


def test_outputs_are_views_of_ids_and_normals_at_the_pixel_centers():
    scene = small_scene()
    scene.add_object(triangle_mesh(), "red")  # object 2, after the small ball
    plain = raster.render(scene)
    assert plain.normal is None and plain.object_id is None and plain.triangle_id is None
    for samples in (1, 16):
        scene.samples = samples
        frame = raster.render(scene, normal=True, object_id=True, triangle_id=True)
        ids, triangles, normal = frame.object_id, frame.triangle_id, frame.normal
        assert ids.shape == (48, 64) and ids.dtype == np.uint32 and not ids.flags.writeable
        assert normal.shape == (48, 64, 3) and normal.dtype == np.float32
        assert ids[24, 32] == 2 and triangles[24, 32] == 0 and ids[0, 0] == 0
        assert triangles[0, 0] == 2**32 - 1
        # The triangle faces +Z: its normal; the background's is 0.
        assert np.allclose(normal[ids == 2], [0, 0, 1], atol=1e-6)
        assert not normal[ids == 0].any()
        assert set(np.unique(ids)) == {0, 1, 2}
        if samples == 1:
            one = ids.copy()
        else:
            assert np.array_equal(ids, one)  # never averaged: exact under anti-aliasing


def test_mesh_input_is_checked():
    good = np.zeros((3, 3), np.float32)
    tri = np.array([[0, 1, 2]], np.uint32)
    with pytest.raises(TypeError, match="positions: expected dtype float32, got float64"):
        raster.Mesh(good.astype(np.float64), tri)
    with pytest.raises(TypeError, match="indices: expected dtype uint32"):
        raster.Mesh(good, tri.astype(np.int64))
    with pytest.raises(ValueError, match=r"positions: expected shape \(N, 3\)"):
        raster.Mesh(np.zeros((3, 2), np.float32), tri)
    with pytest.raises(ValueError, match="C-contiguous"):
        raster.Mesh(np.zeros((3, 6), np.float32)[:, ::2], tri)
    bad = good.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"positions\[1\]: expected finite values"):
        raster.Mesh(bad, tri)
    with pytest.raises(ValueError, match=r"indices\[0\]: vertex 3 does not exist"):
        raster.Mesh(good, np.array([[0, 1, 3]], np.uint32))
    with pytest.raises(ValueError, match="normals: expected one per position"):
        raster.Mesh(good, tri, normals=np.zeros((2, 3), np.float32))
    with pytest.raises(ValueError, match=r"uvs: expected shape \(N, 2\)"):
        raster.Mesh(good, tri, uvs=np.zeros((3, 3), np.float32))
    with pytest.raises(ValueError, match=r"colors: expected shape \(N, 3\) or \(N, 4\)"):
        raster.Mesh(good, tri, colors=np.zeros((3, 2), np.float32))
    with pytest.raises(ValueError, match="colors: expected one per position"):
        raster.Mesh(good, tri, colors=np.zeros((2, 4), np.float32))
    with pytest.raises(ValueError, match=r"uvs\[1\]: expected finite"):
        raster.Mesh(good, tri, uvs=np.array([[0, 0], [np.inf, 0], [1, 1]], np.float32))
    attributed = raster.Mesh(good, tri, uvs=np.zeros((3, 2), np.float32), colors=np.ones((3, 3), np.float32))
    assert attributed.has_uvs and attributed.has_colors
    mesh = raster.Mesh(good, tri)
    assert not mesh.has_uvs and not mesh.has_colors
    assert (mesh.vertex_count, mesh.triangle_count) == (3, 1)
    with pytest.raises(KeyError, match="no material named 'blue'"):
        small_scene().add_object(mesh, "blue")


def grid_mesh_arrays(rows=24, columns=32):
    """A wavy sheet facing the camera: positions, indices, normals, uvs, RGBA colors as numpy makes them."""
    y, x = np.mgrid[0:rows + 1, 0:columns + 1].astype(np.float32)
    u, v = x / columns, y / rows
    positions = np.stack([u * 2 - 1, v * 1.6 - 0.8, 0.2 * np.sin(6 * u) * np.cos(4 * v)], -1).reshape(-1, 3)
    a = (np.arange(rows)[:, None] * (columns + 1) + np.arange(columns)[None, :]).reshape(-1)
    quads = np.stack([a, a + 1, a + columns + 2, a, a + columns + 2, a + columns + 1], -1)
    indices = quads.reshape(-1, 3).astype(np.uint32)
    normals = np.tile(np.array([0, 0, 1], np.float32), (len(positions), 1))
    uvs = np.stack([u, v], -1).reshape(-1, 2)
    colors = np.concatenate([np.stack([u, v, 1 - u], -1).reshape(-1, 3), np.ones((len(positions), 1), np.float32)], 1)
    return [np.ascontiguousarray(a, np.float32) if a.dtype != np.uint32 else a
            for a in (positions, indices, normals, uvs, colors)]


def render_mesh(mesh, renderer=None):
    scene = small_scene()
    scene.add_object(mesh, "red")
    renderer = renderer or raster.Renderer(64, 48, threads=1)
    return renderer.render(scene).color.copy()


def test_a_mesh_views_its_numpy_arrays_without_copying():
    positions, indices, normals, uvs, colors = grid_mesh_arrays()
    counts = [sys.getrefcount(a) for a in (positions, indices, normals, uvs, colors)]
    mesh = raster.Mesh(positions, indices, normals=normals, uvs=uvs, colors=colors)
    assert mesh.positions is positions and mesh.indices is indices and mesh.normals is normals
    assert mesh.uvs is uvs and mesh.colors is colors
    # The mesh holds a reference to each array (and lets it go with itself).
    assert [sys.getrefcount(a) for a in (positions, indices, normals, uvs, colors)] == [c + 1 for c in counts]
    picture = render_mesh(mesh)
    del mesh
    gc.collect()
    assert [sys.getrefcount(a) for a in (positions, indices, normals, uvs, colors)] == counts
    # The arrays outlive the names they were given: a scene's part keeps them.
    scene = small_scene()
    p, i, _, u, c = grid_mesh_arrays()
    scene.add_object(raster.Mesh(p, i, uvs=u, colors=c), "red")
    del p, i, u, c
    gc.collect()
    assert raster.Renderer(64, 48, threads=1).render(scene).color[24, 32, 3] == 255
    # Read-only arrays (np.frombuffer of bytes) are viewed as well.
    frozen = np.frombuffer(positions.tobytes(), np.float32).reshape(-1, 3)
    assert np.array_equal(render_mesh(raster.Mesh(frozen, indices, normals, uvs, colors)), picture)


def test_the_copies_a_mesh_makes_are_its_own_and_read_only():
    positions, indices, normals, uvs, colors = grid_mesh_arrays()
    # Normals from the faces and (N, 3) colors widened to alpha 1 are the mesh's own arrays.
    mesh = raster.Mesh(positions, indices, colors=colors[:, :3].copy())
    assert mesh.normals.shape == (len(positions), 3) and not mesh.normals.flags.writeable
    assert np.allclose(np.linalg.norm(mesh.normals, axis=1), 1, atol=1e-6) and (mesh.normals[:, 2] > 0.5).all()
    assert mesh.colors.shape == (len(positions), 4) and not mesh.colors.flags.writeable
    assert np.array_equal(mesh.colors, colors) and not np.shares_memory(mesh.colors, colors)
    # RGB and RGBA with alpha 1 draw alike.
    rgb = raster.Mesh(positions, indices, normals, uvs, np.ascontiguousarray(colors[:, :3]))
    assert np.array_equal(render_mesh(rgb), render_mesh(raster.Mesh(positions, indices, normals, uvs, colors)))


def test_a_numpy_mesh_draws_as_the_same_mesh_read_from_a_file(tmp_path):
    positions, indices, normals, _, _ = grid_mesh_arrays()
    # An OBJ of the same vertices, read by the C++ loader into a Mesh it owns.
    lines = ["v %.9g %.9g %.9g" % tuple(p) for p in positions] + ["vn %.9g %.9g %.9g" % tuple(n) for n in normals]
    lines += ["f %d//%d %d//%d %d//%d" % (a, a, b, b, c, c) for a, b, c in indices + 1]
    (tmp_path / "sheet.obj").write_text("\n".join(lines) + "\n")
    scene = small_scene()
    file_scene = raster.scene_from_dict({
        "format": 1, "image": {"width": 64, "height": 48, "background": [0.1, 0.2, 0.3]},
        "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 45},
        "lights": [{"type": "ambient", "color": [0.2, 0.2, 0.2]},
                   {"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]}],
        "materials": {"red": {"diffuse": [0.9, 0.1, 0.1]}},
        "objects": [{"mesh": {"sphere": {"radius": 0.1, "stacks": 6, "slices": 8}}, "material": "red",
                     "transform": {"translate": [1.2, 0.8, 0]}},
                    {"mesh": "sheet.obj", "material": "red"}]}, base_dir=tmp_path)
    scene.add_object(raster.Mesh(positions, indices, normals), "red")
    renderer = raster.Renderer(64, 48, threads=1)
    from_file = renderer.render(file_scene).color.copy()
    assert np.count_nonzero(from_file != renderer.render(small_scene()).color) > 1000
    assert np.array_equal(renderer.render(scene).color, from_file)


def test_changes_to_the_arrays_show_in_the_next_render():
    positions, indices, normals, uvs, colors = grid_mesh_arrays()
    mesh = raster.Mesh(positions, indices, normals, uvs, colors)
    renderer = raster.Renderer(64, 48, threads=1)
    before = render_mesh(mesh, renderer)
    positions[:, 0] *= 0.5  # narrower: the mesh draws from this memory
    narrower = render_mesh(mesh, renderer)
    assert not np.array_equal(narrower, before)
    assert np.array_equal(narrower, render_mesh(raster.Mesh(positions.copy(), indices.copy(), normals, uvs, colors)))
    positions[:, 0] *= 2
    assert np.array_equal(render_mesh(mesh, renderer), before)
    # Indices are checked again at every draw: one changed out of range is an error, not a stray read.
    indices[3, 1] = len(positions)
    with pytest.raises(raster.Error, match="index 10 is %d, expected < %d" % (len(positions), len(positions))):
        render_mesh(mesh, renderer)


def test_mesh_arrays_must_be_aligned_native_float32_and_uint32():
    positions, indices, _, _, _ = grid_mesh_arrays()
    with pytest.raises(TypeError, match="positions: expected dtype float32, got >f4"):
        raster.Mesh(positions.astype(">f4"), indices)
    with pytest.raises(TypeError, match="normals: expected a numpy array"):
        raster.Mesh(positions, indices, normals=positions.tolist())
    misaligned = np.frombuffer(b"\0" + positions.tobytes(), np.float32, positions.size, 1).reshape(-1, 3)
    assert misaligned.flags.c_contiguous and not misaligned.flags.aligned
    with pytest.raises(ValueError, match="positions: expected memory aligned to 4 bytes"):
        raster.Mesh(misaligned, indices)


def test_errors_name_the_file_and_place(tmp_path):
    with pytest.raises(raster.InputError) as caught:
        raster.load_scene(tmp_path / "missing.json")
    assert isinstance(caught.value, ValueError) and isinstance(caught.value, raster.Error)
    assert caught.value.file.endswith("missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": 1, "image": {"width": -1, "height": 10}}')
    with pytest.raises(raster.InputError) as caught:
        raster.load_scene(bad)
    assert caught.value.place.startswith("image.width") or "image" in caught.value.place
    assert str(bad) in str(caught.value)
    (tmp_path / "broken.obj").write_text("v 0 0 0\nf 1 2 3\n")
    named = tmp_path / "named.json"
    named.write_text('{"format": 1, "image": {"width": 8, "height": 8}, '
                     '"camera": {"eye": [0, 0, 3], "target": [0, 0, 0]}, '
                     '"materials": {"m": {}}, "objects": [{"mesh": "broken.obj", "material": "m"}]}')
    with pytest.raises(raster.InputError) as caught:
        raster.load_scene(named)
    assert caught.value.file.endswith("broken.obj") and caught.value.place == "line 2"
    assert caught.value.origin == f"{named}: objects[0].mesh"
    with pytest.raises(raster.Error, match="isa|ISA"):
        raster.Renderer(8, 8, isa="mmx")
    with pytest.raises(raster.Error):
        raster.Renderer(-5, 8)


def test_samples_smooth_edges_and_a_transparent_background_cuts_the_model_out():
    """Renderer(samples=) anti-aliases; raster.view's RGBA background and samples reach the frame."""
    bunny = ROOT / "demos/models/bunny.obj"
    scene = raster.view(bunny, size=(64, 64), background=(0.2, 0.3, 0.4, 0.0), samples=4)
    assert scene.samples == 4
    frame = raster.render(scene, threads=1)
    alpha = frame.color[:, :, 3]
    assert alpha[0, 0] == 0 and alpha[32, 32] == 255
    # The silhouette's pixels are partly covered: alpha strictly between.
    assert np.count_nonzero((alpha > 0) & (alpha < 255)) > 20
    renderer = raster.Renderer(64, 64, samples=16, threads=1)
    assert renderer.samples == 16
    sixteen = renderer.render(scene).color[:, :, 3]
    assert len(np.unique(sixteen)) > len(np.unique(alpha))
    aliased = raster.Renderer(64, 64, threads=1).render(scene).color[:, :, 3]
    assert set(np.unique(aliased)) == {0, 255}
    with pytest.raises(ValueError, match="samples"):
        scene.samples = 3
    with pytest.raises(ValueError, match="background"):
        raster.view(bunny, background=(1, 2))
    with pytest.raises(raster.Error, match="samples"):
        raster.Renderer(8, 8, samples=5)


def test_view_is_the_cli_thumbnail(tmp_path):
    """raster.view frames a model file at the size and angles given, on the background."""
    bunny = ROOT / "demos/models/bunny.obj"
    scene = raster.view(bunny, size=(96, 64), azimuth=-45.5, elevation=60, background=(0, 0.5, 1))
    assert scene.size == (96, 64)
    color = raster.render(scene, threads=1).color
    assert color.shape == (64, 96, 4)
    # Linear (0, 0.5, 1) sRGB-encoded; the model in the middle.
    for y, x in ((0, 0), (0, 95), (63, 0), (63, 95)):
        assert tuple(color[y, x]) == (0, 188, 255, 255)
    assert tuple(color[32, 48]) != (0, 188, 255, 255)
    turned = raster.render(raster.view(bunny, size=(96, 64), azimuth=45, elevation=60, background=(0, 0.5, 1)))
    assert not np.array_equal(color, turned.color)
    default = raster.view(bunny)
    assert default.size == (512, 512)
    with pytest.raises(raster.InputError) as caught:
        raster.view(tmp_path / "missing.ply")
    assert caught.value.place == "open"
    with pytest.raises(raster.Error, match="elevation"):
        raster.view(bunny, elevation=91)


def test_two_python_threads_render_at_once():
    scenes = [raster.load_scene(path) for path in SCENES[:2]]
    expected = [raster.render(s, threads=1).color.copy() for s in scenes]
    results = [None, None]

    def work(i):
        renderer = raster.Renderer(*scenes[i].size, threads=1)
        for _ in range(5):
            results[i] = renderer.render(scenes[i]).color.copy()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for got, want in zip(results, expected):
        assert np.array_equal(got, want)


def rss_kib():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1])


def test_no_leak_over_1000_renders():
    scene = small_scene()
    scene.add_object(triangle_mesh(), "red")
    renderer = raster.Renderer(64, 48, threads=1)
    for _ in range(100):
        renderer.render(scene).color.sum()
    before = rss_kib()
    for _ in range(1000):
        frame = renderer.render(scene)
        frame.color.sum()
        frame.depth.max()
        frame.K
    gc.collect()
    assert rss_kib() - before < 2048  # KiB: a leak of one frame per render would be > 12 MB
