#include "pipeline/color.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "simd/scalar.hpp"

namespace raster::pipeline {

std::int32_t srgb_encode8_reference(float c) {
    const float encoded = c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return static_cast<std::int32_t>(std::nearbyint(encoded * 255.0f));
}

namespace {

SrgbTable build_srgb_table() {
    constexpr std::int32_t span = 1 << SrgbTable::low_bits;
    const std::int32_t one = std::bit_cast<std::int32_t>(1.0f);
    const auto reference = [](std::int32_t bits) { return srgb_encode8_reference(std::bit_cast<float>(bits)); };
    // The curve's 255 steps: steps[v - 1] the bits of the least float the
    // reference encodes as v or more. Each is searched for near the real
    // curve's crossing of v - 1/2 (where sRGB decodes it), which lies within
    // a few floats of it, so a search takes about 10 evaluations, not 30.
    std::int32_t steps[255];
    for (int v = 1; v <= 255; ++v) {
        const double y = (v - 0.5) / 255.0;
        const double c = y <= 0.04045 ? y / 12.92 : std::pow((y + 0.055) / 1.055, 2.4);
        const std::int32_t guess = std::bit_cast<std::int32_t>(float(c));
        // The bracket (lo, hi], widened until reference(lo) < v <= reference(hi).
        std::int32_t lo = guess, hi = guess;
        for (std::int32_t width = 64; lo > 0 && reference(lo) >= v; width *= 2) lo = std::max(guess - width, 0);
        for (std::int32_t width = 64; hi <= one && reference(hi) < v; width *= 2) hi = std::min(guess + width, one + 1);
        while (hi - lo > 1) {
            const std::int32_t mid = lo + (hi - lo) / 2;
            if (reference(mid) >= v) hi = mid;
            else lo = mid;
        }
        steps[v - 1] = hi;
    }
    SrgbTable table{};
    int below = 0;  // the steps at or before the entry's first float
    for (int i = 0; i < SrgbTable::entries; ++i) {
        const std::int32_t begin = SrgbTable::first + i * span;
        const std::int32_t end = std::min(begin + span, one + 1);
        while (below < 255 && steps[below] <= begin) ++below;
        int inside = below;
        while (inside < 255 && steps[inside] < end) ++inside;
        if (inside - below > 1) throw std::logic_error("srgb_table: an entry holds two steps of the curve");
        const std::int32_t step = inside > below ? steps[below] - begin : span;
        table.entry[i] = below * span + (span - step);
    }
    for (int e = -9; e <= 0; ++e) table.binade_scale[e + 9] = float(255.0 * 1.055 * std::exp2(5.0 * e / 12.0));
    return table;
}

}  // namespace

const SrgbTable& srgb_table() {
    static const SrgbTable table = build_srgb_table();
    return table;
}

const SrgbDecodeTable& srgb_decode8_table() {
    static const SrgbDecodeTable table = [] {
        SrgbDecodeTable t{};
        for (int i = 0; i < 256; ++i) {
            const double c = double(i) / 255.0;
            t.bits[i] =
                std::bit_cast<std::int32_t>(float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4)));
        }
        return t;
    }();
    return table;
}

std::uint32_t pack_color(const glm::vec3& color, bool srgb) {
    const SrgbTable& table = srgb_table();
    const auto channel = [srgb, &table](float v) {
        v = std::clamp(std::isnan(v) ? 0.0f : v, 0.0f, 1.0f);
        if (srgb) return std::uint32_t(srgb_encode8_by_table<1>(v, table).v);
        return static_cast<std::uint32_t>(std::nearbyint(v * 255.0f));
    };
    return channel(color.x) | channel(color.y) << 8 | channel(color.z) << 16 | 0xff000000u;
}

}  // namespace raster::pipeline
