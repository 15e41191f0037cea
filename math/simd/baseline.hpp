// Non-temporal stores on the baseline ISA, for the code outside the per-ISA
// kernels (pipeline/render_target.cpp, pipeline/setup_list.hpp), which is
// compiled without ISA flags: SSE2, which every x86-64 CPU has, and plain
// stores elsewhere. With the lane headers (lanes.hpp) this is the only place
// an ISA's intrinsics appear. Include only from translation units built with
// the baseline flags: these inline functions are not in an ISA namespace
// (tests/check_isa_symbols.cmake).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace raster::simd::baseline {

// Whether the stores below bypass the caches on this build.
inline constexpr bool streams =
#if defined(__SSE2__)
    true;
#else
    false;
#endif

// Copies `bytes` (a multiple of 16) from `from` to `to`, both 16-byte
// aligned, with non-temporal stores: the lines are written without being
// read first.
inline void stream_copy(void* to, const void* from, std::size_t bytes) {
#if defined(__SSE2__)
    const auto* src = static_cast<const __m128i*>(from);
    auto* dst = static_cast<__m128i*>(to);
    for (std::size_t k = 0; k < bytes / sizeof(__m128i); ++k) _mm_stream_si128(dst + k, _mm_load_si128(src + k));
#else
    std::memcpy(to, from, bytes);
#endif
}

// Sets count 4-byte values from dst on: plain stores up to the first 16-byte
// boundary and after the last, non-temporal stores between.
template <class T>
void stream_fill(T* dst, T value, std::size_t count) {
    static_assert(sizeof(T) == 4);
    std::size_t i = 0;
#if defined(__SSE2__)
    std::uint32_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    const __m128i v = _mm_set1_epi32(static_cast<int>(bits));
    for (; i < count && reinterpret_cast<std::uintptr_t>(dst + i) % 16 != 0; ++i) dst[i] = value;
    for (; i + 4 <= count; i += 4) _mm_stream_si128(reinterpret_cast<__m128i*>(dst + i), v);
#endif
    for (; i < count; ++i) dst[i] = value;
}

// Non-temporal stores are weakly ordered: this orders them before the
// stores that follow (sfence), so another thread that sees a later store
// sees them too.
inline void stream_fence() {
#if defined(__SSE2__)
    _mm_sfence();
#endif
}

}  // namespace raster::simd::baseline
