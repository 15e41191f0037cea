// libFuzzer target: the OBJ reader (raster::parse_obj). Any byte string must
// either give a mesh that satisfies raster::Mesh's invariants or be refused
// with raster::InputError naming a line; and the same text with a blank
// before every line, which the reader reads word by word throughout (no line
// is then a common record read in one pass, obj.cpp), must give the same
// mesh or the same error.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "raster/error.hpp"
#include "raster/mesh_io.hpp"

namespace {

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// The mesh's bytes, or the error's text.
struct Outcome {
    raster::Mesh mesh;
    std::string error;
};

Outcome read(const std::string& text) {
    try {
        return {raster::parse_obj(text, "fuzz.obj"), {}};
    } catch (const raster::InputError& e) {
        if (e.place().rfind("line ", 0) != 0) std::abort();
        return {{}, e.what()};
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const Outcome plain = read(text);
    if (plain.error.empty()) {
        const raster::Mesh& mesh = plain.mesh;
        // Mesh (types.hpp): whole triangles, indices in range, one unit normal
        // per position (the reader always provides normals).
        if (mesh.indices.size() % 3 != 0 || mesh.normals.size() != mesh.positions.size()) std::abort();
        for (const std::uint32_t index : mesh.indices)
            if (index >= mesh.positions.size()) std::abort();
        for (const glm::vec3& p : mesh.positions)
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
        for (const glm::vec3& n : mesh.normals)
            if (!(std::fabs(n.x * n.x + n.y * n.y + n.z * n.z - 1.0f) < 1e-3f)) std::abort();
    }
    std::string words(1, ' ');
    for (const char c : text) {
        words += c;
        if (c == '\n') words += ' ';
    }
    const Outcome by_words = read(words);
    if (plain.error != by_words.error || !same_bytes(plain.mesh.positions, by_words.mesh.positions) ||
        !same_bytes(plain.mesh.normals, by_words.mesh.normals) ||
        !same_bytes(plain.mesh.indices, by_words.mesh.indices))
        std::abort();
    return 0;
}
