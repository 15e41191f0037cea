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

namespace {
constexpr std::size_t huge_page = std::size_t(2) << 20;
}

std::uint64_t HugePages::bytes_needed(std::uint64_t bytes) {
    return (bytes + huge_page - 1) / huge_page * huge_page + huge_page;
}

HugePages::HugePages(std::size_t bytes) : block_(std::malloc(std::size_t(bytes_needed(bytes)))) {
    if (block_ == nullptr) throw std::bad_alloc();
    const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(block_.get());
    data_ = static_cast<unsigned char*>(block_.get()) + (huge_page - at % huge_page) % huge_page;
    ::madvise(data_, std::size_t(bytes_needed(bytes)) - huge_page, MADV_HUGEPAGE);
}

}  // namespace raster::pipeline
