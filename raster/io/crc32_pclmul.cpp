// CRC-32 by folding with carry-less multiplies (Gopal et al., "Fast CRC
// Computation for Generic Polynomials Using PCLMULQDQ Instruction", Intel,
// 2009), compiled with -mpclmul alone (raster/CMakeLists.txt) and called
// only where cpuid reports PCLMULQDQ (crc32.cpp). Four 128-bit accumulators
// take 64 bytes a step; at the end they are folded into one, whose 16 bytes
// have the same CRC register (from 0) as everything read, and the tables
// finish those and the last bytes.
#include <cstddef>

#include <emmintrin.h>
#include <wmmintrin.h>

#include "io/crc32.hpp"

namespace raster::io {
namespace {

// x^n mod P, reflected as the register holds it, one bit up: PCLMULQDQ's
// product of two reflected 64-bit halves is their reflected 127-bit product,
// one bit short of the 128-bit order (Gopal et al., section 4).
constexpr long long power_of_x(int n) {
    std::uint32_t r = 0x80000000u;  // x^0
    for (int i = 0; i < n; ++i) r = (r >> 1) ^ ((r & 1u) != 0 ? crc32_polynomial : 0u);
    return static_cast<long long>(std::uint64_t(r) << 1);
}

// The constants that move an accumulator on by `Bits`: its first 8 bytes
// (the low half, the higher powers) by x^(Bits + 32), the next 8 by
// x^(Bits - 32), both mod P.
template <int Bits>
__m128i fold_constants() {
    constexpr long long low = power_of_x(Bits + 32), high = power_of_x(Bits - 32);
    return _mm_set_epi64x(high, low);
}

// The accumulator moved on past `next` (reduced to 128 bits, same register
// modulo P) plus `next`.
__m128i fold(__m128i accumulator, __m128i constants, __m128i next) {
    const __m128i low = _mm_clmulepi64_si128(accumulator, constants, 0x00);
    const __m128i high = _mm_clmulepi64_si128(accumulator, constants, 0x11);
    return _mm_xor_si128(_mm_xor_si128(low, high), next);
}

__m128i load(const unsigned char* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }

}  // namespace

// The constants Linux's crc32-pclmul_asm.S lists (R1 to R4).
static_assert(power_of_x(4 * 128 + 32) == 0x154442bd4 && power_of_x(4 * 128 - 32) == 0x1c6e41596);
static_assert(power_of_x(128 + 32) == 0x1751997d0 && power_of_x(128 - 32) == 0x0ccaa009e);

std::uint32_t crc32_update_pclmul(std::uint32_t crc, std::span<const unsigned char> bytes) {
    const unsigned char* p = bytes.data();
    std::size_t n = bytes.size();
    if (n < 64) return crc32_update_portable(crc, bytes);
    // The register before the bytes XORs into their first four.
    __m128i x0 = _mm_xor_si128(load(p), _mm_cvtsi32_si128(static_cast<int>(~crc)));
    __m128i x1 = load(p + 16), x2 = load(p + 32), x3 = load(p + 48);
    p += 64;
    n -= 64;
    const __m128i by_512 = fold_constants<512>();
    for (; n >= 64; n -= 64, p += 64) {
        x0 = fold(x0, by_512, load(p));
        x1 = fold(x1, by_512, load(p + 16));
        x2 = fold(x2, by_512, load(p + 32));
        x3 = fold(x3, by_512, load(p + 48));
    }
    const __m128i by_128 = fold_constants<128>();
    x0 = fold(fold(fold(x0, by_128, x1), by_128, x2), by_128, x3);
    for (; n >= 16; n -= 16, p += 16) x0 = fold(x0, by_128, load(p));
    // The tables start from the complement of the CRC they are given:
    // complementing the first four bytes too starts them from 0.
    alignas(16) unsigned char rest[16];
    _mm_store_si128(reinterpret_cast<__m128i*>(rest), _mm_xor_si128(x0, _mm_cvtsi32_si128(-1)));
    return crc32_update_portable(crc32_update_portable(0, rest), std::span(p, n));
}

}  // namespace raster::io
