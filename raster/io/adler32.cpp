#include "io/adler32.hpp"

#include <algorithm>
#include <cstddef>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace raster::io {
namespace {

constexpr std::uint32_t mod = 65521;  // the largest prime below 2^16
// The most bytes after which the sums still fit 32 bits, from below `mod`:
// 255 n (n + 1) / 2 + (n + 1) (mod - 1) <= 2^32 - 1 (zlib's NMAX).
constexpr std::size_t max_block = 5552;

}  // namespace

std::uint32_t adler32_update_portable(std::uint32_t adler, std::span<const unsigned char> bytes) {
    std::uint32_t s1 = adler & 0xffffu, s2 = adler >> 16;
    const unsigned char* p = bytes.data();
    for (std::size_t n = bytes.size(); n > 0;) {
        const std::size_t k = std::min(n, max_block);
        for (const unsigned char* end = p + k; p != end; ++p) {
            s1 += *p;
            s2 += s1;
        }
        s1 %= mod;
        s2 %= mod;
        n -= k;
    }
    return s2 << 16 | s1;
}

// Of A followed by B (n bytes; RFC 1950 8.2: s1 starts at 1, s2 at 0):
// B's bytes add to s1 the same after A, so s1 = s1A + s1B - 1; each of
// them adds s1 to s2, now larger by s1A - 1, so s2 = s2A + s2B +
// n (s1A - 1). Mod 65521, with `mod - 1` for the -1 to stay unsigned.
std::uint32_t adler32_combine(std::uint32_t first, std::uint32_t second, std::uint64_t second_length) {
    const std::uint64_t n = second_length % mod;
    const std::uint64_t s1_first = first & 0xffffu, s2_first = first >> 16;
    const std::uint64_t s1 = (s1_first + (second & 0xffffu) + mod - 1) % mod;
    const std::uint64_t s2 = (s2_first + (second >> 16) + n * (s1_first + mod - 1)) % mod;
    return std::uint32_t(s2 << 16 | s1);
}

#if defined(__SSE2__)
// Per block of k bytes (a multiple of 16): s1 grows by the bytes' sum, and s2
// by k * s1 plus the sum of (k - i) * byte i. With byte i = 16 j + l of
// vector j (of m = k / 16), k - i = 16 (m - 1 - j) + (16 - l): the first term
// is 16 times the running sum of the vectors' sums before each vector
// (psadbw gives each vector's sum), the second a multiply-add with the
// weights 16..1. max_block bytes keep every 32-bit lane far from overflow.
std::uint32_t adler32_update(std::uint32_t adler, std::span<const unsigned char> bytes) {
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
    return adler32_update_portable(std::uint32_t(s2 << 16 | s1), std::span(p, n));  // under 16 bytes left
}
#else
std::uint32_t adler32_update(std::uint32_t adler, std::span<const unsigned char> bytes) {
    return adler32_update_portable(adler, bytes);
}
#endif

}  // namespace raster::io
