// The encoders of the extra outputs (raster/buffer_io.hpp, docs/outputs.md),
// each read back: .npy by a reader written here from the format's
// description and, when Debian's python3-numpy is installed, by numpy.load
// itself; OpenEXR by tinyexr's reader and, when Debian's openexr tools are
// installed, decoded by OpenEXR itself (exrmaketiled); the camera JSON by
// back-projecting a pixel with it.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <glm/matrix.hpp>
#include <nlohmann/json.hpp>
#include <stb/stb_image.h>
#include <tinyexr.h>

#include "raster/buffer_io.hpp"
#include "raster/error.hpp"
#include "raster/mesh_io.hpp"
#include "raster/renderer.hpp"

namespace fs = std::filesystem;
using raster::BufferView;

namespace {

constexpr float inf = std::numeric_limits<float>::infinity();

template <class T>
std::string npy_bytes(const std::vector<T>& values, int width, int height, int channels) {
    std::ostringstream out;
    raster::encode_npy(out, BufferView<T>{values, width, height, channels});
    return out.str();
}

// A .npy file taken apart as the format says: magic, version 1.0, header
// length, the header dict, the data.
struct Npy {
    std::string header;
    std::string data;
};

Npy parse_npy(const std::string& bytes) {
    REQUIRE(bytes.size() >= 10);
    CHECK(bytes.compare(0, 6, "\x93NUMPY") == 0);
    CHECK(bytes[6] == 1);
    CHECK(bytes[7] == 0);
    const std::size_t length = std::uint8_t(bytes[8]) | std::size_t(std::uint8_t(bytes[9])) << 8;
    REQUIRE(10 + length <= bytes.size());
    CHECK((10 + length) % 64 == 0);  // numpy aligns the data to 64 bytes
    Npy npy{bytes.substr(10, length), bytes.substr(10 + length)};
    CHECK(npy.header.back() == '\n');
    return npy;
}

// A temporary folder, removed afterwards.
struct Folder {
    fs::path path = fs::temp_directory_path() / ("raster-buffer-io-" + std::to_string(::getpid()));
    Folder() { fs::create_directories(path); }
    ~Folder() { fs::remove_all(path); }
};

void write_file(const fs::path& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

bool has_numpy() {
    return fs::exists("/usr/bin/python3") && std::system("/usr/bin/python3 -c 'import numpy' > /dev/null 2>&1") == 0;
}

// docs/api.md's back-projection, verbatim.
std::vector<glm::vec3> back_project(const raster::BufferView<float>& depth, const raster::Camera& camera) {
    const raster::Intrinsics k = camera.intrinsics_for(depth.width, depth.height);
    const glm::dmat4 camera_to_world(camera.camera_to_world());
    std::vector<glm::vec3> points;
    for (int v = 0; v < depth.height; ++v) {
        for (int u = 0; u < depth.width; ++u) {
            const double z = depth.values[std::size_t(v) * std::size_t(depth.width) + std::size_t(u)];
            if (std::isinf(z)) continue;  // the background
            const double y = (v - k.cy) * z / k.fy;
            const double x = ((u - k.cx) * z - k.skew * y) / k.fx;
            points.push_back(glm::vec3(camera_to_world * glm::dvec4(x, y, z, 1.0)));
        }
    }
    return points;
}

}  // namespace

// The plane y = 0 seen by a skewed, off-center camera; each pixel's depth
// is where its ray (through the pixel center: OpenCV's (u, v)) meets the
// plane, or +inf where it does not.
struct PlaneView {
    static constexpr int width = 80, height = 60;
    raster::Camera camera;
    std::vector<float> depth;
    std::vector<glm::dvec3> hits;  // where each pixel's ray meets the plane (meaningless where depth is inf)
    int surface = 0;
};

PlaneView plane_view() {
    const raster::Intrinsics k{.fx = 120.0f, .fy = 110.0f, .cx = 41.25f, .cy = 20.5f, .skew = 4.0f};
    raster::Camera look{.eye = {0.5f, 2.0f, 3.0f}, .target = {0.0f, 0.0f, -0.5f}};
    PlaneView view;
    view.camera = {.near_plane = 0.5f, .far_plane = 200.0f, .intrinsics = k, .extrinsics = look.world_to_camera()};
    const glm::dmat4 c2w(view.camera.camera_to_world());
    for (int v = 0; v < view.height; ++v) {
        for (int u = 0; u < view.width; ++u) {
            const double y = (v - k.cy) / k.fy;  // the ray's direction at Z = 1
            const glm::dvec3 d(((u - k.cx) - k.skew * y) / k.fx, y, 1.0);
            const glm::dvec3 origin(c2w[3]), world_d = glm::dmat3(c2w) * d;
            const double z = -origin.y / world_d.y;  // Z along the ray, since d.z = 1
            view.depth.push_back(z > 0 ? float(z) : inf);
            view.hits.push_back(origin + z * world_d);
            view.surface += z > 0;
        }
    }
    return view;
}

TEST_CASE("docs/api.md's back-projection puts an analytic depth map's pixels on its plane") {
    const PlaneView view = plane_view();
    const int width = view.width, height = view.height, surface = view.surface;
    const raster::Camera& camera = view.camera;
    const std::vector<float>& depth = view.depth;
    const std::vector<glm::vec3> points = back_project(BufferView<float>{depth, width, height, 1}, camera);
    REQUIRE(points.size() == std::size_t(surface));
    CHECK(surface > width * height / 4);
    float worst = 0.0f;
    for (const glm::vec3& p : points) worst = std::max(worst, std::abs(p.y) / std::max(1.0f, glm::length(p)));
    MESSAGE("largest distance from the plane, relative: " << worst);
    CHECK(worst < 1e-5f);
}

TEST_CASE("camera_depth: a rendered plane's depth map is the analytic one, +inf where nothing was drawn") {
    // The plane of the test above, drawn as a 4 x 4 square about the origin:
    // pixels whose ray meets the plane inside it (by more than a pixel's
    // footprint) have the analytic depth, those outside it +inf.
    const PlaneView view = plane_view();
    raster::Renderer renderer(view.width, view.height, {.threads = 1});
    renderer.begin_frame({.camera = view.camera, .lights = {}});
    const raster::Mesh plane = raster::make_plane(4.0f, 4);
    renderer.draw(plane, {}, glm::mat4(1.0f));
    renderer.end_frame();
    const std::vector<float> depth = raster::camera_depth(renderer.framebuffer(), view.camera);
    REQUIRE(depth.size() == view.depth.size());
    int inside = 0, outside = 0;
    double worst = 0.0;
    for (std::size_t i = 0; i < depth.size(); ++i) {
        const double edge = std::max(std::abs(view.hits[i].x), std::abs(view.hits[i].z));
        if (std::isinf(view.depth[i]) || edge > 2.1) {
            CHECK(std::isinf(depth[i]));
            ++outside;
        } else if (edge < 1.9) {
            REQUIRE(std::isfinite(depth[i]));
            worst = std::max(worst, std::abs(double(depth[i]) - view.depth[i]) / view.depth[i]);
            ++inside;
        }
    }
    MESSAGE("largest relative depth error: " << worst << " over " << inside << " pixels; " << outside
                                             << " pixels of background");
    CHECK(inside > 500);
    CHECK(outside > 200);
    // As precise as the z-buffer (buffer_io.hpp): 3.4e-5 here, the float
    // window depth's interpolation error magnified by dZ/dd.
    CHECK(worst < 1e-4);
}

TEST_CASE("encode_png16, depth_to_png16: 16-bit values stb_image reads back; depth in units of 1/scale") {
    // Every 16-bit value once, at a width that makes rows differ (the Up filter's bytes borrow).
    std::vector<std::uint16_t> values(65536);
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = std::uint16_t(i * 40503u);  // a permutation
    std::ostringstream out;
    raster::encode_png16(out, BufferView<std::uint16_t>{values, 256, 256, 1});
    const std::string bytes = out.str();
    int w = 0, h = 0, channels = 0;
    stbi_us* png = stbi_load_16_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()), int(bytes.size()), &w, &h,
                                            &channels, 0);
    REQUIRE(png != nullptr);
    CHECK((w == 256 && h == 256 && channels == 1));
    CHECK(std::vector<std::uint16_t>(png, png + values.size()) == values);
    stbi_image_free(png);
    std::ostringstream refused;
    CHECK_THROWS_WITH_AS(raster::encode_png16(refused, BufferView<std::uint16_t>{values, 256, 128, 2}),
                         doctest::Contains("expected one channel"), raster::Error);

    const std::vector<float> depth = {0.0004f, 0.0006f, 1.2344f, 65.535f, 65.536f, inf, -1.0f};
    CHECK(raster::depth_to_png16(depth, 1000.0f) == std::vector<std::uint16_t>{0, 1, 1234, 65535, 0, 0, 0});
    CHECK_THROWS_AS(raster::depth_to_png16(depth, 0.0f), raster::Error);
    CHECK_THROWS_AS(raster::depth_to_png16(depth, inf), raster::Error);
}

TEST_CASE("write_depth, write_camera_json: whole files at the path, in the format the name says") {
    Folder folder;
    const std::vector<float> depth = {1.0f, 2.5f, inf, 4.0f, 5.0f, 6.0f};
    raster::write_depth(folder.path / "d.npy", BufferView<float>{depth, 3, 2, 1});
    std::ifstream in(folder.path / "d.npy", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(bytes == npy_bytes(depth, 3, 2, 1));
    raster::write_depth(folder.path / "d.EXR", BufferView<float>{depth, 3, 2, 1});
    CHECK(fs::file_size(folder.path / "d.EXR") > 0);
    CHECK_THROWS_WITH_AS(raster::write_depth(folder.path / "d.tif", BufferView<float>{depth, 3, 2, 1}),
                         doctest::Contains("cannot write depth: expected a name ending in .npy, .exr or .png"),
                         raster::Error);
    raster::write_depth(folder.path / "d.png", BufferView<float>{depth, 3, 2, 1}, 100.0f);
    int w = 0, h = 0, channels = 0;
    stbi_us* png = stbi_load_16((folder.path / "d.png").c_str(), &w, &h, &channels, 0);
    REQUIRE(png != nullptr);
    CHECK((w == 3 && h == 2 && channels == 1));
    CHECK(std::vector<std::uint16_t>(png, png + 6) == std::vector<std::uint16_t>{100, 250, 0, 400, 500, 600});
    stbi_image_free(png);
    CHECK_THROWS_WITH_AS(raster::write_depth(folder.path / "n.npy", BufferView<float>{depth, 1, 2, 3}),
                         doctest::Contains("expected one channel, got 3"), raster::Error);
    CHECK_FALSE(fs::exists(folder.path / "d.tif"));
    CHECK_THROWS_WITH_AS(raster::write_depth(folder.path / "missing/d.npy", BufferView<float>{depth, 3, 2, 1}),
                         doctest::Contains("cannot write depth"), raster::Error);
    const raster::Camera camera{.eye = {0, 0, 3}, .target = {0, 0, 0}};
    raster::write_camera_json(folder.path / "camera.json", camera, 64, 48);
    std::ifstream json_file(folder.path / "camera.json");
    const nlohmann::json document = nlohmann::json::parse(json_file);
    CHECK(document["width"] == 64);
    CHECK(document == nlohmann::json::parse(raster::camera_json(camera, 64, 48)));
}

TEST_CASE("encode_npy: the header, the shape and the values, as the format says") {
    const std::vector<float> depth = {1.5f, inf, -0.0f, 3.25f, 1e-30f, 7.0f};  // 2 rows of 3
    const Npy f4 = parse_npy(npy_bytes(depth, 3, 2, 1));
    CHECK(f4.header.starts_with("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }"));
    REQUIRE(f4.data.size() == depth.size() * 4);
    CHECK(std::memcmp(f4.data.data(), depth.data(), f4.data.size()) == 0);  // little-endian host: the bytes

    const std::vector<std::uint32_t> ids = {0, 1, 4294967295u, 7};
    const Npy u4 = parse_npy(npy_bytes(ids, 2, 2, 1));
    CHECK(u4.header.starts_with("{'descr': '<u4', 'fortran_order': False, 'shape': (2, 2), }"));
    CHECK(u4.data == std::string("\0\0\0\0\1\0\0\0\xff\xff\xff\xff\7\0\0\0", 16));

    const std::vector<std::uint16_t> pixels = {1, 2, 3, 258, 5, 6};  // 1 row of 2 pixels of 3
    const Npy u2 = parse_npy(npy_bytes(pixels, 2, 1, 3));
    CHECK(u2.header.starts_with("{'descr': '<u2', 'fortran_order': False, 'shape': (1, 2, 3), }"));
    CHECK(u2.data == std::string("\1\0\2\0\3\0\2\1\5\0\6\0", 12));
    // Only spaces between the dict and the newline.
    CHECK(u2.header.find_first_not_of(' ', u2.header.find('}') + 1) == u2.header.size() - 1);
}

TEST_CASE("encode_npy: numpy.load reads every dtype and shape back (skipped without python3-numpy)") {
    if (!has_numpy()) {
        MESSAGE("skipped: /usr/bin/python3 with numpy is not installed");
        return;
    }
    Folder folder;
    const int width = 5, height = 3;
    std::vector<float> depth, normals;
    std::vector<std::uint32_t> ids;
    std::vector<std::uint16_t> small;
    for (int i = 0; i < width * height; ++i) {
        depth.push_back(i == 4 ? inf : 0.5f + float(i) / 8.0f);
        for (int c = 0; c < 3; ++c) normals.push_back(float(i * 3 + c) - 20.0f);
        ids.push_back(std::uint32_t(i) * 300000000u);
        small.push_back(std::uint16_t(i * 4099));
    }
    write_file(folder.path / "depth.npy", npy_bytes(depth, width, height, 1));
    write_file(folder.path / "normals.npy", npy_bytes(normals, width, height, 3));
    write_file(folder.path / "ids.npy", npy_bytes(ids, width, height, 1));
    write_file(folder.path / "small.npy", npy_bytes(small, width, height, 1));
    // The same values computed in numpy; any mismatch exits non-zero.
    const std::string script = R"(
import sys, numpy as np
d = sys.argv[1]
i = np.arange(15)
depth = np.load(d + '/depth.npy')
assert depth.dtype == np.dtype('<f4') and depth.shape == (3, 5), (depth.dtype, depth.shape)
expected = (0.5 + i / 8.0).astype(np.float32); expected[4] = np.inf
assert np.array_equal(depth.ravel(), expected), depth
normals = np.load(d + '/normals.npy')
assert normals.dtype == np.dtype('<f4') and normals.shape == (3, 5, 3)
assert np.array_equal(normals.ravel(), np.arange(45, dtype=np.float32) - 20)
assert normals[1, 2, 0] == (1 * 5 + 2) * 3 - 20  # row 1, column 2, channel 0
ids = np.load(d + '/ids.npy')
assert ids.dtype == np.dtype('<u4') and ids.shape == (3, 5)
assert np.array_equal(ids.ravel(), (i * 300000000).astype(np.uint32))
small = np.load(d + '/small.npy')
assert small.dtype == np.dtype('<u2') and np.array_equal(small.ravel(), (i * 4099).astype(np.uint16))
)";
    write_file(folder.path / "check.py", script);
    const std::string command = "/usr/bin/python3 " + (folder.path / "check.py").string() + " " + folder.path.string();
    CHECK(std::system(command.c_str()) == 0);
}

TEST_CASE("encode_exr: tinyexr reads the floats back bit for bit, channels sorted by name") {
    const int width = 7, height = 5;
    std::vector<float> depth, normals;
    for (int i = 0; i < width * height; ++i) {
        depth.push_back(i % 6 == 0 ? inf : 0.1f + float(i) * 0.37f);
        normals.insert(normals.end(), {float(i), -float(i) / 7.0f, 1.0f / float(i + 1)});
    }
    struct Case {
        const std::vector<float>* values;
        int channels;
        std::initializer_list<std::string_view> names;
        std::vector<std::string> sorted;  // as the file lists them
        std::vector<int> source;          // which channel of the pixel each is
    };
    const Case cases[] = {
        {&depth, 1, {"Z"}, {"Z"}, {0}},
        {&normals, 3, {"X", "Y", "Z"}, {"X", "Y", "Z"}, {0, 1, 2}},
        {&normals, 3, {"normal.z", "normal.x", "normal.y"}, {"normal.x", "normal.y", "normal.z"}, {1, 2, 0}},
    };
    Folder folder;
    for (const Case& c : cases) {
        CAPTURE(c.sorted[0]);
        std::ostringstream out;
        raster::encode_exr(out, BufferView<float>{*c.values, width, height, c.channels}, c.names);
        const std::string bytes = out.str();
        REQUIRE(bytes.size() > 8);
        CHECK(bytes.compare(0, 4, "\x76\x2f\x31\x01") == 0);  // OpenEXR's magic number

        EXRVersion version;
        REQUIRE(ParseEXRVersionFromMemory(&version, reinterpret_cast<const unsigned char*>(bytes.data()),
                                          bytes.size()) == TINYEXR_SUCCESS);
        CHECK(version.tiled == 0);
        CHECK(version.multipart == 0);
        EXRHeader header;
        InitEXRHeader(&header);
        const char* error = nullptr;
        REQUIRE(ParseEXRHeaderFromMemory(&header, &version, reinterpret_cast<const unsigned char*>(bytes.data()),
                                         bytes.size(), &error) == TINYEXR_SUCCESS);
        CHECK(header.compression_type == TINYEXR_COMPRESSIONTYPE_ZIP);
        REQUIRE(header.num_channels == c.channels);
        for (int k = 0; k < c.channels; ++k) {
            CHECK(std::string(header.channels[k].name) == c.sorted[std::size_t(k)]);
            CHECK(header.pixel_types[k] == TINYEXR_PIXELTYPE_FLOAT);
        }
        EXRImage image;
        InitEXRImage(&image);
        REQUIRE(LoadEXRImageFromMemory(&image, &header, reinterpret_cast<const unsigned char*>(bytes.data()),
                                       bytes.size(), &error) == TINYEXR_SUCCESS);
        REQUIRE(image.width == width);
        REQUIRE(image.height == height);
        int mismatches = 0;
        for (int k = 0; k < c.channels; ++k) {
            const auto* plane = reinterpret_cast<const float*>(image.images[k]);
            for (int p = 0; p < width * height; ++p) {
                const float expected = (*c.values)[std::size_t(p * c.channels + c.source[std::size_t(k)])];
                mismatches += std::memcmp(&plane[p], &expected, sizeof(float)) != 0;
            }
        }
        CHECK(mismatches == 0);
        FreeEXRImage(&image);
        FreeEXRHeader(&header);

        // OpenEXR's own library, where Debian's openexr tools are installed:
        // exrmaketiled decodes every pixel of our file through it and writes
        // them again, tiled and uncompressed, which tinyexr then reads.
        if (fs::exists("/usr/bin/exrmaketiled")) {
            const fs::path file = folder.path / "ours.exr", tiled = folder.path / "tiled.exr";
            write_file(file, bytes);
            const std::string command = "/usr/bin/exrmaketiled -z none -t " + std::to_string(width) + " " +
                                        std::to_string(height) + " " + file.string() + " " + tiled.string() +
                                        " > /dev/null";
            REQUIRE(std::system(command.c_str()) == 0);
            std::ifstream in(tiled, std::ios::binary);
            const std::string again((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            const auto* data = reinterpret_cast<const unsigned char*>(again.data());
            EXRVersion tiled_version;
            REQUIRE(ParseEXRVersionFromMemory(&tiled_version, data, again.size()) == TINYEXR_SUCCESS);
            CHECK(tiled_version.tiled == 1);
            EXRHeader tiled_header;
            InitEXRHeader(&tiled_header);
            REQUIRE(ParseEXRHeaderFromMemory(&tiled_header, &tiled_version, data, again.size(), &error) ==
                    TINYEXR_SUCCESS);
            EXRImage tiled_image;
            InitEXRImage(&tiled_image);
            REQUIRE(LoadEXRImageFromMemory(&tiled_image, &tiled_header, data, again.size(), &error) == TINYEXR_SUCCESS);
            REQUIRE(tiled_image.num_tiles == 1);  // one tile the size of the image
            const EXRTile& tile = tiled_image.tiles[0];
            CHECK(tile.width == width);
            CHECK(tile.height == height);
            int differ = 0;
            for (int k = 0; k < c.channels; ++k) {
                CHECK(std::string(tiled_header.channels[k].name) == c.sorted[std::size_t(k)]);
                const auto* plane = reinterpret_cast<const float*>(tile.images[k]);
                for (int y = 0; y < height; ++y) {
                    for (int x = 0; x < width; ++x) {
                        const float expected =
                            (*c.values)[std::size_t((y * width + x) * c.channels + c.source[std::size_t(k)])];
                        differ += std::memcmp(&plane[y * width + x], &expected, sizeof(float)) != 0;
                    }
                }
            }
            CHECK(differ == 0);
            FreeEXRImage(&tiled_image);
            FreeEXRHeader(&tiled_header);
        } else {
            MESSAGE("OpenEXR's check skipped: /usr/bin/exrmaketiled (Debian's openexr) is not installed");
        }
    }
}

TEST_CASE("encode_npy, encode_exr: a buffer that does not match its shape is refused") {
    const std::vector<float> values(12);
    std::ostringstream out;
    CHECK_THROWS_WITH_AS(raster::encode_npy(out, BufferView<float>{values, 4, 4, 1}),
                         "encode_npy: 12 values for a 4 x 4 x 1 buffer, expected 16", raster::Error);
    CHECK_THROWS_WITH_AS(raster::encode_npy(out, BufferView<float>{values, 0, 4, 1}),
                         "encode_npy: a 0 x 4 x 1 buffer, expected 1 to 16384 pixels a side and 1 to 4 channels",
                         raster::Error);
    CHECK_THROWS_WITH_AS(raster::encode_exr(out, BufferView<float>{values, 2, 2, 3}, {"R", "G"}),
                         "encode_exr: 2 channel names for 3 channels", raster::Error);
    CHECK_THROWS_WITH_AS(raster::encode_exr(out, BufferView<float>{values, 2, 2, 3}, {"R", "G", "R"}),
                         "encode_exr: channel name \"R\", expected 1 to 255 bytes and each name once", raster::Error);
    CHECK(out.str().empty());  // nothing written before the refusal
}

TEST_CASE("camera_json: K, both poses, near, far and a pixel back-projected to its world point") {
    const raster::Camera camera{.eye = {1.0f, 2.0f, 4.0f},
                                .target = {0.0f, 0.5f, 0.0f},
                                .fov_y_deg = 50.0f,
                                .near_plane = 0.25f,
                                .far_plane = 40.0f};
    const int width = 640, height = 480;
    const nlohmann::json json = nlohmann::json::parse(raster::camera_json(camera, width, height));
    CHECK(json["width"] == width);
    CHECK(json["height"] == height);
    const raster::Intrinsics k = camera.intrinsics_for(width, height);
    CHECK(json["K"] == nlohmann::json({{k.fx, 0.0, 319.5}, {0.0, k.fy, 239.5}, {0.0, 0.0, 1.0}}));
    CHECK(json["fx"] == k.fx);
    CHECK(json["cy"] == 239.5);
    CHECK(json["near"] == 0.25);
    CHECK(json["far"] == 40.0);
    glm::dmat4 w2c, c2w;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            w2c[c][r] = json["world_to_camera"][r][c].get<double>();
            c2w[c][r] = json["camera_to_world"][r][c].get<double>();
        }
    }
    const glm::dmat4 product = c2w * w2c;
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) CHECK(product[c][r] == doctest::Approx(c == r ? 1.0 : 0.0).epsilon(1e-6));
    }
    // A world point seen at pixel (u, v) with depth Z comes back from the
    // file's numbers alone, by the formula its "depth" entry states.
    const glm::dvec3 world(0.3, 0.9, -0.4);
    const glm::dvec3 p = glm::dvec3(w2c * glm::dvec4(world, 1.0));
    const double fx = json["fx"], fy = json["fy"], cx = json["cx"], cy = json["cy"], skew = json["skew"];
    const double u = (fx * p.x + skew * p.y) / p.z + cx, v = fy * p.y / p.z + cy;
    const glm::dvec3 back(((u - cx) - skew * (v - cy) / fy) * p.z / fx, (v - cy) * p.z / fy, p.z);
    const glm::dvec3 again = glm::dvec3(c2w * glm::dvec4(back, 1.0));
    CHECK(glm::length(again - world) < 1e-5);
    CHECK(json["depth"].get<std::string>().starts_with("camera Z"));
}
