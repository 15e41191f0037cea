// Image tests: every scene in tests/scenes/ is rendered and compared with its
// golden PNG in tests/golden/. The goldens are our own scalar renders, looked
// at by a person before they were committed; the tolerance allows the last-bit
// differences another compiler or ISA may introduce in shading (colors within
// 1/255 per channel are promised across backends), but no coverage change of
// any size: at most 0.1% of pixels may differ at all, none by more than 2.
//
// Regenerate: RASTER_UPDATE_GOLDEN=1 build/bin/raster_tests -ts=images
#include <cstdlib>
#include <filesystem>
#include <string>

#include <doctest/doctest.h>
#include <stb/stb_image.h>

#include "raster/image_io.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path source_dir = RASTER_SOURCE_DIR;

struct Diff {
    long differing = 0;  // pixels with any channel different
    int max_channel = 0;
};

Diff compare(const raster::Framebuffer& fb, const unsigned char* golden) {
    Diff d;
    const auto* ours = reinterpret_cast<const unsigned char*>(fb.color());
    const long pixels = long(fb.width()) * fb.height();
    for (long p = 0; p < pixels; ++p) {
        int worst = 0;
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int(ours[p * 4 + c]) - int(golden[p * 4 + c])));
        if (worst > 0) ++d.differing;
        d.max_channel = std::max(d.max_channel, worst);
    }
    return d;
}

}  // namespace

TEST_SUITE("images") {
    TEST_CASE("every test scene matches its golden image") {
        const bool update = std::getenv("RASTER_UPDATE_GOLDEN") != nullptr;
        int scenes = 0;
        for (const auto& entry : fs::directory_iterator(source_dir / "tests/scenes")) {
            if (entry.path().extension() != ".json") continue;
            ++scenes;
            const std::string name = entry.path().stem().string();
            CAPTURE(name);
            const raster::Scene scene = raster::load_scene(entry.path());
            raster::Renderer renderer(scene.image.width, scene.image.height);
            raster::draw_scene(renderer, scene);
            const fs::path golden = source_dir / "tests/golden" / (name + ".png");
            if (update) {
                raster::write_png(renderer.framebuffer(), golden);
                continue;
            }
            int w = 0, h = 0, channels = 0;
            unsigned char* pixels = stbi_load(golden.c_str(), &w, &h, &channels, 4);
            REQUIRE_MESSAGE(pixels != nullptr, "missing golden image " << golden);
            REQUIRE(w == scene.image.width);
            REQUIRE(h == scene.image.height);
            const Diff d = compare(renderer.framebuffer(), pixels);
            stbi_image_free(pixels);
            MESSAGE(name << ": " << d.differing << " pixels differ, max channel difference " << d.max_channel);
            CHECK(d.max_channel <= 2);
            CHECK(d.differing <= long(w) * h / 1000);
        }
        CHECK(scenes >= 6);
    }
}
