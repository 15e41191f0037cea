// Multisampling: the same frame at 1, 4 and 16 samples per pixel
// (RendererConfig::samples), with a stretch of silhouette magnified so the
// steps of one sample and the graded edges of 4 and 16 show pixel by pixel;
// and the bunny over a transparent background (alpha 0), written as an RGBA
// PNG whose anti-aliased silhouette composites over anything.
#include <array>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <raster/bounds.hpp>
#include <raster/image_io.hpp>
#include <raster/mesh_io.hpp>
#include <raster/renderer.hpp>

#include "common/options.hpp"
#include "common/render.hpp"

namespace {

// The square of `image` at (x, y), `side` pixels, each pixel drawn as a
// block of `scale` x `scale`, no filtering.
raster::Framebuffer magnify(const raster::Framebuffer& image, int x, int y, int side, int scale) {
    raster::Framebuffer out(side * scale, side * scale);
    for (int oy = 0; oy < out.height(); ++oy)
        for (int ox = 0; ox < out.width(); ++ox)
            out.color()[oy * out.width() + ox] = image.pixel(x + ox / scale, y + oy / scale);
    return out;
}

void antialias(const demo::Options& options) {
    const raster::Mesh bunny = raster::load_obj(RASTER_DEMO_MODELS "/bunny.obj");
    const glm::mat4 model = glm::rotate(glm::mat4(1.0f), glm::radians(-30.0f), glm::vec3(0.0f, 1.0f, 0.0f)) *
                            raster::fit_box(raster::bounding_box(bunny));
    const raster::Material clay{.ambient = {0.8f, 0.55f, 0.4f},
                                .diffuse = {0.8f, 0.55f, 0.4f},
                                .specular = glm::vec3(0.3f),
                                .shininess = 20.0f};
    const std::array<raster::Light, 2> lights{{
        {.type = raster::LightType::ambient, .ambient = glm::vec3(0.12f)},
        {.type = raster::LightType::point,
         .position = {-2.0f, 2.5f, 4.0f},
         .diffuse = glm::vec3(1.0f),
         .specular = glm::vec3(1.0f)},
    }};
    const std::array<demo::Draw, 1> draws{{{bunny, clay, model}}};
    raster::FrameSetup setup{.camera = {.eye = {0.0f, 0.0f, 3.6f}, .fov_y_deg = 40.0f},
                             .lights = lights,
                             .options = {},
                             .background = demo::panel_background};

    // A stretch of the back's silhouette, a sixth of the panel's side,
    // shown as large as the panel.
    const int side = options.size / 6, scale = 6;
    const int x = options.size * 9 / 16, y = options.size * 5 / 16;
    demo::Sheet sheet{.title = "Multisampling: 1, 4 and 16 samples per pixel",
                      .caption =
                          "Coverage and depth per sample at the standard positions, lighting once per pixel. "
                          "Below, a stretch of the silhouette magnified 6x.",
                      .rows = {{}, {}}};
    for (const int samples : {1, 4, 16}) {
        raster::Renderer renderer(options.size, options.size, {.samples = samples});
        const std::string label = std::to_string(samples) + (samples == 1 ? " sample" : " samples");
        demo::Panel panel = demo::render_panel(renderer, setup, draws, label);
        sheet.rows[1].push_back({magnify(panel.image, x, y, side, scale), label + ", magnified"});
        sheet.rows[0].push_back(std::move(panel));
    }
    demo::save(demo::compose(sheet), options, "antialias.png");

    // Alpha 0: the PNG is RGBA, the background transparent, edge pixels
    // partly opaque with the surface's own color (straight alpha).
    setup.background_alpha = 0.0f;
    raster::Renderer renderer(options.size, options.size, {.samples = 16});
    const demo::Panel cutout = demo::render_panel(renderer, setup, draws, "");
    demo::save(cutout.image, options, "bunny_transparent.png");
}

}  // namespace

int main(int argc, char** argv) {
    return demo::run(argc, argv,
                     {.name = "antialias",
                      .summary = "the bunny at 1, 4 and 16 samples, edges magnified -> antialias.png; on a "
                                 "transparent background -> bunny_transparent.png"},
                     antialias);
}
