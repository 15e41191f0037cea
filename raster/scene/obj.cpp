// Wavefront OBJ meshes (docs/scene-format.md, "OBJ meshes"; docs/mesh-files.md):
// `v`, `vn` and `f` for the geometry (load_obj), and for a model
// (load_obj_model) also `vt`, vertex colors, `mtllib` and `usemtl`; every
// other record is skipped. The reader
// walks the text once, splitting it into string_views and converting with
// the exact fast paths of mesh_reading.hpp (std::from_chars for the rest):
// no allocation or stream per token, so a 100k-line file is read in tens of
// milliseconds.
#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "raster/error.hpp"
#include "raster/mesh_io.hpp"
#include "scene/mesh_reading.hpp"
#include "scene/mtl.hpp"
#include "scene/text_file.hpp"

namespace raster {
namespace {

using scene::unit_or_up;

// Every blank is at most ' ', so a token's characters take one compare.
bool is_blank(char c) {
    return static_cast<unsigned char>(c) <= ' ' && (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f');
}

// The whitespace-separated tokens of one line, as views into the text.
class Tokens {
public:
    explicit Tokens(std::string_view line) : rest_(line) {}

    // The next token, or an empty view at the end of the line.
    std::string_view next() {
        std::size_t begin = 0;
        while (begin < rest_.size() && is_blank(rest_[begin])) ++begin;
        std::size_t end = begin;
        while (end < rest_.size() && !is_blank(rest_[end])) ++end;
        const std::string_view token = rest_.substr(begin, end - begin);
        rest_.remove_prefix(end);
        return token;
    }

private:
    std::string_view rest_;
};

// One corner of a face: 0-based indices into the file's positions, normals
// and texture coordinates (none: `none`).
constexpr std::uint32_t none = 0xffffffffu;
struct Corner {
    std::uint32_t position;
    std::uint32_t normal;
    bool has_normal;
    std::uint32_t texcoord = none;
};

// A model's vertex: indices of position, normal and texture coordinate.
struct VertexKey {
    std::uint32_t position, normal, texcoord;
    bool operator==(const VertexKey&) const = default;
};

// The index of each distinct vertex key in the order keys first come:
// open addressing (linear probing) over a power-of-two table at most half
// full, allocated once for the keys it is sized for. The std::unordered_map
// it replaces allocated a node per vertex and was a sixth of a model's load
// (docs/mesh-files.md, "Reading speed").
class VertexIndex {
public:
    explicit VertexIndex(std::size_t keys) : mask_(std::bit_ceil(2 * keys + 2) - 1), slots_(mask_ + 1) {}

    // The index of `key`, and whether it is new (then it gets `next`).
    std::pair<std::uint32_t, bool> insert(const VertexKey& key, std::uint32_t next) {
        for (std::size_t at = hash(key) & mask_;; at = (at + 1) & mask_) {
            Slot& slot = slots_[at];
            if (slot.index == empty) {
                slot = {key, next};
                return {next, true};
            }
            if (slot.key == key) return {slot.index, false};
        }
    }

private:
    static constexpr std::uint32_t empty = 0xffffffffu;
    struct Slot {
        VertexKey key;
        std::uint32_t index = empty;
    };
    static std::size_t hash(const VertexKey& k) {
        const std::uint64_t h = (std::uint64_t(k.position) * 0x9E3779B97F4A7C15ull) ^
                                (std::uint64_t(k.normal) * 0xC2B2AE3D27D4EB4Full) ^
                                (std::uint64_t(k.texcoord) * 0x165667B19E3779F9ull);
        return std::size_t(h ^ (h >> 29));
    }
    std::size_t mask_;
    std::vector<Slot> slots_;
};

// What a model's reader adds to the geometry: `vt` values, vertex colors,
// the MTL files through `read` and the current `usemtl` material.
struct ModelInput {
    std::filesystem::path file;
    const scene::FileReader* read;
    // false: `mtllib` and `usemtl` are skipped (one part, the default
    // material), for a scene whose own material replaces the file's.
    bool materials = true;
};

class ObjParser {
public:
    ObjParser(std::string_view text, const std::string& file, const LoadOptions& options,
              const ModelInput* model = nullptr)
        : text_(text),
          file_(file),
          max_records_(options.max_vertices),
          max_triangles_(options.max_triangles),
          model_(model) {}

    Mesh parse() {
        read_lines();
        return build_mesh();
    }

    Model parse_model() {
        read_lines();
        return build_model();
    }

private:
    void read_lines() {
        reserve_records();
        scene::for_each_line(text_, [&](std::string_view line, std::size_t number) {
            line_ = number;
            // A comment may also end a record ("v 1 2 3 # tip"), and so a
            // material name (as MTL files read it).
            parse_line(line.substr(0, line.find('#')));
        });
    }

    // Sizes the position and corner arrays from a count of the `v` and `f`
    // lines (a face taken as a triangle), so that they are allocated once:
    // grown by doubling they touch about twice their final memory, and every
    // fresh page is a fault. The count is one scan for newlines.
    void reserve_records() {
        std::size_t vertices = 0, faces = 0;
        for (std::size_t begin = 0; begin < text_.size();) {
            const std::size_t end = std::min(text_.find('\n', begin), text_.size());
            if (end - begin > 2 && (text_[begin + 1] == ' ' || text_[begin + 1] == '\t')) {
                vertices += text_[begin] == 'v';
                faces += text_[begin] == 'f';
            }
            begin = end + 1;
        }
        positions_.reserve(std::min(vertices, max_records_));
        corners_.reserve(3 * std::min(faces, max_triangles_));
    }

    [[noreturn]] void fail(const std::string& expected) const {
        throw InputError(file_, "line " + std::to_string(line_), expected);
    }

    void parse_line(std::string_view line) {
        Tokens tokens(line);
        const std::string_view keyword = tokens.next();
        if (keyword == "v") {
            check_records(positions_.size(), "v");
            positions_.push_back(read_vector(tokens, "3 coordinates (x y z)"));
            // An optional w (rational curves) or r g b (a common vertex-color
            // extension, sRGB-encoded as PLY's) may follow; each must be a number.
            float extra[4];
            int extras = 0;
            for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next()) {
                const float value = read_number(token);
                if (extras < 4) extra[extras] = value;
                ++extras;
            }
            if (model_ && extras == 3) {
                colors_.resize(positions_.size() - 1, glm::vec4(1.0f));
                colors_.push_back({scene::srgb_to_linear(extra[0]), scene::srgb_to_linear(extra[1]),
                                   scene::srgb_to_linear(extra[2]), 1.0f});
            }
        } else if (keyword == "vn") {
            check_records(normals_.size(), "vn");
            const glm::vec3 normal = read_vector(tokens, "3 normal components (x y z)");
            if (const std::string_view extra = tokens.next(); !extra.empty()) {
                fail("expected 3 normal components (x y z), got more: '" + std::string(extra) + "'");
            }
            normals_.push_back(unit_or_up(glm::dvec3(normal)));
        } else if (keyword == "f") {
            read_face(tokens);
        } else if (keyword == "vt") {
            check_records(texcoord_count_, "vt");
            ++texcoord_count_;
            if (model_) {
                // u [v [w]]: OBJ's origin is the image's bottom left, as OpenGL's.
                const std::string_view u = tokens.next(), v = tokens.next();
                if (u.empty()) fail("expected texture coordinates (u [v [w]]), got none");
                texcoords_.push_back({read_number(u), v.empty() ? 0.0f : read_number(v)});
            }
        } else if (model_ && model_->materials && keyword == "mtllib") {
            read_mtllib(line);
        } else if (model_ && model_->materials && keyword == "usemtl") {
            use_material(line);
        }
    }

    // The rest of the line after its keyword, trimmed: names may hold spaces.
    static std::string_view argument(std::string_view line, std::string_view keyword) {
        std::string_view rest = line.substr(line.find(keyword) + keyword.size());
        while (!rest.empty() && is_blank(rest.front())) rest.remove_prefix(1);
        while (!rest.empty() && is_blank(rest.back())) rest.remove_suffix(1);
        return rest;
    }

    // mtllib a.mtl [b.mtl ...]: names split at blanks (the common reading).
    void read_mtllib(std::string_view line) {
        Tokens names(argument(line, "mtllib"));
        bool any = false;
        for (std::string_view name = names.next(); !name.empty(); name = names.next()) {
            any = true;
            const std::filesystem::path path = (model_->file.parent_path() / std::string(name)).lexically_normal();
            std::string text;
            try {
                text = (*model_->read)(path);
            } catch (const InputError& e) {
                fail("expected a readable MTL file " + path.string() + ": " + e.message());
            }
            for (auto& [key, material] : scene::parse_mtl(text, path, *model_->read, textures_)) {
                materials_.insert_or_assign(key, std::move(material));
            }
        }
        if (!any) fail("expected an MTL file name after mtllib");
    }

    void use_material(std::string_view line) {
        const std::string name(argument(line, "usemtl"));
        if (name.empty()) fail("expected a material name after usemtl");
        if (materials_.count(name) == 0) {
            std::string names;
            for (const auto& entry : materials_) names += (names.empty() ? "" : ", ") + entry.first;
            fail("expected a material of the mtllib files (" +
                 (names.empty() ? std::string("none is defined") : names) + "), got \"" + name + "\"");
        }
        const auto [it, inserted] = group_of_name_.try_emplace(name, std::uint32_t(group_names_.size()));
        if (inserted) group_names_.push_back(name);
        group_ = it->second;
    }

    void check_records(std::size_t count, const char* keyword) const {
        if (count == max_records_) {
            fail(std::string("expected at most ") + std::to_string(max_records_) + " '" + keyword +
                 "' records in a file, got more");
        }
    }

    float read_number(std::string_view token) const {
        std::string_view digits = token;
        // std::from_chars does not take the leading '+' that strtod accepts
        // and some writers emit.
        if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-') digits.remove_prefix(1);
        // Parsed as double so that values below float's range round to 0
        // instead of failing; values above it are refused.
        double value = 0.0;
        const bool number = scene::parse_double(digits, value);
        const float result = static_cast<float>(value);
        if (!number || !std::isfinite(result)) {
            // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on a + chain here.
            std::string message = "expected a number, got '";
            message.append(token).append("'");
            fail(message);
        }
        return result;
    }

    glm::vec3 read_vector(Tokens& tokens, const char* expected) const {
        glm::vec3 v;
        for (int k = 0; k < 3; ++k) {
            const std::string_view token = tokens.next();
            if (token.empty()) fail(std::string("expected ") + expected + ", got " + std::to_string(k));
            v[k] = read_number(token);
        }
        return v;
    }

    // An OBJ index: 1-based, or negative counting back from the last element
    // defined so far. References must point backwards (as every writer does),
    // so the range is known when the face is read.
    std::uint32_t resolve(std::string_view token, std::string_view part, std::size_t count, const char* what) const {
        long long value = 0;
        if (!scene::parse_integer(part, value)) {
            fail(std::string("expected a ") + what + " index (an integer), got '" + std::string(part) + "'" +
                 (part == token ? "" : " in '" + std::string(token) + "'"));
        }
        const long long n = static_cast<long long>(count);
        if (value >= 1 && value <= n) return static_cast<std::uint32_t>(value - 1);
        if (value <= -1 && value >= -n) return static_cast<std::uint32_t>(n + value);
        if (n == 0) {
            fail(std::string("expected a ") + what + " index referring to an earlier record, got " +
                 std::to_string(value) + " but no " + what + " is defined before this line");
        }
        fail(std::string("expected a ") + what + " index from 1 to " + std::to_string(n) + " or from -1 to -" +
             std::to_string(n) + " (the " + what + "s defined so far), got " + std::to_string(value));
    }

    // Forms: i, i/t, i//n, i/t/n.
    Corner read_corner(std::string_view token) const {
        const std::size_t slash = token.find('/');
        Corner corner{resolve(token, token.substr(0, slash), positions_.size(), "position"), 0, false};
        if (slash == std::string_view::npos) return corner;
        const std::string_view rest = token.substr(slash + 1);
        const std::size_t second = rest.find('/');
        const std::string_view texcoord = rest.substr(0, second);
        // Geometry only (load_obj) does not use texture coordinates; an
        // i/t/... index is still checked so that a broken face is not half read.
        if (!texcoord.empty() || second == std::string_view::npos) {
            corner.texcoord = resolve(token, texcoord, texcoord_count_, "texture coordinate");
        }
        if (second != std::string_view::npos) {
            corner.normal = resolve(token, rest.substr(second + 1), normals_.size(), "normal");
            corner.has_normal = true;
        }
        return corner;
    }

    void read_face(Tokens& tokens) {
        face_.clear();
        for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next()) {
            // Each corner past the second adds a triangle: refused before it
            // is stored, so one endless polygon cannot exhaust memory either.
            if (face_.size() >= 2 && corners_.size() / 3 + (face_.size() - 1) > max_triangles_) {
                fail("expected at most " + std::to_string(max_triangles_) +
                     " triangles in a file (after triangulating polygons), got more");
            }
            face_.push_back(read_corner(token));
        }
        if (face_.size() < 3) {
            fail("expected a face with at least 3 vertices, got " + std::to_string(face_.size()));
        }
        // A polygon becomes a fan from its first vertex (the format's rule).
        for (std::size_t k = 1; k + 1 < face_.size(); ++k) {
            corners_.push_back(face_[0]);
            corners_.push_back(face_[k]);
            corners_.push_back(face_[k + 1]);
            if (model_) triangle_groups_.push_back(group_);
        }
    }

    Mesh build_mesh() {
        bool every_corner_has_normal = !corners_.empty();
        for (const Corner& corner : corners_) every_corner_has_normal = every_corner_has_normal && corner.has_normal;

        Mesh mesh;
        mesh.indices.reserve(corners_.size());
        if (!every_corner_has_normal) {
            // Mixing faces with and without normals would leave seams between
            // file normals and computed ones, so all of them are computed.
            mesh.positions = std::move(positions_);
            for (const Corner& corner : corners_) mesh.indices.push_back(corner.position);
            compute_vertex_normals(mesh);
            return mesh;
        }
        // One output vertex per distinct (position, normal) pair, so that
        // positions and normals share the index as Mesh requires.
        VertexIndex vertex_of_pair(corners_.size());
        for (const Corner& corner : corners_) {
            const auto [index, inserted] =
                vertex_of_pair.insert({corner.position, corner.normal, none}, std::uint32_t(mesh.positions.size()));
            if (inserted) {
                mesh.positions.push_back(positions_[corner.position]);
                mesh.normals.push_back(normals_[corner.normal]);
            }
            mesh.indices.push_back(index);
        }
        return mesh;
    }

    // One part per usemtl group (faces before any usemtl: the default
    // material), in the order the groups first appear; each part has its
    // own vertices, one per distinct (position, normal, texture coordinate).
    // Normals missing from any face are computed over the whole file by
    // position first, so that texture seams and part borders stay smooth.
    Model build_model() {
        if (corners_.empty()) fail("expected at least one face, got none");
        bool every_corner_has_normal = true, any_texcoord = false;
        for (const Corner& corner : corners_) {
            every_corner_has_normal = every_corner_has_normal && corner.has_normal;
            any_texcoord = any_texcoord || corner.texcoord != none;
        }
        std::vector<glm::vec3> position_normals;
        if (!every_corner_has_normal) {
            Mesh by_position;
            by_position.positions = positions_;
            by_position.indices.reserve(corners_.size());
            for (const Corner& corner : corners_) by_position.indices.push_back(corner.position);
            compute_vertex_normals(by_position);
            position_normals = std::move(by_position.normals);
        }
        const bool colors = !colors_.empty();
        if (colors) colors_.resize(positions_.size(), glm::vec4(1.0f));
        // Groups by first appearance: the default group (faces before any
        // usemtl) is `none`, and comes first if it has faces. Each group's
        // triangles in file order, by a counting sort on its slot (`none`
        // after the named groups), so that many groups cost no more than one.
        const std::size_t slots = group_names_.size() + 1;
        const auto slot_of = [&](std::uint32_t group) { return group == none ? slots - 1 : std::size_t(group); };
        std::vector<std::uint32_t> order;
        std::vector<std::size_t> start(slots + 1, 0);
        for (const std::uint32_t group : triangle_groups_) {
            if (start[slot_of(group) + 1]++ == 0) order.push_back(group);
        }
        for (std::size_t g = 0; g < slots; ++g) start[g + 1] += start[g];
        std::vector<std::uint32_t> by_group(triangle_groups_.size());
        {
            std::vector<std::size_t> next(start.begin(), start.end() - 1);
            for (std::size_t t = 0; t < triangle_groups_.size(); ++t)
                by_group[next[slot_of(triangle_groups_[t])]++] = std::uint32_t(t);
        }
        Model model;
        model.has_materials = !materials_.empty();
        for (const std::uint32_t group : order) {
            Mesh mesh;
            const std::size_t first = start[slot_of(group)], last = start[slot_of(group) + 1];
            VertexIndex vertex_of(3 * (last - first));
            mesh.indices.reserve(3 * (last - first));
            for (std::size_t i = first; i < last; ++i) {
                const std::size_t t = by_group[i];
                for (std::size_t k = 3 * t; k < 3 * t + 3; ++k) {
                    const Corner& corner = corners_[k];
                    const VertexKey key{corner.position, every_corner_has_normal ? corner.normal : 0, corner.texcoord};
                    const auto [index, inserted] = vertex_of.insert(key, std::uint32_t(mesh.positions.size()));
                    if (inserted) {
                        mesh.positions.push_back(positions_[corner.position]);
                        mesh.normals.push_back(every_corner_has_normal ? normals_[corner.normal]
                                                                       : position_normals[corner.position]);
                        if (any_texcoord) {
                            mesh.uvs.push_back(corner.texcoord == none ? glm::vec2(0.0f) : texcoords_[corner.texcoord]);
                        }
                        if (colors) mesh.colors.push_back(colors_[corner.position]);
                    }
                    mesh.indices.push_back(index);
                }
            }
            SurfaceMaterial material;
            if (group != none) material = materials_.at(group_names_[group]);
            model.parts.push_back({share_mesh(std::move(mesh)), std::move(material), glm::mat4(1.0f)});
        }
        return model;
    }

    std::string_view text_;
    const std::string& file_;
    std::size_t max_records_, max_triangles_;
    const ModelInput* model_;
    std::vector<glm::vec2> texcoords_;
    std::vector<glm::vec4> colors_;  // one per `v` once a colored one is read, white before it
    std::map<std::string, SurfaceMaterial> materials_;
    scene::TextureCache textures_;
    std::map<std::string, std::uint32_t> group_of_name_;
    std::vector<std::string> group_names_;
    std::uint32_t group_ = none;
    std::vector<std::uint32_t> triangle_groups_;  // the usemtl group of each triangle (model only)
    std::size_t line_ = 0;
    std::vector<glm::vec3> positions_;
    std::vector<glm::vec3> normals_;
    std::size_t texcoord_count_ = 0;
    std::vector<Corner> face_;     // the face being read, reused
    std::vector<Corner> corners_;  // three per triangle
};

}  // namespace

Mesh parse_obj(std::string_view text, const std::string& file_name, const LoadOptions& options) {
    return ObjParser(text, file_name, options).parse();
}

Mesh load_obj(const std::filesystem::path& file, const LoadOptions& options) {
    const std::uintmax_t max_bytes = options.max_file_bytes != 0 ? options.max_file_bytes : max_obj_file_bytes;
    return parse_obj(scene::read_text_file(file, max_bytes), file.string(), options);
}

namespace scene {

Model parse_obj_model(std::string_view text, const std::filesystem::path& file, const LoadOptions& options,
                      const FileReader& read, bool materials) {
    const ModelInput input{file, &read, materials};
    return ObjParser(text, file.string(), options, &input).parse_model();
}

Model load_obj_model(const std::filesystem::path& file, const LoadOptions& options, bool materials) {
    const std::uintmax_t max_bytes = options.max_file_bytes != 0 ? options.max_file_bytes : max_obj_file_bytes;
    const FileReader read = [max_bytes](const std::filesystem::path& path) { return read_text_file(path, max_bytes); };
    return parse_obj_model(read(file), file, options, read, materials);
}

}  // namespace scene

Model load_obj_model(const std::filesystem::path& file, const LoadOptions& options) {
    return scene::load_obj_model(file, options, true);
}

std::vector<glm::vec3> vertex_normals(const MeshView& mesh) {
    if (mesh.indices.size() % 3 != 0) throw Error("vertex_normals: index count is not a multiple of 3");
    for (const std::uint32_t index : mesh.indices) {
        if (index >= mesh.positions.size()) throw Error("vertex_normals: index out of range");
    }
    // Summed in double: the cross product of float positions neither
    // overflows nor loses small triangles next to large ones.
    std::vector<glm::dvec3> sums(mesh.positions.size(), glm::dvec3(0.0));
    for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
        const std::uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
        const glm::dvec3 a(mesh.positions[i0]);
        // Un-normalized, so each triangle weighs by its area.
        const glm::dvec3 face = glm::cross(glm::dvec3(mesh.positions[i1]) - a, glm::dvec3(mesh.positions[i2]) - a);
        sums[i0] += face;
        sums[i1] += face;
        sums[i2] += face;
    }
    std::vector<glm::vec3> normals(mesh.positions.size());
    for (std::size_t v = 0; v < sums.size(); ++v) normals[v] = unit_or_up(sums[v]);
    return normals;
}

void compute_vertex_normals(Mesh& mesh) { mesh.normals = vertex_normals(mesh); }

}  // namespace raster
