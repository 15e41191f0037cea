#include "pipeline/batch.hpp"

#include <algorithm>
#include <bit>
#include <limits>

namespace raster::pipeline {

namespace {

// Chunks per batch. One thread: 32, a batch whose set-up triangles stay in
// cache from setup to the back end. Several: at least 64, since their back
// end reads set-up triangles from memory anyway (setup_list.hpp), and a
// longer batch has fewer jobs to wait for and fewer tiles stored and
// reloaded between batches; and 4 per thread, so the front end balances
// even when a batch ends mid-draw.
std::size_t batch_chunks(int threads) {
    return threads == 1 ? 32 : std::max<std::size_t>(64, 4 * std::size_t(threads));
}
// A draw of at most this many triangles and vertices is deferred
// (batch.hpp); pending draws hold at most capacity() vertices together.
constexpr std::size_t max_deferred_triangles = 4 * chunk_triangles;
constexpr std::size_t max_deferred_vertices = 4096;
// Vertices per vertex-transform work item.
constexpr std::size_t vertex_range = 4096;

std::size_t items(std::size_t count, std::size_t per_item) { return (count + per_item - 1) / per_item; }

void accumulate(FrameStats& into, const FrameStats& s) {
    into.triangles_in += s.triangles_in;
    into.triangles_clipped += s.triangles_clipped;
    into.triangles_culled += s.triangles_culled;
    into.triangles_drawn += s.triangles_drawn;
    into.pixels_shaded += s.pixels_shaded;
}

int tiles_along(int pixels) { return (pixels + tile_size - 1) / tile_size; }

}  // namespace

Batch::Batch(Framebuffer& framebuffer, ThreadPool& pool, const Backend& backend, int samples)
    : framebuffer_(framebuffer),
      pool_(pool),
      backend_(backend),
      width_(framebuffer.width()),
      height_(framebuffer.height()),
      guard_(width_, height_),
      tiles_x_(tiles_along(width_)),
      tiles_y_(tiles_along(height_)),
      setup_memory_(batch_chunks(pool.size()) * chunk_triangles * sizeof(SetupTriangle)),
      workers_(std::size_t(pool.size())) {
    chunks_.reserve(batch_chunks(pool.size()));
    auto* const setup = static_cast<SetupTriangle*>(setup_memory_.data());
    while (chunks_.size() < chunks_.capacity()) {
        Chunk& chunk = chunks_.emplace_back(pool.size() > 1);
        chunk.bins.resize(width_, height_);
        chunk.triangles.use(setup + (chunks_.size() - 1) * chunk_triangles, chunk_triangles);
    }
    for (WorkerState& worker : workers_) worker.tile.resize(tile_size, tile_size);
    tile_drawn_.resize(std::size_t(tile_count()));
    tile_reach_.resize(tile_drawn_.size());
    tile_filled_.assign(tile_drawn_.size(), 1);
    busy_tiles_.reserve(tile_drawn_.size());
    if (samples > 1) samples_.resize(tile_count(), pool.size(), tile_size, samples);
}

Batch::~Batch() {
    try {
        wait();
    } catch (...) {  // a started back end's exception has no one to go to now
    }
}

std::uint64_t Batch::memory_needed(int width, int height, int threads, int samples, const OutputRequest& outputs) {
    const std::uint64_t tiles = std::uint64_t(tiles_along(width)) * std::uint64_t(tiles_along(height));
    const std::uint64_t chunks = batch_chunks(threads);
    constexpr std::uint64_t pixel_bytes = sizeof(std::uint32_t) + sizeof(float);  // color, depth
    // The chunks' set-up triangles, in huge pages; per chunk its bins' tile offsets, cursors
    // and occupancy bits (bins.hpp); the tile entries grow with use and are not counted.
    const std::uint64_t setup_bytes = huge_block_bytes(chunks * chunk_triangles * sizeof(SetupTriangle));
    const std::uint64_t chunk_bytes = (2 * tiles + 1) * sizeof(std::uint32_t) + (tiles + 63) / 64 * 8;
    // Per thread: its tile target. Per tile: two state bytes, its reach and its place in the busy list.
    const std::uint64_t thread_bytes = std::uint64_t(tile_size) * tile_size * pixel_bytes;
    const std::uint64_t sample_bytes =
        samples > 1 ? SampleBuffer::bytes_needed(int(tiles), threads, tile_size, samples) : 0;
    // Per chunk with triangle ids or normals: its triangles' OutputSetup.
    const std::uint64_t output_bytes =
        outputs.triangle_id || outputs.normal ? chunks * chunk_triangles * sizeof(OutputSetup) : 0;
    return (2 + sizeof(std::uint32_t) + sizeof(BusyTile)) * tiles + setup_bytes + chunks * chunk_bytes +
           std::uint64_t(threads) * thread_bytes + sample_bytes + output_bytes +
           OutputBuffer::bytes_needed(width, height, samples, outputs);
}

void Batch::begin(const BatchFrame& frame) {
    wait();  // an abandoned frame's back end
    frame_ = frame;
    if (frame.outputs.depth) frame_.keep_depth = true;  // a one-sample frame's depth output is its z-buffer
    outputs_.begin(width_, height_, samples_.samples(), frame.outputs);
    lights_.clear();
    draws_.clear();
    textures_.clear();
    triangles_ = 0;  // the chunks are emptied as the batch reaches them (for_each_chunk)
    batches_ = 0;
    reach_known_ = false;
    clear_pending();
    for (WorkerState& w : workers_) w.stats = {};
    std::fill(tile_drawn_.begin(), tile_drawn_.end(), std::uint8_t{0});
}

void Batch::add(const MeshView& mesh, const SurfaceMaterial& material, const glm::mat4& model, std::uint32_t object_id,
                bool last) {
    // A started back end reads the draw records and lights in place.
    if (draws_.size() == draws_.capacity() || lights_.size() + frame_.lights.size() > lights_.capacity()) wait();
    RenderOptions options = frame_.options;
    if (material.double_sided) options.cull = Cull::none;
    // A blended draw receives no shadow (docs/scene-format.md, "Shadows").
    const bool blend = material.alpha_mode == AlphaMode::blend;
    const ShadeParams shade = make_shade_params(material.shading, frame_.lights, frame_.eye, options, lights_,
                                                blend ? std::span<const ShadowLookup* const>() : frame_.shadows);
    const SurfaceDraw maps{material.diffuse_map.get(),
                           material.specular_map.get(),
                           material.emission_map.get(),
                           material.alpha_map.get(),
                           material.alpha,
                           material.alpha_mode == AlphaMode::mask,
                           material.alpha_cutoff,
                           mesh.colors.empty()};
    const bool surface = maps.diffuse_map || maps.specular_map || maps.emission_map || maps.alpha_map || maps.mask ||
                         blend || !mesh.colors.empty();
    // Blended draws are left out of the extra outputs (the contract's "Extra outputs").
    draws_.push_back({shade, options.shading, options.srgb, surface, blend, maps,
                      object_id != 0 ? object_id : std::uint32_t(draws_.size() + 1), !blend});
    for (const auto* map : {&material.diffuse_map, &material.specular_map, &material.emission_map, &material.alpha_map})
        if (surface && *map) textures_.push_back(*map);

    const auto draw = static_cast<std::uint32_t>(draws_.size() - 1);
    const std::size_t vertex_count = mesh.positions.size();
    const std::size_t triangles = mesh.triangle_count();
    // A small draw joins the pending ones while they all fit the batch. The
    // pending draws run first whenever this one does not join them, so that
    // triangles keep their submission order; after that it joins an empty
    // pending set if it fits what is left of the batch (else it is split
    // across batches below).
    const bool small = triangles <= max_deferred_triangles && vertex_count <= max_deferred_vertices;
    const auto joins = [&] {
        return small && pending_triangles_ + triangles <= capacity() - triangles_ &&
               vertices_.size() + vertex_count <= capacity();
    };
    if (!joins()) assemble_pending();
    // A small draw is not split across batches: one that does not fit what
    // is left of this batch starts the next, while the workers draw this one.
    if (small && !joins()) start_tiles();
    const VertexTransform xf(model, frame_.view_projection);
    if (!joins()) {
        const std::size_t base = reserve_vertices(vertex_count, surface);
        pool_.parallel_for(items(vertex_count, vertex_range), [&](std::size_t item, int) {
            const std::size_t first = item * vertex_range;
            transform(mesh, xf, shade, surface, base, first, std::min(vertex_count, first + vertex_range));
        });
        assemble({mesh.indices, !mesh.normals.empty(), vertices_, projected_, &shade, shade.lights_in(lights_), options,
                  viewport(), guard_, draw, backend_.light_vertices, backend_.setup_group,
                  surface ? std::span<const VertexSurface>(surface_vertices_).subspan(base, vertex_count)
                          : std::span<const VertexSurface>(),
                  outputs_.planes().per_triangle()},
                 last);
        clear_pending();  // only the vertices of this draw, none pending
        return;
    }
    // Copied, for the mesh may be released once add() returns; if an append
    // throws, the arrays are cut back, so no entry refers to what is missing.
    const std::size_t first_index = pending_indices_.size(), first_vertex = vertices_.size();
    const bool copied = copies_pending();
    const auto copy = [&](auto& to, const auto& from) {
        if (from.empty()) return;
        to.resize(first_vertex + vertex_count);
        std::copy(from.begin(), from.end(), to.begin() + std::ptrdiff_t(first_vertex));
    };
    try {
        pending_indices_.insert(pending_indices_.end(), mesh.indices.begin(), mesh.indices.end());
        reserve_vertices(vertex_count, surface);
        if (copied) {
            copy(pending_positions_, mesh.positions);
            copy(pending_normals_, mesh.normals);
            if (surface) {
                copy(pending_uvs_, mesh.uvs);
                copy(pending_colors_, mesh.colors);
            }
        } else {
            transform(mesh, xf, shade, surface, first_vertex, 0, vertex_count);
        }
        pending_.push_back({draw, triangles_ + pending_triangles_, triangles, first_index, first_vertex, vertex_count,
                            xf, !mesh.normals.empty(), surface && !mesh.uvs.empty(), surface && !mesh.colors.empty(),
                            surface, options.cull});
    } catch (...) {
        pending_indices_.resize(first_index);
        const auto cut = [&](auto& v) { v.resize(std::min(v.size(), first_vertex)); };
        cut(vertices_), cut(projected_), cut(surface_vertices_), cut(vertex_specular_);
        cut(pending_positions_), cut(pending_normals_), cut(pending_uvs_), cut(pending_colors_);
        throw;
    }
    pending_triangles_ += triangles;
}

void Batch::finish() {
    assemble_pending();
    draw_tiles(true);
    fill_undrawn_tiles();
    if (outputs_.request().any()) {
        pool_.parallel_for(tile_drawn_.size(), [&](std::size_t tile, int) {
            if (tile_drawn_[tile]) return;
            const PixelRect r = tile_rect(int(tile));
            outputs_.clear(r.x0, r.y0, r.x1, r.y1);
        });
    }
    outputs_.finish(framebuffer_, pool_);
}

FrameStats Batch::stats() const {
    wait();
    FrameStats sum;
    for (const WorkerState& w : workers_) accumulate(sum, w.stats);
    return sum;
}

PixelRect Batch::tile_rect(int index) const {
    const int x = index % tiles_x_ * tile_size, y = index / tiles_x_ * tile_size;
    return {x, y, std::min(width_, x + tile_size), std::min(height_, y + tile_size)};
}

std::size_t Batch::reserve_vertices(std::size_t count, bool surface) {
    const std::size_t base = vertices_.size();
    vertices_.resize(base + count);
    projected_.resize(base + count);
    if (surface) {
        surface_vertices_.resize(base + count);
        vertex_specular_.resize(base + count);
    }
    return base;
}

void Batch::transform(const MeshView& mesh, const VertexTransform& xf, const ShadeParams& shade, bool surface,
                      std::size_t base, std::size_t first, std::size_t last) {
    const std::span<ClipVertex> out = std::span(vertices_).subspan(base, mesh.positions.size());
    const std::span<ProjectedVertex> out_projected = std::span(projected_).subspan(base, mesh.positions.size());
    const bool lit = !mesh.normals.empty() && frame_.options.shading == Shading::gouraud;
    backend_.transform_project(mesh, xf, viewport(), guard_, first, last, out, out_projected);
    // Lit in a second pass over the range (4096 vertices, 208 KiB, still in
    // cache), as transform_vertices does; a surface draw's in two parts
    // (light_point_parts), its specular part beside the vertex.
    const std::span<glm::vec3> specular =
        surface && lit ? std::span(vertex_specular_).subspan(base + first, last - first) : std::span<glm::vec3>();
    if (lit) backend_.light_vertices(shade, shade.lights_in(lights_), out.subspan(first, last - first), specular);
    if (!surface) return;
    for (std::size_t i = first; i < last; ++i) {
        VertexSurface& s = surface_vertices_[base + i];
        s.uv = mesh.uvs.empty() ? glm::vec2(0.0f) : mesh.uvs[i];
        s.color = mesh.colors.empty() ? glm::vec4(1.0f) : mesh.colors[i];
        s.specular = lit ? specular[i - first] : glm::vec3(0.0f);
    }
}

void Batch::transform_pending() {
    pool_.parallel_for(items(vertices_.size(), vertex_range), [&](std::size_t item, int) {
        const std::size_t lo = item * vertex_range, hi = std::min(vertices_.size(), lo + vertex_range);
        // The pending draws overlapping [lo, hi), in submission order.
        auto p = std::upper_bound(pending_.begin(), pending_.end(), lo, [](std::size_t at, const PendingDraw& d) {
            return at < d.first_vertex + d.vertex_count;
        });
        for (; p != pending_.end() && p->first_vertex < hi; ++p) {
            const std::size_t v = p->first_vertex, n = p->vertex_count;
            const auto part = [&]<class T>(const UninitializedVector<T>& all, bool has) {
                return has ? std::span<const T>(all).subspan(v, n) : std::span<const T>();
            };
            const MeshView mesh{std::span<const glm::vec3>(pending_positions_).subspan(v, n),
                                part(pending_normals_, p->has_normals),
                                {},
                                part(pending_uvs_, p->has_uvs),
                                part(pending_colors_, p->has_colors)};
            transform(mesh, p->xf, draws_[p->draw].shade, p->surface, v, std::max(lo, v) - v, std::min(hi, v + n) - v);
        }
    });
}

template <class Fn>
void Batch::for_each_chunk(std::size_t start, std::size_t count, Fn&& fn) {
    const std::size_t first_chunk = start / chunk_triangles;
    const std::size_t last_chunk = (start + count - 1) / chunk_triangles;
    pool_.parallel_for(last_chunk - first_chunk + 1, [&](std::size_t i, int worker) {
        const std::size_t chunk = first_chunk + i;
        const std::size_t begin = chunk * chunk_triangles, end = begin + chunk_triangles;
        // A batch fills its chunks in order, so the call that starts a chunk
        // empties what it held in the last batch: here, by the worker that
        // filled it then (thread_pool.hpp), rather than on the calling thread
        // at the flush, which took each tile counter's line from that core.
        if (start <= begin) {
            chunks_[chunk].triangles.clear();
            chunks_[chunk].bins.clear();
            chunks_[chunk].surfaces.clear();
            chunks_[chunk].outputs.clear();
        }
        fn(chunks_[chunk], std::max(begin, start), std::min(end, start + count), workers_[std::size_t(worker)].stats);
        // A chunk filled to its end takes no more triangles this batch: its
        // tile lists are built now, by the worker that has its tile
        // rectangles in cache, instead of in a pass of their own at the
        // flush (one job fewer per batch to wait for).
        if (start + count >= end) chunks_[chunk].bins.build();
    });
}

void Batch::assemble(const DrawContext& draw, bool last) {
    const std::size_t count = draw.indices.size() / 3;
    if (last && samples_.samples() > 1 && count > capacity() - triangles_) find_reach(draw);
    for (std::size_t done = 0; done < count;) {
        // This round: the draw's next triangles, up to the end of the batch.
        const std::size_t take = std::min(count - done, capacity() - triangles_);
        const std::size_t start = triangles_;
        for_each_chunk(start, take, [&](Chunk& chunk, std::size_t lo, std::size_t hi, FrameStats& counts) {
            assemble_triangles(draw, done + (lo - start), done + (hi - start), chunk.triangles, chunk.bins,
                               chunk.surfaces, chunk.outputs, counts);
        });
        triangles_ += take;
        done += take;
        if (triangles_ == capacity()) start_tiles();
    }
}

void Batch::find_reach(const DrawContext& draw) {
    const std::size_t count = draw.indices.size() / 3, first = capacity() - triangles_;
    std::fill(tile_reach_.begin(), tile_reach_.end(), batches_);
    reach_known_ = true;
    constexpr std::uint32_t unbounded = outcode_clip_bits | vertex_not_finite | vertex_no_window;
    const Cull cull = draw.options.cull;
    // A piece of 64 triangles lies in one batch (a batch is whole chunks
    // from `first` on), and is small enough that its box is close to its
    // triangles for a mesh made in order (a sphere's piece of a ring of
    // latitude, not the ring's box). Its bound is that of the triangles
    // setup may keep: those no plane rejects whole, not culled by facing
    // (place_triangle's test), each within a pixel of its corners; one that
    // a plane clips, or with a corner without a window position, may reach
    // any tile.
    constexpr std::size_t piece = 64;
    static_assert(chunk_triangles % piece == 0);
    for (std::size_t lo = first; lo < count; lo += piece) {
        const auto batch = std::uint32_t(batches_ + 1 + (lo - first) / capacity());
        std::int32_t x0 = std::numeric_limits<std::int32_t>::max(), y0 = x0, x1 = -x0, y1 = -x0;
        bool whole = false;
        for (std::size_t t = lo; t < std::min(count, lo + piece) && !whole; ++t) {
            const ProjectedVertex& a = draw.projected[draw.indices[3 * t]];
            const ProjectedVertex& b = draw.projected[draw.indices[3 * t + 1]];
            const ProjectedVertex& c = draw.projected[draw.indices[3 * t + 2]];
            if (a.code & b.code & c.code & ~(vertex_not_finite | vertex_no_window)) continue;
            whole = ((a.code | b.code | c.code) & unbounded) != 0;
            // place_triangle's area; wrapping, for a corner without a window
            // position (which makes the piece whole) has none.
            const auto d = [](std::int32_t p, std::int32_t q) { return std::uint64_t(std::int64_t(p) - q); };
            const auto area = std::int64_t(d(b.window.x, a.window.x) * d(c.window.y, a.window.y) -
                                           d(c.window.x, a.window.x) * d(b.window.y, a.window.y));
            if (!whole && (area == 0 || (cull == Cull::back && area > 0) || (cull == Cull::front && area < 0)))
                continue;
            x0 = std::min({x0, a.window.x, b.window.x, c.window.x});
            x1 = std::max({x1, a.window.x, b.window.x, c.window.x});
            y0 = std::min({y0, a.window.y, b.window.y, c.window.y});
            y1 = std::max({y1, a.window.y, b.window.y, c.window.y});
        }
        if (!whole && x0 > x1) continue;  // setup keeps none of them
        int tx0 = 0, ty0 = 0, tx1 = tiles_x_ - 1, ty1 = tiles_y_ - 1;
        if (!whole) {
            const auto tile_of = [](std::int32_t fixed_x, int pixels, int step) {
                return std::clamp(fixed_x / fixed::one + step, 0, pixels - 1) / tile_size;
            };
            tx0 = tile_of(x0, width_, -1), tx1 = tile_of(x1, width_, 1);
            ty0 = tile_of(y0, height_, -1), ty1 = tile_of(y1, height_, 1);
        }
        for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx) tile_reach_[std::size_t(ty * tiles_x_ + tx)] = batch;
    }
}

void Batch::assemble_pending() {
    if (pending_triangles_ == 0) {  // none, or only draws of no triangles
        clear_pending();
        return;
    }
    if (copies_pending()) transform_pending();  // else add() transformed them
    for_each_chunk(
        triangles_, pending_triangles_, [&](Chunk& chunk, std::size_t lo, std::size_t hi, FrameStats& counts) {
            // The pending draws overlapping [lo, hi), in submission order.
            auto p = std::upper_bound(pending_.begin(), pending_.end(), lo, [](std::size_t at, const PendingDraw& d) {
                return at < d.first_triangle + d.triangles;
            });
            for (; p != pending_.end() && p->first_triangle < hi; ++p) {
                const ShadeParams& shade = draws_[p->draw].shade;
                RenderOptions options = frame_.options;
                options.cull = p->cull;
                const DrawContext draw{
                    std::span(pending_indices_).subspan(p->first_index, 3 * p->triangles),
                    p->has_normals,
                    std::span(vertices_).subspan(p->first_vertex, p->vertex_count),
                    std::span(projected_).subspan(p->first_vertex, p->vertex_count),
                    &shade,
                    shade.lights_in(lights_),
                    options,
                    viewport(),
                    guard_,
                    p->draw,
                    backend_.light_vertices,
                    backend_.setup_group,
                    p->surface
                        ? std::span<const VertexSurface>(surface_vertices_).subspan(p->first_vertex, p->vertex_count)
                        : std::span<const VertexSurface>(),
                    outputs_.planes().per_triangle()};
                assemble_triangles(draw, std::max(lo, p->first_triangle) - p->first_triangle,
                                   std::min(hi, p->first_triangle + p->triangles) - p->first_triangle, chunk.triangles,
                                   chunk.bins, chunk.surfaces, chunk.outputs, counts);
            }
        });
    triangles_ += pending_triangles_;
    clear_pending();
    if (triangles_ == capacity()) start_tiles();
}

void Batch::clear_pending() {
    pending_.clear();
    pending_indices_.clear();
    pending_triangles_ = 0;
    pending_positions_.clear();
    pending_normals_.clear();
    pending_uvs_.clear();
    pending_colors_.clear();
    vertices_.clear();
    projected_.clear();
    surface_vertices_.clear();
    vertex_specular_.clear();
}

void Batch::draw_tiles(bool last_of_frame) {
    if (triangles_ == 0) return;
    prepare_tiles(last_of_frame);
    pool_.parallel_for(busy_tiles_.size(), tile_job_);
    triangles_ = 0;  // the chunks are emptied as the next batch reaches them (for_each_chunk)
}

void Batch::start_tiles() {
    if (triangles_ == 0) return;
    prepare_tiles(false);
    pool_.start(busy_tiles_.size(), tile_job_);
    triangles_ = 0;
}

void Batch::prepare_tiles(bool last_of_frame) {
    wait();  // the last batch's back end, which reads busy_tiles_
    const std::size_t used = items(triangles_, chunk_triangles);
    const std::uint32_t batch = batches_++;
    tile_pass_ = {!last_of_frame || frame_.keep_depth, used, draws_.data(), lights_};
    // for_each_chunk built every full chunk's lists; the last may be partial.
    if (triangles_ % chunk_triangles != 0) chunks_[used - 1].bins.build();

    // The back end's items are the tiles the batch draws, not all tiles: so
    // the pool's blocks (thread_pool.hpp) split the drawn area. A batch of a
    // mesh submitted in order covers a band of tiles; the first chunks,
    // which worker 0 set up, mostly fill the band's first tiles, which it
    // then draws. They are found from the chunks' occupancy bits, 64 tiles
    // at a time, since this runs on the calling thread while the others may wait.
    busy_tiles_.clear();
    const std::size_t words = (std::size_t(tile_count()) + 63) / 64;
    for (std::size_t w = 0; w < words; ++w) {
        std::uint64_t busy = 0;
        for (std::size_t c = 0; c < used; ++c) busy |= chunks_[c].bins.occupied()[w];
        for (; busy != 0; busy &= busy - 1) {
            const int bit = std::countr_zero(busy);
            std::uint32_t c = 0;
            while ((chunks_[c].bins.occupied()[w] >> bit & 1) == 0) ++c;
            const auto tile = std::uint32_t(w * 64 + std::size_t(bit));
            // The samples of a tile the frame first draws here stay in the
            // worker's scratch tile unless a later batch may draw it.
            const bool keep = !last_of_frame && !tile_drawn_[tile] && (!reach_known_ || tile_reach_[tile] > batch);
            busy_tiles_.push_back({tile, c, keep});
        }
    }
}

void Batch::draw_tile(std::size_t item, int worker) {
    const std::size_t used = tile_pass_.used;
    const std::size_t tile = busy_tiles_[item].tile;
    std::size_t c = busy_tiles_[item].first_chunk;
    WorkerState& state = workers_[std::size_t(worker)];
    const PixelRect r = tile_rect(int(tile));
    // A multisampled tile is drawn in the worker's scratch tile when the
    // frame first draws it, else in place in the SampleBuffer, which keeps
    // it from batch to batch (render_target.hpp); resolved after each.
    const bool multisampled = samples_.samples() > 1;
    SampleTile samples{}, kept{};
    if (multisampled) {
        kept = samples_.tile(int(tile), r.x0, r.y0, &state.touched_blocks);
        samples = tile_drawn_[tile] ? kept : samples_.scratch(worker, r.x0, r.y0, &state.touched_blocks);
        // The frame's first batch here resolves every block, so those
        // no triangle reaches get the background (SampleTile).
        state.touched_blocks = tile_drawn_[tile] ? 0 : ~std::uint64_t(0);
        if (!tile_drawn_[tile]) *samples.live = *samples.composed = 0;
    } else {
        state.tile.place(r.x0, r.y0);
        if (tile_drawn_[tile]) state.tile.load(framebuffer_);
        else if (!state.tile_cleared) backend_.clear_tile_depth(state.tile);
        state.tile_cleared = false;
    }
    // The first two triangles of each of the tile's lists are asked for
    // before any is drawn: with several threads they come from memory
    // (setup_list.hpp), and the lane loop's own prefetch only reaches
    // ahead within a list, so each list would begin with two misses in turn.
    for (std::size_t k = c; k < used; ++k) {
        const std::span<const std::uint32_t> list = chunks_[k].bins.tile(int(tile));
        for (std::size_t i = 0; i < std::min<std::size_t>(list.size(), 2); ++i) chunks_[k].triangles.prefetch(list[i]);
    }
    // The outputs' pixels are cleared when a batch first draws the tile in the frame.
    const bool outputs = outputs_.request().any();
    if (outputs && !tile_drawn_[tile]) outputs_.clear(r.x0, r.y0, r.x1, r.y1);
    TileWork work{r.x0,
                  r.y0,
                  r.x1,
                  r.y1,
                  width_,
                  height_,
                  {},
                  nullptr,
                  tile_pass_.draws,
                  tile_pass_.lights,
                  &state.tile,
                  multisampled ? &samples : nullptr,
                  nullptr,
                  &frame_.resolve};
    const auto rasterize = multisampled ? backend_.rasterize_tile_samples : backend_.rasterize_tile;
    for (; c < used; ++c) {
        work.triangles = chunks_[c].bins.tile(int(tile));
        if (work.triangles.empty()) continue;
        work.setup = chunks_[c].triangles.data();
        work.surface = chunks_[c].surfaces.data();
        if (outputs) {
            work.outputs = &outputs_.planes();
            work.output_setup = chunks_[c].outputs.data();
        }
        state.stats.pixels_shaded += rasterize(work);
    }
    if (multisampled) {
        backend_.resolve_tile(samples, framebuffer_, frame_.resolve, tile_pass_.keep_depth,
                              busy_tiles_[item].keep_samples ? &kept : nullptr);
    } else {
        backend_.store_tile(state.tile, framebuffer_, frame_.background, tile_pass_.keep_depth);
        state.tile_cleared = true;
    }
    tile_drawn_[tile] = 1;
    tile_filled_[tile] = 0;
}

void Batch::fill_undrawn_tiles() {
    const std::uint32_t background = frame_.background;
    pool_.parallel_for(tile_drawn_.size(), [&](std::size_t tile, int) {
        if (tile_drawn_[tile] || (tile_filled_[tile] && filled_background_ == background)) return;
        const PixelRect r = tile_rect(int(tile));
        fill_rect(framebuffer_, r.x0, r.y0, r.x1, r.y1, background, far_depth);
        tile_filled_[tile] = 1;
    });
    filled_background_ = background;
}

}  // namespace raster::pipeline
