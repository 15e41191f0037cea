// Scene files (docs/scene-format.md): every field and default, every refusal
// with its file, JSON path and expectation; drawing a scene; writing PNGs.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

// The one definition of stb_image for the test binary (test_images.cpp uses it too).
#include <stb/stb_image.h>

#include "input_error.hpp"
#include "raster/framebuffer.hpp"
#include "raster/image_io.hpp"
#include "raster/mesh_io.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"
#include "temporary_folder.hpp"

using nlohmann::json;
using raster::Scene;

namespace {

const std::string data = RASTER_TEST_DATA;
// Not a real file: it names the scene in messages and is the folder that
// relative mesh paths start from.
const std::string scene_file = data + "/scene.json";

Scene parse(const json& document) { return raster::parse_scene(document.dump(), scene_file); }

std::optional<raster::InputError> scene_error(const std::string& text) {
    return input_error([&] { raster::parse_scene(text, scene_file); });
}

// The smallest valid scene; the error cases each break one thing in it.
json minimal() {
    return json::parse(R"({
        "format": 1,
        "image": {"width": 64, "height": 48},
        "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]},
        "materials": {"clay": {}},
        "objects": [{"mesh": {"cube": {"size": 1}}, "material": "clay"}]
    })");
}

// A point light at (0, 1, 0) with `keys` added.
json point_light(const json& keys) {
    json light = {{"type", "point"}, {"position", {0, 1, 0}}};
    light.update(keys);
    return light;
}

bool near(const glm::vec3& a, const glm::vec3& b, float tolerance = 1e-6f) { return glm::length(a - b) <= tolerance; }

}  // namespace

TEST_CASE("scene: every default") {
    const Scene scene = parse(minimal());
    CHECK(scene.image.width == 64);
    CHECK(scene.image.height == 48);
    CHECK(scene.image.background == glm::vec3(0.0f));
    CHECK(scene.camera.eye == glm::vec3(0, 0, 3));
    CHECK(scene.camera.target == glm::vec3(0, 0, 0));
    CHECK(scene.camera.up == glm::vec3(0, 1, 0));
    CHECK(scene.camera.fov_y_deg == 45.0f);
    CHECK(scene.camera.near_plane == 0.1f);
    CHECK(scene.camera.far_plane == 100.0f);
    CHECK(scene.render.shading == raster::Shading::phong);
    CHECK(scene.render.reflection == raster::Reflection::phong);
    CHECK(scene.render.two_sided == false);
    CHECK(scene.render.cull == raster::Cull::back);
    CHECK(scene.render.srgb == false);
    CHECK(scene.lights.empty());
    REQUIRE(scene.materials.size() == 1);
    const raster::Material& clay = scene.materials.at("clay").shading;
    CHECK(clay.ambient == glm::vec3(0.2f));
    CHECK(clay.diffuse == glm::vec3(0.8f));
    CHECK(clay.specular == glm::vec3(0.0f));
    CHECK(clay.shininess == 32.0f);
    CHECK(clay.emission == glm::vec3(0.0f));
    REQUIRE(scene.objects.size() == 1);
    CHECK(scene.objects[0].material_name == "clay");
    CHECK(scene.objects[0].model == glm::mat4(1.0f));

    json lights = minimal();
    lights["lights"] = json::parse(R"([
        {"type": "point", "position": [1, 2, 3], "color": [1, 1, 1]},
        {"type": "spot", "position": [0, 4, 0], "direction": [0, -2, 0], "color": [1, 1, 1]},
        {"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]}
    ])");
    const Scene lit = parse(lights);
    REQUIRE(lit.lights.size() == 3);
    for (const raster::Light& light : lit.lights) CHECK(light.ambient == glm::vec3(0.0f));
    CHECK(lit.lights[0].attenuation == glm::vec3(1, 0, 0));
    CHECK(lit.lights[1].attenuation == glm::vec3(1, 0, 0));
    CHECK(lit.lights[1].cutoff_deg == 180.0f);
    CHECK(lit.lights[1].exponent == 0.0f);
}

namespace {

// A scene giving every version 1 field a value other than its default.
json every_field() {
    return json::parse(R"({
        "format": 1,
        "image": {"width": 1920, "height": 1080, "background": [0.05, 0.06, 0.08]},
        "camera": {"eye": [0, 0.5, 3], "target": [0, 0, -1], "up": [0, 0, 1],
                   "fov_y": 60, "near": 0.5, "far": 50},
        "render": {"shading": "gouraud", "reflection": "blinn-phong", "two_sided": true,
                   "cull": "front", "srgb": true},
        "lights": [
            {"type": "ambient", "color": [0.1, 0.2, 0.3]},
            {"type": "directional", "direction": [-1, -1, -1], "color": [0.6, 0.5, 0.4],
             "ambient": [0.01, 0.02, 0.03]},
            {"type": "point", "position": [2, 3, 2], "color": [1, 0.9, 0.8], "attenuation": [1, 0.05, 0.01]},
            {"type": "spot", "position": [0, 4, 0], "direction": [0, -3, 4], "cutoff": 25, "exponent": 20,
             "attenuation": [0.5, 0, 0.25], "diffuse": [1, 0.5, 0.25], "specular": [0.25, 0.5, 1],
             "ambient": [0.1, 0.1, 0.1]}
        ],
        "materials": {
            "clay": {"ambient": [0.8, 0.5, 0.4], "diffuse": [0.7, 0.4, 0.3], "specular": [0.3, 0.3, 0.3],
                     "shininess": 8, "emission": [0.1, 0, 0]},
            "metal": {"shininess": 0}
        },
        "objects": [
            {"mesh": {"sphere": {"radius": 1, "stacks": 4, "slices": 6}}, "material": "metal",
             "transform": {"scale": [2, 3, 4], "rotate": [0, 0, 2, 90], "translate": [1, 2, 3]}},
            {"mesh": {"plane": {"size": 10, "divisions": 3}}, "material": "clay"},
            {"mesh": {"cube": {"size": 2}}, "material": "clay", "transform": {"rotate": [0, 0, 0, 0]}},
            {"mesh": {"torus": {"major": 2, "minor": 0.5, "rings": 5, "sides": 4}}, "material": "clay",
             "transform": {"scale": [-1, 1, 1]}},
            {"mesh": "quad.obj", "material": "clay"}
        ]
    })");
}

}  // namespace

TEST_CASE("scene: every field") {
    const Scene scene = parse(every_field());
    CHECK(scene.image.width == 1920);
    CHECK(scene.image.height == 1080);
    CHECK(scene.image.background == glm::vec3(0.05f, 0.06f, 0.08f));
    CHECK(scene.camera.eye == glm::vec3(0, 0.5f, 3));
    CHECK(scene.camera.target == glm::vec3(0, 0, -1));
    CHECK(scene.camera.up == glm::vec3(0, 0, 1));
    CHECK(scene.camera.fov_y_deg == 60.0f);
    CHECK(scene.camera.near_plane == 0.5f);
    CHECK(scene.camera.far_plane == 50.0f);
    CHECK(scene.render.shading == raster::Shading::gouraud);
    CHECK(scene.render.reflection == raster::Reflection::blinn_phong);
    CHECK(scene.render.two_sided == true);
    CHECK(scene.render.cull == raster::Cull::front);
    CHECK(scene.render.srgb == true);

    REQUIRE(scene.lights.size() == 4);
    const raster::Light& ambient = scene.lights[0];
    CHECK(ambient.type == raster::LightType::ambient);
    CHECK(ambient.ambient == glm::vec3(0.1f, 0.2f, 0.3f));
    CHECK(ambient.diffuse == glm::vec3(0.0f));
    CHECK(ambient.specular == glm::vec3(0.0f));
    const raster::Light& directional = scene.lights[1];
    CHECK(directional.type == raster::LightType::directional);
    CHECK(near(directional.direction, glm::vec3(-1.0f) / std::sqrt(3.0f)));
    CHECK(directional.diffuse == glm::vec3(0.6f, 0.5f, 0.4f));
    CHECK(directional.specular == glm::vec3(0.6f, 0.5f, 0.4f));
    CHECK(directional.ambient == glm::vec3(0.01f, 0.02f, 0.03f));
    const raster::Light& point = scene.lights[2];
    CHECK(point.type == raster::LightType::point);
    CHECK(point.position == glm::vec3(2, 3, 2));
    CHECK(point.attenuation == glm::vec3(1, 0.05f, 0.01f));
    CHECK(point.diffuse == glm::vec3(1, 0.9f, 0.8f));
    CHECK(point.specular == glm::vec3(1, 0.9f, 0.8f));
    const raster::Light& spot = scene.lights[3];
    CHECK(spot.type == raster::LightType::spot);
    CHECK(spot.position == glm::vec3(0, 4, 0));
    CHECK(near(spot.direction, glm::vec3(0, -0.6f, 0.8f)));
    CHECK(spot.cutoff_deg == 25.0f);
    CHECK(spot.exponent == 20.0f);
    CHECK(spot.attenuation == glm::vec3(0.5f, 0, 0.25f));
    CHECK(spot.diffuse == glm::vec3(1, 0.5f, 0.25f));
    CHECK(spot.specular == glm::vec3(0.25f, 0.5f, 1));
    CHECK(spot.ambient == glm::vec3(0.1f));

    REQUIRE(scene.materials.size() == 2);
    const raster::Material& clay = scene.materials.at("clay").shading;
    CHECK(clay.ambient == glm::vec3(0.8f, 0.5f, 0.4f));
    CHECK(clay.diffuse == glm::vec3(0.7f, 0.4f, 0.3f));
    CHECK(clay.specular == glm::vec3(0.3f));
    CHECK(clay.shininess == 8.0f);
    CHECK(clay.emission == glm::vec3(0.1f, 0, 0));
    CHECK(scene.materials.at("metal").shading.shininess == 0.0f);

    REQUIRE(scene.objects.size() == 5);
    CHECK(scene.objects[0].material_name == "metal");
    CHECK(scene.objects[0].parts[0].material.shading.shininess == 0.0f);
    CHECK(scene.objects[1].parts[0].material.shading.emission == glm::vec3(0.1f, 0, 0));
    // Scale, then rotate 90 degrees about +Z (the axis is normalized), then
    // translate: (1, 0, 0) -> (2, 0, 0) -> (0, 2, 0) -> (1, 4, 3).
    const glm::mat4& model = scene.objects[0].model;
    CHECK(near(glm::vec3(model * glm::vec4(1, 0, 0, 1)), glm::vec3(1, 4, 3), 1e-5f));
    CHECK(near(glm::vec3(model * glm::vec4(0, 1, 0, 1)), glm::vec3(-2, 2, 3), 1e-5f));
    CHECK(near(glm::vec3(model * glm::vec4(0, 0, 1, 1)), glm::vec3(1, 2, 7), 1e-5f));
    CHECK(scene.objects[2].model == glm::mat4(1.0f));  // a zero axis is fine with angle 0
    CHECK(glm::determinant(scene.objects[3].model) == -1.0f);

    const raster::Mesh sphere = raster::make_sphere(1, 4, 6);
    CHECK(std::ranges::equal(scene.objects[0].parts[0].mesh->positions, sphere.positions));
    CHECK(std::ranges::equal(scene.objects[0].parts[0].mesh->indices, sphere.indices));
    CHECK(std::ranges::equal(scene.objects[1].parts[0].mesh->positions, raster::make_plane(10, 3).positions));
    CHECK(std::ranges::equal(scene.objects[2].parts[0].mesh->positions, raster::make_cube(2).positions));
    CHECK(std::ranges::equal(scene.objects[3].parts[0].mesh->normals, raster::make_torus(2, 0.5f, 5, 4).normals));
    CHECK(scene.objects[4].parts[0].mesh->positions.size() == 4);
    CHECK(scene.objects[4].parts[0].mesh->triangle_count() == 2);
}

TEST_CASE("scene: format 2 reads every version 1 field with its version 1 meaning") {
    json v2 = every_field();
    v2["format"] = 2;
    const Scene one = parse(every_field());
    const Scene two = parse(v2);
    // Everything the picture is made of, through one small frame each.
    const auto draw = [](const Scene& scene) {
        raster::Renderer renderer(96, 54, {.threads = 1});
        raster::draw_scene(renderer, scene);
        return renderer.framebuffer();
    };
    const raster::Framebuffer a = draw(one), b = draw(two);
    const std::size_t pixels = std::size_t(a.width()) * std::size_t(a.height());
    CHECK(std::equal(a.color(), a.color() + pixels, b.color()));
    CHECK(std::equal(a.depth(), a.depth() + pixels, b.depth()));
    CHECK(one.image.width == two.image.width);
    CHECK(one.objects.size() == two.objects.size());
}

TEST_CASE("scene: OBJ paths are relative to the scene's folder, and each file is read once") {
    json document = minimal();
    document["objects"] = json::array();
    const std::string spellings[] = {"quad.obj", "./quad.obj", "no/../quad.obj", data + "/quad.obj"};
    for (const std::string& path : spellings) {
        document["objects"].push_back({{"mesh", path}, {"material", "clay"}});
    }
    document["objects"].push_back({{"mesh", {{"cube", {{"size", 1}}}}}, {"material", "clay"}});
    document["objects"].push_back({{"mesh", {{"cube", {{"size", 1}}}}}, {"material", "clay"}});
    const Scene scene = parse(document);
    REQUIRE(scene.objects.size() == 6);
    CHECK(scene.objects[0].parts[0].mesh->positions.size() == 4);
    for (int i = 1; i < 4; ++i) CHECK(scene.objects[std::size_t(i)].parts[0].mesh == scene.objects[0].parts[0].mesh);
    CHECK(scene.objects[4].parts[0].mesh != scene.objects[5].parts[0].mesh);
}

TEST_CASE("scene: load_scene reads a file") {
    const Scene scene = raster::load_scene(data + "/scene_basic.json");
    CHECK(scene.image.width == 64);
    REQUIRE(scene.objects.size() == 2);
    CHECK(scene.objects[0].parts[0].mesh->triangle_count() == 2);
    CHECK(scene.objects[0].parts[0].material.shading.diffuse == glm::vec3(0.8f, 0.5f, 0.4f));
    CHECK(scene.objects[1].parts[0].mesh->triangle_count() == 12);
    CHECK(glm::vec3(scene.objects[1].model[3]) == glm::vec3(2, 0, 0));

    const auto missing = input_error([] { raster::load_scene(data + "/no_such_scene.json"); });
    REQUIRE(missing);
    CHECK(missing->file() == data + "/no_such_scene.json");
    CHECK(missing->place() == "open");
    CHECK(missing->message() == "cannot read file: No such file or directory");
}

namespace {

// An edit of minimal() and the refusal it must get.
struct Refusal {
    std::function<void(json&)> edit;
    std::string place, message;
};

void check_refusals(std::initializer_list<Refusal> refusals) {
    for (const Refusal& c : refusals) {
        json document = minimal();
        c.edit(document);
        CAPTURE(document.dump());
        const auto e = scene_error(document.dump());
        REQUIRE(e);
        CHECK(e->file() == scene_file);
        CHECK(e->place() == c.place);
        CHECK(e->message() == c.message);
        CHECK(std::string(e->what()) == scene_file + ": " + c.place + ": " + c.message);
    }
}

}  // namespace

TEST_CASE("scene: each refusal names the file, the JSON path and what was expected") {
    const std::string light_keys = "; expected one of: type, position, attenuation, color, diffuse, specular, ambient";
    check_refusals({
        // Top level and format.
        {[](json& j) { j = json::array(); }, "top level", "expected a JSON object (a scene), got an array of 0"},
        {[](json& j) { j.erase("format"); }, "format", "missing; expected 1 or 2, the format version"},
        {[](json& j) { j["format"] = 3; }, "format", "expected 1 or 2, the format version, got 3"},
        {[](json& j) { j["format"] = 0; }, "format", "expected 1 or 2, the format version, got 0"},
        {[](json& j) { j["format"] = 1.0; }, "format", "expected 1 or 2, the format version, got 1.0"},
        {[](json& j) { j["format"] = "1"; }, "format", "expected 1 or 2, the format version, got \"1\""},
        {[](json& j) { j["format"] = 18446744073709551615u; }, "format",
         "expected 1 or 2, the format version, got 18446744073709551615"},
        {[](json& j) {
             j["format"] = 3;
             j["shadows"] = true;
         },
         "format", "expected 1 or 2, the format version, got 3"},
        {[](json& j) { j["shadows"] = true; }, "shadows",
         "unknown key; expected one of: format, image, camera, render, lights, materials, objects"},
        // image
        {[](json& j) { j.erase("image"); }, "image", "missing; expected an object with width and height"},
        {[](json& j) { j["image"] = 5; }, "image", "expected an object with width and height, got 5"},
        {[](json& j) { j["image"].erase("width"); }, "image.width", "missing; expected an integer from 1 to 16384"},
        {[](json& j) { j["image"].erase("height"); }, "image.height", "missing; expected an integer from 1 to 16384"},
        {[](json& j) { j["image"]["width"] = 0; }, "image.width", "expected an integer from 1 to 16384, got 0"},
        {[](json& j) { j["image"]["width"] = 16385; }, "image.width", "expected an integer from 1 to 16384, got 16385"},
        {[](json& j) { j["image"]["height"] = -1; }, "image.height", "expected an integer from 1 to 16384, got -1"},
        {[](json& j) { j["image"]["width"] = 64.0; }, "image.width", "expected an integer from 1 to 16384, got 64.0"},
        {[](json& j) { j["image"]["width"] = "64"; }, "image.width", "expected an integer from 1 to 16384, got \"64\""},
        {[](json& j) { j["image"]["width"] = 18446744073709551615u; }, "image.width",
         "expected an integer from 1 to 16384, got 18446744073709551615"},
        {[](json& j) {
             j["image"]["background"] = {1, 2};
         },
         "image.background", "expected an array of 3 numbers, got an array of 2"},
        {[](json& j) {
             j["image"]["background"] = {0, "a", 0};
         },
         "image.background[1]", "expected a number, got \"a\""},
        {[](json& j) {
             j["image"]["background"] = {0, 0, nullptr};
         },
         "image.background[2]", "expected a number, got null"},
        {[](json& j) { j["image"]["depth"] = 24; }, "image.depth",
         "unknown key; expected one of: width, height, background"},
        // camera
        {[](json& j) { j.erase("camera"); }, "camera", "missing; expected an object with eye and target"},
        {[](json& j) { j["camera"].erase("eye"); }, "camera.eye", "missing; expected a point: an array of 3 numbers"},
        {[](json& j) { j["camera"].erase("target"); }, "camera.target",
         "missing; expected a point: an array of 3 numbers"},
        {[](json& j) { j["camera"]["eye"] = "origin"; }, "camera.eye",
         "expected an array of 3 numbers, got \"origin\""},
        {[](json& j) {
             j["camera"]["up"] = {0, 1, 0, 0};
         },
         "camera.up", "expected an array of 3 numbers, got an array of 4"},
        {[](json& j) { j["camera"]["fov_y"] = 180; }, "camera.fov_y",
         "expected an angle in degrees greater than 0 and less than 180, got 180"},
        {[](json& j) { j["camera"]["fov_y"] = 0; }, "camera.fov_y",
         "expected an angle in degrees greater than 0 and less than 180, got 0"},
        {[](json& j) { j["camera"]["near"] = 0; }, "camera.near", "expected a number > 0, got 0"},
        {[](json& j) { j["camera"]["near"] = 1e39; }, "camera.near",
         "expected a number > 0 within float range, got 1e+39"},
        {[](json& j) { j["camera"]["far"] = 0.05; }, "camera.far", "expected a number > near (0.1), got 0.05"},
        {[](json& j) {
             j["camera"]["near"] = 2;
             j["camera"]["far"] = 2;
         },
         "camera.far", "expected a number > near (2), got 2"},
        {[](json& j) { j["camera"]["near"] = 200; }, "camera.near",
         "expected a number < far (100, the default), got 200"},
        {[](json& j) {
             j["camera"]["eye"] = {0, 0, 0};
         },
         "camera.target", "expected a point different from eye, got [0, 0, 0], which is eye"},
        {[](json& j) {
             j["camera"]["up"] = {0, 0, -2};
         },
         "camera.up", "expected an up direction not parallel to target - eye = [0, 0, -3], got [0, 0, -2]"},
        {[](json& j) {
             j["camera"]["up"] = {0, 0, 0};
         },
         "camera.up", "expected a non-zero up direction, got [0, 0, 0]"},
        {[](json& j) {
             j["camera"]["eye"] = {0, 5, 0};
         },
         "camera.up", "expected an up direction not parallel to target - eye = [0, -5, 0], got the default [0, 1, 0]"},
        {[](json& j) { j["camera"]["fov"] = 45; }, "camera.fov",
         "unknown key; expected one of: eye, target, up, fov_y, near, far"},
        // render
        {[](json& j) { j["render"] = "fast"; }, "render", "expected an object of render options, got \"fast\""},
        {[](json& j) { j["render"]["shading"] = "smooth"; }, "render.shading",
         "expected one of \"flat\", \"gouraud\", \"phong\", got \"smooth\""},
        {[](json& j) { j["render"]["reflection"] = "blinn"; }, "render.reflection",
         "expected one of \"phong\", \"blinn-phong\", \"lambert\", got \"blinn\""},
        {[](json& j) { j["render"]["cull"] = 0; }, "render.cull",
         "expected one of \"back\", \"front\", \"none\", got 0"},
        {[](json& j) { j["render"]["two_sided"] = 1; }, "render.two_sided", "expected true or false, got 1"},
        {[](json& j) { j["render"]["srgb"] = "yes"; }, "render.srgb", "expected true or false, got \"yes\""},
        {[](json& j) { j["render"]["msaa"] = 4; }, "render.msaa",
         "unknown key; expected one of: shading, reflection, two_sided, cull, srgb"},
        // lights
        {[](json& j) { j["lights"] = json::object(); }, "lights", "expected an array of lights, got an object"},
        {[](json& j) { j["lights"] = {7}; }, "lights[0]", "expected a light object with a type, got 7"},
        {[](json& j) {
             j["lights"] = {{{"color", {1, 1, 1}}}};
         },
         "lights[0].type", "missing; expected one of \"ambient\", \"directional\", \"point\", \"spot\""},
        {[](json& j) {
             j["lights"] = {{{"type", "sun"}}};
         },
         "lights[0].type", "expected one of \"ambient\", \"directional\", \"point\", \"spot\", got \"sun\""},
        {[](json& j) {
             j["lights"] = {{{"type", "ambient"}, {"color", {1, 1, 1}}, {"position", {0, 0, 0}}}};
         },
         "lights[0].position", "unknown key for an ambient light; expected one of: type, color"},
        {[](json& j) {
             j["lights"] = {{{"type", "ambient"}}};
         },
         "lights[0].color", "missing; expected an RGB color: an array of 3 numbers"},
        {[](json& j) {
             j["lights"] = {{{"type", "ambient"}, {"color", 1}}};
         },
         "lights[0].color", "expected an array of 3 numbers, got 1"},
        {[](json& j) {
             j["lights"] = {{{"type", "directional"}, {"color", {1, 1, 1}}}};
         },
         "lights[0].direction", "missing; expected a direction: an array of 3 numbers"},
        {[](json& j) {
             j["lights"] = {{{"type", "directional"}, {"direction", {0, 0, 0}}, {"color", {1, 1, 1}}}};
         },
         "lights[0].direction", "expected a non-zero direction, got [0, 0, 0]"},
        {[](json& j) {
             j["lights"] = {{{"type", "directional"},
                             {"direction", {0, -1, 0}},
                             {"color", {1, 1, 1}},
                             {"attenuation", {1, 0, 0}}}};
         },
         "lights[0].attenuation",
         "unknown key for a directional light; expected one of: type, direction, color, diffuse, specular, ambient"},
        {[](json& j) {
             j["lights"] = {{{"type", "point"}, {"color", {1, 1, 1}}}};
         },
         "lights[0].position", "missing; expected a point: an array of 3 numbers"},
        {[](json& j) {
             j["lights"] = json::array({point_light({{"direction", {0, -1, 0}}, {"color", {1, 1, 1}}})});
         },
         "lights[0].direction", "unknown key for a point light" + light_keys},
        {[](json& j) {
             j["lights"] = json::array({point_light({{"color", {1, 1, 1}}, {"attenuation", {1, -0.5, 0}}})});
         },
         "lights[0].attenuation[1]", "expected a number >= 0, got -0.5"},
        {[](json& j) {
             j["lights"] = json::array({point_light({{"color", {1, 1, 1}}, {"attenuation", {0, 0, 0}}})});
         },
         "lights[0].attenuation", "expected [a, b, c] not all 0, got [0, 0, 0]"},
        {[](json& j) {
             j["lights"] = {{{"type", "spot"}, {"position", {0, 1, 0}}, {"color", {1, 1, 1}}}};
         },
         "lights[0].direction", "missing; expected a direction: an array of 3 numbers"},
        {[](json& j) {
             j["lights"] = {{{"type", "spot"},
                             {"position", {0, 1, 0}},
                             {"direction", {0, -1, 0}},
                             {"cutoff", 181},
                             {"color", {1, 1, 1}}}};
         },
         "lights[0].cutoff", "expected an angle in degrees from 0 to 180, got 181"},
        {[](json& j) {
             j["lights"] = {{{"type", "spot"},
                             {"position", {0, 1, 0}},
                             {"direction", {0, -1, 0}},
                             {"cutoff", -1},
                             {"color", {1, 1, 1}}}};
         },
         "lights[0].cutoff", "expected an angle in degrees from 0 to 180, got -1"},
        {[](json& j) {
             j["lights"] = {{{"type", "spot"},
                             {"position", {0, 1, 0}},
                             {"direction", {0, -1, 0}},
                             {"exponent", -2},
                             {"color", {1, 1, 1}}}};
         },
         "lights[0].exponent", "expected a number >= 0, got -2"},
        {[](json& j) { j["lights"] = json::array({point_light(json::object())}); }, "lights[0].color",
         "missing; expected color (an array of 3 numbers), or both diffuse and specular"},
        {[](json& j) {
             j["lights"] = json::array({point_light({{"diffuse", {1, 1, 1}}})});
         },
         "lights[0].specular", "missing; expected specular with diffuse (or color for both)"},
        {[](json& j) {
             j["lights"] = json::array({point_light({{"specular", {1, 1, 1}}})});
         },
         "lights[0].diffuse", "missing; expected diffuse with specular (or color for both)"},
        {[](json& j) {
             j["lights"] =
                 json::array({point_light({{"color", {1, 1, 1}}, {"diffuse", {1, 1, 1}}, {"specular", {1, 1, 1}}})});
         },
         "lights[0].diffuse", "expected either color or both diffuse and specular, not color and diffuse"},
        {[](json& j) {
             j["lights"] = json::array({point_light({{"color", {1, 1, 1}}, {"specular", {1, 1, 1}}})});
         },
         "lights[0].specular", "expected either color or both diffuse and specular, not color and specular"},
        {[](json& j) {
             j["lights"] = json::array({point_light({{"color", {1, 1, 1}}, {"ambient", true}})});
         },
         "lights[0].ambient", "expected an array of 3 numbers, got true"},
        {[](json& j) {
             j["lights"] = {{{"type", "ambient"}, {"color", {1, 1, 1}}}, {{"type", "ambient"}}};
         },
         "lights[1].color", "missing; expected an RGB color: an array of 3 numbers"},
        // materials
        {[](json& j) { j["materials"] = json::array(); }, "materials",
         "expected an object mapping material names to materials, got an array of 0"},
        {[](json& j) { j["materials"]["clay"] = 1; }, "materials.clay", "expected a material object, got 1"},
        {[](json& j) { j["materials"]["clay"]["shine"] = 1; }, "materials.clay.shine",
         "unknown key; expected one of: ambient, diffuse, specular, shininess, emission"},
        {[](json& j) { j["materials"]["clay"]["shininess"] = -1; }, "materials.clay.shininess",
         "expected a number >= 0, got -1"},
        {[](json& j) {
             j["materials"]["clay"]["diffuse"] = {1, 1};
         },
         "materials.clay.diffuse", "expected an array of 3 numbers, got an array of 2"},
        {[](json& j) {
             j["materials"]["wet clay"] = {{"emission", {0, 0, "x"}}};
         },
         "materials[\"wet clay\"].emission[2]", "expected a number, got \"x\""},
        // objects
        {[](json& j) { j.erase("objects"); }, "objects", "missing; expected a non-empty array of objects"},
        {[](json& j) { j["objects"] = json::array(); }, "objects",
         "expected a non-empty array of objects, got an empty array"},
        {[](json& j) { j["objects"] = json::object(); }, "objects",
         "expected a non-empty array of objects, got an object"},
        {[](json& j) { j["objects"][0] = "cube"; }, "objects[0]",
         "expected an object with mesh and material, got \"cube\""},
        {[](json& j) {
             j["objects"][0]["color"] = {1, 0, 0};
         },
         "objects[0].color", "unknown key; expected one of: mesh, material, transform"},
        {[](json& j) { j["objects"][0].erase("material"); }, "objects[0].material",
         "missing; expected the name of a material"},
        {[](json& j) { j["objects"][0]["material"] = "stone"; }, "objects[0].material",
         "expected the name of a material in materials (\"clay\"), got \"stone\""},
        {[](json& j) { j["objects"][0]["material"] = 3; }, "objects[0].material",
         "expected the name of a material in materials (\"clay\"), got 3"},
        {[](json& j) { j.erase("materials"); }, "objects[0].material",
         "expected the name of a material in materials (none is defined), got \"clay\""},
        {[](json& j) {
             j["objects"].push_back({{"mesh", "quad.obj"}, {"material", "metal"}});
         },
         "objects[1].material", "expected the name of a material in materials (\"clay\"), got \"metal\""},
        {[](json& j) { j["objects"][0].erase("mesh"); }, "objects[0].mesh",
         "missing; expected an OBJ file path or a primitive object"},
        {[](json& j) { j["objects"][0]["mesh"] = 5; }, "objects[0].mesh",
         "expected an OBJ file path or a primitive object, got 5"},
        {[](json& j) { j["objects"][0]["mesh"] = ""; }, "objects[0].mesh",
         "expected an OBJ file path or a primitive object, got \"\""},
        {[](json& j) { j["objects"][0]["mesh"] = json::object(); }, "objects[0].mesh",
         "expected exactly one of sphere, plane, cube, torus, got none"},
        {[](json& j) {
             j["objects"][0]["mesh"] = {{"cone", json::object()}};
         },
         "objects[0].mesh.cone", "unknown key for a primitive; expected one of: sphere, plane, cube, torus"},
        {[](json& j) {
             j["objects"][0]["mesh"]["plane"] = {{"size", 1}, {"divisions", 1}};
         },
         "objects[0].mesh", "expected exactly one of sphere, plane, cube, torus, got 2"},
        {[](json& j) { j["objects"][0]["mesh"]["cube"] = 1; }, "objects[0].mesh.cube",
         "expected an object of cube parameters, got 1"},
        {[](json& j) { j["objects"][0]["mesh"]["cube"] = json::object(); }, "objects[0].mesh.cube.size",
         "missing; expected a number > 0"},
        {[](json& j) { j["objects"][0]["mesh"]["cube"]["size"] = -1; }, "objects[0].mesh.cube.size",
         "expected a finite number > 0, got -1"},
        {[](json& j) { j["objects"][0]["mesh"]["cube"]["size"] = "1"; }, "objects[0].mesh.cube.size",
         "expected a number > 0, got \"1\""},
        {[](json& j) { j["objects"][0]["mesh"]["cube"]["size"] = 1e39; }, "objects[0].mesh.cube.size",
         "expected a finite number > 0, got 1e+39"},
        {[](json& j) { j["objects"][0]["mesh"]["cube"]["radius"] = 1; }, "objects[0].mesh.cube.radius",
         "unknown key for a cube; expected one of: size"},
        {[](json& j) {
             j["objects"][0]["mesh"] = {{"sphere", {{"radius", 1}, {"stacks", 1}, {"slices", 8}}}};
         },
         "objects[0].mesh.sphere.stacks", "expected an integer from 2 to 16384, got 1"},
        {[](json& j) {
             j["objects"][0]["mesh"] = {{"sphere", {{"radius", 1}, {"stacks", 4}, {"slices", 2.5}}}};
         },
         "objects[0].mesh.sphere.slices", "expected an integer, got 2.5"},
        {[](json& j) {
             j["objects"][0]["mesh"] = {{"sphere", {{"radius", 1}, {"stacks", 4}, {"slices", 99999999999}}}};
         },
         "objects[0].mesh.sphere.slices", "expected an integer from 3 to 16384, got 99999999999"},
        {[](json& j) {
             j["objects"][0]["mesh"] = {{"sphere", {{"radius", 0}, {"stacks", 4}, {"slices", -99999999999}}}};
         },
         "objects[0].mesh.sphere.radius", "expected a finite number > 0, got 0"},
        {[](json& j) {
             j["objects"][0]["mesh"] = {{"sphere", {{"radius", 1}, {"stacks", 4}}}};
         },
         "objects[0].mesh.sphere.slices", "missing; expected an integer"},
        {[](json& j) {
             j["objects"][0]["mesh"] = {{"plane", {{"size", 1}, {"divisions", 0}}}};
         },
         "objects[0].mesh.plane.divisions", "expected an integer from 1 to 16384, got 0"},
        {[](json& j) {
             j["objects"][0]["mesh"] = {{"torus", {{"major", 1}, {"minor", 0.2}, {"rings", 2}, {"sides", 3}}}};
         },
         "objects[0].mesh.torus.rings", "expected an integer from 3 to 16384, got 2"},
        {[](json& j) {
             j["objects"][0]["mesh"] = {{"torus", {{"major", 1}, {"minor", -0.2}, {"rings", 3}, {"sides", 3}}}};
         },
         "objects[0].mesh.torus.minor", "expected a finite number > 0, got -0.2"},
        {[](json& j) {
             j["objects"][0]["mesh"] = {{"torus", {{"major", 1}, {"minor", 0.2}, {"rings", 3}}}};
         },
         "objects[0].mesh.torus.sides", "missing; expected an integer"},
        {[](json& j) {
             j["objects"][0]["transform"] = {1, 2, 3};
         },
         "objects[0].transform", "expected an object with scale, rotate and translate, got an array of 3"},
        {[](json& j) {
             j["objects"][0]["transform"] = {{"rotation", {0, 1, 0, 30}}};
         },
         "objects[0].transform.rotation", "unknown key; expected one of: scale, rotate, translate"},
        {[](json& j) {
             j["objects"][0]["transform"] = {{"scale", {1, 0, 1}}};
         },
         "objects[0].transform.scale[1]", "expected a non-zero number, got 0"},
        {[](json& j) {
             j["objects"][0]["transform"] = {{"rotate", {0, 1, 0}}};
         },
         "objects[0].transform.rotate", "expected an array of 4 numbers, got an array of 3"},
        {[](json& j) {
             j["objects"][0]["transform"] = {{"rotate", {0, 0, 0, 30}}};
         },
         "objects[0].transform.rotate",
         "expected a non-zero axis in [x, y, z, angle] (or an angle of 0), got an array of 4"},
        {[](json& j) {
             j["objects"][0]["transform"] = {{"translate", {0, 1, false}}};
         },
         "objects[0].transform.translate[2]", "expected a number, got false"},
    });
}

namespace {

// minimal() as a version 2 file with an intrinsics camera 3 units from the origin.
void intrinsics_camera(json& j) {
    j["format"] = 2;
    j["camera"] = json::parse(R"({
        "intrinsics": {"fx": 100, "fy": 90, "cx": 31.5, "cy": 23.5},
        "world_to_camera": [[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 3], [0, 0, 0, 1]]
    })");
}

}  // namespace

TEST_CASE("scene: render.samples and an RGBA background, format 2") {
    json document = minimal();
    document["format"] = 2;
    CHECK(parse(document).samples == 1);
    CHECK(parse(document).image.background_alpha == 1.0f);
    for (const int samples : {1, 2, 4, 8, 16}) {
        document["render"] = {{"samples", samples}};
        CHECK(parse(document).samples == samples);
    }
    document["image"]["background"] = {0.1, 0.2, 0.3, 0.25};
    const Scene scene = parse(document);
    CHECK(scene.image.background == glm::vec3(0.1f, 0.2f, 0.3f));
    CHECK(scene.image.background_alpha == 0.25f);

    const std::string v2_message = "expected \"format\": 2 for this field (the file has \"format\": 1)";
    const std::string samples = "expected 1, 2, 4, 8 or 16 samples per pixel, got ";
    const auto v2 = [](json& j) { j["format"] = 2; };
    check_refusals({
        {[](json& j) {
             j["render"] = {{"samples", 4}};
         },
         "render.samples", v2_message},
        {[](json& j) {
             j["image"]["background"] = {0, 0, 0, 0};
         },
         "image.background", "expected \"format\": 2 for an RGBA background (the file has \"format\": 1)"},
        {[&](json& j) {
             v2(j);
             j["render"] = {{"samples", 3}};
         },
         "render.samples", samples + "3"},
        {[&](json& j) {
             v2(j);
             j["render"] = {{"samples", 0}};
         },
         "render.samples", samples + "0"},
        {[&](json& j) {
             v2(j);
             j["render"] = {{"samples", 32}};
         },
         "render.samples", samples + "32"},
        {[&](json& j) {
             v2(j);
             j["render"] = {{"samples", -4}};
         },
         "render.samples", samples + "-4"},
        {[&](json& j) {
             v2(j);
             j["render"] = {{"samples", 4.0}};
         },
         "render.samples", samples + "4.0"},
        {[&](json& j) {
             v2(j);
             j["render"] = {{"samples", "4"}};
         },
         "render.samples", samples + "\"4\""},
        {[&](json& j) {
             v2(j);
             j["render"] = {{"samples", 18446744073709551615u}};
         },
         "render.samples", samples + "18446744073709551615"},
        {[&](json& j) {
             v2(j);
             j["image"]["background"] = {0, 0, 0, 1, 1};
         },
         "image.background", "expected an array of 3 or 4 numbers (RGB or RGBA), got an array of 5"},
        {[&](json& j) {
             v2(j);
             j["image"]["background"] = {0, 0};
         },
         "image.background", "expected an array of 3 or 4 numbers (RGB or RGBA), got an array of 2"},
        {[&](json& j) {
             v2(j);
             j["image"]["background"] = {0, 0, 0, 1.5};
         },
         "image.background[3]", "expected a number from 0 to 1, got 1.5"},
        {[&](json& j) {
             v2(j);
             j["image"]["background"] = {0, 0, 0, "x"};
         },
         "image.background[3]", "expected a number, got \"x\""},
    });
}

TEST_CASE("scene: an intrinsics camera") {
    json document = minimal();
    intrinsics_camera(document);
    const Scene scene = parse(document);
    REQUIRE(scene.camera.intrinsics);
    const raster::Intrinsics& k = *scene.camera.intrinsics;
    CHECK(k.fx == 100.0f);
    CHECK(k.fy == 90.0f);
    CHECK(k.cx == 31.5f);
    CHECK(k.cy == 23.5f);
    CHECK(k.skew == 0.0f);  // the default
    // Rows first in the file; glm's matrices are column-major.
    const glm::mat4 pose(glm::vec4(1, 0, 0, 0), glm::vec4(0, -1, 0, 0), glm::vec4(0, 0, -1, 0), glm::vec4(0, 0, 3, 1));
    CHECK(scene.camera.extrinsics == pose);
    CHECK(scene.camera.near_plane == 0.1f);
    CHECK(scene.camera.far_plane == 100.0f);
    CHECK(scene.camera.position() == glm::vec3(0, 0, 3));

    // Every field; the pose as camera_to_world (here its own inverse), in OpenGL's convention.
    document["camera"] = json::parse(R"({
        "intrinsics": {"fx": 1000, "fy": 1000, "cx": 959.5, "cy": 539.5, "skew": 0.25},
        "camera_to_world": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 3], [0, 0, 0, 1]],
        "convention": "opengl", "near": 0.5, "far": 50
    })");
    const Scene gl = parse(document);
    CHECK(gl.camera.intrinsics->skew == 0.25f);
    CHECK(gl.camera.extrinsics == pose);  // the same camera as above
    CHECK(gl.camera.near_plane == 0.5f);
    CHECK(gl.camera.far_plane == 50.0f);

    // A rotation within 1e-4 is taken as it is; the last row is made exact.
    document["camera"] = json::parse(R"({
        "intrinsics": {"fx": 1, "fy": 1, "cx": 0, "cy": 0},
        "world_to_camera": [[1.00004, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0.00005, 1]]
    })");
    const Scene nearly = parse(document);
    CHECK(nearly.camera.extrinsics[0][0] == 1.00004f);
    CHECK(nearly.camera.extrinsics[2][3] == 0.0f);
}

TEST_CASE("scene: bad cameras are refused with the JSON path") {
    const std::string v2_message = "expected \"format\": 2 for this field (the file has \"format\": 1)";
    const std::string pose_expected =
        "expected a rigid transform, whose 3x3 part is a rotation (R R^T = I within 1e-4, "
        "det R = 1), got one with ";
    const auto edit = [](std::function<void(json&)> change) {
        return [change](json& j) {
            intrinsics_camera(j);
            change(j);
        };
    };
    check_refusals({
        // Version 2 fields in a version 1 file.
        {[](json& j) {
             j["camera"]["intrinsics"] = {{"fx", 1}, {"fy", 1}, {"cx", 0}, {"cy", 0}};
         },
         "camera.intrinsics", v2_message},
        {[](json& j) { j["camera"]["convention"] = "opencv"; }, "camera.convention", v2_message},
        {[](json& j) { j["camera"]["camera_to_world"] = json::array(); }, "camera.camera_to_world", v2_message},
        {[](json& j) { j["camera"]["zoom"] = 2; }, "camera.zoom",
         "unknown key; expected one of: eye, target, up, fov_y, near, far"},
        {edit([](json& j) { j["camera"]["zoom"] = 2; }), "camera.zoom",
         "unknown key; expected one of: eye, target, up, fov_y, near, far, intrinsics, world_to_camera, "
         "camera_to_world, convention"},
        // The two forms are exclusive.
        {edit([](json& j) {
             j["camera"]["eye"] = {0, 0, 3};
         }),
         "camera.eye", "expected either eye, target, up and fov_y or intrinsics with a pose, not eye and intrinsics"},
        {edit([](json& j) { j["camera"]["fov_y"] = 40; }), "camera.fov_y",
         "expected either eye, target, up and fov_y or intrinsics with a pose, not fov_y and intrinsics"},
        {[](json& j) {
             j["format"] = 2;
             j["camera"]["world_to_camera"] = json::array();
         },
         "camera.world_to_camera", "expected world_to_camera only with intrinsics, got it without"},
        {[](json& j) {
             j["format"] = 2;
             j["camera"]["convention"] = "opengl";
         },
         "camera.convention", "expected convention only with intrinsics, got it without"},
        // The pose.
        {edit([](json& j) { j["camera"]["camera_to_world"] = j["camera"]["world_to_camera"]; }),
         "camera.camera_to_world", "expected exactly one of world_to_camera and camera_to_world, got both"},
        {edit([](json& j) { j["camera"].erase("world_to_camera"); }), "camera.world_to_camera",
         "missing; expected world_to_camera or camera_to_world (a rigid 4x4 matrix, rows first) with intrinsics"},
        {edit([](json& j) {
             j["camera"]["world_to_camera"] = {1, 0, 0};
         }),
         "camera.world_to_camera", "expected a rigid 4x4 matrix: an array of 4 rows of 4 numbers, got an array of 3"},
        {edit([](json& j) {
             j["camera"]["world_to_camera"][1] = {0, 1, 0};
         }),
         "camera.world_to_camera[1]", "expected an array of 4 numbers, got an array of 3"},
        {edit([](json& j) { j["camera"]["world_to_camera"][2][3] = "x"; }), "camera.world_to_camera[2][3]",
         "expected a number, got \"x\""},
        {edit([](json& j) {
             j["camera"]["world_to_camera"][3] = {0, 0, 1, 1};
         }),
         "camera.world_to_camera[3]", "expected [0, 0, 0, 1], the last row of a rigid transform, got an array of 4"},
        {edit([](json& j) { j["camera"]["world_to_camera"][2][2] = -0.5; }), "camera.world_to_camera",
         pose_expected + "R R^T off I by up to 0.75"},
        {edit([](json& j) { j["camera"]["world_to_camera"][0][1] = 0.001; }), "camera.world_to_camera",
         pose_expected + "R R^T off I by up to 0.001"},
        {edit([](json& j) { j["camera"]["world_to_camera"][2][2] = 1; }), "camera.world_to_camera",
         pose_expected + "det R = -1"},
        {edit([](json& j) {
             j["camera"]["camera_to_world"] = j["camera"]["world_to_camera"];
             j["camera"].erase("world_to_camera");
             j["camera"]["camera_to_world"][0][0] = 2;
         }),
         "camera.camera_to_world", pose_expected + "R R^T off I by up to 3"},
        {edit([](json& j) { j["camera"]["convention"] = "vulkan"; }), "camera.convention",
         "expected one of \"opencv\", \"opengl\", got \"vulkan\""},
        // The intrinsics.
        {edit([](json& j) { j["camera"]["intrinsics"] = 5; }), "camera.intrinsics",
         "expected an object with fx, fy, cx and cy, got 5"},
        {edit([](json& j) { j["camera"]["intrinsics"]["k1"] = 0.1; }), "camera.intrinsics.k1",
         "unknown key; expected one of: fx, fy, cx, cy, skew"},
        {edit([](json& j) { j["camera"]["intrinsics"].erase("fx"); }), "camera.intrinsics.fx",
         "missing; expected a focal length in pixels > 0"},
        {edit([](json& j) { j["camera"]["intrinsics"]["fx"] = 0; }), "camera.intrinsics.fx",
         "expected a focal length in pixels > 0, got 0"},
        {edit([](json& j) { j["camera"]["intrinsics"]["fy"] = -90; }), "camera.intrinsics.fy",
         "expected a focal length in pixels > 0, got -90"},
        {edit([](json& j) { j["camera"]["intrinsics"]["fy"] = 1e39; }), "camera.intrinsics.fy",
         "expected a focal length in pixels > 0 within float range, got 1e+39"},
        {edit([](json& j) { j["camera"]["intrinsics"]["fx"] = "100"; }), "camera.intrinsics.fx",
         "expected a focal length in pixels > 0, got \"100\""},
        {edit([](json& j) { j["camera"]["intrinsics"].erase("cy"); }), "camera.intrinsics.cy",
         "missing; expected a number: the principal point's y in OpenCV pixels"},
        {edit([](json& j) { j["camera"]["intrinsics"]["skew"] = nullptr; }), "camera.intrinsics.skew",
         "expected a number, got null"},
        // near and far as with a look-at camera.
        {edit([](json& j) { j["camera"]["far"] = 0.05; }), "camera.far", "expected a number > near (0.1), got 0.05"},
        {edit([](json& j) { j["camera"]["near"] = -1; }), "camera.near", "expected a number > 0, got -1"},
    });
}

TEST_CASE("scene: malformed JSON is placed by line and column") {
    const auto syntax = scene_error("{\n  \"format\": 1,\n  image\n}");
    REQUIRE(syntax);
    CHECK(syntax->file() == scene_file);
    CHECK(syntax->place() == "line 3, column 3");
    CHECK(syntax->message().starts_with("expected valid JSON: syntax error while parsing object key"));

    const auto empty = scene_error("");
    REQUIRE(empty);
    CHECK(empty->place() == "line 1, column 1");
    CHECK(empty->message().starts_with("expected valid JSON: syntax error while parsing value"));

    const auto unterminated = scene_error("{\"format\": 1,\n\"image\": {");
    REQUIRE(unterminated);
    CHECK(unterminated->place() == "line 2, column 11");

    const auto comment = scene_error("{\"format\": 1 // version\n}");
    REQUIRE(comment);
    CHECK(comment->place() == "line 1, column 14");  // the first '/'

    // The one parser error without a position is placed by JSON path.
    const auto overflow = scene_error(R"({"format": 1, "camera": {"eye": [0, 0, 3], "near": 1e999}})");
    REQUIRE(overflow);
    CHECK(overflow->place() == "camera.near");
    CHECK(overflow->message() == "expected a number within range: number overflow parsing '1e999'");
    const auto overflow_in_array = scene_error(R"({"lights": [{}, {"color": [1, -1e999]}]})");
    REQUIRE(overflow_in_array);
    CHECK(overflow_in_array->place() == "lights[1].color[1]");
}

TEST_CASE("scene: duplicate keys are refused where they occur") {
    const auto top = scene_error(R"({"format": 1, "format": 1})");
    REQUIRE(top);
    CHECK(top->place() == "format");
    CHECK(top->message() == "duplicate key; expected each key once per object");
    const auto nested = scene_error(R"({"objects": [{"mesh": "a"}, {"mesh": "a", "material": "x", "mesh": "b"}]})");
    REQUIRE(nested);
    CHECK(nested->place() == "objects[1].mesh");
    const auto after_arrays = scene_error(R"({"a": [[1, 2], {"b": [3]}, {"c": 1, "c": 2}]})");
    REQUIRE(after_arrays);
    CHECK(after_arrays->place() == "a[2].c");
}

TEST_CASE("scene: mesh files report their own file and line, and the object that names them") {
    json document = minimal();
    document["objects"][0]["mesh"] = "bad_index.obj";
    const auto bad_index = input_error([&] { parse(document); });
    REQUIRE(bad_index);
    CHECK(bad_index->file() == data + "/bad_index.obj");
    CHECK(bad_index->place() == "line 4");
    CHECK(bad_index->message().starts_with("expected a position index from 1 to 3"));
    CHECK(bad_index->origin() == data + "/scene.json: objects[0].mesh");
    CHECK(std::string(bad_index->what()).ends_with(" (named at " + data + "/scene.json: objects[0].mesh)"));

    document["objects"][0]["mesh"] = "bad_number.obj";
    const auto bad_number = input_error([&] { parse(document); });
    REQUIRE(bad_number);
    CHECK(bad_number->file() == data + "/bad_number.obj");
    CHECK(bad_number->place() == "line 3");
    CHECK(bad_number->message() == "expected a number, got '1.5.2'");

    document["objects"][0]["mesh"] = "two_vertex_face.obj";
    const auto short_face = input_error([&] { parse(document); });
    REQUIRE(short_face);
    CHECK(short_face->place() == "line 5");
    CHECK(short_face->message() == "expected a face with at least 3 vertices, got 2");

    // A mesh that cannot be read at all: the scene, the object that names it,
    // the path it resolved to and why.
    document["objects"][0]["mesh"] = "models/missing.obj";
    const auto missing = input_error([&] { parse(document); });
    REQUIRE(missing);
    const std::string resolved = std::filesystem::absolute(data + "/models/missing.obj").lexically_normal().string();
    CHECK(missing->file() == data + "/scene.json");
    CHECK(missing->place() == "objects[0].mesh");
    CHECK(missing->message() == "mesh file " + resolved + ": cannot read file: No such file or directory");

    document["objects"].push_back(document["objects"][0]);
    document["objects"][0]["mesh"] = "quad.obj";
    document["objects"][1]["mesh"] = ".";
    const auto folder = input_error([&] { parse(document); });
    REQUIRE(folder);
    CHECK(folder->place() == "objects[1].mesh");
    CHECK(folder->message().ends_with(": cannot read file: Is a directory"));
}

TEST_CASE("draw_scene: clears to the background and draws every object") {
    json document = minimal();
    document["image"] = {{"width", 32}, {"height", 32}, {"background", {0, 0, 1}}};
    document["materials"]["glow"] = {{"ambient", {0, 0, 0}}, {"diffuse", {0, 0, 0}}, {"emission", {1, 0, 0}}};
    document["objects"][0] = {{"mesh", {{"cube", {{"size", 0.5}}}}}, {"material", "glow"}};
    const Scene scene = parse(document);
    raster::Renderer renderer(scene.image.width, scene.image.height);
    raster::draw_scene(renderer, scene);
    const raster::Framebuffer& framebuffer = renderer.framebuffer();
    CHECK((framebuffer.pixel(16, 16) & 0xFFFFFFu) == 0x0000FFu);  // red: the emission alone, unlit
    CHECK((framebuffer.pixel(0, 0) & 0xFFFFFFu) == 0xFF0000u);    // blue background
    CHECK(renderer.stats().triangles_in == 12);
}

namespace {

using raster::test::TemporaryFolder;

raster::Framebuffer test_pattern() {
    raster::Framebuffer framebuffer(5, 3);
    for (int y = 0; y < 3; ++y) {
        for (int x = 0; x < 5; ++x) {
            const std::uint32_t r = std::uint32_t(50 * x), g = std::uint32_t(100 * y), b = 7;
            const std::uint32_t a = std::uint32_t(255 - 40 * x);
            framebuffer.color()[y * 5 + x] = r | g << 8 | b << 16 | a << 24;
        }
    }
    return framebuffer;
}

}  // namespace

TEST_CASE("write_png: round trip, top row first, through a temporary file") {
    const TemporaryFolder folder;
    const std::filesystem::path file = folder.path / "image.png";
    { std::ofstream(file) << "an older file"; }  // replaced whole
    const raster::Framebuffer framebuffer = test_pattern();
    raster::write_png(framebuffer, file);
    CHECK(folder.entries() == std::vector<std::string>{"image.png"});

    int width = 0, height = 0, channels = 0;
    unsigned char* pixels = stbi_load(file.c_str(), &width, &height, &channels, 4);
    REQUIRE(pixels != nullptr);
    CHECK(width == 5);
    CHECK(height == 3);
    CHECK(channels == 4);
    std::size_t wrong = 0;
    for (int i = 0; i < 15; ++i) {
        const std::uint32_t p = framebuffer.color()[i];
        for (int c = 0; c < 4; ++c) wrong += pixels[4 * i + c] != ((p >> (8 * c)) & 0xFF);
    }
    stbi_image_free(pixels);
    CHECK(wrong == 0);
}

TEST_CASE("write_png: a failure throws, names the file, and leaves no file") {
    const TemporaryFolder folder;
    const raster::Framebuffer framebuffer = test_pattern();

    const std::filesystem::path in_missing_folder = folder.path / "no" / "such" / "image.png";
    try {
        raster::write_png(framebuffer, in_missing_folder);
        FAIL("no exception");
    } catch (const raster::Error& e) {
        CHECK(std::string(e.what()) == in_missing_folder.string() + ": cannot write PNG: No such file or directory");
    }
    CHECK(folder.entries().empty());

    // Root may write anywhere, so a read-only folder would not fail; a
    // directory in the way of the rename does.
    const std::filesystem::path directory = folder.path / "taken.png";
    std::filesystem::create_directory(directory);
    try {
        raster::write_png(framebuffer, directory);
        FAIL("no exception");
    } catch (const raster::Error& e) {
        CHECK(std::string(e.what()).starts_with(directory.string() + ": cannot write PNG: "));
    }
    CHECK(folder.entries() == std::vector<std::string>{"taken.png"});
    CHECK(std::filesystem::is_empty(directory));

    CHECK_THROWS_AS(raster::write_png(raster::Framebuffer(), folder.path / "empty.png"), raster::Error);
    CHECK(folder.entries() == std::vector<std::string>{"taken.png"});
}

TEST_CASE("scene: shadow on directional and spot lights (format 2), its defaults and refusals") {
    json j = minimal();
    j["format"] = 2;
    j["lights"] = json::parse(R"([
        {"type": "directional", "direction": [0, -1, 0], "color": [1, 1, 1], "shadow": true},
        {"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "cutoff": 30, "color": [1, 1, 1],
         "shadow": {"resolution": 512, "bias": 0.01, "pcf": 5}},
        {"type": "directional", "direction": [0, -1, 0], "color": [1, 1, 1], "shadow": false},
        {"type": "directional", "direction": [0, -1, 0], "color": [1, 1, 1]}
    ])");
    const Scene scene = parse(j);
    const raster::ShadowMapping& d = scene.lights[0].shadow;
    CHECK(d.enabled);
    CHECK(d.resolution == 2048);
    CHECK(d.bias == 0.001f);
    CHECK(d.pcf == 3);
    const raster::ShadowMapping& s = scene.lights[1].shadow;
    CHECK(s.enabled);
    CHECK(s.resolution == 512);
    CHECK(s.bias == 0.01f);
    CHECK(s.pcf == 5);
    CHECK_FALSE(scene.lights[2].shadow.enabled);
    CHECK_FALSE(scene.lights[3].shadow.enabled);

    const auto refused = [&](const json& shadow, int format, const std::string& type) {
        json k = minimal();
        k["format"] = format;
        json light = type == "point" ? point_light({{"color", {1, 1, 1}}})
                                     : json{{"type", "directional"}, {"direction", {0, -1, 0}}, {"color", {1, 1, 1}}};
        light["shadow"] = shadow;
        k["lights"] = json::array({light});
        return scene_error(k.dump());
    };
    const auto expect = [](const std::optional<raster::InputError>& e, const std::string& path,
                           const std::string& message) {
        REQUIRE(e.has_value());
        CHECK(e->place() == path);
        CHECK(std::string(e->what()).find(message) != std::string::npos);
    };
    expect(refused(true, 1, "directional"), "lights[0].shadow", "expected \"format\": 2");
    expect(refused(true, 2, "point"), "lights[0].shadow", "unknown key for a point light");
    expect(refused(3, 2, "directional"), "lights[0].shadow", "expected true, false or an object");
    expect(refused({{"resolution", 0}}, 2, "directional"), "lights[0].shadow.resolution",
           "expected an integer from 1 to 16384, got 0");
    expect(refused({{"resolution", 16385}}, 2, "directional"), "lights[0].shadow.resolution",
           "expected an integer from 1 to 16384, got 16385");
    expect(refused({{"bias", -0.1}}, 2, "directional"), "lights[0].shadow.bias", "expected a number >= 0");
    expect(refused({{"pcf", 2}}, 2, "directional"), "lights[0].shadow.pcf", "expected 1, 3 or 5, got 2");
    expect(refused({{"pcf", 7}}, 2, "directional"), "lights[0].shadow.pcf", "expected an integer from 1 to 5");
    expect(refused({{"size", 7}}, 2, "directional"), "lights[0].shadow.size",
           "unknown key for a shadow; expected one of: resolution, bias, pcf");
}

// A scene material's maps read the file's texture coordinates: overriding
// the file's materials must not drop its vt (nor its vertex colors), and
// the file's MTL, replaced, is not read (so it need not exist).
TEST_CASE("scene: an OBJ whose materials a scene material replaces keeps its texture coordinates and colors") {
    const TemporaryFolder folder;
    std::ofstream(folder.path / "quad.obj") << "mtllib missing.mtl\nusemtl red\n"
                                               "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 1 1 1\n"
                                               "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n";
    json document = minimal();
    document["format"] = 2;
    document["materials"] = {{"mapped", {{"diffuse_map", data + "/blank_8x8.png"}}}};
    document["objects"] = {{{"mesh", "quad.obj"}, {"material", "mapped"}}};
    const std::filesystem::path file = folder.path / "scene.json";
    std::ofstream(file) << document.dump();
    const Scene scene = raster::load_scene(file);
    REQUIRE(scene.objects[0].parts.size() == 1);
    const raster::ModelPart& part = scene.objects[0].parts[0];
    CHECK(part.material.diffuse_map);
    REQUIRE(part.mesh->uvs.size() == part.mesh->positions.size());
    REQUIRE(part.mesh->colors.size() == part.mesh->positions.size());
    for (std::size_t i = 0; i < part.mesh->positions.size(); ++i) {
        CAPTURE(i);
        // Each corner's vt equals its position's x and y here.
        CHECK(part.mesh->uvs[i] == glm::vec2(part.mesh->positions[i]));
    }
    CHECK(part.mesh->colors[0] == glm::vec4(1, 0, 0, 1));
}

TEST_CASE("scene: material maps, alpha and alpha_mode (format 2), their defaults and refusals") {
    json document = minimal();
    document["format"] = 2;
    document["materials"] = {
        {"plain", {{"diffuse_map", "blank_8x8.png"}, {"emission_map", "blank_8x8.png"}}},
        {"glass",
         {{"emission", {0.5, 0.25, 0}},
          {"emission_map", "blank_8x8.png"},
          {"specular_map", {{"file", "blank_8x8.png"}, {"filter", "nearest"}, {"wrap", "mirror"}, {"srgb", true}}},
          {"alpha", 0.25},
          {"alpha_mode", "blend"}}},
        {"cutout", {{"alpha_mode", "mask"}, {"alpha_cutoff", 0.75}}}};
    document["objects"][0]["material"] = "glass";
    const Scene scene = parse(document);
    const raster::SurfaceMaterial& plain = scene.materials.at("plain");
    REQUIRE(plain.diffuse_map);
    CHECK(plain.diffuse_map->source == data + "/blank_8x8.png");
    CHECK(plain.diffuse_map->filter == raster::TextureFilter::trilinear);
    CHECK(plain.diffuse_map->wrap_s == raster::TextureWrap::repeat);
    CHECK(plain.diffuse_map->srgb);
    CHECK(plain.diffuse_map->levels.size() == 4);      // 8 x 8 down to 1 x 1
    CHECK(plain.shading.emission == glm::vec3(1.0f));  // the emission map's default
    CHECK(plain.alpha == 1.0f);
    CHECK(plain.alpha_mode == raster::AlphaMode::opaque);
    CHECK(plain.alpha_cutoff == 0.5f);
    const raster::SurfaceMaterial& glass = scene.materials.at("glass");
    CHECK(glass.shading.emission == glm::vec3(0.5f, 0.25f, 0.0f));
    REQUIRE(glass.specular_map);
    CHECK(glass.specular_map->filter == raster::TextureFilter::nearest);
    CHECK(glass.specular_map->wrap_t == raster::TextureWrap::mirror);
    CHECK(glass.specular_map->srgb);
    CHECK(glass.specular_map->levels.size() == 1);
    CHECK(glass.alpha == 0.25f);
    CHECK(glass.alpha_mode == raster::AlphaMode::blend);
    CHECK(scene.materials.at("cutout").alpha_mode == raster::AlphaMode::mask);
    CHECK(scene.materials.at("cutout").alpha_cutoff == 0.75f);
    // The object's parts take the whole material, maps and all.
    CHECK(scene.objects[0].parts[0].material.alpha_mode == raster::AlphaMode::blend);
    CHECK(scene.objects[0].parts[0].material.specular_map == glass.specular_map);
    // Primitives carry the format's texture coordinates.
    CHECK(scene.objects[0].parts[0].mesh->uvs.size() == scene.objects[0].parts[0].mesh->positions.size());

    const std::string v2_message = "expected \"format\": 2 for this field (the file has \"format\": 1)";
    const auto v2 = [](json& j) { j["format"] = 2; };
    const std::string unreadable = "expected a readable PNG or JPEG texture file, but " + data + "/";
    check_refusals({
        {[](json& j) { j["materials"]["clay"]["diffuse_map"] = "blank_8x8.png"; }, "materials.clay.diffuse_map",
         v2_message},
        {[](json& j) { j["materials"]["clay"]["alpha"] = 0.5; }, "materials.clay.alpha", v2_message},
        {[](json& j) { j["materials"]["clay"]["alpha_mode"] = "blend"; }, "materials.clay.alpha_mode", v2_message},
        {[&](json& j) {
             v2(j);
             j["materials"]["clay"]["alpha"] = 1.5;
         },
         "materials.clay.alpha", "expected a number from 0 to 1, got 1.5"},
        {[&](json& j) {
             v2(j);
             j["materials"]["clay"]["alpha_mode"] = "glass";
         },
         "materials.clay.alpha_mode", "expected one of \"opaque\", \"mask\", \"blend\", got \"glass\""},
        {[&](json& j) {
             v2(j);
             j["materials"]["clay"]["diffuse_map"] = 3;
         },
         "materials.clay.diffuse_map", "expected a texture file path (or {file, filter, wrap, srgb}), got 3"},
        {[&](json& j) {
             v2(j);
             j["materials"]["clay"]["diffuse_map"] = {{"file", "blank_8x8.png"}, {"filter", "cubic"}};
         },
         "materials.clay.diffuse_map.filter",
         "expected one of \"nearest\", \"bilinear\", \"trilinear\", got \"cubic\""},
        {[&](json& j) {
             v2(j);
             j["materials"]["clay"]["diffuse_map"] = {{"filter", "nearest"}};
         },
         "materials.clay.diffuse_map.file", "missing; expected a texture file path"},
        {[&](json& j) {
             v2(j);
             j["materials"]["clay"]["specular_map"] = {{"file", "blank_8x8.png"}, {"wraps", "clamp"}};
         },
         "materials.clay.specular_map.wraps", "unknown key; expected one of: file, filter, wrap, srgb"},
        {[&](json& j) {
             v2(j);
             j["materials"]["clay"]["emission_map"] = "missing.png";
         },
         "materials.clay.emission_map", unreadable + "missing.png (open): cannot read file: No such file or directory"},
    });
    // Not an image: the decoder's refusal, after the scene's place.
    json not_image = minimal();
    not_image["format"] = 2;
    not_image["materials"]["clay"]["diffuse_map"] = "quad.obj";
    const auto e = scene_error(not_image.dump());
    REQUIRE(e);
    CHECK(e->file() == scene_file);
    CHECK(e->place() == "materials.clay.diffuse_map");
    CHECK(e->message().rfind(unreadable + "quad.obj (image): expected a PNG or JPEG image", 0) == 0);
}
