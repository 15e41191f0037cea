// alpha_mode blend (docs/textures.md, "Transparency"): blended parts drawn
// after the opaque ones, farthest first, whatever the scene's order; no depth
// write; premultiplied over, per sample when multisampled; no shadows cast
// or received; every ISA and thread count alike.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "raster/renderer.hpp"
#include "raster/scene.hpp"
#include "frame_compare.hpp"

namespace raster {
namespace {

constexpr int side = 64;

// A square of half-size `half` in the plane z, facing +z, centred at (cx, 0).
Mesh square_mesh(float z, float half = 1.0f, float cx = 0.0f) {
    Mesh m;
    m.positions = {{cx - half, -half, z}, {cx + half, -half, z}, {cx + half, half, z}, {cx - half, half, z}};
    m.normals.assign(4, glm::vec3(0, 0, 1));
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

std::shared_ptr<const MeshView> square(float z, float half = 1.0f, float cx = 0.0f) {
    return share_mesh(square_mesh(z, half, cx));
}

// Unlit: its color is its emission, exactly.
SurfaceMaterial glow(glm::vec3 color, float alpha, AlphaMode mode = AlphaMode::blend) {
    SurfaceMaterial m;
    m.shading.ambient = m.shading.diffuse = glm::vec3(0.0f);
    m.shading.emission = color;
    m.alpha = alpha;
    m.alpha_mode = mode;
    return m;
}

Scene scene_of(std::vector<ModelPart> parts, bool srgb = false, int samples = 1) {
    Scene scene;
    scene.image = {side, side, glm::vec3(0.1f, 0.6f, 0.2f), 1.0f};
    scene.camera.eye = {0, 0, 3};
    scene.render.srgb = srgb;
    scene.samples = samples;
    for (ModelPart& part : parts) scene.objects.push_back({{part}, "", glm::mat4(1.0f)});
    return scene;
}

std::unique_ptr<Renderer> render(const Scene& scene, RendererConfig config = {}) {
    config.samples = scene.samples;
    auto r = std::make_unique<Renderer>(side, side, config);
    draw_scene(*r, scene);
    return r;
}

using test::channel;

float encode(float c, bool srgb) {
    if (!srgb) return c;
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// Alpha too: blends write it.
int largest_difference(const Framebuffer& a, const Framebuffer& b) { return test::largest_difference(a, b, 4); }

TEST_CASE("blend: two overlapping squares blend far then near over the background, in either scene order") {
    const glm::vec3 background(0.1f, 0.6f, 0.2f);
    const glm::vec3 far_color(0.2f, 0.3f, 0.9f), near_color(0.9f, 0.2f, 0.1f);
    const float far_alpha = 0.5f, near_alpha = 0.25f;
    const ModelPart far_part{square(0.0f), glow(far_color, far_alpha)};
    const ModelPart near_part{square(0.5f, 0.4f), glow(near_color, near_alpha)};
    const glm::vec3 over_far = far_color * far_alpha + background * (1 - far_alpha);
    const glm::vec3 expected = near_color * near_alpha + over_far * (1 - near_alpha);
    for (const bool srgb : {false, true}) {
        for (const int samples : {1, 4}) {
            CAPTURE(srgb);
            CAPTURE(samples);
            for (const bool near_first : {false, true}) {
                CAPTURE(near_first);
                const Scene scene = near_first ? scene_of({near_part, far_part}, srgb, samples)
                                               : scene_of({far_part, near_part}, srgb, samples);
                const auto r = render(scene);
                const std::uint32_t center = r->framebuffer().pixel(side / 2, side / 2);
                // Between the near square's edge (about 0.4 of the far
                // square's) and the far one's: the far square alone.
                const std::uint32_t far_only = r->framebuffer().pixel(side / 2 + 16, side / 2);
                // Each 8-bit blend rounds once (two at the center), so 2 steps.
                for (int c = 0; c < 3; ++c) {
                    CHECK(std::abs(channel(center, c) - 255.0f * encode(expected[c], srgb)) <= 2.0f);
                    CHECK(std::abs(channel(far_only, c) - 255.0f * encode(over_far[c], srgb)) <= 1.0f);
                }
                CHECK(channel(center, 3) == 255);
                // Blended parts write no depth.
                CHECK(r->framebuffer().depth()[std::size_t(side / 2) * side + side / 2] == 1.0f);
            }
        }
    }
}

TEST_CASE("blend: objects are sorted, not the parts of one object, which keep their order") {
    const glm::vec3 background(0.1f, 0.6f, 0.2f);
    const glm::vec3 far_color(0.2f, 0.3f, 0.9f), near_color(0.9f, 0.2f, 0.1f);
    const ModelPart far_part{square(0.0f), glow(far_color, 0.5f)};
    const ModelPart near_part{square(0.5f, 0.4f), glow(near_color, 0.25f)};
    // One object whose parts come near first: drawn in that order, so the
    // far part goes over the near one (the contract sorts objects only).
    Scene scene = scene_of({});
    scene.objects.push_back({{near_part, far_part}, "", glm::mat4(1.0f)});
    const glm::vec3 over_near = near_color * 0.25f + background * 0.75f;
    const glm::vec3 expected = far_color * 0.5f + over_near * 0.5f;
    const std::uint32_t center = render(scene)->framebuffer().pixel(side / 2, side / 2);
    for (int c = 0; c < 3; ++c) CHECK(std::abs(channel(center, c) - 255.0f * expected[c]) <= 2.0f);
    // Two objects behind it: the farther one (its box center at z = -2)
    // first, whatever the scene order.
    const ModelPart farther{square(-2.0f, 2.0f), glow(glm::vec3(1.0f, 1.0f, 0.0f), 0.5f)};
    scene.objects.push_back({{farther}, "", glm::mat4(1.0f)});
    const glm::vec3 under = glm::vec3(1.0f, 1.0f, 0.0f) * 0.5f + background * 0.5f;
    const glm::vec3 stacked = far_color * 0.5f + (near_color * 0.25f + under * 0.75f) * 0.5f;
    const std::uint32_t both = render(scene)->framebuffer().pixel(side / 2, side / 2);
    for (int c = 0; c < 3; ++c) CHECK(std::abs(channel(both, c) - 255.0f * stacked[c]) <= 3.0f);
}

TEST_CASE("blend: blended parts come after opaque ones; they are depth-tested and write no depth") {
    const glm::vec3 background(0.1f, 0.6f, 0.2f), glass(0.9f, 0.9f, 0.1f), wall(0.3f, 0.1f, 0.5f);
    // The glass, first in the scene and nearer, is drawn after the wall.
    const ModelPart glass_part{square(0.5f, 0.5f), glow(glass, 0.5f)};
    const ModelPart wall_part{square(0.0f, 1.0f), glow(wall, 1.0f, AlphaMode::opaque)};
    const auto r = render(scene_of({glass_part, wall_part}));
    const std::uint32_t center = r->framebuffer().pixel(side / 2, side / 2);
    for (int c = 0; c < 3; ++c) CHECK(std::abs(channel(center, c) - 255.0f * (0.5f * glass[c] + 0.5f * wall[c])) <= 1);
    // The depth there is the wall's.
    const float wall_depth = r->framebuffer().depth()[std::size_t(side / 2) * side + side / 2];
    CHECK(wall_depth < 1.0f);
    // A blended square behind the wall is hidden by the depth test.
    const ModelPart hidden{square(-0.5f, 0.5f), glow(glass, 0.5f)};
    const auto behind = render(scene_of({hidden, wall_part}));
    CHECK(behind->framebuffer().pixel(side / 2, side / 2) ==
          render(scene_of({wall_part}))->framebuffer().pixel(32, 32));
    // Drawn by hand before an opaque square behind it, the glass leaves no
    // depth: the square then covers it (call order is the renderer's).
    Renderer renderer(side, side);
    FrameSetup setup;
    setup.camera.eye = {0, 0, 3};
    setup.background = background;
    renderer.begin_frame(setup);
    renderer.draw_surface(*glass_part.mesh, glass_part.material, glm::mat4(1.0f));
    renderer.draw_surface(*wall_part.mesh, wall_part.material, glm::mat4(1.0f));
    renderer.end_frame();
    const std::uint32_t covered = renderer.framebuffer().pixel(side / 2, side / 2);
    for (int c = 0; c < 3; ++c) CHECK(std::abs(channel(covered, c) - 255.0f * wall[c]) <= 0.5f);
    CHECK(renderer.framebuffer().depth()[std::size_t(side / 2) * side + side / 2] == wall_depth);
}

TEST_CASE("blend: a tile drawn again by a later batch keeps what blended over its background") {
    // Square b's own triangles come after 40,000 zero-area ones, past the
    // first batch at one thread (32 chunks of 1024): its tiles, where square
    // a blended over the background in the first batch, are reloaded.
    const Mesh a = square_mesh(0.0f, 0.5f, -0.3f), b = square_mesh(0.2f, 0.5f, 0.3f);
    Mesh padded = b;
    padded.indices.assign(3 * 40000, 0);
    padded.indices.insert(padded.indices.end(), b.indices.begin(), b.indices.end());
    const SurfaceMaterial ma = glow({0.9f, 0.2f, 0.1f}, 0.5f), mb = glow({0.1f, 0.3f, 0.9f}, 0.6f);
    for (const int samples : {1, 4}) {
        CAPTURE(samples);
        const auto frame = [&](const Mesh& second) {
            auto r = std::make_unique<Renderer>(side, side, RendererConfig{.threads = 1, .samples = samples});
            FrameSetup setup;
            setup.camera.eye = {0, 0, 3};
            setup.background = {0.1f, 0.6f, 0.2f};
            r->begin_frame(setup);
            r->draw_surface(a, ma, glm::mat4(1.0f));
            r->draw_surface(second, mb, glm::mat4(1.0f));
            r->end_frame();
            return r;
        };
        const auto one_batch = frame(b), two_batches = frame(padded);
        CHECK(std::memcmp(one_batch->framebuffer().color(), two_batches->framebuffer().color(),
                          sizeof(std::uint32_t) * side * side) == 0);
        // Square a alone, blended over the background, left of b.
        CHECK(one_batch->framebuffer().pixel(side / 2 - 14, side / 2) != one_batch->framebuffer().pixel(0, 0));
    }
}

TEST_CASE("blend: blended parts are not in the extra outputs") {
    const ModelPart wall{square(0.0f), glow({0.3f, 0.1f, 0.5f}, 1.0f, AlphaMode::opaque)};
    const ModelPart glass{square(0.5f, 0.5f), glow({0.9f, 0.9f, 0.1f}, 0.5f)};
    for (const int samples : {1, 4}) {
        CAPTURE(samples);
        const Scene scene = scene_of({wall, glass}, false, samples);
        Renderer r(side, side, {.samples = samples});
        draw_scene(r, scene, true, {.depth = true, .object_id = true, .triangle_id = true});
        const std::size_t center = std::size_t(side / 2) * side + side / 2;
        CHECK(r.outputs().object_id[center] == 1);  // the wall, objects[0]
        Renderer only_wall(side, side, {.samples = samples});
        draw_scene(only_wall, scene_of({wall}, false, samples), true, {.depth = true, .object_id = true});
        CHECK(r.outputs().depth[center] == only_wall.outputs().depth[center]);
        // The picture does show the glass.
        CHECK(r.framebuffer().pixel(side / 2, side / 2) != only_wall.framebuffer().pixel(side / 2, side / 2));
    }
}

TEST_CASE("blend: at 4 samples an edge pixel blends only its covered samples") {
    // A blended square and the same square opaque: at every pixel, linear
    // (srgb off), blended - background = a (opaque - background), since a
    // pixel with k of 4 samples covered resolves to background + k/4 of
    // the change either way. Blending per pixel would break it on the edges.
    const glm::vec3 color(0.9f, 0.1f, 0.6f);
    const float a = 0.5f;
    const auto tilted = square(0.0f, 0.7f);
    const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), 0.3f, glm::vec3(0, 0, 1));
    Scene blended = scene_of({{tilted, glow(color, a)}}, false, 4);
    Scene opaque = scene_of({{tilted, glow(color, 1.0f, AlphaMode::opaque)}}, false, 4);
    blended.objects[0].model = opaque.objects[0].model = turn;
    const auto b = render(blended), o = render(opaque);
    const std::uint32_t bg = o->framebuffer().pixel(0, 0);
    int partial = 0;
    for (int i = 0; i < side * side; ++i) {
        const std::uint32_t po = o->framebuffer().color()[i], pb = b->framebuffer().color()[i];
        const int change = channel(po, 0) - channel(bg, 0);
        if (change > 20 && change < 200) ++partial;  // an edge pixel, partly covered
        for (int c = 0; c < 3; ++c)
            CHECK(std::abs(channel(pb, c) - (channel(bg, c) + a * (channel(po, c) - channel(bg, c)))) <= 1.0f);
        CHECK(channel(pb, 3) == 255);
    }
    CHECK(partial > 20);
}

TEST_CASE("blend: over a transparent background the alpha is the blend's, the color straight") {
    const glm::vec3 color(0.8f, 0.4f, 0.2f);
    for (const int samples : {1, 4}) {
        CAPTURE(samples);
        Scene scene = scene_of({{square(0.0f), glow(color, 0.4f)}}, false, samples);
        scene.image.background_alpha = 0.0f;
        const auto r = render(scene);
        const std::uint32_t center = r->framebuffer().pixel(side / 2, side / 2);
        for (int c = 0; c < 3; ++c) CHECK(std::abs(channel(center, c) - 255.0f * color[c]) <= 1);
        CHECK(std::abs(channel(center, 3) - 255.0f * 0.4f) <= 1);
        CHECK(channel(r->framebuffer().pixel(0, 0), 3) == 0);
    }
}

TEST_CASE("blend: blended parts neither cast nor receive shadows") {
    // A floor at y = -1 lit by a shadowed directional light slanting along
    // +x, a square lid at y = 0 above it: an opaque lid's shadow lands a unit
    // along +x, beside the lid as the camera above sees it; a blended one's
    // does not.
    Mesh floor_mesh, lid_mesh;
    floor_mesh.positions = {{-3, -1, -3}, {-3, -1, 3}, {3, -1, 3}, {3, -1, -3}};
    floor_mesh.normals.assign(4, glm::vec3(0, 1, 0));
    floor_mesh.indices = {0, 1, 2, 0, 2, 3};
    lid_mesh.positions = {{-0.5f, 0, -0.5f}, {-0.5f, 0, 0.5f}, {0.5f, 0, 0.5f}, {0.5f, 0, -0.5f}};
    lid_mesh.normals.assign(4, glm::vec3(0, 1, 0));
    lid_mesh.indices = {0, 1, 2, 0, 2, 3};
    const auto floor = share_mesh(floor_mesh), lid = share_mesh(lid_mesh);
    const auto draw = [&](AlphaMode mode) {
        SurfaceMaterial lid_material;
        lid_material.alpha = mode == AlphaMode::blend ? 0.5f : 1.0f;
        lid_material.alpha_mode = mode;
        Scene scene = scene_of({{floor, {}}, {lid, lid_material}});
        scene.camera.eye = {0, 4, 0};
        scene.camera.up = {0, 0, -1};
        scene.lights.push_back(with_color({.type = LightType::directional, .direction = {1, -1, 0}}, glm::vec3(1.0f)));
        scene.lights.back().shadow.enabled = true;
        scene.lights.back().shadow.resolution = 512;
        scene.lights.back().shadow.bias = 0.02f;  // no acne on the floor, lit at 45 degrees
        return render(scene);
    };
    const auto opaque = draw(AlphaMode::opaque), blended = draw(AlphaMode::blend);
    const Framebuffer &o = opaque->framebuffer(), &b = blended->framebuffer();
    const std::uint32_t lit = o.pixel(4, side / 2);  // floor far from the lid
    // The floor where the opaque lid's shadow falls (x = 1 on it, 15 pixels right).
    CHECK(channel(o.pixel(side / 2 + 15, side / 2), 0) < channel(lit, 0) / 2);
    CHECK(std::abs(channel(b.pixel(side / 2 + 15, side / 2), 0) - channel(lit, 0)) <= 1);
    // Lid and floor under it lit alike: their blend is the lit floor's color.
    CHECK(std::abs(channel(b.pixel(side / 2, side / 2), 0) - channel(lit, 0)) <= 1);

    // An opaque square at y = 1 whose shadow falls on the lid (x in [-0.5,
    // 0.5] at y = 0) and on the floor beyond it (x in [0.5, 1.5]): the
    // blended lid receives none, so over the lit floor under it it stays lit.
    Mesh occluder_mesh = lid_mesh;
    for (glm::vec3& p : occluder_mesh.positions) p += glm::vec3(-1.0f, 1.0f, 0.0f);
    const auto occluder = share_mesh(occluder_mesh);
    SurfaceMaterial glass;
    glass.alpha = 0.5f;
    glass.alpha_mode = AlphaMode::blend;
    Scene scene = scene_of({{floor, {}}, {lid, glass}, {occluder, {}}});
    scene.camera.eye = {0, 4, 0};
    scene.camera.up = {0, 0, -1};
    scene.lights.push_back(with_color({.type = LightType::directional, .direction = {1, -1, 0}}, glm::vec3(1.0f)));
    scene.lights.back().shadow = {.enabled = true, .resolution = 512, .bias = 0.02f};
    const auto shaded = render(scene);
    const std::uint32_t floor_lit = shaded->framebuffer().pixel(4, 4);  // the floor at z = -1.8, in no shadow
    CHECK(std::abs(channel(shaded->framebuffer().pixel(side / 2 + 4, side / 2), 0) - channel(floor_lit, 0)) <= 1);
}

TEST_CASE("blend: coverage and depth are bit-identical across ISAs and thread counts, colors within 1") {
    // Overlapping blended squares of different depths and angles over an
    // opaque one, at 1 and 4 samples, sRGB on and off.
    std::vector<ModelPart> parts;
    parts.push_back({square(-0.3f, 1.0f), glow({0.4f, 0.5f, 0.6f}, 1.0f, AlphaMode::opaque)});
    for (int i = 0; i < 5; ++i) {
        Mesh mesh = square_mesh(0.1f * float(i), 0.45f, -0.6f + 0.3f * float(i));
        mesh.colors.assign(4, glm::vec4(1.0f, 0.9f, 0.8f, 0.9f));
        ModelPart p{share_mesh(std::move(mesh)),
                    glow({0.2f * float(i), 0.9f - 0.15f * float(i), 0.5f}, 0.2f + 0.15f * float(i))};
        p.transform = glm::rotate(glm::mat4(1.0f), 0.2f * float(i), glm::vec3(0.3f, 1.0f, 0.4f));
        parts.push_back(p);
    }
    for (const bool srgb : {false, true}) {
        for (const int samples : {1, 4}) {
            CAPTURE(srgb);
            CAPTURE(samples);
            const Scene scene = scene_of(parts, srgb, samples);
            const auto reference = render(scene, {.isa = Isa::scalar, .threads = 1});
            for (const int threads : {1, 3}) {
                CAPTURE(threads);
                const auto r = render(scene, {.isa = Isa::automatic, .threads = threads});
                CHECK(std::memcmp(reference->framebuffer().depth(), r->framebuffer().depth(),
                                  sizeof(float) * side * side) == 0);
                CHECK(largest_difference(reference->framebuffer(), r->framebuffer()) <= 1);
            }
            const auto again = render(scene, {.threads = 2});
            const auto more = render(scene, {.threads = 3});
            CHECK(std::memcmp(again->framebuffer().color(), more->framebuffer().color(),
                              sizeof(std::uint32_t) * side * side) == 0);
        }
    }
}

}  // namespace
}  // namespace raster

namespace raster {
namespace {

TEST_CASE("blend: demos/scenes/glass.json, textured and blended, draws alike on every ISA and thread count") {
    Scene scene = load_scene(std::string(RASTER_SOURCE_DIR) + "/demos/scenes/glass.json");
    CHECK(scene.materials.at("red_glass").alpha_mode == AlphaMode::blend);
    CHECK(scene.materials.at("checker_floor").diffuse_map);
    for (const int samples : {1, 4}) {
        CAPTURE(samples);
        scene.samples = samples;
        const auto frame = [&](RendererConfig config) {
            config.samples = samples;
            auto r = std::make_unique<Renderer>(160, 90, config);
            draw_scene(*r, scene);
            return r;
        };
        const auto reference = frame({.isa = Isa::scalar, .threads = 1}), r = frame({.threads = 3});
        CHECK(std::memcmp(reference->framebuffer().depth(), r->framebuffer().depth(), sizeof(float) * 160 * 90) == 0);
        CHECK(largest_difference(reference->framebuffer(), r->framebuffer()) <= 1);
    }
}

}  // namespace
}  // namespace raster
