// apply_lanes<N>: runs one lane operation over LaneArgs (lane_suite.hpp).
// Included by tests/isa/lanes_*.cpp inside their own namespaces, after the
// width's lane header; it uses nothing but the lane types, so no shared
// inline function is instantiated with ISA flags (srgb_encode8 is a template
// on the width, color.hpp).

template <int N>
void apply_lanes(LaneOp op, const LaneArgs& x) {
    using F = simd::vfloat<N>;
    using I = simd::vint<N>;
    using M = simd::vbool<N>;
    for (int k = 0; k < x.n; k += N) {
        const F a = F::load(x.a + k), b = F::load(x.b + k), c = F::load(x.c + k);
        const I i = I::load(x.i + k), j = I::load(x.j + k);
        float* fo = x.f_out + k;
        auto* io = reinterpret_cast<std::uint32_t*>(x.i_out + k);
        const auto put = [io](I v) { store_masked(io, M(true), v); };
        const auto put_mask = [&](M m) {
            put(I(0));
            store_masked(io, m, I(1));
        };
        switch (op) {
            case LaneOp::add: (a + b).store(fo); break;
            case LaneOp::sub: (a - b).store(fo); break;
            case LaneOp::mul: (a * b).store(fo); break;
            case LaneOp::div: (a / b).store(fo); break;
            case LaneOp::neg: (-a).store(fo); break;
            case LaneOp::min: min(a, b).store(fo); break;
            case LaneOp::max: max(a, b).store(fo); break;
            case LaneOp::abs: abs(a).store(fo); break;
            case LaneOp::sqrt: sqrt(a).store(fo); break;
            case LaneOp::madd: madd(a, b, c).store(fo); break;
            case LaneOp::select: select(a < b, a, c).store(fo); break;
            case LaneOp::store_masked:
                c.store(fo);
                store_masked(fo, a < b, a);
                break;
            case LaneOp::rcp_estimate: rcp_estimate(a).store(fo); break;
            case LaneOp::rsqrt_estimate: rsqrt_estimate(a).store(fo); break;
            case LaneOp::rcp: rcp(a).store(fo); break;
            case LaneOp::rsqrt: rsqrt(a).store(fo); break;
            case LaneOp::exp2: exp2(a).store(fo); break;
            case LaneOp::log2: log2(a).store(fo); break;
            case LaneOp::pow: pow(a, b).store(fo); break;
            case LaneOp::powi: powi(a, unsigned(x.i[k])).store(fo); break;
            case LaneOp::lt: put_mask(a < b); break;
            case LaneOp::le: put_mask(a <= b); break;
            case LaneOp::gt: put_mask(a > b); break;
            case LaneOp::ge: put_mask(a >= b); break;
            case LaneOp::eq: put_mask(a == b); break;
            case LaneOp::mask_and: put_mask((a < b) & (i < j)); break;
            case LaneOp::mask_or: put_mask((a < b) | (i < j)); break;
            case LaneOp::mask_andnot: put_mask(andnot(a < b, i < j)); break;
            case LaneOp::reductions: {
                const M m = a < b;
                std::int32_t* r = x.i_out + 3 * (k / N);
                r[0] = any(m);
                r[1] = all(m);
                r[2] = std::int32_t(bits(m));
                break;
            }
            case LaneOp::iadd: put(i + j); break;
            case LaneOp::isub: put(i - j); break;
            case LaneOp::imul: put(i * j); break;
            case LaneOp::ior: put(i | j); break;
            case LaneOp::iand: put(i & j); break;
            case LaneOp::shl: put(i << 7); break;
            case LaneOp::sra: put(i >> 7); break;
            case LaneOp::ige: put_mask(i >= j); break;
            case LaneOp::ilt: put_mask(i < j); break;
            case LaneOp::istore_masked:
                put(j);
                store_masked(io, i < j, i);
                break;
            case LaneOp::to_float: to_float(i).store(fo); break;
            case LaneOp::round_to_int: put(round_to_int(a)); break;
            case LaneOp::as_int: put(as_int(a)); break;
            case LaneOp::as_float: as_float(i).store(fo); break;
            case LaneOp::iselect: put(select(a < b, i, j)); break;
            case LaneOp::istore: i.store(x.i_out + k); break;
            case LaneOp::stream: {
                alignas(64) float streamed[N];
                a.stream(streamed);
                simd::stream_fence();
                for (int l = 0; l < N; ++l) fo[l] = streamed[l];
                break;
            }
            case LaneOp::istream: {
                alignas(64) std::int32_t streamed[N];
                i.stream(streamed);
                simd::stream_fence();
                for (int l = 0; l < N; ++l) x.i_out[k + l] = streamed[l];
                break;
            }
            case LaneOp::mulhi16: put(mulhi16(i, j)); break;
            case LaneOp::gather: put(gather(x.j, i & I(x.n - 1))); break;
            case LaneOp::gather_pairs_first:
            case LaneOp::gather_pairs_second: {
                I first, second;
                gather_pairs(x.j, i & I(x.n / 2 - 1), first, second);
                put(op == LaneOp::gather_pairs_first ? first : second);
                break;
            }
            case LaneOp::pair_order_first:
            case LaneOp::pair_order_second: {
                I lo, hi, wlo, whi, first, second;
                gather_pair_order(x.j, i & I(x.n / 2 - 1), lo, hi);
                to_pair_order(i, wlo, whi);
                from_pair_order(mulhi16(lo, wlo), mulhi16(hi, whi), first, second);
                put(op == LaneOp::pair_order_first ? first : second);
                break;
            }
            case LaneOp::adjacent_pairs_first:
            case LaneOp::adjacent_pairs_second: {
                I lo, hi, next_lo, next_hi, first, second;
                gather_adjacent_pair_order(x.j, i & I(x.n / 4 - 1), lo, hi, next_lo, next_hi);
                if (op == LaneOp::adjacent_pairs_first) from_pair_order(lo, hi, first, second);
                else from_pair_order(next_lo, next_hi, first, second);
                put(first - second * I(7));
                break;
            }
            case LaneOp::compress:
                put(compress(i, a < b));
                compress(a, a < b).store(fo);
                break;
            case LaneOp::scatter:
                put(I(-1));
                scatter(io, j & I(N - 1), i, a < b);
                break;
            case LaneOp::srgb_encode8: put(pipeline::srgb_encode8<N>(a, pipeline::srgb_table(), M(true))); break;
            case LaneOp::load_halves:
                if constexpr (N == 16) {
                    F::load_halves(x.a + k, x.b + k).store(fo);
                    I::load_halves(x.i + k, x.j + k).store(x.i_out + k);
                }
                break;
        }
    }
}
