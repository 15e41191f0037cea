// The reference renderer: a scene read by raster::load_scene, drawn by
// OpenGL 3.3 core through Mesa's OSMesa (llvmpipe on Debian), into an RGBA8 +
// 32-bit float depth framebuffer object. It follows the conventions of
// raster/include/raster/renderer.hpp where GL lets it choose (glFrontFace
// GL_CCW, depth LESS cleared to 1, rows read back top first); rasterization
// itself (fill rule, subpixel precision, interpolation) is llvmpipe's own,
// which is what the parity test measures. See docs/llvmpipe.md.
#pragma once

#include <memory>
#include <string>

#include "raster/framebuffer.hpp"
#include "raster/scene.hpp"

namespace raster::llvmpipe {

class GlRenderer {
public:
    // Creates the context, compiles the scene's program and uploads every
    // mesh once. Throws raster::Error if no OpenGL 3.3 core context can be
    // made or a shader fails to compile.
    explicit GlRenderer(const Scene& scene);
    ~GlRenderer();
    GlRenderer(const GlRenderer&) = delete;
    GlRenderer& operator=(const GlRenderer&) = delete;

    // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    std::string renderer_name() const;

    // One frame as `raster render` times it: clear, draw every object, glFinish.
    void draw_frame();

    // The color buffer, row 0 at the top, packed as raster::Framebuffer packs it.
    Framebuffer read_color() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace raster::llvmpipe
