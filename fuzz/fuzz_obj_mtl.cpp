// libFuzzer target: OBJ files with their MTL materials and textures
// (raster::scene::parse_obj_model). The input is an OBJ file, optionally
// followed by a line "#MTL" and the text every MTL file it names reads, and
// a line "#IMG" and the bytes every texture it names reads. It must either
// give a model whose parts satisfy raster::Mesh's invariants or be refused
// with raster::InputError naming a place.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "mesh_invariants.hpp"
#include "raster/mesh_io.hpp"
#include "scene/mtl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    const std::size_t mtl_mark = input.find("\n#MTL\n");
    const std::string_view obj = input.substr(0, mtl_mark);
    std::string_view mtl, image;
    bool has_mtl = false, has_image = false;
    if (mtl_mark != std::string_view::npos) {
        const std::string_view rest = input.substr(mtl_mark + 6);
        const std::size_t image_mark = rest.find("\n#IMG\n");
        mtl = rest.substr(0, image_mark);
        has_mtl = true;
        if (image_mark != std::string_view::npos) {
            image = rest.substr(image_mark + 6);
            has_image = true;
        }
    }
    const raster::scene::FileReader read = [&](const std::filesystem::path& file) {
        const bool is_mtl = file.extension() == ".mtl";
        if (is_mtl ? !has_mtl : !has_image) throw raster::InputError(file.string(), "open", "cannot read file");
        return std::string(is_mtl ? mtl : image);
    };
    try {
        check_model(raster::scene::parse_obj_model(obj, "fuzz.obj", {}, read));
    } catch (const raster::InputError& e) {
        check_place(e);
    }
    return 0;
}
