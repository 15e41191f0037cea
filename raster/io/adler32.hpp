// Adler-32 (RFC 1950 8.2) for the PNG writer (png.cpp), internal: zlib's
// adler32 sums a byte at a time, about 0.3 ns a byte here, which was a sixth
// of write_png's time once deflate had become cheap; this one sums 16 bytes
// at a time with SSE2 (x86-64's baseline), about 4x faster, and a byte at a
// time elsewhere.
#pragma once

#include <cstdint>
#include <span>

namespace raster::io {

// The Adler-32 of the bytes that gave `adler` followed by `bytes` (1 for
// none), as zlib's adler32(adler, bytes, size) computes it.
std::uint32_t adler32_update(std::uint32_t adler, std::span<const unsigned char> bytes);

// The same a byte at a time, for every CPU: adler32_update where SSE2 is
// missing, and exposed so that the tests check it where SSE2 is there too.
std::uint32_t adler32_update_portable(std::uint32_t adler, std::span<const unsigned char> bytes);

// The Adler-32 of A followed by B from A's (`first`), B's (`second`) and
// B's length, as zlib's adler32_combine computes it: the PNG writer sums
// the parts it deflates on several threads separately.
std::uint32_t adler32_combine(std::uint32_t first, std::uint32_t second, std::uint64_t second_length);

}  // namespace raster::io
