// The extra outputs (FrameSetup::outputs, FrameOutputs; docs/outputs.md):
// normals against analytic surfaces, ids against a coverage oracle and at 16
// samples as at one, every ISA and thread count alike, and their writers.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <stb/stb_image.h>

#include "isa_under_test.hpp"
#include "raster/buffer_io.hpp"
#include "raster/error.hpp"
#include "raster/mesh_io.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"
#include "temporary_folder.hpp"

namespace {

using raster::BufferView;

constexpr raster::OutputRequest all_outputs{.depth = true, .normal = true, .object_id = true, .triangle_id = true};

// A frame's buffers, copied out of the renderer.
struct Buffers {
    std::vector<std::uint32_t> color;
    std::vector<float> depth, normal;
    std::vector<std::uint32_t> object_id, triangle_id;
    bool operator==(const Buffers&) const = default;
};

Buffers copy(const raster::Renderer& renderer) {
    const raster::Framebuffer& fb = renderer.framebuffer();
    const raster::FrameOutputs& o = renderer.outputs();
    const std::size_t pixels = std::size_t(fb.width()) * std::size_t(fb.height());
    return {{fb.color(), fb.color() + pixels},
            {o.depth.begin(), o.depth.end()},
            {o.normal.begin(), o.normal.end()},
            {o.object_id.begin(), o.object_id.end()},
            {o.triangle_id.begin(), o.triangle_id.end()}};
}

// Byte for byte, so that NaNs and signed zeros count.
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// A skewed camera with an off-center principal point, as tests/test_buffer_io.cpp's plane view.
raster::Camera off_center_camera() {
    const raster::Intrinsics k{.fx = 120.0f, .fy = 110.0f, .cx = 41.25f, .cy = 20.5f, .skew = 4.0f};
    const raster::Camera look{.eye = {0.5f, 2.0f, 3.0f}, .target = {0.0f, 0.0f, -0.5f}};
    return {.near_plane = 0.5f, .far_plane = 200.0f, .intrinsics = k, .extrinsics = look.world_to_camera()};
}

// Pixel (u, v)'s world point from camera Z (docs/outputs.md's formula).
glm::dvec3 back_project(const raster::Camera& camera, int width, int height, int u, int v, double z) {
    const raster::Intrinsics k = camera.intrinsics_for(width, height);
    const double y = (v - k.cy) * z / k.fy;
    const double x = ((u - k.cx) * z - k.skew * y) / k.fx;
    return glm::dvec3(glm::dmat4(camera.camera_to_world()) * glm::dvec4(x, y, z, 1.0));
}

}  // namespace

TEST_SUITE("outputs") {
    TEST_CASE("normals are the analytic ones within 1e-3 on a plane and a sphere, at 1 and 4 samples") {
        constexpr int width = 80, height = 60;
        const raster::Camera camera = off_center_camera();
        const raster::Mesh plane = raster::make_plane(4.0f, 4);
        const raster::Mesh sphere = raster::make_sphere(0.6f, 128, 256);
        const glm::vec3 center(0.3f, 0.6f, 0.2f);
        for (const raster::Shading shading :
             {raster::Shading::flat, raster::Shading::gouraud, raster::Shading::phong}) {
            for (const int samples : {1, 4}) {
                CAPTURE(int(shading));
                CAPTURE(samples);
                raster::Renderer renderer(width, height, {.threads = 1, .samples = samples});
                raster::FrameSetup setup{.camera = camera, .lights = {}};
                setup.options.shading = shading;
                setup.outputs = all_outputs;
                renderer.begin_frame(setup);
                renderer.draw(plane, {}, glm::mat4(1.0f), 7);
                renderer.draw(sphere, {}, glm::translate(glm::mat4(1.0f), center), 9);
                renderer.end_frame();
                const raster::FrameOutputs& o = renderer.outputs();
                REQUIRE(o.normal.size() == std::size_t(3 * width * height));
                const std::vector<float> z = raster::camera_depth({o.depth, width, height, 1}, camera);
                int on_plane = 0, on_sphere = 0, background = 0;
                double plane_error = 0.0, sphere_error = 0.0;
                for (int v = 0; v < height; ++v) {
                    for (int u = 0; u < width; ++u) {
                        const std::size_t i = std::size_t(v) * width + u;
                        const glm::dvec3 n(o.normal[3 * i], o.normal[3 * i + 1], o.normal[3 * i + 2]);
                        if (o.object_id[i] == 0) {
                            CHECK(n == glm::dvec3(0.0));
                            CHECK(std::isinf(z[i]));
                            CHECK(o.triangle_id[i] == raster::no_triangle);
                            ++background;
                            continue;
                        }
                        REQUIRE(std::isfinite(z[i]));
                        if (o.object_id[i] == 7) {
                            plane_error = std::max(plane_error, glm::length(n - glm::dvec3(0.0, 1.0, 0.0)));
                            CHECK(o.triangle_id[i] < plane.triangle_count());
                            ++on_plane;
                        } else {
                            REQUIRE(o.object_id[i] == 9);
                            CHECK(o.triangle_id[i] < sphere.triangle_count());
                            const glm::dvec3 p = back_project(camera, width, height, u, v, z[i]);
                            // Flat shading's normal is the face's: as far from the radius as the facets' angle.
                            const glm::dvec3 analytic = glm::normalize(p - glm::dvec3(center));
                            sphere_error = std::max(sphere_error, glm::length(n - analytic));
                            ++on_sphere;
                        }
                    }
                }
                MESSAGE("normal error: plane " << plane_error << " over " << on_plane << " pixels, sphere "
                                               << sphere_error << " over " << on_sphere << "; background "
                                               << background);
                CHECK(on_plane > 500);
                CHECK(on_sphere > 500);
                CHECK(background > 100);
                CHECK(plane_error < 1e-6);
                CHECK(sphere_error < (shading == raster::Shading::flat ? 3e-2 : 1e-3));
            }
        }
    }

    TEST_CASE("object ids are a coverage oracle's, at 16 samples as at one, bit for bit") {
        // Two rectangles facing an identity-posed camera at Z = 2, so that
        // window x = 25 X + 32 and y = 25 Y + 24 exactly: pixel (i, j) is
        // covered iff its center (i + 0.5, j + 0.5) lies inside, and no
        // center lies on an edge (the fill rule does not decide any).
        constexpr int width = 64, height = 48;
        const raster::Camera camera{
            .near_plane = 0.5f,
            .far_plane = 10.0f,
            .intrinsics = raster::Intrinsics{.fx = 50.0f, .fy = 50.0f, .cx = 31.5f, .cy = 23.5f},
            .extrinsics = glm::mat4(1.0f)};
        struct Rect {
            float x0, y0, x1, y1;  // camera X, Y
        };
        const Rect rects[] = {{-0.81f, -0.47f, -0.05f, 0.29f}, {0.13f, -0.31f, 0.89f, 0.61f}};
        std::vector<raster::Mesh> meshes;
        for (const Rect& r : rects) {
            raster::Mesh m;
            m.positions = {{r.x0, r.y0, 2.0f}, {r.x1, r.y0, 2.0f}, {r.x1, r.y1, 2.0f}, {r.x0, r.y1, 2.0f}};
            m.indices = {0, 1, 2, 0, 2, 3};
            meshes.push_back(m);
        }
        std::vector<std::uint32_t> oracle(width * height, 0);
        for (int j = 0; j < height; ++j) {
            for (int i = 0; i < width; ++i) {
                for (std::uint32_t k = 0; k < 2; ++k) {
                    const Rect& r = rects[k];
                    const double x = i + 0.5, y = j + 0.5;
                    const double wx0 = 25.0 * r.x0 + 32.0, wx1 = 25.0 * r.x1 + 32.0;
                    const double wy0 = 25.0 * r.y0 + 24.0, wy1 = 25.0 * r.y1 + 24.0;
                    REQUIRE(std::min({std::abs(x - wx0), std::abs(x - wx1), std::abs(y - wy0), std::abs(y - wy1)}) >
                            0.05);
                    if (x > wx0 && x < wx1 && y > wy0 && y < wy1) oracle[std::size_t(j) * width + i] = k + 1;
                }
            }
        }
        const auto render = [&](int samples) {
            raster::Renderer renderer(width, height, {.threads = 1, .samples = samples});
            raster::FrameSetup setup{.camera = camera, .lights = {}};
            setup.options.cull = raster::Cull::none;
            setup.background = glm::vec3(1.0f);  // white about black rectangles (no lights)
            setup.outputs = all_outputs;
            renderer.begin_frame(setup);
            for (const raster::Mesh& m : meshes) renderer.draw(m, {}, glm::mat4(1.0f));
            renderer.end_frame();
            return copy(renderer);
        };
        const Buffers one = render(1), sixteen = render(16);
        CHECK(one.object_id == oracle);
        CHECK(sixteen.object_id == oracle);
        CHECK(sixteen.triangle_id == one.triangle_id);
        CHECK(same_bits(sixteen.depth, one.depth));
        CHECK(same_bits(sixteen.normal, one.normal));
        // Both triangles of each rectangle are seen, and the color's edges are blended.
        CHECK(std::count(one.triangle_id.begin(), one.triangle_id.end(), 0u) > 50);
        CHECK(std::count(one.triangle_id.begin(), one.triangle_id.end(), 1u) > 50);
        CHECK(one.color != sixteen.color);
    }

    TEST_CASE("outputs are bit-identical on every ISA and thread count, and leave the color as it is") {
        raster::Scene scene =
            raster::load_scene(std::filesystem::path(RASTER_SOURCE_DIR) / "demos/scenes/default.json");
        const int width = 160, height = 96;
        for (const int samples : {1, 4}) {
            CAPTURE(samples);
            const auto render = [&](raster::Isa isa, int threads, raster::OutputRequest outputs) {
                raster::Renderer renderer(width, height, {.isa = isa, .threads = threads, .samples = samples});
                raster::draw_scene(renderer, scene, true, outputs);
                return copy(renderer);
            };
            const Buffers reference = render(raster::Isa::scalar, 1, all_outputs);
            CHECK(std::count(reference.object_id.begin(), reference.object_id.end(), 0u) > 0);
            CHECK(std::set<std::uint32_t>(reference.object_id.begin(), reference.object_id.end()).size() >= 3);
            for (const raster::Isa isa :
                 {raster::Isa::scalar, raster::Isa::sse4, raster::Isa::avx2, raster::Isa::avx512}) {
                if (!raster::isa_available(isa)) continue;
                // Colors may differ between ISAs (fused multiply-adds, lighting.hpp); not by the outputs.
                const Buffers plain = render(isa, 1, {});
                CHECK(plain.object_id.empty());
                for (const int threads : {1, 2, 3}) {
                    CAPTURE(raster::test::isa_name(isa));
                    CAPTURE(threads);
                    const Buffers b = render(isa, threads, all_outputs);
                    CHECK(b.color == plain.color);
                    CHECK(same_bits(b.depth, reference.depth));
                    CHECK(same_bits(b.normal, reference.normal));
                    CHECK(b.object_id == reference.object_id);
                    CHECK(b.triangle_id == reference.triangle_id);
                }
            }
        }
    }

    TEST_CASE(
        "a frame asking for some outputs has only those; one asking for none has none; memory_needed counts them") {
        raster::Renderer renderer(32, 32, {.threads = 1});
        const raster::Mesh sphere = raster::make_sphere(1.0f, 8, 16);
        raster::FrameSetup setup{.camera = {}, .lights = {}};
        setup.outputs.object_id = true;
        renderer.begin_frame(setup);
        renderer.draw(sphere, {}, glm::mat4(1.0f));
        renderer.end_frame();
        CHECK(renderer.outputs().object_id.size() == 32 * 32);
        CHECK(renderer.outputs().depth.empty());
        CHECK(renderer.outputs().normal.empty());
        CHECK(renderer.outputs().triangle_id.empty());
        CHECK(renderer.outputs().object_id[16 * 32 + 16] == 1);  // the first draw's place plus 1
        setup.outputs = {};
        renderer.begin_frame(setup);
        renderer.end_frame();
        CHECK(renderer.outputs().object_id.empty());
        const std::uint64_t plain = raster::Renderer::memory_needed(640, 480, 1, 4);
        CHECK(raster::Renderer::memory_needed(640, 480, 1, 4, {}) == plain);
        CHECK(raster::Renderer::memory_needed(640, 480, 1, 4, {.object_id = true}) >= plain + 4 * 640 * 480);
        CHECK(raster::Renderer::memory_needed(640, 480, 1, 4, all_outputs) >= plain + 28 * 640 * 480);
    }

    TEST_CASE("write_ids, write_normals: .npy and 16-bit .png read back; refusals name the file and leave nothing") {
        const raster::test::TemporaryFolder folder;
        const std::vector<std::uint32_t> ids = {0, 1, 2, 65535, 7, raster::no_triangle};
        const auto read = [](const std::filesystem::path& file) {
            std::ifstream in(file, std::ios::binary);
            return std::string(std::istreambuf_iterator<char>(in), {});
        };
        // .npy: the header names the type and shape, the values follow at byte 128.
        raster::write_ids(folder.path / "ids.npy", {ids, 3, 2, 1});
        const std::string npy = read(folder.path / "ids.npy");
        REQUIRE(npy.size() == 128 + 4 * ids.size());
        CHECK(npy.find("'descr': '<u4'") != std::string::npos);
        CHECK(npy.find("'shape': (2, 3)") != std::string::npos);
        std::vector<std::uint32_t> back(ids.size());
        std::memcpy(back.data(), npy.data() + 128, 4 * back.size());
        CHECK(back == ids);

        const std::vector<float> normals = {0.0f, 1.0f, 0.0f, -0.5f, 0.25f, 1.0f};
        raster::write_normals(folder.path / "n.npy", {normals, 2, 1, 3});
        const std::string n = read(folder.path / "n.npy");
        REQUIRE(n.size() == 128 + 4 * normals.size());
        CHECK(n.find("'shape': (1, 2, 3)") != std::string::npos);
        std::vector<float> n_back(normals.size());
        std::memcpy(n_back.data(), n.data() + 128, 4 * n_back.size());
        CHECK(n_back == normals);
        raster::write_normals(folder.path / "n.exr", {normals, 2, 1, 3});
        CHECK(read(folder.path / "n.exr").substr(0, 4) == "\x76\x2f\x31\x01");

        // The triangle ids' PNG holds id + 1: no_triangle is 0.
        const std::vector<std::uint32_t> triangles = {raster::no_triangle, 0, 5, 65534};
        raster::write_ids(folder.path / "t.png", {triangles, 2, 2, 1}, 1);
        int w = 0, h = 0, channels = 0;
        stbi_us* png = stbi_load_16((folder.path / "t.png").c_str(), &w, &h, &channels, 0);
        REQUIRE(png != nullptr);
        CHECK((w == 2 && h == 2 && channels == 1));
        CHECK(std::vector<std::uint16_t>(png, png + 4) == std::vector<std::uint16_t>{0, 1, 6, 65535});
        stbi_image_free(png);

        const auto before = folder.entries().size();
        CHECK_THROWS_WITH_AS(raster::write_ids(folder.path / "big.png", {ids, 3, 2, 1}, 1),
                             doctest::Contains("big.png: cannot write ids: pixel (0, 1) holds 65535"), raster::Error);
        CHECK_THROWS_WITH_AS(raster::write_ids(folder.path / "ids.exr", {ids, 3, 2, 1}),
                             doctest::Contains("ids.exr: cannot write ids: expected a name ending in .npy or .png"),
                             raster::Error);
        CHECK_THROWS_WITH_AS(raster::write_normals(folder.path / "n.png", {normals, 2, 1, 3}),
                             doctest::Contains("n.png: cannot write normals"), raster::Error);
        CHECK_THROWS_AS(raster::write_ids(folder.path / "missing" / "ids.npy", {ids, 3, 2, 1}), raster::Error);
        CHECK_THROWS_AS(raster::write_normals(folder.path / "missing" / "n.npy", {normals, 2, 1, 3}), raster::Error);
        CHECK(folder.entries().size() == before);
        CHECK(!std::filesystem::exists(folder.path / "missing"));
    }
}
