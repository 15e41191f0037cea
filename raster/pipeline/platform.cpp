#include "pipeline/platform.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <new>

#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

namespace raster::pipeline {

std::uint64_t memory_available() {
    std::uint64_t limit = UINT64_MAX;
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && page > 0) limit = std::uint64_t(pages) * std::uint64_t(page);
    rlimit address_space{};
    if (::getrlimit(RLIMIT_AS, &address_space) == 0 && address_space.rlim_cur != RLIM_INFINITY)
        limit = std::min<std::uint64_t>(limit, address_space.rlim_cur);
    return limit;
}

std::uint64_t huge_block_bytes(std::uint64_t bytes) {
    if (bytes < huge_page) return bytes;
    return (bytes + huge_page - 1) / huge_page * huge_page + huge_page;
}

void* on_huge_pages(void* block, std::uint64_t bytes) {
    if (bytes < huge_page) return block;
    const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(block);
    void* const start = static_cast<unsigned char*>(block) + (huge_page - at % huge_page) % huge_page;
    ::madvise(start, std::size_t(huge_block_bytes(bytes)) - huge_page, MADV_HUGEPAGE);
    return start;
}

void* allocate_huge(std::size_t bytes) {
    const std::size_t rounded = (bytes + huge_page - 1) / huge_page * huge_page;
    void* const p = std::aligned_alloc(huge_page, rounded);
    if (p == nullptr) throw std::bad_alloc();
    ::madvise(p, rounded, MADV_HUGEPAGE);
    return p;
}

HugePages::HugePages(std::size_t bytes) : block_(std::malloc(std::size_t(huge_block_bytes(bytes)))) {
    if (block_ == nullptr) throw std::bad_alloc();
    data_ = on_huge_pages(block_.get(), bytes);
}

}  // namespace raster::pipeline
