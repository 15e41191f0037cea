// Parity with Mesa's llvmpipe (docs/llvmpipe.md): every scene in tests/scenes/
// and bench/scenes/ drawn by the library (default configuration) and by the OpenGL reference
// renderer in bench/llvmpipe/, from the same loaded Scene, must agree with
// PSNR >= 40 dB and at most 0.5% of pixels differing by more than 2/255 in any
// channel. The two differ by design only where rasterization rules do (fill
// rule ties, llvmpipe's own snapping and interpolation), so the bound is on
// how many pixels may differ, not on a perfect match.
//
// The pictures and an amplified difference image are written to
// RASTER_PARITY_OUT (build/parity/tests/, build/parity/bench/) for a person to look at.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "gl_renderer.hpp"
#include "raster/image_io.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"
#include "scene_files.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path source_dir = RASTER_SOURCE_DIR;
const fs::path out_dir = RASTER_PARITY_OUT;

constexpr double min_psnr_db = 40.0;
constexpr int max_close_difference = 2;     // of 255, per channel
constexpr double max_far_fraction = 0.005;  // of all pixels

struct Agreement {
    double psnr_db = std::numeric_limits<double>::infinity();
    long differing = 0;   // some channel differs at all
    long far_pixels = 0;  // some channel differs by more than max_close_difference
    long pixels = 0;
    long width = 0;
    int max_difference = 0;
    std::vector<long> first_far;  // indices of the first few far pixels, for the report
};

constexpr std::size_t far_pixels_listed = 8;

int channel(std::uint32_t pixel, int c) { return int(pixel >> (8 * c) & 0xffu); }

std::string rgb(std::uint32_t pixel) {
    char text[32];
    std::snprintf(text, sizeof text, "(%d, %d, %d)", channel(pixel, 0), channel(pixel, 1), channel(pixel, 2));
    return text;
}

// PSNR over the R, G and B channels of every pixel; alpha is 255 on both sides.
// `diff` receives the differences amplified 16x, pixels beyond the close bound
// marked in pure red.
Agreement compare(const raster::Framebuffer& a, const raster::Framebuffer& b, raster::Framebuffer& diff) {
    Agreement r;
    r.width = a.width();
    r.pixels = r.width * a.height();
    double squared = 0.0;
    for (long p = 0; p < r.pixels; ++p) {
        int worst = 0;
        std::uint32_t shown = 0xff000000u;
        for (int c = 0; c < 3; ++c) {
            const int d = std::abs(channel(a.color()[p], c) - channel(b.color()[p], c));
            squared += double(d) * d;
            worst = std::max(worst, d);
            shown |= std::uint32_t(std::min(255, d * 16)) << (8 * c);
        }
        if (worst > 0) ++r.differing;
        if (worst > max_close_difference) {
            ++r.far_pixels;
            if (r.first_far.size() < far_pixels_listed) r.first_far.push_back(p);
            shown = 0xff0000ffu;
        }
        diff.color()[p] = shown;
        r.max_difference = std::max(r.max_difference, worst);
    }
    const double mse = squared / (3.0 * double(r.pixels));
    if (mse > 0.0) r.psnr_db = 10.0 * std::log10(255.0 * 255.0 / mse);
    return r;
}

raster::Framebuffer render_raster(const raster::Scene& scene) {
    raster::Renderer renderer(scene.image.width, scene.image.height, {.samples = scene.samples});
    raster::draw_scene(renderer, scene);
    return renderer.framebuffer();
}

raster::Framebuffer render_llvmpipe(const raster::Scene& scene,
                                    raster::llvmpipe::WindowOrigin origin = raster::llvmpipe::WindowOrigin::top) {
    raster::llvmpipe::GlRenderer renderer(scene, origin);
    const std::string name = renderer.renderer_name();
    CHECK_MESSAGE(name.find("llvmpipe") != std::string::npos, "GL_RENDERER is '" << name << "', not llvmpipe");
    renderer.draw_frame();
    return renderer.read_color();
}

// Renders every scene in `dir` both ways, writes the three pictures and checks the bounds.
void check_parity(const fs::path& dir, std::size_t min_scenes, int samples = 1) {
    const std::vector<fs::path> scenes = raster::test::scene_files(dir);
    CHECK(scenes.size() >= min_scenes);
    for (const fs::path& file : scenes) {
        const std::string name = file.stem().string();
        CAPTURE(name);
        raster::Scene scene = raster::load_scene(file);
        scene.samples = samples;
        const raster::Framebuffer ours = render_raster(scene);
        const raster::Framebuffer theirs = render_llvmpipe(scene);
        raster::Framebuffer diff(ours.width(), ours.height());
        const Agreement a = compare(ours, theirs, diff);
        std::string folder = dir.parent_path().filename().string();
        if (samples > 1) {
            folder += '_';
            folder += std::to_string(samples);
            folder += 'x';
        }
        const fs::path out = out_dir / folder;
        fs::create_directories(out);
        raster::write_png(ours, out / (name + ".raster.png"));
        raster::write_png(theirs, out / (name + ".llvmpipe.png"));
        raster::write_png(diff, out / (name + ".diff.png"));
        MESSAGE(name << ": PSNR " << a.psnr_db << " dB; of " << a.pixels << " pixels " << a.differing << " differ, "
                     << a.far_pixels << " by more than " << max_close_difference << "; max difference "
                     << a.max_difference);
        for (const long p : a.first_far)
            MESSAGE("  pixel (" << p % a.width << ", " << p / a.width << "): ours " << rgb(ours.color()[p])
                                << ", llvmpipe " << rgb(theirs.color()[p]));
        CHECK(a.psnr_db >= min_psnr_db);
        CHECK(double(a.far_pixels) <= max_far_fraction * double(a.pixels));
    }
}

}  // namespace

TEST_SUITE("llvmpipe") {
    TEST_CASE("every test scene matches llvmpipe's picture") { check_parity(source_dir / "tests/scenes", 7); }

    // llvmpipe's 4x pattern, drawn y-down (WindowOrigin::top), is the
    // standard one; its resolve averages 8-bit samples where Raster's
    // averages 16-bit linear ones, which moves edge pixels by a unit or so.
    TEST_CASE("every test scene at 4 samples matches llvmpipe's 4x picture") {
        check_parity(source_dir / "tests/scenes", 7, 4);
    }

    // Shadowed scenes (docs/scene-format.md, "Shadows"): the reference draws
    // the same maps (a depth FBO, the contract's projection and linear
    // depth) and looks them up with texelFetch.
    TEST_CASE("every shadowed scene matches llvmpipe's picture") {
        check_parity(source_dir / "tests/shadow_scenes", 2);
    }

    // The benchmark scenes too (the procedural ones and the scanned and CAD
    // meshes of bench/models/), so bench/compare times two renderers drawing
    // one picture.
    TEST_CASE("every benchmark scene matches llvmpipe's picture") { check_parity(source_dir / "bench/scenes", 14); }

    // The bounds must be tight enough to see a real disagreement: the same
    // scene with one render option changed on our side fails them.
    TEST_CASE("a one-option change fails the parity bounds") {
        raster::Scene scene = raster::load_scene(source_dir / "tests/scenes/sphere_phong.json");
        raster::Framebuffer theirs = render_llvmpipe(scene);
        SUBCASE("Blinn-Phong instead of Phong") { scene.render.reflection = raster::Reflection::blinn_phong; }
        SUBCASE("Gouraud instead of Phong") { scene.render.shading = raster::Shading::gouraud; }
        SUBCASE("sRGB encoded") { scene.render.srgb = true; }
        SUBCASE("unshadowed") {
            scene = raster::load_scene(source_dir / "tests/shadow_scenes/sphere_directional.json");
            theirs = render_llvmpipe(scene);
            scene.lights[1].shadow.enabled = false;
        }
        const raster::Framebuffer ours = render_raster(scene);
        raster::Framebuffer diff(ours.width(), ours.height());
        const Agreement a = compare(ours, theirs, diff);
        MESSAGE("PSNR " << a.psnr_db << " dB, " << a.far_pixels << " pixels differ by more than "
                        << max_close_difference);
        CHECK((a.psnr_db < min_psnr_db || double(a.far_pixels) > max_far_fraction * double(a.pixels)));
    }

    // fill_rule.json puts pixel centers exactly on the shared edges of four
    // quads meeting at the image center (row 127 and column 127 of 255). In
    // GL's own orientation llvmpipe gives row 127 to the quads above it;
    // Raster's top-left rule, in the image's orientation, to those below.
    // Column 127 (left edges) agrees either way, and nothing else differs.
    TEST_CASE("in GL's orientation only the horizontal ties differ") {
        const raster::Scene scene = raster::load_scene(source_dir / "tests/scenes/fill_rule.json");
        const raster::Framebuffer ours = render_raster(scene);
        const raster::Framebuffer theirs = render_llvmpipe(scene, raster::llvmpipe::WindowOrigin::bottom);
        const int w = ours.width(), h = ours.height();
        REQUIRE(w == 255);
        REQUIRE(h == 255);
        long differing = 0, in_tie_row = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::uint32_t a = ours.pixel(x, y), b = theirs.pixel(x, y);
                if (a == b) continue;
                ++differing;
                if (y != h / 2) continue;
                ++in_tie_row;
                // Theirs is the color of the quad above, ours of the one below.
                CHECK(b == ours.pixel(x, y - 1));
                CHECK(a == ours.pixel(x, y + 1));
            }
        CHECK(differing == w);
        CHECK(in_tie_row == w);
    }
}
