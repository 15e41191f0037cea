// OBJ files with their MTL materials, textures, texture coordinates and
// vertex colors (raster::load_obj_model): parts per usemtl, the MTL records
// the scene format maps, and every refusal at its file and line.
#include <doctest/doctest.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "input_error.hpp"
#include "raster/mesh_io.hpp"
#include "raster/scene.hpp"
#include "temporary_folder.hpp"

namespace {

// A 1 x 1 RGBA PNG (stored, uncompressed): sRGB (188, 188, 188), alpha 255.
const unsigned char png_bytes[] = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00, 0x00,
    0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x06, 0x00, 0x00, 0x00, 0x1f, 0x15, 0xc4, 0x89, 0x00, 0x00, 0x00, 0x10, 0x49,
    0x44, 0x41, 0x54, 0x78, 0x01, 0x01, 0x05, 0x00, 0xfa, 0xff, 0x00, 0xbc, 0xbc, 0xbc, 0xff, 0x07, 0xa0, 0x03, 0x34,
    0x9a, 0x62, 0x57, 0x54, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
const std::string one_texel_png(reinterpret_cast<const char*>(png_bytes), sizeof png_bytes);

struct ObjFiles {
    raster::test::TemporaryFolder folder;
    std::filesystem::path obj = folder.path / "m.obj";

    void write(const std::string& name, const std::string& text) {
        std::ofstream(folder.path / name, std::ios::binary) << text;
    }
    raster::Model load(const std::string& obj_text) {
        write("m.obj", obj_text);
        return raster::load_obj_model(obj);
    }
};

const std::string two_materials = R"(newmtl red
Ka 0.1 0 0
Kd 0.9 0 0
Ks 0.5
Ns 64
Ke 0 0.1 0
newmtl glass paint
Kd 0.2 0.3 0.4
d 0.25
map_Kd -clamp on -s 1 1 1 tex ture.png
map_Ke tex ture.png
)";

const std::string quads = R"(mtllib m.mtl
v 0 0 0 1 0.5 0
v 1 0 0 0 1 0
v 1 1 0 0 0 1
v 0 1 0
v 2 0 0
v 2 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0.5 0.25
f 1 2 3
usemtl red
f 1/1 2/2 3/3 4/4
usemtl glass paint
f 2/2 5 6 3
usemtl red
f 4 3 6
)";

}  // namespace

TEST_SUITE("obj with mtl") {
    TEST_CASE("OBJ with MTL: one part per usemtl material with texture coordinates, vertex colors and maps") {
        ObjFiles files;
        files.write("m.mtl", two_materials);
        files.write("tex ture.png", one_texel_png);
        const raster::Model model = files.load(quads);
        REQUIRE(model.parts.size() == 3);  // default, red, glass paint
        CHECK(model.has_materials);
        const raster::MeshView& first = *model.parts[0].mesh;
        CHECK(first.triangle_count() == 1);
        CHECK(model.parts[0].material.shading.diffuse == raster::Material{}.diffuse);
        // The red part: the quad and the later triangle, its own vertices.
        const raster::MeshView& red = *model.parts[1].mesh;
        CHECK(red.triangle_count() == 3);
        REQUIRE(red.uvs.size() == red.positions.size());
        CHECK(red.uvs[3] == glm::vec2(0.5f, 0.25f));
        CHECK(red.uvs[4] == glm::vec2(0.0f));  // "f 4 3 6": no vt, a new vertex for 4 without one
        REQUIRE(red.colors.size() == red.positions.size());
        CHECK(red.colors[0].y == doctest::Approx(0.2140).epsilon(0.001));  // sRGB 0.5
        CHECK(red.colors[3] == glm::vec4(1.0f));                           // vertex 4 has none
        CHECK(red.normals[0] == glm::vec3(0, 0, 1));
        const raster::SurfaceMaterial& r = model.parts[1].material;
        CHECK(r.name == "red");
        CHECK(r.shading.ambient == glm::vec3(0.1f, 0, 0));
        CHECK(r.shading.diffuse == glm::vec3(0.9f, 0, 0));
        CHECK(r.shading.specular == glm::vec3(0.5f));
        CHECK(r.shading.shininess == 64.0f);
        CHECK(r.shading.emission == glm::vec3(0, 0.1f, 0));
        CHECK(r.alpha_mode == raster::AlphaMode::opaque);
        const raster::SurfaceMaterial& g = model.parts[2].material;
        CHECK(g.name == "glass paint");
        CHECK(g.alpha == 0.25f);
        CHECK(g.alpha_mode == raster::AlphaMode::blend);
        REQUIRE(g.diffuse_map);
        CHECK(g.diffuse_map->wrap_s == raster::TextureWrap::clamp);
        CHECK(g.diffuse_map->levels[0].texels[0].x == doctest::Approx(0.5029).epsilon(0.001));
        REQUIRE(g.emission_map);
        CHECK(g.emission_map->wrap_s == raster::TextureWrap::repeat);  // another texture: no -clamp
        CHECK(g.shading.emission == glm::vec3(1.0f));                  // map_Ke without Ke
        CHECK(model.parts[2].mesh->uvs[0] == glm::vec2(1, 0));

        // load_obj still reads the geometry only, all parts in one mesh.
        const raster::Mesh geometry = raster::load_obj(files.obj);
        CHECK(geometry.triangle_count() == 6);
        CHECK(geometry.uvs.empty());
        // And a format 2 scene takes the parts with their materials.
        const std::string scene = R"({"format": 2, "image": {"width": 8, "height": 8},
            "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]}, "objects": [{"mesh": "m.obj"}]})";
        const raster::Scene loaded = raster::parse_scene(scene, files.folder.path / "scene.json");
        CHECK(loaded.objects[0].parts.size() == 3);
        CHECK(loaded.objects[0].parts[2].material.alpha == 0.25f);
    }

    TEST_CASE("OBJ with MTL: Tr, shared textures and shared normals across parts") {
        ObjFiles files;
        files.write("m.mtl", "newmtl a\nTr 0.75\nmap_d t.png\nmap_Kd t.png\nnewmtl b\nd 1\nTr 0.5\nmap_Kd t.png\n");
        files.write("t.png", one_texel_png);
        const raster::Model model =
            files.load("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 1\nusemtl a\nf 1 2 3\nusemtl b\nf 1 3 4\n");
        REQUIRE(model.parts.size() == 2);
        CHECK(model.parts[0].material.alpha == 0.25f);
        CHECK(model.parts[0].material.alpha_mode == raster::AlphaMode::blend);
        REQUIRE(model.parts[0].material.alpha_map);
        CHECK(!model.parts[0].material.alpha_map->srgb);
        CHECK(model.parts[1].material.alpha == 1.0f);                                       // d wins over Tr
        CHECK(model.parts[0].material.diffuse_map == model.parts[1].material.diffuse_map);  // decoded once
        // Vertices 1 and 3 are in both parts and have the same smooth normal in each.
        CHECK(model.parts[0].mesh->normals[0] == model.parts[1].mesh->normals[0]);
        CHECK(model.parts[0].mesh->normals[2] == model.parts[1].mesh->normals[1]);
    }

    TEST_CASE("OBJ with MTL: missing and malformed files are refused at their file and line") {
        ObjFiles files;
        const std::string obj = files.obj.string();
        const std::string mtl = (files.folder.path / "m.mtl").string();
        const auto refused = [&](const std::string& obj_text, const std::string& file, const std::string& place,
                                 const std::string& expected) {
            check_input_error([&] { files.load(obj_text); }, file, place, expected);
        };
        refused("v 0 0 0\nmtllib gone.mtl\n", obj, "line 2", "expected a readable MTL file");
        refused("mtllib\n", obj, "line 1", "expected an MTL file name after mtllib");
        files.write("m.mtl", "newmtl a\nKd 1 0 0\n");
        refused("mtllib m.mtl\nv 0 0 0\nusemtl b\n", obj, "line 3",
                "expected a material of the mtllib files (a), got \"b\"");
        refused("usemtl a\n", obj, "line 1", "(none is defined)");
        refused("mtllib m.mtl\nvt\n", obj, "line 2", "expected texture coordinates (u [v [w]]), got none");
        refused("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/2 2 3\n", obj, "line 6",
                "texture coordinate index from 1 to 1");
        refused("mtllib m.mtl\n", obj, "line 1", "expected at least one face, got none");
        const auto mtl_refused = [&](const std::string& mtl_text, const std::string& file, const std::string& place,
                                     const std::string& expected) {
            files.write("m.mtl", mtl_text);
            refused("mtllib m.mtl\n", file, place, expected);
        };
        mtl_refused("Kd 1 1 1\n", mtl, "line 1", "expected newmtl before Kd");
        mtl_refused("newmtl a\nKd 1 1\n", mtl, "line 2", "expected a color of 1 or 3 numbers (r g b), got 2");
        mtl_refused("newmtl a\nKd spectral x.rfl\n", mtl, "line 2",
                    "expected a color component >= 0 (r g b), got \"spectral\"");
        mtl_refused("newmtl a\n\n d 1.5\n", mtl, "line 3", "expected an opacity from 0 to 1, got \"1.5\"");
        mtl_refused("newmtl a\nNs -1\n", mtl, "line 2", "expected a shininess >= 0");
        mtl_refused("newmtl a\nnewmtl a\n", mtl, "line 2", "expected a new material name, got \"a\" again");
        mtl_refused("newmtl\n", mtl, "line 1", "expected a material name after newmtl");
        mtl_refused("newmtl a\nmap_Kd -nonsense 1 t.png\n", mtl, "line 2", "expected a map option");
        mtl_refused("newmtl a\nmap_Kd -clamp on\n", mtl, "line 2", "expected a texture file name");
        mtl_refused("newmtl a\nmap_Kd gone.png\n", mtl, "line 2", "expected a readable texture file");
        files.write("text.png", "not an image");
        mtl_refused("newmtl a\nmap_Kd text.png\n", (files.folder.path / "text.png").string(), "image",
                    "expected a PNG or JPEG image");
    }
}
