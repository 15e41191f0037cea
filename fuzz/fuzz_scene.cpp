// libFuzzer target: the scene reader (raster::parse_scene). Any byte string
// must either give a scene that passes the format's own checks or be refused
// with raster::InputError; anything else (another exception, a crash, a
// sanitizer report, a hang, unbounded memory) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "raster/error.hpp"
#include "raster/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        // OBJ paths resolve next to this (absent) file: the working directory.
        const raster::Scene scene = raster::parse_scene(text, "fuzz-scene.json");
        // What the reader promises about a scene it accepts.
        if (scene.image.width < 1 || scene.image.width > raster::max_image_side || scene.image.height < 1 ||
            scene.image.height > raster::max_image_side || scene.objects.empty())
            std::abort();
        for (const raster::SceneObject& object : scene.objects) {
            if (object.parts.empty()) std::abort();
            for (const raster::ModelPart& part : object.parts)
                if (!part.mesh || part.mesh->indices.size() % 3 != 0) std::abort();
        }
    } catch (const raster::InputError&) {}
    return 0;
}
