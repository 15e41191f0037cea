// libFuzzer target: the OBJ reader (raster::parse_obj). Any byte string must
// either give a mesh that satisfies raster::Mesh's invariants or be refused
// with raster::InputError naming a line.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "raster/error.hpp"
#include "raster/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const raster::Mesh mesh = raster::parse_obj(text, "fuzz.obj");
        // Mesh (types.hpp): whole triangles, indices in range, one unit normal
        // per position (the reader always provides normals).
        if (mesh.indices.size() % 3 != 0 || mesh.normals.size() != mesh.positions.size()) std::abort();
        for (const std::uint32_t index : mesh.indices)
            if (index >= mesh.positions.size()) std::abort();
        for (const glm::vec3& p : mesh.positions)
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
        for (const glm::vec3& n : mesh.normals)
            if (!(std::fabs(n.x * n.x + n.y * n.y + n.z * n.z - 1.0f) < 1e-3f)) std::abort();
    } catch (const raster::InputError& e) {
        if (e.place().rfind("line ", 0) != 0) std::abort();
    }
    return 0;
}
