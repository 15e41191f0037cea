// The ISA a test run exercises: ctest runs the suite once per ISA with
// RASTER_ISA set (tests/CMakeLists.txt), and Isa::automatic resolves it.
// main.cpp skips the run when the CPU lacks that ISA.
#pragma once

#include <string>

#include "pipeline/rasterize.hpp"

namespace raster::test {

inline Isa isa_under_test() { return pipeline::backend_for(Isa::automatic).isa; }
// For doctest's CAPTURE and MESSAGE, which print a const char* as a pointer.
inline std::string isa_name(Isa isa) { return to_string(isa); }

}  // namespace raster::test
