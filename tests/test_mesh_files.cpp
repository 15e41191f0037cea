// The PLY and STL readers (mesh_io.hpp) and mesh files in scenes: every
// encoding gives the same mesh, and every malformed file is refused at its
// place with what was expected.
#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "input_error.hpp"
#include "raster/mesh_io.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"
#include "temporary_folder.hpp"

using raster::Mesh;

namespace {

void append(std::string& bytes, const void* data, std::size_t size, bool big_endian) {
    const auto* p = static_cast<const char*>(data);
    std::string value(p, size);
    if (big_endian) value = std::string(value.rbegin(), value.rend());
    bytes += value;
}

template <class T>
void put(std::string& bytes, T value, bool big_endian = false) {
    append(bytes, &value, sizeof value, big_endian);
}

// A unit square in z = 0 as two triangles (one quad face), with colors,
// normals and texture coordinates; `format` is the PLY format line's word.
std::string square_ply(const std::string& format) {
    std::string ply = "ply\nformat " + format +
                      " 1.0\ncomment made by the test\nelement vertex 4\n"
                      "property float x\nproperty float y\nproperty float z\n"
                      "property float nx\nproperty float ny\nproperty float nz\n"
                      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                      "property float s\nproperty float t\n"
                      "element face 1\nproperty list uchar int vertex_indices\n"
                      "element extra 1\nproperty list uchar float junk\nend_header\n";
    const float corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const unsigned char colors[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {128, 128, 128}};
    if (format == "ascii") {
        for (int i = 0; i < 4; ++i) {
            ply += std::to_string(int(corners[i][0])) + " " + std::to_string(int(corners[i][1])) + " 0 0 0 1 " +
                   std::to_string(colors[i][0]) + " " + std::to_string(colors[i][1]) + " " +
                   std::to_string(colors[i][2]) + " " + std::to_string(int(corners[i][0])) + " " +
                   std::to_string(int(corners[i][1])) + "\n";
        }
        ply += "4 0 1 2 3\n2 0.5 0.25\n";
        return ply;
    }
    const bool big = format == "binary_big_endian";
    for (int i = 0; i < 4; ++i) {
        for (const float v : {corners[i][0], corners[i][1], 0.0f, 0.0f, 0.0f, 1.0f}) put(ply, v, big);
        for (const unsigned char c : colors[i]) put(ply, c, big);
        put(ply, corners[i][0], big);
        put(ply, corners[i][1], big);
    }
    put(ply, std::uint8_t(4), big);
    for (const std::int32_t index : {0, 1, 2, 3}) put(ply, index, big);
    put(ply, std::uint8_t(2), big);
    put(ply, 0.5f, big);
    put(ply, 0.25f, big);
    return ply;
}

// Two facets of a square, the first with a zero normal (so recomputed).
const char* const square_ascii_stl =
    "solid square\n"
    "  facet normal 0 0 0\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n      vertex 1 1 0\n"
    "    endloop\n  endfacet\n"
    "  facet normal 0 0 2\n    outer loop\n      vertex 0 0 0\n      vertex 1 1 0\n      vertex 0 1 0\n"
    "    endloop\n  endfacet\n"
    "endsolid square\n";

std::string square_binary_stl() {
    std::string stl(80, ' ');
    stl.replace(0, 5, "solid");  // a binary header may begin so; the size tells
    put(stl, std::uint32_t(2));
    const float facets[2][12] = {{0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 2, 0, 0, 0, 1, 1, 0, 0, 1, 0}};
    for (const auto& facet : facets) {
        for (const float v : facet) put(stl, v);
        put(stl, std::uint16_t(0));
    }
    return stl;
}

void check_square_stl(const Mesh& mesh) {
    REQUIRE(mesh.positions.size() == 6);
    CHECK(mesh.triangle_count() == 2);
    CHECK(mesh.positions[2] == glm::vec3(1, 1, 0));
    for (const glm::vec3& n : mesh.normals) CHECK(n == glm::vec3(0, 0, 1));
    CHECK(mesh.uvs.empty());
    CHECK(mesh.colors.empty());
}

}  // namespace

TEST_SUITE("mesh files") {
    TEST_CASE("PLY: ASCII and both binary byte orders give the same mesh") {
        for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
            CAPTURE(format);
            const Mesh mesh = raster::parse_ply(square_ply(format), "square.ply");
            REQUIRE(mesh.positions.size() == 4);
            CHECK(mesh.indices == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});  // the quad fanned
            CHECK(mesh.positions[2] == glm::vec3(1, 1, 0));
            CHECK(mesh.normals[3] == glm::vec3(0, 0, 1));
            REQUIRE(mesh.uvs.size() == 4);
            CHECK(mesh.uvs[1] == glm::vec2(1, 0));
            REQUIRE(mesh.colors.size() == 4);
            CHECK(mesh.colors[0] == glm::vec4(1, 0, 0, 1));
            // sRGB 128/255 decoded: ((128/255 + 0.055) / 1.055)^2.4.
            CHECK(mesh.colors[3].r == doctest::Approx(0.2158605).epsilon(1e-6));
        }
    }

    TEST_CASE("PLY without normals gets smooth ones; ints and doubles are read") {
        const Mesh mesh = raster::parse_ply(
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty int y\nproperty short z\n"
            "element face 1\nproperty list uchar uint vertex_index\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
            "tri.ply");
        REQUIRE(mesh.normals.size() == 3);
        CHECK(mesh.normals[0] == glm::vec3(0, 0, 1));
        CHECK(mesh.colors.empty());
    }

    TEST_CASE("PLY errors name the place and what was expected") {
        const auto header = [](const std::string& body) {
            return "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n" +
                   body;
        };
        check_input_error([] { raster::parse_ply("PLY\n", "a.ply"); }, "a.ply", "line 1", "\"ply\"");
        check_input_error([] { raster::parse_ply("ply\nformat ascii 2.0\n", "a.ply"); }, "a.ply", "line 2",
                          "version 1.0");
        check_input_error(
            [] { raster::parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\n", "a.ply"); }, "a.ply",
            "line 4", "expected a property type");
        check_input_error([] { raster::parse_ply("ply\nformat ascii 1.0\nelement vertex 0\n", "a.ply"); }, "a.ply",
                          "line 4", "expected end_header");
        check_input_error([&] { raster::parse_ply(header("0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"), "a.ply"); }, "a.ply",
                          "line 13", "face 0: vertex 7 does not exist (3 vertices)");
        // An ASCII integer is checked against its type's range as a binary one is by its width: a vertex index
        // of 3.1e52 once reached an undefined float-to-int conversion in this message (a fuzz finding).
        check_input_error([&] { raster::parse_ply(header("0 0 0\n1 0 0\n0 1 0\n3 0 1 31111111e45\n"), "a.ply"); },
                          "a.ply", "line 13",
                          "expected an integer from -2147483648 to 2147483647, got \"31111111e45\"");
        check_input_error([&] { raster::parse_ply(header("0 0 0\n1 0 0\n0 1 0\n3 0 1 1.5\n"), "a.ply"); }, "a.ply",
                          "line 13", "got \"1.5\"");
        check_input_error([&] { raster::parse_ply(header("0 0 0\n1 0 0\n0 1 0\n256 0 1 2\n"), "a.ply"); }, "a.ply",
                          "line 13", "expected an integer from 0 to 255, got \"256\"");
        check_input_error([&] { raster::parse_ply(header("0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), "a.ply"); }, "a.ply",
                          "line 13", "expected 3 or more vertices");
        check_input_error([&] { raster::parse_ply(header("0 0 0\n1 zero 0\n"), "a.ply"); }, "a.ply", "line 11",
                          "expected a number, got \"zero\"");
        check_input_error([&] { raster::parse_ply(header("0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n"), "a.ply"); }, "a.ply",
                          "line 12", "vertex 2: expected finite x, y, z");
        // A count the file cannot hold allocates nothing.
        check_input_error(
            [] {
                raster::parse_ply(
                    "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                    "property float x\nproperty float y\nproperty float z\nend_header\n",
                    "a.ply");
            },
            "a.ply", "line 3", "expected at most");
        raster::LoadOptions small;
        small.max_vertices = 2;
        check_input_error([&] { raster::parse_ply(header("0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "a.ply", small); }, "a.ply",
                          "line 3", "expected at most 2 vertices, got 3");
        // A header whose last line has no newline: an empty body, not a read past the end (a fuzz finding).
        check_input_error(
            [] { raster::parse_ply("ply\nformat ascii 1.0\nelement thing 8\nproperty float a\nend_header", "e.ply"); },
            "e.ply", "line 3", "expected 8 records, but the file is too short");
        // Truncated binary: the offset where the bytes ran out.
        std::string truncated = square_ply("binary_little_endian");
        truncated.resize(truncated.size() - 30);
        check_input_error([&] { raster::parse_ply(truncated, "t.ply"); }, "t.ply", "byte ",
                          "more bytes, got the end of the file");
    }

    TEST_CASE("STL: ASCII and binary give the same faceted mesh") {
        check_square_stl(raster::parse_stl(square_ascii_stl, "square.stl"));
        check_square_stl(raster::parse_stl(square_binary_stl(), "square.stl"));
    }

    TEST_CASE("STL errors name the place and what was expected") {
        check_input_error([] { raster::parse_stl("hello", "a.stl"); }, "a.stl", "byte 0", "expected an STL file");
        check_input_error(
            [] { raster::parse_stl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n", "a.stl"); },
            "a.stl", "line 5", "expected a number, got the end of the file");
        check_input_error([] { raster::parse_stl("solid x\nfacet normal 0 0 1\nouter ring\n", "a.stl"); }, "a.stl",
                          "line 3", "expected loop, got \"ring\"");
        check_input_error([] { raster::parse_stl("solid x\nfacets\n", "a.stl"); }, "a.stl", "line 2",
                          "expected facet or endsolid");
        std::string bad = square_binary_stl();
        const float nan = std::nanf("");
        std::memcpy(bad.data() + 84 + 50 + 12 + 4, &nan, 4);  // facet 1, first corner's y
        check_input_error([&] { raster::parse_stl(bad, "b.stl"); }, "b.stl", "facet 1 (byte 134)",
                          "expected finite corner coordinates");
        raster::LoadOptions one;
        one.max_triangles = 1;
        check_input_error([&] { raster::parse_stl(square_binary_stl(), "b.stl", one); }, "b.stl", "byte 80",
                          "expected at most 1 facets, got 2");
        check_input_error([&] { raster::parse_stl(square_ascii_stl, "a.stl", one); }, "a.stl", "line 9",
                          "expected at most 1 facets");
    }

    TEST_CASE("scenes name PLY and STL files from format 2, with the default material") {
        raster::test::TemporaryFolder folder;
        std::ofstream(folder.path / "square.PLY", std::ios::binary) << square_ply("binary_little_endian");
        std::ofstream(folder.path / "square.stl", std::ios::binary) << square_binary_stl();
        const auto scene_text = [](const std::string& format, const std::string& first_object) {
            return R"({"format": )" + format + R"(, "image": {"width": 8, "height": 8},
                "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]},
                "materials": {"red": {"diffuse": [1, 0, 0]}},
                "objects": [)" +
                   first_object + R"(, {"mesh": "square.stl", "material": "red"}]})";
        };
        const std::string bare = R"({"mesh": "square.PLY"})";
        const auto with_format = [&](const char* format) { return scene_text(format, bare); };
        const raster::Scene loaded = raster::parse_scene(with_format("2"), folder.path / "scene.json");
        REQUIRE(loaded.objects.size() == 2);
        CHECK(loaded.objects[0].parts[0].mesh->colors.size() == 4);
        CHECK(loaded.objects[0].parts[0].material.shading.diffuse == raster::Material{}.diffuse);
        CHECK(loaded.objects[1].parts[0].material.shading.diffuse == glm::vec3(1, 0, 0));
        CHECK(loaded.objects[1].parts[0].mesh->triangle_count() == 2);
        check_input_error([&] { raster::parse_scene(with_format("1"), folder.path / "scene.json"); },
                          (folder.path / "scene.json").string(), "objects[0].material", "missing");
        const std::string format1 = scene_text("1", R"({"mesh": "square.PLY", "material": "red"})");
        check_input_error([&] { raster::parse_scene(format1, folder.path / "scene.json"); },
                          (folder.path / "scene.json").string(), "objects[0].mesh",
                          "expected \"format\": 2 for a PLY, STL or glTF mesh file");
    }

    TEST_CASE("a scene object draws each part with its own material and transform") {
        // Two unlit squares side by side, red and green by emission: one
        // object, one draw per part.
        raster::Scene scene;
        scene.image = {16, 8, glm::vec3(0.0f)};
        scene.camera = {.eye = {0, 0, 4}, .target = {0, 0, 0}, .fov_y_deg = 40};
        const auto square = raster::share_mesh(raster::make_plane(1.5f, 1));
        const glm::mat4 face_camera = glm::mat4(1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1);  // +Y to +Z
        raster::SurfaceMaterial red, green;
        red.shading = {.ambient = {}, .diffuse = {}, .emission = {1, 0, 0}};
        green.shading = {.ambient = {}, .diffuse = {}, .emission = {0, 1, 0}};
        glm::mat4 left = face_camera, right = face_camera;
        left[3] = {-0.8f, 0, 0, 1};
        right[3] = {0.8f, 0, 0, 1};
        scene.objects.push_back({{{square, red, left}, {square, green, right}}, "", glm::mat4(1.0f)});
        raster::Renderer renderer(16, 8);
        raster::draw_scene(renderer, scene);
        CHECK(renderer.stats().triangles_in == 4);
        CHECK(renderer.framebuffer().pixel(4, 4) == 0xff0000ffu);
        CHECK(renderer.framebuffer().pixel(11, 4) == 0xff00ff00u);

        scene.objects[0].parts[1].mesh = nullptr;
        raster::Renderer again(16, 8);
        CHECK_THROWS_WITH_AS(raster::draw_scene(again, scene), "draw_scene: objects[0].parts[1] has no mesh",
                             raster::Error);
    }

    TEST_CASE("merge_parts applies each part's transform to positions and normals") {
        raster::Model model;
        const auto square = raster::share_mesh(raster::make_plane(2.0f, 1));
        glm::mat4 moved(1.0f);
        moved[3] = {10, 0, 0, 1};
        const glm::mat4 upside_down = glm::mat4(1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1);
        model.parts.push_back({square, {}, moved});
        model.parts.push_back({square, {}, upside_down});
        const Mesh merged = raster::merge_parts(model);
        REQUIRE(merged.positions.size() == 8);
        CHECK(merged.triangle_count() == 4);
        CHECK(model.triangle_count() == 4);
        CHECK(merged.positions[0] == square->positions[0] + glm::vec3(10, 0, 0));
        CHECK(merged.normals[0] == glm::vec3(0, 1, 0));
        CHECK(merged.normals[4] == glm::vec3(0, -1, 0));
        CHECK(merged.indices[6] == square->indices[0] + 4);
    }
}

TEST_SUITE("mesh files") {
    TEST_CASE("sample models: every file in demos/models/samples reads with what its README says") {
        const std::filesystem::path samples = std::filesystem::path(RASTER_SOURCE_DIR) / "demos/models/samples";
        const raster::Model cube = raster::load_model(samples / "checker_cube.gltf");
        REQUIRE(cube.parts.size() == 1);
        CHECK(cube.parts[0].mesh->triangle_count() == 12);
        REQUIRE(cube.parts[0].material.diffuse_map);
        CHECK(cube.parts[0].material.diffuse_map->levels.size() == 7);  // 64 x 64 down to 1 x 1

        const raster::Model rings = raster::load_model(samples / "rings.glb");
        REQUIRE(rings.parts.size() == 3);
        CHECK(rings.parts[0].mesh == rings.parts[1].mesh);
        CHECK(rings.parts[0].material.diffuse_map->wrap_t == raster::TextureWrap::mirror);
        CHECK(rings.parts[2].material.alpha_mode == raster::AlphaMode::blend);
        CHECK(rings.parts[2].material.double_sided);
        CHECK(rings.parts[2].mesh->colors.size() == rings.parts[2].mesh->positions.size());

        const raster::Model crate = raster::load_model(samples / "crate.obj");
        REQUIRE(crate.parts.size() == 2);
        CHECK(crate.parts[0].material.name == "wood");
        REQUIRE(crate.parts[0].material.diffuse_map);
        CHECK(crate.parts[0].material.diffuse_map->levels[0].width == 64);
        CHECK(crate.parts[0].mesh->uvs.size() == 24);
        CHECK(crate.parts[1].material.shading.shininess == 60.0f);
        CHECK(crate.parts[1].mesh->colors.size() == 24);

        const raster::Model sphere = raster::load_model(samples / "rainbow_sphere.ply");
        REQUIRE(sphere.parts.size() == 1);
        CHECK(sphere.parts[0].mesh->colors.size() == 2 + 15 * 32);               // the poles, then 15 rings
        CHECK(sphere.parts[0].mesh->triangle_count() == 32 + 2 * 14 * 32 + 32);  // two fans, 14 bands of quads

        const raster::Model pyramid = raster::load_model(samples / "stepped_pyramid.stl");
        CHECK(pyramid.parts[0].mesh->triangle_count() == 36);
    }
}
