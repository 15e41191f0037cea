// Vectors whose resize() leaves new elements default-initialized, which for
// trivial types means not written at all. A stage that fills a range in
// parallel would otherwise find it zeroed first, by one thread: the frame's
// transformed vertices (geometry_heavy: 250k vertices, 18 MB) were cleared on
// the calling thread before the workers overwrote them, ~1.8 ms a frame
// while the other worker waited. From 2 MiB on they are on huge pages
// (platform.hpp): in 4 KiB pages the first frame of a 100k-vertex mesh
// faulted some 1,300 pages in for its vertex arrays (docs/threads.md).
#pragma once

#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "pipeline/platform.hpp"

namespace raster::pipeline {

template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <class U>
    explicit DefaultInitAllocator(const DefaultInitAllocator<U>&) {}

    T* allocate(std::size_t n) {
        static_assert(alignof(T) <= alignof(std::max_align_t), "aligned_alloc's and operator new's alignment");
        if (n > std::numeric_limits<std::size_t>::max() / sizeof(T)) throw std::bad_array_new_length();
        if (n * sizeof(T) < huge_page) return std::allocator<T>::allocate(n);
        return static_cast<T*>(allocate_huge(n * sizeof(T)));
    }
    void deallocate(T* p, std::size_t n) noexcept {
        if (n * sizeof(T) < huge_page) return std::allocator<T>::deallocate(p, n);
        std::free(p);
    }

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
