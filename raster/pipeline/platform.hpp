// What the operating system lets a process use, asked once where a renderer
// is created. POSIX (sysconf, getrlimit): the one place the library calls
// the OS directly apart from its threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>

namespace raster::pipeline {

// Bytes a renderer may allocate: physical memory, and the address-space
// limit (RLIMIT_AS) if one is set; UINT64_MAX if neither is known. Linux
// overcommits, so past physical memory an allocation would succeed and the
// process be killed while clearing the buffers; checking first turns that
// into an error.
std::uint64_t memory_available();

// A buffer of 2 MiB or more is placed on 2 MiB boundaries and offered to
// the kernel as transparent huge pages (madvise; where THP is off the hint
// is ignored). A fresh 4 KiB page costs a fault on first touch, and on the
// virtual machines this was measured on 512 faults cost about 10 ms, longer
// than drawing a 512x512 frame; one 2 MiB page costs one fault.
inline constexpr std::size_t huge_page = std::size_t(2) << 20;

// The bytes to allocate for a buffer of `bytes` so placed: below 2 MiB
// `bytes` itself (ordinary pages); else whole huge pages and one more to
// align them (never touched, so never backed by memory).
std::uint64_t huge_block_bytes(std::uint64_t bytes);
// Where in `block` (huge_block_bytes(bytes) allocated) the buffer starts:
// its first 2 MiB boundary, advised as huge pages; below 2 MiB, `block`.
void* on_huge_pages(void* block, std::uint64_t bytes);

// Memory for a buffer of `bytes` >= huge_page that may be reallocated (a
// vector's, uninitialized.hpp): whole huge pages from aligned_alloc,
// advised. Freed with std::free. Throws std::bad_alloc.
void* allocate_huge(std::size_t bytes);
// An owned block for a buffer of `bytes` on huge pages. Throws
// std::bad_alloc.
class HugePages {
public:
    explicit HugePages(std::size_t bytes);
    void* data() const { return data_; }

private:
    struct Free {
        void operator()(void* p) const { std::free(p); }
    };
    std::unique_ptr<void, Free> block_;
    void* data_;
};

}  // namespace raster::pipeline
