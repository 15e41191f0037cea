// Parity with Mesa's llvmpipe (docs/llvmpipe.md): every scene in tests/scenes/
// and bench/scenes/ drawn by the library (default configuration) and by the OpenGL reference
// renderer in bench/llvmpipe/, from the same loaded Scene, must agree with
// PSNR >= 40 dB and at most 0.5% of pixels differing by more than 2/255 in any
// channel. The two differ by design only where rasterization rules do (fill
// rule ties, llvmpipe's own snapping and interpolation), so the bound is on
// how many pixels may differ, not on a perfect match.
//
// Textured, vertex-colored and blended scenes (tests/texture_scenes/,
// docs/textures.md) have bounds of their own: trilinear filtering may pick a
// slightly different level of detail on the two sides, so those scenes need
// 35 dB, the others 40 dB.
//
// The pictures and an amplified difference image are written to
// RASTER_PARITY_OUT (build/parity/tests/, build/parity/bench/) for a person to look at.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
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

// What a group of scenes must reach.
struct Bounds {
    double min_psnr_db = ::min_psnr_db;
    double max_far_fraction = ::max_far_fraction;
};
// Trilinear: the 35 dB; texel edges minified toward a horizon fall
// on either side of a pixel where the two levels of detail differ a little.
constexpr Bounds trilinear_bounds{35.0, 0.02};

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

// Renders one scene file both ways, writes the three pictures to
// out_dir/folder (with _Nx for N samples) and checks the bounds.
void check_scene(const fs::path& file, const std::string& folder, int samples, const Bounds& bounds) {
    const std::string name = file.stem().string();
    CAPTURE(name);
    raster::Scene scene = raster::load_scene(file);
    scene.samples = samples;
    const raster::Framebuffer ours = render_raster(scene);
    const raster::Framebuffer theirs = render_llvmpipe(scene);
    raster::Framebuffer diff(ours.width(), ours.height());
    const Agreement a = compare(ours, theirs, diff);
    const fs::path out = out_dir / (samples > 1 ? folder + '_' + std::to_string(samples) + 'x' : folder);
    fs::create_directories(out);
    raster::write_png(ours, out / (name + ".raster.png"));
    raster::write_png(theirs, out / (name + ".llvmpipe.png"));
    raster::write_png(diff, out / (name + ".diff.png"));
    MESSAGE(name << ": PSNR " << a.psnr_db << " dB; of " << a.pixels << " pixels " << a.differing << " differ, "
                 << a.far_pixels << " by more than " << max_close_difference << "; max difference "
                 << a.max_difference);
    for (const long p : a.first_far)
        MESSAGE("  pixel (" << p % a.width << ", " << p / a.width << "): ours " << rgb(ours.color()[p]) << ", llvmpipe "
                            << rgb(theirs.color()[p]));
    CHECK(a.psnr_db >= bounds.min_psnr_db);
    CHECK(double(a.far_pixels) <= bounds.max_far_fraction * double(a.pixels));
}

// check_scene for every scene in `dir` whose name starts with `prefix`.
void check_parity(const fs::path& dir, std::size_t min_scenes, int samples = 1, const Bounds& bounds = {},
                  std::string_view prefix = "") {
    std::size_t checked = 0;
    for (const fs::path& file : raster::test::scene_files(dir)) {
        if (!file.stem().string().starts_with(prefix)) continue;
        check_scene(file, dir.parent_path().filename().string(), samples, bounds);
        ++checked;
    }
    CHECK(checked >= min_scenes);
}

// A trilinear texture whose every texel on level k is (k / (levels - 1),
// k mod 2, 1, 1): drawn as a bare emission map, a pixel's red is its level
// of detail lambda (clamped to the chain) to within a few hundredths of a
// level, its green lambda's fraction (or 1 minus it, on odd levels) to
// 1/255, and blue marks the surface.
std::shared_ptr<const raster::Texture> level_ramp(int size) {
    raster::Texture t;
    t.source = "level ramp";
    t.srgb = false;
    t.filter = raster::TextureFilter::trilinear;
    int levels = 1;
    while ((size >> levels) > 0) ++levels;
    for (int k = 0; k < levels; ++k) {
        const int side = size >> k;
        const float value = float(k) / float(levels - 1);
        const glm::vec4 texel(value, float(k % 2), 1.0f, 1.0f);
        t.levels.push_back({side, side, std::vector<glm::vec4>(std::size_t(side) * side, texel), {}});
    }
    raster::pack_texture_levels(t);
    return std::make_shared<const raster::Texture>(std::move(t));
}

// lambda from a level_ramp pixel: the level k next to red's coarse lambda
// whose fraction from green lands closest to it.
double lambda_of(std::uint32_t pixel, int levels) {
    const double coarse = channel(pixel, 0) * double(levels - 1) / 255.0, green = channel(pixel, 1) / 255.0;
    double best = -1.0;
    for (int k = std::max(0, int(coarse) - 1); k <= std::min(levels - 1, int(coarse) + 1); ++k) {
        const double lambda = k + (k % 2 == 0 ? green : 1.0 - green);
        if (best < 0.0 || std::abs(lambda - coarse) < std::abs(best - coarse)) best = lambda;
    }
    return best;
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

    const fs::path textured = source_dir / "tests/texture_scenes";
    TEST_CASE("textured scenes, nearest and bilinear, match llvmpipe's picture") {
        check_parity(textured, 4, 1, {}, "bilinear_");
    }
    TEST_CASE("textured scenes, trilinear, match llvmpipe's picture") {
        check_parity(textured, 2, 1, trilinear_bounds, "trilinear_");
    }
    TEST_CASE("vertex-colored PLY and OBJ scenes match llvmpipe's picture") {
        check_parity(textured, 2, 1, {}, "vertex_colors_");
    }
    // Blended parts sorted as draw_scene sorts them, premultiplied over; the
    // reference blends in an sRGB target when the scene is sRGB-encoded.
    TEST_CASE("blended scenes match llvmpipe's picture") {
        check_parity(textured, 2, 1, {}, "blend_");
        check_scene(source_dir / "demos/scenes/glass.json", "demos", 1, {});
    }
    // Multisampled, a surface draw's mask is tested once per pixel on both
    // sides and blends run per sample; the reference resolves sRGB scenes
    // in linear space as Raster does.
    TEST_CASE("textured and blended scenes at 4 samples match llvmpipe's 4x picture") {
        check_parity(textured, 6, 4, {}, "b");  // bilinear_ and blend_
        check_parity(textured, 2, 4, {}, "vertex_colors_");
        check_parity(textured, 2, 4, trilinear_bounds, "trilinear_");
    }

    // How far apart the two levels of detail are: the trilinear floor with a
    // map whose levels are solid colors that spell out each pixel's lambda
    // (level_ramp), to 1/255 of a level.
    TEST_CASE("trilinear level of detail against llvmpipe's") {
        raster::Scene scene = raster::load_scene(textured / "trilinear_floor.json");
        scene.objects.resize(1);
        scene.render.srgb = false;
        scene.image.background = glm::vec3(0.0f);
        raster::SurfaceMaterial bare;
        bare.shading = {glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(1.0f), 1.0f};
        bare.emission_map = level_ramp(256);
        const int levels = int(bare.emission_map->levels.size());
        for (raster::ModelPart& part : scene.objects[0].parts) part.material = bare;
        const raster::Framebuffer ours = render_raster(scene);
        const raster::Framebuffer theirs = render_llvmpipe(scene);
        double sum = 0.0, signed_sum = 0.0, worst = 0.0;
        long pixels = 0, apart = 0;
        for (long p = 0; p < long(ours.width()) * ours.height(); ++p) {
            if (channel(ours.color()[p], 2) != 255 || channel(theirs.color()[p], 2) != 255) continue;
            const double signed_d = lambda_of(theirs.color()[p], levels) - lambda_of(ours.color()[p], levels);
            const double d = std::abs(signed_d);
            signed_sum += signed_d;
            sum += d;
            worst = std::max(worst, d);
            if (d > 0.1) ++apart;
            ++pixels;
        }
        REQUIRE(pixels > 10000);
        const double mean = sum / double(pixels);
        MESSAGE("lambda, llvmpipe's less Raster's, over " << pixels << " pixels: mean " << signed_sum / double(pixels)
                                                          << ", mean |difference| " << mean << " of a level, max "
                                                          << worst << ", " << apart << " pixels more than 0.1 apart");
        CHECK(mean < 0.05);
        CHECK(worst < 0.1);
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
