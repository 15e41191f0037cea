// Adler-32 (RFC 1950 8.2) for the PNG writer (png.cpp), internal: zlib's
// adler32 sums a byte at a time, about 0.3 ns a byte here, which was a sixth
// of write_png's time once deflate had become cheap; this one sums 16 bytes
// at a time with SSE2 (x86-64's baseline), about 4x faster, and is zlib's
// elsewhere.
#pragma once

#include <cstdint>
#include <span>

namespace raster::io {

// The Adler-32 of the bytes that gave `adler` followed by `bytes` (1 for
// none), as zlib's adler32(adler, bytes, size) computes it.
std::uint32_t adler32_update(std::uint32_t adler, std::span<const unsigned char> bytes);

}  // namespace raster::io
