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

// Memory for a large buffer on 2 MiB boundaries, offered to the kernel as
// transparent huge pages (madvise; where THP is off the hint is ignored), as
// Framebuffer's pixels are: filling 12 MiB then takes 6 page faults instead
// of 3,072, which on a virtual machine cost more than the writes. Throws
// std::bad_alloc.
class HugePages {
public:
    explicit HugePages(std::size_t bytes);
    void* data() const { return data_; }
    // What a HugePages of `bytes` allocates: whole huge pages, and one more
    // to align them (never touched, so never backed by memory).
    static std::uint64_t bytes_needed(std::uint64_t bytes);

private:
    struct Free {
        void operator()(void* p) const { std::free(p); }
    };
    std::unique_ptr<void, Free> block_;
    void* data_;
};

}  // namespace raster::pipeline
