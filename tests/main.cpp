// The doctest runner. ctest runs it once per ISA with RASTER_ISA set; on a
// CPU (or a build) without that ISA the run exits with 77, which ctest
// reports as skipped (SKIP_RETURN_CODE in tests/CMakeLists.txt).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>

#include "raster/error.hpp"
#include "raster/renderer.hpp"

int main(int argc, char** argv) {
    if (const char* env = std::getenv("RASTER_ISA"); env != nullptr && *env != '\0') {
        try {
            const raster::Isa isa = raster::parse_isa(env);
            if (!raster::isa_available(isa)) {
                std::printf("RASTER_ISA=%s: not available on this CPU or build, skipping the suite\n", env);
                return 77;
            }
            std::printf("running the suite with RASTER_ISA=%s\n", env);
        } catch (const raster::Error& e) {
            std::fprintf(stderr, "RASTER_ISA: %s\n", e.what());
            return 1;
        }
    }
    return doctest::Context(argc, argv).run();
}
