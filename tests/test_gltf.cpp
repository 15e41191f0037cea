// The glTF 2.0 reader (mesh_io.hpp) and textures: files built here byte by
// byte (JSON with data-URI, .bin and GLB buffers), every feature the reader
// takes and every refusal at its JSON pointer with what was expected.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "input_error.hpp"
#include "raster/mesh_io.hpp"
#include "raster/scene.hpp"
#include "temporary_folder.hpp"

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

using nlohmann::json;

namespace {

std::string base64(const std::string& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::uint32_t a = std::uint8_t(bytes[i]);
        const std::uint32_t b = i + 1 < bytes.size() ? std::uint8_t(bytes[i + 1]) : 0;
        const std::uint32_t c = i + 2 < bytes.size() ? std::uint8_t(bytes[i + 2]) : 0;
        const std::uint32_t n = a << 16 | b << 8 | c;
        out += digits[n >> 18 & 63];
        out += digits[n >> 12 & 63];
        out += i + 1 < bytes.size() ? digits[n >> 6 & 63] : '=';
        out += i + 2 < bytes.size() ? digits[n & 63] : '=';
    }
    return out;
}

template <class T>
std::string bytes_of(const std::vector<T>& values) {
    return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

std::string png_of(int width, int height, const std::vector<std::uint8_t>& rgba) {
    std::string out;
    stbi_write_png_to_func(
        [](void* context, void* data, int size) {
            static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
        },
        &out, width, height, 4, rgba.data(), width * 4);
    return out;
}

// A glTF document with one buffer, built up view by view.
struct Gltf {
    json doc = {{"asset", {{"version", "2.0"}}}};
    std::string bin;

    int view(const std::string& bytes, int stride = 0) {
        while (bin.size() % 4 != 0) bin += '\0';
        json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
        if (stride != 0) v["byteStride"] = stride;
        bin += bytes;
        doc["bufferViews"].push_back(v);
        return int(doc["bufferViews"].size() - 1);
    }
    int accessor(int view_index, int component_type, const char* type, std::size_t count, bool normalized = false) {
        json a = {{"bufferView", view_index}, {"componentType", component_type}, {"type", type}, {"count", count}};
        if (normalized) a["normalized"] = true;
        doc["accessors"].push_back(a);
        return int(doc["accessors"].size() - 1);
    }
    template <class T>
    int data(const std::vector<T>& values, int component_type, const char* type, std::size_t count,
             bool normalized = false) {
        return accessor(view(bytes_of(values)), component_type, type, count, normalized);
    }

    json with_buffer(const json& buffer) const {
        json d = doc;
        d["buffers"] = json::array({buffer});
        d["buffers"][0]["byteLength"] = bin.size();
        return d;
    }
    std::string embedded() const {
        return with_buffer({{"uri", "data:application/octet-stream;base64," + base64(bin)}}).dump();
    }
    std::string external(const std::string& uri) const { return with_buffer({{"uri", uri}}).dump(); }
    std::string glb() const {
        std::string text = with_buffer(json::object()).dump();
        while (text.size() % 4 != 0) text += ' ';
        std::string body = bin;
        while (body.size() % 4 != 0) body += '\0';
        std::string out = "glTF";
        const auto word = [&](std::uint32_t w) { out.append(reinterpret_cast<const char*>(&w), 4); };
        word(2);
        word(std::uint32_t(12 + 8 + text.size() + 8 + body.size()));
        word(std::uint32_t(text.size()));
        word(0x4E4F534Au);
        out += text;
        word(std::uint32_t(body.size()));
        word(0x004E4942u);
        out += body;
        return out;
    }
};

constexpr int u8 = 5121, u16 = 5123, u32 = 5125, f32 = 5126, i8 = 5120, i16 = 5122;

// A unit square in z = 0 facing +Z: 4 vertices, 2 triangles (u16 indices),
// normals, texture coordinates and RGBA u8 colors, one material.
Gltf square() {
    Gltf g;
    const int position = g.data(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, f32, "VEC3", 4);
    const int normal = g.data(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, f32, "VEC3", 4);
    const int uv = g.data(std::vector<float>{0, 1, 1, 1, 1, 0, 0, 0}, f32, "VEC2", 4);
    const int color = g.data(std::vector<std::uint8_t>{255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 51, 255, 255, 255, 0},
                             u8, "VEC4", 4, true);
    const int index = g.data(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 3}, u16, "SCALAR", 6);
    g.doc["meshes"] = json::array(
        {{{"primitives",
           json::array(
               {{{"attributes", {{"POSITION", position}, {"NORMAL", normal}, {"TEXCOORD_0", uv}, {"COLOR_0", color}}},
                 {"indices", index},
                 {"material", 0}}})}}});
    g.doc["materials"] = json::array(
        {{{"name", "paint"},
          {"pbrMetallicRoughness",
           {{"baseColorFactor", {0.5, 0.25, 1.0, 0.75}}, {"metallicFactor", 0.5}, {"roughnessFactor", 0.5}}},
          {"emissiveFactor", {0.1, 0.2, 0.3}},
          {"alphaMode", "MASK"},
          {"alphaCutoff", 0.25},
          {"doubleSided", true}}});
    g.doc["nodes"] = json::array({{{"mesh", 0}}});
    g.doc["scenes"] = json::array({{{"nodes", {0}}}});
    g.doc["scene"] = 0;
    return g;
}

void check_square(const raster::Model& model) {
    REQUIRE(model.parts.size() == 1);
    CHECK(model.has_materials);
    const raster::MeshView& mesh = *model.parts[0].mesh;
    REQUIRE(mesh.positions.size() == 4);
    CHECK(mesh.positions[2] == glm::vec3(1, 1, 0));
    CHECK(mesh.normals[3] == glm::vec3(0, 0, 1));
    CHECK(std::ranges::equal(mesh.indices, std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
    // v flipped to OpenGL's origin.
    CHECK(mesh.uvs[0] == glm::vec2(0, 0));
    CHECK(mesh.uvs[2] == glm::vec2(1, 1));
    CHECK(mesh.colors[0] == glm::vec4(1, 0, 0, 1));
    CHECK(mesh.colors[2].w == doctest::Approx(0.2));
    const raster::SurfaceMaterial& m = model.parts[0].material;
    CHECK(m.name == "paint");
    CHECK(m.shading.diffuse.x == doctest::Approx(0.25));  // 0.5 (1 - 0.5)
    CHECK(m.shading.ambient == m.shading.diffuse);
    CHECK(m.shading.specular.z == doctest::Approx(0.02 + 0.5));  // 0.04 (1 - m) + base m
    CHECK(m.shading.shininess == doctest::Approx(2.0 / 0.0625 - 2.0));
    CHECK(m.shading.emission.y == doctest::Approx(0.2));
    CHECK(m.alpha == doctest::Approx(0.75));
    CHECK(m.alpha_mode == raster::AlphaMode::mask);
    CHECK(m.alpha_cutoff == doctest::Approx(0.25));
    CHECK(m.double_sided);
    CHECK(!m.diffuse_map);
}

template <class Edit>
std::string edited(Gltf g, Edit edit) {
    edit(g.doc);
    return g.embedded();
}

void check_gltf_error(const std::string& text, const std::string& place, const std::string& expected) {
    check_input_error([&] { raster::parse_gltf(text, "m.gltf"); }, "m.gltf", place, expected);
}

}  // namespace

TEST_SUITE("gltf") {
    TEST_CASE("gltf: a square from a data URI, a .bin file and a GLB gives the same model") {
        const Gltf g = square();
        check_square(raster::parse_gltf(g.embedded(), "m.gltf"));
        check_square(raster::parse_gltf(g.glb(), "m.glb"));
        raster::test::TemporaryFolder folder;
        std::ofstream(folder.path / "square.bin", std::ios::binary) << g.bin;
        std::ofstream(folder.path / "square.gltf", std::ios::binary) << g.external("square.bin");
        check_square(raster::load_gltf(folder.path / "square.gltf"));
        std::ofstream(folder.path / "square.glb", std::ios::binary) << g.glb();
        check_square(raster::load_model(folder.path / "square.glb"));
        // The merged mesh for tools that want geometry only.
        CHECK(raster::load_mesh_file(folder.path / "square.gltf").triangle_count() == 2);
    }

    TEST_CASE("gltf: primitives without indices, strips and fans, and every component type") {
        Gltf g;
        const int position = g.data(std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, f32, "VEC3", 4);
        const int uv8 = g.data(std::vector<std::uint8_t>{0, 255, 255, 255, 255, 0, 0, 0}, u8, "VEC2", 4, true);
        const int uv16 =
            g.data(std::vector<std::uint16_t>{0, 65535, 65535, 65535, 65535, 0, 0, 0}, u16, "VEC2", 4, true);
        const int color16 =
            g.data(std::vector<std::uint16_t>{65535, 0, 0, 0, 65535, 0, 0, 0, 65535, 0, 0, 0}, u16, "VEC3", 4, true);
        const int colorf =
            g.data(std::vector<float>{1, 0, 0, 0.5f, 0, 1, 0, 0.5f, 0, 0, 1, 0.5f, 1, 1, 1, 0.5f}, f32, "VEC4", 4);
        const int index8 = g.data(std::vector<std::uint8_t>{0, 1, 2, 3}, u8, "SCALAR", 4);
        const int index32 = g.data(std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}, u32, "SCALAR", 6);
        const auto primitive = [&](json attributes, int indices, int mode) {
            json p = {{"attributes", attributes}, {"mode", mode}};
            if (indices >= 0) p["indices"] = indices;
            return p;
        };
        g.doc["meshes"] = json::array(
            {{{"primitives",
               json::array({
                   primitive({{"POSITION", position}, {"TEXCOORD_0", uv8}, {"COLOR_0", color16}}, -1, 6),
                   primitive({{"POSITION", position}, {"TEXCOORD_0", uv16}, {"COLOR_0", colorf}}, index8, 5),
                   primitive({{"POSITION", position}}, index32, 4),
                   primitive({{"POSITION", position}}, -1, 1),  // lines: left out
               })}}});
        g.doc["nodes"] = json::array({{{"mesh", 0}}});
        const raster::Model model = raster::parse_gltf(g.embedded(), "m.gltf");
        REQUIRE(model.parts.size() == 3);
        CHECK(!model.has_materials);
        const raster::MeshView& fan = *model.parts[0].mesh;
        CHECK(std::ranges::equal(fan.indices, std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
        CHECK(fan.uvs[1] == glm::vec2(1, 0));
        CHECK(fan.colors[1] == glm::vec4(0, 1, 0, 1));
        CHECK(fan.normals[0] == glm::vec3(0, 0, 1));  // computed, area-weighted
        const raster::MeshView& strip = *model.parts[1].mesh;
        CHECK(std::ranges::equal(strip.indices, std::vector<std::uint32_t>{0, 1, 2, 2, 1, 3}));
        CHECK(strip.uvs[2] == glm::vec2(1, 1));
        CHECK(strip.colors[3] == glm::vec4(1, 1, 1, 0.5f));
        CHECK(std::ranges::equal(model.parts[2].mesh->indices, std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
        CHECK(model.parts[2].material.shading.diffuse == raster::Material{}.diffuse);

        // Signed normalized components map to max(c / max, -1).
        Gltf s;
        const int p = s.data(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}, f32, "VEC3", 3);
        const int c8 = s.data(std::vector<std::int8_t>{-128, 127, 0, 0, 0, 0, 0, 0, 0}, i8, "VEC3", 3, true);
        s.doc["meshes"] =
            json::array({{{"primitives", json::array({{{"attributes", {{"POSITION", p}, {"COLOR_0", c8}}}}})}}});
        s.doc["nodes"] = json::array({{{"mesh", 0}}});
        check_gltf_error(
            s.embedded(), "/accessors/1/componentType",
            "expected FLOAT (5126), UNSIGNED_BYTE (5121), UNSIGNED_SHORT (5123) for COLOR_0, got BYTE (5120)");
        (void)i16;
    }

    TEST_CASE("gltf: the node hierarchy's transforms, shared meshes and the default scene") {
        Gltf g = square();
        g.doc["nodes"] = json::array({
            {{"translation", {10, 0, 0}}, {"children", {1, 2}}},
            {{"mesh", 0}, {"scale", {2, 2, 2}}, {"rotation", {0, 0, 0.7071068, 0.7071068}}},
            {{"mesh", 0}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 5, 0, 1}}},
            {{"mesh", 0}},  // not in the default scene
        });
        g.doc["scenes"] = json::array({{{"nodes", {3}}}, {{"nodes", {0}}}});
        g.doc["scene"] = 1;
        const raster::Model model = raster::parse_gltf(g.embedded(), "m.gltf");
        REQUIRE(model.parts.size() == 2);
        CHECK(model.parts[0].mesh == model.parts[1].mesh);  // one mesh, two nodes
        const glm::vec4 x = model.parts[0].transform * glm::vec4(1, 0, 0, 1);
        CHECK(x.x == doctest::Approx(10));
        CHECK(x.y == doctest::Approx(2));  // scaled by 2, turned 90 degrees about z
        const glm::vec4 origin = model.parts[1].transform * glm::vec4(0, 0, 0, 1);
        CHECK(origin == glm::vec4(10, 5, 0, 1));
        // Without scenes, every root node is drawn.
        g.doc.erase("scenes");
        g.doc.erase("scene");
        CHECK(raster::parse_gltf(g.embedded(), "m.gltf").parts.size() == 3);
    }

    TEST_CASE("gltf: nodes that form a cycle, or share a child, are refused") {
        Gltf g = square();
        g.doc["nodes"] = json::array({{{"children", {1}}}, {{"mesh", 0}, {"children", {0}}}});
        g.doc["scenes"] = json::array({{{"nodes", {0}}}});
        check_gltf_error(g.embedded(), "/nodes/1/children/0",
                         "expected the nodes to form trees (no cycle, one parent each), got node 0 a second time");
        g.doc["nodes"] = json::array({{{"children", {1}}}, {{"children", {1}}}});
        check_gltf_error(g.embedded(), "/nodes/1/children/0", "got node 1 a second time");
        g.doc["nodes"] = json::array({{{"children", {7}}}});
        check_gltf_error(g.embedded(), "/nodes/0/children/0", "expected a node index from 0 to 0, got 7");
        // A long chain is walked without recursion.
        json chain = json::array();
        for (int i = 0; i < 5000; ++i) chain.push_back({{"children", {i + 1}}});
        chain.push_back({{"mesh", 0}});
        g.doc["nodes"] = chain;
        CHECK(raster::parse_gltf(g.embedded(), "m.gltf").parts.size() == 1);
    }

    TEST_CASE("gltf: indices and accessors out of range are refused at their place") {
        const Gltf g = square();
        Gltf bad_index = square();
        bad_index.doc["accessors"][4]["bufferView"] =
            bad_index.view(bytes_of(std::vector<std::uint16_t>{0, 1, 2, 0, 2, 7}));
        check_gltf_error(bad_index.embedded(), "/accessors/4",
                         "expected indices < 4 (POSITION's count), got 7 at element 5");
        check_gltf_error(edited(g, [](json& d) { d["accessors"][0]["count"] = 5; }), "/accessors/0",
                         "expected its 5 elements within bufferView 0's 48 bytes, got 60 bytes needed");
        check_gltf_error(edited(g, [](json& d) { d["accessors"][0]["byteOffset"] = 4; }), "/accessors/0",
                         "within bufferView 0's 48 bytes");
        check_gltf_error(edited(g, [](json& d) { d["bufferViews"][0]["byteLength"] = 100000; }), "/bufferViews/0",
                         "expected byteOffset + byteLength within buffer 0's");
        check_gltf_error(edited(g, [](json& d) { d["bufferViews"][0]["buffer"] = 3; }), "/bufferViews/0/buffer",
                         "expected an index from 0 to 0, got 3");
        check_gltf_error(edited(g, [](json& d) { d["bufferViews"][1]["byteStride"] = 8; }), "/bufferViews/1/byteStride",
                         "expected from 12 (the element's size) to 252, got 8");
        check_gltf_error(edited(g, [](json& d) { d["meshes"][0]["primitives"][0]["indices"] = 42; }),
                         "/meshes/0/primitives/0/indices", "expected an index from 0 to 4, got 42");
        check_gltf_error(edited(g, [](json& d) { d["meshes"][0]["primitives"][0]["attributes"].erase("POSITION"); }),
                         "/meshes/0/primitives/0/attributes", "expected a POSITION attribute");
        check_gltf_error(edited(g, [](json& d) { d["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 2; }),
                         "/accessors/2/type", "expected VEC3 for NORMAL");
        check_gltf_error(edited(g, [](json& d) { d["accessors"][3]["normalized"] = false; }), "/accessors/3/normalized",
                         "expected true for integer components of COLOR_0");
        check_gltf_error(edited(g, [](json& d) { d["accessors"][0]["componentType"] = 5123; }),
                         "/accessors/0/componentType", "expected FLOAT (5126) for POSITION, got UNSIGNED_SHORT (5123)");
        check_gltf_error(edited(g, [](json& d) { d["accessors"][1]["count"] = 3; }),
                         "/meshes/0/primitives/0/attributes/NORMAL", "expected 4 elements (as POSITION), got 3");
        check_gltf_error(edited(g, [](json& d) { d["accessors"][4]["count"] = 5; }), "/meshes/0/primitives/0",
                         "expected a multiple of 3 vertices for TRIANGLES, got 5");
        check_gltf_error(edited(g,
                                [](json& d) {
                                    d["accessors"][0]["sparse"] = {
                                        {"count", 1},
                                        {"indices", {{"bufferView", 0}, {"componentType", 5123}}},
                                        {"values", {{"bufferView", 0}}}};
                                }),
                         "/accessors/0/sparse", "sparse accessors are not read");
        check_gltf_error(edited(g, [](json& d) { d["nodes"][0]["mesh"] = 9; }), "/nodes/0/mesh",
                         "expected a mesh index from 0 to 0, got 9");
        check_gltf_error(edited(g, [](json& d) { d["meshes"][0]["primitives"][0]["material"] = 9; }),
                         "/meshes/0/primitives/0/material", "expected a material index from 0 to 0, got 9");
        check_gltf_error(edited(g, [](json& d) { d["materials"][0]["alphaMode"] = "CLEAR"; }), "/materials/0/alphaMode",
                         "expected \"OPAQUE\", \"MASK\" or \"BLEND\", got \"CLEAR\"");
        check_gltf_error(edited(g,
                                [](json& d) {
                                    d["nodes"][0]["rotation"] = {0, 0, 0, 0};
                                }),
                         "/nodes/0/rotation", "expected a non-zero quaternion");
        check_gltf_error(edited(g, [](json& d) { d["scene"] = 4; }), "/scene",
                         "expected a scene index from 0 to 0, got 4");
        check_gltf_error(edited(g, [](json& d) { d["asset"]["version"] = "1.0"; }), "/asset/version",
                         "expected \"2.0\"");
        check_gltf_error(edited(g, [](json& d) { d["extensionsRequired"] = {"KHR_draco_mesh_compression"}; }),
                         "/extensionsRequired/0",
                         "expected no required extension (none is read), got \"KHR_draco_mesh_compression\"");
        check_gltf_error(edited(g, [](json& d) { d["nodes"][0].erase("mesh"); }), "top level",
                         "expected at least one triangle primitive");
        std::vector<float> infinite{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
        infinite[4] = INFINITY;
        Gltf inf = square();
        inf.doc["accessors"][0]["bufferView"] = inf.view(bytes_of(infinite));
        check_gltf_error(inf.embedded(), "/accessors/0", "expected finite numbers, got a non-finite one in element 1");
    }

    TEST_CASE("gltf: limits of LoadOptions and of the JSON's nesting") {
        const Gltf g = square();
        raster::LoadOptions options;
        options.max_vertices = 3;
        check_input_error([&] { raster::parse_gltf(g.embedded(), "m.gltf", options); }, "m.gltf", "/accessors/0/count",
                          "expected from 1 to 3 elements, got 4");
        options = {};
        options.max_triangles = 1;
        check_input_error([&] { raster::parse_gltf(g.embedded(), "m.gltf", options); }, "m.gltf", "/accessors/4/count",
                          "expected from 1 to 3 elements, got 6");
        std::string deep = g.embedded();
        deep.insert(deep.size() - 1, ", \"extras\": " + std::string(100, '[') + std::string(100, ']'));
        check_gltf_error(deep, "top level", "expected JSON nested at most 64 levels, got more");
        check_gltf_error("{\"asset\": ", "byte 11", "expected glTF JSON");
        // Fuzz finding (fuzz/corpus/gltf/number-overflow.gltf): nlohmann
        // reports a number past double's range as out_of_range, which
        // escaped as an exception other than InputError.
        check_gltf_error("{\"asset\": {\"version\": \"2.0\"}, \"nodes\": 5122e3333333333333}", "top level",
                         "number overflow parsing '5122e3333333333333'");
        raster::test::TemporaryFolder folder;
        std::ofstream(folder.path / "big.gltf", std::ios::binary) << g.embedded();
        options = {};
        options.max_file_bytes = 100;
        check_input_error([&] { raster::load_gltf(folder.path / "big.gltf", options); },
                          (folder.path / "big.gltf").string(), "open", "expected a file of at most 100 bytes");
    }

    TEST_CASE("gltf: truncated and malformed GLB files are refused at their byte") {
        const std::string glb = square().glb();
        check_gltf_error(glb.substr(0, 12), "byte 0", "expected a GLB header and a JSON chunk");
        check_gltf_error(glb.substr(0, glb.size() - 4), "byte 8", "expected the GLB length to be the file's size");
        std::string version = glb;
        version[4] = 1;
        check_gltf_error(version, "byte 4", "expected GLB version 2, got 1");
        std::string long_json = glb;
        long_json[13] = 0x7f;
        check_gltf_error(long_json, "byte 12", "expected a JSON chunk length from 1 to");
        std::string long_bin = glb;
        const std::uint32_t json_length = std::uint32_t(std::uint8_t(glb[12])) | std::uint32_t(std::uint8_t(glb[13]))
                                                                                     << 8;
        long_bin[20 + json_length + 2] = 0x7f;
        check_gltf_error(long_bin, "byte " + std::to_string(20 + json_length), "expected a chunk length of at most");
    }

    TEST_CASE("gltf: buffers and images outside the model's folder, missing or broken, are refused") {
        const Gltf g = square();
        raster::test::TemporaryFolder folder;
        const std::string file = (folder.path / "m.gltf").string();
        const auto check_file = [&](const std::string& text, const std::string& place, const std::string& expected) {
            std::ofstream(file, std::ios::binary) << text;
            check_input_error([&] { raster::load_gltf(file); }, file, place, expected);
        };
        check_file(g.external("/etc/hostname"), "/buffers",
                   "expected a relative file URI (or a data: URI), got \"/etc/hostname\"");
        check_file(g.external("https://example.com/a.bin"), "/buffers", "expected a relative file URI");
        check_file(g.external("missing.bin"), "top level", "missing.bin");
        // An image that is missing, or not an image.
        Gltf textured = square();
        textured.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
        textured.doc["textures"] = json::array({{{"source", 0}}});
        textured.doc["images"] = json::array({{{"uri", "missing.png"}}});
        check_file(textured.embedded(), "/images/0/uri", "expected an image file");
        std::ofstream(folder.path / "text.png") << "not a picture";
        textured.doc["images"][0]["uri"] = "text.png";
        check_input_error(
            [&] {
                std::ofstream(file, std::ios::binary) << textured.embedded();
                raster::load_gltf(file);
            },
            (folder.path / "text.png").string(), "image", "expected a PNG or JPEG image");
        textured.doc["images"][0]["uri"] = "../outside.png";
        std::ofstream(file, std::ios::binary) << textured.embedded();
        check_input_error([&] { raster::load_gltf(file); }, file, "/images/0/uri", "expected an image file");
        textured.doc["images"][0]["uri"] = "file:///etc/passwd";
        check_file(textured.embedded(), "/images/0/uri", "expected a relative file URI");
        textured.doc["textures"][0]["source"] = 3;
        check_file(textured.embedded(), "/textures/0/source", "expected an image index from 0 to 0, got 3");
        textured.doc["textures"][0]["source"] = 0;
        textured.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = 1;
        check_file(textured.embedded(), "/materials/0/pbrMetallicRoughness/baseColorTexture/texCoord", "expected 0");
    }

    TEST_CASE("gltf: textures from a bufferView, a data URI and a file, with their samplers") {
        // 2 x 2 RGBA: top row red, green; bottom row blue, white (alpha 128).
        const std::vector<std::uint8_t> rgba{255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 128};
        const std::string png = png_of(2, 2, rgba);
        Gltf g = square();
        const int image_view = g.view(png);
        g.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
        g.doc["materials"][0]["emissiveTexture"] = {{"index", 1}};
        g.doc["textures"] = json::array({{{"source", 0}, {"sampler", 0}}, {{"source", 1}}});
        g.doc["images"] = json::array({{{"bufferView", image_view}, {"mimeType", "image/png"}},
                                       {{"uri", "data:image/png;base64," + base64(png)}}});
        g.doc["samplers"] = json::array({{{"minFilter", 9729}, {"wrapS", 33071}, {"wrapT", 33648}}});
        for (const std::string& bytes : {g.embedded(), g.glb()}) {
            const raster::Model model = raster::parse_gltf(bytes, "m.gltf");
            const raster::SurfaceMaterial& m = model.parts[0].material;
            REQUIRE(m.diffuse_map);
            const raster::Texture& t = *m.diffuse_map;
            CHECK(t.filter == raster::TextureFilter::bilinear);
            CHECK(t.wrap_s == raster::TextureWrap::clamp);
            CHECK(t.wrap_t == raster::TextureWrap::mirror);
            CHECK(t.srgb);
            REQUIRE(t.levels.size() == 1);  // no mipmaps without trilinear
            // Rows from the bottom: texel (0, 0) is the image's bottom-left, blue.
            CHECK(t.levels[0].texels[0] == glm::vec4(0, 0, 1, 1));
            CHECK(t.levels[0].texels[2] == glm::vec4(1, 0, 0, 1));
            CHECK(t.levels[0].texels[1].w == doctest::Approx(128.0 / 255.0));
            REQUIRE(m.emission_map);
            CHECK(m.emission_map->filter == raster::TextureFilter::trilinear);
            CHECK(m.emission_map->levels.size() == 2);
            CHECK(m.emission_map->source == "m.gltf: /images/1");
        }
        g.doc["samplers"][0]["wrapS"] = 1;
        check_gltf_error(g.embedded(), "/samplers/0/wrapS", "expected 33071, 33648 or 10497, got 1");
        g.doc["samplers"][0]["wrapS"] = 10497;
        g.doc["images"][1]["uri"] = "data:image/png;base64," + base64("GIF89a");
        check_gltf_error(g.embedded(), "/images/1", "expected a PNG or JPEG image");
    }
}

TEST_SUITE("textures") {
    TEST_CASE("make_texture decodes sRGB, flips rows and builds the mipmap chain in linear space") {
        // 3 x 3, sRGB 188 (linear ~0.5) everywhere except the top-right texel.
        std::vector<std::uint8_t> rgba(36, 188);
        for (std::size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;
        rgba[8] = 0;  // top row, texel 2: red 0
        const raster::Texture t = raster::make_texture(3, 3, rgba, true);
        REQUIRE(t.levels.size() == 2);           // 3 x 3, 1 x 1
        CHECK(t.levels[0].texels[8].x == 0.0f);  // the top row is OpenGL's row 2
        CHECK(t.levels[0].texels[0].x == doctest::Approx(0.5029).epsilon(0.001));
        CHECK(t.levels[1].width == 1);
        // The 2 x 2 box of texels (0..1, 0..1): the odd last row and column are dropped.
        CHECK(t.levels[1].texels[0].x == doctest::Approx(t.levels[0].texels[0].x));
        const raster::Texture linear = raster::make_texture(3, 3, rgba, false, raster::TextureFilter::nearest);
        CHECK(linear.levels.size() == 1);
        CHECK(linear.levels[0].texels[0].x == doctest::Approx(188.0 / 255.0));
        // 4 x 2: level 1 is 2 x 1, the mean of each 2 x 2 block; level 2 is 1 x 1.
        std::vector<std::uint8_t> strip(32, 0);
        for (std::size_t i = 0; i < 8; ++i) strip[4 * i] = i % 4 < 2 ? 255 : 0, strip[4 * i + 3] = 255;
        const raster::Texture halves = raster::make_texture(4, 2, strip, false);
        REQUIRE(halves.levels.size() == 3);
        CHECK(halves.levels[1].texels[0].x == 1.0f);
        CHECK(halves.levels[1].texels[1].x == 0.0f);
        CHECK(halves.levels[2].texels[0].x == 0.5f);
        CHECK_THROWS_WITH_AS(raster::make_texture(0, 3, {}, true), doctest::Contains("expected sides from 1 to 8192"),
                             raster::Error);
        CHECK_THROWS_WITH_AS(raster::make_texture(3, 3, strip, true), doctest::Contains("expected 36 bytes"),
                             raster::Error);
    }

    TEST_CASE("load_texture reads PNG and JPEG files and refuses other files") {
        raster::test::TemporaryFolder folder;
        std::vector<std::uint8_t> rgba(4 * 8 * 8, 200);
        std::ofstream(folder.path / "a.png", std::ios::binary) << png_of(8, 8, rgba);
        std::string jpeg;
        stbi_write_jpg_to_func(
            [](void* context, void* data, int size) {
                static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
            },
            &jpeg, 8, 8, 4, rgba.data(), 95);
        std::ofstream(folder.path / "a.jpg", std::ios::binary) << jpeg;
        const raster::Texture png = raster::load_texture(folder.path / "a.png", false);
        CHECK(png.levels.size() == 4);
        CHECK(png.levels[3].texels[0].x == doctest::Approx(200.0 / 255.0));
        CHECK(png.source == (folder.path / "a.png").string());
        const raster::Texture jpg = raster::load_texture(folder.path / "a.jpg", false, raster::TextureFilter::nearest);
        CHECK(jpg.levels[0].texels[9].y == doctest::Approx(200.0 / 255.0).epsilon(0.02));
        std::ofstream(folder.path / "b.png") << "\x89PNG\r\n\x1a\n trailing nonsense";
        check_input_error([&] { raster::load_texture(folder.path / "b.png", true); }, (folder.path / "b.png").string(),
                          "image", "expected a PNG or JPEG image");
        check_input_error([&] { raster::load_texture(folder.path / "none.png", true); },
                          (folder.path / "none.png").string(), "open", "cannot read file");
        // Fuzz finding (fuzz/corpus/obj_mtl/png-chunk-past-end.txt): an IDAT
        // chunk claiming ~2 GB made stb_image allocate that much before it
        // saw the end of the file; such a chunk is refused first.
        std::string huge_chunk = png_of(2, 2, std::vector<std::uint8_t>(16, 9));
        const std::size_t idat = huge_chunk.find("IDAT") - 4;
        huge_chunk.replace(idat, 4, "\x76\x6e\x20\x13");
        std::ofstream(folder.path / "c.png", std::ios::binary) << huge_chunk;
        check_input_error([&] { raster::load_texture(folder.path / "c.png", true); }, (folder.path / "c.png").string(),
                          "image", "got a PNG chunk of 1986928659 bytes at byte 33, past the end of the");
        // Fuzz finding (fuzz/corpus/obj_mtl/png-empty-idat.txt): an empty
        // IDAT chunk first made stb_image memcpy to a null pointer (UBSan);
        // empty IDAT chunks are dropped, and the image still decodes.
        std::string empty_idat = png_of(8, 8, rgba);
        const std::size_t first_idat = empty_idat.find("IDAT") - 4;
        const std::string empty_chunk("\0\0\0\0IDAT\x35\xaf\x06\x1e", 12);  // CRC-32 of "IDAT"
        empty_idat.insert(first_idat, empty_chunk);
        std::ofstream(folder.path / "d.png", std::ios::binary) << empty_idat;
        CHECK(raster::load_texture(folder.path / "d.png", false).levels[0].texels[5].x ==
              doctest::Approx(200.0 / 255.0));
        // Fuzz finding (fuzz/corpus/obj_mtl/png-cut-in-empty-idat.txt): the
        // same empty IDAT as the file's last, cut short, 9 bytes of it.
        const std::string cut = png_of(2, 2, std::vector<std::uint8_t>(16, 9)).substr(0, 33) + empty_chunk.substr(0, 9);
        std::ofstream(folder.path / "e.png", std::ios::binary) << cut;
        check_input_error([&] { raster::load_texture(folder.path / "e.png", true); }, (folder.path / "e.png").string(),
                          "image", "got a PNG whose chunks end at byte 33 of 42 without an IEND chunk");
    }

    TEST_CASE("gltf: scenes take a glTF file's materials unless the object names one") {
        raster::test::TemporaryFolder folder;
        std::ofstream(folder.path / "sq.glb", std::ios::binary) << square().glb();
        const std::string scene = R"({"format": 2, "image": {"width": 8, "height": 8},
            "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]},
            "materials": {"red": {"diffuse": [1, 0, 0]}},
            "objects": [{"mesh": "sq.glb"}, {"mesh": "sq.glb", "material": "red"}]})";
        const raster::Scene loaded = raster::parse_scene(scene, folder.path / "scene.json");
        REQUIRE(loaded.objects.size() == 2);
        CHECK(loaded.objects[0].parts[0].material.alpha_mode == raster::AlphaMode::mask);
        CHECK(loaded.objects[0].material_name.empty());
        CHECK(loaded.objects[1].parts[0].material.shading.diffuse == glm::vec3(1, 0, 0));
        CHECK(loaded.objects[1].parts[0].material.alpha_mode == raster::AlphaMode::opaque);
        CHECK(loaded.objects[1].parts.size() == 1);  // the geometry only, merged
        std::ofstream(folder.path / "bad.gltf") << "{}";
        const std::string bad = R"({"format": 2, "image": {"width": 8, "height": 8},
            "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]}, "objects": [{"mesh": "bad.gltf"}]})";
        check_input_error([&] { raster::parse_scene(bad, folder.path / "scene.json"); },
                          (folder.path / "bad.gltf").string(), "/asset/version", "expected \"2.0\"");
    }
}
