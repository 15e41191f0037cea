// raster-llvmpipe: the reference renderer's command line, shaped like
// `raster render` so bench/compare parses both the same way. The thread count
// is llvmpipe's own: LP_NUM_THREADS in the environment.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "command_line.hpp"
#include "gl_renderer.hpp"
#include "raster/error.hpp"
#include "raster/image_io.hpp"
#include "raster/scene.hpp"
#include "raster/view.hpp"

namespace {

constexpr const char* usage = R"(Usage:
  raster-llvmpipe render SCENE.json -o OUT.png [--frames N] [--stats] [--malloc tuned|default] [--samples N]
  raster-llvmpipe view MODEL -o OUT.png [--size WxH] [--frames N] [--stats] [--malloc tuned|default] [--samples N]

Draws a scene file (render), or a model file as `raster view` frames and
lights it (view: raster::view_scene, its default azimuth and elevation), with
OpenGL 3.3 core through Mesa's OSMesa (llvmpipe) and writes a PNG, for
comparison with `raster render` and `raster view`. Prints GL_RENDERER.

Options:
  -o, --output FILE   PNG to write
  --frames N          draw the frame N times (clear + all draws + glFinish) and
                      write the last (default 1)
  --stats             print the median, min and max frame time over the frames
  --malloc MODE       tuned (default): glibc's M_MMAP_THRESHOLD raised to 32 MiB
                      and M_TRIM_THRESHOLD to 256 MiB before the context is
                      made, so the scene bins llvmpipe allocates and frees every
                      frame stay in the heap, and the heap grown by 64 MiB on
                      transparent huge pages, as raster runs; default: glibc's
                      own (refused while MALLOC_*_ or GLIBC_TUNABLES is set)
  --samples N         a multisampled framebuffer of N samples (1 to GL_MAX_SAMPLES,
                      4 on llvmpipe) instead of the scene's render.samples
  --size WxH          view: the image's size (default 512x512)
  -h, --help          this text

LP_NUM_THREADS sets llvmpipe's rasterizer threads (0: none, draw on the
calling thread). Exit status: 0 on success, 1 on failure, 2 for a usage error.
)";

constexpr raster::cli::Program program{"raster-llvmpipe", usage};

enum class MallocMode { tuned, standard };

// llvmpipe allocates its binned scene afresh every frame. Under glibc's
// default thresholds those blocks are mmap'd and unmapped each frame and
// page-faulted in again, which halved its frame rate on big meshes
// (docs/llvmpipe.md, "Speed"); the comparison is against llvmpipe at its
// best, so the thresholds are raised before the context allocates anything.
void apply(MallocMode mode) {
    if (mode == MallocMode::standard) {
        // glibc reads these at start-up, so they would tune a run that claims not to be.
        for (const char* name : {"MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_TOP_PAD_",
                                 "MALLOC_MMAP_MAX_", "MALLOC_ARENA_MAX", "GLIBC_TUNABLES"})
            if (std::getenv(name))
                raster::cli::usage_error(program,
                                         std::string("--malloc default, but ") + name + " is set in the environment");
        return;
    }
    if (!raster::cli::tune_malloc()) throw raster::Error("mallopt refused the malloc thresholds");
}

const char* describe(MallocMode mode) {
    return mode == MallocMode::tuned ? "tuned (M_MMAP_THRESHOLD 32 MiB, M_TRIM_THRESHOLD 256 MiB, heap on huge pages)"
                                     : "glibc defaults";
}

// What both commands take besides raster::cli::RenderArgs.
struct Options {
    MallocMode mode = MallocMode::tuned;
    int samples = 0;  // the scene's
    raster::ViewOptions view;
};

int render(const raster::cli::RenderArgs& o, const Options& options, bool view) {
    apply(options.mode);
    raster::Scene scene = view ? raster::view_scene(o.scene, options.view) : raster::load_scene(o.scene);
    if (options.samples > 0) scene.samples = options.samples;
    raster::llvmpipe::GlRenderer renderer(scene);
    std::printf("GL_RENDERER       %s\n", renderer.renderer_name().c_str());
    std::printf("malloc            %s\n", describe(options.mode));
    const std::vector<double> ms = raster::cli::time_frames(o.frames, [&] { renderer.draw_frame(); });
    raster::write_png(renderer.read_color(), o.output);
    if (o.stats) raster::cli::print_frame_times(ms, scene.image.width, scene.image.height);
    return 0;
}

// --size WxH, each side 1 to max_image_side.
void parse_size(std::string_view text, raster::ViewOptions& view) {
    const std::size_t x = text.find('x');
    if (x == std::string_view::npos) raster::cli::usage_error(program, "--size: expected WIDTHxHEIGHT");
    view.width = raster::cli::parse_count(program, "--size", text.substr(0, x), raster::max_image_side);
    view.height = raster::cli::parse_count(program, "--size", text.substr(x + 1), raster::max_image_side);
}

int draw(int argc, char** argv, bool view) {
    Options options;
    const raster::cli::RenderArgs args = raster::cli::parse_render(
        program, argc, argv,
        [&](std::string_view arg, auto&& value) {
            if (arg == "--samples") {
                options.samples = raster::cli::parse_count(program, arg, value(), raster::max_samples);
                return true;
            }
            if (view && arg == "--size") {
                parse_size(value(), options.view);
                return true;
            }
            if (arg != "--malloc") return false;
            const std::string_view v = value();
            if (v == "tuned") options.mode = MallocMode::tuned;
            else if (v == "default") options.mode = MallocMode::standard;
            else raster::cli::usage_error(program, "--malloc expects tuned or default, got '" + std::string(v) + "'");
            return true;
        },
        view ? "view" : "render", view ? "model file" : "scene file");
    return render(args, options, view);
}

}  // namespace

int main(int argc, char** argv) {
    return raster::cli::run(
        program, argc, argv, [&] { return draw(argc, argv, false); },
        [&](std::string_view command) { return command == "view" ? draw(argc, argv, true) : -1; });
}
