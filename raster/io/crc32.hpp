// CRC-32 (ISO-HDLC: reflected polynomial 0xEDB88320, initial and final
// complement) for the PNG writer's chunks (ISO/IEC 15948 5.5; png.cpp),
// internal: the writer checks every compressed byte, so it folds 64 bytes
// at a time with carry-less multiplies (PCLMULQDQ) where the CPU has them
// and else reads 16 bytes a step through precomputed tables.
#pragma once

#include <cstdint>
#include <span>

namespace raster::io {

// x^32 + x^26 + x^23 + x^22 + x^16 + x^12 + x^11 + x^10 + x^8 + x^7 + x^5 +
// x^4 + x^2 + x + 1 with bit 31 for x^0: the CRC register holds the
// remainder reflected, so that a byte's first bit is its lowest (PNG 5.5).
inline constexpr std::uint32_t crc32_polynomial = 0xedb88320u;

// The CRC-32 of the bytes that gave `crc` followed by `bytes` (0 for none),
// as zlib's crc32(crc, bytes, size) computes it. Uses PCLMULQDQ if this
// build and the CPU (cpuid) have it.
std::uint32_t crc32_update(std::uint32_t crc, std::span<const unsigned char> bytes);

// The same by tables alone (slicing-by-16), for every CPU; crc32_update's
// fallback, and exposed so that the tests check it on machines with
// PCLMULQDQ too.
std::uint32_t crc32_update_portable(std::uint32_t crc, std::span<const unsigned char> bytes);

// The same by PCLMULQDQ: defined only where RASTER_CRC32_PCLMUL is set
// (x86-64, io/crc32_pclmul.cpp), and to be called only on a CPU that has it.
std::uint32_t crc32_update_pclmul(std::uint32_t crc, std::span<const unsigned char> bytes);

}  // namespace raster::io
