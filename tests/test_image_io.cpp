// write_png (image_io.hpp): the file appears complete or not at all. A write
// that fails (missing folder, a folder at the path, a file-size limit standing
// in for a full disk: tests/cli_output.sh's full_disk case uses a real one)
// throws raster::Error naming the file and the reason, leaves an existing
// file at the path as it was, and leaves no temporary behind.
#include <algorithm>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <doctest/doctest.h>

#include <stb/stb_image.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>
#include <zlib.h>

#include "raster/error.hpp"
#include "raster/framebuffer.hpp"
#include "raster/image_io.hpp"
#include "raster/renderer.hpp"
#include "raster/scene.hpp"

namespace fs = std::filesystem;

namespace {

// A fresh folder under the system's temporary folder, removed afterwards.
struct ScratchFolder {
    fs::path path;
    ScratchFolder() : path(fs::temp_directory_path() / ("raster-png-" + std::to_string(::getpid()))) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~ScratchFolder() { fs::remove_all(path); }

    // Every name in the folder, so a test can see that nothing was left.
    std::string names() const {
        std::string all;
        for (const auto& entry : fs::directory_iterator(path)) all += entry.path().filename().string() + " ";
        return all;
    }
};

// Pixels that do not compress: a PNG of several KiB.
raster::Framebuffer noise(int width, int height) {
    raster::Framebuffer fb(width, height);
    std::uint32_t state = 12345;
    for (int i = 0; i < width * height; ++i) {
        state = state * 1664525u + 1013904223u;
        fb.color()[i] = state | 0xff000000u;
    }
    return fb;
}

std::string contents(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string error_of(const raster::Framebuffer& fb, const fs::path& file) {
    try {
        raster::write_png(fb, file);
    } catch (const raster::Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

namespace {

// Writes `fb` as a PNG and checks it: RGB if every pixel is opaque, else
// RGBA; stb_image reads back the same pixels; every chunk's CRC-32 is
// zlib's crc32 of its type and data, and the chunks fill the file up to
// IEND; and zlib, which (unlike stb_image) checks the stream's Adler-32
// (joined from the parts' for a large image), inflates the IDAT data to the
// filtered rows' size. Returns the zlib stream and the rows it inflates to.
struct ImageData {
    std::string stream;
    std::vector<unsigned char> rows;
};

ImageData check_round_trip(const raster::Framebuffer& fb, const fs::path& file, raster::PngOptions options = {}) {
    raster::write_png(fb, file, options);
    int w = 0, h = 0, channels = 0;
    unsigned char* read = stbi_load(file.c_str(), &w, &h, &channels, 4);
    REQUIRE(read != nullptr);
    CHECK(w == fb.width());
    CHECK(h == fb.height());
    CHECK(std::equal(read, read + std::size_t(w) * h * 4, reinterpret_cast<const unsigned char*>(fb.color())));
    stbi_image_free(read);
    const std::string png = contents(file);
    const bool opaque = std::all_of(fb.color(), fb.color() + std::size_t(fb.width()) * fb.height(),
                                    [](std::uint32_t p) { return p >> 24 == 0xff; });
    REQUIRE(png.size() > 25);
    CHECK(int(png[25]) == (opaque ? 2 : 6));  // IHDR's color type
    const std::size_t png_channels = opaque ? 3 : 4;
    std::string stream;
    std::size_t at = 8;
    std::string last_type;
    while (at + 12 <= png.size()) {
        const auto byte = [&](std::size_t i) { return std::uint32_t(static_cast<unsigned char>(png[i])); };
        const auto word = [&](std::size_t i) {
            return byte(i) << 24 | byte(i + 1) << 16 | byte(i + 2) << 8 | byte(i + 3);
        };
        const std::uint32_t length = word(at);
        REQUIRE(at + 12 + length <= png.size());
        last_type = png.substr(at + 4, 4);
        CAPTURE(last_type);
        CHECK(word(at + 8 + length) == crc32(0, reinterpret_cast<const Bytef*>(png.data() + at + 4), uInt(4 + length)));
        if (last_type == "IDAT") stream += png.substr(at + 8, length);
        at += 12 + length;
    }
    CHECK(at == png.size());
    CHECK(last_type == "IEND");
    std::vector<unsigned char> rows(std::size_t(fb.height()) * (std::size_t(fb.width()) * png_channels + 1));
    uLongf size = uLongf(rows.size());
    CHECK(uncompress(rows.data(), &size, reinterpret_cast<const Bytef*>(stream.data()), uLong(stream.size())) == Z_OK);
    CHECK(size == rows.size());
    return {stream, rows};
}

// The size of zlib's stream of `rows` at level 1 with Z_RLE, what
// write_png used before it had its own encoder.
std::size_t zlib_rle_size(const std::vector<unsigned char>& rows) {
    z_stream z{};
    REQUIRE(deflateInit2(&z, Z_BEST_SPEED, Z_DEFLATED, 15, 8, Z_RLE) == Z_OK);
    std::vector<unsigned char> out(deflateBound(&z, uLong(rows.size())));
    z.next_in = const_cast<unsigned char*>(rows.data());
    z.avail_in = uInt(rows.size());
    z.next_out = out.data();
    z.avail_out = uInt(out.size());
    CHECK(deflate(&z, Z_FINISH) == Z_STREAM_END);
    const std::size_t size = z.total_out;
    deflateEnd(&z);
    return size;
}

}  // namespace

TEST_CASE("write_png writes a PNG that reads back pixel for pixel") {
    ScratchFolder folder;
    check_round_trip(noise(37, 11), folder.path / "out.png");
    CHECK(folder.names() == "out.png ");
    raster::Framebuffer translucent = noise(37, 11);
    translucent.color()[5] &= 0x7fffffffu;
    check_round_trip(translucent, folder.path / "translucent.png");
}

TEST_CASE("write_png of a large image (deflated in parts on several threads) reads back pixel for pixel") {
    // 2.3 MiB of rows: parts of at least 1 MiB, one per core (png.cpp).
    ScratchFolder folder;
    check_round_trip(noise(1024, 768), folder.path / "large.png");
}

TEST_CASE("write_png of rendered scenes reads back bit for bit, as small as zlib's run-length deflate") {
    // The bunny at 512x512 as in bench/ (one part), the default scene at
    // 1280x720 (2.6 MiB of rows: parts on several threads where there are
    // cores); within 2% of zlib's size for the same rows (level 1, Z_RLE).
    ScratchFolder folder;
    struct SceneSize {
        std::string scene_file;
        int width, height;
    };
    for (const SceneSize& size :
         {SceneSize{"bench/scenes/bunny_512.json", 512, 512}, SceneSize{"demos/scenes/default.json", 1280, 720}}) {
        const auto& [scene_file, width, height] = size;
        CAPTURE(size.scene_file);
        raster::Scene scene = raster::load_scene(fs::path(RASTER_SOURCE_DIR) / scene_file);
        scene.image.width = width;
        scene.image.height = height;
        raster::Renderer renderer(width, height);
        raster::draw_scene(renderer, scene);
        const ImageData data = check_round_trip(renderer.framebuffer(), folder.path / "scene.png");
        const std::size_t zlib_size = zlib_rle_size(data.rows);
        MESSAGE(scene_file << ": " << data.stream.size() << " bytes of zlib stream, zlib Z_RLE " << zlib_size);
        CHECK(data.stream.size() <= zlib_size + zlib_size / 50);
    }
}

TEST_CASE("write_png into a missing folder is a clear error and writes nothing") {
    ScratchFolder folder;
    const fs::path file = folder.path / "missing" / "out.png";
    CHECK(error_of(noise(8, 8), file) == file.string() + ": cannot write PNG: No such file or directory");
    CHECK(folder.names().empty());
}

TEST_CASE("write_png onto a folder is a clear error and leaves the folder alone") {
    ScratchFolder folder;
    const fs::path file = folder.path / "out.png";
    fs::create_directory(file);
    const std::string error = error_of(noise(8, 8), file);
    CHECK(error.starts_with(file.string() + ": cannot write PNG: "));
    CHECK(fs::is_directory(file));
    CHECK(folder.names() == "out.png ");
}

TEST_CASE("write_png past a file-size limit (a disk that fills up) keeps the previous file intact") {
    ScratchFolder folder;
    const fs::path file = folder.path / "out.png";
    raster::write_png(noise(4, 4), file);
    const std::string before = contents(file);
    // Writes past RLIMIT_FSIZE fail with EFBIG once SIGXFSZ is ignored, as
    // writes to a full disk fail with ENOSPC: mid-file, after the open
    // succeeded.
    rlimit saved{};
    REQUIRE(::getrlimit(RLIMIT_FSIZE, &saved) == 0);
    const auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = saved;
    small.rlim_cur = 4096;
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
    const std::string error = error_of(noise(256, 256), file);
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, previous_handler);
    CHECK(error == file.string() + ": cannot write PNG: File too large");
    CHECK(contents(file) == before);
    CHECK(folder.names() == "out.png ");
}

TEST_CASE("write_png into a read-only folder is a clear error") {
    if (::geteuid() == 0) {
        MESSAGE("skipped: root writes into read-only folders (tests/cli_output.sh covers a full disk instead)");
        return;
    }
    ScratchFolder folder;
    fs::permissions(folder.path, fs::perms::owner_read | fs::perms::owner_exec);
    const fs::path file = folder.path / "out.png";
    const std::string error = error_of(noise(8, 8), file);
    fs::permissions(folder.path, fs::perms::owner_all);
    CHECK(error == file.string() + ": cannot write PNG: Permission denied");
    CHECK(folder.names().empty());
}

TEST_CASE("write_png of an empty framebuffer is refused") {
    ScratchFolder folder;
    const fs::path file = folder.path / "out.png";
    CHECK(error_of(raster::Framebuffer(), file) == file.string() + ": cannot write PNG: the framebuffer is empty");
    CHECK(folder.names().empty());
}

// What is at the path is never destroyed (io/output_file.hpp): a regular
// file keeps its mode, a link stays a link, a device or FIFO stays what it
// is and receives the bytes. Device nodes are made in the scratch folder
// (root only), never in /dev.
TEST_CASE("write_png replaces a read-only file with one of the same mode") {
    ScratchFolder folder;
    const fs::path file = folder.path / "kept.png";
    { std::ofstream(file) << "old"; }
    fs::permissions(file, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
    raster::write_png(noise(8, 8), file);
    CHECK(fs::status(file).permissions() == (fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read));
    CHECK(contents(file).starts_with("\x89PNG"));
    CHECK(folder.names() == "kept.png ");
}

TEST_CASE("write_png follows a symbolic link and replaces the file it names") {
    ScratchFolder folder;
    fs::create_directory(folder.path / "real");
    { std::ofstream(folder.path / "real" / "image.png") << "old"; }
    fs::create_symlink("real/image.png", folder.path / "link.png");
    fs::create_symlink("link.png", folder.path / "link_to_link.png");
    raster::write_png(noise(8, 8), folder.path / "link_to_link.png");
    CHECK(fs::is_symlink(folder.path / "link.png"));
    CHECK(fs::is_symlink(folder.path / "link_to_link.png"));
    CHECK(contents(folder.path / "real" / "image.png") == contents(folder.path / "link.png"));
    CHECK(contents(folder.path / "real" / "image.png").starts_with("\x89PNG"));
    CHECK(folder.names().find(".tmp-") == std::string::npos);
}

TEST_CASE("write_png streams into a FIFO and leaves it a FIFO") {
    ScratchFolder folder;
    const fs::path fifo = folder.path / "pipe";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    std::string received;
    std::thread reader([&] { received = contents(fifo); });
    raster::write_png(noise(64, 64), fifo);
    reader.join();
    CHECK(fs::is_fifo(fifo));
    const fs::path file = folder.path / "file.png";
    raster::write_png(noise(64, 64), file);
    CHECK(received == contents(file));
}

TEST_CASE("write_png into character devices: written in place, a full device's error named") {
    ScratchFolder folder;
    const fs::path null = folder.path / "null", full = folder.path / "full";
    if (::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0 ||
        ::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0) {
        MESSAGE("skipped: making device nodes needs root (tests/cli_output.sh tries too)");
        return;
    }
    raster::write_png(noise(8, 8), null);
    CHECK(error_of(noise(8, 8), full) == full.string() + ": cannot write PNG: No space left on device");
    CHECK(fs::is_character_file(null));
    CHECK(fs::is_character_file(full));
    CHECK(folder.names().find(".tmp-") == std::string::npos);
}

// encode_png: the bytes write_png writes, in memory, read back by stb_image.
void check_decodes_to(const std::vector<std::uint8_t>& png, const raster::Framebuffer& fb) {
    int w = 0, h = 0, channels = 0;
    unsigned char* read = stbi_load_from_memory(png.data(), int(png.size()), &w, &h, &channels, 4);
    REQUIRE(read != nullptr);
    CHECK(w == fb.width());
    CHECK(h == fb.height());
    CHECK(std::equal(read, read + std::size_t(w) * std::size_t(h) * 4,
                     reinterpret_cast<const unsigned char*>(fb.color())));
    stbi_image_free(read);
}

TEST_CASE("encode_png into a byte vector and a std::ostream: write_png's bytes, decoded pixel for pixel") {
    ScratchFolder folder;
    raster::Framebuffer translucent = noise(37, 11);
    translucent.color()[5] &= 0x7fffffffu;
    // 1100x1000: deflated in parts on several threads.
    for (const raster::Framebuffer& fb : {noise(37, 11), translucent, noise(1100, 1000)}) {
        const std::vector<std::uint8_t> png = raster::encode_png(fb);
        check_decodes_to(png, fb);
        raster::write_png(fb, folder.path / "out.png");
        CHECK(contents(folder.path / "out.png") == std::string(png.begin(), png.end()));
        std::ostringstream stream;
        raster::encode_png(fb, stream);
        CHECK(stream.str() == std::string(png.begin(), png.end()));
    }
}

TEST_CASE("encode_png: a failed stream and an empty framebuffer are errors") {
    std::ostringstream failed;
    failed.setstate(std::ios::badbit);
    CHECK_THROWS_WITH_AS(raster::encode_png(noise(8, 8), failed), "encode_png: the output stream failed",
                         raster::Error);
    std::ostringstream throwing;
    throwing.exceptions(std::ios::badbit);
    throwing.setstate(std::ios::failbit);
    CHECK_THROWS_WITH_AS(raster::encode_png(noise(8, 8), throwing), "encode_png: the output stream failed",
                         raster::Error);
    CHECK_THROWS_WITH_AS(raster::encode_png(raster::Framebuffer()), "encode_png: the framebuffer is empty",
                         raster::Error);
}

TEST_CASE("PngMode::small: the same pixels, valid chunks and zlib stream, smaller than fast on a render") {
    ScratchFolder folder;
    const raster::PngOptions small{.mode = raster::PngMode::small};
    raster::Framebuffer translucent = noise(37, 11);
    translucent.color()[5] &= 0x7fffffffu;
    check_round_trip(noise(37, 11), folder.path / "noise.png", small);
    check_round_trip(translucent, folder.path / "translucent.png", small);
    check_decodes_to(raster::encode_png(translucent, small), translucent);
    raster::Scene scene = raster::load_scene(fs::path(RASTER_SOURCE_DIR) / "bench/scenes/bunny_512.json");
    raster::Renderer renderer(scene.image.width, scene.image.height);
    raster::draw_scene(renderer, scene);
    const ImageData data = check_round_trip(renderer.framebuffer(), folder.path / "small.png", small);
    const std::size_t fast = raster::encode_png(renderer.framebuffer()).size();
    const std::size_t smaller = fs::file_size(folder.path / "small.png");
    MESSAGE("bunny_512: small " << smaller << " bytes, fast " << fast);
    CHECK(smaller < fast * 7 / 10);
    std::ostringstream stream;
    raster::encode_png(renderer.framebuffer(), stream, small);
    CHECK(stream.str() == contents(folder.path / "small.png"));
}
