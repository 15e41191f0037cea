// raster::cli::tune_malloc (cli/command_line.hpp) advises the heap it grows
// as transparent huge pages: after the call, the mapping that holds the end
// of the main heap carries the kernel's `hg` flag in /proc/self/smaps. Its
// own executable, since the call changes the process's malloc for good.
// Exit status 77 (skipped) where the kernel has no transparent huge pages or
// a sanitizer's allocator replaces glibc's.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "command_line.hpp"

namespace {

constexpr int skipped = 77;

// The VmFlags of the mapping of /proc/self/smaps that holds `address`, or
// "" if none does.
std::string flags_of_mapping(std::uintptr_t address) {
    std::ifstream smaps("/proc/self/smaps");
    std::string line;
    bool inside = false;
    while (std::getline(smaps, line)) {
        std::uintptr_t start = 0, end = 0;
        // A mapping's first line: "start-end perms offset dev inode path".
        if (std::sscanf(line.c_str(), "%lx-%lx ", &start, &end) == 2) {
            inside = start <= address && address < end;
        } else if (inside && line.rfind("VmFlags:", 0) == 0) {
            return line.substr(8) + " ";
        }
    }
    return "";
}

}  // namespace

int main() {
#ifdef RASTER_SANITIZER_ALLOCATOR
    std::puts("skipped: a sanitizer's allocator ignores mallopt");
    return skipped;
#endif
    if (!std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled")) {
        std::puts("skipped: this kernel has no transparent huge pages");
        return skipped;
    }
    if (!raster::cli::tune_malloc()) {
        std::puts("FAILED: glibc refused the thresholds");
        return 1;
    }
    // The last byte below the program break is in the advised growth.
    const auto last = reinterpret_cast<std::uintptr_t>(sbrk(0)) - 1;
    const std::string flags = flags_of_mapping(last);
    std::printf("heap end %#lx: VmFlags%s\n", static_cast<unsigned long>(last), flags.c_str());
    if (flags.find(" hg ") == std::string::npos) {
        std::puts("FAILED: the heap's growth is not advised as huge pages (no hg flag)");
        return 1;
    }
    return 0;
}
