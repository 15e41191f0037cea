// Stage 1b, per-vertex projection (pipeline/project.hpp), and the assembly
// fast path built on it (pipeline/assemble.hpp): a vertex's projection must
// be bit for bit what clipping and setup compute per corner, and assembling
// a draw from the projected vertices must give exactly the set-up triangles
// and counts of the per-corner path (clip_triangle, then setup_triangle on
// each corner or each fan triangle), which the test restates as reference,
// and bins listing them as binning the finished triangles does.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <span>
#include <vector>

#include <doctest/doctest.h>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "pipeline/assemble.hpp"
#include "pipeline/bin.hpp"
#include "pipeline/clip.hpp"
#include "pipeline/lighting.hpp"
#include "pipeline/project.hpp"
#include "pipeline/rasterize.hpp"
#include "pipeline/setup.hpp"
#include "pipeline/vertex.hpp"
#include "raster/renderer.hpp"
#include "raster/types.hpp"

using namespace raster;
using namespace raster::pipeline;

namespace {

constexpr int width = 200, height = 150;  // 4 x 3 tiles
constexpr float inf = std::numeric_limits<float>::infinity();
constexpr float nan = std::numeric_limits<float>::quiet_NaN();

bool finite(const glm::vec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

bool same_window(const WindowVertex& a, const WindowVertex& b) {
    return a.x == b.x && a.y == b.y && std::memcmp(&a.z, &b.z, sizeof a.z) == 0 &&
           std::memcmp(&a.inv_w, &b.inv_w, sizeof a.inv_w) == 0;
}

// Clip positions of every kind the vertex stage can produce: ordinary ones,
// ones outside each plane, near or behind the eye plane (w ~ 0, so x / w is
// huge), far outside the guard band, and non-finite ones.
std::vector<glm::vec4> clip_positions() {
    std::vector<glm::vec4> out = {{0, 0, 0, 0},      {0, 0, 0, 1},          {1e30f, 0, 0, 1}, {0, 0, 0, -1},
                                  {inf, 0, 0, 1},    {0, nan, 0, 1},        {0, 0, 0, inf},   {0, 0, inf, 1},
                                  {1, 1, 1, 1e-30f}, {0.3f, 0.2f, 2, 1},    {0, 0, -1.5f, 1}, {700, 0, 0, 1},
                                  {0, -600, 0, 1},   {1e-20f, 0, 0, 1e-38f}};
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    for (int i = 0; i < 2000; ++i) {
        const float w = i % 3 == 0 ? std::ldexp(unit(rng), -(i % 40)) : 1.0f + 10.0f * std::fabs(unit(rng));
        const float spread = i % 5 == 0 ? 2000.0f : 1.2f;
        out.push_back({spread * w * unit(rng), spread * w * unit(rng), 1.3f * w * unit(rng), w});
    }
    return out;
}

TEST_CASE("project_vertices: codes and window positions are clipping's and setup's, bit for bit") {
    const GuardBand guard(width, height);
    const Viewport viewport{width, height};
    std::vector<ClipVertex> vertices;
    for (const glm::vec4& c : clip_positions()) vertices.push_back({c, {}, {}, {}});
    std::vector<ProjectedVertex> projected(vertices.size());
    // Two ranges, as two work items would project them.
    const std::size_t half = vertices.size() / 2;
    project_vertices(vertices, viewport, guard, 0, half, projected);
    project_vertices(vertices, viewport, guard, half, vertices.size(), projected);
    int windowed = 0, rejected = 0, not_finite = 0;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        const glm::vec4& c = vertices[i].clip;
        const ProjectedVertex& p = projected[i];
        CAPTURE(i);
        if (!finite(c)) {
            CHECK(p.code == vertex_not_finite);
            ++not_finite;
            continue;
        }
        WindowVertex expected;
        const bool has_window = to_window(c, viewport, expected);
        CHECK((p.code & ~vertex_no_window) == outcode(c, guard));
        CHECK(((p.code & vertex_no_window) == 0) == has_window);
        if (has_window) CHECK(same_window(p.window, expected));
        has_window ? ++windowed : ++rejected;
    }
    CHECK(not_finite == 4);
    CHECK(windowed > 1000);
    CHECK(rejected > 100);
}

// The per-corner assembly the projected path replaces, restated.
void reference_assemble(const DrawContext& d, std::vector<SetupTriangle>& out, FrameStats& stats) {
    const Shading shading = d.options.shading;
    const bool flat = shading == Shading::flat;
    ClipPolygon polygon;
    const auto emit = [&](const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const glm::vec3& color) {
        SetupTriangle t;
        if (!setup_triangle(a, b, c, d.viewport, d.options.cull, shading, color, d.draw, t)) {
            ++stats.triangles_culled;
            return;
        }
        out.push_back(t);
        ++stats.triangles_drawn;
    };
    for (std::size_t i = 0; i < d.indices.size(); i += 3) {
        ++stats.triangles_in;
        ClipVertex a = d.vertices[d.indices[i]];
        ClipVertex b = d.vertices[d.indices[i + 1]];
        ClipVertex c = d.vertices[d.indices[i + 2]];
        if (!finite(a.clip) || !finite(b.clip) || !finite(c.clip)) {
            ++stats.triangles_culled;
            continue;
        }
        const glm::vec3 n = glm::normalize(glm::cross(b.world - a.world, c.world - a.world));
        if (!d.has_normals && !flat) {
            a.normal = b.normal = c.normal = n;
            if (shading == Shading::gouraud) {
                a.color = light_point(*d.shade, d.lights, a.world, a.normal);
                b.color = light_point(*d.shade, d.lights, b.world, b.normal);
                c.color = light_point(*d.shade, d.lights, c.world, c.normal);
            }
        }
        const ClipResult clip = clip_triangle(a, b, c, d.guard, polygon);
        if (clip == ClipResult::outside) {
            ++stats.triangles_culled;
            continue;
        }
        const glm::vec3 color =
            flat ? light_point(*d.shade, d.lights, (a.world + b.world + c.world) / 3.0f, n) : glm::vec3(0.0f);
        if (clip == ClipResult::inside) {
            emit(a, b, c, color);
            continue;
        }
        ++stats.triangles_clipped;
        for (int k = 1; k + 1 < polygon.count; ++k)
            emit(polygon.vertices[0], polygon.vertices[k], polygon.vertices[k + 1], color);
    }
}

// Every field the back end reads for `shading`, bit for bit (the attribute
// slots a mode does not use are left unwritten).
bool same_setup(const SetupTriangle& a, const SetupTriangle& b, Shading shading) {
    const int used = shading == Shading::flat ? 3 : shading == Shading::gouraud ? 9 : attribute_floats;
    return std::memcmp(&a, &b, offsetof(SetupTriangle, attributes)) == 0 &&
           std::memcmp(a.attributes, b.attributes, sizeof(float) * used) == 0;
}

// A mesh around and behind a camera at the origin looking down -Z: random
// triangles over all of it (so many are clipped or outside), small ones
// between nearby vertices, and corners at NaN and infinity.
Mesh test_mesh(bool normals) {
    Mesh mesh;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < 600; ++i) mesh.positions.push_back({12 * u(rng), 9 * u(rng), -10 + 14 * u(rng)});
    mesh.positions[7] = {nan, 0, -3};
    mesh.positions[8] = {inf, 1, -3};
    if (normals)
        for (std::size_t i = 0; i < mesh.positions.size(); ++i)
            mesh.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), 1.0f)));
    std::uniform_int_distribution<std::uint32_t> any(0, 599), near(0, 3);
    for (std::uint32_t i = 0; i < 1500; ++i) {
        const std::uint32_t a = any(rng);
        const bool small = i % 2 == 0;
        mesh.indices.push_back(a);
        mesh.indices.push_back(small ? (a + 1 + near(rng)) % 600 : any(rng));
        mesh.indices.push_back(small ? (a + 5 + near(rng)) % 600 : any(rng));
    }
    for (std::uint32_t v : {7u, 8u}) mesh.indices.insert(mesh.indices.end(), {v, 1u, 2u});
    // And triangles of a few pixels in front of the camera, as a mesh has,
    // each with corners of its own.
    for (std::uint32_t i = 0; i < 600; ++i) {
        const glm::vec3 at{4 * u(rng), 3 * u(rng), -6 + 2 * u(rng)};
        const std::uint32_t first = std::uint32_t(mesh.positions.size());
        for (int k = 0; k < 3; ++k) {
            mesh.positions.push_back(at + 0.06f * glm::vec3(u(rng), u(rng), u(rng)));
            if (normals) mesh.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), 1.0f)));
        }
        mesh.indices.insert(mesh.indices.end(), {first, first + 1, first + 2});
    }
    return mesh;
}

}  // namespace

TEST_CASE("assemble_triangles from projected vertices: the per-corner path's triangles and counts, bit for bit") {
    Camera camera;
    camera.eye = glm::vec3(0.0f);
    camera.target = {0.0f, 0.0f, -1.0f};
    camera.near_plane = 0.5f;
    camera.far_plane = 12.0f;
    const glm::mat4 view_projection = camera.projection(width, height) * camera.view();
    const VertexTransform xf(glm::mat4(1.0f), view_projection);
    const GuardBand guard(width, height);
    const Viewport viewport{width, height};
    Light light;
    light.type = LightType::point;
    light.position = {1, 2, 0};
    light.diffuse = light.specular = glm::vec3(0.8f);
    const Light lights[] = {light};
    std::vector<ShadeLight> light_storage;

    for (const bool normals : {true, false}) {
        const Mesh mesh = test_mesh(normals);
        for (const Shading shading : {Shading::flat, Shading::gouraud, Shading::phong}) {
            for (const Cull cull : {Cull::none, Cull::back, Cull::front}) {
                for (const bool streaming : {false, true}) {
                    CAPTURE(streaming);
                    CAPTURE(normals);
                    CAPTURE(int(shading));
                    CAPTURE(int(cull));
                    RenderOptions options;
                    options.shading = shading;
                    options.cull = cull;
                    const ShadeParams shade = make_shade_params(Material{}, lights, camera.eye, options, light_storage);
                    std::vector<ClipVertex> vertices;
                    transform_vertices(mesh, xf, shading, shade, shade.lights_in(light_storage), vertices);
                    std::vector<ProjectedVertex> projected(vertices.size());
                    project_vertices(vertices, viewport, guard, 0, vertices.size(), projected);
                    const DrawContext draw{mesh.indices, !mesh.normals.empty(),
                                           vertices,     projected,
                                           &shade,       shade.lights_in(light_storage),
                                           options,      viewport,
                                           guard,        3};

                    std::vector<SetupTriangle> expected;
                    SetupList actual(streaming);
                    std::vector<SurfaceSetup> surfaces;  // stays empty: no surface draw
                    std::vector<OutputSetup> outputs;    // stays empty: no outputs
                    FrameStats expected_stats, actual_stats;
                    reference_assemble(draw, expected, expected_stats);
                    // In two ranges, as two draws would add to one chunk.
                    Bins bins, expected_bins;
                    bins.resize(width, height);
                    expected_bins.resize(width, height);
                    assemble_triangles(draw, 0, 700, actual, bins, surfaces, outputs, actual_stats);
                    assemble_triangles(draw, 700, mesh.triangle_count(), actual, bins, surfaces, outputs, actual_stats);
                    bins.build();
                    expected_bins.build(expected);

                    CHECK(actual_stats.triangles_in == expected_stats.triangles_in);
                    CHECK(actual_stats.triangles_clipped == expected_stats.triangles_clipped);
                    CHECK(actual_stats.triangles_culled == expected_stats.triangles_culled);
                    CHECK(actual_stats.triangles_drawn == expected_stats.triangles_drawn);
                    // Every path is exercised: clipped, culled and drawn triangles.
                    CHECK(expected_stats.triangles_clipped > 50);
                    CHECK(expected_stats.triangles_culled > 100);
                    CHECK(expected_stats.triangles_drawn > 100);
                    REQUIRE(actual.size() == expected.size());
                    int differing = 0;
                    for (std::size_t i = 0; i < actual.size(); ++i)
                        differing += !same_setup(actual[i], expected[i], shading);
                    CHECK(differing == 0);
                    // The ISA under test (RASTER_ISA) sets triangles up on its
                    // lanes where it can (setup_lanes.hpp: meshes with normals
                    // or flat shading) and lights flat points on them: the same
                    // triangles and counts bit for bit, flat colors within 10^-4.
                    const Backend& backend = backend_for(Isa::automatic);
                    DrawContext lanes = draw;
                    lanes.light = backend.light_vertices;
                    lanes.setup_group = backend.setup_group;
                    SetupList lit(streaming);
                    Bins lit_bins;
                    lit_bins.resize(width, height);
                    FrameStats lit_stats;
                    assemble_triangles(lanes, 0, 700, lit, lit_bins, surfaces, outputs, lit_stats);
                    assemble_triangles(lanes, 700, mesh.triangle_count(), lit, lit_bins, surfaces, outputs, lit_stats);
                    CHECK(lit_stats.triangles_clipped == expected_stats.triangles_clipped);
                    CHECK(lit_stats.triangles_culled == expected_stats.triangles_culled);
                    CHECK(lit_stats.triangles_drawn == expected_stats.triangles_drawn);
                    REQUIRE(lit.size() == expected.size());
                    float worst = 0.0f;
                    int lanes_differing = 0;
                    for (std::size_t i = 0; i < lit.size(); ++i) {
                        if (shading != Shading::flat) {
                            lanes_differing += !same_setup(lit[i], expected[i], shading);
                            continue;
                        }
                        lanes_differing += std::memcmp(&lit[i], &expected[i], offsetof(SetupTriangle, attributes)) != 0;
                        for (int c = 0; c < 3; ++c)
                            worst = std::max(worst, std::fabs(lit[i].attributes[c] - expected[i].attributes[c]));
                    }
                    CHECK(lanes_differing == 0);
                    CHECK(worst <= 1e-4f);
                    if (lanes.setup_group != nullptr && (normals || shading == Shading::flat)) {
                        // Some of them took the lanes.
                        const LaneDraw lane_draw{vertices, projected, viewport, cull, shading, 3};
                        SetupGroup group;
                        SetupTriangle triangles[SetupGroup::size];
                        int on_lanes = 0;
                        for (std::size_t i = 0; i < mesh.triangle_count(); i += SetupGroup::size) {
                            const int count = int(std::min<std::size_t>(SetupGroup::size, mesh.triangle_count() - i));
                            lanes.setup_group(lane_draw, mesh.indices.data() + 3 * i, count, group, triangles);
                            on_lanes += std::popcount(group.set_up);
                        }
                        CHECK(on_lanes > 100);
                    }
                    // The bins assembly fills as it goes list what binning the
                    // finished triangles lists.
                    // Their occupancy bits are set exactly for the tiles with a list, and a
                    // rebuild after clear() leaves none set.
                    int occupied = 0;
                    for (int tile = 0; tile < bins.tile_count(); ++tile) {
                        const std::span<const std::uint32_t> got = bins.tile(tile), want = expected_bins.tile(tile);
                        CHECK(std::equal(got.begin(), got.end(), want.begin(), want.end()));
                        const bool bit = (bins.occupied()[std::size_t(tile) / 64] >> (tile % 64) & 1) != 0;
                        CHECK(bit == !got.empty());
                        occupied += bit;
                    }
                    CHECK(occupied > 1);
                    bins.clear();
                    bins.build();
                    for (const std::uint64_t word : bins.occupied()) CHECK(word == 0);
                }
            }
        }
    }
}
