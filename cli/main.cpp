// raster: the command-line renderer. `raster render SCENE.json -o OUT.png`.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "raster/error.hpp"
#include "raster/image_io.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"
#include "raster/version.hpp"

namespace {

constexpr const char* usage = R"(Usage:
  raster render SCENE.json -o OUT.png [--frames N] [--threads N] [--isa ISA] [--stats]
  raster --help | --version

Renders a scene file (see docs/scene-format.md) to a PNG.

Options:
  -o, --output FILE   PNG to write (written to a temporary file, then renamed;
                      nothing is written if anything fails)
  --frames N          render the frame N times (for timing) and write the last
                      (default 1)
  --threads N         render with N threads, this one included (1 to 256;
                      1 starts no worker thread). Default: the RASTER_THREADS
                      environment variable, else the hardware's thread count.
                      The image is the same for every N
  --isa ISA           scalar, sse4, avx2, avx512 or auto (default: auto, which
                      is RASTER_ISA from the environment if set, else the
                      widest ISA this CPU has); an ISA the CPU lacks is an error
  --stats             print the ISA and thread count in use, triangle counts,
                      pixels shaded and the median frame time (clear + all
                      draws + finish) over the frames
  -h, --help          this text
  --version           the version and the ISA auto-detection picks

Exit status: 0 on success, 1 if the scene or a mesh cannot be read or the
image cannot be written, 2 for a usage error.
)";

struct Options {
    std::string scene;
    std::string output;
    int frames = 1;
    int threads = 0;  // 0: RendererConfig's default
    bool stats = false;
    raster::Isa isa = raster::Isa::automatic;
};

[[noreturn]] void usage_error(const std::string& message) {
    std::fprintf(stderr, "raster: %s\nTry 'raster --help'.\n", message.c_str());
    std::exit(2);
}

int parse_count(std::string_view flag, const char* text, long max) {
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (*text == '\0' || *end != '\0' || v < 1 || v > max)
        usage_error(std::string(flag) + " expects a whole number from 1 to " + std::to_string(max) + ", got '" +
                    text + "'");
    return static_cast<int>(v);
}

Options parse_render(int argc, char** argv) {
    Options o;
    for (int i = 2; i < argc; ++i) {
        const std::string_view arg = argv[i];
        auto value = [&]() -> const char* {
            if (i + 1 >= argc) usage_error(std::string(arg) + " needs a value");
            return argv[++i];
        };
        if (arg == "-o" || arg == "--output") o.output = value();
        else if (arg == "--frames") o.frames = parse_count(arg, value(), 1000000);
        else if (arg == "--threads") o.threads = parse_count(arg, value(), 256);
        else if (arg == "--stats") o.stats = true;
        else if (arg == "--isa") {
            const char* text = value();
            try {
                o.isa = raster::parse_isa(text);
            } catch (const raster::Error& e) {
                usage_error(std::string("--isa: ") + e.what());
            }
        }
        else if (!arg.empty() && arg[0] == '-') usage_error("unknown option '" + std::string(arg) + "'");
        else if (o.scene.empty()) o.scene = arg;
        else usage_error("more than one scene file given");
    }
    if (o.scene.empty()) usage_error("render needs a scene file");
    if (o.output.empty()) usage_error("render needs -o OUT.png");
    return o;
}

int render(const Options& o) {
    const raster::Scene scene = raster::load_scene(o.scene);
    raster::Renderer renderer(scene.image.width, scene.image.height, {.isa = o.isa, .threads = o.threads});
    std::vector<double> ms;
    ms.reserve(o.frames);
    for (int f = 0; f < o.frames; ++f) {
        const auto start = std::chrono::steady_clock::now();
        raster::draw_scene(renderer, scene);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    }
    raster::write_png(renderer.framebuffer(), o.output);
    if (o.stats) {
        const raster::FrameStats& s = renderer.stats();
        std::sort(ms.begin(), ms.end());
        std::printf("isa               %s\n", raster::to_string(renderer.isa()));
        std::printf("triangles in      %llu\n", (unsigned long long)s.triangles_in);
        std::printf("triangles clipped %llu\n", (unsigned long long)s.triangles_clipped);
        std::printf("triangles culled  %llu\n", (unsigned long long)s.triangles_culled);
        std::printf("triangles drawn   %llu\n", (unsigned long long)s.triangles_drawn);
        std::printf("pixels shaded     %llu\n", (unsigned long long)s.pixels_shaded);
        std::printf("threads           %d\n", renderer.threads());
        std::printf("frame ms          median %.3f  min %.3f  max %.3f  (%d frames, %dx%d)\n",
                    ms[ms.size() / 2], ms.front(), ms.back(), o.frames, scene.image.width, scene.image.height);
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
    if (command == "--version") {
        std::printf("raster %s\nisa %s (auto-detected)\n", raster::version_string,
                    raster::to_string(raster::detected_isa()));
        return 0;
    }
    if (command != "render") usage_error("unknown command '" + std::string(command) + "'");
    const Options options = parse_render(argc, argv);
    try {
        return render(options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "raster: %s\n", e.what());
        return 1;
    }
}
