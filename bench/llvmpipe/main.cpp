// raster-llvmpipe: the reference renderer's command line, shaped like
// `raster render` so bench/compare parses both the same way. The thread count
// is llvmpipe's own: LP_NUM_THREADS in the environment.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "gl_renderer.hpp"
#include "raster/image_io.hpp"
#include "raster/scene.hpp"

namespace {

constexpr const char* usage = R"(Usage:
  raster-llvmpipe render SCENE.json -o OUT.png [--frames N] [--stats]

Draws a scene file with OpenGL 3.3 core through Mesa's OSMesa (llvmpipe) and
writes a PNG, for comparison with `raster render`. Prints GL_RENDERER.

Options:
  -o, --output FILE   PNG to write
  --frames N          draw the frame N times (clear + all draws + glFinish) and
                      write the last (default 1)
  --stats             print the median, min and max frame time over the frames
  -h, --help          this text

LP_NUM_THREADS sets llvmpipe's rasterizer threads (0: none, draw on the
calling thread). Exit status: 0 on success, 1 on failure, 2 for a usage error.
)";

[[noreturn]] void usage_error(const std::string& message) {
    std::fprintf(stderr, "raster-llvmpipe: %s\nTry 'raster-llvmpipe --help'.\n", message.c_str());
    std::exit(2);
}

struct Options {
    std::string scene, output;
    int frames = 1;
    bool stats = false;
};

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 2; i < argc; ++i) {
        const std::string_view arg = argv[i];
        if ((arg == "-o" || arg == "--output" || arg == "--frames") && i + 1 >= argc)
            usage_error(std::string(arg) + " needs a value");
        if (arg == "-o" || arg == "--output") {
            o.output = argv[++i];
        } else if (arg == "--frames") {
            char* end = nullptr;
            const char* text = argv[++i];
            const long v = std::strtol(text, &end, 10);
            if (*text == '\0' || *end != '\0' || v < 1 || v > 1000000)
                usage_error("--frames expects a whole number from 1 to 1000000, got '" + std::string(text) + "'");
            o.frames = int(v);
        } else if (arg == "--stats") {
            o.stats = true;
        } else if (!arg.empty() && arg[0] == '-') {
            usage_error("unknown option '" + std::string(arg) + "'");
        } else if (o.scene.empty()) {
            o.scene = arg;
        } else {
            usage_error("more than one scene file given");
        }
    }
    if (o.scene.empty()) usage_error("render needs a scene file");
    if (o.output.empty()) usage_error("render needs -o OUT.png");
    return o;
}

int render(const Options& o) {
    const raster::Scene scene = raster::load_scene(o.scene);
    raster::llvmpipe::GlRenderer renderer(scene);
    std::printf("GL_RENDERER       %s\n", renderer.renderer_name().c_str());
    std::vector<double> ms;
    ms.reserve(o.frames);
    for (int f = 0; f < o.frames; ++f) {
        const auto start = std::chrono::steady_clock::now();
        renderer.draw_frame();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    raster::write_png(renderer.read_color(), o.output);
    if (o.stats) {
        std::sort(ms.begin(), ms.end());
        std::printf("frame ms          median %.3f  min %.3f  max %.3f  (%d frames, %dx%d)\n", ms[ms.size() / 2],
                    ms.front(), ms.back(), o.frames, scene.image.width, scene.image.height);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) usage_error("no command given");
    const std::string_view command = argv[1];
    if (command == "-h" || command == "--help") {
        std::fputs(usage, stdout);
        return 0;
    }
    if (command != "render") usage_error("unknown command '" + std::string(command) + "'");
    const Options options = parse(argc, argv);
    try {
        return render(options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "raster-llvmpipe: %s\n", e.what());
        return 1;
    }
}
