// What `raster` and `raster-llvmpipe` (bench/llvmpipe/) share so that
// bench/compare can drive both the same way: usage errors (exit status 2),
// options as `--opt value` or `--opt=value`, whole-number options,
// `render` dispatch with errors reported as "PROGRAM: message" (exit status
// 1), the timed frame loop with its `--stats` line, and the malloc
// thresholds both run with.
#pragma once

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

// Relative, so that bench/llvmpipe, which includes this file, needs no
// include path of its own for it.
#include "../args/int_arg.hpp"

namespace raster::cli {

struct Program {
    const char* name;   // as in messages: "raster"
    const char* usage;  // the --help text
};

// Raises glibc's mmap threshold to 32 MiB and its trim threshold to 256
// MiB, so that large blocks a process frees and allocates again (llvmpipe's
// scene bins every frame; a model file's bytes once parsed, a decoded image
// once its texture is built) are reused from the heap instead of unmapped
// and page-faulted in afresh; false if glibc refuses. Then grows the main
// heap by 64 MiB at once and advises it as transparent huge pages, what
// glibc's glibc.malloc.hugetlb=1 tunable does (a tunable only the
// environment sets): a model's arrays then fault in 2 MiB at a time, not
// 4 KiB. Where the kernel gives no huge pages the advice does nothing.
// Before anything large is allocated (docs/llvmpipe.md, "Speed" and "A
// textured model").
inline bool tune_malloc() {
    constexpr int mmap_threshold = 32 << 20, trim_threshold = 256 << 20, top_pad = 64 << 20;
    if (mallopt(M_MMAP_THRESHOLD, mmap_threshold) != 1 || mallopt(M_TRIM_THRESHOLD, trim_threshold) != 1 ||
        mallopt(M_TOP_PAD, top_pad) != 1)
        return false;
    // A block the heap's free space cannot hold makes it grow by the pad; the
    // heap then reaches from the block to the program break.
    void* const block = std::malloc(std::size_t(1) << 20);
    const auto start = reinterpret_cast<std::uintptr_t>(block), end = reinterpret_cast<std::uintptr_t>(sbrk(0));
    constexpr std::uintptr_t huge_page = std::uintptr_t(2) << 20;
    const std::uintptr_t first = (start + huge_page - 1) / huge_page * huge_page;
    if (block != nullptr && first < end && end - first <= std::uintptr_t(2 * top_pad))
        madvise(reinterpret_cast<void*>(first), end - first, MADV_HUGEPAGE);
    std::free(block);
    return true;
}

[[noreturn]] inline void usage_error(const Program& program, const std::string& message) {
    std::fprintf(stderr, "%s: %s\nTry '%s --help'.\n", program.name, message.c_str(), program.name);
    std::exit(2);
}

// A whole number from min to max, or a usage error naming `flag`.
inline int parse_int(const Program& program, std::string_view flag, std::string_view text, int min, int max) {
    const auto value = args::parse_int(text, min, max);
    if (!value) usage_error(program, args::int_range_message(flag, text, min, max));
    return int(*value);
}

// A whole number from 1 to max.
inline int parse_count(const Program& program, std::string_view flag, std::string_view text, int max) {
    return parse_int(program, flag, text, 1, max);
}

// The options both programs' `render` takes.
struct RenderArgs {
    std::string scene, output;  // scene: the input file (a model for `raster view`)
    int frames = 1;
    bool stats = false;
};

// Walks the options of `PROGRAM COMMAND ...` (argv[2] on): -h or --help
// prints the usage and exits 0; every other argument starting with '-' goes
// to option(arg, value), which returns false for one it does not know, and
// the rest to positional(arg). value() returns the option's argument: the
// text after '=' in `--opt=value`, or else the next argument (a usage error
// if there is none). An `=value` given to an option that takes none is a
// usage error.
template <class Option, class Positional>
void parse_options(const Program& program, int argc, char** argv, Option&& option, Positional&& positional) {
    for (int i = 2; i < argc; ++i) {
        std::string_view arg = argv[i];
        const char* attached = nullptr;  // the value of --opt=value
        if (const std::size_t equals = arg.find('='); arg.starts_with("--") && equals != std::string_view::npos) {
            attached = argv[i] + equals + 1;
            arg = arg.substr(0, equals);
        }
        bool used_attached = false;
        const auto value = [&]() -> const char* {
            if (attached) {
                used_attached = true;
                return attached;
            }
            if (i + 1 >= argc) usage_error(program, std::string(arg) + " needs a value");
            return argv[++i];
        };
        if (arg == "-h" || arg == "--help") {
            std::fputs(program.usage, stdout);
            std::exit(0);
        }
        if (arg.empty() || arg[0] != '-') {
            positional(arg);
            continue;
        }
        if (!option(arg, value)) usage_error(program, "unknown option '" + std::string(arg) + "'");
        if (attached && !used_attached) usage_error(program, std::string(arg) + " takes no value");
    }
}

// Parses `PROGRAM render ...` (or another command that draws one input file
// to one image, such as `raster view MODEL`: `command` and `input` name them
// in messages) with parse_options. `extra(arg, value)` takes the options of
// one program and returns false for one it does not know.
template <class Extra>
RenderArgs parse_render(const Program& program, int argc, char** argv, Extra&& extra,
                        std::string_view command = "render", std::string_view input = "scene file") {
    RenderArgs o;
    parse_options(
        program, argc, argv,
        [&](std::string_view arg, auto&& value) {
            if (arg == "-o" || arg == "--output") o.output = value();
            else if (arg == "--frames") o.frames = parse_count(program, arg, value(), 1000000);
            else if (arg == "--stats") o.stats = true;
            else return extra(arg, value);
            return true;
        },
        [&](std::string_view arg) {
            if (!o.scene.empty()) usage_error(program, "more than one " + std::string(input) + " given");
            o.scene = arg;
        });
    if (o.scene.empty()) usage_error(program, std::string(command) + " needs a " + std::string(input));
    if (o.output.empty()) usage_error(program, std::string(command) + " needs -o OUT.png");
    return o;
}

// Runs `render()` for `PROGRAM render ...`, prints --help, and leaves other
// first arguments to `other` (returning -1 from it means unknown); an
// exception from either is reported as "PROGRAM: message", exit status 1.
template <class Render, class Other>
int run(const Program& program, int argc, char** argv, Render&& render, Other&& other) {
    if (argc < 2) usage_error(program, "no command given");
    const std::string_view command = argv[1];
    if (command == "-h" || command == "--help") {
        std::fputs(program.usage, stdout);
        return 0;
    }
    try {
        if (command == "render") return render();
        const int status = other(command);
        if (status < 0) usage_error(program, "unknown command '" + std::string(command) + "'");
        return status;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", program.name, e.what());
        return 1;
    }
}

// Wall time of each of `frames` calls of draw_frame(), in milliseconds,
// sorted.
template <class DrawFrame>
std::vector<double> time_frames(int frames, DrawFrame&& draw_frame) {
    std::vector<double> ms;
    ms.reserve(std::size_t(frames));
    for (int f = 0; f < frames; ++f) {
        const auto start = std::chrono::steady_clock::now();
        draw_frame();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms;
}

// The --stats line bench/compare reads.
inline void print_frame_times(const std::vector<double>& sorted_ms, int width, int height, std::FILE* to = stdout) {
    const std::size_t frames = sorted_ms.size();
    std::fprintf(to, "frame ms          median %.3f  min %.3f  max %.3f  (%zu frame%s, %dx%d)\n", sorted_ms[frames / 2],
                 sorted_ms.front(), sorted_ms.back(), frames, frames == 1 ? "" : "s", width, height);
}

}  // namespace raster::cli
