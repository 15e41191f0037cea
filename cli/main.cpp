// raster: the command-line renderer. `raster render SCENE.json -o OUT.png`,
// `raster view MODEL -o OUT.png`, `raster batch JOBS.jsonl --out DIR`.
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "batch.hpp"
#include "command_line.hpp"
#include "raster/buffer_io.hpp"
#include "raster/error.hpp"
#include "raster/framebuffer.hpp"
#include "raster/image_io.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"
#include "raster/version.hpp"
#include "raster/view.hpp"

namespace {

constexpr const char* usage = R"(Usage:
  raster render SCENE.json -o OUT.png [--size WxH] [--samples N] [--frames N] [--threads N] [--isa ISA]
                [--png MODE] [--depth FILE [--depth-scale S]] [--normal FILE] [--object-id FILE]
                [--triangle-id FILE] [--camera-json FILE] [--stats]
  raster view MODEL -o OUT.png [--size WxH] [--azimuth DEG] [--elevation DEG] [--background R,G,B[,A]]
                [--samples N] [--frames N] [--threads N] [--isa ISA] [--png MODE]
                [--depth FILE [--depth-scale S]] [--normal FILE] [--object-id FILE]
                [--triangle-id FILE] [--camera-json FILE] [--stats]
  raster batch JOBS.jsonl --out DIR [--rank R --world-size W] [--force] [--threads N] [--isa ISA]
  raster --help | --version

Renders a scene file (see docs/scene-format.md) to a PNG, a thumbnail of a
model file (.gltf, .glb, .obj, .ply, .stl: framed and lit without a scene
file, docs/view.md), or many from a JOBS file, one JSON object per line
(docs/batch.md). Every option taking a value accepts --opt value and
--opt=value.

Options:
  -o, --output FILE   PNG to write, or - for standard output. A file is
                      written to a temporary file, then renamed (nothing is
                      written if anything fails; a link is followed, a mode
                      kept); a device or FIFO is written in place. A name
                      ending in other than .png is refused
  --size WxH          render a W x H image instead of the scene's image size
                      (each 1 to 16384), e.g. --size 320x240 for a preview
  --samples N         samples per pixel, 1, 2, 4, 8 or 16, instead of the
                      scene's render.samples (default 1): anti-aliased edges
  --frames N          render the frame N times (for timing) and write the last
                      (default 1)
  --threads N         render with N threads, this one included (1 to 256;
                      1 starts no worker thread). Default: the RASTER_THREADS
                      environment variable, else the hardware's thread count.
                      The image is the same for every N
  --isa ISA           scalar, sse4, avx2, avx512 or auto (default: auto, which
                      is RASTER_ISA from the environment if set, else the
                      widest ISA this CPU has); an ISA the CPU lacks is an error
  --png MODE          fast (the default: our run-length deflate) or small
                      (libdeflate at level 12: about half the size, hundreds
                      of times slower; for images that are kept)
  --depth FILE        also write the depth map: camera Z per pixel (distance
                      along the view axis, +inf on the background), float32,
                      as .npy (NumPy) or .exr (OpenEXR, channel Z), or as a
                      16-bit .png of round(Z * scale), 0 on the background
                      and out of range, by the name (docs/outputs.md)
  --depth-scale S     the .png depth map's units per world unit (default
                      1000: millimeters of meters)
  --normal FILE       also write the normal map: the world-space unit shading
                      normal per pixel (0,0,0 on the background), float32 x 3,
                      as .npy or .exr (channels X, Y, Z)
  --object-id FILE    also write the object ids: the scene object's index + 1
                      per pixel, 0 on the background (view: 1 for the model),
                      as .npy (uint32) or a 16-bit .png (refused if an id
                      does not fit)
  --triangle-id FILE  also write the triangle ids: the triangle's index in its
                      mesh, as .npy (uint32, 4294967295 on the background) or
                      a 16-bit .png of the index + 1 (0 on the background)
                      Every buffer is the pixel center's, as one sample gives
                      it, whatever --samples is (docs/outputs.md)
  --camera-json FILE  also write the camera as JSON: K, the pose, near, far,
                      the image size and the depth convention, enough to
                      back-project the depth map (docs/outputs.md)
  --stats             print the ISA, thread and sample counts in use, triangle
                      counts, pixels shaded, the shadow maps' triangles,
                      texels and ms, and the median frame time (clear + all
                      draws + finish) over the frames

View options (docs/view.md):
  --size WxH          the thumbnail's size (default 512x512)
  --azimuth DEG       the camera turned DEG degrees about +Y from the front
                      (+Z) toward +X (default 30)
  --elevation DEG     the camera raised DEG degrees, -90 to 90 (default 20)
  --background R,G,B  linear RGB, each 0 to 1 (default 0.25,0.25,0.25: a
                      mid gray); R,G,B,A with an alpha below 1 writes an
                      RGBA PNG, transparent where the model is not

Batch options (docs/batch.md):
  --out DIR           the folder each job's "output" is relative to
  --rank R            this process's shard: job i is rank i mod W's (R from 0);
  --world-size W      default from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT,
                      or JOB_COMPLETION_INDEX with --world-size, else 0 of 1
  --force             redraw jobs whose output exists (default: skip them)
  -h, --help          this text (also after render, view or batch)
  --version           the version and the ISA auto-detection picks

Exit status: 0 on success, 1 if the scene, model or a mesh cannot be read or the
image cannot be written (batch: if any job failed), 2 for a usage error.
)";

constexpr raster::cli::Program program{"raster", usage};

struct Options {
    raster::cli::RenderArgs args;
    int threads = 0;  // 0: RendererConfig's default
    int samples = 0;  // --samples; 0: the scene's
    raster::Isa isa = raster::Isa::automatic;
    raster::PngOptions png{};
    int width = 0, height = 0;                   // --size; 0: the scene's (view: ViewOptions')
    raster::ViewOptions view;                    // raster view's --azimuth, --elevation, --background
    std::string depth, camera_json;              // --depth, --camera-json; empty: not written
    std::string normal, object_id, triangle_id;  // --normal, --object-id, --triangle-id; likewise
    float depth_scale = 1000.0f;                 // --depth-scale: a 16-bit PNG depth map's units per world unit
};

// --size WxH, each side 1 to max_image_side.
void parse_size(std::string_view text, Options& o) {
    const std::size_t x = text.find('x');
    const auto side = [&](std::string_view part) { return raster::args::parse_int(part, 1, raster::max_image_side); };
    const auto width = x == std::string_view::npos ? std::nullopt : side(text.substr(0, x));
    const auto height = x == std::string_view::npos ? std::nullopt : side(text.substr(x + 1));
    if (!width || !height)
        raster::cli::usage_error(program, "--size: expected WIDTHxHEIGHT, each a whole number from 1 to " +
                                              std::to_string(raster::max_image_side) + ", got '" + std::string(text) +
                                              "'");
    o.width = int(*width);
    o.height = int(*height);
}

// A number, or a usage error naming `flag`.
float parse_number(std::string_view flag, std::string_view text) {
    float value = 0.0f;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
        raster::cli::usage_error(program, std::string(flag) + ": expected a number, got '" + std::string(text) + "'");
    return value;
}

// --background R,G,B, each 0 to 1.
// R,G,B or R,G,B,A, each 0 to 1 (alpha 1 when not given).
glm::vec4 parse_color(std::string_view flag, std::string_view text) {
    const auto refuse = [&](const char* what) {
        raster::cli::usage_error(program,
                                 std::string(flag) + ": expected " + what + ", got '" + std::string(text) + "'");
    };
    glm::vec4 color(1.0f);
    std::string_view rest = text;
    for (int c = 0; c < 4; ++c) {
        const std::size_t comma = rest.find(',');
        if (comma == std::string_view::npos && c < 2) refuse("R,G,B or R,G,B,A");
        color[c] = parse_number(flag, rest.substr(0, comma));
        if (!(color[c] >= 0.0f && color[c] <= 1.0f)) refuse("each of R,G,B(,A) from 0 to 1");
        if (comma == std::string_view::npos) break;
        if (c == 3) refuse("R,G,B or R,G,B,A");
        rest = rest.substr(comma + 1);
    }
    return color;
}

// The options `render` and `view` share; false for one they do not know.
template <class Value>
bool parse_drawing_option(std::string_view arg, Value&& value, Options& o) {
    if (arg == "--size") {
        parse_size(value(), o);
    } else if (arg == "--threads") {
        o.threads = raster::cli::parse_count(program, arg, value(), 256);
    } else if (arg == "--samples") {
        o.samples = raster::cli::parse_count(program, arg, value(), raster::max_samples);
        if (!raster::valid_sample_count(o.samples))
            raster::cli::usage_error(program, "--samples: expected 1, 2, 4, 8 or 16, got " + std::to_string(o.samples));
    } else if (arg == "--isa") {
        const char* text = value();
        try {
            o.isa = raster::parse_isa(text);
        } catch (const raster::Error& e) {
            raster::cli::usage_error(program, std::string("--isa: ") + e.what());
        }
    } else if (arg == "--depth") {
        o.depth = value();
        if (!raster::depth_file_kind(o.depth))
            raster::cli::usage_error(program, "--depth " + o.depth + ": expected a name ending in .npy, .exr or .png");
    } else if (arg == "--normal") {
        o.normal = value();
        const std::string ext = std::filesystem::path(o.normal).extension().string();
        if (ext != ".npy" && ext != ".exr")
            raster::cli::usage_error(program, "--normal " + o.normal + ": expected a name ending in .npy or .exr");
    } else if (arg == "--object-id" || arg == "--triangle-id") {
        std::string& file = arg == "--object-id" ? o.object_id : o.triangle_id;
        file = value();
        if (!raster::id_file_kind(file))
            raster::cli::usage_error(program,
                                     std::string(arg) + " " + file + ": expected a name ending in .npy or .png");
    } else if (arg == "--depth-scale") {
        o.depth_scale = parse_number(arg, value());
        if (!(o.depth_scale > 0.0f)) raster::cli::usage_error(program, "--depth-scale: expected a number > 0");
    } else if (arg == "--camera-json") {
        o.camera_json = value();
    } else if (arg == "--png") {
        const std::string_view mode = value();
        if (mode != "fast" && mode != "small")
            raster::cli::usage_error(program, "--png expects fast or small, got '" + std::string(mode) + "'");
        o.png.mode = mode == "small" ? raster::PngMode::small : raster::PngMode::fast;
    } else {
        return false;
    }
    return true;
}

Options parse_render(int argc, char** argv) {
    Options o;
    o.args = raster::cli::parse_render(
        program, argc, argv, [&](std::string_view arg, auto&& value) { return parse_drawing_option(arg, value, o); });
    return o;
}

Options parse_view(int argc, char** argv) {
    Options o;
    o.args = raster::cli::parse_render(
        program, argc, argv,
        [&](std::string_view arg, auto&& value) {
            if (arg == "--azimuth") {
                o.view.azimuth_deg = parse_number(arg, value());
            } else if (arg == "--elevation") {
                o.view.elevation_deg = parse_number(arg, value());
                if (!(o.view.elevation_deg >= -90.0f && o.view.elevation_deg <= 90.0f))
                    raster::cli::usage_error(program, "--elevation: expected -90 to 90 degrees");
            } else if (arg == "--background") {
                const glm::vec4 color = parse_color(arg, value());
                o.view.background = glm::vec3(color);
                o.view.background_alpha = color.a;
            } else {
                return parse_drawing_option(arg, value, o);
            }
            return true;
        },
        "view", "model file");
    if (o.width > 0) {
        o.view.width = o.width;
        o.view.height = o.height;
    }
    return o;
}

// The output path -o names ("-": standard output); a usage error for a name
// that is not a PNG's, before anything is read.
std::filesystem::path output_path(const Options& o) {
    const std::filesystem::path output = o.args.output == "-" ? "/dev/stdout" : o.args.output;
    std::string ext = output.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (!ext.empty() && ext != ".png")
        raster::cli::usage_error(program, o.args.output + ": cannot write PNG: the name ends in " + ext +
                                              " and PNG is the only format written");
    return output;
}

// Draws `scene` --frames times, writes the last to `output`, prints --stats.
int draw(const Options& o, const raster::Scene& scene, const std::filesystem::path& output) {
    const int width = o.width > 0 ? o.width : scene.image.width;
    const int height = o.height > 0 ? o.height : scene.image.height;
    const int samples = o.samples > 0 ? o.samples : scene.samples;
    raster::Renderer renderer(width, height, {.isa = o.isa, .threads = o.threads, .samples = samples});
    const raster::OutputRequest outputs{.depth = !o.depth.empty(),
                                        .normal = !o.normal.empty(),
                                        .object_id = !o.object_id.empty(),
                                        .triangle_id = !o.triangle_id.empty()};
    // Only a depth map needs the frame's depth written back.
    const std::vector<double> ms =
        raster::cli::time_frames(o.args.frames, [&] { raster::draw_scene(renderer, scene, outputs.depth, outputs); });
    const raster::Framebuffer& framebuffer = renderer.framebuffer();
    // A transparent background makes the PNG RGBA even where geometry
    // covers every pixel (docs/scene-format.md, "Alpha").
    raster::PngOptions png = o.png;
    png.alpha = png.alpha || scene.image.background_alpha < 1.0f;
    raster::write_png(framebuffer, output, png);
    const raster::FrameOutputs& buffers = renderer.outputs();
    if (outputs.depth)
        raster::write_depth(o.depth,
                            {raster::camera_depth({buffers.depth, width, height, 1}, scene.camera), width, height, 1},
                            o.depth_scale);
    if (outputs.normal) raster::write_normals(o.normal, {buffers.normal, width, height, 3});
    if (outputs.object_id) raster::write_ids(o.object_id, {buffers.object_id, width, height, 1});
    if (outputs.triangle_id) raster::write_ids(o.triangle_id, {buffers.triangle_id, width, height, 1}, 1);
    if (!o.camera_json.empty()) raster::write_camera_json(o.camera_json, scene.camera, width, height);
    if (o.args.stats) {
        FILE* const report = o.args.output == "-" ? stderr : stdout;  // not into the PNG
        const raster::FrameStats& s = renderer.stats();
        std::fprintf(report, "isa               %s\n", raster::to_string(renderer.isa()));
        std::fprintf(report, "triangles in      %llu\n", (unsigned long long)s.triangles_in);
        std::fprintf(report, "triangles clipped %llu\n", (unsigned long long)s.triangles_clipped);
        std::fprintf(report, "triangles culled  %llu\n", (unsigned long long)s.triangles_culled);
        std::fprintf(report, "triangles drawn   %llu\n", (unsigned long long)s.triangles_drawn);
        std::fprintf(report, "pixels shaded     %llu\n", (unsigned long long)s.pixels_shaded);
        if (s.shadow_triangles > 0 || s.shadow_texels > 0 || s.shadow_ms > 0.0)
            std::fprintf(report, "shadow maps       %llu triangles, %llu texels written, %.2f ms\n",
                         (unsigned long long)s.shadow_triangles, (unsigned long long)s.shadow_texels, s.shadow_ms);
        std::fprintf(report, "threads           %d\n", renderer.threads());
        std::fprintf(report, "samples           %d\n", renderer.samples());
        raster::cli::print_frame_times(ms, width, height, report);
    }
    return 0;
}

int render(const Options& o) {
    const std::filesystem::path output = output_path(o);
    return draw(o, raster::load_scene(o.args.scene), output);
}

int view(const Options& o) {
    const std::filesystem::path output = output_path(o);
    return draw(o, raster::view_scene(o.args.scene, o.view), output);
}

}  // namespace

int main(int argc, char** argv) {
    // A view or a batch allocates and frees model-sized blocks; llvmpipe's
    // reference runs tuned the same way. Speed only: a refusal leaves glibc's defaults.
    raster::cli::tune_malloc();
    return raster::cli::run(
        program, argc, argv, [&] { return render(parse_render(argc, argv)); },
        [&](std::string_view command) {
            if (command == "view") return view(parse_view(argc, argv));
            if (command == "batch") return raster::cli::batch_command(program, argc, argv);
            if (command != "--version") return -1;
            std::printf("raster %s\nisa %s (auto-detected)\n", raster::version_string,
                        raster::to_string(raster::detected_isa()));
            return 0;
        });
}
