// No allocation per frame once the renderer is warm: this binary replaces the
// global operator new (so it is its own test executable, and the count covers
// every thread, workers included) and checks that, after each scene has been
// drawn once, drawing them all again allocates nothing, at several thread
// counts.
#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include <doctest/doctest.h>

#include "raster/renderer.hpp"
#include "raster/scene.hpp"
#include "thread_scenes.hpp"

namespace {

std::atomic<std::size_t> allocations{0};

void* allocate(std::size_t size, std::size_t alignment) {
    allocations.fetch_add(1, std::memory_order_relaxed);
    const std::size_t bytes = size == 0 ? 1 : size;
    void* p = alignment <= alignof(std::max_align_t)
                  ? std::malloc(bytes)
                  : std::aligned_alloc(alignment, (bytes + alignment - 1) / alignment * alignment);
    if (!p) throw std::bad_alloc();
    return p;
}

}  // namespace

void* operator new(std::size_t size) { return allocate(size, 0); }
void* operator new[](std::size_t size) { return allocate(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) { return allocate(size, std::size_t(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return allocate(size, std::size_t(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

TEST_CASE("a warm renderer allocates nothing per frame, at any thread count") {
    const std::vector<raster::test::NamedScene> scenes = raster::test::thread_test_scenes();
    for (const int threads : {1, 2, 3, 8}) {
        CAPTURE(threads);
        raster::RendererConfig config;
        config.threads = threads;
        raster::Renderer renderer(192, 108, config);
        for (const auto& s : scenes) raster::draw_scene(renderer, s.scene);
        const std::size_t warm = allocations.load();
        for (int round = 0; round < 2; ++round)
            for (const auto& s : scenes) raster::draw_scene(renderer, s.scene);
        CHECK(allocations.load() - warm == 0);
    }
}

TEST_CASE("the allocation counter sees allocations (the test above can fail)") {
    const std::size_t before = allocations.load();
    // A direct call, which (unlike a new-expression) may not be elided.
    void* p = ::operator new(16);
    ::operator delete(p);
    CHECK(allocations.load() - before == 1);
}
