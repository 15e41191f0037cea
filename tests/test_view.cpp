// view_scene and frame_view (raster/view.hpp): the camera stands where the
// angles say and sees every vertex, the narrower side of the image just
// holding the model; the rig is lit from where docs/view.md says; bad models
// and options are refused with the file and place or the option named.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "raster/error.hpp"
#include "raster/renderer.hpp"
#include "raster/view.hpp"
#include "input_error.hpp"
#include "temporary_folder.hpp"

namespace fs = std::filesystem;
using raster::test::TemporaryFolder;

namespace {

const fs::path bunny = fs::path(RASTER_SOURCE_DIR) / "demos/models/bunny.obj";

// Pixel coordinates (x right, y down, in [0, width] x [0, height] inside the
// image) of a world point, from the camera's OpenCV intrinsics and pose.
glm::dvec2 project(const raster::Camera& camera, int width, int height, const glm::vec3& p) {
    const raster::Intrinsics k = camera.intrinsics_for(width, height);
    const glm::dvec4 c = glm::dmat4(camera.world_to_camera()) * glm::dvec4(glm::dvec3(p), 1.0);
    // OpenCV's pixel centers are at integers, ours at half-integers.
    return {k.fx * c.x / c.z + k.skew * c.y / c.z + k.cx + 0.5, k.fy * c.y / c.z + k.cy + 0.5};
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

}  // namespace

TEST_SUITE("view") {
    TEST_CASE("the camera stands at the azimuth and elevation and frames every vertex") {
        const raster::Scene base = raster::view_scene(bunny, {.width = 320, .height = 200});
        REQUIRE(base.objects.size() == 1);
        REQUIRE(base.objects[0].parts.size() == 1);
        const raster::MeshView& mesh = *base.objects[0].parts[0].mesh;
        for (const auto& angles : {std::pair{0.0f, 0.0f}, {90.0f, 0.0f}, {30.0f, 20.0f}, {-135.0f, -60.0f}}) {
            const float azimuth = angles.first, elevation = angles.second;
            CAPTURE(azimuth);
            CAPTURE(elevation);
            raster::Scene scene = base;
            raster::frame_view(scene,
                               {.width = 320, .height = 200, .azimuth_deg = azimuth, .elevation_deg = elevation});
            const raster::Camera& camera = scene.camera;
            const glm::vec3 to_eye = glm::normalize(camera.eye - camera.target);
            const float a = glm::radians(azimuth), e = glm::radians(elevation);
            CHECK(glm::length(to_eye - glm::vec3(std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a))) <
                  1e-5f);
            // Every vertex is inside the image and in front of the near plane;
            // the 200-pixel height is nearly filled (the bounding sphere
            // touches its edges, the model lies within it).
            double top = 200.0, bottom = 0.0;
            for (const glm::vec3& p : mesh.positions) {
                const glm::dvec2 pixel = project(camera, 320, 200, p);
                REQUIRE((pixel.x > 0.0 && pixel.x < 320.0 && pixel.y > 0.0 && pixel.y < 200.0));
                const float depth =
                    glm::dot(camera.target - camera.eye, p - camera.eye) / glm::length(camera.target - camera.eye);
                REQUIRE((depth > camera.near_plane && depth < camera.far_plane));
                top = std::min(top, pixel.y);
                bottom = std::max(bottom, pixel.y);
            }
            CHECK(bottom - top > 0.5 * 200.0);
        }
    }

    TEST_CASE("straight down, the camera's up is -Z; the scene's image and background are the options'") {
        raster::Scene scene = raster::view_scene(
            bunny, {.width = 64, .height = 96, .elevation_deg = 90.0f, .background = {0.5f, 0.25f, 0.0f}});
        CHECK(scene.camera.up == glm::vec3(0.0f, 0.0f, -1.0f));
        CHECK(scene.camera.eye.y > scene.camera.target.y);
        CHECK((scene.image.width == 64 && scene.image.height == 96));
        CHECK(scene.image.background == glm::vec3(0.5f, 0.25f, 0.0f));
    }

    TEST_CASE(
        "the rig: ambient, a key from the upper left, a fill from the right without highlights, a rim from behind") {
        const raster::Scene scene = raster::view_scene(bunny);
        const glm::vec3 back = glm::normalize(scene.camera.eye - scene.camera.target);
        const glm::vec3 right = glm::normalize(glm::cross(scene.camera.up, back));
        const glm::vec3 up = glm::cross(back, right);
        REQUIRE(scene.lights.size() == 4);
        CHECK(scene.lights[0].type == raster::LightType::ambient);
        for (std::size_t i = 1; i < 4; ++i) CHECK(scene.lights[i].type == raster::LightType::directional);
        const auto from = [&](std::size_t i) { return -scene.lights[i].direction; };  // surface to light
        CHECK((glm::dot(from(1), right) < 0.0f && glm::dot(from(1), up) > 0.0f && glm::dot(from(1), back) > 0.0f));
        CHECK((glm::dot(from(2), right) > 0.0f && glm::dot(from(2), back) > 0.0f));
        CHECK(scene.lights[2].specular == glm::vec3(0.0f));
        CHECK(glm::dot(from(3), back) < 0.0f);
        CHECK(scene.render.srgb);
        CHECK(scene.render.cull == raster::Cull::none);
        CHECK(scene.render.two_sided);
    }

    TEST_CASE("the thumbnail shows the model in the middle on the background") {
        const raster::Scene scene = raster::view_scene(bunny, {.width = 96, .height = 96});
        raster::Renderer renderer(96, 96, {.threads = 1});
        raster::draw_scene(renderer, scene);
        const raster::Framebuffer& fb = renderer.framebuffer();
        const std::uint32_t background = fb.pixel(0, 0);
        for (const auto& [x, y] : {std::pair{95, 0}, {0, 95}, {95, 95}}) CHECK(fb.pixel(x, y) == background);
        CHECK(fb.pixel(48, 48) != background);
        // sRGB-encoded linear 0.25 is 137 of 255 in each channel.
        CHECK((background & 0xffu) == 137u);
    }

    TEST_CASE("bad models are refused with the model's file and place") {
        TemporaryFolder folder;
        check_input_error([&] { raster::view_scene(folder.path / "missing.obj"); },
                          (folder.path / "missing.obj").string(), "open", "cannot read file");
        write(folder.path / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
        check_input_error([&] { raster::view_scene(folder.path / "bad.obj"); }, (folder.path / "bad.obj").string(),
                          "line 4", "");
        write(folder.path / "point.obj", "v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n");
        CHECK_THROWS_WITH_AS(raster::view_scene(folder.path / "point.obj"), doctest::Contains("the same point"),
                             raster::Error);
    }

    TEST_CASE("options out of range are refused, naming the option") {
        raster::Scene scene = raster::view_scene(bunny);
        CHECK_THROWS_WITH_AS(raster::frame_view(scene, {.width = 0}), doctest::Contains("expected each side"),
                             raster::Error);
        CHECK_THROWS_WITH_AS(raster::frame_view(scene, {.elevation_deg = 91.0f}), doctest::Contains("elevation"),
                             raster::Error);
        CHECK_THROWS_WITH_AS(raster::frame_view(scene, {.azimuth_deg = NAN}), doctest::Contains("azimuth"),
                             raster::Error);
        CHECK_THROWS_WITH_AS(raster::frame_view(scene, {.background = {0.0f, 2.0f, 0.0f}}),
                             doctest::Contains("background"), raster::Error);
        raster::Scene empty;
        CHECK_THROWS_WITH_AS(raster::frame_view(empty, {}), doctest::Contains("no objects"), raster::Error);
    }
}
