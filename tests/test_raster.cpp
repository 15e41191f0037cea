// Stage 4: coverage and depth testing. Watertightness is measured by
// rasterizing each triangle of meshes that tile the screen on its own and
// counting, per pixel, how many triangles wrote it; coverage is compared
// with an independent brute-force rasterizer (int64 edge functions and the
// top-left rule, written from the definition, not from setup.cpp); depth
// test, image orientation and the image edge go through the whole Renderer.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include <doctest/doctest.h>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

#include "pipeline/bin.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline/render_target.hpp"
#include "pipeline/setup.hpp"
#include "pipeline_test_util.hpp"
#include "raster/mesh_io.hpp"
#include "raster/renderer.hpp"

using namespace raster;
using namespace raster::pipeline;
using raster::test::target_color;
using raster::test::target_depth;
using raster::test::window_vertex;

namespace {

struct Pixel {
    int x, y;
    bool operator==(const Pixel&) const = default;
    bool operator<(const Pixel& o) const { return y != o.y ? y < o.y : x < o.x; }
};

// Runs the scalar back end on one set-up triangle at a time over a cleared
// target, through the bins, and reports the pixels it wrote. Set-up
// triangles sit at depth 0.5 against a target cleared to 1, so every covered
// pixel passes the depth test and changes its depth; the pixels are then
// reset for the next triangle.
class SingleTriangleRasterizer {
public:
    SingleTriangleRasterizer(int width, int height) : width_(width), height_(height) {
        target_.resize(width, height);
        target_.clear(0u, 1.0f);
        bins_.resize(width, height);
        draw_.shading = Shading::flat;
    }

    // Sets up (a, b, c) with cull none; returns false if setup rejected it.
    bool setup(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, SetupTriangle& t) const {
        return setup_triangle(a, b, c, {width_, height_}, Cull::none, Shading::flat, glm::vec3(1.0f), 0, t);
    }

    // Sets up the triangle of window vertices (x, y) / 256 at depth 0.5 and
    // rasterizes it: its pixels sorted, none if setup rejected it.
    std::vector<Pixel> rasterize_snapped(const std::int64_t (&x)[3], const std::int64_t (&y)[3], bool& accepted) {
        ClipVertex v[3];
        for (int i = 0; i < 3; ++i) v[i] = window_vertex(x[i] / 256.0, y[i] / 256.0, 0.5, width_, height_);
        SetupTriangle t;
        std::vector<Pixel> pixels;
        accepted = setup(v[0], v[1], v[2], t);
        if (accepted) pixels = rasterize(t);
        std::sort(pixels.begin(), pixels.end());
        return pixels;
    }

    std::vector<Pixel> rasterize(const SetupTriangle& t) {
        bins_.build(std::span(&t, 1));
        std::uint64_t shaded = 0;
        for (int ty = 0; ty < bins_.tiles_y(); ++ty)
            for (int tx = 0; tx < bins_.tiles_x(); ++tx) {
                const auto list = bins_.tile(ty * bins_.tiles_x() + tx);
                if (list.empty()) continue;
                const TileWork work{tx * tile_size,
                                    ty * tile_size,
                                    std::min(width_, (tx + 1) * tile_size),
                                    std::min(height_, (ty + 1) * tile_size),
                                    width_,
                                    height_,
                                    list,
                                    &t,
                                    &draw_,
                                    {},
                                    &target_};
                shaded += backend_for(Isa::automatic).rasterize_tile(work);
            }
        std::vector<Pixel> written;
        int wrong_depth = 0;
        for (int y = t.min_y; y <= t.max_y; ++y)
            for (int x = t.min_x; x <= t.max_x; ++x) {
                float& depth = target_depth(target_, x, y);
                if (depth == 1.0f) continue;
                wrong_depth += depth != 0.5f;
                written.push_back({x, y});
                depth = 1.0f;
            }
        REQUIRE(wrong_depth == 0);
        // Nothing was written outside the bounding box, or the counts differ.
        REQUIRE(shaded == written.size());
        return written;
    }

private:
    int width_, height_;
    RenderTarget target_;
    Bins bins_;
    DrawRecord draw_;
};

// The multisampled back end on one set-up triangle at a time, as
// SingleTriangleRasterizer: every tile of the image in a SampleBuffer, whose
// blocks the kernel clears when a triangle first reaches them; reports the
// samples the triangle wrote, as (y * width + x) * samples + s, and resets
// them.
class SampleTriangleRasterizer {
public:
    SampleTriangleRasterizer(int width, int height, int samples) : width_(width), height_(height), samples_(samples) {
        buffer_.resize(tiles_x() * tiles_y(), 0, tile_size, samples);
        bins_.resize(width, height);
        draw_.shading = Shading::flat;
    }

    bool setup(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, SetupTriangle& t) const {
        return setup_triangle(a, b, c, {width_, height_, sample_reach(samples_)}, Cull::none, Shading::flat,
                              glm::vec3(1.0f), 0, t);
    }

    std::vector<std::size_t> rasterize(const SetupTriangle& t) {
        bins_.build(std::span(&t, 1));
        std::uint64_t shaded = 0;
        for (int ty = 0; ty < bins_.tiles_y(); ++ty)
            for (int tx = 0; tx < bins_.tiles_x(); ++tx) {
                const auto list = bins_.tile(ty * bins_.tiles_x() + tx);
                if (list.empty()) continue;
                const SampleTile tile = this->tile(tx, ty);
                const TileWork work{tx * tile_size,
                                    ty * tile_size,
                                    std::min(width_, (tx + 1) * tile_size),
                                    std::min(height_, (ty + 1) * tile_size),
                                    width_,
                                    height_,
                                    list,
                                    &t,
                                    &draw_,
                                    {},
                                    nullptr,
                                    &tile};
                shaded += backend_for(Isa::automatic).rasterize_tile_samples(work);
            }
        std::vector<std::size_t> written;
        std::size_t pixels = 0;
        int wrong_depth = 0;
        for (int y = t.min_y; y <= t.max_y; ++y)
            for (int x = t.min_x; x <= t.max_x; ++x) {
                const SampleTile tile = this->tile(x / tile_size, y / tile_size);
                // A block no triangle has reached holds no samples yet.
                const int bit = (y % tile_size / block_size) * tile.blocks_side + x % tile_size / block_size;
                if ((*tile.live >> bit & 1) == 0) continue;
                const std::size_t at = tile.block_at(x, y) + std::size_t(y % block_size * block_size + x % block_size);
                bool any = false;
                for (int s = 0; s < samples_; ++s) {
                    float& depth = tile.depth[at + std::size_t(s) * block_pixels];
                    if (depth == 1.0f) continue;
                    wrong_depth += depth != 0.5f;
                    written.push_back((std::size_t(y) * std::size_t(width_) + std::size_t(x)) * std::size_t(samples_) +
                                      std::size_t(s));
                    depth = 1.0f;
                    any = true;
                }
                pixels += any;
            }
        REQUIRE(wrong_depth == 0);
        REQUIRE(shaded == pixels);  // one shading per pixel with a sample drawn
        std::sort(written.begin(), written.end());
        return written;
    }

private:
    int tiles_x() const { return (width_ + tile_size - 1) / tile_size; }
    int tiles_y() const { return (height_ + tile_size - 1) / tile_size; }
    SampleTile tile(int tx, int ty) {
        return buffer_.tile(ty * tiles_x() + tx, tx * tile_size, ty * tile_size, &touched_);
    }

    int width_, height_, samples_;
    std::uint64_t touched_ = 0;  // not resolved: the test reads the samples
    SampleBuffer buffer_;
    Bins bins_;
    DrawRecord draw_;
};

// The sign of a triangle's area in NDC, for checking the test meshes.
int orientation(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
    const double ax = a.clip.x / a.clip.w, ay = a.clip.y / a.clip.w;
    const double bx = b.clip.x / b.clip.w, by = b.clip.y / b.clip.w;
    const double cx = c.clip.x / c.clip.w, cy = c.clip.y / c.clip.w;
    const double cross = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
    return cross > 0 ? 1 : cross < 0 ? -1 : 0;
}

struct TestMesh {
    std::vector<ClipVertex> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

// Rasterizes every triangle alone; every pixel of the image (every sample,
// multisampled) must be written exactly once. Returns the number of triangles.
std::size_t check_watertight(const TestMesh& mesh, int width, int height, int samples = 1) {
    // A tiling needs consistently oriented triangles (zero area allowed):
    // with a boundary around the image it then covers each point once.
    int positive = 0, negative = 0;
    for (const auto& tri : mesh.triangles) {
        const int s = orientation(mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]);
        positive += s > 0;
        negative += s < 0;
    }
    REQUIRE((positive == 0 || negative == 0));

    SingleTriangleRasterizer raster(width, height);
    SampleTriangleRasterizer sample_raster(width, height, samples);
    std::vector<int> hits(std::size_t(width) * std::size_t(height) * std::size_t(samples), 0);
    std::mt19937 rng(std::uint32_t(mesh.triangles.size()));
    for (const auto& tri : mesh.triangles) {
        // Either winding: cull none must draw both the same.
        const bool flip = rng() & 1;
        const ClipVertex &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[flip ? 2 : 1]],
                         &c = mesh.vertices[tri[flip ? 1 : 2]];
        SetupTriangle t;
        if (samples == 1) {
            if (!raster.setup(a, b, c, t)) continue;
            for (const Pixel p : raster.rasterize(t)) ++hits[std::size_t(p.y) * width + p.x];
        } else {
            if (!sample_raster.setup(a, b, c, t)) continue;
            for (const std::size_t sample : sample_raster.rasterize(t)) ++hits[sample];
        }
    }
    int holes = 0, doubles = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        const int h = hits[i];
        if (h == 1) continue;
        if (holes + doubles < 5)
            MESSAGE("pixel (", i / samples % width, ", ", i / samples / width, ") sample ", i % samples, " written ", h,
                    " times");
        (h == 0 ? holes : doubles) += 1;
    }
    CHECK(holes == 0);
    CHECK(doubles == 0);
    return mesh.triangles.size();
}

// A grid of cells about `cell` pixels wide whose outer vertices lie on or
// beyond the image border and whose interior vertices are jittered by up to
// `jitter` of a cell (small enough that no triangle flips), optionally
// rounded to the half-pixel lattice so that edges and vertices hit pixel
// centers exactly. Quads are split along a random diagonal.
TestMesh jittered_grid(int width, int height, double cell, double jitter, bool half_pixel, std::mt19937& rng) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0), depth_w(0.5, 4.0);
    const double margin_x = (rng() % 3) * 1.75, margin_y = (rng() % 3) * 2.25;
    const double x0 = -margin_x, x1 = width + margin_x, y0 = -margin_y, y1 = height + margin_y;
    const int nx = std::max(1, int(std::lround((x1 - x0) / cell))),
              ny = std::max(1, int(std::lround((y1 - y0) / cell)));
    const double sx = (x1 - x0) / nx, sy = (y1 - y0) / ny;
    TestMesh mesh;
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            double x = x0 + i * sx, y = y0 + j * sy;
            if (i > 0 && i < nx && j > 0 && j < ny) {
                x += unit(rng) * jitter * sx;
                y += unit(rng) * jitter * sy;
                if (half_pixel) {
                    x = std::round(x * 2) / 2;
                    y = std::round(y * 2) / 2;
                }
            }
            mesh.vertices.push_back(window_vertex(x, y, 0.5, width, height, depth_w(rng)));
        }
    const auto row = std::uint32_t(nx + 1);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const std::uint32_t a = std::uint32_t(j) * row + std::uint32_t(i);
            if (rng() & 1) {
                mesh.triangles.push_back({a, a + row, a + row + 1});
                mesh.triangles.push_back({a, a + row + 1, a + 1});
            } else {
                mesh.triangles.push_back({a, a + row, a + 1});
                mesh.triangles.push_back({a + 1, a + row, a + row + 1});
            }
        }
    return mesh;
}

// A fan around a center inside the image, over `ring` points on the
// boundary of a rectangle that contains the image (its four corners
// included), sorted by angle: it tiles the rectangle.
TestMesh fan(int width, int height, int ring, bool half_pixel, std::mt19937& rng) {
    std::uniform_real_distribution<double> ux(0.0, width), uy(0.0, height), unit(0.0, 1.0);
    const double x0 = -double(rng() % 4), x1 = width + double(rng() % 4);
    const double y0 = -double(rng() % 4), y1 = height + double(rng() % 4);
    double cx = ux(rng), cy = uy(rng);
    if (half_pixel) {
        cx = std::floor(cx) + 0.5;  // a pixel center
        cy = std::floor(cy) + 0.5;
    }
    std::vector<std::array<double, 2>> points = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    for (int k = 4; k < ring; ++k) {
        double t = unit(rng) * 2 * ((x1 - x0) + (y1 - y0));
        if (half_pixel) t = std::round(t * 2) / 2;
        const double w = x1 - x0, h = y1 - y0;
        if (t < w) points.push_back({x0 + t, y0});
        else if (t < w + h) points.push_back({x1, y0 + (t - w)});
        else if (t < 2 * w + h) points.push_back({x1 - (t - w - h), y1});
        else points.push_back({x0, y1 - (t - 2 * w - h)});
    }
    std::sort(points.begin(), points.end(), [&](const auto& a, const auto& b) {
        return std::atan2(a[1] - cy, a[0] - cx) < std::atan2(b[1] - cy, b[0] - cx);
    });
    points.erase(std::unique(points.begin(), points.end()), points.end());
    std::uniform_real_distribution<double> depth_w(0.5, 4.0);
    TestMesh mesh;
    mesh.vertices.push_back(window_vertex(cx, cy, 0.5, width, height, depth_w(rng)));
    for (const auto& p : points) mesh.vertices.push_back(window_vertex(p[0], p[1], 0.5, width, height, depth_w(rng)));
    const auto n = std::uint32_t(points.size());
    for (std::uint32_t k = 0; k < n; ++k) mesh.triangles.push_back({0, 1 + k, 1 + (k + 1) % n});
    return mesh;
}

// The reference: a pixel center is covered iff it is strictly inside every
// edge, or on an edge that is a top edge (horizontal, the third vertex below
// it, y down) or a left edge (the third vertex right of it), in exact
// integer arithmetic on the snapped 1/256-pixel vertices.
// The same at any point (cx, cy) in 1/256 pixel.
bool reference_covers_point(const std::int64_t (&x)[3], const std::int64_t (&y)[3], std::int64_t cx, std::int64_t cy) {
    const std::int64_t area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if (area == 0) return false;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const std::int64_t side = (x[j] - x[i]) * (cy - y[i]) - (y[j] - y[i]) * (cx - x[i]);
        const bool inward = (side > 0) == (area > 0);
        if (side != 0) {
            if (!inward) return false;
            continue;
        }
        if (y[i] == y[j]) {
            if (!(y[k] > y[i])) return false;  // on a horizontal edge: top only
        } else {
            // x of the third vertex minus x of the edge's line at its height,
            // times (y_j - y_i): positive iff the third vertex is to the right.
            const std::int64_t right = (x[k] - x[i]) * (y[j] - y[i]) - (y[k] - y[i]) * (x[j] - x[i]);
            if (!((right > 0) == (y[j] > y[i]))) return false;
        }
    }
    return true;
}

bool reference_covers(const std::int64_t (&x)[3], const std::int64_t (&y)[3], int px, int py) {
    return reference_covers_point(x, y, std::int64_t(px) * 256 + 128, std::int64_t(py) * 256 + 128);
}

// The pixels reference_covers covers in a width x height image, sorted as
// SingleTriangleRasterizer's are.
std::vector<Pixel> reference_pixels(const std::int64_t (&x)[3], const std::int64_t (&y)[3], int width, int height) {
    std::vector<Pixel> covered;
    const auto lo_x = std::max<std::int64_t>(0, *std::min_element(x, x + 3) / 256 - 1);
    const auto hi_x = std::min<std::int64_t>(width - 1, *std::max_element(x, x + 3) / 256 + 1);
    const auto lo_y = std::max<std::int64_t>(0, *std::min_element(y, y + 3) / 256 - 1);
    const auto hi_y = std::min<std::int64_t>(height - 1, *std::max_element(y, y + 3) / 256 + 1);
    for (auto py = lo_y; py <= hi_y; ++py)
        for (auto px = lo_x; px <= hi_x; ++px)
            if (reference_covers(x, y, int(px), int(py))) covered.push_back({int(px), int(py)});
    return covered;
}

// Renderer helpers: emission-only materials make a triangle's color its own,
// and a model matrix of inverse(P V) turns mesh positions into clip space.
FrameSetup unlit_frame() {
    FrameSetup frame;
    frame.options.cull = Cull::none;
    frame.options.shading = Shading::flat;
    frame.background = glm::vec3(0.0f);
    return frame;
}

Material emissive(const glm::vec3& color) {
    Material m;
    m.ambient = m.diffuse = m.specular = glm::vec3(0.0f);
    m.emission = color;
    return m;
}

glm::mat4 ndc_model(const Camera& camera, int width, int height) {
    return glm::inverse(camera.projection(width, height) * camera.view());
}

// A triangle given in NDC (x, y, z_ndc).
Mesh ndc_triangle(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    Mesh mesh;
    mesh.positions = {a, b, c};
    mesh.indices = {0, 1, 2};
    return mesh;
}

constexpr std::uint32_t red = 0xff0000ffu, green = 0xff00ff00u, black = 0xff000000u;

}  // namespace

TEST_CASE("watertight: jittered grids and fans cover every pixel exactly once") {
    std::mt19937 rng(2024);
    std::size_t triangles = 0;
    struct Image {
        int width, height;
    };
    SUBCASE("grids") {
        for (const Image image : {Image{128, 128}, Image{100, 75}, Image{37, 53}, Image{64, 8}}) {
            for (const double cell : {0.7, 1.3, 2.5, 6.0, 17.0, 40.0}) {
                CAPTURE(image.width);
                CAPTURE(image.height);
                CAPTURE(cell);
                triangles += check_watertight(jittered_grid(image.width, image.height, cell, 0.15, false, rng),
                                              image.width, image.height);
                if (cell >= 4.0)
                    triangles += check_watertight(jittered_grid(image.width, image.height, cell, 0.1, true, rng),
                                                  image.width, image.height);
            }
        }
        MESSAGE("grid triangles: ", triangles);
        CHECK(triangles >= 80000);
    }
    SUBCASE("fans") {
        for (int trial = 0; trial < 40; ++trial) {
            const int width = 16 + int(rng() % 120), height = 16 + int(rng() % 120);
            const int ring = 4 + int(rng() % 600);
            CAPTURE(trial);
            triangles += check_watertight(fan(width, height, ring, trial % 2 == 1, rng), width, height);
        }
        MESSAGE("fan triangles: ", triangles);
        CHECK(triangles >= 10000);
    }
}

TEST_CASE("multisampled watertight: the tiling meshes cover every sample exactly once, at 4 and 16 samples") {
    std::mt19937 rng(2025);
    for (const int samples : {4, 16}) {
        CAPTURE(samples);
        std::size_t triangles = 0;
        for (const double cell : {0.7, 1.3, 2.5, 6.0, 17.0}) {
            CAPTURE(cell);
            triangles += check_watertight(jittered_grid(100, 75, cell, 0.15, false, rng), 100, 75, samples);
            if (cell >= 4.0)
                triangles += check_watertight(jittered_grid(100, 75, cell, 0.1, true, rng), 100, 75, samples);
        }
        for (int trial = 0; trial < 10; ++trial) {
            const int width = 16 + int(rng() % 120), height = 16 + int(rng() % 120);
            CAPTURE(trial);
            triangles +=
                check_watertight(fan(width, height, 4 + int(rng() % 600), trial % 2 == 1, rng), width, height, samples);
        }
        MESSAGE(samples, " samples: ", triangles, " triangles");
        CHECK(triangles >= 20000);
    }
}

TEST_CASE("multisampled coverage oracle: alpha over a transparent background counts the samples a reference covers") {
    // The sample positions of docs/scene-format.md, in 1/16 pixel, typed
    // from the table (not from the renderer's).
    struct Offsets {
        int samples;
        std::vector<std::array<int, 2>> at;
    };
    const Offsets tables[] = {
        {2, {{4, 4}, {-4, -4}}},
        {4, {{-2, -6}, {6, -2}, {-6, 2}, {2, 6}}},
        {8, {{1, -3}, {-1, 3}, {5, 1}, {-3, -5}, {-5, 5}, {-7, -1}, {3, 7}, {7, -7}}},
        {16,
         {{1, 1},
          {-1, -3},
          {-3, 2},
          {4, -1},
          {-5, -2},
          {2, 5},
          {5, 3},
          {3, -5},
          {-2, 6},
          {0, -7},
          {-4, -6},
          {-6, 4},
          {-8, 0},
          {7, -4},
          {6, 7},
          {-7, -8}}},
    };
    // One tile; w = 1 and vertices on the 1/256 grid, so the snapped
    // vertices are the ones given.
    constexpr int side = 64;
    const Backend& backend = backend_for(Isa::automatic);
    for (const Offsets& table : tables) {
        CAPTURE(table.samples);
        SampleBuffer buffer;
        buffer.resize(1, 0, tile_size, table.samples);
        std::uint64_t touched = 0;
        const SampleTile tile = buffer.tile(0, 0, 0, &touched);
        Framebuffer fb(side, side);
        DrawRecord draw;
        draw.shading = Shading::flat;
        const ResolveBackground transparent{0.0f, 0.0f, 0.0f, 0.0f, 0u, false};
        std::mt19937 rng(std::uint32_t(7 + table.samples));
        std::uniform_real_distribution<double> unit(0.0, 1.0), angle(0.0, 2 * std::numbers::pi);
        int mismatched = 0, partial = 0;
        constexpr int trials = 10000;
        for (int trial = 0; trial < trials; ++trial) {
            const double size = std::exp2(-3.0 + 10.0 * unit(rng));
            const double cx = -8 + unit(rng) * (side + 16), cy = -8 + unit(rng) * (side + 16);
            std::int64_t x[3], y[3];
            ClipVertex v[3];
            for (int i = 0; i < 3; ++i) {
                const double a = angle(rng), r = size * unit(rng);
                double vx = cx + r * std::cos(a), vy = cy + r * std::sin(a);
                if (trial % 3 == 1) {  // on the 1/16 lattice: edges through samples
                    vx = std::round(vx * 16) / 16;
                    vy = std::round(vy * 16) / 16;
                }
                x[i] = std::llround(vx * 256);
                y[i] = std::llround(vy * 256);
                v[i] = window_vertex(double(x[i]) / 256, double(y[i]) / 256, 0.5, side, side);
            }
            // A new frame's first batch at the tile (batch.cpp).
            *tile.live = 0;
            touched = ~std::uint64_t(0);
            SetupTriangle t;
            if (setup_triangle(v[0], v[1], v[2], {side, side, sample_reach(table.samples)}, Cull::none, Shading::flat,
                               glm::vec3(1.0f), 0, t)) {
                const std::uint32_t list[] = {0};
                const TileWork work{0, 0, side, side, side, side, list, &t, &draw, {}, nullptr, &tile};
                backend.rasterize_tile_samples(work);
            }
            backend.resolve_tile(tile, fb, transparent, false, nullptr);
            for (int py = 0; py < side; ++py)
                for (int px = 0; px < side; ++px) {
                    int covered = 0;
                    for (const auto& o : table.at)
                        covered += reference_covers_point(x, y, std::int64_t(px) * 256 + 128 + 16 * o[0],
                                                          std::int64_t(py) * 256 + 128 + 16 * o[1]);
                    const auto expected = std::uint32_t(std::lround(255.0 * covered / table.samples));
                    const std::uint32_t alpha = fb.pixel(px, py) >> 24;
                    partial += covered > 0 && covered < table.samples;
                    if (alpha != expected && ++mismatched <= 5)
                        MESSAGE("trial ", trial, " pixel (", px, ", ", py, "): alpha ", alpha, ", expected ", expected,
                                " (", covered, " samples)");
                    // Covered samples are white: straight alpha keeps it white.
                    if (covered > 0 && (fb.pixel(px, py) & 0xffffffu) != 0xffffffu && ++mismatched <= 5)
                        MESSAGE("trial ", trial, " pixel (", px, ", ", py, ") is not white");
                }
        }
        MESSAGE(table.samples, " samples: ", partial, " partly covered pixels");
        CHECK(mismatched == 0);
        CHECK(partial > trials);
    }
}

TEST_CASE("coverage equals an independent reference rasterizer on random triangles") {
    // 256 x 128 with w = 1 and vertices on the 1/256 grid: window positions,
    // hence the snapped vertices, are exact (tests/pipeline_test_util.hpp).
    constexpr int width = 256, height = 128;
    SingleTriangleRasterizer raster(width, height);
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> unit(0.0, 1.0), angle(0.0, 2 * std::numbers::pi);
    int mismatched = 0, covered_triangles = 0, rejected = 0;
    std::uint64_t covered_pixels = 0;
    constexpr int trials = 20000;
    for (int trial = 0; trial < trials; ++trial) {
        // Size from 1/8 pixel to 512 pixels, log-uniform; centered anywhere
        // in the image or a little outside it.
        const double size = std::exp2(-3.0 + 12.0 * unit(rng));
        const double cx = -32 + unit(rng) * (width + 64), cy = -32 + unit(rng) * (height + 64);
        std::int64_t x[3], y[3];
        for (int i = 0; i < 3; ++i) {
            const double a = angle(rng), r = size * unit(rng);
            double vx = cx + r * std::cos(a), vy = cy + r * std::sin(a);
            switch (trial % 4) {
                case 1:  // the half-pixel lattice: vertices on centers and corners
                    vx = std::round(vx * 2) / 2;
                    vy = std::round(vy * 2) / 2;
                    break;
                case 2:  // an axis-aligned edge, through centers half the time
                    if (i == 1) {
                        if (trial % 8 == 2) vy = double(y[0]) / 256;
                        else vx = double(x[0]) / 256;
                    }
                    if (trial % 16 < 8 && i < 2) {
                        vx = std::floor(vx) + 0.5;
                        vy = std::floor(vy) + 0.5;
                    }
                    break;
                default: break;
            }
            x[i] = std::llround(vx * 256);
            y[i] = std::llround(vy * 256);
        }
        CAPTURE(trial);
        const std::vector<Pixel> expected = reference_pixels(x, y, width, height);
        bool accepted = false;
        const std::vector<Pixel> actual = raster.rasterize_snapped(x, y, accepted);
        rejected += !accepted;
        covered_triangles += !expected.empty();
        covered_pixels += expected.size();
        if (actual != expected) {
            if (++mismatched <= 5)
                MESSAGE("triangle (", x[0], ", ", y[0], ") (", x[1], ", ", y[1], ") (", x[2], ", ", y[2],
                        ") /256: ", actual.size(), " pixels, reference ", expected.size());
        }
    }
    MESSAGE(trials, " triangles, ", covered_triangles, " covering pixels (", covered_pixels, " in all), ", rejected,
            " rejected by setup");
    CHECK(mismatched == 0);
    CHECK(covered_triangles > trials / 3);
}

TEST_CASE("slivers: long thin triangles in every direction cover what the reference covers") {
    // Slivers 0.05 to 4 pixels wide and 40 to 600 long, at every angle,
    // reaching past the image's sides, some with their long edge's ends on
    // pixel centers: bounds of many blocks, of which the edges reject most
    // (rasterize.inl, BlockEdges::classify), against the brute-force
    // reference.
    constexpr int width = 256, height = 128;
    SingleTriangleRasterizer raster(width, height);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0), angle(0.0, 2 * std::numbers::pi);
    int mismatched = 0, covered_triangles = 0;
    constexpr int trials = 3000;
    for (int trial = 0; trial < trials; ++trial) {
        const double a = angle(rng), length = 40.0 * std::exp2(4.0 * unit(rng)), thick = 0.05 + 4.0 * unit(rng);
        const double x0 = -32 + unit(rng) * (width + 64), y0 = -32 + unit(rng) * (height + 64);
        const double dx = std::cos(a), dy = std::sin(a), along = unit(rng) * length;
        const double vx[3] = {x0, x0 + length * dx, x0 + along * dx - thick * dy};
        const double vy[3] = {y0, y0 + length * dy, y0 + along * dy + thick * dx};
        std::int64_t x[3], y[3];
        for (int i = 0; i < 3; ++i) {
            const bool on_center = trial % 4 == 1 && i < 2;
            x[i] = std::llround((on_center ? std::floor(vx[i]) + 0.5 : vx[i]) * 256);
            y[i] = std::llround((on_center ? std::floor(vy[i]) + 0.5 : vy[i]) * 256);
        }
        CAPTURE(trial);
        const std::vector<Pixel> expected = reference_pixels(x, y, width, height);
        bool accepted = false;
        const std::vector<Pixel> actual = raster.rasterize_snapped(x, y, accepted);
        covered_triangles += !expected.empty();
        if (actual != expected && ++mismatched <= 5)
            MESSAGE("sliver (", x[0], ", ", y[0], ") (", x[1], ", ", y[1], ") (", x[2], ", ", y[2],
                    ") /256: ", actual.size(), " pixels, reference ", expected.size());
    }
    CHECK(mismatched == 0);
    CHECK(covered_triangles > trials / 3);
}

TEST_CASE("watertight through the renderer: a ground plane cut by the near plane and the guard band") {
    // The camera is 1 above a 2000-unit plane and looks 60 degrees down, so
    // the plane fills the view; its 100-unit cells reach behind the eye and
    // thousands of viewport widths sideways. Shared edges crossing those
    // planes must get the same intersection from both triangles: every pixel
    // passes the depth test exactly once.
    constexpr int width = 96, height = 80;
    Renderer renderer(width, height);
    Mesh plane = make_plane(2000.0f, 20);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> jitter(-12.0f, 12.0f);  // 0.12 cell: no triangle flips
    for (std::size_t i = 0; i < plane.positions.size(); ++i) {
        glm::vec3& p = plane.positions[i];
        if (std::fabs(p.x) < 999.0f && std::fabs(p.z) < 999.0f) {
            p.x += jitter(rng);
            p.z += jitter(rng);
        }
    }
    for (const float yaw : {0.0f, 17.0f, 45.0f, 90.0f, 133.0f}) {
        CAPTURE(yaw);
        FrameSetup frame = unlit_frame();
        const float a = glm::radians(yaw);
        frame.camera.eye = {3.0f, 1.0f, -7.0f};
        frame.camera.target = frame.camera.eye + glm::vec3(-std::sin(a) * 0.5f, -0.866f, -std::cos(a) * 0.5f);
        renderer.begin_frame(frame);
        renderer.draw(plane, emissive(glm::vec3(1.0f)), glm::mat4(1.0f));
        renderer.end_frame();
        const FrameStats& stats = renderer.stats();
        CHECK(stats.triangles_clipped > 0);
        CHECK(stats.pixels_shaded == std::uint64_t(width) * height);
        int uncovered = 0;
        for (int i = 0; i < width * height; ++i) uncovered += renderer.framebuffer().depth()[i] == 1.0f;
        CHECK(uncovered == 0);
    }
}

TEST_CASE("a transparent background: alpha 0 where nothing is drawn, 255 under surfaces, the edge between at 4x") {
    constexpr int width = 48, height = 40;
    FrameSetup frame = unlit_frame();
    frame.background = {0.2f, 0.4f, 0.6f};
    frame.background_alpha = 0.0f;
    const glm::mat4 model = ndc_model(frame.camera, width, height);
    const Mesh tri = ndc_triangle({-0.8f, -0.7f, 0.0f}, {0.9f, -0.9f, 0.0f}, {-0.1f, 0.8f, 0.0f});
    const glm::vec3 color(1.0f, 0.5f, 0.25f);
    const auto render = [&](int samples) {
        Renderer renderer(width, height, {.threads = 2, .samples = samples});
        renderer.begin_frame(frame);
        renderer.draw(tri, emissive(color), model);
        renderer.end_frame();
        return renderer.framebuffer();
    };
    const Framebuffer one = render(1), four = render(4);
    const std::uint32_t surface = 0xff4080ffu, background = 0x00996633u;  // 0.5 -> 128, 0.25 -> 64
    int drawn = 0, empty = 0, partial = 0, wrong = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::uint32_t a = one.pixel(x, y), b = four.pixel(x, y);
            drawn += a == surface;
            empty += a == background;
            wrong += a != surface && a != background;
            // At 4x a pixel is the surface, the background, or the
            // surface's own color with a partial alpha: straight alpha
            // leaves no dark fringe.
            const std::uint32_t alpha = b >> 24;
            if (alpha == 0) wrong += b != background;
            else wrong += (b & 0xffffffu) != (surface & 0xffffffu);
            partial += alpha > 0 && alpha < 255;
        }
    CHECK(wrong == 0);
    CHECK(drawn > 300);
    CHECK(empty > 300);
    CHECK(partial > 40);
}

TEST_CASE("depth test: LESS, before shading") {
    constexpr int width = 32, height = 32;
    Renderer renderer(width, height);
    FrameSetup frame = unlit_frame();
    const glm::mat4 model = ndc_model(frame.camera, width, height);
    // A big near triangle and a big far one, both covering the center.
    const Mesh near_tri = ndc_triangle({-0.9f, -0.9f, -0.5f}, {0.9f, -0.9f, -0.5f}, {0.0f, 0.9f, -0.5f});
    const Mesh far_tri = ndc_triangle({-1.0f, -0.5f, 0.5f}, {1.0f, -0.5f, 0.5f}, {0.0f, 1.0f, 0.5f});
    auto render = [&](const Mesh& first, glm::vec3 first_color, const Mesh& second, glm::vec3 second_color) {
        renderer.begin_frame(frame);
        renderer.draw(first, emissive(first_color), model);
        renderer.draw(second, emissive(second_color), model);
        renderer.end_frame();
    };
    auto count = [&](std::uint32_t color) {
        int n = 0;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) n += renderer.framebuffer().pixel(x, y) == color;
        return n;
    };
    auto count_alone = [&](const Mesh& mesh) {
        renderer.begin_frame(frame);
        renderer.draw(mesh, emissive({1, 0, 0}), model);
        renderer.end_frame();
        return count(red);
    };
    const int near_pixels = count_alone(near_tri), far_pixels = count_alone(far_tri);
    REQUIRE(near_pixels > 100);
    REQUIRE(far_pixels > 100);

    SUBCASE("a nearer triangle drawn first hides a farther one drawn second") {
        render(near_tri, {1, 0, 0}, far_tri, {0, 1, 0});
        CHECK(renderer.framebuffer().pixel(16, 16) == red);
        CHECK(count(red) == near_pixels);
        // Only the far triangle's pixels outside the near one passed.
        CHECK(renderer.stats().pixels_shaded == std::uint64_t(near_pixels + count(green)));
        CHECK(count(green) < far_pixels);
    }
    SUBCASE("a nearer triangle drawn second overwrites a farther one") {
        render(far_tri, {0, 1, 0}, near_tri, {1, 0, 0});
        CHECK(renderer.framebuffer().pixel(16, 16) == red);
        CHECK(count(red) == near_pixels);
        CHECK(renderer.stats().pixels_shaded == std::uint64_t(near_pixels + far_pixels));
    }
    SUBCASE("at equal depth the second draw loses") {
        render(near_tri, {1, 0, 0}, near_tri, {0, 1, 0});
        CHECK(count(red) == near_pixels);
        CHECK(count(green) == 0);
        CHECK(renderer.stats().pixels_shaded == std::uint64_t(near_pixels));
    }
    SUBCASE("depth is window z: (z_ndc + 1) / 2") {
        render(near_tri, {1, 0, 0}, far_tri, {0, 1, 0});
        CHECK(renderer.framebuffer().depth()[16 * width + 16] == doctest::Approx(0.25).epsilon(1e-5));
        CHECK(renderer.framebuffer().depth()[0] == 1.0f);  // the corner is uncovered: cleared to 1
    }
}

TEST_CASE("image orientation: NDC up-left lands in the framebuffer's top-left rows") {
    constexpr int width = 40, height = 30;
    Renderer renderer(width, height);
    FrameSetup frame = unlit_frame();
    const glm::mat4 model = ndc_model(frame.camera, width, height);
    renderer.begin_frame(frame);
    renderer.draw(ndc_triangle({-0.9f, 0.2f, 0}, {-0.2f, 0.2f, 0}, {-0.9f, 0.9f, 0}), emissive({1, 0, 0}), model);
    renderer.draw(ndc_triangle({0.2f, 0.2f, 0}, {0.9f, 0.2f, 0}, {0.9f, 0.9f, 0}), emissive({0, 1, 0}), model);
    renderer.end_frame();
    int reds = 0, greens = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::uint32_t c = renderer.framebuffer().pixel(x, y);
            if (c == red) {
                ++reds;
                CHECK(x < width / 2);
                CHECK(y < height / 2);
            } else if (c == green) {
                ++greens;
                CHECK(x >= width / 2);
                CHECK(y < height / 2);
            } else {
                CHECK(c == black);
            }
        }
    CHECK(reds > 20);
    CHECK(greens > 20);
    // The red triangle's right angle is at NDC (-0.9, 0.2): window
    // (0.05 w, 0.4 h) = (2, 12), its lowest-left covered pixel.
    CHECK(renderer.framebuffer().pixel(2, 11) == red);
    CHECK(renderer.framebuffer().pixel(2, 12) != red);
}

TEST_CASE("pixels past an image edge that is not a multiple of 8 are never written") {
    struct Image {
        int width, height;
    };
    for (const Image image : {Image{13, 7}, Image{1, 1}, Image{9, 17}, Image{65, 3}}) {
        CAPTURE(image.width);
        CAPTURE(image.height);
        // The back end on a padded target: the padding keeps its sentinel.
        SingleTriangleRasterizer raster(image.width, image.height);
        RenderTarget target;
        target.resize(image.width, image.height);
        const std::uint32_t sentinel = 0x12345678u;
        target.clear(sentinel, 1.0f);
        const ClipVertex a = window_vertex(-50, -50, 0.5, image.width, image.height);
        const ClipVertex b = window_vertex(200, -50, 0.5, image.width, image.height);
        const ClipVertex c = window_vertex(-50, 200, 0.5, image.width, image.height);
        SetupTriangle t;
        REQUIRE(raster.setup(a, b, c, t));
        DrawRecord draw;
        draw.shading = Shading::flat;
        Bins bins;
        bins.resize(image.width, image.height);
        bins.build(std::span(&t, 1));
        std::uint64_t shaded = 0;
        for (int ty = 0; ty < bins.tiles_y(); ++ty)
            for (int tx = 0; tx < bins.tiles_x(); ++tx) {
                const TileWork work{tx * tile_size,
                                    ty * tile_size,
                                    std::min(image.width, (tx + 1) * tile_size),
                                    std::min(image.height, (ty + 1) * tile_size),
                                    image.width,
                                    image.height,
                                    bins.tile(ty * bins.tiles_x() + tx),
                                    &t,
                                    &draw,
                                    {},
                                    &target};
                shaded += backend_for(Isa::automatic).rasterize_tile(work);
            }
        CHECK(shaded == std::uint64_t(image.width) * image.height);
        for (int y = 0; y < target.blocks_y() * block_size; ++y)
            for (int x = 0; x < target.blocks_x() * block_size; ++x) {
                const bool inside = x < image.width && y < image.height;
                CAPTURE(x);
                CAPTURE(y);
                CHECK((target_depth(target, x, y) == 0.5f) == inside);
                CHECK((target_color(target, x, y) == sentinel) == !inside);
            }

        // The whole renderer: two triangles covering the view shade each
        // pixel once and no more.
        Renderer renderer(image.width, image.height);
        FrameSetup frame = unlit_frame();
        const glm::mat4 model = ndc_model(frame.camera, image.width, image.height);
        Mesh quad;
        quad.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
        quad.indices = {0, 1, 2, 0, 2, 3};
        renderer.begin_frame(frame);
        renderer.draw(quad, emissive({1, 0, 0}), model);
        renderer.end_frame();
        CHECK(renderer.stats().pixels_shaded == std::uint64_t(image.width) * image.height);
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) CHECK(renderer.framebuffer().pixel(x, y) == red);
    }
}

TEST_CASE("a reloaded tile: the store changes the pixels a triangle drew and keeps every other") {
    // A tile an earlier batch drew is loaded block by block as triangles
    // reach them, and the store leaves out the blocks none reached
    // (render_target.hpp): on the tile at (64, 0) of a 100 x 70 image, cut
    // by both image edges, a triangle over a few of its blocks.
    constexpr int width = 100, height = 70;
    const std::uint32_t background = 0xff204060u;
    Framebuffer fb(width, height);
    std::mt19937 rng(5);
    for (int k = 0; k < width * height; ++k) {
        const bool drawn = rng() % 2 == 0;  // else far, and so the background
        fb.color()[k] = drawn ? std::uint32_t(rng()) | 0xff000000u : background;
        fb.depth()[k] = drawn ? 0.75f : 1.0f;
    }
    const Framebuffer before = fb;
    const std::int64_t x[3] = {70 * 256 + 17, 90 * 256 + 3, 75 * 256 + 200}, y[3] = {3 * 256, 12 * 256 + 99, 30 * 256};
    SingleTriangleRasterizer raster(width, height);
    ClipVertex v[3];
    for (int i = 0; i < 3; ++i) v[i] = window_vertex(x[i] / 256.0, y[i] / 256.0, 0.5, width, height);
    SetupTriangle t;
    REQUIRE(raster.setup(v[0], v[1], v[2], t));
    DrawRecord draw;
    draw.shading = Shading::flat;
    const std::uint32_t index = 0;
    RenderTarget tile;
    tile.resize(tile_size, tile_size);
    tile.place(64, 0);
    tile.load(fb);
    const TileWork work{64, 0, width, tile_size, width, height, std::span(&index, 1), &t, &draw, {}, &tile};
    const Backend& backend = backend_for(Isa::automatic);
    const std::uint64_t shaded = backend.rasterize_tile(work);
    backend.store_tile(tile, fb, background, true);
    const std::vector<Pixel> covered = reference_pixels(x, y, width, height);
    CHECK(shaded == covered.size());
    long wrong = 0;
    for (int py = 0; py < height; ++py)
        for (int px = 0; px < width; ++px) {
            const int k = py * width + px;
            const bool in = std::binary_search(covered.begin(), covered.end(), Pixel{px, py});
            wrong += fb.color()[k] != (in ? 0xffffffffu : before.color()[k]);
            wrong += fb.depth()[k] != (in ? 0.5f : before.depth()[k]);
        }
    CHECK(covered.size() > 50);
    CHECK(wrong == 0);
}

TEST_CASE("a large image drawn by many chunks and batches: every tile gets its triangles") {
    // 16 x 10 tiles, so the busy tiles are found in three words of
    // occupancy bits (bin.hpp); 80,000 triangles in submission order fill
    // 79 chunks over several batches, so most tiles' first chunk is not the
    // batch's first.
    constexpr int width = 1000, height = 600, cells = 200;
    Mesh grid;
    for (int y = 0; y <= cells; ++y)
        for (int x = 0; x <= cells; ++x)
            grid.positions.push_back({2.0f * float(x) / cells - 1.0f, 2.0f * float(y) / cells - 1.0f, 0.0f});
    for (std::uint32_t y = 0; y < cells; ++y)
        for (std::uint32_t x = 0; x < cells; ++x) {
            const std::uint32_t v = y * (cells + 1) + x;
            grid.indices.insert(grid.indices.end(), {v, v + 1, v + cells + 2, v, v + cells + 2, v + cells + 1});
        }
    for (const int threads : {1, 2, 3}) {
        CAPTURE(threads);
        RendererConfig config;
        config.threads = threads;
        Renderer renderer(width, height, config);
        const FrameSetup frame = unlit_frame();
        renderer.begin_frame(frame);
        renderer.draw(grid, emissive({1, 0, 0}), ndc_model(frame.camera, width, height));
        renderer.end_frame();
        CHECK(renderer.stats().triangles_drawn == 2u * cells * cells);
        CHECK(renderer.stats().pixels_shaded == std::uint64_t(width) * height);
        int wrong = 0;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) wrong += renderer.framebuffer().pixel(x, y) != red;
        CHECK(wrong == 0);
    }
}

TEST_CASE("multisampled, a frame that says its draw count draws what one that does not") {
    // The last draw, 100,000 triangles over several batches: a grid over
    // the image in rows, then a nearer grid over part of it, whose batches
    // draw again tiles the first grid's batches drew first (Batch::find_reach).
    constexpr int width = 1000, height = 600;
    Mesh mesh;
    const auto add_grid = [&](int cells, float x0, float y0, float x1, float y1, float z) {
        const auto base = std::uint32_t(mesh.positions.size());
        for (int y = 0; y <= cells; ++y)
            for (int x = 0; x <= cells; ++x)
                mesh.positions.push_back(
                    {x0 + (x1 - x0) * float(x) / float(cells), y0 + (y1 - y0) * float(y) / float(cells), z});
        const auto row = std::uint32_t(cells + 1);
        for (std::uint32_t y = 0; y < std::uint32_t(cells); ++y)
            for (std::uint32_t x = 0; x < std::uint32_t(cells); ++x) {
                const std::uint32_t v = base + y * row + x;
                mesh.indices.insert(mesh.indices.end(), {v, v + 1, v + row + 1, v, v + row + 1, v + row});
            }
    };
    add_grid(200, -1.0f, -1.0f, 1.0f, 1.0f, 0.5f);
    add_grid(100, -0.37f, -0.53f, 0.41f, 0.29f, -0.5f);
    const Mesh small = ndc_triangle({-0.9f, -0.9f, 0.9f}, {-0.5f, -0.9f, 0.9f}, {-0.9f, -0.4f, 0.9f});
    for (const int threads : {1, 2, 3}) {
        CAPTURE(threads);
        Renderer said(width, height, {.threads = threads, .samples = 4});
        Renderer unsaid(width, height, {.threads = threads, .samples = 4});
        for (int frame = 0; frame < 2; ++frame) {
            CAPTURE(frame);
            FrameSetup setup = unlit_frame();
            const glm::mat4 model = ndc_model(setup.camera, width, height);
            for (Renderer* r : {&said, &unsaid}) {
                setup.draws = r == &said ? 2 : 0;
                r->begin_frame(setup);
                r->draw(small, emissive({0, 1, 0}), model);
                r->draw(mesh, emissive({1, 0, 0}), model);
                r->end_frame();
            }
            int wrong = 0, red_pixels = 0;
            for (int y = 0; y < height; ++y)
                for (int x = 0; x < width; ++x) {
                    wrong += said.framebuffer().pixel(x, y) != unsaid.framebuffer().pixel(x, y);
                    red_pixels += said.framebuffer().pixel(x, y) == red;
                }
            CHECK(wrong == 0);
            CHECK(red_pixels == width * height);
        }
    }
    Renderer renderer(64, 64, {.threads = 1, .samples = 4});
    FrameSetup setup = unlit_frame();
    setup.draws = 1;
    renderer.begin_frame(setup);
    renderer.draw(small, emissive({0, 1, 0}), glm::mat4(1.0f));
    CHECK_THROWS_WITH_AS(renderer.draw(small, emissive({0, 1, 0}), glm::mat4(1.0f)),
                         "Renderer::draw: more draws than FrameSetup::draws (1)", Error);
}
