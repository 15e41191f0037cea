#include "io/adler32.hpp"

#include <algorithm>
#include <cstddef>

#if defined(__SSE2__)
#include <emmintrin.h>
#else
#include <climits>
#include <zlib.h>
#endif

namespace raster::io {

#if defined(__SSE2__)
// Per block of k bytes (a multiple of 16): s1 grows by the bytes' sum, and s2
// by k * s1 plus the sum of (k - i) * byte i. With byte i = 16 j + l of
// vector j (of m = k / 16), k - i = 16 (m - 1 - j) + (16 - l): the first term
// is 16 times the running sum of the vectors' sums before each vector
// (psadbw gives each vector's sum), the second a multiply-add with the
// weights 16..1. 5552 bytes keep every 32-bit lane far from overflow (zlib's
// NMAX bounds its own sums the same way).
std::uint32_t adler32_update(std::uint32_t adler, std::span<const unsigned char> bytes) {
    constexpr std::uint32_t mod = 65521;
    constexpr std::size_t max_block = 5552;
    std::uint64_t s1 = adler & 0xffffu, s2 = adler >> 16;
    const unsigned char* p = bytes.data();
    std::size_t n = bytes.size();
    const __m128i zero = _mm_setzero_si128();
    const __m128i weight_low = _mm_setr_epi16(16, 15, 14, 13, 12, 11, 10, 9);
    const __m128i weight_high = _mm_setr_epi16(8, 7, 6, 5, 4, 3, 2, 1);
    const auto lanes = [](__m128i v) {
        alignas(16) std::uint32_t lane[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(lane), v);
        return std::uint64_t(lane[0]) + lane[1] + lane[2] + lane[3];
    };
    while (n >= 16) {
        const std::size_t k = std::min(n, max_block) & ~std::size_t(15);
        __m128i sums = zero, before = zero, weighted = zero;
        for (std::size_t j = 0; j < k; j += 16) {
            const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + j));
            before = _mm_add_epi32(before, sums);
            sums = _mm_add_epi32(sums, _mm_sad_epu8(v, zero));
            weighted = _mm_add_epi32(weighted, _mm_madd_epi16(_mm_unpacklo_epi8(v, zero), weight_low));
            weighted = _mm_add_epi32(weighted, _mm_madd_epi16(_mm_unpackhi_epi8(v, zero), weight_high));
        }
        s2 = (s2 + k * s1 + 16 * lanes(before) + lanes(weighted)) % mod;
        s1 = (s1 + lanes(sums)) % mod;
        p += k;
        n -= k;
    }
    for (; n > 0; --n) {
        s1 += *p++;
        s2 += s1;
    }
    return std::uint32_t((s2 % mod) << 16 | (s1 % mod));
}
#else
std::uint32_t adler32_update(std::uint32_t adler, std::span<const unsigned char> bytes) {
    uLong sum = adler;
    for (std::size_t at = 0; at < bytes.size(); at += UINT_MAX)
        sum = adler32(sum, bytes.data() + at, uInt(std::min<std::size_t>(bytes.size() - at, UINT_MAX)));
    return std::uint32_t(sum);
}
#endif

}  // namespace raster::io
