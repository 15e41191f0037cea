// check_png [--min-colors N] FILE...: exits 1 (naming the file and the
// reason) unless every FILE is a readable PNG with at least N distinct RGBA
// colors (default 2, i.e. not blank). The demo tests use it on the pictures
// the demos write; a sheet's background and captions alone make a handful of
// colors, so they ask for more, which only rendered shading provides.
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <unordered_set>

#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#include <stb_image.h>

namespace {

// Returns an empty string if `file` passes, else why not.
std::string check(const char* file, std::size_t min_colors) {
    int width = 0, height = 0, channels = 0;
    unsigned char* pixels = stbi_load(file, &width, &height, &channels, 4);
    if (!pixels) return std::string("cannot read a PNG: ") + stbi_failure_reason();
    std::unordered_set<std::uint32_t> colors;
    for (std::size_t i = 0; i < std::size_t(width) * std::size_t(height) && colors.size() < min_colors; ++i) {
        std::uint32_t rgba;
        std::memcpy(&rgba, pixels + 4 * i, 4);
        colors.insert(rgba);
    }
    stbi_image_free(pixels);
    if (colors.size() < min_colors)
        return std::to_string(width) + "x" + std::to_string(height) + " image has " + std::to_string(colors.size()) +
               " distinct colors, expected at least " + std::to_string(min_colors);
    return {};
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t min_colors = 2;
    int first = 1;
    if (argc > 2 && std::strcmp(argv[1], "--min-colors") == 0) {
        const char* value = argv[2];
        const auto [end, error] = std::from_chars(value, value + std::strlen(value), min_colors);
        if (error != std::errc() || *end != '\0' || min_colors < 1) {
            std::fprintf(stderr, "check_png: --min-colors: expected a positive integer, got \"%s\"\n", value);
            return 2;
        }
        first = 3;
    }
    if (first >= argc) {
        std::fprintf(stderr, "usage: check_png [--min-colors N] FILE...\n");
        return 2;
    }
    int failures = 0;
    for (int i = first; i < argc; ++i) {
        const std::string problem = check(argv[i], min_colors);
        if (!problem.empty()) {
            std::fprintf(stderr, "%s: %s\n", argv[i], problem.c_str());
            ++failures;
        }
    }
    return failures == 0 ? 0 : 1;
}
