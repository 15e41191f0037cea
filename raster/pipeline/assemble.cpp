#include "pipeline/assemble.hpp"

#include <algorithm>
#include <bit>

#include <glm/geometric.hpp>

namespace raster::pipeline {

namespace {

// The geometric normal from world-space positions: counter-clockwise
// vertices (right-handed) face the viewer.
glm::vec3 face_normal(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c) {
    return glm::normalize(glm::cross(b.world - a.world, c.world - a.world));
}

// Copies of a triangle's corners.
struct Scratch {
    ClipVertex corner[3];
    VertexSurface surface[3];
};

// A mesh without vertex normals: copies of the corners in `scratch` that take
// the face normal (and are lit with it for Gouraud). Out of line, so that
// corners() stays small enough to inline for every other mesh.
[[gnu::noinline]] TriangleSources face_normal_corners(const DrawContext& d, const TriangleSources& s,
                                                      Scratch& scratch) {
    const glm::vec3 n = face_normal(*s.corner[0], *s.corner[1], *s.corner[2]);
    TriangleSources out = s;
    for (int k = 0; k < 3; ++k) {
        ClipVertex& v = scratch.corner[k];
        v = *s.corner[k];
        v.normal = n;
        out.corner[k] = &v;
        if (d.options.shading != Shading::gouraud) continue;
        if (d.surface.empty()) {
            v.color = light_point(*d.shade, d.lights, v.world, v.normal);
            continue;
        }
        const LitParts lit = light_point_parts(*d.shade, d.lights, v.world, v.normal);
        v.color = lit.diffuse;
        scratch.surface[k] = *s.surface[k];
        scratch.surface[k].specular = lit.specular;
        out.surface[k] = &scratch.surface[k];
    }
    return out;
}

// The triangle's corners as clipping and setup see them: the transformed
// vertices themselves, or face_normal_corners' copies.
TriangleSources corners(const DrawContext& d, const std::uint32_t* index, Scratch& scratch) {
    TriangleSources s{{&d.vertices[index[0]], &d.vertices[index[1]], &d.vertices[index[2]]}};
    if (!d.surface.empty())
        for (int k = 0; k < 3; ++k) s.surface[k] = &d.surface[index[k]];
    if (d.has_normals || d.options.shading == Shading::flat) return s;
    return face_normal_corners(d, s, scratch);
}

// Flat shading lights each triangle once, with the face normal, at the
// centroid: the point it is lit at, as a vertex to light.
ClipVertex flat_point(const TriangleSources& s) {
    const ClipVertex& a = *s.corner[0];
    const ClipVertex& b = *s.corner[1];
    const ClipVertex& c = *s.corner[2];
    ClipVertex point{};
    point.world = (a.world + b.world + c.world) / 3.0f;
    point.normal = face_normal(a, b, c);
    return point;
}

// Where set-up triangles go: straight to the chunk's list and bins, or with
// flat shading through a queue, so that the lighting of their points runs
// over the backend's lanes (DrawContext::light) a queue at a time; a
// triangle's color is its point's, and the order is kept.
class Output {
public:
    Output(const DrawContext& d, SetupList& out, Bins& bins, std::vector<SurfaceSetup>& surfaces,
           std::vector<OutputSetup>& outputs)
        : d_(d), out_(out), bins_(bins), surfaces_(surfaces), outputs_(outputs) {}

    // Called before each input triangle: room for all it may become.
    void begin_input() {
        if (queued_ + int(max_triangles_per_input) > queue_size || points_ == queue_size) flush();
    }
    // In a frame with outputs, before each input triangle: its index in the mesh.
    void set_triangle(std::uint32_t triangle) { triangle_ = triangle; }
    // The triangle to set up next; kept by push() only.
    SetupTriangle& slot() { return d_.options.shading == Shading::flat ? queue_[queued_] : out_.staging(); }
    // Its surface attributes, for a surface draw; else null.
    SurfaceSetup* surface_slot() {
        if (d_.surface.empty()) return nullptr;
        return d_.options.shading == Shading::flat ? &queue_surface_[queued_] : &surface_;
    }
    // Its extra outputs' attributes, in a frame with outputs; else null.
    OutputSetup* output_slot() {
        if (!d_.outputs) return nullptr;
        return d_.options.shading == Shading::flat ? &queue_output_[queued_] : &output_;
    }
    // With flat shading, the point the input triangle's pushed triangles are lit at.
    void light_at(const TriangleSources& s) {
        if (d_.options.shading == Shading::flat) point_[points_++] = flat_point(s);
    }
    // The same from the lanes' (SetupGroup): its centroid and face normal.
    void light_at(const glm::vec3& world, const glm::vec3& normal) {
        ClipVertex& point = point_[points_++];
        point = {};
        point.world = world;
        point.normal = normal;
    }
    // Keeps the triangle set up in slot().
    void push() { keep(nullptr); }
    // Keeps `t`, set up elsewhere (the lanes' group): copied once, where
    // slot() and push() would copy it to the list's staging triangle and,
    // with streaming stores, from there again.
    void push(const SetupTriangle& t) { keep(&t); }
    // Lights and appends the queued triangles.
    void flush() {
        const bool surface = !d_.surface.empty();
        // A surface draw's face color in its two parts: the diffuse part in
        // the point's color, the specular part beside it.
        if (points_ > 0)
            d_.light(*d_.shade, d_.lights, std::span(point_, std::size_t(points_)),
                     surface ? std::span(point_specular_, std::size_t(points_)) : std::span<glm::vec3>());
        for (int k = 0; k < queued_; ++k) {
            SetupTriangle& t = queue_[k];
            const glm::vec3& color = point_[lit_by_[k]].color;
            t.attributes[0] = color.x;
            t.attributes[1] = color.y;
            t.attributes[2] = color.z;
            if (surface) {
                const glm::vec3& specular = point_specular_[lit_by_[k]];
                for (int c = 0; c < 3; ++c) queue_surface_[k].specular[c] = specular[c];
                store_at(surfaces_, queue_surface_[k]);
            }
            if (d_.outputs) store_at(outputs_, queue_output_[k]);
            out_.push_back(t);
            bins_.add(t);
        }
        queued_ = points_ = 0;
    }

private:
    void keep(const SetupTriangle* t) {
        if (d_.options.shading == Shading::flat) {
            if (t != nullptr) queue_[queued_] = *t;
            queue_output_[queued_].triangle = triangle_;
            lit_by_[queued_++] = std::uint8_t(points_ - 1);
            return;
        }
        if (!d_.surface.empty()) store_at(surfaces_, surface_);
        if (d_.outputs) {
            output_.triangle = triangle_;
            store_at(outputs_, output_);
        }
        if (t != nullptr) {
            bins_.add(*t);
            out_.push_back(*t);
        } else {
            bins_.add(out_.staging());
            out_.commit();
        }
    }

    // At the index the triangle being pushed gets in out_.
    template <class T>
    void store_at(std::vector<T>& list, const T& value) {
        const std::size_t at = out_.size();
        if (list.size() <= at) list.resize(std::max(at + 1, 2 * list.size()));
        list[at] = value;
    }

    static constexpr int queue_size = 64;
    const DrawContext& d_;
    SetupList& out_;
    Bins& bins_;
    std::vector<SurfaceSetup>& surfaces_;
    std::vector<OutputSetup>& outputs_;
    SetupTriangle queue_[queue_size];
    ClipVertex point_[queue_size];
    std::uint8_t lit_by_[queue_size];
    // Surface draws only: the staged triangle's attributes, and the flat queue's.
    SurfaceSetup surface_;
    SurfaceSetup queue_surface_[queue_size];
    glm::vec3 point_specular_[queue_size];
    // Frames with outputs only: the staged triangle's, and the flat queue's.
    OutputSetup output_;
    OutputSetup queue_output_[queue_size];
    std::uint32_t triangle_ = 0;  // the input triangle's index in its mesh
    int queued_ = 0, points_ = 0;
};

// A triangle no plane cuts, from its corners' projections: the cheap
// rejections first, so a culled triangle never touches its attributes.
void emit_unclipped(const DrawContext& d, const std::uint32_t* index, Output& out, FrameStats& stats) {
    const ProjectedVertex& a = d.projected[index[0]];
    const ProjectedVertex& b = d.projected[index[1]];
    const ProjectedVertex& c = d.projected[index[2]];
    SetupTriangle& t = out.slot();
    std::int64_t area = 0;
    if ((a.code | b.code | c.code) & vertex_no_window ||
        !place_triangle(a.window, b.window, c.window, d.viewport, d.options.cull, area, t)) {
        ++stats.triangles_culled;
        return;
    }
    Scratch scratch;
    const TriangleSources sources = corners(d, index, scratch);
    out.light_at(sources);
    finish_setup(a.window, b.window, c.window, sources, area, d.options.shading, glm::vec3(0.0f), d.draw, t,
                 out.surface_slot(), out.output_slot());
    out.push();
    ++stats.triangles_drawn;
}

void emit_clipped(const DrawContext& d, const std::uint32_t* index, ClipPolygon& polygon, Output& out,
                  FrameStats& stats) {
    ++stats.triangles_clipped;
    Scratch scratch;
    const TriangleSources s = corners(d, index, scratch);
    const bool surface = !d.surface.empty();
    clip_polygon(*s.corner[0], *s.corner[1], *s.corner[2], d.projected[index[0]].code, d.projected[index[1]].code,
                 d.projected[index[2]].code, d.guard, polygon, surface ? s.surface : nullptr);
    if (polygon.count >= 3) out.light_at(s);
    for (int k = 1; k + 1 < polygon.count; ++k) {
        TriangleSources fan{};
        if (surface) {
            fan.surface[0] = &polygon.surface[0];
            fan.surface[1] = &polygon.surface[std::size_t(k)];
            fan.surface[2] = &polygon.surface[std::size_t(k) + 1];
        }
        if (!setup_triangle(polygon.vertices[0], polygon.vertices[k], polygon.vertices[k + 1], d.viewport,
                            d.options.cull, d.options.shading, glm::vec3(0.0f), d.draw, out.slot(), fan,
                            out.surface_slot(), out.output_slot())) {
            ++stats.triangles_culled;
            continue;
        }
        out.push();
        ++stats.triangles_drawn;
    }
}

}  // namespace

void assemble_triangles(const DrawContext& d, std::size_t first, std::size_t last, SetupList& out, Bins& bins,
                        std::vector<SurfaceSetup>& surfaces, std::vector<OutputSetup>& outputs, FrameStats& stats) {
    const std::uint32_t* indices = d.indices.data();
    ClipPolygon polygon;
    Output output(d, out, bins, surfaces, outputs);
    const bool flat = d.options.shading == Shading::flat;
    stats.triangles_in += last - first;
    // The reference: input triangle i one at a time.
    const auto assemble_one = [&](std::size_t i) {
        const std::uint32_t* index = indices + 3 * i;
        if (flat) output.begin_input();
        if (d.outputs) output.set_triangle(std::uint32_t(i));
        const std::uint32_t ca = d.projected[index[0]].code, cb = d.projected[index[1]].code,
                            cc = d.projected[index[2]].code;
        if ((ca | cb | cc) & vertex_not_finite) {
            ++stats.triangles_culled;
            return;
        }
        switch (classify(ca, cb, cc)) {
            case ClipResult::outside: ++stats.triangles_culled; break;
            case ClipResult::inside: emit_unclipped(d, index, output, stats); break;
            case ClipResult::clipped: emit_clipped(d, index, polygon, output, stats); break;
        }
    };
    // The lanes' contract (setup_lanes.hpp): no face-normal corners.
    const bool lanes = d.setup_group != nullptr && (d.has_normals || flat) && d.vertices.size() <= max_lane_vertices;
    if (!lanes) {
        for (std::size_t i = first; i < last; ++i) assemble_one(i);
    } else {
        const LaneDraw draw{d.vertices, d.projected, d.viewport, d.options.cull, d.options.shading, d.draw};
        // Triangles that need nothing of assembly but their bins are set up
        // by the lanes straight into the list; the others into `group_out`,
        // from which Output copies them.
        const bool direct = !flat && d.surface.empty() && !d.outputs && !out.streaming();
        SetupGroup group;
        SetupTriangle group_out[SetupGroup::size];
        for (std::size_t i = first; i < last; i += SetupGroup::size) {
            const int count = int(std::min<std::size_t>(SetupGroup::size, last - i));
            SetupTriangle* const to = direct ? out.room(SetupGroup::size) : group_out;
            d.setup_group(draw, indices + 3 * i, count, group, to);
            const int placed = std::popcount(group.set_up);
            if (direct) {
                if ((group.set_up | group.rejected) == (1u << count) - 1) {
                    for (int j = 0; j < placed; ++j) bins.add(to[j]);
                    out.append(std::size_t(placed));
                    stats.triangles_drawn += std::size_t(placed);
                    stats.triangles_culled += std::size_t(count - placed);
                    continue;
                }
                // The reference's triangles go between them, set up where
                // these are: from a copy.
                std::copy(to, to + placed, group_out);
            }
            for (int k = 0, j = 0; k < count; ++k) {
                if (group.set_up >> k & 1) {
                    if (flat) output.begin_input();
                    if (d.outputs) output.set_triangle(std::uint32_t(i) + std::uint32_t(k));
                    if (flat) output.light_at(group.world[k], group.normal[k]);
                    SurfaceSetup* const surface = output.surface_slot();
                    OutputSetup* const extra = output.output_slot();
                    if (surface != nullptr || extra != nullptr) {
                        Scratch scratch;  // unused: no face-normal corners
                        const TriangleSources sources = corners(d, indices + 3 * (i + std::size_t(k)), scratch);
                        setup_surface_outputs(sources, (group.front >> k & 1) != 0, d.options.shading, surface, extra);
                    }
                    output.push(group_out[j++]);
                    ++stats.triangles_drawn;
                } else if (group.rejected >> k & 1) {
                    ++stats.triangles_culled;
                } else {
                    assemble_one(i + std::size_t(k));
                }
            }
        }
    }
    output.flush();
    out.publish();
}

}  // namespace raster::pipeline
