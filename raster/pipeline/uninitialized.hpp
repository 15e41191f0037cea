// Vectors whose resize() leaves new elements default-initialized, which for
// trivial types means not written at all. A stage that fills a range in
// parallel would otherwise find it zeroed first, by one thread: the frame's
// transformed vertices (geometry_heavy: 250k vertices, 18 MB) were cleared on
// the calling thread before the workers overwrote them, ~1.8 ms a frame
// while the other worker waited. Their memory is LineAligned's: on cache
// lines, and from 2 MiB on on huge pages (platform.hpp): in 4 KiB pages the
// first frame of a 100k-vertex mesh faulted some 1,300 pages in for its
// vertex arrays (docs/threads.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "pipeline/platform.hpp"

namespace raster::pipeline {

// Allocates on cache-line boundaries, and from 2 MiB on in whole huge
// pages (platform.hpp): a multisampled frame's samples at 1080p are 100 MB,
// which in 4 KiB pages faulted 17,500 times, some 150 ms, before the first
// frame drew anything (docs/llvmpipe.md).
template <class T>
struct LineAligned {
    using value_type = T;
    static constexpr std::align_val_t line{64};
    LineAligned() = default;
    template <class U>
    explicit LineAligned(const LineAligned<U>&) {}
    T* allocate(std::size_t n) {
        if (n > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_array_new_length();
        if (n * sizeof(T) >= huge_page) return static_cast<T*>(allocate_huge(n * sizeof(T)));
        return static_cast<T*>(::operator new(n * sizeof(T), line));
    }
    // The unsized form: clang does not declare sized deallocation by default.
    void deallocate(T* p, std::size_t n) {
        if (n * sizeof(T) >= huge_page) return std::free(p);
        ::operator delete(p, line);
    }
    // What allocate(n) takes, as memory_needed counts it.
    static std::uint64_t bytes(std::uint64_t n) { return huge_block_bytes(n * sizeof(T)); }
    bool operator==(const LineAligned&) const = default;
};

// LineAligned whose resize() default-initializes new elements.
template <class T>
struct DefaultInitAllocator : LineAligned<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <class U>
    explicit DefaultInitAllocator(const DefaultInitAllocator<U>&) {}

    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        std::construct_at(p, std::forward<Args>(args)...);
    }
};

// Only for element types with nothing to construct: their new elements hold
// whatever the memory held, and must be written before they are read.
template <class T>
requires std::is_trivially_default_constructible_v<T>
using UninitializedVector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace raster::pipeline
