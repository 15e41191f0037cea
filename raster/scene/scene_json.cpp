// Scene files (docs/scene-format.md). The JSON is parsed by nlohmann::json and
// then checked field by field against the format, so that every refusal names
// the JSON path of the bad value and what was expected there (the format's
// "Errors" section). Unknown keys are refused at every level: a typo must not
// silently change the picture.
#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>

#include "raster/error.hpp"
#include "raster/limits.hpp"
#include "raster/mesh_io.hpp"
#include "scene/mesh_reading.hpp"
#include "scene/mtl.hpp"
#include "raster/scene.hpp"
#include "scene/text_file.hpp"
#include "scene/texture.hpp"

namespace raster {
namespace {

using nlohmann::json;

// `key` of the object at `parent` in JSON path syntax: `materials.clay`, or
// `materials["two words"]` for a key that is not a plain name (material
// names are the user's).
std::string member_path(const std::string& parent, const std::string& key) {
    const bool plain = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
    if (!plain) return parent + "[" + json(key).dump(-1, ' ', true) + "]";
    return parent.empty() ? key : parent + "." + key;
}

std::string element_path(const std::string& parent, std::size_t index) {
    return parent + "[" + std::to_string(index) + "]";
}

// A value as quoted after "got" in messages: scalars as the file spells them.
std::string describe(const json& value) {
    switch (value.type()) {
        case json::value_t::object: return "an object";
        case json::value_t::array: return "an array of " + std::to_string(value.size());
        default: {
            std::string text = value.dump(-1, ' ', true);
            if (text.size() > 40) text = text.substr(0, 37) + "...";
            return text;
        }
    }
}

std::string shortest(float value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

// A vector as read, for messages where its values are the point: "[0, 0, -2]".
std::string describe(const glm::vec3& v) {
    return "[" + shortest(v.x) + ", " + shortest(v.y) + ", " + shortest(v.z) + "]";
}

// The format versions this reader takes (docs/scene-format.md, "Versions").
constexpr int latest_format = 2;

// A key an object may hold and the first format version that has it. Every
// field that version 2 adds is listed with v2() where its object's keys are
// checked (check_keys), and every version 2 form of a version 1 field calls
// SceneReader::since() where it is read, so that a "format": 1 file using one
// is refused at its path by the same rule.
struct Key {
    constexpr Key(const char* key) : name(key) {}  // implicit: plain names are version 1 keys
    constexpr Key(std::string_view key, int version) : name(key), since(version) {}

    std::string_view name;
    int since = 1;
};

constexpr Key v2(std::string_view name) { return {name, 2}; }

// The names of the keys a file of format `format` may use, comma-separated.
std::string join(std::initializer_list<Key> keys, int format) {
    std::string text;
    for (const Key& key : keys) {
        if (key.since > format) continue;
        if (!text.empty()) text += ", ";
        text += key.name;
    }
    return text;
}

// Follows the parser through the document so that the JSON path of the value
// being read is known while parsing. It refuses duplicate keys (nlohmann::json
// would silently keep the last, and a scene must have one meaning) and places
// the one parser error that has no position, a number overflow.
class PathTracker {
public:
    explicit PathTracker(const std::string& file) : file_(file) {}

    bool operator()(json::parse_event_t event, const json& parsed) {
        switch (event) {
            case json::parse_event_t::object_start:
            case json::parse_event_t::array_start:
                // Every level keeps its path, so depth would cost quadratic
                // memory; no scene needs more than a few levels.
                if (frames_.size() == std::size_t(max_scene_json_depth)) {
                    throw InputError(file_, value_path(),
                                     "expected at most " + std::to_string(max_scene_json_depth) +
                                         " levels of nested arrays and objects, got more");
                }
                frames_.push_back({event == json::parse_event_t::array_start, 0, value_path(), {}, {}});
                break;
            case json::parse_event_t::object_end:
            case json::parse_event_t::array_end:
                frames_.pop_back();
                end_value();
                break;
            case json::parse_event_t::key: {
                Frame& frame = frames_.back();
                frame.key = parsed.get<std::string>();
                if (!frame.keys.insert(frame.key).second) {
                    throw InputError(file_, value_path(), "duplicate key; expected each key once per object");
                }
                break;
            }
            case json::parse_event_t::value: end_value(); break;
        }
        return true;
    }

    // The path of the value the parser is reading now ("" at the top level).
    std::string value_path() const {
        if (frames_.empty()) return "";
        const Frame& frame = frames_.back();
        return frame.array ? element_path(frame.path, frame.elements) : member_path(frame.path, frame.key);
    }

private:
    struct Frame {
        bool array;
        std::size_t elements;  // arrays: elements read so far
        std::string path;
        std::string key;  // objects: the key being read
        std::set<std::string> keys;
    };

    void end_value() {
        if (!frames_.empty() && frames_.back().array) ++frames_.back().elements;
    }

    const std::string& file_;
    std::vector<Frame> frames_;
};

// nlohmann's message without its "[json.exception...] parse error at ...: " prefix,
// which the error's place already says.
std::string parser_detail(const json::exception& e) {
    std::string_view text = e.what();
    if (const std::size_t bracket = text.find("] "); bracket != std::string_view::npos) text.remove_prefix(bracket + 2);
    if (text.starts_with("parse error")) {
        if (const std::size_t colon = text.find(": "); colon != std::string_view::npos) text.remove_prefix(colon + 2);
    }
    return std::string(text);
}

// nlohmann reports the 1-based index of the last byte it read.
std::string line_and_column(std::string_view text, std::size_t byte) {
    const std::size_t offset = std::min(byte > 0 ? byte - 1 : 0, text.size());
    const std::size_t line = 1 + std::size_t(std::count(text.begin(), text.begin() + std::ptrdiff_t(offset), '\n'));
    const std::size_t line_start = offset == 0 ? 0 : text.rfind('\n', offset - 1);
    const std::size_t column = line_start == std::string::npos || offset == 0 ? offset + 1 : offset - line_start;
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// A JSON value and its path in the document.
struct Node {
    const json* value;
    std::string path;

    const json& operator*() const { return *value; }
    const json* operator->() const { return value; }
};

class SceneReader {
public:
    SceneReader(const std::filesystem::path& file, const LoadOptions& options)
        : file_(file.string()), folder_(file.parent_path()), options_(options) {}

    Scene read(const json& document) {
        const Node root{&document, ""};
        expect_object(root, "a JSON object (a scene)");
        // The version comes first: it decides which keys are known, and a
        // file of a later version may have keys this reader does not know.
        const std::string versions = "1 or " + std::to_string(latest_format) + ", the format version";
        const Node format = required(root, "format", versions);
        if (!format->is_number_integer() || *format < 1 || *format > latest_format) {
            fail(format.path, "expected " + versions + ", got " + describe(*format));
        }
        format_ = format->get<int>();
        check_keys(root, {"format", "image", "camera", "render", "lights", "materials", "objects"});

        Scene scene;
        scene.image = read_image(required(root, "image", "an object with width and height"));
        scene.camera = read_camera(required(root, "camera", "an object with eye and target"));
        if (const auto render = member(root, "render")) {
            scene.render = read_render(*render);
            scene.samples = read_samples(*render);
        }
        if (const auto lights = member(root, "lights")) {
            expect_array(*lights, "an array of lights");
            for (std::size_t i = 0; i < lights->value->size(); ++i) {
                scene.lights.push_back(read_light(element(*lights, i)));
            }
        }
        if (const auto materials = member(root, "materials")) {
            expect_object(*materials, "an object mapping material names to materials");
            for (auto it = materials->value->begin(); it != materials->value->end(); ++it) {
                const Node material{&it.value(), member_path(materials->path, it.key())};
                scene.materials.emplace(it.key(), read_material(material));
            }
        }
        const Node objects = required(root, "objects", "a non-empty array of objects");
        expect_array(objects, "a non-empty array of objects");
        if (objects->empty()) fail(objects.path, "expected a non-empty array of objects, got an empty array");
        for (std::size_t i = 0; i < objects->size(); ++i) {
            scene.objects.push_back(read_object(element(objects, i), scene.materials));
        }
        return scene;
    }

private:
    [[noreturn]] void fail(const std::string& path, const std::string& message) const {
        throw InputError(file_, path.empty() ? "top level" : path, message);
    }

    std::optional<Node> member(const Node& object, const char* key) const {
        const auto it = object->find(key);
        if (it == object->end()) return std::nullopt;
        return Node{&*it, member_path(object.path, key)};
    }

    Node required(const Node& object, const char* key, const std::string& expected) const {
        if (auto node = member(object, key)) return *node;
        fail(member_path(object.path, key), "missing; expected " + expected);
    }

    Node element(const Node& array, std::size_t index) const {
        return Node{&(*array.value)[index], element_path(array.path, index)};
    }

    void expect_object(const Node& node, const std::string& expected) const {
        if (!node->is_object()) fail(node.path, "expected " + expected + ", got " + describe(*node));
    }

    void expect_array(const Node& node, const std::string& expected) const {
        if (!node->is_array()) fail(node.path, "expected " + expected + ", got " + describe(*node));
    }

    // Refuses `node`, a version `version` field or form of a value (`what`),
    // in a file of an earlier format.
    void since(int version, const Node& node, const std::string& what = "this field") const {
        if (format_ < version) {
            fail(node.path, "expected \"format\": " + std::to_string(version) + " for " + what +
                                " (the file has \"format\": " + std::to_string(format_) + ")");
        }
    }

    // `owner` qualifies the message where the allowed keys depend on a type.
    void check_keys(const Node& object, std::initializer_list<Key> allowed, const std::string& owner = "") const {
        for (auto it = object->begin(); it != object->end(); ++it) {
            const auto key = std::find_if(allowed.begin(), allowed.end(),
                                          [&](const Key& k) { return k.name == std::string_view(it.key()); });
            const Node value{&it.value(), member_path(object.path, it.key())};
            if (key == allowed.end()) {
                fail(value.path, "unknown key" + (owner.empty() ? "" : " for " + owner) +
                                     "; expected one of: " + join(allowed, format_));
            }
            since(key->since, value);
        }
    }

    // A number that fits a float and that `accept` takes.
    template <class Accept>
    float number(const Node& node, const std::string& expected, Accept accept) const {
        if (node->is_number()) {
            const float value = static_cast<float>(node->get<double>());
            if (!std::isfinite(value)) {
                fail(node.path, "expected " + expected + " within float range, got " + describe(*node));
            }
            if (accept(value)) return value;
        }
        fail(node.path, "expected " + expected + ", got " + describe(*node));
    }

    float number(const Node& node) const {
        return number(node, "a number", [](float) { return true; });
    }

    // 0 <= max; a JSON integer above INT64_MAX is only readable as unsigned.
    int integer(const Node& node, int min, int max) const {
        if (node->is_number_unsigned()) {
            const std::uint64_t value = node->get<std::uint64_t>();
            if (value <= std::uint64_t(max) && std::int64_t(value) >= min) return int(value);
        } else if (node->is_number_integer()) {
            const std::int64_t value = node->get<std::int64_t>();
            if (value >= min && value <= max) return int(value);
        }
        fail(node.path, "expected an integer from " + std::to_string(min) + " to " + std::to_string(max) + ", got " +
                            describe(*node));
    }

    bool boolean(const Node& node) const {
        if (!node->is_boolean()) fail(node.path, "expected true or false, got " + describe(*node));
        return node->get<bool>();
    }

    template <int N, class Accept>
    glm::vec<N, float> numbers(const Node& node, const std::string& element_expected, Accept accept) const {
        if (!node->is_array() || node->size() != N) {
            fail(node.path, "expected an array of " + std::to_string(N) + " numbers, got " + describe(*node));
        }
        glm::vec<N, float> v;
        for (int k = 0; k < N; ++k) v[k] = number(element(node, std::size_t(k)), element_expected, accept);
        return v;
    }

    glm::vec3 vec3(const Node& node) const {
        return numbers<3>(node, "a number", [](float) { return true; });
    }

    // Directions are normalized here, as the format says for lights; in
    // double, where the squared length of a tiny float vector cannot underflow.
    glm::vec3 direction(const Node& node) const {
        const glm::vec3 v = vec3(node);
        if (v == glm::vec3(0.0f)) fail(node.path, "expected a non-zero direction, got [0, 0, 0]");
        return glm::vec3(glm::normalize(glm::dvec3(v)));
    }

    template <class Enum>
    Enum choice(const Node& node, std::initializer_list<std::pair<std::string_view, Enum>> options) const {
        std::string names;
        for (const auto& [name, value] : options) {
            if (node->is_string() && node->get_ref<const std::string&>() == name) return value;
            names += (names.empty() ? "\"" : ", \"") + std::string(name) + "\"";
        }
        fail(node.path, "expected one of " + names + ", got " + describe(*node));
    }

    ImageSettings read_image(const Node& node) const {
        expect_object(node, "an object with width and height");
        check_keys(node, {"width", "height", "background"});
        ImageSettings image;
        const std::string side = "an integer from 1 to " + std::to_string(max_image_side);
        image.width = integer(required(node, "width", side), 1, max_image_side);
        image.height = integer(required(node, "height", side), 1, max_image_side);
        if (const auto background = member(node, "background")) {
            const Node& bg = *background;
            // RGBA is version 2's; its alpha is a coverage, so in [0, 1].
            if (bg->is_array() && bg->size() == 4) {
                since(2, bg, "an RGBA background");
                image.background = glm::vec3(numbers<4>(bg, "a number", [](float) { return true; }));
                image.background_alpha =
                    number(element(bg, 3), "a number from 0 to 1", [](float a) { return a >= 0.0f && a <= 1.0f; });
            } else if (format_ >= 2 && !(bg->is_array() && bg->size() == 3)) {
                fail(bg.path, "expected an array of 3 or 4 numbers (RGB or RGBA), got " + describe(*bg));
            } else {
                image.background = vec3(bg);
            }
        }
        return image;
    }

    Camera read_camera(const Node& node) const {
        expect_object(node, "an object with eye and target");
        check_keys(node, {"eye", "target", "up", "fov_y", "near", "far", v2("intrinsics"), v2("world_to_camera"),
                          v2("camera_to_world"), v2("convention")});
        Camera camera;
        if (const auto intrinsics = member(node, "intrinsics")) {
            read_intrinsics_camera(node, *intrinsics, camera);
        } else {
            read_look_at(node, camera);
        }
        const auto near_node = member(node, "near");
        if (near_node) camera.near_plane = number(*near_node, "a number > 0", [](float x) { return x > 0.0f; });
        const auto far_node = member(node, "far");
        if (far_node) camera.far_plane = number(*far_node);
        if (!(camera.far_plane > camera.near_plane)) {
            if (far_node) {
                fail(far_node->path,
                     "expected a number > near (" + shortest(camera.near_plane) + "), got " + describe(**far_node));
            }
            // Only a given near can exceed the default far (0.1 < 100).
            fail(near_node.value().path, "expected a number < far (" + shortest(camera.far_plane) +
                                             ", the default), got " + describe(**near_node));
        }
        return camera;
    }

    void read_look_at(const Node& node, Camera& camera) const {
        // The keys of the other form (version 2 only, as check_keys made sure).
        for (const char* key : {"world_to_camera", "camera_to_world", "convention"}) {
            if (const auto pose = member(node, key)) {
                fail(pose->path, "expected " + std::string(key) + " only with intrinsics, got it without");
            }
        }
        camera.eye = vec3(required(node, "eye", "a point: an array of 3 numbers"));
        const Node target = required(node, "target", "a point: an array of 3 numbers");
        camera.target = vec3(target);
        const auto up = member(node, "up");
        if (up) camera.up = vec3(*up);
        if (const auto fov = member(node, "fov_y")) {
            camera.fov_y_deg = number(*fov, "an angle in degrees greater than 0 and less than 180",
                                      [](float x) { return x > 0.0f && x < 180.0f; });
        }
        // Not in the format's list, but a look-at camera has no view matrix
        // without a view direction and an up vector apart from it.
        const glm::vec3 forward = camera.target - camera.eye;
        if (forward == glm::vec3(0.0f)) {
            fail(target.path, "expected a point different from eye, got " + describe(camera.target) + ", which is eye");
        }
        const std::string up_path = member_path(node.path, "up");
        if (camera.up == glm::vec3(0.0f)) fail(up_path, "expected a non-zero up direction, got " + describe(camera.up));
        if (glm::cross(forward, camera.up) == glm::vec3(0.0f)) {
            fail(up_path, "expected an up direction not parallel to target - eye = " + describe(forward) + ", got " +
                              (up ? describe(camera.up) : "the default " + describe(camera.up)));
        }
    }

    // The computer-vision form (docs/scene-format.md, "Camera intrinsics").
    void read_intrinsics_camera(const Node& node, const Node& intrinsics, Camera& camera) const {
        // The two forms are exclusive: a look-at key beside intrinsics would
        // be silently ignored.
        for (const char* key : {"eye", "target", "up", "fov_y"}) {
            if (const auto look_at = member(node, key)) {
                fail(look_at->path, "expected either eye, target, up and fov_y or intrinsics with a pose, not " +
                                        std::string(key) + " and intrinsics");
            }
        }
        expect_object(intrinsics, "an object with fx, fy, cx and cy");
        check_keys(intrinsics, {"fx", "fy", "cx", "cy", "skew"});
        Intrinsics k;
        const auto focal = [&](const char* key) {
            return number(required(intrinsics, key, "a focal length in pixels > 0"), "a focal length in pixels > 0",
                          [](float x) { return x > 0.0f; });
        };
        k.fx = focal("fx");
        k.fy = focal("fy");
        k.cx = number(required(intrinsics, "cx", "a number: the principal point's x in OpenCV pixels"));
        k.cy = number(required(intrinsics, "cy", "a number: the principal point's y in OpenCV pixels"));
        if (const auto skew = member(intrinsics, "skew")) k.skew = number(*skew);
        camera.intrinsics = k;

        bool opengl = false;
        if (const auto convention = member(node, "convention")) {
            opengl = choice<bool>(*convention, {{"opencv", false}, {"opengl", true}});
        }
        const auto world_to_camera = member(node, "world_to_camera");
        const auto camera_to_world = member(node, "camera_to_world");
        if (world_to_camera && camera_to_world) {
            fail(camera_to_world->path, "expected exactly one of world_to_camera and camera_to_world, got both");
        }
        if (!world_to_camera && !camera_to_world) {
            fail(member_path(node.path, "world_to_camera"),
                 "missing; expected world_to_camera or camera_to_world (a rigid 4x4 matrix, rows first) with "
                 "intrinsics");
        }
        glm::mat4 pose = rigid_transform(world_to_camera ? *world_to_camera : *camera_to_world);
        // Both conventions meet in world-to-camera form: an OpenGL
        // camera-to-world pose is inverted first, then its rows flipped.
        if (camera_to_world) pose = glm::mat4(glm::inverse(glm::dmat4(pose)));
        camera.extrinsics = opengl ? opengl_to_opencv(pose) : pose;
    }

    // A 4x4 matrix written rows first whose 3x3 part is a rotation within
    // 1e-4 (the format's tolerance: |R R^T - I| per entry, and det R > 0) and
    // whose last row is [0, 0, 0, 1] within as much, then taken as exactly that.
    glm::mat4 rigid_transform(const Node& node) const {
        const std::string expected = "a rigid 4x4 matrix: an array of 4 rows of 4 numbers";
        if (!node->is_array() || node->size() != 4)
            fail(node.path, "expected " + expected + ", got " + describe(*node));
        glm::mat4 m;
        for (int row = 0; row < 4; ++row) {
            const glm::vec4 r = numbers<4>(element(node, std::size_t(row)), "a number", [](float) { return true; });
            for (int column = 0; column < 4; ++column) m[column][row] = r[column];  // glm: m[column][row]
        }
        constexpr double tolerance = 1e-4;
        const glm::dvec4 last(m[0][3], m[1][3], m[2][3], m[3][3]);
        if (glm::length(last - glm::dvec4(0, 0, 0, 1)) > tolerance) {
            fail(element_path(node.path, 3),
                 "expected [0, 0, 0, 1], the last row of a rigid transform, got " + describe((*node)[3]));
        }
        m[0][3] = m[1][3] = m[2][3] = 0.0f;
        m[3][3] = 1.0f;
        const glm::dmat3 r(m);
        const glm::dmat3 off = r * glm::transpose(r) - glm::dmat3(1.0);
        double worst = 0.0;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(off[i][j]));
        }
        if (worst > tolerance || !(glm::determinant(r) > 0.0)) {
            fail(node.path,
                 "expected a rigid transform, whose 3x3 part is a rotation (R R^T = I within 1e-4, det R = "
                 "1), got one with " +
                     (glm::determinant(r) > 0.0 ? "R R^T off I by up to " + shortest(float(worst))
                                                : "det R = " + shortest(float(glm::determinant(r)))));
        }
        return m;
    }

    RenderOptions read_render(const Node& node) const {
        expect_object(node, "an object of render options");
        check_keys(node, {"shading", "reflection", "two_sided", "cull", "srgb", v2("samples")});
        RenderOptions options;
        if (const auto shading = member(node, "shading")) {
            options.shading = choice<Shading>(
                *shading, {{"flat", Shading::flat}, {"gouraud", Shading::gouraud}, {"phong", Shading::phong}});
        }
        if (const auto reflection = member(node, "reflection")) {
            options.reflection = choice<Reflection>(*reflection, {{"phong", Reflection::phong},
                                                                  {"blinn-phong", Reflection::blinn_phong},
                                                                  {"lambert", Reflection::lambert}});
        }
        if (const auto two_sided = member(node, "two_sided")) options.two_sided = boolean(*two_sided);
        if (const auto cull = member(node, "cull")) {
            options.cull = choice<Cull>(*cull, {{"back", Cull::back}, {"front", Cull::front}, {"none", Cull::none}});
        }
        if (const auto srgb = member(node, "srgb")) options.srgb = boolean(*srgb);
        return options;
    }

    // render.samples: read apart from the frame's options, since it sizes
    // the renderer (RendererConfig::samples).
    int read_samples(const Node& render) const {
        const auto samples = member(render, "samples");
        if (!samples) return 1;
        const Node& n = *samples;
        if (n->is_number_integer() && !(n->is_number_unsigned() && n->get<std::uint64_t>() > max_samples)) {
            const std::int64_t count = n->get<std::int64_t>();
            if (count > 0 && count <= max_samples && valid_sample_count(int(count))) return int(count);
        }
        fail(n.path, "expected 1, 2, 4, 8 or 16 samples per pixel, got " + describe(*n));
    }

    Light read_light(const Node& node) const {
        expect_object(node, "a light object with a type");
        Light light;
        light.type =
            choice<LightType>(required(node, "type", "one of \"ambient\", \"directional\", \"point\", \"spot\""),
                              {{"ambient", LightType::ambient},
                               {"directional", LightType::directional},
                               {"point", LightType::point},
                               {"spot", LightType::spot}});
        switch (light.type) {
            case LightType::ambient:
                check_keys(node, {"type", "color"}, "an ambient light");
                // The format gives no default for an ambient light's color.
                light.ambient = vec3(required(node, "color", "an RGB color: an array of 3 numbers"));
                return light;
            case LightType::directional:
                check_keys(node, {"type", "direction", "color", "diffuse", "specular", "ambient", v2("shadow")},
                           "a directional light");
                light.direction = direction(required(node, "direction", "a direction: an array of 3 numbers"));
                break;
            case LightType::point:
                check_keys(node, {"type", "position", "attenuation", "color", "diffuse", "specular", "ambient"},
                           "a point light");
                break;
            case LightType::spot:
                check_keys(node,
                           {"type", "position", "direction", "cutoff", "exponent", "attenuation", "color", "diffuse",
                            "specular", "ambient", v2("shadow")},
                           "a spot light");
                break;
        }
        if (light.type == LightType::point || light.type == LightType::spot) {
            light.position = vec3(required(node, "position", "a point: an array of 3 numbers"));
            // A spot is "a point light with" a cone, so it is attenuated too.
            if (const auto attenuation = member(node, "attenuation")) {
                light.attenuation = numbers<3>(*attenuation, "a number >= 0", [](float x) { return x >= 0.0f; });
                if (light.attenuation == glm::vec3(0.0f)) {
                    fail(attenuation->path, "expected [a, b, c] not all 0, got [0, 0, 0]");
                }
            }
        }
        if (light.type == LightType::spot) {
            light.direction = direction(required(node, "direction", "a direction: an array of 3 numbers"));
            // No defaults in the format; these are OpenGL's (GL_SPOT_CUTOFF
            // 180, GL_SPOT_EXPONENT 0), which make the spot a point light.
            if (const auto cutoff = member(node, "cutoff")) {
                light.cutoff_deg = number(*cutoff, "an angle in degrees from 0 to 180",
                                          [](float x) { return x >= 0.0f && x <= 180.0f; });
            }
            if (const auto exponent = member(node, "exponent")) {
                light.exponent = number(*exponent, "a number >= 0", [](float x) { return x >= 0.0f; });
            }
        }
        read_light_colors(node, light);
        if (const auto shadow = member(node, "shadow")) light.shadow = read_shadow(*shadow);
        return light;
    }

    // `true`, `false`, or an object of the settings that differ from the defaults.
    ShadowMapping read_shadow(const Node& node) const {
        ShadowMapping shadow;
        if (node->is_boolean()) {
            shadow.enabled = node->get<bool>();
            return shadow;
        }
        if (!node->is_object())
            fail(node.path, "expected true, false or an object of resolution, bias and pcf, got " + describe(*node));
        check_keys(node, {"resolution", "bias", "pcf"}, "a shadow");
        shadow.enabled = true;
        if (const auto resolution = member(node, "resolution"))
            shadow.resolution = integer(*resolution, 1, max_shadow_resolution);
        if (const auto bias = member(node, "bias"))
            shadow.bias = number(*bias, "a number >= 0", [](float x) { return x >= 0.0f; });
        if (const auto pcf = member(node, "pcf")) {
            shadow.pcf = integer(*pcf, 1, 5);
            if (shadow.pcf % 2 == 0) fail(pcf->path, "expected 1, 3 or 5, got " + std::to_string(shadow.pcf));
        }
        return shadow;
    }

    // `color` sets diffuse and specular; giving it with either of them would
    // leave two meanings, so that is refused.
    void read_light_colors(const Node& node, Light& light) const {
        const auto color = member(node, "color");
        const auto diffuse = member(node, "diffuse");
        const auto specular = member(node, "specular");
        if (color) {
            if (diffuse || specular) {
                fail((diffuse ? diffuse : specular)->path,
                     "expected either color or both diffuse and specular, not color and " +
                         std::string(diffuse ? "diffuse" : "specular"));
            }
            light.diffuse = light.specular = vec3(*color);
        } else if (diffuse && specular) {
            light.diffuse = vec3(*diffuse);
            light.specular = vec3(*specular);
        } else if (diffuse || specular) {
            fail(member_path(node.path, diffuse ? "specular" : "diffuse"),
                 std::string("missing; expected ") + (diffuse ? "specular" : "diffuse") + " with " +
                     (diffuse ? "diffuse" : "specular") + " (or color for both)");
        } else {
            fail(member_path(node.path, "color"),
                 "missing; expected color (an array of 3 numbers), or both diffuse and specular");
        }
        if (const auto ambient = member(node, "ambient")) light.ambient = vec3(*ambient);
    }

    SurfaceMaterial read_material(const Node& node) {
        expect_object(node, "a material object");
        check_keys(node, {"ambient", "diffuse", "specular", "shininess", "emission", v2("diffuse_map"),
                          v2("specular_map"), v2("emission_map"), v2("alpha"), v2("alpha_mode"), v2("alpha_cutoff")});
        SurfaceMaterial surface;
        Material& material = surface.shading;
        if (const auto ambient = member(node, "ambient")) material.ambient = vec3(*ambient);
        if (const auto diffuse = member(node, "diffuse")) material.diffuse = vec3(*diffuse);
        if (const auto specular = member(node, "specular")) material.specular = vec3(*specular);
        if (const auto shininess = member(node, "shininess")) {
            material.shininess = number(*shininess, "a number >= 0", [](float x) { return x >= 0.0f; });
        }
        const auto emission = member(node, "emission");
        if (emission) material.emission = vec3(*emission);
        if (const auto map = member(node, "diffuse_map")) surface.diffuse_map = read_map(*map, true);
        if (const auto map = member(node, "specular_map")) surface.specular_map = read_map(*map, false);
        if (const auto map = member(node, "emission_map")) {
            surface.emission_map = read_map(*map, true);
            // The map multiplies emission, which defaults to white for it.
            if (!emission) material.emission = glm::vec3(1.0f);
        }
        if (const auto alpha = member(node, "alpha")) {
            surface.alpha = number(*alpha, "a number from 0 to 1", [](float x) { return x >= 0.0f && x <= 1.0f; });
        }
        if (const auto mode = member(node, "alpha_mode")) {
            surface.alpha_mode = choice<AlphaMode>(
                *mode, {{"opaque", AlphaMode::opaque}, {"mask", AlphaMode::mask}, {"blend", AlphaMode::blend}});
        }
        if (const auto cutoff = member(node, "alpha_cutoff")) {
            surface.alpha_cutoff = number(*cutoff, "a number >= 0", [](float x) { return x >= 0.0f; });
        }
        return surface;
    }

    // A material's map: a path (relative to the scene file) or
    // {file, filter, wrap, srgb}; one file read and decoded once per
    // sampling state however many materials name it.
    std::shared_ptr<const Texture> read_map(const Node& node, bool srgb) {
        TextureFilter filter = TextureFilter::trilinear;
        TextureWrap wrap = TextureWrap::repeat;
        Node file = node;
        if (node->is_object()) {
            check_keys(node, {"file", "filter", "wrap", "srgb"});
            file = required(node, "file", "a texture file path");
            if (const auto f = member(node, "filter")) {
                filter = choice<TextureFilter>(*f, {{"nearest", TextureFilter::nearest},
                                                    {"bilinear", TextureFilter::bilinear},
                                                    {"trilinear", TextureFilter::trilinear}});
            }
            if (const auto w = member(node, "wrap")) {
                wrap = choice<TextureWrap>(
                    *w,
                    {{"repeat", TextureWrap::repeat}, {"clamp", TextureWrap::clamp}, {"mirror", TextureWrap::mirror}});
            }
            if (const auto e = member(node, "srgb")) srgb = boolean(*e);
        }
        if (!file->is_string() || file->get_ref<const std::string&>().empty())
            fail(file.path, "expected a texture file path (or {file, filter, wrap, srgb}), got " + describe(*file));
        const std::filesystem::path path = (folder_ / file->get_ref<const std::string&>()).lexically_normal();
        auto& cached = textures_[{path.string(), int(filter), int(wrap), srgb}];
        if (!cached) {
            try {
                const std::string bytes = scene::read_text_file(
                    path, options_.max_file_bytes != 0 ? options_.max_file_bytes : max_obj_file_bytes);
                cached = std::make_shared<const Texture>(
                    decode_texture(bytes, path.string(), "image", srgb, filter, wrap, wrap));
            } catch (const InputError& e) {
                fail(file.path, "expected a readable PNG or JPEG texture file, but " + e.file() + " (" + e.place() +
                                    "): " + e.message());
            }
        }
        return cached;
    }

    SceneObject read_object(const Node& node, const std::map<std::string, SurfaceMaterial>& materials) {
        expect_object(node, "an object with mesh and material");
        check_keys(node, {"mesh", "material", "transform"});
        SceneObject object;
        // Checked before the mesh, which may be a slow file to read. From
        // version 2 a mesh file may bring its own materials, and one without
        // any (PLY, STL) gets the default material.
        const auto mesh_key = node->find("mesh");
        const bool mesh_file = format_ >= 2 && mesh_key != node->end() && mesh_key->is_string();
        if (!mesh_file || node->contains("material")) {
            const Node material = required(node, "material", "the name of a material");
            const auto it = material->is_string() ? materials.find(material->get<std::string>()) : materials.end();
            if (it == materials.end()) {
                std::string names;
                for (const auto& entry : materials) names += (names.empty() ? "" : ", ") + json(entry.first).dump();
                fail(material.path, "expected the name of a material in materials (" +
                                        (names.empty() ? std::string("none is defined") : names) + "), got " +
                                        describe(*material));
            }
            object.material_name = it->first;
        }
        if (const auto transform = member(node, "transform")) object.model = read_transform(*transform);
        const Node mesh = required(node, "mesh", "an OBJ file path or a primitive object");
        const std::shared_ptr<const Model> model = read_mesh(mesh, object.material_name.empty());
        object.parts = model->parts;
        // The scene's material overrides every material the file brings.
        if (!object.material_name.empty()) {
            for (ModelPart& part : object.parts) part.material = materials.at(object.material_name);
        }
        count_triangles(mesh, model->triangle_count());
        return object;
    }

    // The scene's triangle budget (scene.hpp). Primitives are counted before
    // they are built, OBJ meshes (limited on their own) once read.
    void check_triangle_budget(const std::string& path, std::size_t triangles) const {
        if (triangles > options_.max_triangles - std::min(triangles_, options_.max_triangles)) {
            fail(path, "expected at most " + std::to_string(options_.max_triangles) +
                           " triangles in all objects, got " + std::to_string(triangles) + " in this mesh on top of " +
                           std::to_string(triangles_) + " in the objects before it");
        }
    }

    void count_triangles(const Node& mesh, std::size_t triangles) {
        check_triangle_budget(mesh.path, triangles);
        triangles_ += triangles;
    }

    glm::mat4 read_transform(const Node& node) const {
        expect_object(node, "an object with scale, rotate and translate");
        check_keys(node, {"scale", "rotate", "translate"});
        Transform transform;
        if (const auto scale = member(node, "scale")) {
            // The normals' inverse transpose does not exist for a zero scale.
            transform.scale = numbers<3>(*scale, "a non-zero number", [](float x) { return x != 0.0f; });
        }
        if (const auto rotate = member(node, "rotate")) {
            const glm::vec4 r = numbers<4>(*rotate, "a number", [](float) { return true; });
            transform.rotate_axis = glm::vec3(r);
            transform.rotate_deg = r.w;
            if (transform.rotate_axis == glm::vec3(0.0f) && transform.rotate_deg != 0.0f) {
                fail(rotate->path,
                     "expected a non-zero axis in [x, y, z, angle] (or an angle of 0), got " + describe(**rotate));
            }
        }
        if (const auto translate = member(node, "translate")) transform.translate = vec3(*translate);
        return transform.matrix();
    }

    // `own_materials`: the file's materials are used (no scene material
    // overrides them), so they are read too.
    std::shared_ptr<const Model> read_mesh(const Node& node, bool own_materials) {
        if (node->is_string()) {
            const std::string& name = node->get_ref<const std::string&>();
            if (name.empty()) fail(node.path, "expected an OBJ file path or a primitive object, got \"\"");
            // Relative to the scene file's folder; one file is read once
            // however many objects use it.
            const std::filesystem::path path = (folder_ / name).lexically_normal();
            if (mesh_file_kind(path) != MeshFileKind::obj) since(2, node, "a PLY, STL or glTF mesh file");
            const auto key = std::make_pair(path, own_materials);
            if (const auto it = meshes_.find(key); it != meshes_.end()) return it->second;
            auto model = std::make_shared<const Model>(read_mesh_file(node, path, own_materials));
            meshes_.emplace(key, model);
            return model;
        }
        expect_object(node, "an OBJ file path or a primitive object");
        check_keys(node, {"sphere", "plane", "cube", "torus"}, "a primitive");
        if (node->size() != 1) {
            fail(node.path, "expected exactly one of sphere, plane, cube, torus, got " +
                                (node->empty() ? std::string("none") : std::to_string(node->size())));
        }
        const auto primitive = node->begin();
        return std::make_shared<const Model>(scene::one_part(
            read_primitive(Node{&primitive.value(), member_path(node.path, primitive.key())}, primitive.key())));
    }

    // Every mesh file error is reported at the object that names it, as the
    // contract asks (version 2, "Mesh files and their materials"): a file that
    // cannot be read at all with the path it resolved to, a malformed one with
    // its own file and place after the object's.
    // Format 1 reads geometry only. In format 2 an object whose scene
    // material overrides the file's keeps the file's texture coordinates and
    // vertex colors, which that material's maps read (an OBJ's mtllib is
    // then not read; a glTF's parts are merged).
    Model read_mesh_file(const Node& node, const std::filesystem::path& path, bool own_materials) const {
        try {
            if (format_ < 2) return scene::one_part(load_mesh_file(path, options_));
            if (own_materials) return load_model(path, options_);
            if (mesh_file_kind(path) == MeshFileKind::obj) return scene::load_obj_model(path, options_, false);
            return scene::one_part(load_mesh_file(path, options_));
        } catch (const InputError& e) {
            if (e.place() != "open" || e.file() != path.string()) throw InputError(e, file_ + ": " + node.path);
            std::error_code error;
            const std::filesystem::path resolved = std::filesystem::absolute(path, error);
            fail(node.path, "mesh file " + (error ? path : resolved).string() + ": " + e.message());
        }
    }

    // Types are checked here; ranges are make_*'s, reported at the parameter's path.
    Mesh read_primitive(const Node& node, const std::string& kind) const {
        expect_object(node, "an object of " + kind + " parameters");
        const auto size = [&](const char* key) {
            const Node value = required(node, key, "a number > 0");
            if (!value->is_number()) fail(value.path, "expected a number > 0, got " + describe(*value));
            return static_cast<float>(value->get<double>());  // overflow gives inf, which make_* refuses
        };
        const auto count = [&](const char* key) {
            const Node value = required(node, key, "an integer");
            if (!value->is_number_integer()) fail(value.path, "expected an integer, got " + describe(*value));
            // Clamped values out of int's range stay out of make_*'s range.
            if (value->is_number_unsigned()) return int(std::min<std::uint64_t>(value->get<std::uint64_t>(), INT_MAX));
            return int(std::clamp<std::int64_t>(value->get<std::int64_t>(), INT_MIN, INT_MAX));
        };
        // 2 a b triangles (docs/scene-format.md), within the budget before
        // anything is allocated; counts out of range are make_*'s to refuse.
        const auto grid_fits = [&](int a, int b) {
            if (a < 1 || b < 1 || a > max_segments || b > max_segments) return;
            check_triangle_budget(node.path, 2 * std::size_t(a) * std::size_t(b));
        };
        try {
            if (kind == "sphere") {
                check_keys(node, {"radius", "stacks", "slices"}, "a sphere");
                const float radius = size("radius");
                const int stacks = count("stacks");
                const int slices = count("slices");
                grid_fits(stacks, slices);
                return make_sphere(radius, stacks, slices);
            }
            if (kind == "plane") {
                check_keys(node, {"size", "divisions"}, "a plane");
                const float edge = size("size");
                const int divisions = count("divisions");
                grid_fits(divisions, divisions);
                return make_plane(edge, divisions);
            }
            if (kind == "cube") {
                check_keys(node, {"size"}, "a cube");
                return make_cube(size("size"));
            }
            check_keys(node, {"major", "minor", "rings", "sides"}, "a torus");
            const float major = size("major");
            const float minor = size("minor");
            const int rings = count("rings");
            const int sides = count("sides");
            grid_fits(rings, sides);
            return make_torus(major, minor, rings, sides);
        } catch (const PrimitiveArgumentError& e) {
            // make_* names its parameters as the format does.
            const Node value = member(node, e.parameter().c_str()).value();
            fail(value.path, e.expected() + ", got " + describe(*value));
        }
    }

    std::string file_;
    std::filesystem::path folder_;
    // read_map's textures by file and sampling state.
    std::map<std::tuple<std::string, int, int, bool>, std::shared_ptr<const Texture>> textures_;
    LoadOptions options_;
    int format_ = latest_format;  // the file's "format", once read
    std::map<std::pair<std::filesystem::path, bool>, std::shared_ptr<const Model>> meshes_;
    std::size_t triangles_ = 0;  // in the objects read so far
};

}  // namespace

Scene parse_scene(std::string_view json_text, const std::filesystem::path& file, const LoadOptions& options) {
    const std::string file_name = file.string();
    PathTracker tracker(file_name);
    json document;
    try {
        document =
            json::parse(json_text.begin(), json_text.end(),
                        [&tracker](int, json::parse_event_t event, json& parsed) { return tracker(event, parsed); });
    } catch (const json::parse_error& e) {
        throw InputError(file_name, line_and_column(json_text, e.byte), "expected valid JSON: " + parser_detail(e));
    } catch (const json::out_of_range& e) {
        const std::string path = tracker.value_path();
        throw InputError(file_name, path.empty() ? "top level" : path,
                         "expected a number within range: " + parser_detail(e));
    }
    return SceneReader(file, options).read(document);
}

Scene load_scene(const std::filesystem::path& file, const LoadOptions& options) {
    const std::uintmax_t max_bytes = options.max_file_bytes != 0 ? options.max_file_bytes : max_scene_file_bytes;
    return parse_scene(scene::read_text_file(file, max_bytes), file, options);
}

}  // namespace raster
