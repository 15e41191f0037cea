// Comparing two frames' colors, in 8-bit steps.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "raster/framebuffer.hpp"

namespace raster::test {

// Channel c (0 red to 3 alpha) of a packed RGBA8 color (Framebuffer::color).
inline int channel(std::uint32_t rgba, int c) { return int(rgba >> (8 * c) & 0xff); }

// The largest difference of the first `channels` channels over two frames of one size.
inline int largest_difference(const Framebuffer& a, const Framebuffer& b, int channels) {
    int worst = 0;
    for (std::size_t i = 0; i < std::size_t(a.width()) * std::size_t(a.height()); ++i)
        for (int c = 0; c < channels; ++c)
            worst = std::max(worst, std::abs(channel(a.color()[i], c) - channel(b.color()[i], c)));
    return worst;
}

}  // namespace raster::test
