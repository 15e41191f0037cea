#include "io/crc32.hpp"

#include <array>
#include <cstddef>

#if RASTER_CRC32_PCLMUL
#include <cpuid.h>
#endif

namespace raster::io {
namespace {

// Slicing-by-16 (Kounavis and Berry, "Novel Table Lookup-Based Algorithms
// for High-Performance CRC Generation", IEEE Trans. Computers 57(11),
// 2008): tables[k][b] is the register after byte b and then k zero bytes,
// starting from 0. By linearity, the register after 16 bytes is the XOR of
// each byte's entry (byte i moved on by 15 - i zeros), with the old
// register XORed into the first four bytes. 16 KiB, built by the compiler.
using Tables = std::array<std::array<std::uint32_t, 256>, 16>;

constexpr Tables make_tables() {
    Tables tables{};
    for (std::uint32_t byte = 0; byte < 256; ++byte) {
        std::uint32_t r = byte;
        for (int bit = 0; bit < 8; ++bit) r = (r >> 1) ^ ((r & 1u) != 0 ? crc32_polynomial : 0u);
        tables[0][byte] = r;
    }
    for (std::size_t k = 1; k < tables.size(); ++k)
        for (std::size_t byte = 0; byte < 256; ++byte)
            tables[k][byte] = (tables[k - 1][byte] >> 8) ^ tables[0][tables[k - 1][byte] & 0xffu];
    return tables;
}

constexpr Tables tables = make_tables();

// Four bytes as the little-endian word they are in the register (byte 0
// lowest) on any host.
std::uint32_t load_le32(const unsigned char* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

// Byte `i` (0 = lowest) of the 16-byte step's word `word`, moved on by the
// zeros that follow it in the step.
std::uint32_t entry(std::uint32_t word, int word_index, int i) {
    return tables[std::size_t(15 - 4 * word_index - i)][(word >> (8 * i)) & 0xffu];
}

}  // namespace

std::uint32_t crc32_update_portable(std::uint32_t crc, std::span<const unsigned char> bytes) {
    std::uint32_t r = ~crc;
    const unsigned char* p = bytes.data();
    std::size_t n = bytes.size();
    for (; n >= 16; n -= 16, p += 16) {
        const std::uint32_t words[4] = {r ^ load_le32(p), load_le32(p + 4), load_le32(p + 8), load_le32(p + 12)};
        r = 0;
        for (int w = 0; w < 4; ++w)
            r ^= entry(words[w], w, 0) ^ entry(words[w], w, 1) ^ entry(words[w], w, 2) ^ entry(words[w], w, 3);
    }
    for (; n > 0; --n) r = (r >> 8) ^ tables[0][(r ^ *p++) & 0xffu];
    return ~r;
}

std::uint32_t crc32_update(std::uint32_t crc, std::span<const unsigned char> bytes) {
#if RASTER_CRC32_PCLMUL
    // cpuid leaf 1, ECX bit 1; the XMM registers it works on are x86-64's
    // baseline, saved by every 64-bit OS.
    static const bool pclmul = [] {
        unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
        return __get_cpuid(1, &eax, &ebx, &ecx, &edx) != 0 && (ecx & bit_PCLMUL) != 0;
    }();
    if (pclmul) return crc32_update_pclmul(crc, bytes);
#endif
    return crc32_update_portable(crc, bytes);
}

}  // namespace raster::io
