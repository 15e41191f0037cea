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

// Which image row GL's window row 0 is. GL leaves the owner of a pixel
// center lying exactly on an edge shared by two triangles to the
// implementation. Mesa gives it to the triangle below the edge in GL's
// window coordinates (y up), whatever glClipControl's origin; Raster gives it
// to the triangle below the edge in the image (row 0 at the top). See
// docs/llvmpipe.md, "Fill rule".
enum class WindowOrigin {
    // Clip-space y is negated (and the front face set to GL_CW to match), so
    // GL's row 0 is the image's top row: llvmpipe's ties then fall as
    // Raster's do, and rows are read back as they are.
    top,
    // GL's defaults: row 0 is the image's bottom row, read back flipped.
    bottom,
};

class GlRenderer {
public:
    // Creates the context, compiles the scene's programs (the untextured one
    // and one per kind of surface draw, shaders.hpp) and uploads every mesh
    // and map once; draw_frame draws in draw_scene's order (blended parts
    // last, sorted). A scene of render.samples > 1 draws into a multisampled
    // framebuffer of that many samples, resolved at the end of each frame
    // (llvmpipe's 4x pattern is the standard one in image space with
    // WindowOrigin::top; it has no other count above 1). Throws raster::Error
    // if no OpenGL 3.3 core context can be made, a shader fails to compile or
    // the sample count is past GL_MAX_SAMPLES.
    explicit GlRenderer(const Scene& scene, WindowOrigin origin = WindowOrigin::top);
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
