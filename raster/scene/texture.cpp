// Textures (mesh_io.hpp): PNG and JPEG decoding with stb_image, the sRGB
// decode and the mipmap chain of docs/scene-format.md, "Textures and vertex
// colors", built once at load so that sampling only filters.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "pipeline/color.hpp"
#include "raster/error.hpp"
#include "raster/mesh_io.hpp"
#include "scene/mesh_reading.hpp"
#include "scene/text_file.hpp"
#include "scene/texture.hpp"

// Static, so that these definitions stay inside this file: a program that
// links Raster may have its own stb_image (the tests do).
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#define STBI_MAX_DIMENSIONS 8192  // max_texture_side: a larger header is refused before any allocation
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb/stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace raster {
namespace {

static_assert(STBI_MAX_DIMENSIONS == max_texture_side);

// Level k + 1 from level k: the 2 x 2 box, the last column or row of an odd
// size dropped (the format's rule).
TextureLevel half(const TextureLevel& level) {
    TextureLevel next{std::max(1, level.width / 2), std::max(1, level.height / 2), {}, {}};
    next.texels.resize(std::size_t(next.width) * std::size_t(next.height));
    const auto at = [&](int i, int j) {
        return level.texels[std::size_t(j) * std::size_t(level.width) + std::size_t(i)];
    };
    for (int j = 0; j < next.height; ++j) {
        const int j0 = std::min(2 * j, level.height - 1), j1 = std::min(2 * j + 1, level.height - 1);
        for (int i = 0; i < next.width; ++i) {
            const int i0 = std::min(2 * i, level.width - 1), i1 = std::min(2 * i + 1, level.width - 1);
            next.texels[std::size_t(j) * std::size_t(next.width) + std::size_t(i)] =
                (at(i0, j0) + at(i1, j0) + at(i0, j1) + at(i1, j1)) * 0.25f;
        }
    }
    return next;
}

std::string size_text(int width, int height) { return std::to_string(width) + " x " + std::to_string(height); }

bool within_limits(int width, int height) {
    return width >= 1 && height >= 1 && width <= max_texture_side && height <= max_texture_side &&
           std::size_t(width) * std::size_t(height) <= max_texture_texels;
}

// stb_image grows a PNG's compressed data to the length a chunk claims
// (up to 1 GiB) before it sees the file end, so a few hundred hostile bytes
// could cost a gigabyte: every chunk must fit in the bytes first. And an
// empty IDAT chunk first makes it memcpy to a null pointer (undefined,
// though it copies nothing): empty IDAT chunks, which hold no data, are
// left out of `kept`, a copy made only then. A PNG must end with its IEND
// chunk. Returns "" or what is wrong.
std::string check_png_chunks(std::string_view bytes, std::string& kept) {
    static constexpr std::string_view signature("\x89PNG\r\n\x1a\n", 8);
    if (bytes.substr(0, 8) != signature) return "";
    std::size_t offset = 8;
    while (offset + 12 <= bytes.size()) {
        const auto length = std::size_t(scene::load_number<std::uint32_t>(bytes, offset, true));
        if (length > bytes.size() - offset - 12) {
            return "a PNG chunk of " + std::to_string(length) + " bytes at byte " + std::to_string(offset) +
                   ", past the end of the " + std::to_string(bytes.size()) + " bytes";
        }
        const std::string_view type = bytes.substr(offset + 4, 4);
        if (length == 0 && type == "IDAT") {
            if (kept.empty()) kept.assign(bytes.substr(0, offset));
        } else if (!kept.empty()) {
            kept.append(bytes.substr(offset, 12 + length));
        }
        if (type == "IEND") return "";
        offset += 12 + length;
    }
    // Cut short: stb_image would read the missing bytes as zeros (an empty
    // chunk of type 0, or an empty IDAT).
    return "a PNG whose chunks end at byte " + std::to_string(offset) + " of " + std::to_string(bytes.size()) +
           " without an IEND chunk";
}

}  // namespace

Texture make_texture(int width, int height, std::span<const std::uint8_t> rgba, bool srgb, TextureFilter filter,
                     TextureWrap wrap_s, TextureWrap wrap_t) {
    if (!within_limits(width, height)) {
        throw Error("make_texture: expected sides from 1 to " + std::to_string(max_texture_side) + " and at most " +
                    std::to_string(max_texture_texels) + " texels, got " + size_text(width, height));
    }
    const std::size_t texels = std::size_t(width) * std::size_t(height);
    if (rgba.size() != 4 * texels) {
        throw Error("make_texture: expected " + std::to_string(4 * texels) + " bytes (RGBA8 " +
                    size_text(width, height) + "), got " + std::to_string(rgba.size()));
    }
    Texture texture;
    texture.filter = filter;
    texture.wrap_s = wrap_s;
    texture.wrap_t = wrap_t;
    texture.srgb = srgb;
    TextureLevel base{width, height, std::vector<glm::vec4>(texels), {}};
    // Each channel's linear value by a table, chosen once.
    const pipeline::SrgbDecodeTable& decode = pipeline::srgb_decode8_table();
    std::array<float, 256> unorm{}, color{};
    for (int c = 0; c < 256; ++c) {
        unorm[std::size_t(c)] = float(c) / 255.0f;
        color[std::size_t(c)] = srgb ? decode[c] : unorm[std::size_t(c)];
    }
    for (int y = 0; y < height; ++y) {
        // Image row y (from the top) is OpenGL's row height - 1 - y.
        const std::uint8_t* row = rgba.data() + std::size_t(y) * std::size_t(width) * 4;
        glm::vec4* out = base.texels.data() + std::size_t(height - 1 - y) * std::size_t(width);
        for (int x = 0; x < width; ++x) {
            const std::uint8_t* t = row + 4 * std::size_t(x);
            out[x] = {color[t[0]], color[t[1]], color[t[2]], unorm[t[3]]};
        }
    }
    texture.levels.push_back(std::move(base));
    if (filter == TextureFilter::trilinear) {
        while (texture.levels.back().width > 1 || texture.levels.back().height > 1) {
            texture.levels.push_back(half(texture.levels.back()));
        }
    }
    pack_texture_levels(texture);
    return texture;
}

void pack_texture_levels(Texture& texture) {
    // Rounded half up, as lround rounds these non-negative values (equal for
    // every float in [0, 1]: docs/textures.md), in float steps that
    // vectorize: the product's floor is its truncation, and its fraction is
    // exact. A NaN channel packs as 0.
    const auto unorm16 = [](float c) {
        const float p = std::min(1.0f, std::max(0.0f, c)) * 65535.0f;
        const auto floor = std::int32_t(p);
        return std::uint32_t(floor + std::int32_t(p - float(floor) >= 0.5f));
    };
    for (TextureLevel& level : texture.levels) {
        // Word k packs channels 2k and 2k + 1 of the texels read as floats (R | G << 16, B | A << 16).
        level.packed.resize(2 * level.texels.size());
        const float* channels = &level.texels.data()->r;
        for (std::size_t k = 0; k < level.packed.size(); ++k)
            level.packed[k] = unorm16(channels[2 * k]) | unorm16(channels[2 * k + 1]) << 16;
    }
}

Texture decode_texture(std::string_view bytes, const std::string& source, const std::string& place, bool srgb,
                       TextureFilter filter, TextureWrap wrap_s, TextureWrap wrap_t) {
    const auto fail = [&](const std::string& message) {
        return InputError(source, place, "expected a PNG or JPEG image, " + message);
    };
    if (bytes.empty()) throw fail("got no bytes");
    if (bytes.size() > std::size_t(INT32_MAX)) throw fail("got more than 2^31 bytes");
    std::string kept;
    if (const std::string bad = check_png_chunks(bytes, kept); !bad.empty()) throw fail("got " + bad);
    if (!kept.empty()) bytes = kept;
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int length = int(bytes.size());
    int width = 0, height = 0, channels = 0;
    // The header first, so that a hostile size is refused before decoding.
    if (!stbi_info_from_memory(data, length, &width, &height, &channels)) {
        throw fail(std::string("got data stb_image cannot read (") + stbi_failure_reason() + ")");
    }
    if (!within_limits(width, height)) {
        throw fail("of sides at most " + std::to_string(max_texture_side) + " and at most " +
                   std::to_string(max_texture_texels) + " texels, got " + size_text(width, height));
    }
    const std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
        stbi_load_from_memory(data, length, &width, &height, &channels, 4), &stbi_image_free);
    if (!pixels) throw fail(std::string("got a broken image (") + stbi_failure_reason() + ")");
    Texture texture = make_texture(width, height, {pixels.get(), std::size_t(width) * std::size_t(height) * 4}, srgb,
                                   filter, wrap_s, wrap_t);
    texture.source = place == "image" ? source : source + ": " + place;
    return texture;
}

Texture load_texture(const std::filesystem::path& file, bool srgb, TextureFilter filter, std::uintmax_t max_bytes) {
    const std::string bytes = scene::read_text_file(file, max_bytes != 0 ? max_bytes : max_obj_file_bytes);
    return decode_texture(bytes, file.string(), "image", srgb, filter, TextureWrap::repeat, TextureWrap::repeat);
}

}  // namespace raster
