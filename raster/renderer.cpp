// The public Renderer: it checks what it is given and drives a frame's life
// cycle, begin_frame, draw, end_frame, through the frame's batch
// (pipeline/batch.hpp), which runs the stages: vertex transform, assembly,
// clipping, setup and binning (the front end), per-tile rasterization and
// shading (the back end) and the store into the framebuffer. Every stage is
// a parallel_for on the renderer's own thread pool.
#include "raster/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <thread>

#include "int_arg.hpp"
#include "pipeline/batch.hpp"
#include "pipeline/color.hpp"
#include "pipeline/platform.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline/shadow_map.hpp"
#include "pipeline/thread_pool.hpp"
#include "raster/error.hpp"

namespace raster {

namespace {

using namespace pipeline;

// Indices per validation item.
constexpr std::size_t index_range = 3 * 4096;
constexpr int max_threads = 256;

// RendererConfig::threads resolved: the argument, else RASTER_THREADS, else
// the hardware's thread count.
int thread_count(int requested) {
    if (requested < 0 || requested > max_threads)
        throw Error("Renderer: RendererConfig::threads is " + std::to_string(requested) + ", expected 0 to " +
                    std::to_string(max_threads) + " (0: RASTER_THREADS or the hardware's thread count)");
    if (requested > 0) return requested;
    if (const char* env = std::getenv("RASTER_THREADS"); env != nullptr && *env != '\0')
        return args::int_arg<Error>("RASTER_THREADS", env, 1, max_threads);
    return int(std::clamp(std::thread::hardware_concurrency(), 1u, unsigned(max_threads)));
}

// A worker's finding in index validation, a cache line apart from the others'.
struct alignas(64) IndexCheck {
    std::size_t first_bad = 0;  // the first out-of-range position seen
};

// Sampling reads a texture's levels by their sizes, so those must hold.
void check_texture(const Texture& texture) {
    if (texture.levels.empty()) throw Error("Renderer::draw: the texture '" + texture.source + "' has no levels");
    for (std::size_t k = 0; k < texture.levels.size(); ++k) {
        const TextureLevel& level = texture.levels[k];
        if (level.width < 1 || level.height < 1 || level.width > max_texture_side || level.height > max_texture_side ||
            level.texels.size() != std::size_t(level.width) * std::size_t(level.height) ||
            level.packed.size() != 2 * level.texels.size())
            throw Error("Renderer::draw: the texture '" + texture.source + "' level " + std::to_string(k) + " is " +
                        std::to_string(level.width) + " x " + std::to_string(level.height) + " with " +
                        std::to_string(level.texels.size()) + " texels, expected sides from 1 to " +
                        std::to_string(max_texture_side) + " and width x height texels, packed " +
                        "(pack_texture_levels)");
    }
}

std::string gibibytes(std::uint64_t bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f GiB", double(bytes) / double(1ull << 30));
    return text;
}

}  // namespace

struct Renderer::Impl {
    Impl(int width, int height, int threads, int sample_count, const Backend& back_end)
        : framebuffer(width, height),
          backend(&back_end),
          pool(threads),
          batch(framebuffer, pool, back_end, sample_count),
          shadows(pool, back_end),
          index_checks(std::size_t(threads)),
          samples(sample_count) {}

    // Throws unless every index of `mesh` is below its vertex count.
    void check_indices(const MeshView& mesh);

    Framebuffer framebuffer;
    const Backend* backend;
    ThreadPool pool;
    Batch batch;
    ShadowMaps shadows;
    std::vector<IndexCheck> index_checks;  // per worker
    int samples;                           // RendererConfig::samples
    mutable FrameStats stats;              // batch.stats(), formed by stats()
    bool in_frame = false;
    std::size_t draws_said = 0;  // FrameSetup::draws
    std::size_t draws_made = 0;  // in this frame
};

void Renderer::Impl::check_indices(const MeshView& mesh) {
    const std::size_t vertex_count = mesh.positions.size();
    const std::size_t none = mesh.indices.size();
    for (IndexCheck& c : index_checks) c.first_bad = none;
    pool.parallel_for((mesh.indices.size() + index_range - 1) / index_range, [&](std::size_t item, int worker) {
        const std::size_t begin = item * index_range;
        const std::size_t last = std::min(mesh.indices.size(), (item + 1) * index_range);
        // First whether any index is out of range: a compare per index and
        // an OR, which the compiler vectorizes (a running maximum is a chain
        // of dependent steps on SSE2, four times slower: docs/threads.md);
        // only a range that holds a bad one is searched for it.
        if (vertex_count > std::numeric_limits<std::uint32_t>::max()) return;  // every index is in range
        const std::uint32_t* const indices = mesh.indices.data();
        const auto count = std::uint32_t(vertex_count);
        std::uint32_t any_bad = 0;
        for (std::size_t i = begin; i < last; ++i) any_bad |= std::uint32_t(indices[i] >= count);
        if (any_bad == 0) return;
        for (std::size_t i = begin; i < last; ++i) {
            if (indices[i] >= count) {
                std::size_t& first = index_checks[std::size_t(worker)].first_bad;
                first = std::min(first, i);
                return;
            }
        }
    });
    std::size_t bad = none;
    for (const IndexCheck& c : index_checks) bad = std::min(bad, c.first_bad);
    if (bad != none)
        throw Error("Renderer::draw: index " + std::to_string(bad) + " is " + std::to_string(mesh.indices[bad]) +
                    ", expected < " + std::to_string(vertex_count));
}

namespace {

int checked_samples(const char* who, int samples) {
    if (!valid_sample_count(samples))
        throw Error(std::string(who) + ": " + std::to_string(samples) +
                    " samples per pixel, expected 1, 2, 4, 8 or 16");
    return samples;
}

// "WxH" if a renderer may be that size, else throws naming `who`.
std::string checked_size(const char* who, int width, int height) {
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    if (width < 1 || height < 1 || width > max_image_side || height > max_image_side)
        throw Error(std::string(who) + ": image size " + size + " is outside 1x1 to " + std::to_string(max_image_side) +
                    "x" + std::to_string(max_image_side));
    return size;
}

}  // namespace

Renderer::Renderer(int width, int height, const RendererConfig& config) {
    const std::string size = checked_size("Renderer", width, height);
    const int threads = thread_count(config.threads);
    const int samples = checked_samples("Renderer", config.samples);
    const Backend& backend = backend_for(config.isa);
    const std::uint64_t needed = memory_needed(width, height, threads, samples);
    const std::uint64_t available = memory_available();
    if (needed > available)
        throw Error("Renderer: a " + size + " image needs " + gibibytes(needed) + ", more than the " +
                    gibibytes(available) + " this process may use (physical memory, RLIMIT_AS)");
    try {
        impl_ = std::make_unique<Impl>(width, height, threads, samples, backend);
    } catch (const std::bad_alloc&) {
        throw Error("Renderer: cannot allocate " + gibibytes(needed) + " for a " + size + " image");
    }
}

std::uint64_t Renderer::memory_needed(int width, int height, int threads, int samples, OutputRequest outputs) {
    checked_size("Renderer::memory_needed", width, height);
    checked_samples("Renderer::memory_needed", samples);
    return Framebuffer::memory_needed(width, height) +
           Batch::memory_needed(width, height, thread_count(threads), samples, outputs);
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void Renderer::begin_frame(const FrameSetup& setup) {
    Impl& r = *impl_;
    const int width = r.framebuffer.width(), height = r.framebuffer.height();
    r.in_frame = false;
    std::uint64_t available = 0;  // for shadow maps, what the renderer leaves
    if (std::any_of(setup.lights.begin(), setup.lights.end(), [](const Light& l) { return l.shadow.enabled; })) {
        check_lights(setup.lights);
        for (std::size_t i = 0; i < setup.shadow_casters.size(); ++i) {
            const MeshView& mesh = setup.shadow_casters[i].mesh;
            if (mesh.indices.size() % 3 != 0)
                throw Error("Renderer::begin_frame: shadow_casters[" + std::to_string(i) + "] has index count " +
                            std::to_string(mesh.indices.size()) + ", not a multiple of 3");
            r.check_indices(mesh);
        }
        const std::uint64_t used = memory_needed(width, height, r.pool.size(), r.samples), total = memory_available();
        available = total > used ? total - used : 0;
    }
    r.shadows.render(setup.lights, setup.shadow_casters, available);
    // Straight alpha: the color channels are the background's whatever its
    // alpha (NaN is 0, as pack_color takes it).
    const auto unit = [](float c) { return c > 0.0f ? std::min(c, 1.0f) : 0.0f; };
    const float alpha = unit(setup.background_alpha);
    const std::uint32_t background = (pack_color(setup.background, setup.options.srgb) & 0x00ffffffu) |
                                     std::uint32_t(std::nearbyint(alpha * 255.0f)) << 24;
    const auto premultiplied = [&](float c) { return unit(c) * alpha * 65535.0f; };
    r.batch.begin({.view_projection = setup.camera.projection(width, height) * setup.camera.view(),
                   .eye = setup.camera.position(),
                   .lights = setup.lights,
                   .shadows = r.shadows.lookups(),
                   .options = setup.options,
                   .background = background,
                   .resolve = {premultiplied(setup.background.r), premultiplied(setup.background.g),
                               premultiplied(setup.background.b), alpha, background, setup.options.srgb},
                   .keep_depth = setup.keep_depth,
                   .outputs = setup.outputs});
    r.in_frame = true;
    r.draws_said = setup.draws;
    r.draws_made = 0;
}

void Renderer::draw(const MeshView& mesh, const Material& material, const glm::mat4& model, std::uint32_t object_id) {
    SurfaceMaterial surface;
    surface.shading = material;
    draw_surface(mesh, surface, model, object_id);
}

void Renderer::draw_surface(const MeshView& mesh, const SurfaceMaterial& material, const glm::mat4& model,
                            std::uint32_t object_id) {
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
    if (!mesh.uvs.empty() && mesh.uvs.size() != vertex_count)
        throw Error("Renderer::draw: " + std::to_string(mesh.uvs.size()) + " texture coordinates for " +
                    std::to_string(vertex_count) + " positions");
    if (!mesh.colors.empty() && mesh.colors.size() != vertex_count)
        throw Error("Renderer::draw: " + std::to_string(mesh.colors.size()) + " colors for " +
                    std::to_string(vertex_count) + " positions");
    for (const auto* map : {&material.diffuse_map, &material.specular_map, &material.emission_map, &material.alpha_map})
        if (*map) check_texture(**map);
    r.check_indices(mesh);
    if (r.draws_said != 0 && r.draws_made == r.draws_said)
        throw Error("Renderer::draw: more draws than FrameSetup::draws (" + std::to_string(r.draws_said) + ")");
    ++r.draws_made;
    r.batch.add(mesh, material, model, object_id, r.draws_made == r.draws_said);
}

void Renderer::end_frame() {
    Impl& r = *impl_;
    if (!r.in_frame) throw Error("Renderer::end_frame: called without begin_frame()");
    r.batch.finish();
    r.in_frame = false;
}

const Framebuffer& Renderer::framebuffer() const {
    impl_->batch.wait();
    return impl_->framebuffer;
}
const FrameOutputs& Renderer::outputs() const {
    impl_->batch.wait();
    return impl_->batch.outputs();
}
const FrameStats& Renderer::stats() const {
    impl_->stats = impl_->batch.stats();
    impl_->stats.shadow_triangles = impl_->shadows.triangles();
    impl_->stats.shadow_texels = impl_->shadows.texels();
    impl_->stats.shadow_ms = impl_->shadows.milliseconds();
    return impl_->stats;
}
Isa Renderer::isa() const { return impl_->backend->isa; }
int Renderer::threads() const { return impl_->pool.size(); }
int Renderer::samples() const { return impl_->samples; }

}  // namespace raster
