#include "pipeline/clip.hpp"

#include <utility>

namespace raster::pipeline {

namespace {

enum Plane : int { near_plane, far_plane, left, right, bottom, top, plane_count };

// Bits 0-5 of an outcode: outside a clipping plane. Bits 6-9: outside a
// frustum side, used only to reject what can never be visible.
static_assert(outcode_clip_bits == (1u << plane_count) - 1);

// Signed distances and intersections are computed in double: a vertex far
// outside one plane (clip coordinates are unrestricted) is often the inside
// end of an edge cut by another, and in float the cancellation in
// a + (b - a) t would then move the intersection by about 2^-24 |a|, past the
// guard band and off the 2^15 fixed-point range for |x / w| near 10^9.
double distance(const glm::vec4& v, int plane, const GuardBand& g) {
    const double x = v.x, y = v.y, z = v.z, w = v.w;
    switch (plane) {
        case near_plane: return z + w;
        case far_plane: return w - z;
        case left: return x + g.x * w;
        case right: return g.x * w - x;
        case bottom: return y + g.y * w;
        default: return g.y * w - y;
    }
}

template <glm::length_t L>
glm::vec<L, float> mix(const glm::vec<L, float>& a, const glm::vec<L, float>& b, double t) {
    const glm::vec<L, double> da(a);
    return glm::vec<L, float>(da + (glm::vec<L, double>(b) - da) * t);
}

ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, double t) {
    return {mix(a.clip, b.clip, t), mix(a.world, b.world, t), mix(a.normal, b.normal, t), mix(a.color, b.color, t)};
}
VertexSurface lerp(const VertexSurface& a, const VertexSurface& b, double t) {
    return {mix(a.uv, b.uv, t), mix(a.color, b.color, t), mix(a.specular, b.specular, t)};
}

// Intersection of edge (a, b) with a plane, always interpolated from the
// inside end, so two triangles sharing an edge get the very same point
// whichever way round they walk it (no cracks along clipped edges).
template <class Vertex>
Vertex intersect(const Vertex& a, double da, const Vertex& b, double db) {
    if (da >= 0.0) return lerp(a, b, da / (da - db));
    return lerp(b, a, db / (db - da));
}

}  // namespace

GuardBand::GuardBand(int width, int height)
    : x(2.0f * 16384.0f / static_cast<float>(width)), y(2.0f * 16384.0f / static_cast<float>(height)) {}

std::uint32_t outcode(const glm::vec4& v, const GuardBand& g) {
    std::uint32_t code = 0;
    for (int p = 0; p < plane_count; ++p)
        if (distance(v, p, g) < 0.0) code |= 1u << p;
    if (v.x < -v.w) code |= 1u << 6;
    if (v.x > v.w) code |= 1u << 7;
    if (v.y < -v.w) code |= 1u << 8;
    if (v.y > v.w) code |= 1u << 9;
    return code;
}

ClipResult clip_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, const GuardBand& guard,
                         ClipPolygon& polygon) {
    const std::uint32_t ca = outcode(a.clip, guard), cb = outcode(b.clip, guard), cc = outcode(c.clip, guard);
    const ClipResult result = classify(ca, cb, cc);
    if (result == ClipResult::clipped) clip_polygon(a, b, c, ca, cb, cc, guard, polygon);
    return result;
}

void clip_polygon(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, std::uint32_t code_a,
                  std::uint32_t code_b, std::uint32_t code_c, const GuardBand& guard, ClipPolygon& polygon,
                  const VertexSurface* const* surface) {
    const std::uint32_t cut = (code_a | code_b | code_c) & outcode_clip_bits;
    ClipPolygon scratch;
    ClipPolygon* in = &polygon;
    ClipPolygon* out = &scratch;
    in->vertices[0] = a;
    in->vertices[1] = b;
    in->vertices[2] = c;
    if (surface != nullptr)
        for (int k = 0; k < 3; ++k) in->surface[std::size_t(k)] = *surface[k];
    in->count = 3;
    for (int plane = 0; plane < plane_count; ++plane) {
        if (!(cut & (1u << plane))) continue;
        out->count = 0;
        for (int i = 0; i < in->count; ++i) {
            const ClipVertex& p = in->vertices[i];
            const ClipVertex& q = in->vertices[(i + 1) % in->count];
            const double dp = distance(p.clip, plane, guard);
            const double dq = distance(q.clip, plane, guard);
            const std::size_t next = (std::size_t(i) + 1) % std::size_t(in->count);
            if (dp >= 0.0) {
                if (surface != nullptr) out->surface[std::size_t(out->count)] = in->surface[std::size_t(i)];
                out->vertices[out->count++] = p;
            }
            if ((dp >= 0.0) != (dq >= 0.0)) {
                if (surface != nullptr) {
                    out->surface[std::size_t(out->count)] =
                        intersect(in->surface[std::size_t(i)], dp, in->surface[next], dq);
                }
                out->vertices[out->count++] = intersect(p, dp, q, dq);
            }
        }
        std::swap(in, out);
        if (in->count < 3) {
            polygon.count = 0;
            return;
        }
    }
    if (in != &polygon) polygon = *in;
}

}  // namespace raster::pipeline
