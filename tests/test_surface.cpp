// Surface draws (docs/textures.md): maps and vertex colors scale the parts
// of the lighting as the format says (a white map changes nothing, a
// constant map or vertex color is the material scaled), texture
// orientation, the alpha test per pixel, coverage and depth bit-identical
// across ISAs and thread counts, and each sample model drawn with its
// textures and colors.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "raster/error.hpp"
#include "raster/mesh_io.hpp"
#include "raster/renderer.hpp"
#include "raster/view.hpp"
#include "frame_compare.hpp"

namespace fs = std::filesystem;

namespace raster {
namespace {

constexpr int side = 64;

// A square of side 2 in the z = 0 plane facing +z, texture coordinates
// (0, 0) at its bottom left and (1, 1) at its top right.
Mesh square(float z = 0.0f, float half = 1.0f) {
    Mesh m;
    m.positions = {{-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z}};
    m.normals.assign(4, glm::vec3(0, 0, 1));
    m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

const std::vector<Light> lights{
    {.type = LightType::ambient, .ambient = glm::vec3(0.2f)},
    with_color({.type = LightType::point, .position = {0.5f, 0.8f, 2.0f}}, glm::vec3(0.6f)),
};

Material material() {
    Material m;
    m.ambient = glm::vec3(0.5f, 0.4f, 0.3f);
    m.diffuse = glm::vec3(0.6f, 0.5f, 0.4f);
    m.specular = glm::vec3(0.3f);
    m.shininess = 20.0f;
    return m;
}

struct Draw {
    const Mesh* mesh;
    SurfaceMaterial material;
};

// Draws `draws` into a side x side image seen from (0, 0, 3).
std::unique_ptr<Renderer> render(const std::vector<Draw>& draws, Shading shading, RendererConfig config = {}) {
    auto renderer = std::make_unique<Renderer>(side, side, config);
    FrameSetup setup;
    setup.camera.eye = {0, 0, 3};
    setup.lights = lights;
    setup.options.shading = shading;
    setup.background = {0.0f, 0.0f, 0.1f};
    renderer->begin_frame(setup);
    for (const Draw& d : draws) renderer->draw_surface(*d.mesh, d.material, glm::mat4(1.0f));
    renderer->end_frame();
    return renderer;
}

std::shared_ptr<const Texture> texture(int width, int height, std::vector<std::uint8_t> rgba,
                                       TextureFilter filter = TextureFilter::nearest,
                                       TextureWrap wrap = TextureWrap::clamp) {
    return std::make_shared<Texture>(make_texture(width, height, rgba, false, filter, wrap, wrap));
}

using test::channel;

// The largest RGB difference between two frames.
int largest_difference(const Framebuffer& a, const Framebuffer& b) { return test::largest_difference(a, b, 3); }

constexpr Shading shadings[] = {Shading::flat, Shading::gouraud, Shading::phong};

TEST_CASE("surface: a white map, or white vertex colors, draw what the plain material draws") {
    const Mesh plain = square();
    Mesh colored = plain;
    colored.colors.assign(4, glm::vec4(1.0f));
    SurfaceMaterial mapped{.shading = material()};
    mapped.diffuse_map = mapped.specular_map = texture(1, 1, {255, 255, 255, 255});
    for (const Shading shading : shadings) {
        CAPTURE(int(shading));
        const auto expected = render({{&plain, {.shading = material()}}}, shading);
        CHECK(largest_difference(render({{&plain, mapped}}, shading)->framebuffer(), expected->framebuffer()) <= 1);
        CHECK(largest_difference(render({{&colored, {.shading = material()}}}, shading)->framebuffer(),
                                 expected->framebuffer()) <= 1);
        // Something was drawn, lit: the center is not the background.
        CHECK(channel(expected->framebuffer().pixel(side / 2, side / 2), 0) > 40);
    }
}

TEST_CASE("surface: a textured mesh without vertex colors draws what white vertex colors draw, bit for bit") {
    // Small triangles, so that their fragments are queued (shade_queue.inl),
    // which leaves out the white color and alpha of a mesh without colors.
    const Mesh plain = make_sphere(1.0f, 24, 48);
    Mesh white = plain;
    white.colors.assign(white.positions.size(), glm::vec4(1.0f));
    std::vector<std::uint8_t> rgba(16 * 16 * 4);
    for (std::size_t i = 0; i < rgba.size(); ++i) rgba[i] = std::uint8_t(i * 37 + i / 5);
    SurfaceMaterial mapped{.shading = material()};
    mapped.alpha = 0.75f;
    mapped.diffuse_map = texture(16, 16, rgba, TextureFilter::trilinear, TextureWrap::repeat);
    for (const Shading shading : shadings) {
        CAPTURE(int(shading));
        const auto expected = render({{&white, mapped}}, shading);
        CHECK(largest_difference(render({{&plain, mapped}}, shading)->framebuffer(), expected->framebuffer()) == 0);
        CHECK(channel(expected->framebuffer().pixel(side / 2, side / 2), 0) > 10);
    }
}

TEST_CASE("surface: a constant diffuse map or vertex color scales R_a and R_d, not R_s") {
    const glm::vec3 c(128 / 255.0f, 64 / 255.0f, 1.0f);
    Material scaled = material();
    scaled.ambient *= c;
    scaled.diffuse *= c;
    const Mesh plain = square();
    Mesh colored = plain;
    colored.colors.assign(4, glm::vec4(c, 1.0f));
    SurfaceMaterial mapped{.shading = material()};
    mapped.diffuse_map = texture(1, 1, {128, 64, 255, 255});
    for (const Shading shading : shadings) {
        CAPTURE(int(shading));
        const auto expected = render({{&plain, {.shading = scaled}}}, shading);
        CHECK(largest_difference(render({{&plain, mapped}}, shading)->framebuffer(), expected->framebuffer()) <= 1);
        CHECK(largest_difference(render({{&colored, {.shading = material()}}}, shading)->framebuffer(),
                                 expected->framebuffer()) <= 1);
    }
}

TEST_CASE("surface: texture coordinates follow OpenGL, (0, 0) at the bottom left, and are perspective-correct") {
    // An image whose top row is red and bottom row green (image files store
    // rows from the top), on a square: red at the top of the picture.
    SurfaceMaterial m{.shading = {.ambient = glm::vec3(1.0f), .diffuse = glm::vec3(0.0f)}};
    m.diffuse_map = texture(1, 2, {255, 0, 0, 255, 0, 255, 0, 255});
    const Mesh quad = square();
    const auto r = render({{&quad, m}}, Shading::phong);
    const std::uint32_t top = r->framebuffer().pixel(side / 2, side / 2 - 8);
    const std::uint32_t bottom = r->framebuffer().pixel(side / 2, side / 2 + 8);
    CHECK(channel(top, 0) > 40);
    CHECK(channel(top, 1) == 0);
    CHECK(channel(bottom, 1) > 40);
    CHECK(channel(bottom, 0) == 0);

    // A square tilted away: with perspective the texture's halfway line
    // (v = 0.5) is where the square's middle projects, not halfway down
    // the square's image.
    Mesh tilted = square();
    for (glm::vec3& p : tilted.positions) p = {p.x, p.y * 0.8f, -p.y * 1.5f};  // the top goes back
    const auto t = render({{&tilted, m}}, Shading::phong);
    int first = -1, last = -1, change = -1;
    for (int y = 0; y < side; ++y) {
        const std::uint32_t p = t->framebuffer().pixel(side / 2, y);
        const bool red = channel(p, 0) > 40, green = channel(p, 1) > 40;
        if ((red || green) && first < 0) first = y;
        if (red || green) last = y;
        if (green && change < 0) change = y;
    }
    REQUIRE(first >= 0);
    // The middle of the square (world y = 0, z = 0) projects to the image
    // center row; the far (upper) half is shorter on screen.
    CHECK(std::abs(change - side / 2) <= 1);
    CHECK(change - first < last - change);
}

TEST_CASE("surface: alpha_mode mask discards fragments below the cutoff, which then write no depth") {
    // Left texel transparent, right opaque, on a square in front of another.
    SurfaceMaterial front{.shading = material(), .alpha_mode = AlphaMode::mask};
    front.diffuse_map = texture(2, 1, {255, 255, 255, 0, 255, 255, 255, 255});
    const Mesh near_square = square(0.5f, 0.6f), far_square = square(0.0f);
    const SurfaceMaterial back{.shading = {.ambient = {1, 0, 0}, .diffuse = {0, 0, 0}}};
    for (const Shading shading : shadings) {
        CAPTURE(int(shading));
        const auto both = render({{&far_square, back}, {&near_square, front}}, shading);
        const auto only_back = render({{&far_square, back}}, shading);
        const Framebuffer& fb = both->framebuffer();
        int discarded = 0, kept = 0;
        for (int y = 0; y < side; ++y) {
            for (int x = 0; x < side; ++x) {
                const std::size_t i = std::size_t(y) * side + std::size_t(x);
                const bool behind = fb.depth()[i] == only_back->framebuffer().depth()[i];
                if (fb.color()[i] == only_back->framebuffer().color()[i] && behind) ++discarded;
                else ++kept;
                // Left of the center the near square is transparent: the far one shows, with its depth.
                if (x < side / 2 - 1) CHECK(behind);
            }
        }
        CHECK(kept > 300);  // the near square's right half
        CHECK(discarded > side * side / 2);
    }
    // The cutoff itself: alpha 0.5 is kept (below the cutoff is discarded).
    SurfaceMaterial half{.shading = material(), .alpha = 0.5f, .alpha_mode = AlphaMode::mask};
    half.alpha_map = texture(1, 1, {255, 255, 255, 255});
    const Mesh q = square();
    CHECK(render({{&q, half}}, Shading::phong)->framebuffer().depth()[side / 2 * side + side / 2] < 1.0f);
    half.alpha_cutoff = 0.51f;
    CHECK(render({{&q, half}}, Shading::phong)->framebuffer().depth()[side / 2 * side + side / 2] == 1.0f);
}

TEST_CASE("surface: a texture whose levels do not hold their texels, or are not packed, is refused") {
    Renderer renderer(8, 8);
    renderer.begin_frame({});
    const Mesh quad = square();
    SurfaceMaterial m;
    auto by_hand = std::make_shared<Texture>();
    by_hand->source = "by hand";
    by_hand->levels.push_back({2, 2, std::vector<glm::vec4>(4, glm::vec4(1.0f)), {}});
    m.diffuse_map = by_hand;
    CHECK_THROWS_WITH_AS(renderer.draw_surface(quad, m, glm::mat4(1.0f)),
                         doctest::Contains("the texture 'by hand' level 0 is 2 x 2 with 4 texels"), Error);
    pack_texture_levels(*by_hand);
    CHECK_NOTHROW(renderer.draw_surface(quad, m, glm::mat4(1.0f)));
    by_hand->levels[0].texels.pop_back();
    CHECK_THROWS_AS(renderer.draw_surface(quad, m, glm::mat4(1.0f)), Error);
    Mesh short_uvs = quad;
    short_uvs.uvs.pop_back();
    CHECK_THROWS_WITH_AS(renderer.draw_surface(short_uvs, {}, glm::mat4(1.0f)),
                         "Renderer::draw: 3 texture coordinates for 4 positions", Error);
    renderer.end_frame();
}

const fs::path samples = fs::path(RASTER_SOURCE_DIR) / "demos/models/samples";
const char* const sample_files[] = {"checker_cube.gltf", "rings.glb", "crate.obj", "rainbow_sphere.ply",
                                    "stepped_pyramid.stl"};

std::unique_ptr<Renderer> render_view(const Scene& scene, RendererConfig config) {
    auto r = std::make_unique<Renderer>(scene.image.width, scene.image.height, config);
    draw_scene(*r, scene);
    return r;
}

// Small triangles' fragments wait in a queue to be shaded in full lane
// groups (pipeline/shade_queue.inl); whatever waits, the color a pixel ends
// with must be that of the triangle that won its depth test. Each triangle
// here has its own vertex color, drawn as is (ambient light 1 on a material
// whose ambient is 1 and whose other terms are 0), and the triangle id
// output, written as the depth test passes, names the winner.
TEST_CASE("surface: queued shading keeps each pixel's winning triangle's color, in every draw order") {
    constexpr int triangles = 600;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    Mesh soup;
    const auto color_of = [](int t) {
        return glm::vec4(float(t % 9) * 31, float(t / 9 % 9) * 31, float(t / 81) * 31, 255) / 255.0f;
    };
    for (int t = 0; t < triangles; ++t) {
        // Every 100th is large (its bounds hold more than 1024 pixels), so
        // draws that shade in place come between queued ones.
        const float size = t % 100 == 50 ? 1.2f : 0.12f;
        const glm::vec3 center(0.8f * unit(rng), 0.8f * unit(rng), 0.5f * unit(rng));
        for (int v = 0; v < 3; ++v) {
            soup.positions.push_back(center + size * glm::vec3(unit(rng), unit(rng), 0.3f * unit(rng)));
            soup.normals.push_back({0, 0, 1});
            soup.uvs.push_back({0.5f, 0.5f});
            soup.colors.push_back(color_of(t));
            soup.indices.push_back(std::uint32_t(3 * t + v));
        }
    }
    SurfaceMaterial plain;
    plain.shading.ambient = glm::vec3(1.0f);
    plain.shading.diffuse = glm::vec3(0.0f);
    plain.shading.specular = glm::vec3(0.0f);
    SurfaceMaterial mapped = plain;  // a white trilinear map: sampled, and changing nothing
    mapped.diffuse_map = texture(2, 2, std::vector<std::uint8_t>(16, 255), TextureFilter::trilinear);
    for (const Shading shading : {Shading::phong, Shading::gouraud}) {
        for (const SurfaceMaterial* material : {&plain, &mapped}) {
            for (const bool reversed : {false, true}) {
                CAPTURE(int(shading));
                CAPTURE(material == &mapped);
                CAPTURE(reversed);
                Mesh mesh = soup;
                if (reversed) std::reverse(mesh.indices.begin(), mesh.indices.end());
                Renderer renderer(side, side, {.threads = 1});
                FrameSetup setup;
                setup.camera.eye = {0, 0, 3};
                const Light ambient{.type = LightType::ambient, .ambient = glm::vec3(1.0f)};
                setup.lights = std::span(&ambient, 1);
                setup.options.shading = shading;
                setup.options.cull = Cull::none;
                setup.outputs.triangle_id = true;
                renderer.begin_frame(setup);
                renderer.draw_surface(mesh, *material, glm::mat4(1.0f));
                renderer.end_frame();
                const FrameOutputs& out = renderer.outputs();
                const auto* rgba = reinterpret_cast<const std::uint8_t*>(renderer.framebuffer().color());
                int drawn = 0, wrong = 0;
                std::vector<bool> seen(triangles);
                for (int p = 0; p < side * side; ++p) {
                    const std::uint32_t id = out.triangle_id[p];
                    if (id == no_triangle) continue;
                    // The reversed mesh's triangle i is the soup's triangles - 1 - i.
                    const int t = reversed ? triangles - 1 - int(id) : int(id);
                    seen[t] = true;
                    ++drawn;
                    const glm::vec4 want = color_of(t) * 255.0f;
                    for (int c = 0; c < 3; ++c) wrong += std::abs(int(rgba[4 * p + c]) - int(std::lround(want[c]))) > 0;
                }
                CHECK(wrong == 0);
                CHECK(drawn > side * side / 2);
                CHECK(std::count(seen.begin(), seen.end(), true) > triangles / 3);
            }
        }
    }
}

// The same at several samples per pixel, where a queued fragment's color
// goes to each sample it passed: every queued draw's picture must be the
// one the in-place kernel draws, on every ISA (AVX2 and AVX-512 queue;
// SSE4 and scalar, which shade in place, must agree as well). In place are
// a surface draw without maps (the queued twin has a white map, which
// changes no color) and any draw with outputs. The triangles overlap many deep, each of its
// own color (its vertex color; for the lit draws, its own normal), so a
// sample written out of order shows.
TEST_CASE("surface: queued shading at 4 and 16 samples keeps each sample's winning triangle's color, on every ISA") {
    constexpr int triangles = 600;
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    Mesh soup;
    for (int t = 0; t < triangles; ++t) {
        const float size = t % 100 == 50 ? 1.2f : 0.12f;  // a few large ones shade in place between
        const glm::vec3 center(0.8f * unit(rng), 0.8f * unit(rng), 0.5f * unit(rng));
        const glm::vec3 normal = glm::normalize(glm::vec3(unit(rng), unit(rng), 1.5f));
        const glm::vec4 color(float(t % 9) / 8, float(t / 9 % 9) / 8, float(t / 81) / 8, 1);
        for (int v = 0; v < 3; ++v) {
            soup.positions.push_back(center + size * glm::vec3(unit(rng), unit(rng), 0.3f * unit(rng)));
            soup.normals.push_back(normal);
            soup.uvs.push_back({0.5f, 0.5f});
            soup.colors.push_back(color);
            soup.indices.push_back(std::uint32_t(3 * t + v));
        }
    }
    SurfaceMaterial plain;
    plain.shading.ambient = glm::vec3(1.0f);
    plain.shading.diffuse = glm::vec3(0.0f);
    plain.shading.specular = glm::vec3(0.0f);
    SurfaceMaterial mapped = plain;
    mapped.diffuse_map = texture(2, 2, std::vector<std::uint8_t>(16, 255), TextureFilter::trilinear);
    enum class Kind { plain_surface, mapped_surface, lit };
    for (const Isa isa : {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512}) {
        if (!isa_available(isa)) continue;
        for (const int count : {4, 16}) {
            for (const bool reversed : {false, true}) {
                CAPTURE(int(isa));
                CAPTURE(count);
                CAPTURE(reversed);
                Mesh mesh = soup;
                if (reversed) std::reverse(mesh.indices.begin(), mesh.indices.end());
                const auto render = [&](Kind kind, bool outputs) {
                    Renderer renderer(side, side, {.isa = isa, .threads = 1, .samples = count});
                    FrameSetup setup;
                    setup.camera.eye = {0, 0, 3};
                    setup.lights = lights;
                    setup.options.shading = Shading::phong;
                    setup.options.cull = Cull::none;
                    setup.outputs.triangle_id = outputs;
                    renderer.begin_frame(setup);
                    if (kind == Kind::lit) renderer.draw(mesh, material(), glm::mat4(1.0f));
                    else renderer.draw_surface(mesh, kind == Kind::mapped_surface ? mapped : plain, glm::mat4(1.0f));
                    renderer.end_frame();
                    const auto* rgba = reinterpret_cast<const std::uint8_t*>(renderer.framebuffer().color());
                    return std::vector<std::uint8_t>(rgba, rgba + 4 * side * side);
                };
                const auto colors = [](const std::vector<std::uint8_t>& image) {
                    std::vector<std::uint32_t> pixels(image.size() / 4);
                    std::memcpy(pixels.data(), image.data(), image.size());
                    std::sort(pixels.begin(), pixels.end());
                    return std::unique(pixels.begin(), pixels.end()) - pixels.begin();
                };
                const auto in_place = render(Kind::plain_surface, false);
                CHECK(colors(in_place) > triangles / 2);  // the soup's colors, and their edges' blends
                CHECK(render(Kind::mapped_surface, false) == in_place);
                CHECK(render(Kind::mapped_surface, true) == in_place);
                const auto lit_in_place = render(Kind::lit, true);
                CHECK(colors(lit_in_place) > triangles / 2);
                CHECK(render(Kind::lit, false) == lit_in_place);
            }
        }
    }
}

TEST_CASE("surface: coverage and depth are bit-identical across ISAs and thread counts, textures and masks too") {
    const ViewOptions options{.width = 160, .height = 120};
    std::vector<Scene> scenes;
    for (const char* file : sample_files) scenes.push_back(view_scene(samples / file, options));
    // The checker cube again, alpha-tested by a bilinear, repeating ramp.
    Scene masked = scenes[0];
    std::vector<std::uint8_t> ramp;
    for (int i = 0; i < 16; ++i) ramp.insert(ramp.end(), {255, 255, 255, std::uint8_t(i * 17)});
    for (ModelPart& part : masked.objects[0].parts) {
        part.material.alpha_mode = AlphaMode::mask;
        part.material.alpha_map = texture(16, 1, ramp, TextureFilter::trilinear, TextureWrap::repeat);
    }
    scenes.push_back(masked);
    for (std::size_t s = 0; s < scenes.size(); ++s) {
        CAPTURE(s);
        const auto reference = render_view(scenes[s], {.isa = Isa::scalar, .threads = 1});
        for (const int threads : {1, 3}) {
            CAPTURE(threads);
            const auto r = render_view(scenes[s], {.isa = Isa::automatic, .threads = threads});
            const Framebuffer& a = reference->framebuffer();
            const Framebuffer& b = r->framebuffer();
            CHECK(std::memcmp(a.depth(), b.depth(), sizeof(float) * 160 * 120) == 0);
            CHECK(largest_difference(a, b) <= 1);
        }
    }
}

TEST_CASE("surface: each sample model is drawn with its textures and vertex colors") {
    // Counts, over the model's pixels (not the background), of those a test accepts.
    const auto share = [](const Framebuffer& fb, auto&& accept) {
        const std::uint32_t background = fb.pixel(0, 0);
        int model = 0, accepted = 0;
        for (int i = 0; i < fb.width() * fb.height(); ++i) {
            const std::uint32_t p = fb.color()[i];
            if (p == background) continue;
            ++model;
            accepted += accept(channel(p, 0), channel(p, 1), channel(p, 2));
        }
        return model > 0 ? double(accepted) / model : 0.0;
    };
    const auto frame = [&](const char* file) {
        return render_view(view_scene(samples / file, {.width = 128, .height = 128}), {});
    };
    {
        // The checker's yellow (230, 180, 40) and blue (40, 60, 140) cells.
        const auto r = frame("checker_cube.gltf");
        CHECK(share(r->framebuffer(),
                    [](int red, int green, int blue) { return red > blue + 60 && green > blue + 30; }) > 0.3);
        CHECK(share(r->framebuffer(), [](int red, int, int blue) { return blue > red + 40; }) > 0.3);
    }
    {
        // Wood (brown: red over green over blue) on the box, the red lid.
        const auto r = frame("crate.obj");
        CHECK(share(r->framebuffer(),
                    [](int red, int green, int blue) { return red > green + 15 && green > blue + 15; }) > 0.5);
        CHECK(share(r->framebuffer(), [](int red, int green, int) { return red > 2 * green + 20; }) > 0.1);
    }
    {
        // The stripes: red (200, 60, 50) and cream (240, 235, 220).
        const auto r = frame("rings.glb");
        CHECK(share(r->framebuffer(), [](int red, int green, int) { return red > green + 60; }) > 0.1);
        CHECK(share(r->framebuffer(), [](int red, int green, int blue) {
                  return green > 120 && std::abs(red - green) < 40 && blue > 100;
              }) > 0.1);
    }
    {
        // Vertex colors round the hue circle: at least three of six hue
        // sectors on the side the camera sees.
        const auto r = frame("rainbow_sphere.ply");
        int sectors = 0;
        for (int k = 0; k < 6; ++k) {
            const double in_sector = share(r->framebuffer(), [k](int red, int green, int blue) {
                const double h = std::atan2(std::sqrt(3.0) * (green - blue), 2.0 * red - green - blue);
                const int sector = int(std::floor((h + M_PI) / (M_PI / 3.0))) % 6;
                return sector == k && std::max({red, green, blue}) - std::min({red, green, blue}) > 30;
            });
            sectors += in_sector > 0.02;
        }
        CHECK(sectors >= 3);
    }
    {
        // The STL has no colors: grey.
        const auto r = frame("stepped_pyramid.stl");
        CHECK(share(r->framebuffer(), [](int red, int green, int blue) {
                  return std::max({red, green, blue}) - std::min({red, green, blue}) < 12;
              }) > 0.95);
    }
}

TEST_CASE("surface: multisampled frames shade surface draws once per pixel and test the mask per pixel") {
    std::vector<std::uint8_t> checker;
    for (int i = 0; i < 64; ++i) {
        const std::uint8_t v = ((i % 8 + i / 8) % 2) ? 230 : 40;
        checker.insert(checker.end(), {v, std::uint8_t(255 - v), 128, 255});
    }
    const SurfaceMaterial textured{.shading = material(), .diffuse_map = texture(8, 8, checker)};
    const Mesh quad = square();
    for (const Shading shading : shadings) {
        CAPTURE(int(shading));
        const auto one = render({{&quad, textured}}, shading);
        const Framebuffer& a = one->framebuffer();
        for (const int count : {4, 16}) {
            CAPTURE(count);
            const auto many = render({{&quad, textured}}, shading, {.samples = count});
            // Inside the square (its 3x3 neighbourhood drawn at one sample),
            // every sample of a pixel takes the pixel's one shading, across
            // the texel edges and (but flat: each triangle is lit at its own
            // centroid) the diagonal x + y = side alike.
            int inside = 0;
            for (int y = 1; y + 1 < side; ++y) {
                for (int x = 1; x + 1 < side; ++x) {
                    bool covered = true;
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx)
                            covered = covered && a.depth()[std::size_t(y + dy) * side + std::size_t(x + dx)] < 1.0f;
                    if (!covered || (shading == Shading::flat && std::abs(x + y - side) <= 2)) continue;
                    ++inside;
                    const std::size_t i = std::size_t(y) * side + std::size_t(x);
                    for (int c = 0; c < 3; ++c)
                        CHECK(std::abs(channel(a.color()[i], c) - channel(many->framebuffer().color()[i], c)) <= 1);
                }
            }
            CHECK(inside > side * side / 4);
            // Every ISA and thread count resolves the same picture.
            const auto reference =
                render({{&quad, textured}}, shading, {.isa = Isa::scalar, .threads = 1, .samples = count});
            const auto threaded = render({{&quad, textured}}, shading, {.threads = 3, .samples = count});
            CHECK(largest_difference(reference->framebuffer(), many->framebuffer()) <= 1);
            CHECK(largest_difference(reference->framebuffer(), threaded->framebuffer()) <= 1);
        }
    }
    // The near square's left half is alpha-tested away, every sample of its
    // pixels with it: there the picture is the far square's alone.
    SurfaceMaterial front{.shading = material(), .alpha_mode = AlphaMode::mask};
    front.diffuse_map = texture(2, 1, {255, 255, 255, 0, 255, 255, 255, 255});
    const Mesh near_square = square(0.5f, 0.6f), far_square = square(0.0f);
    const SurfaceMaterial back{.shading = {.ambient = {1, 0, 0}, .diffuse = {0, 0, 0}}};
    const auto both = render({{&far_square, back}, {&near_square, front}}, Shading::phong, {.samples = 4});
    const auto only_back = render({{&far_square, back}}, Shading::phong, {.samples = 4});
    int differ_left = 0, differ_right = 0;
    for (int y = 0; y < side; ++y) {
        for (int x = 0; x < side; ++x) {
            const std::size_t i = std::size_t(y) * side + std::size_t(x);
            const bool same = both->framebuffer().color()[i] == only_back->framebuffer().color()[i];
            if (x < side / 2 - 1) differ_left += !same;
            else differ_right += !same;
        }
    }
    CHECK(differ_left == 0);
    CHECK(differ_right > 300);
}

}  // namespace
}  // namespace raster
