"""Raster, a SIMD software rasterizer, from Python (python/README.md).

    import raster
    scene = raster.load_scene("demos/scenes/default.json")
    frame = raster.Renderer(*scene.size).render(scene)
    frame.color   # (H, W, 4) uint8, a read-only view of the renderer's image
    frame.depth   # (H, W) float32 window depth: 0 near, 1 far and background

A frame's arrays view the renderer's memory without a copy. They stay valid
(and keep the renderer alive) as long as they exist, and the renderer's next
render() overwrites them in place: copy (`frame.color.copy()`) what you keep.
"""
import json
import os

from ._raster import (Error, Frame, InputError, Mesh, Renderer, Scene, batch, detected_isa, isa_available,
                      load_scene, view)

__all__ = ["Error", "Frame", "InputError", "Mesh", "Renderer", "Scene", "batch", "detected_isa",
           "isa_available", "load_scene", "scene_from_dict", "render", "view"]


def scene_from_dict(scene, base_dir="."):
    """A scene from a dict with the scene format's keys (docs/scene-format.md),
    read by the same parser as a file, so the same checks and messages apply.
    Mesh files named in it resolve relative to `base_dir`; errors name the
    scene as `<dict>` in that folder."""
    return Scene.parse(json.dumps(scene), os.path.join(os.fspath(base_dir), "<dict>"))


def render(scene, threads=0, isa="auto", normal=False, object_id=False, triangle_id=False):
    """Draws `scene` at its own size and sample count on a new renderer and returns the Frame.

    `normal`, `object_id`, `triangle_id`: also compute those buffers (Frame.normal and so on)."""
    renderer = Renderer(*scene.size, samples=scene.samples, threads=threads, isa=isa)
    return renderer.render(scene, normal=normal, object_id=object_id, triangle_id=triangle_id)
