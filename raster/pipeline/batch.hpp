// The frame's batch: what lies between the front end (vertex transform,
// assembly, clipping, setup, binning) and the back end (per-tile
// rasterization and shading), as llvmpipe's lp_scene holds it between
// lp_setup and lp_rast. It owns the chunks of set-up triangles and their
// tile lists, the draws whose assembly is deferred, the frame's draw records
// and lights, the tile grid and each tile's state, and the flush that hands
// the tiles to the back end. The renderer (raster/renderer.cpp) checks its
// input and drives a frame through three calls: begin, add, finish.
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
//
// A small draw is deferred: its indices and vertex attributes are copied,
// and the transform and then the assembly of every pending draw run as two
// parallel passes when the batch would overflow, a large draw comes, or the
// frame ends, so that many small draws share the workers instead of each
// giving them a few chunks, or running on the calling thread alone (a draw
// of a few thousand vertices is one transform item); with one thread its
// vertices are transformed at once instead. docs/threads.md, "The
// measurements behind the code's choices", has the figures for this file's
// choices.
//
// The back end draws a tile in its worker's own tile-sized target (see
// render_target.hpp) and stores it into the framebuffer; tiles no triangle
// touched in the frame are filled with the background at the end. The frame
// so writes each pixel once (plus once per further batch that draws it),
// and never clears or copies a whole image-sized buffer. A tile that already
// holds nothing but this background (it was filled, and not drawn since) is
// not written again: only the batch writes its framebuffer, so the fill
// would store the bytes that are there.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/assemble.hpp"
#include "pipeline/bin.hpp"
#include "pipeline/clip.hpp"
#include "pipeline/lighting.hpp"
#include "pipeline/output_planes.hpp"
#include "pipeline/platform.hpp"
#include "pipeline/project.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline/render_target.hpp"
#include "pipeline/setup_list.hpp"
#include "pipeline/thread_pool.hpp"
#include "pipeline/uninitialized.hpp"
#include "pipeline/vertex.hpp"
#include "raster/framebuffer.hpp"
#include "raster/types.hpp"

namespace raster::pipeline {

// Input triangles per chunk: the front end's work item. Large enough that a
// chunk's setup dwarfs claiming it; small enough that a large draw is
// hundreds of items.
inline constexpr std::size_t chunk_triangles = 1024;

// What every draw of a frame shares, as the batch needs it.
struct BatchFrame {
    glm::mat4 view_projection{1.0f};
    glm::vec3 eye{0.0f};            // the camera's position, for lighting
    std::span<const Light> lights;  // alive and unchanged until finish()
    // Per light, its shadow map or nullptr (or empty: none), alive until finish().
    std::span<const ShadowLookup* const> shadows;
    RenderOptions options{};
    std::uint32_t background = 0;  // packed (color.hpp), with its alpha
    ResolveBackground resolve{};   // the background as a multisampled frame's resolve takes it
    bool keep_depth = true;        // FrameSetup::keep_depth
    OutputRequest outputs{};       // FrameSetup::outputs
};

// A tile's pixel rectangle [x0, x1) x [y0, y1), clipped to the image.
struct PixelRect {
    int x0, y0, x1, y1;
};

class Batch {
public:
    // Draws into `framebuffer` with `pool`'s threads on `backend`; all three
    // outlive the batch. Above 1 `samples` per pixel (valid_sample_count)
    // it draws into its SampleBuffer and resolves each tile it stores.
    Batch(Framebuffer& framebuffer, ThreadPool& pool, const Backend& backend, int samples = 1);
    ~Batch();
    Batch(const Batch&) = delete;
    Batch& operator=(const Batch&) = delete;

    // Bytes a batch for this image, thread count (>= 1) and sample count
    // allocates up front or on first use, the framebuffer not included
    // (Renderer::memory_needed), with the extra outputs `outputs` asks for.
    static std::uint64_t memory_needed(int width, int height, int threads, int samples = 1,
                                       const OutputRequest& outputs = {});

    // Starts a frame; an open frame's draws are discarded.
    void begin(const BatchFrame& frame);
    // Adds a draw whose input the caller has checked (indices in range, a
    // whole number of triangles, a normal per position if any, the limits of
    // raster/limits.hpp). The mesh may be released once add() returns.
    // Its maps must stay alive until finish() (the batch keeps a reference).
    // `object_id` is its FrameOutputs::object_id (0: its place in the frame plus 1).
    // `last`: no draw follows it in the frame (FrameSetup::draws), so the
    // batches it fills know which tiles a later batch can reach.
    void add(const MeshView& mesh, const SurfaceMaterial& material, const glm::mat4& model, std::uint32_t object_id = 0,
             bool last = false);
    // The frame's last flush (depth kept only if the frame asked to), then
    // the background into every tile the frame did not draw, then the
    // extra outputs into outputs().
    void finish();
    // The last finished frame's extra outputs.
    const FrameOutputs& outputs() const { return outputs_.view(); }

    // The frame's counts so far, summed over the workers (after wait()).
    FrameStats stats() const;
    // Returns once the back end of a full batch, which runs while the caller
    // goes on adding draws (start_tiles), has drawn its tiles into the
    // framebuffer and the outputs.
    void wait() const { pool_.wait(); }

private:
    // One chunk of a batch: its set-up triangles in submission order and their
    // tile lists. Written by one worker at a time; a cache line apart, since
    // appending writes the vector's end pointer once per triangle and neighbours
    // are set up at the same time.
    struct alignas(64) Chunk {
        // Streamed when other threads read it (setup_list.hpp).
        explicit Chunk(bool streaming) : triangles(streaming) {}

        SetupList triangles;
        Bins bins;
        std::vector<SurfaceSetup> surfaces;  // surface draws' triangles' (assemble_triangles)
        std::vector<OutputSetup> outputs;    // in a frame with triangle ids or normals, every triangle's
    };

    // A deferred draw: its place in the batch and in the pending arrays.
    struct PendingDraw {
        std::uint32_t draw;          // its DrawRecord
        std::size_t first_triangle;  // batch position of its first triangle
        std::size_t triangles;
        std::size_t first_index;   // into pending_indices_
        std::size_t first_vertex;  // into vertices_, projected_ and the pending attributes
        std::size_t vertex_count;
        VertexTransform xf;
        bool has_normals, has_uvs, has_colors;  // which pending attributes it has
        bool surface;                           // its VertexSurface are in surface_vertices_
        Cull cull;                              // the frame's, or none for a double-sided material
    };

    // A tile the batch draws, and the first chunk with triangles in it;
    // multisampled, whether its samples go to the image's SampleBuffer
    // after the batch, for a later batch to draw over (SampleBuffer).
    struct BusyTile {
        std::uint32_t tile, first_chunk;
        bool keep_samples;
    };

    // Per-worker accumulators, a cache line apart so workers do not share lines.
    struct alignas(64) WorkerState {
        FrameStats stats;
        RenderTarget tile;                 // the tile being drawn
        bool tile_cleared = false;         // its depth is all far (store_tile clears it)
        std::uint64_t touched_blocks = 0;  // multisampled: SampleTile::touched of the tile being drawn
    };

    std::size_t capacity() const { return chunks_.size() * chunk_triangles; }
    Viewport viewport() const { return {width_, height_, sample_reach(samples_.samples())}; }
    int tile_count() const { return tiles_x_ * tiles_y_; }
    // Tile `index`'s pixel rectangle, clipped to the image.
    PixelRect tile_rect(int index) const;
    // Makes room for `count` more vertices in vertices_ and projected_ (and
    // surface_vertices_ for a surface draw), unwritten; returns where they start.
    std::size_t reserve_vertices(std::size_t count, bool surface);
    // Transforms and projects mesh vertices [first, last) into vertices_ and
    // projected_ from place `base` on (a surface draw's VertexSurface into
    // surface_vertices_ at the same places); any thread, ranges apart.
    void transform(const MeshView& mesh, const VertexTransform& xf, const ShadeParams& shade, bool surface,
                   std::size_t base, std::size_t first, std::size_t last);
    // Whether add() copies a small draw's attributes for transform_pending():
    // only with another worker to share that pass; with one, it transforms
    // them at once, from the mesh.
    bool copies_pending() const { return pool_.size() > 1; }
    // The pending draws' vertices, from their copied attributes, in parallel.
    void transform_pending();
    // `last`: the frame's last draw (add).
    void assemble(const DrawContext& draw, bool last);
    // Before the frame's last draw is assembled, when it fills later
    // batches: tile_reach_ from its triangles' vertices.
    void find_reach(const DrawContext& draw);
    // Assembles the pending draws, which fit the batch, in one pass.
    void assemble_pending();
    // Forgets the pending draws and every transformed vertex.
    void clear_pending();
    // Calls fn(chunk, lo, hi, counts) in parallel for each chunk holding
    // some of batch positions [start, start + count): [lo, hi) is its share,
    // `counts` the running worker's FrameStats.
    template <class Fn>
    void for_each_chunk(std::size_t start, std::size_t count, Fn&& fn);
    // Draws the chunks' triangles. The frame's last one (finish) keeps depth
    // only if the frame asked to; earlier ones always do, since a later batch
    // reloads the tiles they store.
    void draw_tiles(bool last_of_frame);
    // The same for a full batch, on the other workers while the caller goes
    // on (ThreadPool::start): a scene of many small draws spends the calling
    // thread's time on copying each one (add), which then overlaps the back
    // end. The next job on the pool, or wait(), joins it.
    void start_tiles();
    // Fixes what the back end job of the batch reads (tile_pass_, busy_tiles_).
    void prepare_tiles(bool last_of_frame);
    void draw_tile(std::size_t item, int worker);  // the back end job's item: busy_tiles_[item]
    // Fills the tiles no batch of the frame has drawn with the background.
    void fill_undrawn_tiles();

    Framebuffer& framebuffer_;
    ThreadPool& pool_;
    const Backend& backend_;
    int width_, height_;
    GuardBand guard_;
    // The tile grid: tile_size squares over the image, row by row.
    int tiles_x_, tiles_y_;

    BatchFrame frame_;
    std::vector<ShadeLight> lights_;  // the frame's, which draws_[].shade index
    std::vector<DrawRecord> draws_;
    // The frame's transformed vertices, written in parallel (transform) once
    // resized: uninitialized.hpp.
    UninitializedVector<ClipVertex> vertices_;
    UninitializedVector<ProjectedVertex> projected_;  // vertices' outcodes and window positions
    // Surface draws' surface attributes, at their vertices' places in
    // vertices_ (the places of other draws' vertices are not set).
    UninitializedVector<VertexSurface> surface_vertices_;
    // Gouraud surface draws' specular parts, lit there before they are
    // copied into surface_vertices_ (Backend::light_vertices writes a span).
    UninitializedVector<glm::vec3> vertex_specular_;
    // The maps of the frame's surface draws, kept alive until finish().
    std::vector<std::shared_ptr<const Texture>> textures_;
    std::vector<PendingDraw> pending_;
    std::vector<std::uint32_t> pending_indices_;
    // The pending draws' copied vertex attributes, at their vertices' places
    // in vertices_ (a draw without normals, uvs or colors leaves those unset).
    UninitializedVector<glm::vec3> pending_positions_, pending_normals_;
    UninitializedVector<glm::vec2> pending_uvs_;
    UninitializedVector<glm::vec4> pending_colors_;
    std::size_t pending_triangles_ = 0;
    // Every chunk's first chunk_triangles set-up triangles, in huge pages
    // (platform.hpp); a chunk that needs more grows its own.
    HugePages setup_memory_;
    std::vector<Chunk> chunks_;
    std::size_t triangles_ = 0;             // input triangles in the current batch
    std::vector<std::uint8_t> tile_drawn_;  // per tile: the framebuffer holds this frame's pixels
    std::vector<BusyTile> busy_tiles_;      // the tiles the batch draws, ascending
    // The batches the frame has handed to the back end so far; the one
    // being filled is number batches_ (from 0).
    std::uint32_t batches_ = 0;
    // Once reach_known_ (the frame's last draw is being assembled): per
    // tile, the last batch of the frame whose triangles may reach it, a
    // conservative bound from their vertices' window positions. Before
    // that any later batch may reach any tile.
    std::vector<std::uint32_t> tile_reach_;
    bool reach_known_ = false;
    // Per tile: the framebuffer's pixels there are all `filled_background_`
    // with depth 1 (a new framebuffer is color 0, depth 1).
    std::vector<std::uint8_t> tile_filled_;
    std::uint32_t filled_background_ = 0;
    std::vector<WorkerState> workers_;
    // The back end job's state, fixed when it starts: a started job runs
    // while the caller appends draws and lights, which add() lets happen only
    // while their storage does not move.
    struct TilePass {
        bool keep_depth = true;
        std::size_t used = 0;  // chunks
        const DrawRecord* draws = nullptr;
        std::span<const ShadeLight> lights;
    };
    TilePass tile_pass_;
    struct TileJob {
        Batch* batch;
        void operator()(std::size_t item, int worker) const { batch->draw_tile(item, worker); }
    };
    TileJob tile_job_{this};
    SampleBuffer samples_;  // empty, 1 sample, unless multisampled
    OutputBuffer outputs_;  // the extra outputs, empty unless a frame asks for them
};

}  // namespace raster::pipeline
