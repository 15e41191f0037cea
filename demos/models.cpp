// The sample models of each file kind Raster reads (demos/models/samples/,
// docs/mesh-files.md), each drawn as `raster view` draws it: framed on its
// bounding sphere, lit by the view rig, materials and textures from the file.
// Two rows, the front three-quarter view and one from behind and above, so
// faces that the first hides (the crate's back, the cube's other faces) show;
// 4 samples per pixel, as a thumbnailer would draw them.
#include <array>
#include <filesystem>
#include <string>

#include <raster/renderer.hpp>
#include <raster/view.hpp>

#include "common/options.hpp"
#include "common/render.hpp"

namespace {

struct Sample {
    const char* file;
    const char* label;
};

constexpr std::array<Sample, 5> samples{{
    {"checker_cube.gltf", "checker_cube.gltf: glTF, .bin buffer, PNG texture"},
    {"rings.glb", "rings.glb: GLB, one mesh drawn twice, a vertex-colored torus"},
    {"crate.obj", "crate.obj: OBJ + MTL, JPEG, vertex colors"},
    {"rainbow_sphere.ply", "rainbow_sphere.ply: PLY, vertex colors"},
    {"stepped_pyramid.stl", "stepped_pyramid.stl: binary STL"},
}};

struct Angle {
    float azimuth_deg, elevation_deg;
};

constexpr std::array<Angle, 2> angles{{{30.0f, 20.0f}, {210.0f, 35.0f}}};

void models(const demo::Options& options) {
    const std::filesystem::path folder = std::filesystem::path(RASTER_DEMO_MODELS) / "samples";
    raster::Renderer renderer(options.size, options.size, {.samples = 4});
    demo::Sheet sheet{
        .title = "Sample models, as raster view draws them",
        .caption =
            "One model of each file kind, framed on its bounding sphere and lit by the view "
            "rig (docs/view.md), 4 samples per pixel.\nTop: the default view (azimuth 30, elevation 20); bottom: "
            "from behind and above (210, 35).",
        .rows = {}};
    for (const Angle& angle : angles) {
        auto& row = sheet.rows.emplace_back();
        for (const Sample& sample : samples) {
            const raster::Scene scene =
                raster::view_scene(folder / sample.file, {.width = options.size,
                                                          .height = options.size,
                                                          .azimuth_deg = angle.azimuth_deg,
                                                          .elevation_deg = angle.elevation_deg,
                                                          .background = demo::panel_background});
            raster::draw_scene(renderer, scene, false);
            row.push_back({renderer.framebuffer(), sample.label});
        }
    }
    demo::save(demo::compose(sheet), options, "models.png");
}

}  // namespace

int main(int argc, char** argv) {
    return demo::run(argc, argv,
                     {.name = "models", .summary = "the sample model of each file kind, two views -> models.png"},
                     models);
}
