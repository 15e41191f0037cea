// MTL material libraries (docs/mesh-files.md, "OBJ and MTL"): the records
// the scene format maps, read line by line with line-numbered errors; other
// records (illum, Ni, Tf, bump maps, ...) are skipped.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>

#include "raster/error.hpp"
#include "scene/mesh_reading.hpp"
#include "scene/mtl.hpp"
#include "scene/texture.hpp"

namespace raster::scene {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
    return s;
}

// How many arguments each map option takes (the MTL specification's);
// -o, -s and -t take one to three numbers.
int option_arguments(std::string_view option) {
    if (option == "-blendu" || option == "-blendv" || option == "-cc" || option == "-clamp" || option == "-texres" ||
        option == "-imfchan" || option == "-type" || option == "-bm" || option == "-boost")
        return 1;
    if (option == "-mm") return 2;
    if (option == "-o" || option == "-s" || option == "-t") return 3;
    return -1;
}

class MtlParser {
public:
    MtlParser(std::string_view text, const std::filesystem::path& file, const FileReader& read, TextureCache& textures)
        : text_(text), file_(file), name_(file.string()), read_(read), textures_(textures) {}

    std::map<std::string, SurfaceMaterial> parse() {
        for_each_line(text_, [&](std::string_view line, std::size_t number) {
            line_ = number;
            line = trim(line.substr(0, line.find('#')));
            if (!line.empty()) parse_line(line);
        });
        finish();
        return std::move(materials_);
    }

private:
    [[noreturn]] void fail(const std::string& message) const {
        throw InputError(name_, "line " + std::to_string(line_), message);
    }

    void parse_line(std::string_view line) {
        const std::size_t space = std::min(line.find_first_of(" \t"), line.size());
        const std::string_view keyword = line.substr(0, space);
        const std::string_view rest = trim(line.substr(space));
        if (keyword == "newmtl") {
            finish();
            if (rest.empty()) fail("expected a material name after newmtl");
            current_ = std::string(rest);
            if (materials_.count(current_) != 0) fail("expected a new material name, got \"" + current_ + "\" again");
            material_ = SurfaceMaterial{};
            material_.name = current_;
            has_d_ = has_ke_ = false;
            active_ = true;
            return;
        }
        const bool known = keyword == "Ka" || keyword == "Kd" || keyword == "Ks" || keyword == "Ke" ||
                           keyword == "Ns" || keyword == "d" || keyword == "Tr" || keyword.rfind("map_", 0) == 0;
        if (!known) return;
        if (!active_) fail("expected newmtl before " + std::string(keyword));
        if (keyword == "Ka") material_.shading.ambient = color(rest);
        else if (keyword == "Kd") material_.shading.diffuse = color(rest);
        else if (keyword == "Ks") material_.shading.specular = color(rest);
        else if (keyword == "Ke") {
            material_.shading.emission = color(rest);
            has_ke_ = true;
        } else if (keyword == "Ns") {
            material_.shading.shininess = number(rest, "a shininess >= 0", 0.0f, INFINITY);
        } else if (keyword == "d") {
            // "d -halo 0.5": the halo form is read as its factor.
            std::string_view value = rest;
            if (value.rfind("-halo", 0) == 0) value = trim(value.substr(5));
            material_.alpha = number(value, "an opacity from 0 to 1", 0.0f, 1.0f);
            has_d_ = true;
        } else if (keyword == "Tr") {
            const float transparency = number(rest, "a transparency from 0 to 1", 0.0f, 1.0f);
            if (!has_d_) material_.alpha = 1.0f - transparency;
        } else if (keyword == "map_Kd") {
            material_.diffuse_map = map(rest, true);
        } else if (keyword == "map_Ks") {
            material_.specular_map = map(rest, false);
        } else if (keyword == "map_Ke") {
            material_.emission_map = map(rest, true);
        } else if (keyword == "map_d") {
            material_.alpha_map = map(rest, false);
        }
    }

    // MTL has no alpha mode: an opacity below 1 or an opacity map blends.
    void finish() {
        if (!active_) return;
        if (material_.alpha < 1.0f || material_.alpha_map) material_.alpha_mode = AlphaMode::blend;
        // The emission map multiplies emission, which defaults to white for it.
        if (material_.emission_map && !has_ke_) material_.shading.emission = glm::vec3(1.0f);
        materials_.emplace(current_, std::move(material_));
        active_ = false;
    }

    float number(std::string_view word, const char* what, float low, float high) const {
        double value = 0.0;
        const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
        if (word.empty() || error != std::errc() || end != word.data() + word.size() || !(value >= low) ||
            !(value <= high)) {
            fail(std::string("expected ") + what + ", got " + quote(word));
        }
        return float(value);
    }

    // "r g b", or "r" for all three; the spectral and xyz forms are refused.
    glm::vec3 color(std::string_view rest) const {
        glm::vec3 c(0.0f);
        int count = 0;
        while (!rest.empty()) {
            const std::size_t space = std::min(rest.find_first_of(" \t"), rest.size());
            if (count == 3) fail("expected a color of 1 or 3 numbers (r g b), got more");
            c[count++] = number(rest.substr(0, space), "a color component >= 0 (r g b)", 0.0f, INFINITY);
            rest = trim(rest.substr(space));
        }
        if (count == 0) fail("expected a color (r g b), got nothing");
        if (count == 2) fail("expected a color of 1 or 3 numbers (r g b), got 2");
        return count == 1 ? glm::vec3(c.x) : c;
    }

    // A map statement: options, then the file name (which may hold spaces).
    std::shared_ptr<const Texture> map(std::string_view rest, bool srgb) {
        bool clamp = false;
        while (!rest.empty() && rest.front() == '-') {
            const std::size_t space = std::min(rest.find_first_of(" \t"), rest.size());
            const std::string_view option = rest.substr(0, space);
            const int arguments = option_arguments(option);
            if (arguments < 0) fail("expected a map option (-blendu, -clamp, -o, ...), got " + quote(option));
            rest = trim(rest.substr(space));
            for (int k = 0; k < arguments && !rest.empty(); ++k) {
                const std::size_t next = std::min(rest.find_first_of(" \t"), rest.size());
                const std::string_view argument = rest.substr(0, next);
                // -o, -s and -t take up to three numbers: stop at the first word that is not one.
                double ignored = 0.0;
                if (arguments == 3 && k > 0 &&
                    std::from_chars(argument.data(), argument.data() + argument.size(), ignored).ec != std::errc())
                    break;
                if (option == "-clamp") clamp = argument == "on";
                rest = trim(rest.substr(next));
            }
        }
        if (rest.empty()) fail("expected a texture file name");
        const std::filesystem::path path = (file_.parent_path() / std::string(rest)).lexically_normal();
        auto& cached = textures_[{path, srgb, clamp}];
        if (!cached) {
            const TextureWrap wrap = clamp ? TextureWrap::clamp : TextureWrap::repeat;
            std::string bytes;
            try {
                bytes = read_(path);
            } catch (const InputError& e) {
                fail("expected a readable texture file " + path.string() + ": " + e.message());
            }
            cached = std::make_shared<const Texture>(
                decode_texture(bytes, path.string(), "image", srgb, TextureFilter::trilinear, wrap, wrap));
        }
        return cached;
    }

    std::string_view text_;
    std::filesystem::path file_;
    std::string name_;
    const FileReader& read_;
    TextureCache& textures_;
    std::size_t line_ = 0;
    std::map<std::string, SurfaceMaterial> materials_;
    std::string current_;
    SurfaceMaterial material_;
    bool active_ = false, has_d_ = false, has_ke_ = false;
};

}  // namespace

std::map<std::string, SurfaceMaterial> parse_mtl(std::string_view text, const std::filesystem::path& file,
                                                 const FileReader& read, TextureCache& textures) {
    return MtlParser(text, file, read, textures).parse();
}

}  // namespace raster::scene
