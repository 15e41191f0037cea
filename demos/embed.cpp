// The smallest complete program using the library: no scene file, no demo
// helpers. Writes OUT_DIR/embed.png (OUT_DIR: the first argument, or out).
#include <exception>
#include <filesystem>
#include <iostream>

#include <raster/image_io.hpp>
#include <raster/mesh_io.hpp>
#include <raster/renderer.hpp>

int main(int argc, char** argv) {
    try {
        const std::filesystem::path out = argc > 1 ? argv[1] : "out";
        std::filesystem::create_directories(out);

        const raster::Mesh sphere = raster::make_sphere(1.0f, 32, 64);
        const raster::Light lights[] = {
            {.type = raster::LightType::ambient, .ambient = {0.1f, 0.1f, 0.1f}},
            {.type = raster::LightType::point, .position = {2, 3, 2}, .diffuse = {1, 1, 1}, .specular = {1, 1, 1}},
        };
        const raster::Material material{.diffuse = {0.8f, 0.4f, 0.3f}, .specular = {0.5f, 0.5f, 0.5f}};

        raster::Renderer renderer(320, 240);
        // Default options: Phong shading and reflection, back faces culled.
        renderer.begin_frame({.camera = {.eye = {0, 0.5f, 3}}, .lights = lights, .options = {}});
        renderer.draw(sphere, material, glm::mat4(1.0f));
        renderer.end_frame();
        raster::write_png(renderer.framebuffer(), out / "embed.png");
    } catch (const std::exception& e) {  // raster::Error says which file and why
        std::cerr << "embed: " << e.what() << '\n';
        return 1;
    }
}
