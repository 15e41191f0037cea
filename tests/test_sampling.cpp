// Texture sampling (pipeline/sample.inl) of the ISA under test against a
// reference written here from OpenGL 4.6's rules (8.14 "Texture
// Minification", 8.14.2 "Coordinate Wrapping and Texel Selection", in
// double, on integer texel indices), within 1/255 per channel.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "isa_under_test.hpp"
#include "pipeline/rasterize.hpp"
#include "raster/mesh_io.hpp"

namespace raster {
namespace {

using pipeline::TexturePoint;

// Table 8.20: the wrap of an integer texel coordinate.
int wrap_texel(int i, int size, TextureWrap wrap) {
    switch (wrap) {
        case TextureWrap::repeat: return ((i % size) + size) % size;
        case TextureWrap::clamp: return std::clamp(i, 0, size - 1);
        case TextureWrap::mirror: {
            const auto mirror = [](int a) { return a >= 0 ? a : -(1 + a); };
            const int m = ((i % (2 * size)) + 2 * size) % (2 * size);
            return (size - 1) - mirror(m - size);
        }
    }
    return 0;
}

glm::dvec4 texel(const Texture& t, const TextureLevel& level, int i, int j) {
    i = wrap_texel(i, level.width, t.wrap_s);
    j = wrap_texel(j, level.height, t.wrap_t);
    return glm::dvec4(level.texels[std::size_t(j) * std::size_t(level.width) + std::size_t(i)]);
}

// GL_NEAREST or GL_LINEAR on one level (8.14.2: i = floor(u'), or i0 =
// floor(u' - 1/2), i1 = i0 + 1 and alpha = frac(u' - 1/2)).
glm::dvec4 reference_level(const Texture& t, const TextureLevel& level, double u, double v, bool linear) {
    const double x = u * level.width, y = v * level.height;
    if (!linear) return texel(t, level, int(std::floor(x)), int(std::floor(y)));
    const int i0 = int(std::floor(x - 0.5)), j0 = int(std::floor(y - 0.5));
    const double a = (x - 0.5) - i0, b = (y - 0.5) - j0;
    return (1 - a) * (1 - b) * texel(t, level, i0, j0) + a * (1 - b) * texel(t, level, i0 + 1, j0) +
           (1 - a) * b * texel(t, level, i0, j0 + 1) + a * b * texel(t, level, i0 + 1, j0 + 1);
}

// 8.14: lambda = log2(rho), rho the larger derivative length in level-0
// texels; lambda <= 0 magnifies (GL_LINEAR); else GL_LINEAR_MIPMAP_LINEAR
// blends levels floor(lambda) and the next by its fraction, both clamped to q.
glm::dvec4 reference(const Texture& t, const TexturePoint& p) {
    if (t.filter != TextureFilter::trilinear)
        return reference_level(t, t.levels[0], p.u, p.v, t.filter == TextureFilter::bilinear);
    const double w = t.levels[0].width, h = t.levels[0].height;
    const double rho = std::max(std::hypot(p.du_dx * w, p.dv_dx * h), std::hypot(p.du_dy * w, p.dv_dy * h));
    const double lambda = std::log2(rho);
    const int q = int(t.levels.size()) - 1;
    if (!(lambda > 0.0)) return reference_level(t, t.levels[0], p.u, p.v, true);
    if (lambda >= q) return reference_level(t, t.levels[std::size_t(q)], p.u, p.v, true);
    const int d1 = int(std::floor(lambda));
    const double f = lambda - d1;
    return (1 - f) * reference_level(t, t.levels[std::size_t(d1)], p.u, p.v, true) +
           f * reference_level(t, t.levels[std::size_t(std::min(d1 + 1, q))], p.u, p.v, true);
}

Texture random_texture(int width, int height, TextureFilter filter, TextureWrap s, TextureWrap t, unsigned seed) {
    std::mt19937 random(seed);
    std::vector<std::uint8_t> rgba(std::size_t(width) * std::size_t(height) * 4);
    for (std::uint8_t& c : rgba) c = std::uint8_t(random() & 0xff);
    return make_texture(width, height, rgba, false, filter, s, t);
}

std::vector<glm::vec4> sample(const Texture& t, const std::vector<TexturePoint>& points) {
    std::vector<glm::vec4> out(points.size());
    pipeline::backend_for(Isa::automatic).sample_texture(t, points, out);
    return out;
}

// The largest channel difference from the reference over `points`.
double worst_error(const Texture& t, const std::vector<TexturePoint>& points) {
    const std::vector<glm::vec4> got = sample(t, points);
    double worst = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const glm::dvec4 want = reference(t, points[i]);
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(double(got[i][c]) - want[c]));
    }
    return worst;
}

constexpr TextureWrap wraps[] = {TextureWrap::repeat, TextureWrap::clamp, TextureWrap::mirror};

TEST_CASE("sampling: the packed levels hold each channel rounded to 16 bits as lround does, clamped, NaN as 0") {
    // Halfway points and their neighbours, the ends, and random values.
    std::vector<float> values = {0.0f, 1.0f, -0.0f, -1.0f, 2.0f, std::nanf(""), 1e-30f};
    for (int k = 0; k < 65535; k += 97) {
        const float half = (float(k) + 0.5f) / 65535.0f;
        values.insert(values.end(), {half, std::nextafter(half, 0.0f), std::nextafter(half, 1.0f)});
    }
    std::mt19937 random(7);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    while (values.size() % 4 != 0 || values.size() < 40000) values.push_back(unit(random));
    Texture t;
    t.levels.push_back({int(values.size() / 4), 1, std::vector<glm::vec4>(values.size() / 4), {}});
    std::memcpy(t.levels[0].texels.data(), values.data(), values.size() * sizeof(float));
    pack_texture_levels(t);
    REQUIRE(t.levels[0].packed.size() == values.size() / 2);
    for (std::size_t k = 0; k < values.size(); ++k) {
        const float c = values[k];
        const long want = std::isnan(c) ? 0 : std::lround(std::clamp(c, 0.0f, 1.0f) * 65535.0f);
        const std::uint32_t word = t.levels[0].packed[k / 2];
        CAPTURE(k);
        CAPTURE(c);
        CHECK(long(k % 2 == 0 ? word & 0xffff : word >> 16) == want);
    }
}

TEST_CASE("sampling: nearest and bilinear at texel centers, texel corners and anywhere, each wrap, within 1/255") {
    CAPTURE(test::isa_name(test::isa_under_test()));
    for (const TextureFilter filter : {TextureFilter::nearest, TextureFilter::bilinear}) {
        for (const TextureWrap ws : wraps) {
            for (const TextureWrap wt : wraps) {
                CAPTURE(int(filter));
                CAPTURE(int(ws));
                CAPTURE(int(wt));
                // Power-of-two sides, so that corners i / size are exact floats.
                const Texture t = random_texture(8, 4, filter, ws, wt, 7);
                std::vector<TexturePoint> centers, corners, anywhere;
                for (int j = -6; j < 10; ++j) {
                    for (int i = -10; i < 18; ++i) {
                        centers.push_back({(i + 0.5f) / 8.0f, (j + 0.5f) / 4.0f, 0, 0, 0, 0});
                        // Nearest is defined at a corner (floor), bilinear weighs the four texels alike.
                        corners.push_back({float(i) / 8.0f, float(j) / 4.0f, 0, 0, 0, 0});
                    }
                }
                std::mt19937 random(11);
                std::uniform_real_distribution<float> coordinate(-2.5f, 3.5f);
                for (int k = 0; k < 2000; ++k) anywhere.push_back({coordinate(random), coordinate(random), 0, 0, 0, 0});
                // A texel center samples that texel exactly, with either filter.
                const std::vector<glm::vec4> at_centers = sample(t, centers);
                for (std::size_t k = 0; k < centers.size(); ++k) {
                    const glm::dvec4 want = reference(t, centers[k]);
                    for (int c = 0; c < 4; ++c) CHECK(std::abs(at_centers[k][c] - want[c]) <= 0.5 / 65535.0 + 1e-7);
                }
                CHECK(worst_error(t, corners) <= 1.0 / 255.0);
                CHECK(worst_error(t, anywhere) <= 1.0 / 255.0);
            }
        }
    }
}

TEST_CASE("sampling: the wrap modes pick OpenGL's texels outside [0, 1]") {
    // One row of 4 texels 0, 1/255, 2/255, 3/255 in red: nearest at texel
    // i of the unwrapped axis shows which texel each mode picks.
    const std::vector<std::uint8_t> rgba{0, 0, 0, 255, 1, 0, 0, 255, 2, 0, 0, 255, 3, 0, 0, 255};
    const auto picked = [&](TextureWrap wrap, int i) {
        const Texture t = make_texture(4, 1, rgba, false, TextureFilter::nearest, wrap, wrap);
        return int(std::lround(sample(t, {{(i + 0.5f) / 4.0f, 0.5f, 0, 0, 0, 0}})[0].r * 255.0f));
    };
    for (int i = -8; i < 12; ++i) {
        CAPTURE(i);
        CHECK(picked(TextureWrap::repeat, i) == ((i % 4) + 4) % 4);
        CHECK(picked(TextureWrap::clamp, i) == std::clamp(i, 0, 3));
    }
    // Mirrored repeat: ... 1 0 | 0 1 2 3 | 3 2 1 0 | 0 1 ...
    const int mirrored[] = {0, 1, 2, 3, 3, 2, 1, 0};
    for (int i = -8; i < 12; ++i) {
        CAPTURE(i);
        CHECK(picked(TextureWrap::mirror, i) == mirrored[((i % 8) + 8) % 8]);
    }
}

TEST_CASE("sampling: trilinear level selection and weights, within 1/255") {
    CAPTURE(test::isa_name(test::isa_under_test()));
    for (const TextureWrap wrap : wraps) {
        CAPTURE(int(wrap));
        const Texture t = random_texture(64, 16, TextureFilter::trilinear, wrap, wrap, 3);
        REQUIRE(t.levels.size() == 7);  // 64x16 ... 1x1
        std::vector<TexturePoint> points;
        std::mt19937 random(5);
        std::uniform_real_distribution<float> coordinate(-1.5f, 2.5f);
        // lambda from -1 (magnified) through every level to past the chain,
        // along x or y, isotropic or not.
        for (float lambda = -1.0f; lambda <= 8.0f; lambda += 0.125f) {
            const float rho = std::exp2(lambda) / 64.0f;  // du per pixel for rho texels of level 0
            for (int k = 0; k < 8; ++k) {
                const float u = coordinate(random), v = coordinate(random);
                points.push_back({u, v, rho, 0, 0, 0});
                points.push_back({u, v, 0, 0, rho * 0.5f, rho * 64.0f / 16.0f});  // along v, the longer on y
                points.push_back({u, v, rho * 0.6f, rho * 0.8f * 64.0f / 16.0f, rho * 0.1f, 0});
            }
        }
        CHECK(worst_error(t, points) <= 1.0 / 255.0);
    }
    SUBCASE("the weights: halfway between levels 1 and 2 is their mean") {
        const Texture t = random_texture(16, 16, TextureFilter::trilinear, TextureWrap::repeat, TextureWrap::repeat, 9);
        const float rho = std::exp2(1.5f) / 16.0f;
        const glm::vec4 got = sample(t, {{0.3f, 0.6f, rho, 0, 0, 0}})[0];
        const glm::dvec4 l1 = reference_level(t, t.levels[1], 0.3, 0.6, true);
        const glm::dvec4 l2 = reference_level(t, t.levels[2], 0.3, 0.6, true);
        for (int c = 0; c < 4; ++c) CHECK(std::abs(got[c] - (l1[c] + l2[c]) / 2.0) <= 1.0 / 255.0);
    }
}

TEST_CASE("sampling: an sRGB texture is filtered in linear space") {
    // Texels 0 and 255 side by side, sRGB: halfway between them is linear
    // 0.5 (sRGB 188), not sRGB 128 (linear 0.2158605).
    const std::vector<std::uint8_t> rgba{0, 0, 0, 255, 255, 255, 255, 255};
    const Texture t = make_texture(2, 1, rgba, true, TextureFilter::bilinear, TextureWrap::clamp, TextureWrap::clamp);
    const glm::vec4 mid = sample(t, {{0.5f, 0.5f, 0, 0, 0, 0}})[0];
    CHECK(mid.r == doctest::Approx(0.5).epsilon(1e-4));
    CHECK(mid.a == doctest::Approx(1.0).epsilon(1e-6));
    // A mid-grey sRGB texel decodes by the sRGB curve.
    const std::vector<std::uint8_t> grey{128, 128, 128, 128};
    const Texture g = make_texture(1, 1, grey, true, TextureFilter::nearest, TextureWrap::repeat, TextureWrap::repeat);
    const glm::vec4 texel = sample(g, {{0.5f, 0.5f, 0, 0, 0, 0}})[0];
    CHECK(texel.r == doctest::Approx(0.2158605).epsilon(1e-5));
    CHECK(texel.a == doctest::Approx(128.0 / 255.0).epsilon(1e-4));  // alpha is linear
}

}  // namespace
}  // namespace raster
