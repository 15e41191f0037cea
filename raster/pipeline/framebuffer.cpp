#include "raster/framebuffer.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <utility>

#include "pipeline/platform.hpp"
#include "raster/error.hpp"

namespace raster {

namespace {

// Checked before sizing the block: a negative int would become a huge
// size_t and fail as std::bad_alloc, outside the error model (error.hpp).
int checked_side(int side, const char* name) {
    if (side < 0) throw Error("Framebuffer: " + std::string(name) + " is " + std::to_string(side) + ", expected >= 0");
    return side;
}

std::size_t plane_bytes(int width, int height) { return std::size_t(width) * std::size_t(height) * 4; }

}  // namespace

std::uint64_t Framebuffer::memory_needed(int width, int height) {
    return pipeline::huge_block_bytes(2 * plane_bytes(checked_side(width, "width"), checked_side(height, "height")));
}

void Framebuffer::allocate() {
    // Two planes of 4-byte pixels and the huge-page rounding must fit a
    // size_t: past that the sizes would wrap (2^31 x 2^31 sides do).
    if (std::uint64_t(width_) * std::uint64_t(height_) > (SIZE_MAX - 2 * pipeline::huge_page) / 8)
        throw std::bad_alloc();
    const std::size_t plane = plane_bytes(width_, height_);
    if (plane == 0) return;
    // The pixels on huge pages (pipeline/platform.hpp).
    block_ = std::malloc(std::size_t(pipeline::huge_block_bytes(2 * plane)));
    if (block_ == nullptr) throw std::bad_alloc();
    auto* pixels = static_cast<unsigned char*>(pipeline::on_huge_pages(block_, 2 * plane));
    // malloc'd storage holds the uint32 and float arrays implicitly (C++20
    // implicit object creation), the depth plane right after the color plane.
    color_ = reinterpret_cast<std::uint32_t*>(pixels);
    depth_ = reinterpret_cast<float*>(pixels + plane);
}

Framebuffer::Framebuffer(int width, int height)
    : width_(checked_side(width, "width")), height_(checked_side(height, "height")) {
    allocate();
    clear(0u, 1.0f);
}

Framebuffer::Framebuffer(const Framebuffer& other) : width_(other.width_), height_(other.height_) {
    allocate();
    const std::size_t plane = plane_bytes(width_, height_);
    if (plane == 0) return;
    std::memcpy(color_, other.color_, plane);
    std::memcpy(depth_, other.depth_, plane);
}

Framebuffer::Framebuffer(Framebuffer&& other) noexcept
    : width_(std::exchange(other.width_, 0)),
      height_(std::exchange(other.height_, 0)),
      block_(std::exchange(other.block_, nullptr)),
      color_(std::exchange(other.color_, nullptr)),
      depth_(std::exchange(other.depth_, nullptr)) {}

Framebuffer& Framebuffer::operator=(Framebuffer other) noexcept {
    std::swap(width_, other.width_);
    std::swap(height_, other.height_);
    std::swap(block_, other.block_);
    std::swap(color_, other.color_);
    std::swap(depth_, other.depth_);
    return *this;
}

Framebuffer::~Framebuffer() { std::free(block_); }

void Framebuffer::clear(std::uint32_t rgba, float depth) {
    const std::size_t n = std::size_t(width_) * std::size_t(height_);
    std::fill_n(color_, n, rgba);
    std::fill_n(depth_, n, depth);
}

}  // namespace raster
