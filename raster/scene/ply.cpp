// PLY meshes (docs/scene-format.md, "Mesh files and their materials"):
// ASCII and binary of either byte order. The vertex element gives x y z and,
// optionally, nx ny nz, red green blue [alpha] and u v (or s t, texture_u
// texture_v); the face element's vertex_indices (or vertex_index) lists are
// fanned into triangles; other elements and properties are read past. Our
// own reader: errors name the header line, the body line (ASCII) or the
// byte offset (binary), and every count is checked against the file's size
// and the load limits before anything is allocated.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "raster/error.hpp"
#include "raster/mesh_io.hpp"
#include "scene/mesh_reading.hpp"
#include "scene/text_file.hpp"

namespace raster {
namespace {

enum class Type : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::optional<Type> parse_type(std::string_view name) {
    if (name == "char" || name == "int8") return Type::int8;
    if (name == "uchar" || name == "uint8") return Type::uint8;
    if (name == "short" || name == "int16") return Type::int16;
    if (name == "ushort" || name == "uint16") return Type::uint16;
    if (name == "int" || name == "int32") return Type::int32;
    if (name == "uint" || name == "uint32") return Type::uint32;
    if (name == "float" || name == "float32") return Type::float32;
    if (name == "double" || name == "float64") return Type::float64;
    return std::nullopt;
}

std::size_t size_of(Type type) {
    switch (type) {
        case Type::int8:
        case Type::uint8: return 1;
        case Type::int16:
        case Type::uint16: return 2;
        case Type::int32:
        case Type::uint32:
        case Type::float32: return 4;
        case Type::float64: return 8;
    }
    return 0;
}

bool is_integer(Type type) { return type != Type::float32 && type != Type::float64; }

// The values an integer type holds: an ASCII body's word is checked against
// them as a binary body's bytes are by their width.
std::pair<std::int64_t, std::int64_t> range_of(Type type) {
    switch (type) {
        case Type::int8: return {INT8_MIN, INT8_MAX};
        case Type::uint8: return {0, UINT8_MAX};
        case Type::int16: return {INT16_MIN, INT16_MAX};
        case Type::uint16: return {0, UINT16_MAX};
        case Type::int32: return {INT32_MIN, INT32_MAX};
        case Type::uint32: return {0, UINT32_MAX};
        case Type::float32:
        case Type::float64: break;
    }
    return {0, 0};
}

struct Property {
    std::string name;
    Type type = Type::float32;
    std::optional<Type> count_type;  // set for a list property: the type of its length
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::size_t line = 0;  // of the header's element line
    std::vector<Property> properties;
};

enum class Encoding : std::uint8_t { ascii, little_endian, big_endian };

// What the mesh takes from the vertex element: a property's index, or -1.
struct VertexLayout {
    std::array<int, 3> position{-1, -1, -1}, normal{-1, -1, -1};
    std::array<int, 4> color{-1, -1, -1, -1};
    std::array<int, 2> uv{-1, -1};

    static VertexLayout of(const Element& vertex) {
        VertexLayout layout;
        const auto find = [&](std::initializer_list<std::string_view> names) {
            for (std::size_t i = 0; i < vertex.properties.size(); ++i)
                for (const std::string_view name : names)
                    if (vertex.properties[i].name == name && !vertex.properties[i].count_type) return int(i);
            return -1;
        };
        layout.position = {find({"x"}), find({"y"}), find({"z"})};
        layout.normal = {find({"nx"}), find({"ny"}), find({"nz"})};
        layout.color = {find({"red", "r"}), find({"green", "g"}), find({"blue", "b"}), find({"alpha", "a"})};
        layout.uv = {find({"u", "s", "texture_u"}), find({"v", "t", "texture_v"})};
        return layout;
    }
};

// 8-bit and other integer color channels are display values, sRGB-encoded,
// as the scanners and tools that write PLY (MeshLab, Open3D) show them; float
// channels in [0, 1] likewise. Mesh::colors is linear (docs/scene-format.md).
using scene::srgb_to_linear;

double channel_scale(Type type) {
    switch (type) {
        case Type::uint8: return 1.0 / 255.0;
        case Type::uint16: return 1.0 / 65535.0;
        default: return 1.0;
    }
}

class PlyReader {
public:
    PlyReader(std::string_view bytes, const std::string& file, const LoadOptions& options)
        : bytes_(bytes), file_(file), options_(options) {}

    Mesh read() {
        read_header();
        for (const Element& element : elements_) {
            if (element.name == "vertex") read_vertices(element);
            else if (element.name == "face") read_faces(element);
            else skip(element);
        }
        if (!saw_vertex_) fail_header("expected a vertex element");
        if (mesh_.normals.empty()) compute_vertex_normals(mesh_);
        return std::move(mesh_);
    }

private:
    // Header -----------------------------------------------------------------

    void read_header() {
        std::size_t line = 0;
        std::size_t position = 0;
        const auto next_line = [&]() -> std::string_view {
            if (position >= bytes_.size()) fail_at("line " + std::to_string(line + 1), "expected end_header");
            std::size_t end = bytes_.find('\n', position);
            if (end == std::string_view::npos) end = bytes_.size();
            std::string_view text = bytes_.substr(position, end - position);
            if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
            position = end + 1;
            ++line;
            header_line_ = line;
            return text;
        };
        if (next_line() != "ply") fail_at("line 1", "expected \"ply\", the PLY signature");
        bool saw_format = false;
        for (;;) {
            scene::WordReader words(next_line(), file_);
            const std::string_view keyword = words.next();
            if (keyword == "end_header") break;
            if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
            if (keyword == "format") {
                const std::string_view kind = words.next();
                if (kind == "ascii") encoding_ = Encoding::ascii;
                else if (kind == "binary_little_endian") encoding_ = Encoding::little_endian;
                else if (kind == "binary_big_endian") encoding_ = Encoding::big_endian;
                else
                    fail_header("expected ascii, binary_little_endian or binary_big_endian, got " + scene::quote(kind));
                if (words.next() != "1.0") fail_header("expected format version 1.0");
                saw_format = true;
            } else if (keyword == "element") {
                Element element;
                element.name = std::string(words.next());
                element.count = header_number<std::uint64_t>(words.next(), "an element count");
                element.line = line;
                elements_.push_back(std::move(element));
            } else if (keyword == "property") {
                if (elements_.empty()) fail_header("expected an element before its properties");
                Property property;
                std::string_view type = words.next();
                if (type == "list") {
                    property.count_type = header_type(words.next());
                    if (!is_integer(*property.count_type)) fail_header("expected an integer type for a list's length");
                    type = words.next();
                }
                property.type = header_type(type);
                property.name = std::string(words.next());
                if (property.name.empty()) fail_header("expected a property name");
                elements_.back().properties.push_back(std::move(property));
            } else {
                fail_header("expected format, element, property, comment or end_header, got " + scene::quote(keyword));
            }
        }
        if (!saw_format) fail_header("expected a format line");
        body_ = std::min(position, bytes_.size());  // a header ending without a newline has an empty body
        body_line_ = line + 1;
    }

    Type header_type(std::string_view name) const {
        if (const auto type = parse_type(name)) return *type;
        fail_header("expected a property type (char, uchar, short, ushort, int, uint, float, double), got " +
                    scene::quote(name));
    }

    template <class T>
    T header_number(std::string_view word, const char* what) const {
        T value{};
        const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
        if (word.empty() || error != std::errc() || end != word.data() + word.size())
            fail_header(std::string("expected ") + what + ", got " + scene::quote(word));
        return value;
    }

    // Body -------------------------------------------------------------------

    // One value of `type`: the next ASCII word, or the next bytes.
    double value(Type type) {
        if (encoding_ == Encoding::ascii) {
            if (!words_) words_.emplace(bytes_.substr(body_), file_);
            const std::string_view word = words_->next();
            const char* const last = word.data() + word.size();
            if (is_integer(type)) {
                std::int64_t v = 0;
                const auto [end, error] = std::from_chars(word.data(), last, v);
                const auto [low, high] = range_of(type);
                if (word.empty() || error != std::errc() || end != last || v < low || v > high)
                    fail_at(body_place(), "expected an integer from " + std::to_string(low) + " to " +
                                              std::to_string(high) + ", got " + scene::quote(word));
                return double(v);
            }
            double v = 0.0;
            const auto [end, error] = std::from_chars(word.data(), last, v);
            if (word.empty() || error != std::errc() || end != last)
                fail_at(body_place(), "expected a number, got " + scene::quote(word));
            return v;
        }
        const std::size_t size = size_of(type);
        if (bytes_.size() - body_ < size)
            fail_at(body_place(), "expected " + std::to_string(size) + " more bytes, got the end of the file");
        const bool big = encoding_ == Encoding::big_endian;
        double v = 0.0;
        switch (type) {
            case Type::int8: v = scene::load_number<std::int8_t>(bytes_, body_, big); break;
            case Type::uint8: v = scene::load_number<std::uint8_t>(bytes_, body_, big); break;
            case Type::int16: v = scene::load_number<std::int16_t>(bytes_, body_, big); break;
            case Type::uint16: v = scene::load_number<std::uint16_t>(bytes_, body_, big); break;
            case Type::int32: v = scene::load_number<std::int32_t>(bytes_, body_, big); break;
            case Type::uint32: v = scene::load_number<std::uint32_t>(bytes_, body_, big); break;
            case Type::float32: v = scene::load_number<float>(bytes_, body_, big); break;
            case Type::float64: v = scene::load_number<double>(bytes_, body_, big); break;
        }
        body_ += size;
        return v;
    }

    // A list's length, within what the rest of the file can hold.
    std::size_t list_length(const Property& property) {
        const double length = value(*property.count_type);
        const std::size_t least_bytes = encoding_ == Encoding::ascii ? 2 : size_of(property.type);
        if (!(length >= 0.0) || length > double(bytes_.size() - body_) / double(least_bytes) + 1.0)
            fail_at(body_place(), "expected a list length the file can hold, got " + std::to_string(length));
        return std::size_t(length);
    }

    // At most as many records as the body has bytes for (one byte each at
    // least in binary, two in ASCII), so a hostile count allocates nothing.
    void check_count(const Element& element, std::uint64_t limit, const char* what) const {
        const std::uint64_t room = (bytes_.size() - body_) / (encoding_ == Encoding::ascii ? 2 : 1) + 1;
        const std::string place = "line " + std::to_string(element.line);
        if (element.count > limit)
            fail_at(place, "expected at most " + std::to_string(limit) + " " + what + ", got " +
                               std::to_string(element.count));
        if (element.count > room)
            fail_at(place, "expected " + std::to_string(element.count) + " " + what + ", but the file is too short");
    }

    void read_vertices(const Element& element) {
        if (saw_vertex_) fail_header("expected one vertex element");
        saw_vertex_ = true;
        check_count(element, options_.max_vertices, "vertices");
        const VertexLayout layout = VertexLayout::of(element);
        for (const int p : layout.position)
            if (p < 0) fail_header("expected vertex properties x, y and z");
        const bool normals = layout.normal[0] >= 0 && layout.normal[1] >= 0 && layout.normal[2] >= 0;
        const bool colors = layout.color[0] >= 0 && layout.color[1] >= 0 && layout.color[2] >= 0;
        const bool uvs = layout.uv[0] >= 0 && layout.uv[1] >= 0;
        mesh_.positions.reserve(element.count);
        if (normals) mesh_.normals.reserve(element.count);
        if (colors) mesh_.colors.reserve(element.count);
        if (uvs) mesh_.uvs.reserve(element.count);
        std::vector<double> values(element.properties.size());
        for (std::uint64_t v = 0; v < element.count; ++v) {
            const std::string place = body_place();
            for (std::size_t i = 0; i < element.properties.size(); ++i) {
                const Property& property = element.properties[i];
                if (property.count_type) {
                    const std::size_t n = list_length(property);
                    for (std::size_t k = 0; k < n; ++k) value(property.type);
                } else {
                    values[i] = value(property.type);
                }
            }
            const glm::dvec3 p(values[std::size_t(layout.position[0])], values[std::size_t(layout.position[1])],
                               values[std::size_t(layout.position[2])]);
            const glm::vec3 position(p);
            if (!std::isfinite(position.x) || !std::isfinite(position.y) || !std::isfinite(position.z))
                fail_at(record_place(place), "vertex " + std::to_string(v) + ": expected finite x, y, z");
            mesh_.positions.push_back(position);
            if (normals)
                mesh_.normals.push_back(
                    scene::unit_or_up({values[std::size_t(layout.normal[0])], values[std::size_t(layout.normal[1])],
                                       values[std::size_t(layout.normal[2])]}));
            if (colors) {
                glm::vec4 c(1.0f);
                for (int k = 0; k < 4; ++k) {
                    if (layout.color[k] < 0) continue;
                    const Property& property = element.properties[std::size_t(layout.color[k])];
                    double encoded = values[std::size_t(layout.color[k])] * channel_scale(property.type);
                    if (!std::isfinite(encoded)) encoded = 0.0;
                    // Alpha is a coverage, not a light value: not decoded.
                    c[k] = k == 3 ? float(std::clamp(encoded, 0.0, 1.0)) : srgb_to_linear(encoded);
                }
                mesh_.colors.push_back(c);
            }
            if (uvs) {
                const glm::vec2 uv{float(values[std::size_t(layout.uv[0])]), float(values[std::size_t(layout.uv[1])])};
                if (!std::isfinite(uv.x) || !std::isfinite(uv.y))
                    fail_at(record_place(place),
                            "vertex " + std::to_string(v) + ": expected finite texture coordinates");
                mesh_.uvs.push_back(uv);
            }
        }
    }

    void read_faces(const Element& element) {
        if (!saw_vertex_) fail_header("expected the vertex element before the face element");
        check_count(element, options_.max_triangles, "faces");
        int indices = -1;
        for (std::size_t i = 0; i < element.properties.size(); ++i) {
            const Property& property = element.properties[i];
            if ((property.name == "vertex_indices" || property.name == "vertex_index") && property.count_type)
                indices = int(i);
        }
        if (indices < 0) fail_header("expected a face list property vertex_indices (or vertex_index)");
        if (!is_integer(element.properties[std::size_t(indices)].type))
            fail_header("expected an integer type for vertex_indices");
        std::vector<std::uint32_t> polygon;
        for (std::uint64_t f = 0; f < element.count; ++f) {
            const std::string place = body_place();
            for (std::size_t i = 0; i < element.properties.size(); ++i) {
                const Property& property = element.properties[i];
                if (!property.count_type) {
                    value(property.type);
                    continue;
                }
                const std::size_t n = list_length(property);
                if (int(i) != indices) {
                    for (std::size_t k = 0; k < n; ++k) value(property.type);
                    continue;
                }
                polygon.clear();
                for (std::size_t k = 0; k < n; ++k) {
                    const double index = value(property.type);
                    if (!(index >= 0.0) || index >= double(mesh_.positions.size()))
                        fail_at(record_place(place), "face " + std::to_string(f) + ": vertex " +
                                                         std::to_string(std::int64_t(index)) + " does not exist (" +
                                                         std::to_string(mesh_.positions.size()) + " vertices)");
                    polygon.push_back(std::uint32_t(index));
                }
                if (n < 3)
                    fail_at(record_place(place),
                            "face " + std::to_string(f) + ": expected 3 or more vertices, got " + std::to_string(n));
                if (mesh_.triangle_count() + (n - 2) > options_.max_triangles)
                    fail_at(record_place(place),
                            "expected at most " + std::to_string(options_.max_triangles) + " triangles, got more");
                for (std::size_t k = 1; k + 1 < n; ++k) {
                    mesh_.indices.push_back(polygon[0]);
                    mesh_.indices.push_back(polygon[k]);
                    mesh_.indices.push_back(polygon[k + 1]);
                }
            }
        }
    }

    void skip(const Element& element) {
        check_count(element, std::uint64_t(1) << 40, "records");
        for (std::uint64_t r = 0; r < element.count; ++r) {
            for (const Property& property : element.properties) {
                const std::size_t n = property.count_type ? list_length(property) : 1;
                for (std::size_t k = 0; k < n; ++k) value(property.type);
            }
        }
    }

    // Errors -----------------------------------------------------------------

    // Where the body is: in ASCII the line of the last word read, in binary
    // the offset of the next byte.
    std::string body_place() const {
        if (encoding_ == Encoding::ascii)
            return "line " + std::to_string(body_line_ - 1 + (words_ ? words_->line() : 1));
        return "byte " + std::to_string(body_);
    }

    // The place of a record that began at `start` (a body_place() taken
    // then): in binary its first byte, in ASCII the line being read.
    std::string record_place(const std::string& start) const {
        return encoding_ == Encoding::ascii ? body_place() : start;
    }

    [[noreturn]] void fail_header(const std::string& message) const {
        fail_at("line " + std::to_string(header_line_), message);
    }

    [[noreturn]] void fail_at(const std::string& place, const std::string& message) const {
        throw InputError(file_, place, message);
    }

    std::string_view bytes_;
    const std::string& file_;
    const LoadOptions& options_;
    Encoding encoding_ = Encoding::ascii;
    std::vector<Element> elements_;
    std::size_t header_line_ = 1;
    std::size_t body_ = 0;  // binary: the offset of the next value
    std::size_t body_line_ = 1;
    std::optional<scene::WordReader> words_;  // ASCII: the body's words
    bool saw_vertex_ = false;
    Mesh mesh_;
};

}  // namespace

Mesh parse_ply(std::string_view bytes, const std::string& file_name, const LoadOptions& options) {
    return PlyReader(bytes, file_name, options).read();
}

Mesh load_ply(const std::filesystem::path& file, const LoadOptions& options) {
    const std::string bytes =
        scene::read_text_file(file, options.max_file_bytes ? options.max_file_bytes : max_obj_file_bytes);
    return parse_ply(bytes, file.string(), options);
}

}  // namespace raster
