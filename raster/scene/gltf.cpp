// glTF 2.0 files, JSON and binary (docs/mesh-files.md). tinygltf parses the
// file and decodes its buffers; everything it does not check (indices in
// range, accessors inside their buffers, node cycles, sizes) is checked here
// before it is used, and every refusal names a JSON pointer. The JSON is also
// read once by nlohmann first, with a nesting limit, so that a hostile depth
// cannot exhaust the stack inside tinygltf and the references tinygltf itself
// follows unchecked (an image's bufferView) are known to be in range.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/common.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "raster/error.hpp"
#include "raster/mesh_io.hpp"
#include "scene/mesh_reading.hpp"
#include "scene/text_file.hpp"
#include "scene/texture.hpp"
#include "scene/tinygltf.hpp"

namespace raster {
namespace {

using nlohmann::json;
using scene::unit_or_up;

// JSON nesting a glTF file may have: a file needs about 8 (extensions and
// extras add a few); deeper is refused before tinygltf recurses into it.
constexpr int max_gltf_json_depth = 64;

std::string pointer(const std::string& collection, std::size_t index) {
    return "/" + collection + "/" + std::to_string(index);
}

std::string range_text(std::size_t count) {
    return count == 0 ? std::string("none is defined") : "from 0 to " + std::to_string(count - 1);
}

// What the callbacks given to tinygltf share: the folder files are confined
// to, the size limit, and the first refusal, reported instead of tinygltf's
// own message.
struct FileAccess {
    std::string folder;  // ends with '/'
    std::string file;
    std::uintmax_t max_bytes = 0;
    std::string refusal;

    // Whether `path`, a URI tinygltf joined to `folder`, may be read: a
    // relative path without a scheme. tinygltf also tries the URI in the
    // working directory; that is never read (and not a refusal of its own).
    bool allowed(const std::string& path) {
        if (path.compare(0, folder.size(), folder) != 0) return false;
        const std::string uri = path.substr(folder.size());
        const std::size_t colon = uri.find(':'), slash = uri.find('/');
        if (uri.empty() || uri[0] == '/' || (colon != std::string::npos && colon < slash)) {
            if (refusal.empty()) refusal = "expected a relative file URI (or a data: URI), got \"" + uri + "\"";
            return false;
        }
        return true;
    }
};

bool file_exists(const std::string& path, void* user) {
    auto& access = *static_cast<FileAccess*>(user);
    if (!access.allowed(path)) return false;
    std::error_code error;
    return std::filesystem::is_regular_file(path, error);
}

// tinygltf's own expands `~` and variables (wordexp on some versions): a
// file name is taken as it is.
std::string expand_file_path(const std::string& path, void*) { return path; }

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    auto& access = *static_cast<FileAccess*>(user);
    if (!access.allowed(path)) return false;
    try {
        const std::string bytes = scene::read_text_file(path, access.max_bytes);
        out->assign(bytes.begin(), bytes.end());
        return true;
    } catch (const InputError& e) {
        if (access.refusal.empty()) access.refusal = e.what();
        if (err) *err = e.message();
        return false;
    }
}

bool write_whole_file(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

// Images are decoded by gltf.cpp (decode_texture) where they are used.
bool keep_image_bytes(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int,
                      void*) {
    return true;
}

// glTF's accessor element types and component types (the specification's
// numbers, also tinygltf's).
int component_count(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        default: return 0;  // matrices: no vertex attribute or index has them
    }
}

int component_bytes(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

const char* component_name(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE (5120)";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE (5121)";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT (5122)";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT (5123)";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT (5125)";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT (5126)";
        default: return "an unknown component type";
    }
}

// One component as a float: normalized integers as the specification maps
// them (unsigned c / max, signed max(c / max, -1)), other integers as they are.
// An accessor's `count` elements of `Components` components of type T,
// `stride` bytes apart from `base`, as floats into `out`: one loop per
// component type and count, not a branch per component (a 100k-triangle
// GLB's accessors are most of its read: docs/mesh-files.md).
template <class T, int Components>
void convert_elements(const unsigned char* base, std::size_t count, std::size_t stride, bool normalized, float* out) {
    for (std::size_t e = 0; e < count; ++e) {
        T values[Components];
        std::memcpy(values, base + e * stride, sizeof values);
        for (int c = 0; c < Components; ++c) {
            float v = float(values[c]);
            // glTF's normalized integers: c / max, and at least -1 for signed types.
            if constexpr (std::is_integral_v<T>) {
                if (normalized) {
                    v /= float(std::numeric_limits<T>::max());
                    if constexpr (std::is_signed_v<T>) v = std::max(v, -1.0f);
                }
            }
            out[e * Components + std::size_t(c)] = v;
        }
    }
}

template <class T>
void convert_elements(const unsigned char* base, std::size_t count, std::size_t stride, int components, bool normalized,
                      float* out) {
    switch (components) {
        case 1: return convert_elements<T, 1>(base, count, stride, normalized, out);
        case 2: return convert_elements<T, 2>(base, count, stride, normalized, out);
        case 3: return convert_elements<T, 3>(base, count, stride, normalized, out);
        default: return convert_elements<T, 4>(base, count, stride, normalized, out);
    }
}

void convert_elements(int component_type, const unsigned char* base, std::size_t count, std::size_t stride,
                      int components, bool normalized, float* out) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return convert_elements<std::int8_t>(base, count, stride, components, normalized, out);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return convert_elements<std::uint8_t>(base, count, stride, components, normalized, out);
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return convert_elements<std::int16_t>(base, count, stride, components, normalized, out);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return convert_elements<std::uint16_t>(base, count, stride, components, normalized, out);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return convert_elements<std::uint32_t>(base, count, stride, components, false, out);
        default: return convert_elements<float>(base, count, stride, components, false, out);
    }
}

// What an attribute or the indices may be, as the specification lists it.
struct AccessorRule {
    const char* what;                  // "POSITION", for messages
    std::vector<int> types;            // TINYGLTF_TYPE_*
    std::vector<int> component_types;  // with `normalized` true for the integer ones
    bool normalized_integers;          // integer components must be normalized
};

class GltfReader {
public:
    GltfReader(std::string_view bytes, const std::filesystem::path& file, const LoadOptions& options)
        : bytes_(bytes), file_(file.string()), folder_(file.parent_path()), options_(options) {}

    Model read() {
        const bool binary = bytes_.size() >= 4 && bytes_.substr(0, 4) == "glTF";
        const std::string_view json_text = binary ? glb_json_chunk() : bytes_;
        check_json(json_text);
        load(binary);
        return build();
    }

private:
    [[noreturn]] void fail(const std::string& place, const std::string& message) const {
        throw InputError(file_, place, message);
    }

    std::uint32_t glb_word(std::size_t offset) const {
        return scene::load_number<std::uint32_t>(bytes_, offset, false);
    }

    // The GLB container (header, then a JSON chunk and an optional BIN chunk),
    // checked here so that its errors name byte offsets.
    std::string_view glb_json_chunk() const {
        if (bytes_.size() < 20)
            fail("byte 0", "expected a GLB header and a JSON chunk (20 bytes or more), got " +
                               std::to_string(bytes_.size()) + " bytes");
        if (glb_word(4) != 2) fail("byte 4", "expected GLB version 2, got " + std::to_string(glb_word(4)));
        if (glb_word(8) != bytes_.size()) {
            fail("byte 8", "expected the GLB length to be the file's size, " + std::to_string(bytes_.size()) +
                               ", got " + std::to_string(glb_word(8)));
        }
        const std::uint64_t length = glb_word(12);
        if (glb_word(16) != 0x4E4F534Au) fail("byte 16", "expected the JSON chunk (type 0x4E4F534A) first");
        if (length == 0 || 20 + length > bytes_.size()) {
            fail("byte 12", "expected a JSON chunk length from 1 to " + std::to_string(bytes_.size() - 20) + ", got " +
                                std::to_string(length));
        }
        std::uint64_t next = 20 + length;
        next += (4 - next % 4) % 4;  // chunks are 4-byte aligned
        if (next < bytes_.size()) {
            if (next + 8 > bytes_.size())
                fail("byte " + std::to_string(next), "expected a chunk header (8 bytes), got the end of the file");
            const std::uint64_t bin = glb_word(std::size_t(next));
            if (next + 8 + bin > bytes_.size()) {
                fail("byte " + std::to_string(next), "expected a chunk length of at most " +
                                                         std::to_string(bytes_.size() - next - 8) + ", got " +
                                                         std::to_string(bin));
            }
        }
        return bytes_.substr(20, std::size_t(length));
    }

    // Syntax and nesting with nlohmann (exact positions), and the references
    // tinygltf follows without checking them.
    void check_json(std::string_view text) {
        bool too_deep = false;
        const json::parser_callback_t limit = [&](int depth, json::parse_event_t, json&) {
            if (depth > max_gltf_json_depth) too_deep = true;
            return !too_deep;
        };
        json root;
        try {
            root = json::parse(text.begin(), text.end(), limit);
        } catch (const json::parse_error& e) {
            fail("byte " + std::to_string(e.byte), std::string("expected glTF JSON: ") + e.what());
        } catch (const json::exception& e) {
            // A number too large for any type (out_of_range.406) is not a parse_error.
            fail("top level", std::string("expected glTF JSON: ") + e.what());
        }
        if (too_deep)
            fail("top level",
                 "expected JSON nested at most " + std::to_string(max_gltf_json_depth) + " levels, got more");
        if (!root.is_object()) fail("top level", "expected a JSON object");
        const auto version = root.find("asset");
        if (version == root.end() || !version->is_object() || !version->contains("version") ||
            !(*version)["version"].is_string() || (*version)["version"].get<std::string>().rfind("2.", 0) != 0) {
            fail("/asset/version", "expected \"2.0\" (a glTF 2.0 file)");
        }
        const auto array = [&](const char* key) -> const json& {
            static const json empty = json::array();
            const auto it = root.find(key);
            if (it == root.end()) return empty;
            if (!it->is_array()) fail(std::string("/") + key, "expected an array");
            return *it;
        };
        // A required extension changes what the data means (Draco, quantized
        // attributes): drawing without it would be wrong, so it is refused.
        const json& required = array("extensionsRequired");
        for (std::size_t i = 0; i < required.size(); ++i) {
            fail(pointer("extensionsRequired", i),
                 "expected no required extension (none is read), got " + required[i].dump());
        }
        const json& buffers = array("buffers");
        const json& views = array("bufferViews");
        for (std::size_t i = 0; i < views.size(); ++i) {
            const json& view = views[i];
            const std::string place = pointer("bufferViews", i);
            if (!view.is_object()) fail(place, "expected a bufferView object");
            const std::uint64_t buffer = index_member(view, "buffer", place, buffers.size());
            const std::uint64_t offset = size_member(view, "byteOffset", place, 0);
            const std::uint64_t length = size_member(view, "byteLength", place, std::uint64_t(-1));
            const std::uint64_t available =
                size_member(buffers[buffer], "byteLength", pointer("buffers", buffer), std::uint64_t(-1));
            if (offset > available || length > available - offset) {
                fail(place, "expected byteOffset + byteLength within buffer " + std::to_string(buffer) + "'s " +
                                std::to_string(available) + " bytes, got " + std::to_string(offset) + " + " +
                                std::to_string(length));
            }
        }
        // tinygltf reports an indices accessor out of range without its place.
        const json& accessors = array("accessors");
        const json& meshes = array("meshes");
        for (std::size_t m = 0; m < meshes.size(); ++m) {
            const auto primitives = meshes[m].is_object() ? meshes[m].find("primitives") : meshes[m].end();
            if (primitives == meshes[m].end() || !primitives->is_array()) continue;  // tinygltf's to refuse
            for (std::size_t p = 0; p < primitives->size(); ++p) {
                const json& primitive = (*primitives)[p];
                if (primitive.is_object() && primitive.contains("indices")) {
                    index_member(primitive, "indices", pointer("meshes", m) + "/primitives/" + std::to_string(p),
                                 accessors.size());
                }
            }
        }
        const json& images = array("images");
        image_uris_.resize(images.size());
        for (std::size_t i = 0; i < images.size(); ++i) {
            if (images[i].is_object() && images[i].contains("bufferView")) {
                index_member(images[i], "bufferView", pointer("images", i), views.size());
            }
            // tinygltf keeps the URI of an external image only.
            if (images[i].is_object() && images[i].contains("uri") && images[i]["uri"].is_string()) {
                image_uris_[i] = images[i]["uri"].get<std::string>();
            }
        }
    }

    // A required index member of `object` below `count`.
    std::uint64_t index_member(const json& object, const char* key, const std::string& place, std::size_t count) const {
        const auto it = object.is_object() ? object.find(key) : object.end();
        if (it == object.end() || !it->is_number_unsigned() || it->get<std::uint64_t>() >= count) {
            fail(place + "/" + key, "expected an index " + range_text(count) +
                                        (it == object.end() ? ", got none" : ", got " + it->dump()));
        }
        return it->get<std::uint64_t>();
    }

    // A byte count member (`fallback` if absent; absent and required when fallback is -1).
    std::uint64_t size_member(const json& object, const char* key, const std::string& place,
                              std::uint64_t fallback) const {
        const auto it = object.is_object() ? object.find(key) : object.end();
        if (it == object.end() && fallback != std::uint64_t(-1)) return fallback;
        if (it == object.end() || !it->is_number_unsigned()) {
            fail(place + "/" + key, "expected a byte count (an integer >= 0)" +
                                        (it == object.end() ? std::string(", got none") : ", got " + it->dump()));
        }
        return it->get<std::uint64_t>();
    }

    void load(bool binary) {
        tinygltf::TinyGLTF loader;
        loader.SetImageLoader(&keep_image_bytes, nullptr);
        access_.folder = (folder_.empty() ? std::string(".") : folder_.string()) + "/";
        access_.file = file_;
        access_.max_bytes = options_.max_file_bytes != 0 ? options_.max_file_bytes : max_obj_file_bytes;
        loader.SetFsCallbacks({&file_exists, &expand_file_path, &read_whole_file, &write_whole_file, &access_});
        std::string error, warning;
        const std::string base = access_.folder.substr(0, access_.folder.size() - 1);
        const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data());
        const bool loaded =
            binary
                ? loader.LoadBinaryFromMemory(&model_, &error, &warning, data, unsigned(bytes_.size()), base)
                : loader.LoadASCIIFromString(&model_, &error, &warning, bytes_.data(), unsigned(bytes_.size()), base);
        if (!access_.refusal.empty()) fail("/buffers", access_.refusal);
        if (!loaded) {
            while (!error.empty() && (error.back() == '\n' || error.back() == ' ')) error.pop_back();
            std::replace(error.begin(), error.end(), '\n', ';');
            fail("top level", "expected a valid glTF 2.0 file: " + error);
        }
        for (std::size_t i = 0; i < model_.buffers.size(); ++i) {
            if (model_.buffers[i].data.empty() && !model_.buffers[i].uri.empty()) {
                fail(pointer("buffers", i) + "/uri", "expected a buffer that can be read, got none");
            }
        }
    }

    // ---- nodes -----------------------------------------------------------

    glm::mat4 local_matrix(const tinygltf::Node& node, const std::string& place) const {
        const auto finite = [&](const std::vector<double>& values, std::size_t size, const char* key) {
            if (!values.empty() && values.size() != size) {
                fail(place + "/" + key,
                     "expected " + std::to_string(size) + " numbers, got " + std::to_string(values.size()));
            }
            for (const double v : values) {
                if (!std::isfinite(float(v))) fail(place + "/" + key, "expected finite numbers");
            }
        };
        finite(node.matrix, 16, "matrix");
        finite(node.translation, 3, "translation");
        finite(node.rotation, 4, "rotation");
        finite(node.scale, 3, "scale");
        if (!node.matrix.empty()) {
            glm::mat4 m;
            for (int k = 0; k < 16; ++k)
                glm::value_ptr(m)[k] = float(node.matrix[std::size_t(k)]);  // column-major, as glTF
            return m;
        }
        glm::mat4 m(1.0f);
        if (!node.translation.empty())
            m[3] = glm::vec4(float(node.translation[0]), float(node.translation[1]), float(node.translation[2]), 1.0f);
        if (!node.rotation.empty()) {
            // glTF's quaternion is (x, y, z, w); glm's constructor takes w first.
            const glm::quat q(float(node.rotation[3]), float(node.rotation[0]), float(node.rotation[1]),
                              float(node.rotation[2]));
            const float length = glm::length(q);
            if (!(length > 0.0f)) fail(place + "/rotation", "expected a non-zero quaternion");
            m = m * glm::mat4_cast(q / length);
        }
        if (!node.scale.empty())
            m = m * glm::scale(glm::mat4(1.0f),
                               glm::vec3(float(node.scale[0]), float(node.scale[1]), float(node.scale[2])));
        return m;
    }

    // The roots to draw: the default scene's, scene 0's, or every node no
    // other node names as a child.
    std::vector<int> roots() const {
        if (!model_.scenes.empty()) {
            const int chosen = model_.defaultScene >= 0 ? model_.defaultScene : 0;
            if (std::size_t(chosen) >= model_.scenes.size())
                fail("/scene",
                     "expected a scene index " + range_text(model_.scenes.size()) + ", got " + std::to_string(chosen));
            return model_.scenes[std::size_t(chosen)].nodes;
        }
        std::vector<bool> child(model_.nodes.size(), false);
        for (const tinygltf::Node& node : model_.nodes) {
            for (const int c : node.children) {
                if (c >= 0 && std::size_t(c) < child.size()) child[std::size_t(c)] = true;
            }
        }
        std::vector<int> found;
        for (std::size_t i = 0; i < child.size(); ++i) {
            if (!child[i]) found.push_back(int(i));
        }
        return found;
    }

    // Depth first, children in file order, with an explicit stack (a chain
    // of a million nodes must not overflow the call stack). A node reached
    // twice is a cycle or a node with two parents; glTF allows neither.
    void walk_nodes() {
        const std::vector<int> top = roots();
        std::vector<int> state(model_.nodes.size(), 0);  // 0 not seen, 1 seen
        struct Visit {
            int node;
            glm::mat4 parent;
            std::string from;  // the JSON pointer that named it
        };
        std::vector<Visit> stack;
        const std::string scene_place =
            model_.scenes.empty() ? std::string("/nodes")
                                  : pointer("scenes", std::size_t(std::max(model_.defaultScene, 0))) + "/nodes";
        for (std::size_t k = top.size(); k-- > 0;)
            stack.push_back({top[k], glm::mat4(1.0f), scene_place + "/" + std::to_string(k)});
        while (!stack.empty()) {
            const Visit visit = std::move(stack.back());
            stack.pop_back();
            if (visit.node < 0 || std::size_t(visit.node) >= model_.nodes.size()) {
                fail(visit.from, "expected a node index " + range_text(model_.nodes.size()) + ", got " +
                                     std::to_string(visit.node));
            }
            const std::size_t index = std::size_t(visit.node);
            const std::string place = pointer("nodes", index);
            if (state[index] != 0) {
                fail(visit.from, "expected the nodes to form trees (no cycle, one parent each), got node " +
                                     std::to_string(index) + " a second time");
            }
            state[index] = 1;
            const tinygltf::Node& node = model_.nodes[index];
            const glm::mat4 world = visit.parent * local_matrix(node, place);
            if (node.mesh >= 0) add_mesh(node.mesh, world, place + "/mesh");
            for (std::size_t c = node.children.size(); c-- > 0;) {
                stack.push_back({node.children[c], world, place + "/children/" + std::to_string(c)});
            }
        }
    }

    // ---- accessors -------------------------------------------------------

    // An accessor's elements where they are in their buffer, checked.
    struct Elements {
        const tinygltf::Accessor* accessor;
        std::string place;
        const unsigned char* base;  // null without a buffer view: the elements are zeros
        std::size_t stride;
    };

    // The accessor's elements as floats, `components` each, checked against
    // `rule` and against its buffer view and buffer.
    std::vector<float> read_accessor(int index, const std::string& from, const AccessorRule& rule,
                                     int& components) const {
        const Elements e = elements(index, from, rule, components);
        const tinygltf::Accessor& accessor = *e.accessor;
        std::vector<float> values(accessor.count * std::size_t(components), 0.0f);
        if (e.base == nullptr) return values;
        convert_elements(accessor.componentType, e.base, accessor.count, e.stride, components, accessor.normalized,
                         values.data());
        // Only float components can be non-finite.
        if (accessor.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
            const auto bad = std::find_if_not(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
            if (bad != values.end()) {
                fail(e.place, "expected finite numbers, got a non-finite one in element " +
                                  std::to_string(std::size_t(bad - values.begin()) / std::size_t(components)));
            }
        }
        return values;
    }

    // The checks of read_accessor, and where the elements are.
    Elements elements(int index, const std::string& from, const AccessorRule& rule, int& components) const {
        if (index < 0 || std::size_t(index) >= model_.accessors.size()) {
            fail(from, "expected an accessor index " + range_text(model_.accessors.size()) + ", got " +
                           std::to_string(index));
        }
        const tinygltf::Accessor& accessor = model_.accessors[std::size_t(index)];
        const std::string place = pointer("accessors", std::size_t(index));
        if (accessor.sparse.isSparse)
            fail(place + "/sparse",
                 std::string("expected a plain accessor for ") + rule.what + " (sparse accessors are not read)");
        if (std::find(rule.types.begin(), rule.types.end(), accessor.type) == rule.types.end()) {
            fail(place + "/type", std::string("expected ") + (rule.types.size() == 1 ? "" : "one of ") +
                                      type_names(rule.types) + " for " + rule.what);
        }
        if (std::find(rule.component_types.begin(), rule.component_types.end(), accessor.componentType) ==
            rule.component_types.end()) {
            std::string allowed;
            for (const int c : rule.component_types)
                allowed += (allowed.empty() ? "" : ", ") + std::string(component_name(c));
            fail(place + "/componentType", std::string("expected ") + allowed + " for " + rule.what + ", got " +
                                               component_name(accessor.componentType));
        }
        if (rule.normalized_integers && accessor.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT &&
            !accessor.normalized) {
            fail(place + "/normalized", std::string("expected true for integer components of ") + rule.what);
        }
        components = component_count(accessor.type);
        const std::size_t limit =
            rule.what == std::string_view("indices") ? 3 * options_.max_triangles : options_.max_vertices;
        if (accessor.count < 1 || accessor.count > limit) {
            fail(place + "/count",
                 "expected from 1 to " + std::to_string(limit) + " elements, got " + std::to_string(accessor.count));
        }
        const std::size_t size = std::size_t(component_bytes(accessor.componentType));
        const std::size_t element = size * std::size_t(components);
        // Without a buffer view the elements are zeros (the specification's rule).
        if (accessor.bufferView < 0) return {&accessor, place, nullptr, element};
        if (std::size_t(accessor.bufferView) >= model_.bufferViews.size()) {
            fail(place + "/bufferView", "expected a bufferView index " + range_text(model_.bufferViews.size()) +
                                            ", got " + std::to_string(accessor.bufferView));
        }
        const tinygltf::BufferView& view = model_.bufferViews[std::size_t(accessor.bufferView)];
        const std::string view_place = pointer("bufferViews", std::size_t(accessor.bufferView));
        const std::size_t stride = view.byteStride != 0 ? view.byteStride : element;
        if (stride < element || stride > 252) {
            fail(view_place + "/byteStride", "expected from " + std::to_string(element) +
                                                 " (the element's size) to 252, got " + std::to_string(stride));
        }
        if (accessor.byteOffset % size != 0)
            fail(place + "/byteOffset", "expected a multiple of the component size, " + std::to_string(size));
        const tinygltf::Buffer& buffer = model_.buffers[std::size_t(view.buffer)];  // in range: check_json
        if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset) {
            fail(view_place, "expected byteOffset + byteLength within the buffer's " +
                                 std::to_string(buffer.data.size()) + " bytes");
        }
        // count <= 2^24 and stride <= 252: no overflow in 64 bits.
        const std::uint64_t needed =
            std::uint64_t(accessor.byteOffset) + std::uint64_t(stride) * (accessor.count - 1) + element;
        if (needed > view.byteLength) {
            fail(place, "expected its " + std::to_string(accessor.count) + " elements within bufferView " +
                            std::to_string(accessor.bufferView) + "'s " + std::to_string(view.byteLength) +
                            " bytes, got " + std::to_string(needed) + " bytes needed");
        }
        return {&accessor, place, buffer.data.data() + view.byteOffset + accessor.byteOffset, stride};
    }

    static std::string type_names(const std::vector<int>& types) {
        std::string names;
        for (const int t : types)
            names += (names.empty() ? "" : ", ") +
                     std::string(t == TINYGLTF_TYPE_SCALAR ? "SCALAR" : "VEC" + std::to_string(t));
        return names;
    }

    // ---- meshes ----------------------------------------------------------

    void add_mesh(int mesh_index, const glm::mat4& world, const std::string& from) {
        if (mesh_index < 0 || std::size_t(mesh_index) >= model_.meshes.size()) {
            fail(from,
                 "expected a mesh index " + range_text(model_.meshes.size()) + ", got " + std::to_string(mesh_index));
        }
        const tinygltf::Mesh& mesh = model_.meshes[std::size_t(mesh_index)];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const tinygltf::Primitive& primitive = mesh.primitives[p];
            // Points and lines have no surface to draw; they are left out.
            const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
            if (mode < TINYGLTF_MODE_TRIANGLES || mode > TINYGLTF_MODE_TRIANGLE_FAN) continue;
            const std::string place = pointer("meshes", std::size_t(mesh_index)) + "/primitives/" + std::to_string(p);
            auto& cached = meshes_[{mesh_index, p}];
            if (!cached) {
                Mesh built = read_primitive(primitive, mode, place);
                if (built.triangle_count() > options_.max_triangles - std::min(triangles_, options_.max_triangles)) {
                    fail(place,
                         "expected at most " + std::to_string(options_.max_triangles) + " triangles in all, got more");
                }
                triangles_ += built.triangle_count();
                cached = share_mesh(std::move(built));
            }
            parts_.push_back({cached, material(primitive.material, place + "/material"), world});
        }
    }

    Mesh read_primitive(const tinygltf::Primitive& primitive, int mode, const std::string& place) const {
        const auto attribute = [&](const char* name) {
            const auto it = primitive.attributes.find(name);
            return it == primitive.attributes.end() ? -1 : it->second;
        };
        const int position_index = attribute("POSITION");
        if (position_index < 0) fail(place + "/attributes", "expected a POSITION attribute");
        int components = 0;
        const std::vector<float> positions =
            read_accessor(position_index, place + "/attributes/POSITION",
                          {"POSITION", {TINYGLTF_TYPE_VEC3}, {TINYGLTF_COMPONENT_TYPE_FLOAT}, false}, components);
        Mesh mesh;
        const std::size_t count = positions.size() / 3;
        mesh.positions.resize(count);
        std::memcpy(mesh.positions.data(), positions.data(), positions.size() * sizeof(float));
        const auto same_count = [&](const char* name, std::size_t got) {
            if (got != count)
                fail(place + "/attributes/" + name,
                     "expected " + std::to_string(count) + " elements (as POSITION), got " + std::to_string(got));
        };
        if (const int n = attribute("NORMAL"); n >= 0) {
            const std::vector<float> normals =
                read_accessor(n, place + "/attributes/NORMAL",
                              {"NORMAL", {TINYGLTF_TYPE_VEC3}, {TINYGLTF_COMPONENT_TYPE_FLOAT}, false}, components);
            same_count("NORMAL", normals.size() / 3);
            mesh.normals.resize(count);
            for (std::size_t v = 0; v < count; ++v)
                mesh.normals[v] = unit_or_up({normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]});
        }
        if (const int t = attribute("TEXCOORD_0"); t >= 0) {
            const std::vector<float> uvs =
                read_accessor(t, place + "/attributes/TEXCOORD_0",
                              {"TEXCOORD_0",
                               {TINYGLTF_TYPE_VEC2},
                               {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                               true},
                              components);
            same_count("TEXCOORD_0", uvs.size() / 2);
            mesh.uvs.resize(count);
            // glTF's origin is the image's top left, OpenGL's its bottom left.
            for (std::size_t v = 0; v < count; ++v) mesh.uvs[v] = {uvs[2 * v], 1.0f - uvs[2 * v + 1]};
        }
        if (const int c = attribute("COLOR_0"); c >= 0) {
            const std::vector<float> colors =
                read_accessor(c, place + "/attributes/COLOR_0",
                              {"COLOR_0",
                               {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                               {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                               true},
                              components);
            same_count("COLOR_0", colors.size() / std::size_t(components));
            mesh.colors.resize(count);
            // glTF vertex colors are linear already, and in [0, 1].
            for (std::size_t v = 0; v < count; ++v) {
                const float* k = colors.data() + v * std::size_t(components);
                mesh.colors[v] = glm::clamp(glm::vec4(k[0], k[1], k[2], components == 4 ? k[3] : 1.0f), 0.0f, 1.0f);
            }
        }
        std::vector<std::uint32_t> order;
        if (primitive.indices >= 0) {
            const Elements e = elements(primitive.indices, place + "/indices",
                                        {"indices",
                                         {TINYGLTF_TYPE_SCALAR},
                                         {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                          TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                                         false},
                                        components);
            order.resize(e.accessor->count);
            switch (e.base == nullptr ? 0 : e.accessor->componentType) {
                case 0: break;  // zeros
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: copy_indices<std::uint8_t>(e, order); break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: copy_indices<std::uint16_t>(e, order); break;
                default: copy_indices<std::uint32_t>(e, order); break;
            }
            // Compared as floats, as every accessor is read: integers up to
            // 2^24 are exact in float; larger ones are out of range anyway.
            const float limit = float(count);
            const auto bad =
                std::find_if_not(order.begin(), order.end(), [limit](std::uint32_t i) { return float(i) < limit; });
            if (bad != order.end()) {
                fail(pointer("accessors", std::size_t(primitive.indices)),
                     "expected indices < " + std::to_string(count) + " (POSITION's count), got " +
                         std::to_string(std::uint64_t(float(*bad))) + " at element " +
                         std::to_string(std::size_t(bad - order.begin())));
            }
        } else {
            order.resize(count);
            for (std::size_t v = 0; v < count; ++v) order[v] = std::uint32_t(v);
        }
        triangulate(std::move(order), mode, place, mesh.indices);
        if (mesh.normals.empty()) compute_vertex_normals(mesh);
        return mesh;
    }

    // An index accessor's elements of type T as they are.
    template <class T>
    static void copy_indices(const Elements& e, std::vector<std::uint32_t>& order) {
        for (std::size_t k = 0; k < order.size(); ++k) {
            T value;
            std::memcpy(&value, e.base + k * e.stride, sizeof value);
            order[k] = value;
        }
    }

    void triangulate(std::vector<std::uint32_t> order, int mode, const std::string& place,
                     std::vector<std::uint32_t>& out) const {
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (order.size() % 3 != 0)
                fail(place, "expected a multiple of 3 vertices for TRIANGLES, got " + std::to_string(order.size()));
            out = std::move(order);
            return;
        }
        if (order.size() < 3) return;
        for (std::size_t k = 0; k + 2 < order.size(); ++k) {
            if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
                out.insert(out.end(), {order[0], order[k + 1], order[k + 2]});
            } else if (k % 2 == 0) {  // a strip alternates its winding
                out.insert(out.end(), {order[k], order[k + 1], order[k + 2]});
            } else {
                out.insert(out.end(), {order[k + 1], order[k], order[k + 2]});
            }
        }
    }

    // ---- materials and textures ------------------------------------------

    SurfaceMaterial material(int index, const std::string& from) {
        if (index < 0) return {};  // the scene format's default material
        if (std::size_t(index) >= model_.materials.size()) {
            fail(from,
                 "expected a material index " + range_text(model_.materials.size()) + ", got " + std::to_string(index));
        }
        if (const auto it = materials_.find(index); it != materials_.end()) return it->second;
        const tinygltf::Material& m = model_.materials[std::size_t(index)];
        const std::string place = pointer("materials", std::size_t(index));
        const tinygltf::PbrMetallicRoughness& pbr = m.pbrMetallicRoughness;
        const auto factor = [&](const std::vector<double>& values, std::size_t size, const std::string& key) {
            if (values.size() != size)
                fail(place + key,
                     "expected " + std::to_string(size) + " numbers, got " + std::to_string(values.size()));
            glm::vec4 v(1.0f);
            for (std::size_t k = 0; k < size; ++k) {
                v[int(k)] = float(values[k]);
                if (!(v[int(k)] >= 0.0f && v[int(k)] <= 1.0f)) fail(place + key, "expected numbers from 0 to 1");
            }
            return v;
        };
        const glm::vec4 base = factor(pbr.baseColorFactor, 4, "/pbrMetallicRoughness/baseColorFactor");
        const auto unit = [&](double value, const std::string& key) {
            const float v = float(value);
            if (!(v >= 0.0f && v <= 1.0f))
                fail(place + key, "expected a number from 0 to 1, got " + std::to_string(value));
            return v;
        };
        const float metallic = unit(pbr.metallicFactor, "/pbrMetallicRoughness/metallicFactor");
        const float roughness = unit(pbr.roughnessFactor, "/pbrMetallicRoughness/roughnessFactor");
        SurfaceMaterial out;
        out.name = m.name;
        const glm::vec3 color(base);
        out.shading.diffuse = color * (1.0f - metallic);
        out.shading.ambient = out.shading.diffuse;
        out.shading.specular = glm::vec3(0.04f * (1.0f - metallic)) + color * metallic;
        const float r4 = roughness * roughness * roughness * roughness;
        out.shading.shininess = std::clamp(2.0f / std::max(r4, 1e-4f) - 2.0f, 1.0f, 10000.0f);
        out.shading.emission = glm::vec3(factor(m.emissiveFactor, 3, "/emissiveFactor"));
        out.alpha = base.a;
        if (m.alphaMode == "OPAQUE") {
            out.alpha_mode = AlphaMode::opaque;
        } else if (m.alphaMode == "MASK") {
            out.alpha_mode = AlphaMode::mask;
        } else if (m.alphaMode == "BLEND") {
            out.alpha_mode = AlphaMode::blend;
        } else {
            fail(place + "/alphaMode", "expected \"OPAQUE\", \"MASK\" or \"BLEND\", got " + scene::quote(m.alphaMode));
        }
        out.alpha_cutoff = float(m.alphaCutoff);
        if (!(out.alpha_cutoff >= 0.0f)) fail(place + "/alphaCutoff", "expected a number >= 0");
        out.double_sided = m.doubleSided;
        out.diffuse_map = texture(pbr.baseColorTexture, place + "/pbrMetallicRoughness/baseColorTexture", true);
        out.emission_map = texture(m.emissiveTexture, place + "/emissiveTexture", true);
        materials_.emplace(index, out);
        return out;
    }

    std::shared_ptr<const Texture> texture(const tinygltf::TextureInfo& info, const std::string& place, bool srgb) {
        if (info.index < 0) return nullptr;
        if (std::size_t(info.index) >= model_.textures.size()) {
            fail(place + "/index", "expected a texture index " + range_text(model_.textures.size()) + ", got " +
                                       std::to_string(info.index));
        }
        if (info.texCoord != 0)
            fail(place + "/texCoord",
                 "expected 0 (TEXCOORD_0, the only set read), got " + std::to_string(info.texCoord));
        const tinygltf::Texture& t = model_.textures[std::size_t(info.index)];
        const std::string texture_place = pointer("textures", std::size_t(info.index));
        if (t.source < 0 || std::size_t(t.source) >= model_.images.size()) {
            fail(texture_place + "/source",
                 "expected an image index " + range_text(model_.images.size()) + ", got " + std::to_string(t.source));
        }
        TextureFilter filter = TextureFilter::trilinear;
        TextureWrap wrap_s = TextureWrap::repeat, wrap_t = TextureWrap::repeat;
        if (t.sampler >= 0) {
            if (std::size_t(t.sampler) >= model_.samplers.size()) {
                fail(texture_place + "/sampler", "expected a sampler index " + range_text(model_.samplers.size()) +
                                                     ", got " + std::to_string(t.sampler));
            }
            const tinygltf::Sampler& s = model_.samplers[std::size_t(t.sampler)];
            const std::string sampler_place = pointer("samplers", std::size_t(t.sampler));
            filter = sampler_filter(s, sampler_place);
            wrap_s = sampler_wrap(s.wrapS, sampler_place + "/wrapS");
            wrap_t = sampler_wrap(s.wrapT, sampler_place + "/wrapT");
        }
        auto& cached = textures_[{t.source, srgb, int(filter), int(wrap_s) * 4 + int(wrap_t)}];
        if (!cached)
            cached = std::make_shared<const Texture>(read_image(std::size_t(t.source), srgb, filter, wrap_s, wrap_t));
        return cached;
    }

    // minFilter decides: its mipmap forms are trilinear, LINEAR bilinear,
    // NEAREST nearest; without one, trilinear (what viewers use).
    TextureFilter sampler_filter(const tinygltf::Sampler& s, const std::string& place) const {
        switch (s.minFilter) {
            case -1:
            case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR:
            case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
            case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
            case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST: return TextureFilter::trilinear;
            case TINYGLTF_TEXTURE_FILTER_LINEAR: return TextureFilter::bilinear;
            case TINYGLTF_TEXTURE_FILTER_NEAREST: return TextureFilter::nearest;
            default:
                fail(place + "/minFilter", "expected 9728, 9729 or 9984 to 9987, got " + std::to_string(s.minFilter));
        }
    }

    TextureWrap sampler_wrap(int wrap, const std::string& place) const {
        switch (wrap) {
            case TINYGLTF_TEXTURE_WRAP_REPEAT: return TextureWrap::repeat;
            case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return TextureWrap::clamp;
            case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return TextureWrap::mirror;
            default: fail(place, "expected 33071, 33648 or 10497, got " + std::to_string(wrap));
        }
    }

    Texture read_image(std::size_t index, bool srgb, TextureFilter filter, TextureWrap wrap_s,
                       TextureWrap wrap_t) const {
        const tinygltf::Image& image = model_.images[index];
        const std::string place = pointer("images", index);
        if (image.bufferView >= 0) {
            // In range: check_json. The view inside its buffer: checked here.
            const tinygltf::BufferView& view = model_.bufferViews[std::size_t(image.bufferView)];
            const tinygltf::Buffer& buffer = model_.buffers[std::size_t(view.buffer)];
            if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset) {
                fail(pointer("bufferViews", std::size_t(image.bufferView)),
                     "expected byteOffset + byteLength within the buffer's " + std::to_string(buffer.data.size()) +
                         " bytes");
            }
            const std::string_view bytes(reinterpret_cast<const char*>(buffer.data.data()) + view.byteOffset,
                                         view.byteLength);
            return decode_texture(bytes, file_, place, srgb, filter, wrap_s, wrap_t);
        }
        const std::string& uri = index < image_uris_.size() ? image_uris_[index] : image.uri;
        if (uri.empty()) fail(place, "expected a uri or a bufferView");
        if (uri.rfind("data:", 0) == 0) {
            std::vector<unsigned char> decoded;
            std::string mime;
            if (!tinygltf::DecodeDataURI(&decoded, mime, uri, 0, false))
                fail(place + "/uri", "expected a base64 data URI of an image");
            return decode_texture({reinterpret_cast<const char*>(decoded.data()), decoded.size()}, file_, place, srgb,
                                  filter, wrap_s, wrap_t);
        }
        // An external image: relative to the glTF file, never outside by an
        // absolute path or a scheme.
        FileAccess access = access_;
        const std::string path = access.folder + uri;
        if (!access.allowed(path))
            fail(place + "/uri", access.refusal.empty() ? "expected a relative file URI" : access.refusal);
        std::string bytes;
        try {
            bytes = scene::read_text_file(path, access.max_bytes);
        } catch (const InputError& e) {
            fail(place + "/uri", "expected an image file " + path + ": " + e.message());
        }
        return decode_texture(bytes, path, "image", srgb, filter, wrap_s, wrap_t);
    }

    Model build() {
        walk_nodes();
        if (parts_.empty())
            fail("top level", "expected at least one triangle primitive in the scene's nodes, got none");
        Model model;
        model.parts = std::move(parts_);
        model.has_materials = !model_.materials.empty();
        return model;
    }

    std::string_view bytes_;
    std::string file_;
    std::filesystem::path folder_;
    LoadOptions options_;
    FileAccess access_;
    tinygltf::Model model_;
    std::size_t triangles_ = 0;
    std::vector<ModelPart> parts_;
    std::vector<std::string> image_uris_;  // images[i].uri as the file has it, or ""
    std::map<std::pair<int, std::size_t>, std::shared_ptr<const MeshView>> meshes_;
    std::map<int, SurfaceMaterial> materials_;
    std::map<std::tuple<int, bool, int, int>, std::shared_ptr<const Texture>> textures_;
};

}  // namespace

Model parse_gltf(std::string_view bytes, const std::filesystem::path& file, const LoadOptions& options) {
    return GltfReader(bytes, file, options).read();
}

Model load_gltf(const std::filesystem::path& file, const LoadOptions& options) {
    const std::uintmax_t max_bytes = options.max_file_bytes != 0 ? options.max_file_bytes : max_obj_file_bytes;
    const scene::FileBytes bytes(file, max_bytes);
    return parse_gltf(bytes.bytes(), file, options);
}

}  // namespace raster
