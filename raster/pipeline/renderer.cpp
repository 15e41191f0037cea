// The renderer drives the stages in order: vertex transform, assembly,
// clipping, setup (the front end) per draw, then binning and per-tile
// rasterization and shading (the back end), then the resolve into the public
// framebuffer. Every stage is a parallel_for on the renderer's thread pool.
//
// Submission order without a serial step: a batch is a run of the frame's
// input triangles, cut into chunks of chunk_triangles consecutive ones (a
// chunk may span draws). Each chunk is set up by whichever worker claims it
// into that chunk's own buffer and bins, so workers never share an output.
// The back end gives each tile to one worker, which walks the chunks in order
// and each chunk's list for the tile in order: every pixel sees its triangles
// in submission order, so the image is the same for any thread count and any
// schedule. The back end runs when a batch is full or the frame ends, so
// per-frame memory is bounded by the batch (docs/threads.md gives the bound).
#include "raster/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <thread>

#include <sys/resource.h>
#include <unistd.h>

#include "pipeline/assemble.hpp"
#include "pipeline/bin.hpp"
#include "pipeline/clip.hpp"
#include "pipeline/lighting.hpp"
#include "pipeline/project.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline/render_target.hpp"
#include "pipeline/setup.hpp"
#include "pipeline/thread_pool.hpp"
#include "pipeline/vertex.hpp"
#include "raster/error.hpp"

namespace raster {

namespace {

using namespace pipeline;

// Input triangles per chunk: the front end's work item. Large enough that a
// chunk's setup (~0.3 ms) dwarfs claiming it; small enough that a 500k
// triangle draw is hundreds of items.
constexpr std::size_t chunk_triangles = 1024;
// Chunks per batch: at least 32 (a 32768-triangle batch, ~6.5 MB of set-up
// triangles, as a single thread wants), and 4 per thread so the front end
// balances even when a batch ends mid-draw.
constexpr std::size_t min_batch_chunks = 32;
constexpr std::size_t chunks_per_thread = 4;
// Vertices per vertex-transform work item, and indices per validation item.
constexpr std::size_t vertex_range = 4096;
constexpr std::size_t index_range = 3 * 4096;
// Block rows per clear / resolve work item (16 pixel rows).
constexpr int block_rows_per_item = 2;
constexpr int max_threads = 256;

std::uint32_t pack_background(const glm::vec3& c, bool srgb) {
    auto channel = [srgb](float v) {
        v = std::clamp(std::isnan(v) ? 0.0f : v, 0.0f, 1.0f);
        if (srgb) v = v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
        return static_cast<std::uint32_t>(std::nearbyint(v * 255.0f));
    };
    return channel(c.x) | channel(c.y) << 8 | channel(c.z) << 16 | 0xff000000u;
}

// RendererConfig::threads resolved: the argument, else RASTER_THREADS, else
// the hardware's thread count.
int thread_count(int requested) {
    if (requested < 0 || requested > max_threads)
        throw Error("Renderer: RendererConfig::threads is " + std::to_string(requested) + ", expected 0 to " +
                    std::to_string(max_threads) + " (0: RASTER_THREADS or the hardware's thread count)");
    if (requested > 0) return requested;
    if (const char* env = std::getenv("RASTER_THREADS"); env != nullptr && *env != '\0') {
        char* end = nullptr;
        const long v = std::strtol(env, &end, 10);
        if (*end != '\0' || v < 1 || v > max_threads)
            throw Error(std::string("RASTER_THREADS is '") + env + "', expected a whole number from 1 to " +
                        std::to_string(max_threads));
        return int(v);
    }
    return int(std::clamp(std::thread::hardware_concurrency(), 1u, unsigned(max_threads)));
}

std::size_t items(std::size_t count, std::size_t per_item) { return (count + per_item - 1) / per_item; }

void add(FrameStats& into, const FrameStats& s) {
    into.triangles_in += s.triangles_in;
    into.triangles_clipped += s.triangles_clipped;
    into.triangles_culled += s.triangles_culled;
    into.triangles_drawn += s.triangles_drawn;
    into.pixels_shaded += s.pixels_shaded;
}

// One chunk of a batch: its set-up triangles in submission order and their
// tile lists. Written by one worker at a time; a cache line apart, since
// appending writes the vector's end pointer once per triangle and neighbours
// are set up at the same time.
struct alignas(64) Chunk {
    std::vector<SetupTriangle> triangles;
    Bins bins;
};

// Per-worker accumulators, a cache line apart so workers do not share lines.
struct alignas(64) WorkerState {
    FrameStats stats;
    std::size_t first_bad_index = 0;  // index validation: the first out-of-range position seen
};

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
    Impl(int w, int h, int threads, const Backend& back_end)
        : width(w), height(h), framebuffer(w, h), guard(w, h), backend(&back_end), pool(threads),
          chunks(std::max(min_batch_chunks, chunks_per_thread * std::size_t(threads))),
          workers(std::size_t(threads)) {
        target.resize(w, h);
        for (Chunk& c : chunks) {
            c.triangles.reserve(chunk_triangles);
            c.bins.resize(w, h);
        }
    }

    std::size_t batch_capacity() const { return chunks.size() * chunk_triangles; }
    void check_indices(const Mesh& mesh);
    void transform(const Mesh& mesh, const VertexTransform& xf, const ShadeParams& shade);
    void assemble(const DrawContext& draw);
    void flush();
    // Runs fn(first_block_row, last_block_row) over the target's block rows.
    template <class Fn>
    void for_block_rows(Fn&& fn);

    int width, height;
    Framebuffer framebuffer;
    RenderTarget target;
    GuardBand guard;
    const Backend* backend;
    ThreadPool pool;

    FrameSetup frame;
    glm::mat4 view_projection{1.0f};
    mutable FrameStats stats;  // the sum of workers[].stats, formed by stats()
    bool in_frame = false;

    std::vector<ShadeLight> light_storage;
    std::vector<DrawRecord> draws;
    std::vector<std::size_t> draw_light_first;
    std::vector<ClipVertex> vertices;
    std::vector<ProjectedVertex> projected;  // vertices' outcodes and window positions
    std::vector<Chunk> chunks;
    std::size_t batch_triangles = 0;  // input triangles in the current batch
    std::vector<WorkerState> workers;
};

template <class Fn>
void Renderer::Impl::for_block_rows(Fn&& fn) {
    const int rows = target.blocks_y();
    pool.parallel_for(items(std::size_t(rows), block_rows_per_item), [&](std::size_t i, int) {
        const int first = int(i) * block_rows_per_item;
        fn(first, std::min(rows, first + block_rows_per_item));
    });
}

void Renderer::Impl::check_indices(const Mesh& mesh) {
    const std::size_t vertex_count = mesh.positions.size();
    const std::size_t none = mesh.indices.size();
    for (WorkerState& w : workers) w.first_bad_index = none;
    pool.parallel_for(items(mesh.indices.size(), index_range), [&](std::size_t item, int worker) {
        const std::size_t last = std::min(mesh.indices.size(), (item + 1) * index_range);
        for (std::size_t i = item * index_range; i < last; ++i) {
            if (mesh.indices[i] >= vertex_count) {
                std::size_t& first = workers[std::size_t(worker)].first_bad_index;
                first = std::min(first, i);
                return;
            }
        }
    });
    std::size_t bad = none;
    for (const WorkerState& w : workers) bad = std::min(bad, w.first_bad_index);
    if (bad != none)
        throw Error("Renderer::draw: index " + std::to_string(bad) + " is " + std::to_string(mesh.indices[bad]) +
                    ", expected < " + std::to_string(vertex_count));
}

void Renderer::Impl::transform(const Mesh& mesh, const VertexTransform& xf, const ShadeParams& shade) {
    vertices.resize(mesh.positions.size());
    projected.resize(mesh.positions.size());
    const Shading shading = frame.options.shading;
    pool.parallel_for(items(vertices.size(), vertex_range), [&](std::size_t item, int) {
        const std::size_t first = item * vertex_range;
        const std::size_t last = std::min(vertices.size(), first + vertex_range);
        transform_vertices(mesh, xf, shading, shade, first, last, vertices);
        project_vertices(vertices, {width, height}, guard, first, last, projected);
    });
}

void Renderer::Impl::assemble(const DrawContext& draw) {
    const std::size_t count = draw.mesh->triangle_count();
    for (std::size_t done = 0; done < count;) {
        // This round: the draw's next triangles, up to the end of the batch.
        const std::size_t take = std::min(count - done, batch_capacity() - batch_triangles);
        const std::size_t start = batch_triangles;
        const std::size_t first_chunk = start / chunk_triangles;
        const std::size_t last_chunk = (start + take - 1) / chunk_triangles;
        pool.parallel_for(last_chunk - first_chunk + 1, [&](std::size_t i, int worker) {
            const std::size_t chunk = first_chunk + i;
            const std::size_t lo = std::max(chunk * chunk_triangles, start);
            const std::size_t hi = std::min((chunk + 1) * chunk_triangles, start + take);
            assemble_triangles(draw, done + (lo - start), done + (hi - start), chunks[chunk].triangles,
                               chunks[chunk].bins, workers[std::size_t(worker)].stats);
        });
        batch_triangles += take;
        done += take;
        if (batch_triangles == batch_capacity()) flush();
    }
}

void Renderer::Impl::flush() {
    if (batch_triangles == 0) return;
    // Light spans are bound now: light_storage may have grown since each draw.
    for (std::size_t d = 0; d < draws.size(); ++d) {
        const std::size_t first = draw_light_first[d];
        const std::size_t count = (d + 1 < draws.size() ? draw_light_first[d + 1] : light_storage.size()) - first;
        draws[d].shade.lights = std::span<const ShadeLight>(light_storage.data() + first, count);
    }
    const std::size_t used = items(batch_triangles, chunk_triangles);
    pool.parallel_for(used, [&](std::size_t c, int) { chunks[c].bins.build(); });

    const Bins& grid = chunks[0].bins;
    pool.parallel_for(std::size_t(grid.tile_count()), [&](std::size_t tile, int worker) {
        const int tx = int(tile) % grid.tiles_x(), ty = int(tile) / grid.tiles_x();
        TileWork work{tx * tile_size, ty * tile_size,
                      std::min(width, (tx + 1) * tile_size), std::min(height, (ty + 1) * tile_size),
                      width, height, {}, nullptr, draws.data(), &target};
        std::uint64_t shaded = 0;
        for (std::size_t c = 0; c < used; ++c) {
            work.triangles = chunks[c].bins.tile(int(tile));
            if (work.triangles.empty()) continue;
            work.setup = chunks[c].triangles.data();
            shaded += backend->rasterize_tile(work);
        }
        workers[std::size_t(worker)].stats.pixels_shaded += shaded;
    });
    for (std::size_t c = 0; c < used; ++c) {
        chunks[c].triangles.clear();
        chunks[c].bins.clear();
    }
    batch_triangles = 0;
}

Renderer::Renderer(int width, int height, const RendererConfig& config) {
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        throw Error("Renderer: image size " + size + " is outside 1x1 to 16384x16384");
    const int threads = thread_count(config.threads);
    const Backend& backend = backend_for(config.isa);
    const std::uint64_t needed = memory_needed(width, height, threads);
    const std::uint64_t available = memory_available();
    if (needed > available)
        throw Error("Renderer: a " + size + " image needs " + gibibytes(needed) + ", more than the " +
                    gibibytes(available) + " this process may use (physical memory, RLIMIT_AS)");
    try {
        impl_ = std::make_unique<Impl>(width, height, threads, backend);
    } catch (const std::bad_alloc&) {
        throw Error("Renderer: cannot allocate " + gibibytes(needed) + " for a " + size + " image");
    }
}

std::uint64_t Renderer::memory_needed(int width, int height, int threads) {
    const auto ceil_div = [](std::int64_t a, std::int64_t b) { return std::uint64_t((a + b - 1) / b); };
    const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
    const std::uint64_t blocks = ceil_div(width, block_size) * ceil_div(height, block_size);
    const std::uint64_t tiles = ceil_div(width, tile_size) * ceil_div(height, tile_size);
    const std::uint64_t chunks = std::max(min_batch_chunks, chunks_per_thread * std::size_t(thread_count(threads)));
    constexpr std::uint64_t pixel_bytes = sizeof(std::uint32_t) + sizeof(float);  // color, depth
    // Per chunk: its reserved set-up triangles and its bins' tile offsets and
    // cursors (bins.hpp); the tile entries grow with use and are not counted.
    const std::uint64_t chunk_bytes = chunk_triangles * sizeof(SetupTriangle) + (2 * tiles + 1) * sizeof(std::uint32_t);
    return pixels * pixel_bytes + blocks * block_pixels * pixel_bytes + chunks * chunk_bytes;
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void Renderer::begin_frame(const FrameSetup& setup) {
    Impl& r = *impl_;
    r.frame = setup;
    r.view_projection = setup.camera.projection(float(r.width) / float(r.height)) * setup.camera.view();
    r.light_storage.clear();
    r.draws.clear();
    r.draw_light_first.clear();
    for (Chunk& c : r.chunks) {
        c.triangles.clear();
        c.bins.clear();
    }
    r.batch_triangles = 0;
    for (WorkerState& w : r.workers) w.stats = {};
    const std::uint32_t background = pack_background(setup.background, setup.options.srgb);
    r.for_block_rows([&](int first, int last) { r.target.clear(background, 1.0f, first, last); });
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
    r.check_indices(mesh);

    const RenderOptions& options = r.frame.options;
    r.draw_light_first.push_back(r.light_storage.size());
    const ShadeParams shade = make_shade_params(material, r.frame.lights, r.frame.camera.eye, options, r.light_storage);
    r.draws.push_back({shade, options.shading, options.srgb});

    r.transform(mesh, VertexTransform(model, r.view_projection), shade);
    r.assemble({&mesh, r.vertices, r.projected, &shade, options, {r.width, r.height}, r.guard,
                static_cast<std::uint32_t>(r.draws.size() - 1)});
}

void Renderer::end_frame() {
    Impl& r = *impl_;
    if (!r.in_frame) throw Error("Renderer::end_frame: called without begin_frame()");
    r.flush();
    r.for_block_rows([&](int first, int last) { r.target.resolve(r.framebuffer, first, last); });
    r.in_frame = false;
}

const Framebuffer& Renderer::framebuffer() const { return impl_->framebuffer; }
const FrameStats& Renderer::stats() const {
    // No worker runs between calls, so the per-worker counts are settled.
    const Impl& r = *impl_;
    r.stats = {};
    for (const WorkerState& w : r.workers) add(r.stats, w.stats);
    return r.stats;
}
Isa Renderer::isa() const { return impl_->backend->isa; }
int Renderer::threads() const { return impl_->pool.size(); }

}  // namespace raster
