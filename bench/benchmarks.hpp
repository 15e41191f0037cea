// The benchmark families of raster_bench, registered by main.cpp once per
// ISA; each skips itself (SkipWithError) where the ISA is not available.
#pragma once

#include "raster/renderer.hpp"

namespace raster::bench {

inline constexpr Isa isas[] = {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512};

void register_backend_benchmarks();
void register_frame_benchmarks();
void register_fill_benchmarks();
void register_png_benchmarks();
void register_texture_benchmarks();

}  // namespace raster::bench
