// libFuzzer target: the glTF 2.0 reader (raster::parse_gltf), JSON and GLB.
// Any byte string must either give a model whose parts satisfy raster::Mesh's
// invariants, with textures of consistent levels, or be refused with
// raster::InputError naming a place (a JSON pointer, "byte N", "top level").
// Files a URI names resolve next to the (absent) model, in the working
// directory, limited to 1 MiB.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mesh_invariants.hpp"
#include "raster/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    raster::LoadOptions options;
    options.max_file_bytes = std::uintmax_t(1) << 20;
    try {
        check_model(raster::parse_gltf(bytes, "fuzz.gltf", options));
    } catch (const raster::InputError& e) {
        check_place(e);
    }
    return 0;
}
