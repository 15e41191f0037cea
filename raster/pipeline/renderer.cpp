// The renderer drives the stages in order: vertex transform, clipping, setup
// and binning per draw (the front end), then per tile rasterization and
// shading (the back end), then the resolve into the public framebuffer.
// The back end runs when the set-up triangle buffer is full or the frame
// ends, so per-frame memory is bounded by max_batch_triangles whatever the
// scene's size.
#include "raster/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <new>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

#include <glm/geometric.hpp>

#include "pipeline/bin.hpp"
#include "pipeline/clip.hpp"
#include "pipeline/lighting.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline/render_target.hpp"
#include "pipeline/setup.hpp"
#include "pipeline/vertex.hpp"
#include "raster/error.hpp"

namespace raster {

namespace {

using namespace pipeline;

// Set-up triangles buffered before the back end runs (~200 bytes each).
constexpr std::size_t max_batch_triangles = 1u << 15;

std::uint32_t pack_background(const glm::vec3& c, bool srgb) {
    auto channel = [srgb](float v) {
        v = std::clamp(std::isnan(v) ? 0.0f : v, 0.0f, 1.0f);
        if (srgb) v = v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
        return static_cast<std::uint32_t>(std::nearbyint(v * 255.0f));
    };
    return channel(c.x) | channel(c.y) << 8 | channel(c.z) << 16 | 0xff000000u;
}

// The geometric normal from world-space positions: counter-clockwise
// vertices (right-handed) face the viewer.
glm::vec3 face_normal(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
    return glm::normalize(glm::cross(b.world - a.world, c.world - a.world));
}

bool finite(const glm::vec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

// What a renderer may allocate (renderer.hpp, Limits): physical memory, and
// the address-space limit if one is set. Linux overcommits, so past physical
// memory an allocation would succeed and the process be killed while
// clearing the buffers; checking first turns that into an error.
std::uint64_t memory_available() {
    std::uint64_t limit = UINT64_MAX;
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && page > 0) limit = std::uint64_t(pages) * std::uint64_t(page);
    rlimit address_space{};
    if (::getrlimit(RLIMIT_AS, &address_space) == 0 && address_space.rlim_cur != RLIM_INFINITY)
        limit = std::min<std::uint64_t>(limit, address_space.rlim_cur);
    return limit;
}

std::string gibibytes(std::uint64_t bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f GiB", double(bytes) / double(1ull << 30));
    return text;
}

}  // namespace

struct Renderer::Impl {
    Impl(int w, int h) : width(w), height(h), framebuffer(w, h), guard(w, h), backend(&scalar_backend()) {
        target.resize(w, h);
        bins.resize(w, h);
        triangles.reserve(max_batch_triangles);
    }

    void flush();
    void emit(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const glm::vec3& flat_color);

    int width, height;
    Framebuffer framebuffer;
    RenderTarget target;
    Bins bins;
    GuardBand guard;
    const Backend* backend;

    FrameSetup frame;
    glm::mat4 view_projection{1.0f};
    FrameStats stats;
    bool in_frame = false;

    std::vector<ShadeLight> light_storage;
    std::vector<DrawRecord> draws;
    std::vector<std::size_t> draw_light_first;
    std::vector<ClipVertex> vertices;
    std::vector<SetupTriangle> triangles;
};

void Renderer::Impl::emit(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                          const glm::vec3& flat_color) {
    if (triangles.size() == max_batch_triangles) flush();
    SetupTriangle& t = triangles.emplace_back();
    const auto draw = static_cast<std::uint32_t>(draws.size() - 1);
    if (!setup_triangle(a, b, c, {width, height}, frame.options.cull, frame.options.shading, flat_color, draw, t)) {
        triangles.pop_back();
        ++stats.triangles_culled;
        return;
    }
    ++stats.triangles_drawn;
    bins.add(t, static_cast<std::uint32_t>(triangles.size() - 1));
}

void Renderer::Impl::flush() {
    // Light spans are bound now: light_storage may have grown since each draw.
    for (std::size_t d = 0; d < draws.size(); ++d) {
        const std::size_t first = draw_light_first[d];
        const std::size_t count = (d + 1 < draws.size() ? draw_light_first[d + 1] : light_storage.size()) - first;
        draws[d].shade.lights = std::span<const ShadeLight>(light_storage.data() + first, count);
    }
    for (int ty = 0; ty < bins.tiles_y(); ++ty) {
        for (int tx = 0; tx < bins.tiles_x(); ++tx) {
            const auto list = bins.tile(tx, ty);
            if (list.empty()) continue;
            const TileWork work{tx * tile_size, ty * tile_size,
                                std::min(width, (tx + 1) * tile_size), std::min(height, (ty + 1) * tile_size),
                                width, height, list, triangles.data(), draws.data(), &target};
            stats.pixels_shaded += backend->rasterize_tile(work);
        }
    }
    triangles.clear();
    bins.clear();
}

Renderer::Renderer(int width, int height) {
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        throw Error("Renderer: image size " + size + " is outside 1x1 to 16384x16384");
    const std::uint64_t needed = memory_needed(width, height);
    const std::uint64_t available = memory_available();
    if (needed > available)
        throw Error("Renderer: a " + size + " image needs " + gibibytes(needed) + ", more than the " +
                    gibibytes(available) + " this process may use (physical memory, RLIMIT_AS)");
    try {
        impl_ = std::make_unique<Impl>(width, height);
    } catch (const std::bad_alloc&) {
        throw Error("Renderer: cannot allocate " + gibibytes(needed) + " for a " + size + " image");
    }
}

std::uint64_t Renderer::memory_needed(int width, int height) {
    const auto ceil_div = [](std::int64_t a, std::int64_t b) { return std::uint64_t((a + b - 1) / b); };
    const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
    const std::uint64_t blocks = ceil_div(width, block_size) * ceil_div(height, block_size);
    const std::uint64_t tiles = ceil_div(width, tile_size) * ceil_div(height, tile_size);
    constexpr std::uint64_t pixel_bytes = sizeof(std::uint32_t) + sizeof(float);  // color, depth
    return pixels * pixel_bytes + blocks * block_pixels * pixel_bytes + tiles * sizeof(std::vector<std::uint32_t>) +
           max_batch_triangles * sizeof(SetupTriangle);
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void Renderer::begin_frame(const FrameSetup& setup) {
    Impl& r = *impl_;
    r.frame = setup;
    r.view_projection = setup.camera.projection(float(r.width) / float(r.height)) * setup.camera.view();
    r.stats = {};
    r.light_storage.clear();
    r.draws.clear();
    r.draw_light_first.clear();
    r.triangles.clear();
    r.bins.clear();
    r.target.clear(pack_background(setup.background, setup.options.srgb), 1.0f);
    r.in_frame = true;
}

void Renderer::draw(const Mesh& mesh, const Material& material, const glm::mat4& model) {
    Impl& r = *impl_;
    if (!r.in_frame) throw Error("Renderer::draw: called outside begin_frame() / end_frame()");
    const std::size_t vertex_count = mesh.positions.size();
    if (vertex_count > max_draw_vertices)
        throw Error("Renderer::draw: " + std::to_string(vertex_count) + " positions, expected at most " +
                    std::to_string(max_draw_vertices));
    if (mesh.triangle_count() > max_draw_triangles)
        throw Error("Renderer::draw: " + std::to_string(mesh.triangle_count()) + " triangles, expected at most " +
                    std::to_string(max_draw_triangles));
    if (mesh.indices.size() % 3 != 0)
        throw Error("Renderer::draw: index count " + std::to_string(mesh.indices.size()) + " is not a multiple of 3");
    if (!mesh.normals.empty() && mesh.normals.size() != vertex_count)
        throw Error("Renderer::draw: " + std::to_string(mesh.normals.size()) + " normals for " +
                    std::to_string(vertex_count) + " positions");
    for (std::size_t i = 0; i < mesh.indices.size(); ++i)
        if (mesh.indices[i] >= vertex_count)
            throw Error("Renderer::draw: index " + std::to_string(i) + " is " + std::to_string(mesh.indices[i]) +
                        ", expected < " + std::to_string(vertex_count));

    const RenderOptions& options = r.frame.options;
    r.draw_light_first.push_back(r.light_storage.size());
    const ShadeParams shade = make_shade_params(material, r.frame.lights, r.frame.camera.eye, options, r.light_storage);
    r.draws.push_back({shade, options.shading, options.srgb});

    const VertexTransform xf(model, r.view_projection);
    transform_vertices(mesh, xf, options.shading, shade, r.vertices);

    const bool has_normals = !mesh.normals.empty();
    const bool flat = options.shading == Shading::flat;
    ClipPolygon polygon;
    for (std::size_t i = 0; i < mesh.indices.size(); i += 3) {
        ++r.stats.triangles_in;
        ClipVertex a = r.vertices[mesh.indices[i]];
        ClipVertex b = r.vertices[mesh.indices[i + 1]];
        ClipVertex c = r.vertices[mesh.indices[i + 2]];
        if (!finite(a.clip) || !finite(b.clip) || !finite(c.clip)) {
            ++r.stats.triangles_culled;
            continue;
        }
        if (!has_normals && !flat) {
            // No vertex normals: every corner takes the face normal.
            a.normal = b.normal = c.normal = face_normal(a, b, c);
            if (options.shading == Shading::gouraud) {
                a.color = light_point(shade, a.world, a.normal);
                b.color = light_point(shade, b.world, b.normal);
                c.color = light_point(shade, c.world, c.normal);
            }
        }
        const ClipResult clip = clip_triangle(a, b, c, r.guard, polygon);
        if (clip == ClipResult::outside) {
            ++r.stats.triangles_culled;
            continue;
        }
        // Flat: lit once, with the face normal, at the centroid.
        const glm::vec3 flat_color =
            flat ? light_point(shade, (a.world + b.world + c.world) / 3.0f, face_normal(a, b, c)) : glm::vec3(0.0f);
        if (clip == ClipResult::inside) {
            r.emit(a, b, c, flat_color);
            continue;
        }
        ++r.stats.triangles_clipped;
        for (int k = 1; k + 1 < polygon.count; ++k)
            r.emit(polygon.vertices[0], polygon.vertices[k], polygon.vertices[k + 1], flat_color);
    }
}

void Renderer::end_frame() {
    Impl& r = *impl_;
    if (!r.in_frame) throw Error("Renderer::end_frame: called without begin_frame()");
    r.flush();
    r.target.resolve(r.framebuffer, 0, r.target.blocks_y());
    r.in_frame = false;
}

const Framebuffer& Renderer::framebuffer() const { return impl_->framebuffer; }
const FrameStats& Renderer::stats() const { return impl_->stats; }

}  // namespace raster
