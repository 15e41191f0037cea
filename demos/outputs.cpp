// The buffers beside the color image (FrameSetup::outputs, docs/outputs.md)
// of the default scene, as a contact sheet: color, depth in false color,
// world-space normals and object ids in distinct colors, all from one frame
// at the scene's own samples (the buffers are the pixel centers', so the ids
// stay exact beside the anti-aliased color).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <raster/buffer_io.hpp>
#include <raster/renderer.hpp>
#include <raster/scene.hpp>

#include "common/options.hpp"
#include "common/render.hpp"
#include "common/sheet.hpp"

namespace {

std::uint32_t pack(float r, float g, float b) {
    const auto byte = [](float c) { return std::uint32_t(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); };
    return byte(r) | byte(g) << 8 | byte(b) << 16 | 0xff000000u;
}

const std::uint32_t background = pack(demo::panel_background.r, demo::panel_background.g, demo::panel_background.b);

// A false-color ramp for t in [0, 1]: dark blue (near) through cyan, yellow
// to dark red (far), a piecewise-linear approximation of "jet".
std::uint32_t ramp(float t) {
    const auto band = [t](float center) { return std::clamp(1.5f - std::abs(4.0f * t - center), 0.0f, 1.0f); };
    return pack(band(3.0f), band(2.0f), band(1.0f));
}

// Camera Z from near (blue) to far (red) over the drawn pixels' range.
raster::Framebuffer depth_image(const std::vector<float>& z, int width, int height) {
    float lo = std::numeric_limits<float>::infinity(), hi = 0.0f;
    for (const float v : z)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    raster::Framebuffer out(width, height);
    for (std::size_t i = 0; i < z.size(); ++i)
        out.color()[i] = std::isfinite(z[i]) ? ramp((z[i] - lo) / std::max(hi - lo, 1e-6f)) : background;
    return out;
}

// The usual normal-map colors: (n + 1) / 2 as RGB.
raster::Framebuffer normal_image(const raster::FrameOutputs& o, const std::vector<std::uint32_t>& ids) {
    raster::Framebuffer out(o.width, o.height);
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const float* n = &o.normal[3 * i];
        out.color()[i] = ids[i] == 0 ? background : pack(0.5f * (n[0] + 1), 0.5f * (n[1] + 1), 0.5f * (n[2] + 1));
    }
    return out;
}

// Each id its own hue (golden-ratio steps around the color wheel).
raster::Framebuffer id_image(const raster::FrameOutputs& o) {
    raster::Framebuffer out(o.width, o.height);
    for (std::size_t i = 0; i < o.object_id.size(); ++i) {
        const std::uint32_t id = o.object_id[i];
        if (id == 0) {
            out.color()[i] = background;
            continue;
        }
        const float h = std::fmod(float(id) * 0.618034f, 1.0f) * 6.0f;
        const auto channel = [h](float offset) {
            return std::clamp(std::abs(std::fmod(h + offset, 6.0f) - 3.0f) - 1.0f, 0.0f, 1.0f);
        };
        out.color()[i] = pack(0.2f + 0.8f * channel(0.0f), 0.2f + 0.8f * channel(4.0f), 0.2f + 0.8f * channel(2.0f));
    }
    return out;
}

void outputs(const demo::Options& options) {
    const raster::Scene scene = raster::load_scene(RASTER_DEMO_SCENES "/default.json");
    const int width = options.size, height = options.size * scene.image.height / scene.image.width;
    raster::Renderer renderer(width, height, {.samples = scene.samples});
    raster::draw_scene(renderer, scene, true, {.depth = true, .normal = true, .object_id = true});
    const raster::FrameOutputs& o = renderer.outputs();
    const std::vector<float> z = raster::camera_depth({o.depth, width, height, 1}, scene.camera);
    const std::vector<std::uint32_t> ids(o.object_id.begin(), o.object_id.end());
    demo::Sheet sheet{
        .title = "Outputs of the default scene: color, depth, normals, object ids",
        .caption = "One frame at " + std::to_string(scene.samples) +
                   " samples per pixel. Depth: camera Z, near blue to far red. Normals: world space, "
                   "(n + 1) / 2 as RGB. Ids: each object its own color, exact at the edges (pixel centers).",
        .rows = {{}, {}}};
    raster::Framebuffer color = renderer.framebuffer();
    sheet.rows[0].push_back({std::move(color), "color (" + std::to_string(scene.samples) + " samples)"});
    sheet.rows[0].push_back({depth_image(z, width, height), "depth (camera Z)"});
    sheet.rows[1].push_back({normal_image(o, ids), "normal (world space)"});
    sheet.rows[1].push_back({id_image(o), "object id"});
    demo::save(demo::compose(sheet), options, "outputs.png");
}

}  // namespace

int main(int argc, char** argv) {
    return demo::run(argc, argv,
                     {.name = "outputs",
                      .summary = "the default scene's color, depth, normals and object ids -> outputs.png",
                      .default_size = 480},
                     outputs);
}
