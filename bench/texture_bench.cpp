// Textured against untextured per-pixel Phong (issue 18: textured, trilinear,
// at least 50% of the untextured throughput): a sphere filling most of a
// 1280x720 image, one point light and an ambient one, drawn plain, with a
// 512x512 sRGB diffuse map (bilinear, trilinear; repeated 8 x 4 times over
// the sphere, so its rim minifies), and with vertex colors alone, per ISA
// on one thread (CPU time, as frame_bench); and the vertex-colored sphere
// Gouraud-shaded, whose vertices are lit in two parts (docs/textures.md).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "benchmarks.hpp"
#include "raster/mesh_io.hpp"

namespace raster::bench {

namespace {

constexpr int stacks = 128, slices = 256;

// The sphere with the format's texture coordinates (j / slices, 1 - i / stacks), scaled by (8, 4).
Mesh textured_sphere() {
    Mesh mesh = make_sphere(1.0f, stacks, slices);
    // The primitive's own coordinates wrap once; these repeat the texture.
    mesh.uvs.clear();
    for (int i = 0; i <= stacks; ++i)
        for (int j = 0; j <= slices; ++j)
            mesh.uvs.push_back({8.0f * float(j) / slices, 4.0f * (1.0f - float(i) / stacks)});
    return mesh;
}

std::shared_ptr<const Texture> noise_texture(TextureFilter filter) {
    constexpr int size = 512;
    std::vector<std::uint8_t> rgba(std::size_t(size) * size * 4);
    std::uint32_t state = 1;
    for (std::size_t i = 0; i < rgba.size(); ++i) {
        state = state * 1664525u + 1013904223u;
        rgba[i] = i % 4 == 3 ? 255 : std::uint8_t(state >> 24);
    }
    return std::make_shared<Texture>(make_texture(size, size, rgba, true, filter));
}

enum class Variant { plain, bilinear, trilinear, vertex_colors, gouraud_vertex_colors };

void register_variant(Variant variant, const char* name) {
    for (const Isa isa : isas) {
        const std::string full = std::string("textured_phong/") + name + "/" + to_string(isa);
        benchmark::RegisterBenchmark(full.c_str(), [variant, isa](benchmark::State& state) {
            if (!isa_available(isa)) {
                state.SkipWithError("ISA not available");
                return;
            }
            Mesh mesh = textured_sphere();
            SurfaceMaterial material;
            material.shading.specular = glm::vec3(0.4f);
            if (variant == Variant::bilinear) material.diffuse_map = noise_texture(TextureFilter::bilinear);
            if (variant == Variant::trilinear) material.diffuse_map = noise_texture(TextureFilter::trilinear);
            if (variant == Variant::vertex_colors || variant == Variant::gouraud_vertex_colors)
                mesh.colors.assign(mesh.positions.size(), glm::vec4(0.9f, 0.7f, 0.5f, 1.0f));
            const std::vector<Light> lights{
                {.type = LightType::ambient, .ambient = glm::vec3(0.1f)},
                with_color({.type = LightType::point, .position = {2, 3, 4}}, glm::vec3(0.9f)),
            };
            FrameSetup setup;
            setup.camera.eye = {0, 0, 2.6f};
            setup.lights = lights;
            if (variant == Variant::gouraud_vertex_colors) setup.options.shading = Shading::gouraud;
            Renderer renderer(1280, 720, {.isa = isa, .threads = 1});
            for (auto _ : state) {
                renderer.begin_frame(setup);
                renderer.draw_surface(mesh, material, glm::mat4(1.0f));
                renderer.end_frame();
                benchmark::DoNotOptimize(renderer.framebuffer().color());
            }
            state.counters["pixels_shaded"] = double(renderer.stats().pixels_shaded);
            state.counters["frames"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
        })->Unit(benchmark::kMillisecond);
    }
}

}  // namespace

void register_texture_benchmarks() {
    register_variant(Variant::plain, "plain");
    register_variant(Variant::bilinear, "bilinear");
    register_variant(Variant::trilinear, "trilinear");
    register_variant(Variant::vertex_colors, "vertex_colors");
    register_variant(Variant::gouraud_vertex_colors, "gouraud_vertex_colors");
}

}  // namespace raster::bench
