// Lane types and fast math (math/simd/, math/fast_math.hpp), for the ISA
// under test (RASTER_ISA, see tests/isa_under_test.hpp) against width 1:
// IEEE-exact operations must give the scalar bits, madd and the hardware
// estimates their documented error, and rcp, rsqrt, exp2, log2, pow and powi are
// measured against the double-precision std functions over their whole
// domains, the maximum error reported with MESSAGE. The sRGB encoder by
// table (pipeline/color.hpp) is held here to its std::pow reference.
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include "isa_under_test.hpp"
#include "lane_suite.hpp"
#include "pipeline/color.hpp"
#include "raster/renderer.hpp"

using namespace raster;
using namespace raster::test;

namespace {

constexpr int lanes = 1 << 16;

LaneApply apply_for(Isa isa) {
    switch (isa) {
#if RASTER_SIMD
        case Isa::sse4: return &apply_lanes_sse4;
        case Isa::avx2: return &apply_lanes_avx2;
        case Isa::avx512: return &apply_lanes_avx512;
#endif
        default: return &apply_lanes_scalar;
    }
}

int width_of(Isa isa) {
    switch (isa) {
        case Isa::sse4: return 4;
        case Isa::avx2: return 8;
        case Isa::avx512: return 16;
        default: return 1;
    }
}

struct Inputs {
    std::vector<float> a, b, c;
    std::vector<std::int32_t> i, j;
};

struct Outputs {
    std::vector<float> f = std::vector<float>(lanes);
    std::vector<std::int32_t> i = std::vector<std::int32_t>(3 * lanes);
};

Outputs run(LaneApply apply, LaneOp op, const Inputs& in) {
    Outputs out;
    apply(op, {in.a.data(), in.b.data(), in.c.data(), in.i.data(), in.j.data(), out.f.data(), out.i.data(), lanes});
    return out;
}

// Any 32-bit pattern: every exponent, subnormals, infinities and NaNs, with a
// quarter of the lanes drawn from a small set so that ties and equal
// operands occur.
Inputs any_inputs(std::uint32_t seed) {
    std::mt19937 rng(seed);
    const float specials[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 2.5f, -3.5f, INFINITY, -INFINITY, NAN, 1e-40f};
    auto value = [&] {
        if (rng() % 4 == 0) return specials[rng() % std::size(specials)];
        return std::bit_cast<float>(std::uint32_t(rng()));
    };
    auto integer = [&] { return rng() % 4 == 0 ? std::int32_t(rng() % 7) - 3 : std::int32_t(rng()); };
    Inputs in;
    for (int k = 0; k < lanes; ++k) {
        in.a.push_back(value());
        in.b.push_back(value());
        in.c.push_back(value());
        in.i.push_back(integer());
        in.j.push_back(integer());
    }
    return in;
}

// Inputs whose `a` lanes are `f(k)` for k in [0, lanes), the rest from any_inputs.
template <class Fn>
Inputs inputs_from(Fn f, std::uint32_t seed) {
    Inputs in = any_inputs(seed);
    for (int k = 0; k < lanes; ++k) in.a[k] = f(k);
    return in;
}

bool same(float x, float y) {
    return (std::isnan(x) && std::isnan(y)) || std::bit_cast<std::uint32_t>(x) == std::bit_cast<std::uint32_t>(y);
}

void check_same_floats(const Outputs& got, const Outputs& want, const char* what) {
    int bad = 0;
    for (int k = 0; k < lanes; ++k) bad += !same(got.f[k], want.f[k]);
    CAPTURE(what);
    CHECK(bad == 0);
}

void check_same_ints(const Outputs& got, const Outputs& want, const char* what, int count = lanes) {
    int bad = 0;
    for (int k = 0; k < count; ++k) bad += got.i[k] != want.i[k];
    CAPTURE(what);
    CHECK(bad == 0);
}

// A positive normal float with exponent field in [lo, hi] and any mantissa:
// log-uniform over its range.
float normal_float(std::mt19937& rng, int lo, int hi) {
    const auto exponent = std::uint32_t(lo + int(rng() % std::uint32_t(hi - lo + 1)));
    return std::bit_cast<float>(exponent << 23 | (std::uint32_t(rng()) & 0x7fffffu));
}

double relative_error(double got, double want) { return std::abs(got - want) / std::abs(want); }

}  // namespace

TEST_SUITE("lanes") {
    TEST_CASE("the ISA under test matches the scalar lanes bit for bit on exact operations") {
        const Isa isa = isa_under_test();
        CAPTURE(isa_name(isa));
        const LaneApply simd = apply_for(isa);
        const Inputs in = any_inputs(1);
        const struct {
            LaneOp op;
            const char* name;
        } float_ops[] = {{LaneOp::add, "add"},
                         {LaneOp::sub, "sub"},
                         {LaneOp::mul, "mul"},
                         {LaneOp::div, "div"},
                         {LaneOp::neg, "neg"},
                         {LaneOp::min, "min"},
                         {LaneOp::max, "max"},
                         {LaneOp::abs, "abs"},
                         {LaneOp::sqrt, "sqrt"},
                         {LaneOp::select, "select"},
                         {LaneOp::store_masked, "store_masked"},
                         {LaneOp::to_float, "to_float"},
                         {LaneOp::as_float, "as_float"},
                         {LaneOp::stream, "stream"}};
        for (const auto& op : float_ops)
            check_same_floats(run(simd, op.op, in), run(&apply_lanes_scalar, op.op, in), op.name);
        const struct {
            LaneOp op;
            const char* name;
        } int_ops[] = {{LaneOp::lt, "lt"},
                       {LaneOp::le, "le"},
                       {LaneOp::gt, "gt"},
                       {LaneOp::ge, "ge"},
                       {LaneOp::eq, "eq"},
                       {LaneOp::mask_and, "mask_and"},
                       {LaneOp::mask_or, "mask_or"},
                       {LaneOp::mask_andnot, "mask_andnot"},
                       {LaneOp::iadd, "iadd"},
                       {LaneOp::isub, "isub"},
                       {LaneOp::imul, "imul"},
                       {LaneOp::ior, "ior"},
                       {LaneOp::iand, "iand"},
                       {LaneOp::shl, "shl"},
                       {LaneOp::sra, "sra"},
                       {LaneOp::ige, "ige"},
                       {LaneOp::ilt, "ilt"},
                       {LaneOp::istore_masked, "istore_masked"},
                       {LaneOp::as_int, "as_int"},
                       {LaneOp::iselect, "iselect"},
                       {LaneOp::istore, "istore"},
                       {LaneOp::istream, "istream"},
                       {LaneOp::mulhi16, "mulhi16"},
                       {LaneOp::gather, "gather"},
                       {LaneOp::gather_pairs_first, "gather_pairs_first"},
                       {LaneOp::gather_pairs_second, "gather_pairs_second"},
                       {LaneOp::pair_order_first, "pair_order_first"},
                       {LaneOp::pair_order_second, "pair_order_second"},
                       {LaneOp::adjacent_pairs_first, "adjacent_pairs_first"},
                       {LaneOp::adjacent_pairs_second, "adjacent_pairs_second"}};
        for (const auto& op : int_ops)
            check_same_ints(run(simd, op.op, in), run(&apply_lanes_scalar, op.op, in), op.name);

        // The scalar reference's mulhi16 against the products in 64 bits.
        const Outputs high = run(&apply_lanes_scalar, LaneOp::mulhi16, in);
        int wrong_high = 0;
        for (int k = 0; k < lanes; ++k) {
            const auto x = std::uint64_t(std::uint32_t(in.i[k])), y = std::uint64_t(std::uint32_t(in.j[k]));
            const std::uint64_t low = (x & 0xffff) * (y & 0xffff) >> 16, top = (x >> 16) * (y >> 16) >> 16;
            wrong_high += std::uint32_t(high.i[k]) != std::uint32_t(low | top << 16);
        }
        CHECK(wrong_high == 0);

        if (isa == Isa::avx512) {
            const Outputs halves = run(simd, LaneOp::load_halves, in);
            int wrong = 0;
            for (int k = 0; k < lanes; k += 16) {
                for (int l = 0; l < 16; ++l) {
                    const int from = k + l % 8;
                    wrong += !same(halves.f[k + l], l < 8 ? in.a[from] : in.b[from]);
                    wrong += halves.i[k + l] != (l < 8 ? in.i[from] : in.j[from]);
                }
            }
            CHECK(wrong == 0);
        }

        // round_to_int in the int32 range, with ties: nearest even both ways.
        std::mt19937 rng(2);
        const Inputs rounding = inputs_from(
            [&](int k) {
                const float t = float(int(rng() % 2001) - 1000) + 0.5f;
                return k % 2 ? t : std::ldexp(float(rng()) / 4294967296.0f - 0.5f, int(rng() % 32));
            },
            3);
        check_same_ints(run(simd, LaneOp::round_to_int, rounding),
                        run(&apply_lanes_scalar, LaneOp::round_to_int, rounding), "round_to_int");

        // any, all and bits per lane group, from the per-lane a < b.
        const int width = width_of(isa);
        const Outputs lt = run(&apply_lanes_scalar, LaneOp::lt, in);
        const Outputs reduced = run(simd, LaneOp::reductions, in);
        int bad = 0;
        for (int g = 0; g < lanes / width; ++g) {
            std::int32_t expect_bits = 0;
            for (int l = 0; l < width; ++l) expect_bits |= lt.i[g * width + l] << l;
            const std::int32_t full = (1 << width) - 1;
            bad += reduced.i[3 * g] != (expect_bits != 0) || reduced.i[3 * g + 1] != (expect_bits == full) ||
                   reduced.i[3 * g + 2] != expect_bits;
        }
        CHECK(bad == 0);
    }

    TEST_CASE("compress packs the set lanes in order and scatter writes them in lane order") {
        const Isa isa = isa_under_test();
        CAPTURE(isa_name(isa));
        const LaneApply simd = apply_for(isa);
        const int width = width_of(isa);
        Inputs in = any_inputs(7);
        // Few distinct targets, so that scatter's lanes collide often.
        for (std::int32_t& j : in.j) j &= 3;
        const Outputs packed = run(simd, LaneOp::compress, in);
        const Outputs scattered = run(simd, LaneOp::scatter, in);
        int wrong = 0, collisions = 0;
        for (int g = 0; g < lanes; g += width) {
            int to = 0;
            std::vector<std::int32_t> want(width, -1);
            for (int l = 0; l < width; ++l) {
                if (!(in.a[g + l] < in.b[g + l])) continue;
                wrong += packed.i[g + to] != in.i[g + l] || !same(packed.f[g + to], in.a[g + l]);
                ++to;
                collisions += want[in.j[g + l] & (width - 1)] != -1;
                want[in.j[g + l] & (width - 1)] = in.i[g + l];
            }
            for (int l = 0; l < width; ++l) wrong += scattered.i[g + l] != want[l];
        }
        CHECK(wrong == 0);
        if (width > 1) CHECK(collisions > 0);
    }

    TEST_CASE("madd and the hardware estimates stay within their documented error") {
        const Isa isa = isa_under_test();
        CAPTURE(isa_name(isa));
        const LaneApply simd = apply_for(isa);
        std::mt19937 rng(4);
        Inputs in = any_inputs(5);
        for (int k = 0; k < lanes; ++k) {
            in.a[k] = (rng() % 2 ? 1.0f : -1.0f) * normal_float(rng, 64, 190);
            in.b[k] = (rng() % 2 ? 1.0f : -1.0f) * normal_float(rng, 64, 190);
            in.c[k] = (rng() % 2 ? 1.0f : -1.0f) * normal_float(rng, 64, 190);
        }
        // Fused or not, a * b + c is off the exact value by at most one
        // rounding of each step: 2^-23 (|a b| + |c|) bounds both.
        const Outputs fused = run(simd, LaneOp::madd, in);
        double worst = 0.0;
        for (int k = 0; k < lanes; ++k) {
            const double exact = double(in.a[k]) * in.b[k] + in.c[k];
            const double scale = std::abs(double(in.a[k]) * in.b[k]) + std::abs(double(in.c[k]));
            worst = std::max(worst, std::abs(fused.f[k] - exact) / scale);
        }
        MESSAGE(isa_name(isa) << " madd: max error " << worst << " of |a b| + |c|");
        CHECK(worst <= std::ldexp(1.0, -23));

        for (int k = 0; k < lanes; ++k) in.a[k] = normal_float(rng, 2, 252);
        const Outputs r = run(simd, LaneOp::rcp_estimate, in), s = run(simd, LaneOp::rsqrt_estimate, in);
        double worst_rcp = 0.0, worst_rsqrt = 0.0;
        for (int k = 0; k < lanes; ++k) {
            worst_rcp = std::max(worst_rcp, relative_error(r.f[k], 1.0 / in.a[k]));
            worst_rsqrt = std::max(worst_rsqrt, relative_error(s.f[k], 1.0 / std::sqrt(double(in.a[k]))));
        }
        MESSAGE(isa_name(isa) << " rcp_estimate: max relative error " << worst_rcp << ", rsqrt_estimate "
                              << worst_rsqrt);
        CHECK(worst_rcp <= 1.5 * std::ldexp(1.0, -12));
        CHECK(worst_rsqrt <= 1.5 * std::ldexp(1.0, -12));
    }

    TEST_CASE("fast rcp, rsqrt, exp2, log2 and pow meet the bounds of math/fast_math.hpp") {
        const Isa isa = isa_under_test();
        CAPTURE(isa_name(isa));
        const LaneApply simd = apply_for(isa);
        std::mt19937 rng(6);

        // rcp over every finite float whose reciprocal is normal, both signs;
        // rsqrt and log2 over every positive normal float.
        const Inputs rcp_in =
            inputs_from([&](int) { return (rng() % 2 ? 1.0f : -1.0f) * normal_float(rng, 2, 252); }, 7);
        const Inputs positive = inputs_from([&](int) { return normal_float(rng, 1, 254); }, 8);
        const Outputs rcp = run(simd, LaneOp::rcp, rcp_in);
        const Outputs rsqrt = run(simd, LaneOp::rsqrt, positive);
        const Outputs log2 = run(simd, LaneOp::log2, positive);
        double worst_rcp = 0.0, worst_rsqrt = 0.0, worst_log2 = 0.0;
        for (int k = 0; k < lanes; ++k) {
            worst_rcp = std::max(worst_rcp, relative_error(rcp.f[k], 1.0 / rcp_in.a[k]));
            worst_rsqrt = std::max(worst_rsqrt, relative_error(rsqrt.f[k], 1.0 / std::sqrt(double(positive.a[k]))));
            const double exact = std::log2(double(positive.a[k]));
            worst_log2 = std::max(worst_log2, std::abs(log2.f[k] - exact) / (std::abs(exact) + 1.0));
        }
        // exp2 over [-126, 127], where the result is normal.
        const Inputs exp_in = inputs_from([&](int k) { return -126.0f + 253.0f * float(k) / lanes; }, 9);
        const Outputs exp2 = run(simd, LaneOp::exp2, exp_in);
        double worst_exp2 = 0.0;
        for (int k = 0; k < lanes; ++k)
            worst_exp2 = std::max(worst_exp2, relative_error(exp2.f[k], std::exp2(double(exp_in.a[k]))));
        MESSAGE(isa_name(isa) << " rcp: max relative error " << worst_rcp << " (2^" << std::log2(worst_rcp) << ")");
        MESSAGE(isa_name(isa) << " rsqrt: max relative error " << worst_rsqrt << " (2^" << std::log2(worst_rsqrt)
                              << ")");
        MESSAGE(isa_name(isa) << " log2: max error " << worst_log2 << " of |log2 x| + 1");
        MESSAGE(isa_name(isa) << " exp2: max relative error " << worst_exp2);
        CHECK(worst_rcp <= std::ldexp(1.0, -22));
        CHECK(worst_rsqrt <= std::ldexp(1.0, -21));
        CHECK(worst_log2 <= std::ldexp(1.0, -22));
        CHECK(worst_exp2 <= 3e-7);
        CHECK(run(simd, LaneOp::exp2, inputs_from([](int k) { return -126.5f - float(k); }, 10)).f[lanes - 1] == 0.0f);

        // pow on its domain: a in [0, 1] (a quarter of it log-uniform down to
        // 2^-126, the rest uniform), b in [0, 256]; relative error where
        // a^b >= 2^-24, absolute below.
        Inputs pow_in = inputs_from(
            [&](int k) {
                if (k % 4 == 0) return normal_float(rng, 1, 126);
                return float(rng() % (1u << 24)) / float(1 << 24);
            },
            11);
        for (int k = 0; k < lanes; ++k)
            pow_in.b[k] = k % 8 == 0 ? float(rng() % 4) / 2.4f : 256.0f * float(rng() % (1u << 20)) / float(1 << 20);
        pow_in.a[0] = 0.0f, pow_in.b[0] = 0.0f;
        pow_in.a[1] = 0.0f, pow_in.b[1] = 5.0f;
        pow_in.a[2] = 0.7f, pow_in.b[2] = 0.0f;
        pow_in.a[3] = NAN, pow_in.b[3] = 32.0f;
        pow_in.a[4] = -0.0f, pow_in.b[4] = 2.0f;
        const Outputs pow = run(simd, LaneOp::pow, pow_in);
        double worst_pow = 0.0, worst_tiny = 0.0;
        for (int k = 5; k < lanes; ++k) {
            const double exact = std::pow(double(pow_in.a[k]), double(pow_in.b[k]));
            if (exact >= std::ldexp(1.0, -24)) worst_pow = std::max(worst_pow, relative_error(pow.f[k], exact));
            else worst_tiny = std::max(worst_tiny, std::abs(pow.f[k] - exact));
        }
        MESSAGE(isa_name(isa) << " pow: max relative error " << worst_pow << " where a^b >= 2^-24, max absolute error "
                              << worst_tiny << " below");
        CHECK(pow.f[0] == 1.0f);
        CHECK(pow.f[1] == 0.0f);
        CHECK(pow.f[2] == 1.0f);
        CHECK(std::isnan(pow.f[3]));
        CHECK(pow.f[4] == 0.0f);
        CHECK(worst_pow <= 2e-5);
        CHECK(worst_tiny <= std::ldexp(1.0, -24));
    }

    TEST_CASE("powi is within (e - 1) 2^-24 of a^e where a^e >= 2^-24, exact at e = 0, e = 1, a = 0 and a = 1") {
        const Isa isa = isa_under_test();
        CAPTURE(isa_name(isa));
        const LaneApply simd = apply_for(isa);
        std::mt19937 rng(12);
        // Every exponent in [0, 256], 16 lanes (one group of every width)
        // each; a from 2^(-24 / e), where a^e = 2^-24, to a little above 1
        // (a unit-vector dot product rounded up).
        Inputs in = any_inputs(13);
        for (int k = 0; k < lanes; ++k) {
            const int e = (k / 16) % 257;
            const double low = e > 0 ? std::exp2(-24.0 / e) : 0.0;
            in.i[k] = e;
            in.a[k] = float(low + (1.0000005 - low) * double(rng() % (1u << 24)) / double(1 << 24));
        }
        const int special = 16 * 257;  // a group per exponent 0, 1, 2 and 7 with the exact cases
        for (int g = 0; g < 4; ++g) {
            const int e = g < 3 ? g : 7;
            const float a[] = {0.0f, 1.0f, NAN, INFINITY};
            for (int l = 0; l < 16; ++l) in.i[special + 16 * g + l] = e, in.a[special + 16 * g + l] = a[l % 4];
        }
        const Outputs got = run(simd, LaneOp::powi, in);
        double worst = 0.0;  // the relative error in units of (e - 1) 2^-24
        int bad = 0, exact_bad = 0;
        for (int k = 0; k < special; ++k) {
            const int e = in.i[k];
            const double err = relative_error(got.f[k], std::pow(double(in.a[k]), e));
            if (e <= 1) exact_bad += err != 0.0;
            else worst = std::max(worst, err / std::ldexp(double(e - 1), -24));
            bad += !(err <= std::ldexp(std::max(e - 1, 0), -24));
        }
        for (int k = special; k < special + 64; ++k) {
            const int e = in.i[k];
            const float a = in.a[k];
            const float want = e == 0 ? 1.0f : std::isnan(a) ? NAN : a == 0.0f ? 0.0f : a == 1.0f ? 1.0f : INFINITY;
            exact_bad += !same(got.f[k], want);
        }
        MESSAGE(isa_name(isa) << " powi: max relative error " << worst << " (e - 1) 2^-24 for e in [2, 256]");
        CHECK(bad == 0);
        CHECK(exact_bad == 0);
    }

    TEST_CASE("sRGB by table: the std::pow reference's 8-bit value at every float of [0, 1] that could differ") {
        // Both are step functions of c: the encoder changes value only at a
        // table entry's first float and at its step, the reference (if
        // monotonic) only at its 255 steps. So this checks every float
        // within 2^13 of each of the reference's steps (found by binary
        // search, and the reference nondecreasing there), every float within
        // 256 of each entry's start and of its step, and every 61st float of
        // [0, 1] (0x0 to 0x3f800000: subnormals, the linear segment below
        // 0.0031308 and 1 itself included) for a stretch wrong in between:
        // 23 million floats, about a second. Width 16 rounds a polynomial
        // instead (color.hpp), within 6e-4 of 255 times the curve: wrong only
        // within that of a rounding boundary, which the windows around the
        // reference's steps cover (2^13 floats are 4e-4 of the 8-bit scale
        // at the lowest step, in the linear part, where its error is 1e-6,
        // and over 0.01 on the curve). The encoder runs on saturated channels
        // (shade.inl), so [0, 1] is its whole domain.
        const Isa isa = isa_under_test();
        CAPTURE(isa_name(isa));
        const LaneApply simd = apply_for(isa);
        const auto reference = [](std::uint32_t bits) {
            return pipeline::srgb_encode8_reference(std::bit_cast<float>(bits));
        };
        const std::uint32_t one = std::bit_cast<std::uint32_t>(1.0f);
        std::vector<std::uint32_t> checked;
        int steps = 0, not_monotonic = 0;
        for (int value = 1; value <= 255; ++value) {
            std::uint32_t lo = 0, hi = one + 1;
            while (lo < hi) {
                const std::uint32_t mid = lo + (hi - lo) / 2;
                if (reference(mid) >= value) hi = mid;
                else lo = mid + 1;
            }
            steps += lo <= one;
            constexpr std::uint32_t window = 1 << 13;
            for (std::uint32_t b = lo - window; b < std::min(lo + window, one + 1); ++b) {
                checked.push_back(b);
                not_monotonic += reference(b) < reference(b - 1);
            }
        }
        const pipeline::SrgbTable& table = pipeline::srgb_table();
        for (int e = 0; e < pipeline::SrgbTable::entries; ++e) {
            const std::uint32_t begin = std::uint32_t(pipeline::SrgbTable::first) + (std::uint32_t(e) << 16);
            const std::uint32_t step = begin + 0x10000 - std::uint32_t(table.entry[e] & 0xffff);
            for (const std::uint32_t at : {begin, step})
                for (std::uint32_t b = at - 256; b < std::min(at + 256, one + 1); ++b) checked.push_back(b);
        }
        for (std::uint32_t b = 0; b <= one; b += 61) checked.push_back(b);
        checked.push_back(one);

        Inputs in = any_inputs(4);
        long wrong = 0;
        std::uint32_t first_wrong = 0;
        for (std::size_t at = 0; at < checked.size(); at += lanes) {
            const std::size_t count = std::min<std::size_t>(lanes, checked.size() - at);
            for (int k = 0; k < lanes; ++k) in.a[k] = std::bit_cast<float>(k < int(count) ? checked[at + k] : 0u);
            const Outputs got = run(simd, LaneOp::srgb_encode8, in);
            for (std::size_t k = 0; k < count; ++k) {
                if (got.i[k] == reference(checked[at + k])) continue;
                if (wrong++ == 0) first_wrong = checked[at + k];
            }
        }
        MESSAGE(isa_name(isa) << " sRGB: " << checked.size() << " floats checked, " << wrong << " wrong");
        CAPTURE(std::bit_cast<float>(first_wrong));
        CHECK(steps == 255);
        CHECK(not_monotonic == 0);
        CHECK(wrong == 0);
    }
}
