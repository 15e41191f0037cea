#include "pipeline/shadow_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>

#include <glm/geometric.hpp>

#include "pipeline/clip.hpp"
#include "pipeline/platform.hpp"
#include "raster/error.hpp"

namespace raster::pipeline {

namespace {

constexpr std::size_t chunk_triangles = 4096;  // per front-end work item
constexpr std::size_t vertex_range = 4096;     // per vertex-transform work item

std::size_t items(std::size_t count, std::size_t per_item) { return (count + per_item - 1) / per_item; }

// The map's rows with their borders (shadow_lookup.hpp).
std::uint64_t map_bytes(int resolution) {
    return std::uint64_t(shadow_stride(resolution)) * std::uint64_t(resolution + 2 * shadow_border) * sizeof(float);
}

// Floats of a map's summary (ShadowLookup::summary).
std::size_t summary_floats(int resolution) {
    const std::size_t columns = std::size_t(shadow_summary_columns(resolution));
    return 2 * columns * columns;
}

// The map on huge pages (platform.hpp), even a small one: the lookup reads
// a few texels from each of many rows, a row (N floats) apart, so with 4 KiB
// pages almost every row it reads is a TLB miss of its own (docs/shadows.md).
ShadowMaps::MapTexels allocate_map(std::size_t floats) {
    return ShadowMaps::MapTexels(static_cast<float*>(allocate_huge(std::max(floats * sizeof(float), huge_page))));
}

std::string gibibytes(std::uint64_t bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f GiB", double(bytes) / double(1ull << 30));
    return text;
}

// Sets up one input triangle (a, b, c of `v`) without culling into `out`;
// a masked caster's (`surface` its vertices' VertexSurface, else null) with
// its SurfaceSetup into `out_surface` at the same index.
void setup_depth_triangle(const std::uint32_t* index, std::span<const ClipVertex> v,
                          std::span<const ProjectedVertex> projected, const VertexSurface* surface,
                          const Viewport& viewport, const GuardBand& guard, std::vector<SetupTriangle>& out,
                          std::vector<SurfaceSetup>& out_surface, ClipPolygon& polygon) {
    const ProjectedVertex &a = projected[index[0]], &b = projected[index[1]], &c = projected[index[2]];
    if ((a.code | b.code | c.code) & vertex_not_finite) return;
    SurfaceSetup attributes;
    SurfaceSetup* const slot = surface ? &attributes : nullptr;
    const auto push = [&](const SetupTriangle& t) {
        out.push_back(t);
        if (surface) out_surface.push_back(attributes);
    };
    switch (classify(a.code, b.code, c.code)) {
        case ClipResult::outside: return;
        case ClipResult::inside: {
            if ((a.code | b.code | c.code) & vertex_no_window) return;
            SetupTriangle t;
            std::int64_t area = 0;
            if (!place_triangle(a.window, b.window, c.window, viewport, Cull::none, area, t)) return;
            TriangleSources sources{{&v[index[0]], &v[index[1]], &v[index[2]]}};
            if (surface)
                for (int k = 0; k < 3; ++k) sources.surface[k] = surface + index[k];
            finish_setup(a.window, b.window, c.window, sources, area, Shading::flat, glm::vec3(0.0f), 0, t, slot);
            push(t);
            return;
        }
        case ClipResult::clipped: {
            const VertexSurface* corners[3] = {};
            if (surface)
                for (int k = 0; k < 3; ++k) corners[k] = surface + index[k];
            clip_polygon(v[index[0]], v[index[1]], v[index[2]], a.code, b.code, c.code, guard, polygon,
                         surface ? corners : nullptr);
            for (int k = 1; k + 1 < polygon.count; ++k) {
                TriangleSources fan{};
                if (surface) {
                    fan.surface[0] = &polygon.surface[0];
                    fan.surface[1] = &polygon.surface[std::size_t(k)];
                    fan.surface[2] = &polygon.surface[std::size_t(k) + 1];
                }
                SetupTriangle t;
                if (setup_triangle(polygon.vertices[0], polygon.vertices[k], polygon.vertices[k + 1], viewport,
                                   Cull::none, Shading::flat, glm::vec3(0.0f), 0, t, fan, slot))
                    push(t);
            }
            return;
        }
    }
}

}  // namespace

ShadowLookup shadow_projection(const Light& light, const glm::vec3& c, float r) {
    ShadowLookup p;
    const glm::vec3 d = glm::normalize(light.direction);
    p.z = -d;
    const glm::vec3 a = std::fabs(d.y) > 0.99f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
    p.x = glm::normalize(glm::cross(a, p.z));
    p.y = glm::cross(p.z, p.x);
    if (light.type == LightType::spot) {
        p.perspective = true;
        p.origin = light.position;
        const double h = std::min<double>(light.cutoff_deg, 85.0) * (3.14159265358979323846 / 180.0);
        p.scale = float(1.0 / std::tan(h));
        p.near = 0.01f * r;
        p.far = glm::length(p.origin - c) + r;
    } else {
        p.origin = c + 2.0f * r * p.z;
        p.scale = 1.0f / r;
        p.near = r;
        p.far = 3.0f * r;
    }
    p.resolution = light.shadow.resolution;
    p.stride = shadow_stride(p.resolution);
    p.bias = light.shadow.bias;
    p.pcf = light.shadow.pcf;
    return p;
}

glm::mat4 shadow_clip_matrix(const ShadowLookup& p) {
    // In double, so the one rounding is to the float matrix.
    const glm::dvec3 o(p.origin), x(p.x), y(p.y), z(p.z);
    glm::dmat4 view(1.0);  // world to the light's eye space (looking down -z)
    for (int k = 0; k < 3; ++k) {
        view[k][0] = x[k];
        view[k][1] = y[k];
        view[k][2] = z[k];
    }
    view[3] = glm::dvec4(-glm::dot(x, o), -glm::dot(y, o), -glm::dot(z, o), 1.0);
    const double n = p.near, f = p.far, s = p.scale;
    glm::dmat4 projection(0.0);
    projection[0][0] = s;
    projection[1][1] = s;
    if (p.perspective) {
        // gluPerspective's z row, w = Z = -eye z.
        projection[2][2] = -(f + n) / (f - n);
        projection[3][2] = -2.0 * f * n / (f - n);
        projection[2][3] = -1.0;
    } else {
        projection[2][2] = -2.0 / (f - n);
        projection[3][2] = -(f + n) / (f - n);
        projection[3][3] = 1.0;
    }
    return glm::mat4(projection * view);
}

std::uint64_t shadow_memory_needed(std::span<const Light> lights) {
    std::uint64_t bytes = 0;
    for (const Light& light : lights)
        if (light.shadow.enabled)
            bytes += map_bytes(light.shadow.resolution) + summary_floats(light.shadow.resolution) * sizeof(float);
    return bytes;
}

void ShadowMaps::render(std::span<const Light> lights, std::span<const ShadowCaster> casters, std::uint64_t available) {
    const auto start = std::chrono::steady_clock::now();
    triangles_ = texels_ = 0;
    lookups_.assign(lights.size(), nullptr);
    const std::uint64_t needed = shadow_memory_needed(lights);
    if (needed == 0) {
        milliseconds_ = 0.0;
        return;
    }
    if (needed > available) {
        std::string which;
        for (std::size_t i = 0; i < lights.size(); ++i) {
            if (!lights[i].shadow.enabled) continue;
            const std::string n = std::to_string(lights[i].shadow.resolution);
            which += (which.empty() ? "lights[" : ", lights[") + std::to_string(i) + "] " + n + "x" + n;
        }
        throw Error("Renderer::begin_frame: the shadow maps (" + which + ") need " + gibibytes(needed) +
                    ", more than the " + gibibytes(available) + " this process may still use");
    }
    // Scene bounds: the box of every caster's world-space vertices.
    glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (const ShadowCaster& caster : casters) {
        for (const glm::vec3& position : caster.mesh.positions) {
            const glm::vec3 w = glm::vec3(caster.model * glm::vec4(position, 1.0f));
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
        }
    }
    const float r = 0.5f * glm::length(hi - lo);
    // Empty or degenerate bounds cast nothing: every point is lit.
    if (!(r > 0.0f && std::isfinite(r))) {
        milliseconds_ = 0.0;
        return;
    }
    const glm::vec3 c = (lo + hi) * 0.5f;
    std::size_t used = 0;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        if (!lights[i].shadow.enabled) continue;
        if (maps_.size() <= used) maps_.emplace_back();
        Map& map = maps_[used++];
        map.lookup = shadow_projection(lights[i], c, r);
        const std::size_t floats = map_bytes(map.lookup.resolution) / sizeof(float);
        if (map.capacity < floats) {
            map.texels.reset();
            map.texels = allocate_map(floats);
            map.capacity = floats;
        }
        const std::size_t squares = summary_floats(map.lookup.resolution);
        if (map.summary.size() < squares) map.summary.resize(squares);
        map.lookup.texels = map.texels.get() + shadow_texel(shadow_row_start, shadow_border, map.lookup.stride);
        map.lookup.summary = map.summary.data();
        draw(map, casters);
    }
    // Pointed to once every map is placed: maps_ may have moved as it grew.
    for (std::size_t i = 0, k = 0; i < lights.size(); ++i)
        if (lights[i].shadow.enabled) lookups_[i] = &maps_[k++].lookup;
    milliseconds_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void ShadowMaps::draw(Map& map, std::span<const ShadowCaster> casters) {
    const ShadowLookup& p = map.lookup;
    const int n = p.resolution;
    const Viewport viewport{n, n};
    const GuardBand guard(n, n);
    const glm::mat4 light_clip = shadow_clip_matrix(p);

    // The front end: every caster's vertices into the light's clip space,
    // then chunks of their triangles set up and binned, one worker each.
    std::size_t vertex_total = 0;
    for (const ShadowCaster& caster : casters) vertex_total += caster.mesh.positions.size();
    vertices_.resize(vertex_total);
    projected_.resize(vertex_total);
    // A masked caster's alpha test and its vertices' texture coordinates
    // and colors (as Batch::transform gives a surface draw's).
    masks_.clear();
    bool any_masked = false;
    for (const ShadowCaster& caster : casters) {
        const SurfaceMaterial* m = caster.material;
        if (m && m->alpha_mode == AlphaMode::mask) {
            masks_.push_back(
                {m->diffuse_map.get(), nullptr, nullptr, m->alpha_map.get(), m->alpha, true, m->alpha_cutoff});
            any_masked = true;
        } else {
            masks_.push_back({});
        }
    }
    if (any_masked) surface_vertices_.resize(vertex_total);
    std::vector<Range>& ranges = ranges_;
    ranges.clear();
    std::size_t first_vertex = 0;
    for (std::size_t k = 0; k < casters.size(); ++k) {
        const MeshView& mesh = casters[k].mesh;
        const std::size_t count = mesh.positions.size();
        const VertexTransform xf(casters[k].model, light_clip);
        const std::span<ClipVertex> out = std::span(vertices_).subspan(first_vertex, count);
        const std::span<ProjectedVertex> out_projected = std::span(projected_).subspan(first_vertex, count);
        const bool masked = masks_[k].mask;
        pool_.parallel_for(items(count, vertex_range), [&](std::size_t item, int) {
            const std::size_t first = item * vertex_range, last = std::min(count, first + vertex_range);
            backend_.transform_project(mesh, xf, viewport, guard, first, last, out, out_projected);
            if (!masked) return;
            for (std::size_t i = first; i < last; ++i) {
                VertexSurface& s = surface_vertices_[first_vertex + i];
                s.uv = mesh.uvs.empty() ? glm::vec2(0.0f) : mesh.uvs[i];
                s.color = mesh.colors.empty() ? glm::vec4(1.0f) : mesh.colors[i];
                s.specular = glm::vec3(0.0f);
            }
        });
        for (std::size_t t = 0; t < mesh.triangle_count(); t += chunk_triangles)
            ranges.push_back({k, first_vertex, t, std::min(mesh.triangle_count(), t + chunk_triangles)});
        first_vertex += count;
    }
    while (chunks_.size() < ranges.size()) chunks_.emplace_back();
    pool_.parallel_for(ranges.size(), [&](std::size_t item, int) {
        const Range& range = ranges[item];
        Chunk& chunk = chunks_[item];
        const MeshView& mesh = casters[range.caster].mesh;
        const std::size_t count = mesh.positions.size();
        const std::span<const ClipVertex> v = std::span(vertices_).subspan(range.first_vertex, count);
        const std::span<const ProjectedVertex> projected = std::span(projected_).subspan(range.first_vertex, count);
        const VertexSurface* surface =
            masks_[range.caster].mask ? surface_vertices_.data() + range.first_vertex : nullptr;
        chunk.triangles.clear();
        chunk.surfaces.clear();
        ClipPolygon polygon;
        for (std::size_t t = range.first; t < range.last; ++t)
            setup_depth_triangle(mesh.indices.data() + 3 * t, v, projected, surface, viewport, guard, chunk.triangles,
                                 chunk.surfaces, polygon);
        if (chunk.bins_size != n) {
            chunk.bins.resize(n, n);
            chunk.bins_size = n;
        }
        chunk.bins.build(chunk.triangles);
        chunk.drawn = chunk.triangles.size();
    });
    for (std::size_t k = 0; k < ranges.size(); ++k) triangles_ += chunks_[k].drawn;

    // The back end: each tile cleared to 1 (nothing) in its worker's own
    // texels, drawn, and copied into the map by one worker.
    counts_.assign(std::size_t(pool_.size()), WorkerCount{});
    constexpr std::size_t tile_texels = std::size_t(tile_size) * tile_size;
    if (!tiles_) tiles_ = std::make_unique_for_overwrite<float[]>(std::size_t(pool_.size()) * tile_texels);
    const int tiles_x = (n + tile_size - 1) / tile_size;
    const int tiles = tiles_x * tiles_x;
    static_assert(tile_size % shadow_summary_tile == 0, "a summary square inside one tile");
    const DepthMapView view{map.texels.get() + shadow_texel(shadow_row_start, shadow_border, p.stride), p.stride,
                            map.summary.data(), shadow_summary_columns(n)};
    pool_.parallel_for(std::size_t(tiles), [&](std::size_t tile, int worker) {
        DepthTileWork work{};
        work.x0 = int(tile) % tiles_x * tile_size;
        work.y0 = int(tile) / tiles_x * tile_size;
        work.x1 = std::min(n, work.x0 + tile_size);
        work.y1 = std::min(n, work.y0 + tile_size);
        work.size = n;
        work.blocks_x = tile_size / block_size;
        work.texels = tiles_.get() + std::size_t(worker) * tile_texels;
        work.perspective = p.perspective;
        work.near = p.near;
        work.range = p.far - p.near;
        std::uint64_t written = 0;
        bool drawn = false;
        for (std::size_t k = 0; k < ranges.size(); ++k) {
            work.triangles = chunks_[k].bins.tile(int(tile));
            if (work.triangles.empty()) continue;
            if (!drawn) backend_.clear_depth_tile(work);
            drawn = true;
            work.setup = chunks_[k].triangles.data();
            const SurfaceDraw& mask = masks_[ranges[k].caster];
            work.mask = mask.mask ? &mask : nullptr;
            work.surface = mask.mask ? chunks_[k].surfaces.data() : nullptr;
            written += backend_.rasterize_depth(work);
        }
        backend_.store_depth_tile(work, drawn, view);
        counts_[std::size_t(worker)].texels += written;
    });
    for (const WorkerCount& count : counts_) texels_ += count.texels;
}

}  // namespace raster::pipeline
